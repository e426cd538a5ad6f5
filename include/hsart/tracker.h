/**
 * @file tracker.h
 * @brief One tracker per robot: the descriptor, the memory, the
 *        single-frame candidate and the sequence matcher bound together,
 *        one call per camera frame.
 *
 * The per-frame pipeline is hsart_describe, hsart_art_present_scores,
 * hsart_loop_update (the paper's single-frame candidate) and
 * hsart_seq_update (the loop decision). The tracker runs it with one
 * configuration and one block of caller memory (the arena), and adds what
 * the separate calls cannot know:
 *
 * - **Frames are the camera's.** The tracker counts every call (frame 0,
 *   1, 2, ...), whatever the memory did; the memory's own frame count
 *   counts only its learning presentations.
 * - **A full memory keeps detecting loops.** When a frame needs a new cell
 *   and none is left, it is presented again without learning: it is filed
 *   under the cell it resonates with or, when none does, the cell that
 *   matches it best (ties: the lowest index). The decision says so
 *   (`learned` 0), the sequence matcher goes on, and nothing is learned.
 * - **Recognise-only** (`config.learn` 0): for a robot that repeats a
 *   taught route. Every frame is filed as above against the memory as it
 *   is (loaded with hsart_persist_load(&tracker.memory, ...) or
 *   hsart_journal_load); the memory never changes.
 * - A frame with no cell at all to file under (recognise-only with an
 *   empty memory) breaks the sequences: the sequence matcher starts again
 *   from the next frame.
 * - **A camera that stands still is held** (`config.hold`): a frame whose
 *   descriptor lies closer to the last kept frame's than `hold` / 256 of
 *   the mean distance between consecutive kept frames is not presented:
 *   the memory, the candidate layer and the sequence matcher see the route
 *   as it moves, at the pace of its views, and a robot that waits at a
 *   crossing neither matches the route against itself nor drifts along it.
 *   A held frame repeats the last kept frame's decision (`held` 1). The
 *   layers number the kept frames (0, 1, 2, ...); every frame a decision
 *   names is the camera's (docs/contract.md 7.4).
 *
 * RAM: the arena holds every buffer (HSART_TRACKER_ARENA_WORDS). Per view
 * cell, 4 * dim bytes of weights + 16 (cell) + 16 (runs of the single-frame
 * candidate) + 2 (score) + 2 * length (normalized matches) + 8 (cell mean):
 * 578 bytes at dim 128, length 12. Per frame of history 10 bytes (its cell,
 * 2 bytes up to 65,536 cells and 4 above, its candidate score, and its
 * camera frame). Plus two descriptors (2 * dim bytes each: the frame's and
 * the last kept frame's) and the describe scratch (4 * NH * NS bytes, the
 * macro reserves 4 * dim; none for a tracker of descriptors only).
 *
 * Cost per frame: hsart_describe (every counted pixel once) +
 * hsart_art_present_scores (one pass over the cells; a second when the
 * frame needs a new cell and the memory is full) + hsart_loop_update
 * (about 110 to 150 instructions) + hsart_seq_update (history x length x slopes
 * terms) + when a best frame is found, the trajectory test (length x slopes
 * terms and length cell matches of 2 x dim weights: about 2.9 k instructions
 * a pair at dim 128 on a Cortex-M3 or M4F, 3.5 k on a Cortex-M0+, so 35 k to
 * 42 k at length 12) and one more cell match for following (follow_match);
 * at a loop that starts a path, up to config.backfill more cell matches for
 * the frames it takes back; each header gives its formula and constants. At 160 x 120 RGB565,
 * 256 cells, length 12, 5 slopes and a full history of 4,096 frames, built
 * with -Os: 0.80 M + 0.64 M + 1.3 M instructions on a Cortex-M0+, 0.68 M
 * + 0.60 M + 0.86 M on a Cortex-M3, 0.68 M + 0.31 M + 0.86 M on a
 * Cortex-M4F (docs/performance.md). With an RGB565 bin table
 * (hs.h, table565) describe is 0.23 M (M0+), 0.16 M (M3) and 0.17 M (M4F); with
 * 8-bit weights the memory's pass is 0.61 M (M0+), 0.57 M (M3) and 0.14 M
 * (M4F).
 */
#ifndef HSART_TRACKER_H
#define HSART_TRACKER_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/hs.h"
#include "hsart/loop.h"
#include "hsart/seq.h"
#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** uint32_t words of half as many uint16_t or int16_t elements, rounded up. */
#define HSART_TRACKER_HALF_WORDS(n) (((size_t)(n) + 1u) / 2u)

/**
 * uint32_t words of the arena for (dim, capacity, length, history), for a
 * static array; an upper bound of hsart_tracker_arena_words() for any
 * configuration with these four values. The arguments must be constants
 * small enough that the sum fits size_t (hsart_tracker_arena_words checks).
 */
#define HSART_TRACKER_ARENA_WORDS(dim, capacity, length, history)                                                \
    ((size_t)(dim) * (size_t)(capacity)                          /* weights, 2 * dim uint16 per cell */          \
     + 4u * (size_t)(capacity)                                   /* hsart_cell_t */                              \
     + 4u * (size_t)(capacity)                                   /* hsart_loop_cell_t */                         \
     + HSART_TRACKER_HALF_WORDS(capacity)                        /* scores */                                    \
     + HSART_TRACKER_HALF_WORDS((size_t)(length) * (capacity))   /* sequence rows */                             \
     + 2u * (size_t)(capacity)                                   /* hsart_seq_cell_t */                          \
     + HSART_SEQ_HISTORY_WORDS(capacity, history)                /* cell of each frame, 16 bits up to 65,536 */ \
     + (size_t)(history)                                         /* candidate score of each frame */            \
     + (size_t)(history)                                         /* camera frame of each kept frame */          \
     + HSART_TRACKER_HALF_WORDS(dim)                             /* the last kept frame's descriptor */         \
     + HSART_TRACKER_HALF_WORDS(dim)                             /* descriptor */                                \
     + (size_t)(dim))                                            /* describe scratch, NH * NS <= dim */

/**
 * HSART_TRACKER_ARENA_WORDS for a memory with 8-bit weights (memory.weight_bits
 * 8): the weights take 2 * dim bytes a cell instead of 4 * dim, half as many words.
 * HSART_TRACKER_ARENA_WORDS is an upper bound of both.
 */
#define HSART_TRACKER_ARENA8_WORDS(dim, capacity, length, history)                          \
    (HSART_TRACKER_ARENA_WORDS(dim, capacity, length, history) - (size_t)(dim) * (size_t)(capacity) + \
     HSART_TRACKER_HALF_WORDS((size_t)(dim) * (size_t)(capacity)))

/**
 * Bytes of RAM of a tracker for (dim, capacity, length, history): the arena
 * (HSART_TRACKER_ARENA_WORDS words) and the hsart_tracker_t itself; the
 * stack comes on top (docs/performance.md, "Footprint on firmware targets").
 */
#define HSART_TRACKER_RAM_BYTES(dim, capacity, length, history) \
    (4u * HSART_TRACKER_ARENA_WORDS(dim, capacity, length, history) + sizeof(hsart_tracker_t))

/** HSART_TRACKER_RAM_BYTES for a memory with 8-bit weights: its arena is HSART_TRACKER_ARENA8_WORDS. */
#define HSART_TRACKER_RAM8_BYTES(dim, capacity, length, history) \
    (4u * HSART_TRACKER_ARENA8_WORDS(dim, capacity, length, history) + sizeof(hsart_tracker_t))

/** Bytes of each buffer of a tracker's arena (hsart_tracker_ram), in the arena's order. */
typedef struct hsart_tracker_ram {
    size_t weights;    /**< the memory's weights: 4 * dim per cell (2 * dim with 8-bit weights) */
    size_t cells;      /**< hsart_cell_t per cell */
    size_t runs;       /**< hsart_loop_cell_t per cell (the single-frame candidate) */
    size_t scores;     /**< the match of every cell, 2 per cell */
    size_t rows;       /**< the sequence matcher's normalized matches, 2 * length per cell */
    size_t means;      /**< hsart_seq_cell_t per cell */
    size_t history;    /**< the cell of each frame, 2 (4 above 65,536 cells) per frame */
    size_t candidates; /**< each candidate's score, 4 per frame */
    size_t camera;     /**< the camera frame of each kept frame, 4 per frame */
    size_t reference;  /**< the last kept frame's descriptor, 2 * dim (the hold's reference) */
    size_t descriptor; /**< the last descriptor, 2 * dim */
    size_t scratch;    /**< describe scratch (0 for a tracker of descriptors) */
    size_t arena;      /**< all of the above, rounded to words: 4 * hsart_tracker_arena_words */
    size_t total;      /**< arena + sizeof(hsart_tracker_t) */
} hsart_tracker_ram_t;

/** Tracker parameters; start from hsart_tracker_config_default(). */
typedef struct hsart_tracker_config {
    hsart_describe_config_t describe; /**< the descriptor; its length becomes memory.dim */
    hsart_art_config_t memory;        /**< memory.dim 0 (default): the descriptor's length; any other
                                           value: a tracker of descriptors of that length (from
                                           hsart_tracker_descriptor only; frames get HSART_ERR_DIMENSION) */
    hsart_loop_config_t candidate;    /**< the paper's single-frame candidate */
    hsart_seq_config_t sequence;      /**< the loop decision */
    uint32_t history;                 /**< frames a loop can reach back, >= 1; default 4096 */
    uint32_t learn;                   /**< 1: learn (default); 0: recognise only, the memory never changes */
    uint32_t min_trajectory_match;    /**< unorm16, 0..65535: a loop also needs the best trajectory's
                                           trajectory_match (hsart_tracker_decision_t) at least this; 0 turns
                                           the test off; default 63438 (0.968, docs/results.md) */
    uint32_t min_recognised;          /**< frames, 0..HSART_SEQ_MAX_LENGTH: a loop that fails the
                                           trajectory test passes it all the same when at least this many of
                                           its last `length` frames are recognised (hsart_tracker_decision_t);
                                           0 turns this way off, and above the sequence's length it is never
                                           taken; default 3 (docs/results.md) */
    int32_t min_follow_score;         /**< Q8 deviations, 0..2^30: a frame that is no loop (its best_score
                                           below sequence.min_score, or both tests above failed) is a loop
                                           all the same when it lies on the path of an earlier loop
                                           (followed, hsart_tracker_decision_t): its best frame within
                                           HSART_TRACKER_FOLLOW_TOLERANCE of the frame the path predicts
                                           (hsart_tracker_t.follow), its best_score at least this and its
                                           follow_match nonzero and at least min_follow_match. So below
                                           min_score a loop may be a followed one. 0 turns following off;
                                           default 640 (2.5, docs/results.md) */
    uint32_t min_follow_match;        /**< unorm16, 0..65535: the follow_match a followed frame needs (a
                                           follow_match of 0, not measured, never follows); default 62586
                                           (0.955, docs/results.md) */
    uint32_t hold;                    /**< Q8, 0..256: a frame is held (not presented, the last kept frame's
                                           decision repeated) when the L1 distance of its descriptor to the
                                           last kept frame's is below hold / 256 of the mean distance between
                                           consecutive kept frames (HSART_TRACKER_HOLD_STAY times that while
                                           the frame before was held), once HSART_TRACKER_HOLD_WARMUP
                                           distances are in that mean (docs/contract.md 7.4); 0 holds no
                                           frame; default HSART_TRACKER_HOLD (docs/results.md) */
    uint32_t backfill;                /**< frames, 0..HSART_SEQ_MAX_LENGTH - 1: at most this many frames
                                           before a loop that starts a path it takes back as loops
                                           (backfilled, hsart_tracker_decision_t), and never more than
                                           sequence.length - 1; 0 takes none back; default
                                           HSART_TRACKER_BACKFILL (docs/results.md) */
    uint32_t keep_path;               /**< 0 or 1: 1 keeps a path whose best frame leaves it (with following
                                           on): a frame that is no loop, whose best frame lies beyond
                                           HSART_TRACKER_FOLLOW_TOLERANCE of the frame the path predicts, is
                                           a loop all the same, followed and matched to the path's own frame,
                                           when that frame stands min_follow_score out and its cell matches
                                           min_follow_match (followed, hsart_tracker_decision_t); 0 ends the
                                           path there; default HSART_TRACKER_KEEP_PATH (docs/results.md) */
} hsart_tracker_config_t;

/** The decision for one camera frame. */
typedef struct hsart_tracker_decision {
    uint32_t frame;     /**< the tracker's frame index */
    int32_t cell;       /**< the cell the frame is filed under, or HSART_ART_NO_CELL (empty memory) */
    uint8_t is_new;     /**< 1 when this frame committed the cell */
    uint8_t learned;    /**< 1 when the memory learned from this frame; 0 recognise-only or full */
    uint16_t match_q;   /**< the memory's match of that cell, unorm16 */
    hsart_loop_decision_t candidate; /**< the paper's single-frame candidate (frames are the tracker's) */
    hsart_seq_decision_t sequence;   /**< the loop decision: sequence.loop, sequence.matched_frame */
    /** unorm16: how well the cells of the last `length` frames match the cells of the best frame's
     *  trajectory at the slope v that scores best from it (the mean of hsart_art_cells_match(cell(t - i),
     *  cell(best_frame - off_v(i))) over the pairs whose frames are seen and both cells in RAM, but in a
     *  learning tracker for the pairs with a frame its full memory filed without learning, docs/
     *  contract.md 7.2; 0 without a best frame or such a pair). An absolute similarity beside the sequence score's relative one: a look-alike
     *  stretch may stand out from the other candidates, but its colours differ more from the query's than
     *  a revisited place's do. sequence.loop needs it at least config.min_trajectory_match, whose default
     *  was chosen for the default descriptor: another binning or grid has matches of another scale. */
    uint32_t trajectory_match;
    /** Frames, 0..length: of the last `length` frames u = t - i that are seen and in the history, those
     *  recognised: filed under a cell in RAM seen at least exclusion_frames (the sequence's) before u, as a
     *  loop's matched frame is before its frame. The frame a cell was seen at is the first of the two runs
     *  the single-frame candidate keeps of it (loop.h); a cell that layer has not seen (a loaded memory's or
     *  a map's until a frame resonates with it) does not count; nor does a frame filed under a cell with
     *  no run or after its latest run (a full memory's frame that resonated with no cell, filed under its
     *  best: no resonance; such frames take no part in trajectory_match either), nor a cell first seen
     *  before the history's oldest frame; a recognise-only tracker (learn 0) counts none
     *  (docs/contract.md 7.2). The memory's own
     *  evidence of a revisit, the paper's: a look-alike stretch is filed under cells new to it. Counted
     *  with a best frame only (0 otherwise), at the cost of `length` reads of the history and of the
     *  candidate layer's runs. With at least config.min_recognised of them, a loop needs no
     *  trajectory_match. */
    uint32_t recognised;
    /** unorm16: how well the newest frame's cell matches its best frame's cell, hsart_art_cells_match
     *  (cell(t), cell(best_frame)), with both cells in RAM and, in a learning tracker, both frames filed by
     *  learning (as for trajectory_match; 0 otherwise, and without a best frame); for a loop the path kept
     *  (followed, with sequence.matched_frame not best_frame: config.keep_path), its cell against the
     *  matched frame's. Where the trajectory's mean lags by `length` frames, this pair tells at once that
     *  a followed stretch has left the revisited path. */
    uint32_t follow_match;
    /** 1 when sequence.loop comes from following the path of an earlier loop (config.min_follow_score):
     *  a revisit goes on along the path it was found on, so once a frame has passed the tests the frames
     *  after it need min_follow_score and the newest pair's match only, not min_score and the tests. Every
     *  loop starts a path or restarts it at its matched frame + 1; the path goes on through frames that
     *  stand out too little or whose cell matches too little, while their best frames stay on it; it ends
     *  at a frame that is no loop and whose best frame leaves it, or that has no best frame or no cell.
     *  With config.keep_path, a frame whose best frame leaves the path is followed at the path's own
     *  frame (sequence.matched_frame, not best_frame) when that frame passes the same two thresholds:
     *  the revisit goes on where a stretch of the same run that looks alike stands out a little more.
     *  0 otherwise. */
    uint32_t followed;
    /** Frames, 0..config.backfill: the frames just before this one that its loop takes back as loops,
     *  read with hsart_tracker_backfill. The first loop of a path (a loop that is not followed, after a kept
     *  frame that was no loop) rests on a trajectory of `length` frames, so the frames before it along that
     *  trajectory revisit the place too: frame - i matched to best_frame - off_v(i) at the best slope v,
     *  for i = 1, 2, ... up to config.backfill and length - 1, while each is a kept frame seen in this
     *  sequence with no held frame after it, whose reference lies in the history, and whose pair of cells matches at least config.min_follow_match (pair_match as follow_match's,
     *  measured). 0 for every other frame. Some of those frames may be loops already (of an earlier path):
     *  a consumer that keeps its rows marks those that are not (docs/contract.md 7.2). */
    uint32_t backfilled;
    /** 1 when the frame was held (config.hold): the camera stood still since the last kept frame, whose
     *  decision this one repeats but for frame, sequence.frame and candidate.frame (this frame's), is_new,
     *  learned and backfilled (0); nothing was presented. 0 for a kept frame. */
    uint32_t held;
} hsart_tracker_decision_t;

/** A tracker; fields are public for reading (and `memory` for hsart_persist_load / hsart_journal_load). */
typedef struct hsart_tracker {
    hsart_tracker_config_t config; /**< as validated by init */
    hsart_art_t memory;            /**< the visual memory (art.h) */
    hsart_loop_t candidate;        /**< the single-frame candidate and its chain (loop.h) */
    hsart_seq_t sequence;          /**< the sequence matcher (seq.h) */
    uint16_t *descriptor; /**< in the arena: the last frame's descriptor */
    uint16_t *scores;     /**< in the arena: the match of every cell for the last frame */
    uint32_t *scratch;    /**< in the arena: describe scratch */
    size_t scratch_len;   /**< uint32_t elements at scratch */
    uint16_t *reference;  /**< in the arena: the last kept frame's descriptor (the hold's reference) */
    uint32_t *camera;     /**< in the arena: the camera frame of kept frame k at k % history */
    uint32_t frame;       /**< the next frame's index: frames seen since init or reset */
    uint32_t follow;      /**< the frame a loop's path predicts for this frame's best: the previous frame's
                               matched frame + 1 when that frame was a loop (its best frame, or the path's
                               own frame that keep_path kept), its best frame + 1 when it was on the path,
                               else 0 (no path,
                               and always 0 while config.min_follow_score is 0; kept by a snapshot) */
    uint32_t kept;        /**< the next kept frame's index: frames presented since init or reset (the
                               layers' frames; equal to frame while no frame is held) */
    uint32_t hold_frames; /**< kept frames the hold has seen, 0..HSART_TRACKER_HOLD_WINDOW + 1: 0, no reference
                               (since init, reset or a version-2 snapshot); k, k - 1 distances in hold_mean
                               (at most the window's) */
    uint32_t hold_mean;   /**< the mean L1 distance between consecutive kept frames' descriptors, 0..2^30:
                               exact up to HSART_TRACKER_HOLD_WINDOW distances, then exponential */
    uint32_t held_frames; /**< frames held since the last kept frame (0 after a kept frame) */
    uint32_t back_best;   /**< the best frame (a kept frame) of the last frame that started a path */
    uint32_t back_slope;  /**< and its best slope (Q8): hsart_tracker_backfill's matched frames */
    hsart_tracker_decision_t last; /**< the last kept frame's decision, which a held frame repeats */
    uint32_t initialized; /**< HSART_TRACKER_INITIALIZED after init */
} hsart_tracker_t;

/** Default min_trajectory_match, unorm16 (0.968): chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_MIN_TRAJECTORY_MATCH 63438u

/** Default min_recognised, frames (3 of the default 12): chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_MIN_RECOGNISED 3u

/** Default min_follow_score, Q8 deviations (2.5): chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_MIN_FOLLOW_SCORE 640

/** Default min_follow_match, unorm16 (0.955): chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_MIN_FOLLOW_MATCH 62586u

/** Default backfill, frames: chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_BACKFILL 4u

/** Default keep_path: chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_KEEP_PATH 1u

/** Frames a best frame may lie from the frame a loop's path predicts and be on the path: a view cell
 *  covers two to three frames, and the slopes move the match at most 0.25 frame a frame off 1. */
#define HSART_TRACKER_FOLLOW_TOLERANCE 2u

/** Default hold, Q8 (0.25): chosen by leaving one recording out (docs/results.md). */
#define HSART_TRACKER_HOLD 64u

/** While the frame before was held, a frame stays held below this many times the hold's threshold: a
 *  camera that stands still sees its frames through sensor noise, whose distances to the reference scatter
 *  about the threshold once the view is small (160 x 120), while a moving camera's grow until one is kept. */
#define HSART_TRACKER_HOLD_STAY 2u

/** Kept frames' distances in the hold's mean before any frame is held: a mean of fewer says little. */
#define HSART_TRACKER_HOLD_WARMUP 20u

/** Distances the hold's mean is exact over, then an exponential mean over about as many: the pace of
 *  the views where the robot is now, not along the whole route. */
#define HSART_TRACKER_HOLD_WINDOW 64u

/** hsart_tracker_t.initialized after init. */
#define HSART_TRACKER_INITIALIZED 0x48535452u /* "HSTR" */


/**
 * @brief Defaults of every part: describe (8 x 4 bins, 2 x 2, above H/2),
 *        memory (dim 0: the descriptor's, capacity 1024, vigilance 0.98), candidate, sequence (seq.h),
 *        exclusion 10 frames for both, history 4096, learning on.
 * @return the defaults
 */
HSART_API hsart_tracker_config_t hsart_tracker_config_default(void);

/**
 * @brief uint32_t words of the arena for a configuration, checked for overflow.
 * @param config the configuration
 * @param words  out: the arena's length in uint32_t words
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the describe configuration's
 *         bin and grid statuses; HSART_ERR_BIN_TABLE (describe.table565 not
 *         a table of hsart_hs_table565 for its bin counts, or any table with
 *         HSART_NO_TABLE565); HSART_ERR_DIMENSION (memory.dim above HSART_ART_MAX_DIM); HSART_ERR_CAPACITY (capacity above
 *         HSART_ART_MAX_CAPACITY or history 0); HSART_ERR_LOOP_CONFIG
 *         (sequence length); HSART_ERR_SIZE_OVERFLOW.
 */
HSART_API hsart_status_t hsart_tracker_arena_words(const hsart_tracker_config_t *config, size_t *words);

/**
 * @brief The RAM of a tracker of this configuration, buffer by buffer, in
 *        bytes (each rounded up to whole uint32_t words, as the arena holds it).
 * @param config the configuration
 * @param ram    out: the bytes of each buffer, the arena and the total
 * @return as hsart_tracker_arena_words; *ram is written on HSART_OK only.
 */
HSART_API hsart_status_t hsart_tracker_ram(const hsart_tracker_config_t *config, hsart_tracker_ram_t *ram);

/**
 * @brief Validate the configuration, carve the arena and set up every byte
 *        of state the tracker will read (an arena full of garbage is fine).
 * @param tracker    the instance
 * @param config     the configuration, copied
 * @param arena      arena_words uint32_t words, caller memory
 * @param arena_words at least hsart_tracker_arena_words()
 * @return HSART_OK; the statuses of hsart_tracker_arena_words,
 *         hsart_art_init, hsart_loop_init and hsart_seq_init;
 *         HSART_ERR_BUFFER_TOO_SMALL; HSART_ERR_LOOP_CONFIG (learn not 0 or 1, min_trajectory_match above 65535, min_recognised above HSART_SEQ_MAX_LENGTH, min_follow_score outside 0..2^30, min_follow_match above 65535, hold above 256).
 *         On error the tracker is marked uninitialized.
 */
HSART_API hsart_status_t hsart_tracker_init(hsart_tracker_t *tracker, const hsart_tracker_config_t *config, uint32_t *arena,
                                  size_t arena_words);

/**
 * @brief Forget every frame, cell and sequence; the arena stays bound.
 * @param tracker an initialized tracker
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED
 */
HSART_API hsart_status_t hsart_tracker_reset(hsart_tracker_t *tracker);

/**
 * @brief One frame from a descriptor (memory.dim elements, unorm16).
 *
 * On HSART_OK *decision is written in full and the frame counted; on error
 * nothing changes (except a memory that needs a new cell and is full,
 * which is not an error, see above).
 * @param tracker    an initialized tracker
 * @param descriptor length elements, unorm16
 * @param length     the memory's dim
 * @param decision   out: the frame's decision
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_DESCRIPTOR_LENGTH; HSART_ERR_SIZE_OVERFLOW after 2^32 - 1 frames.
 */
HSART_API hsart_status_t hsart_tracker_descriptor(hsart_tracker_t *tracker, const uint16_t *descriptor, size_t length,
                                        hsart_tracker_decision_t *decision);

/**
 * @brief One camera frame: the descriptor of image, then as hsart_tracker_descriptor.
 * @param tracker  an initialized tracker
 * @param image    the frame (any pixel format and stride of hs.h)
 * @param decision out: the frame's decision
 * @return HSART_OK; HSART_ERR_DIMENSION for a tracker of descriptors of
 *         another length; the statuses of hsart_describe (nothing changes); as
 *         hsart_tracker_descriptor.
 */
HSART_API hsart_status_t hsart_tracker_frame(hsart_tracker_t *tracker, const hsart_image_t *image,
                                   hsart_tracker_decision_t *decision);

/**
 * @brief The frames the last decision's loop takes back (backfilled), with their matched frames.
 *
 * Valid after a kept frame's decision, until the next frame: a held frame,
 * a reset, a restart or a snapshot load leaves none. The frames are the
 * camera's, newest first: frames[i - 1] = decision.frame - i, matched[i - 1]
 * the frame of the best frame's trajectory it lies against, for i = 1 ..
 * backfilled. Cost: backfilled reads of the history.
 * @param tracker  an initialized tracker
 * @param frames   out: n elements (NULL when n is 0)
 * @param matched  out: n elements (NULL when n is 0)
 * @param n        the arrays' length; length - 1 elements always suffice
 * @param count    out: the frames written, 0..length - 1
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_BUFFER_TOO_SMALL when n is below the count (*count
 *         says it, nothing written).
 */
HSART_API hsart_status_t hsart_tracker_backfill(const hsart_tracker_t *tracker, uint32_t *frames, uint32_t *matched,
                                                size_t n, size_t *count);

#ifdef __cplusplus
}
#endif

#endif /* HSART_TRACKER_H */
