/**
 * @file wm.h
 * @brief A bounded working memory: a tracker whose view cells beyond a
 *        fixed number of slots move to a long-term store (flash, SD) and
 *        come back when the robot returns to their stretch of route.
 *
 * A route needs a cell every two to three frames, so an hour of driving
 * needs thousands of cells, more than a board's RAM holds. A working-memory
 * tracker keeps `capacity` slots (the tracker's memory.capacity) in RAM and
 * every other cell in the caller's store, read and written whole, by id.
 * Cells get ids 0, 1, 2, ... in the order they are committed, so ids that
 * follow one another are cells that followed one another along the route.
 *
 * The policy (docs/contract.md section 7.3), after each frame:
 *
 * - **Neighbours come back.** The frame's stretch is the cell g of its
 *   loop's matched frame when the tracker decided a loop, else the cell g
 *   the frame is filed under. When g is not one of the `retrieve` newest,
 *   the cells g + 1 .. g + retrieve that are in the slots are touched, then
 *   those in the store are read back: the robot is driving a stretch it
 *   drove before, and those cells are what it will see next. After a loop
 *   the matched stretch decides, since the frame's own cell may be a new
 *   one, or another pass's. The stretch's own cell is not among them: it
 *   stays where it is (after a loop it may be in the store).
 * - **Anchors stay.** The cells whose id is a multiple of `anchor_step`
 *   do not leave while they are anchors: a sparse trace of the whole
 *   route, so that a stretch whose other cells are all in the store can
 *   still be recognised and its neighbours brought back. anchor_step starts at 1 and doubles whenever
 *   the anchors would be more than config.anchors (every other anchor then
 *   becomes an ordinary cell).
 * - **The least recently used leaves.** One slot is always kept free for
 *   the next frame's new cell: when none is, the cell that was filed,
 *   brought back or touched as a neighbour least recently, not an anchor,
 *   not touched by this frame and with an id the store can hold, is
 *   written to the store (only if it changed since it was last read) and
 *   its slot is reused.
 *
 * The sequence matcher keeps working across moves: each frame of its
 * history remembers the id of its cell, so when a cell comes back every
 * earlier frame filed under it points at its new slot again. While it is in
 * the store the matcher cannot tell how well the last frames match it: each
 * of a sequence's terms through those frames counts as its known terms'
 * sum divided by the count of all its terms (docs/contract.md 7.3;
 * hsart_seq_t.score_candidates, and none of the AVX2 scoring). A cell brought
 * back keeps the running mean of its matches stored in its record, and has no
 * normalized matches for the frames before its return (0 there): its
 * sequences build up over the next `length` frames.
 *
 * With capacity at least the cells a route commits plus one, nothing moves
 * and every decision is the plain tracker's (tests/test_wm.c).
 *
 * Frames held by the tracker (tracker.h, config.hold: the camera stood
 * still) were not presented: the policy runs after the kept frames only, the
 * frames' ids and the touches count kept frames as the tracker's history
 * does, and a held frame's decision names the id the last kept frame got.
 *
 * Cost per frame: the tracker's, plus two scans of the slots per neighbour
 * checked (2 x retrieve x capacity comparisons, only when the frame's
 * stretch is not among the newest), plus, per cell moved, one store call and one pass
 * over the history (history_frames entries). Its sequence matcher counts
 * the terms and those away as it sums (a count and a comparison more a
 * term, in the portable loop of seq.h's cost, without the plain matcher's
 * out-of-line loop: a working memory's matcher never takes the AVX2 path).
 *
 * RAM: the tracker's arena for `capacity` cells, plus 9 bytes a slot, 4 a
 * frame of history and one record (hsart_wm_record_bytes), all in the
 * arena (hsart_wm_arena_words). Snapshots (snapshot.h) and the journal do
 * not hold a working-memory tracker.
 */
#ifndef HSART_WM_H
#define HSART_WM_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/status.h"
#include "hsart/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The long-term store: whole cells by id (0 .. capacity - 1), each a record
 * of hsart_wm_record_bytes() bytes. Each callback returns 0 on success.
 * read is only called for an id that write stored; write may replace an
 * earlier record of the same id.
 */
typedef struct hsart_cell_store {
    void *context; /**< passed to both callbacks */
    int (*write)(void *context, uint32_t id, const uint8_t *record, size_t length); /**< store one cell */
    int (*read)(void *context, uint32_t id, uint8_t *record, size_t length);        /**< read one back */
    uint32_t capacity; /**< ids the store can hold: the most cells the tracker will ever commit, 1..2^31 - 1 */
} hsart_cell_store_t;

/** Working-memory parameters; start from hsart_wm_config_default(). */
typedef struct hsart_wm_config {
    uint32_t retrieve; /**< neighbours of the frame's stretch brought back (see above), 1..64; default 16 */
    uint32_t anchors;  /**< most anchors in the slots, 1..; 0 (default): half the capacity */
} hsart_wm_config_t;

/** A working-memory tracker. Fields are public for reading; change them through the functions below. */
typedef struct hsart_wm {
    hsart_tracker_t tracker;  /**< over memory.capacity slots (its memory's cells are the slots) */
    hsart_wm_config_t config; /**< as validated by init (anchors resolved) */
    hsart_cell_store_t store; /**< the caller's */
    uint32_t *ids;            /**< in the arena: the id of each slot's cell */
    uint32_t *touched;        /**< in the arena: the frame each slot's cell was last filed under, brought back or
                                   touched as a neighbour of the frame's stretch */
    uint8_t *dirty;           /**< in the arena: 1 when the slot's cell changed since it was last read */
    uint32_t *frame_ids;      /**< in the arena: the id of each frame's cell, ring of history frames */
    uint8_t *record;          /**< in the arena: one record's bytes */
    uint32_t next_id;         /**< ids given so far: the cells committed */
    uint32_t anchor_step;     /**< ids that are multiples of it are anchors (a power of two) */
    uint64_t reads;           /**< records read back from the store */
    uint64_t writes;          /**< records written to the store */
    uint32_t initialized;     /**< HSART_WM_INITIALIZED after init */
} hsart_wm_t;

/**
 * uint32_t words of the arena of a working-memory tracker of (dim, capacity slots, length, history), for
 * a static array: an upper bound of hsart_wm_arena_words() (the tracker's HSART_TRACKER_ARENA_WORDS, two
 * words and a byte a slot, a word a frame of history, one 16-bit record of 40 + 4 x dim + 4 bytes).
 * Constant arguments.
 */
#define HSART_WM_ARENA_WORDS(dim, capacity, length, history)                                         \
    (HSART_TRACKER_ARENA_WORDS(dim, capacity, length, history) + 2u * (size_t)(capacity) +         \
     ((size_t)(capacity) + 3u) / 4u + (size_t)(history) + (44u + 4u * (size_t)(dim) + 3u) / 4u)

/** HSART_WM_ARENA_WORDS for 8-bit weights (memory.weight_bits 8): an upper bound of hsart_wm_arena_words(). */
#define HSART_WM_ARENA8_WORDS(dim, capacity, length, history)                                        \
    (HSART_TRACKER_ARENA8_WORDS(dim, capacity, length, history) + 2u * (size_t)(capacity) +        \
     ((size_t)(capacity) + 3u) / 4u + (size_t)(history) + (44u + 2u * (size_t)(dim) + 3u) / 4u)

/** hsart_wm_t.initialized after init. */
#define HSART_WM_INITIALIZED 0x4853574Du /* "HSWM" */
/** hsart_wm_t.frame_ids entry of a frame with no cell, or not yet seen. */
#define HSART_WM_NO_ID UINT32_MAX

/** @brief retrieve 16, anchors 0 (half the capacity). @return the defaults */
HSART_API hsart_wm_config_t hsart_wm_config_default(void);

/**
 * @brief Bytes of one cell's record in the store: 40 + 2 * dim * (2, or 1
 *        with 8-bit weights) + 4 (docs/storage-format.md section 7).
 * @param tracker the tracker's configuration (its descriptor length and weight format)
 * @param bytes   out
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the tracker's configuration statuses
 */
HSART_API hsart_status_t hsart_wm_record_bytes(const hsart_tracker_config_t *tracker, size_t *bytes);

/**
 * @brief uint32_t words of the arena of a working-memory tracker: the
 *        tracker's (hsart_tracker_arena_words) and the slots' and frames'
 *        bookkeeping and one record.
 * @param tracker the tracker's configuration; memory.capacity is the slots
 * @param words   out
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the tracker's statuses;
 *         HSART_ERR_SIZE_OVERFLOW
 */
HSART_API hsart_status_t hsart_wm_arena_words(const hsart_tracker_config_t *tracker, size_t *words);

/**
 * @brief Set up a working-memory tracker in the caller's arena.
 * @param wm          the instance
 * @param tracker     the tracker's configuration (learn 1); memory.capacity
 *                    slots, at least anchors + retrieve + 2 (with the
 *                    defaults, floor(slots / 2) anchors and 16 neighbours:
 *                    35 slots or more), below 65,536
 * @param config      the policy's parameters, copied
 * @param store       the long-term store, copied; its callbacks must stay valid
 * @param arena       hsart_wm_arena_words words
 * @param arena_words at least that
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the tracker's statuses;
 *         HSART_ERR_LOOP_CONFIG (learn 0, retrieve 0 or above 64);
 *         HSART_ERR_CAPACITY (too few slots for the anchors and the
 *         neighbours, 65,536 or more, or a store of capacity 0 or above
 *         2^31 - 1);
 *         HSART_ERR_BUFFER_TOO_SMALL. On error *wm is zeroed.
 */
HSART_API hsart_status_t hsart_wm_init(hsart_wm_t *wm, const hsart_tracker_config_t *tracker,
                                       const hsart_wm_config_t *config, const hsart_cell_store_t *store,
                                       uint32_t *arena, size_t arena_words);

/**
 * @brief One frame's descriptor, as hsart_tracker_descriptor, then the
 *        policy's moves (above). The decision's `cell` is the cell's id
 *        (its slot changes when cells move; with no move, ids are slots).
 * @param wm         an initialized working-memory tracker
 * @param descriptor length elements, unorm16
 * @param length     the tracker's dim
 * @param decision   out, the tracker's decision
 * @return the tracker's statuses (the frame is refused, nothing moved);
 *         HSART_ERR_SIZE_OVERFLOW after 2^31 - 1 cells (refused too). The
 *         other statuses come after the frame was decided: it counts and
 *         *decision is written, and only a move failed. HSART_ERR_CAPACITY
 *         when the store is full (the new cell stays in its slot for good);
 *         HSART_ERR_FLASH when a store callback failed (the move did not
 *         happen: a cell that could not leave stays, and when no slot is
 *         free the next frame is filed without learning, as a full
 *         tracker's, until a later frame frees one); HSART_ERR_CRC_MISMATCH
 *         or HSART_ERR_CORRUPT when a record read back is not the one
 *         written (the cell stays in the store). Never present a frame
 *         again after these: it was counted.
 */
HSART_API hsart_status_t hsart_wm_descriptor(hsart_wm_t *wm, const uint16_t *descriptor, size_t length,
                                             hsart_tracker_decision_t *decision);

/**
 * @brief One camera frame: hsart_describe into the tracker's buffer, then
 *        hsart_wm_descriptor.
 * @param wm       an initialized working-memory tracker
 * @param image    the frame
 * @param decision out
 * @return as hsart_tracker_frame and hsart_wm_descriptor
 */
HSART_API hsart_status_t hsart_wm_frame(hsart_wm_t *wm, const hsart_image_t *image,
                                        hsart_tracker_decision_t *decision);

#ifdef __cplusplus
}
#endif

#endif /* HSART_WM_H */
