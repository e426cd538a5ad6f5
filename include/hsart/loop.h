/**
 * @file loop.h
 * @brief Single-frame loop candidates (the paper's method) and a simple
 *        consistency-chain filter over them.
 *
 * The stronger temporal filter is sequence matching (seq.h); this layer
 * still gives every frame its single-frame candidate, and the chain filter
 * below is kept as a baseline.
 *
 * Per frame, the memory (art.h) names a view cell. This layer turns that
 * into a decision: nothing, or a loop closure with an earlier matched frame
 * and a score. Integer only, bounded state, no allocation.
 *
 * Which earlier frame? A view cell stays active over a run of consecutive
 * frames (gaps of at most exclusion_frames). When a cell starts a new run
 * after an earlier one, the place is revisited; assuming the robot passes at
 * a similar speed, frame t of the new run matches
 *     matched = min(old_last, old_first + (t - run_first))
 * in the cell's previous run [old_first, old_last]. This is the
 * single-frame candidate: the paper's re-activation of a view cell.
 *
 * Temporal consistency (against perceptual aliasing): a candidate becomes a
 * loop closure only when it ends a chain of `consistency` candidates, each
 * at most max_gap frames after the one before (max_gap 1: consecutive
 * frames), whose matched frames advance together with the query frames:
 * |(m_b - m_a) - (t_b - t_a)| <= tolerance for each link. Every frame
 * of a revisit that keeps the chain reports its loop, not only the first.
 * consistency = 1 is the single-frame method.
 */
#ifndef HSART_LOOP_H
#define HSART_LOOP_H

#include "hsart/api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest consistency window (the candidates kept inside hsart_loop_t). */
#define HSART_LOOP_MAX_CONSISTENCY 32u
/** A frame index that means "none". */
#define HSART_LOOP_NO_FRAME UINT32_MAX

/** Loop-detector parameters; start from hsart_loop_config_default(). */
typedef struct hsart_loop_config {
    uint32_t exclusion_frames; /**< a matched frame must be < t - exclusion_frames; also the largest gap within a run. Default 10 */
    uint32_t consistency;      /**< k, 1..HSART_LOOP_MAX_CONSISTENCY consecutive consistent candidates; default 3 */
    uint32_t tolerance;        /**< frames of slack in |(m_t - m_{t-1}) - 1|, 0..1000; default 2 */
    uint16_t min_match;        /**< unorm16; candidates whose memory match is below are dropped; default 0 */
    uint32_t max_gap;          /**< 1..1000: the chain continues from a candidate at most max_gap frames back; default 1 (consecutive) */
} hsart_loop_config_t;

/** Per-cell run bookkeeping, one per memory cell, in caller memory. 16 bytes. */
typedef struct hsart_loop_cell {
    uint32_t run_first; /**< first frame of the cell's latest run */
    uint32_t run_last;  /**< last frame of the cell's latest run */
    uint32_t old_first; /**< first frame of the run before it, or HSART_LOOP_NO_FRAME */
    uint32_t old_last;  /**< last frame of the run before it, or HSART_LOOP_NO_FRAME */
} hsart_loop_cell_t;

/** One single-frame candidate. */
typedef struct hsart_loop_candidate {
    uint32_t frame;   /**< query frame */
    uint32_t matched; /**< matched earlier frame */
    uint16_t score;   /**< the memory's match, unorm16 */
} hsart_loop_candidate_t;

/** A detector instance; fields are public for reading only. */
typedef struct hsart_loop {
    hsart_loop_config_t config; /**< as validated by init */
    hsart_loop_cell_t *cells; /**< caller buffer of `capacity` elements */
    uint32_t capacity;        /**< cells that can be tracked: at least the memory's capacity */
    hsart_loop_candidate_t chain[HSART_LOOP_MAX_CONSISTENCY]; /**< ring of the latest consistent candidates */
    uint32_t chain_length;    /**< consistent candidates ending at the latest frame, saturating at consistency */
    uint32_t chain_head;      /**< ring index of the latest candidate */
    uint32_t last_frame;      /**< latest frame seen, or HSART_LOOP_NO_FRAME */
    uint32_t initialized;     /**< HSART_LOOP_INITIALIZED after init */
} hsart_loop_t;

/** hsart_loop_t.initialized after init. */
#define HSART_LOOP_INITIALIZED 0x48534C50u /* "HSLP" */

/** The decision for one frame. */
typedef struct hsart_loop_decision {
    uint32_t frame;         /**< the query frame */
    bool candidate;         /**< a single-frame candidate exists (the paper's detection) */
    uint32_t candidate_frame; /**< its matched frame, or HSART_LOOP_NO_FRAME */
    uint16_t candidate_score; /**< its score (the memory's match), unorm16 */
    bool loop;              /**< accepted by the temporal-consistency filter */
    uint32_t matched_frame; /**< the loop's matched frame, or HSART_LOOP_NO_FRAME */
    uint16_t score;         /**< mean candidate score over the consistency window (rounded down), unorm16 */
} hsart_loop_decision_t;

/** @brief exclusion 10 frames, consistency 3, tolerance 2, min_match 0. @return the defaults */
HSART_API hsart_loop_config_t hsart_loop_config_default(void);

/**
 * @brief Bind a cell buffer and validate the configuration.
 * @param loop     the instance (zeroed on error)
 * @param config   the parameters, copied
 * @param capacity cells that can be tracked: at least the memory's capacity
 * @param cells    capacity elements, caller memory (NULL only when capacity is 0);
 *                 init writes every element (no cell has a run yet), so a
 *                 memory loaded from a blob starts with clean bookkeeping
 * @return HSART_OK, HSART_ERR_NULL_POINTER, HSART_ERR_LOOP_CONFIG
 *         (consistency 0 or above the maximum, tolerance above 1000,
 *         exclusion_frames above 2^31, max_gap 0 or above 1000), HSART_ERR_CAPACITY (above
 *         HSART_ART_MAX_CAPACITY).
 */
HSART_API hsart_status_t hsart_loop_init(hsart_loop_t *loop, const hsart_loop_config_t *config, hsart_loop_cell_t *cells,
                               uint32_t capacity);


/**
 * @brief Forget the chain and every cell's runs (writes all capacity cells).
 * @param loop an initialized instance
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED
 */
HSART_API hsart_status_t hsart_loop_reset(hsart_loop_t *loop);

/**
 * @brief Decide for one frame, from the memory's result of a learning presentation.
 *
 * Call once per frame, in order, with the hsart_art_result_t of
 * hsart_art_present(..., learn = true, ...). A result without a cell (a
 * full memory, recognise-only) gives no candidate and breaks the chain.
 *
 * @param loop     an initialized instance
 * @param result   the memory's result for this frame
 * @param decision out: this frame's decision, written in full on HSART_OK
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_CAPACITY when result->cell >= capacity;
 *         HSART_ERR_FRAME_ORDER when the frame does not advance.
 *         On error nothing changes.
 */
HSART_API hsart_status_t hsart_loop_update(hsart_loop_t *loop, const hsart_art_result_t *result,
                                 hsart_loop_decision_t *decision);

#ifdef __cplusplus
}
#endif

#endif /* HSART_LOOP_H */
