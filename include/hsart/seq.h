/**
 * @file seq.h
 * @brief Sequence matching over the view cells: the temporal filter that
 *        turns the memory's per-frame matches into loop closures.
 *
 * The paper names perceptual aliasing as its weakness and the temporal
 * sequence of views as its next step. A single frame may resemble many
 * places; a run of frames resembles few. For the query frame t and each
 * earlier frame m (m < t - exclusion_frames), the score sums, over the last
 * `length` frames, how well frame t - i matched the cell that frame m - i
 * was filed under:
 *
 *     Q(t, m) = sum_{i=0}^{length-1} z_{t-i}[cell(m - i)]
 *
 * where z_f[j] is the memory's match of cell j at frame f (unorm16,
 * S_j / dim), normalized across the cells of that frame: centred on their
 * mean and divided by their mean absolute deviation (local contrast, as in
 * SeqSLAM; a frame that matches every cell alike contributes little), then
 * centred on the cell's own mean: z_f[j] - mean_j, where mean_j is the mean
 * of cell j's normalized matches over the frames before f (at most
 * cell_mean_window of them). A cell that resembles every view (a generic
 * stretch of road, the paper's perceptual aliasing) is scored against its
 * usual match, so only an unusually good match counts. The best m is the
 * loop candidate; it is a loop closure when its mean score Q / length
 * reaches min_score. Terms before the first frame are 0.
 *
 * No image and no descriptor is stored: only the cell of each frame (a
 * ring of `history` frames, which bounds how far back a loop can reach),
 * the normalized matches of the last `length` frames and each cell's mean.
 * Each update costs about history x length additions (the candidates times
 * the sequence) and one division per cell.
 *
 * Formats
 * - z values are int16 in Q8 (z * 256), clamped to [-32768, 32767]:
 *   z = ((s - mean) * 256) / max(mad, 1), s and mean unorm16, mad >= 0;
 *   the product fits int32 (|s - mean| * 256 < 2^24); division truncates
 *   toward zero.
 * - Cell means are int32 in Q16 (mean * 65536): before the first use of a
 *   cell its mean is 0 and its count of frames 0; each frame, with
 *   n = min(count + 1, cell_mean_window), the count becomes n and
 *   mean += (z * 256 - mean) / n (truncating): the exact running mean up
 *   to the window, then an exponential mean over about that many frames.
 *   The centred value z - floor(mean / 256) is clamped to int16.
 * - Q is int32 (length * 32767 < 2^21); the reported score is
 *   floor(Q / length), rounded toward minus infinity, also Q8.
 */
#ifndef HSART_SEQ_H
#define HSART_SEQ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest sequence. */
#define HSART_SEQ_MAX_LENGTH 64u
/** Q8: a score of 1.0 (one mean absolute deviation above the mean). */
#define HSART_SEQ_ONE 256

/** Elements (int16_t) of the match buffer: length rows of cells. */
#define HSART_SEQ_ROWS_LENGTH(length, cells) ((size_t)(length) * (size_t)(cells))
/** Longest cell_mean_window. */
#define HSART_SEQ_MAX_CELL_MEAN_WINDOW 65535u

/** The running mean of one cell's normalized matches (caller buffer, one per cell). */
typedef struct hsart_seq_cell {
    int32_t mean;    /**< Q16 */
    uint32_t frames; /**< frames in the mean, at most cell_mean_window */
} hsart_seq_cell_t;

/** Sequence-matcher parameters; start from hsart_seq_config_default(). */
typedef struct hsart_seq_config {
    uint32_t length;           /**< frames per sequence, 1..HSART_SEQ_MAX_LENGTH; default 12 */
    uint32_t exclusion_frames; /**< a matched frame must be < t - exclusion_frames, <= 2^31; default 10 */
    int32_t min_score;         /**< Q8; a loop when the mean score reaches it; default 512 (2.0) */
    uint32_t cell_mean_window; /**< frames in each cell's mean, 0 (no centring) .. 65535; default 256 */
} hsart_seq_config_t;

/** A matcher instance; fields are public for reading only. */
typedef struct hsart_seq {
    hsart_seq_config_t config;
    int16_t *rows;      /**< caller buffer, length x cells: z of every cell for the last length frames (ring) */
    hsart_seq_cell_t *cell_means; /**< caller buffer, cells elements */
    uint32_t cells;     /**< elements per row: at least the memory's capacity */
    uint32_t cells_seen; /**< cells whose mean is in use (the others are set up when they first appear) */
    uint32_t *history;  /**< caller buffer, `frames` elements: the cell of each frame (ring by frame index) */
    uint32_t frames;    /**< history length: loops reach at most this many frames back */
    uint32_t scored[HSART_SEQ_MAX_LENGTH]; /**< cells present in each row (later cells read as 0) */
    uint32_t start;     /**< frame index of the first frame seen */
    uint32_t next;      /**< frame index expected next; start + frames seen */
    uint32_t seen;      /**< frames seen, saturating at UINT32_MAX */
    uint32_t initialized; /**< HSART_SEQ_INITIALIZED after init */
} hsart_seq_t;

#define HSART_SEQ_INITIALIZED 0x48535351u /* "HSSQ" */
/** A frame index that means "none". */
#define HSART_SEQ_NO_FRAME UINT32_MAX

/** The decision for one frame. */
typedef struct hsart_seq_decision {
    uint32_t frame;         /**< the query frame */
    uint32_t best_frame;    /**< the best-scoring earlier frame, or HSART_SEQ_NO_FRAME when none is old enough */
    int32_t best_score;     /**< its mean score, Q8 (INT32_MIN when none) */
    bool loop;              /**< best_score >= min_score */
    uint32_t matched_frame; /**< best_frame when loop, else HSART_SEQ_NO_FRAME */
} hsart_seq_decision_t;

/** @brief length 12, exclusion 10 frames, min_score 2.0 (Q8 512), cell_mean_window 256. */
hsart_seq_config_t hsart_seq_config_default(void);

/**
 * @brief Bind the caller's buffers and validate the configuration.
 * @param rows     HSART_SEQ_ROWS_LENGTH(length, cells) elements
 * @param cell_means cells elements (written as cells appear; never read before)
 * @param cell_means_len its length, >= cells
 * @param cells    cells per row: at least the memory's capacity
 * @param history  frames elements
 * @param frames   history length, >= 1
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_LOOP_CONFIG (length 0
 *         or above the maximum, exclusion above 2^31, cell_mean_window above
 *         HSART_SEQ_MAX_CELL_MEAN_WINDOW); HSART_ERR_CAPACITY
 *         (cells above HSART_ART_MAX_CAPACITY, or frames 0);
 *         HSART_ERR_BUFFER_TOO_SMALL; HSART_ERR_SIZE_OVERFLOW.
 */
hsart_status_t hsart_seq_init(hsart_seq_t *seq, const hsart_seq_config_t *config, int16_t *rows, size_t rows_len,
                              hsart_seq_cell_t *cell_means, size_t cell_means_len, uint32_t cells,
                              uint32_t *history, uint32_t frames);

/** @brief Forget every frame and every cell's mean. */
hsart_status_t hsart_seq_reset(hsart_seq_t *seq);

/**
 * @brief Decide for one frame presented with learning.
 *
 * @param result the memory's result for this frame (from
 *               hsart_art_present_scores with learning)
 * @param scores the match of every cell for this frame, as that call wrote
 *               them: scored elements (the memory's count after it)
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_CAPACITY (a cell or scored beyond cells);
 *         HSART_ERR_LOOP_CONFIG when frames are not consecutive (the
 *         result's frame must follow the previous one); HSART_ERR_DESCRIPTOR_LENGTH
 *         when result->cell is HSART_ART_NO_CELL (a recognise-only result).
 */
hsart_status_t hsart_seq_update(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                uint32_t scored, hsart_seq_decision_t *decision);

#ifdef __cplusplus
}
#endif

#endif /* HSART_SEQ_H */
