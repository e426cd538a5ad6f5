/**
 * @file seq.h
 * @brief Sequence matching over the view cells: the temporal filter that
 *        turns the memory's per-frame matches into loop closures.
 *
 * The paper names perceptual aliasing as its weakness and the temporal
 * sequence of views as its next step. A single frame may resemble many
 * places; a run of frames resembles few. For the query frame t and each
 * candidate frame m (lowest <= m < t - exclusion_frames, where lowest is the
 * oldest frame still in the history), the score follows a trajectory of
 * slope v (reference frames per query frame) back from m and sums how well
 * frame t - i matched the cell that frame m - off_v(i) was filed under:
 *
 *     Q_v(t, m) = sum_{i=0}^{length-1} z_{t-i}[cell(m - off_v(i))]
 *     Q(t, m)   = max over the configured slopes v of Q_v(t, m)
 *
 * off_v(i) = floor((v * i + 128) / 256) with v in Q8, so a revisit driven
 * at another speed than the first pass (slope 0.8 to 1.25 by default)
 * still lines up. z_f[j] is the memory's match of cell j at frame f
 * (unorm16, S_j / dim), normalized across the cells of that frame: centred
 * on their mean and divided by their mean absolute deviation (local
 * contrast, as in SeqSLAM); then, when cell_mean_window > 0, centred on the
 * cell's own running mean over the earlier frames, so a cell that resembles
 * every view scores only when it matches unusually well. Terms whose query
 * frame precedes the first frame seen, or whose reference frame is older
 * than `lowest`, are 0.
 *
 * The decision carries its own scale: the n candidates' scores Q(t, m) are
 * compared with one another, not with a constant. The best candidate's
 * score is
 *
 *     best_score = (Q_best - mean(Q)) / mad(Q)
 *
 * in mean absolute deviations of that frame's candidates (Q8), and the
 * frame is a loop closure when n >= min_candidates and best_score >=
 * min_score. A tracker (tracker.h) also needs its trajectory test: how
 * alike, in absolute terms, the best stretch's cells are to the query's. With fewer than min_candidates candidates no decision is made
 * (best_frame is HSART_SEQ_NO_FRAME): a few candidates give no spread to
 * measure against. The matched frame is the centre of the peak around the
 * best candidate, not its first frame: the peak is the candidates next to
 * it whose Q is at least Q_best - (Q_best - mean) * peak_drop / 256, at
 * most `length` frames to each side, and its centre their mean frame, each
 * weighted by the square of its height above that bound. A view cell covers
 * two to three frames, so the peak is broad and its first frame lands
 * early. A lopsided peak (one that falls away steeply on one side of its
 * best, for example where a working memory's frames are away) has its
 * centre nearer its best than its middle is.
 *
 * No image and no descriptor is stored: only the cell of each frame and
 * each candidate's score (rings of `history` frames, which bound how far
 * back a loop can reach), the normalized matches of the last `length`
 * frames and each cell's mean.
 *
 * Cost per update: for each of the n candidates (history_frames -
 * exclusion_frames - 1 once the history is full) length x slopes terms;
 * 3 passes over the candidates for the mean, the deviation and the best;
 * at most 2 x length for the peak and 2 x length + 1 32-bit divisions for
 * its centre; per scored cell a normalization and a
 * centring, a division each (32-bit: the means and deviations divide by
 * long division, no 64-bit division helper). The terms are not read one by
 * one: beside the diagonal (slope 1.0) a slope's trajectory is shifted by
 * a constant over runs of terms, so each candidate's diagonal is read once
 * (length reads of a cell and of its z) and each slope adds or subtracts a
 * prefix sum of it per run (src/seq_diag.c; 12 reads and 19 additions a
 * candidate with the default slopes, instead of 60 reads). About
 * c_cand * n + c_cell * scored instructions: at the default length 12 and
 * slopes, built with -Os, whose loops are written out (src/seq_codelet.h),
 * c_cand = 301 (Cortex-M0+), 205 (Cortex-M3 and M4F), and c_cell
 * about 230 (M0+, which divides in software) or 60 (M3, M4F): 1.3 M,
 * 0.86 M and 0.86 M instructions with a full history of 4,096 frames and
 * 256 cells, counted under QEMU (examples/firmware/bench.py,
 * docs/performance.md). Other configurations the diagonals take (length
 * up to HSART_SEQ_DIAG_LENGTH, slopes whose shifts fit its sums) run the
 * plan's loops: c_cand = 671, 430 and 430 at length 12 and 5 slopes.
 * Those they do not take, more than 65,536 cells, the first length - 1
 * frames, a working memory's matcher and HSART_NO_SEQ_DIAG read the terms
 * one by one, a block of candidates at a time: 1,031, 661 and 661
 * (measured with HSART_NO_SEQ_DIAG). The values are the same on every path. On x86 with AVX2 the same
 * decomposition runs eight candidates at a time (src/seq.c): about 5 ns a
 * candidate with the default slopes instead of 90 (0.02 ms an update at
 * 4,096 frames, 0.35 ms
 * at 65,536, on the machine of docs/performance.md:
 * tools/bench/bench_cli.py --history 4096 16384 65536).
 * RAM: per frame of history 2 bytes (its cell, 16 bits up to 65,536 cells;
 * 4 above) + 4 bytes (its candidate score); per cell 2 x length + 8 bytes;
 * in hsart_seq_t the diagonals' plan and sums (hsart_seq_diag_t, 608 bytes
 * on a 32-bit target).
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
 * - Q is int32 (|Q| <= length * 32768 <= 2^21), the sum of Q8 values.
 * - mean(Q) = floor(sum Q / n) and mad(Q) = floor(sum |Q - mean| / n)
 *   (64-bit sums), mad raised to 1 when it is 0;
 *   best_score = floor((Q_best - mean) * 256 / mad), Q8, at most 2^30.
 * - sequence_score = floor(Q_best / length), Q8: the mean normalized match
 *   along the best trajectory (the score of versions before 0.3).
 * - Ties: the earliest candidate among equal Q; among slopes, the maximum.
 * - The peak's centre: over its candidates lo .. hi, each height
 *   h_m = floor((Q_m - limit + 1) * 256 / (Q_best - limit + 1)), 0 .. 256
 *   (limit = Q_best - floor((Q_best - mean) * peak_drop / 256)), weighs
 *   w_m = h_m^2; the centre is lo + floor((sum (m - lo) w_m +
 *   floor((sum w_m - 1) / 2)) / sum w_m), the weighted mean rounded to the
 *   nearest, ties to the earlier (32-bit sums). A flat peak's centre is its
 *   middle, lo + floor((hi - lo) / 2).
 */
#ifndef HSART_SEQ_H
#define HSART_SEQ_H

#include "hsart/api.h"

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
/** Most slopes searched. */
#define HSART_SEQ_MAX_SLOPES 16u
/** Steepest slope, Q8: 4 reference frames per query frame. */
#define HSART_SEQ_MAX_SLOPE 1024u
/** Q8: a score of 1.0. */
#define HSART_SEQ_ONE 256

/** Elements (int16_t) of the match buffer: length rows of cells. */
#define HSART_SEQ_ROWS_LENGTH(length, cells) ((size_t)(length) * (size_t)(cells))
/** Bytes per entry of the history ring: 2 (uint16_t) when cell indices fit 16 bits, else 4. */
#define HSART_SEQ_HISTORY_WIDTH(capacity) ((capacity) <= 65536u ? 2u : 4u)
/** uint32_t words of the history ring of history_frames entries, for a memory of capacity cells. */
#define HSART_SEQ_HISTORY_WORDS(capacity, history_frames) \
    ((capacity) <= 65536u ? ((size_t)(history_frames) + 1u) / 2u : (size_t)(history_frames))
/** hsart_seq_config_default()'s length, for arrays sized at build time. */
#define HSART_SEQ_DEFAULT_LENGTH 12u
/** Longest cell_mean_window. */
#define HSART_SEQ_MAX_CELL_MEAN_WINDOW 65535u

/** Longest sequence the diagonal scorer takes (seq_diag.c; longer ones are scored term by term, the same values). */
#define HSART_SEQ_DIAG_LENGTH 16u
/** Prefix sums the diagonal scorer keeps: 2 x (largest - smallest shift + 1) x (prefix lengths read) at most. */
#define HSART_SEQ_DIAG_SUMS 96u
/** Prefix sums the slopes of the diagonal scorer's plan read, added or subtracted, all slopes together. */
#define HSART_SEQ_DIAG_TERMS 40u

/** One row of normalized matches as the diagonal scorer reads it (private, hsart_seq_diag_t). */
typedef struct hsart_seq_diag_row {
    const int16_t *z; /**< the row of z of frame t - i */
    uint32_t scored;  /**< its scored cells */
} hsart_seq_diag_row_t;

/**
 * The diagonal scorer's plan and working sums (src/seq_diag.c), part of hsart_seq_t: derived from the
 * configuration by hsart_seq_init, rewritten by each update. Private: read nothing here.
 */
typedef struct hsart_seq_diag {
    uint8_t usable;   /**< 1 when the configuration fits the plan's bounds */
    uint8_t width;    /**< shifts: largest - smallest + 1 */
    uint8_t dmax;     /**< largest shift (>= 0) */
    uint8_t kept;     /**< prefix lengths the slopes read */
    uint8_t length;   /**< the configuration's */
    uint8_t codelet;  /**< 1 when the plan is src/seq_codelet.h's, written out (the default configuration) */
    uint8_t kept_at[HSART_SEQ_DIAG_LENGTH]; /**< per term i: 1 when the prefix sum up to it (P_{i+1}) is kept */
    uint8_t adds[HSART_SEQ_MAX_SLOPES];   /**< per slope: prefix sums it adds */
    uint8_t subs[HSART_SEQ_MAX_SLOPES];   /**< per slope: prefix sums it subtracts */
    uint8_t at[HSART_SEQ_DIAG_TERMS];     /**< per slope, its adds then its subs: where the sum is, from the
                                               newest diagonal's row: (width - shift + smallest) x kept + index */
    hsart_seq_diag_row_t row_of[HSART_SEQ_DIAG_LENGTH]; /**< per update: the rows of frames t - i */
    int32_t sums[HSART_SEQ_DIAG_SUMS];            /**< per update: the last `width` diagonals' prefix sums, twice */
} hsart_seq_diag_t;

/** The running mean of one cell's normalized matches (caller buffer, one per cell). */
typedef struct hsart_seq_cell {
    int32_t mean;    /**< Q16 */
    uint32_t frames; /**< frames in the mean, at most cell_mean_window */
} hsart_seq_cell_t;

/** Sequence-matcher parameters; start from hsart_seq_config_default(). */
typedef struct hsart_seq_config {
    uint32_t length;           /**< frames per sequence, 1..HSART_SEQ_MAX_LENGTH; default 12 */
    uint32_t exclusion_frames; /**< a matched frame must be < t - exclusion_frames, <= 2^31; default 10 */
    int32_t min_score;         /**< Q8, in mean absolute deviations of the frame's candidates; default 832 (3.25) */
    uint32_t cell_mean_window; /**< frames in each cell's mean, 0 (no centring) .. 65535; default 256 */
    uint32_t min_candidates;   /**< candidates a decision needs, 2 .. 2^31; default 22 */
    uint32_t peak_drop;        /**< Q8 fraction of Q_best - mean that bounds the peak, 0..256; default 26 (0.1) */
    uint32_t slope_count;      /**< slopes searched, 1..HSART_SEQ_MAX_SLOPES; default 5 */
    uint16_t slopes[HSART_SEQ_MAX_SLOPES]; /**< Q8 reference frames per query frame, 1..HSART_SEQ_MAX_SLOPE;
                                                default 205 228 256 288 320 (0.8 .. 1.25) */
} hsart_seq_config_t;

/** A matcher instance; fields are public for reading only. */
typedef struct hsart_seq {
    hsart_seq_config_t config; /**< as validated by init */
    int16_t *rows;      /**< caller buffer, length x capacity: z of every cell for the last length frames (ring) */
    hsart_seq_cell_t *cell_means; /**< caller buffer, capacity elements */
    uint32_t capacity;  /**< cells per row: at least the memory's capacity */
    uint32_t cells_seen; /**< cells whose mean is in use (the others are set up when they first appear) */
    uint32_t *history;  /**< caller buffer, HSART_SEQ_HISTORY_WORDS(capacity, history_frames) words: the cell
                             of each frame (ring by frame index), history_width bytes each */
    uint32_t history_width; /**< HSART_SEQ_HISTORY_WIDTH(capacity): 2 (uint16_t entries) or 4 (uint32_t) */
    int32_t *candidate_scores; /**< caller buffer, history_frames elements: Q of each candidate of the last update */
    uint32_t history_frames; /**< frames kept: loops reach at most this many frames back */
    int32_t candidate_mean; /**< the last decision's mean of Q over its candidates (scratch, as candidate_scores) */
    int32_t candidate_mad;  /**< and their mean absolute deviation, >= 1: any candidate's score (seq_internal.h) */
    uint32_t scored[HSART_SEQ_MAX_LENGTH]; /**< cells present in each row (later cells read as 0) */
    uint32_t start;     /**< frame index of the first frame seen */
    uint32_t next;      /**< frame index expected next; start + frames seen */
    uint32_t seen;      /**< frames seen, saturating at UINT32_MAX */
    uint32_t initialized; /**< HSART_SEQ_INITIALIZED after init */
    /** The scoring of query frame t's n candidates into out, set by a working memory (wm.h: the terms of
     *  frames whose cell is away imputed) and NULL otherwise (every plain matcher): through a pointer, so
     *  that a firmware without a working memory links none of it. */
    void (*score_candidates)(const struct hsart_seq *seq, uint32_t t, uint32_t n, int32_t *out);
    hsart_seq_diag_t diag; /**< private: the diagonal scorer's plan and sums (src/seq_diag.c) */
} hsart_seq_t;

/** hsart_seq_t.initialized after init. */
#define HSART_SEQ_INITIALIZED 0x48535352u /* "HSSR" */
/** A frame index that means "none". */
#define HSART_SEQ_NO_FRAME UINT32_MAX

/** The decision for one frame. */
typedef struct hsart_seq_decision {
    uint32_t frame;         /**< the query frame */
    uint32_t best_frame;    /**< the centre of the best peak (its frames weighted by the square of their
                                 height), or HSART_SEQ_NO_FRAME with fewer than min_candidates candidates */
    int32_t best_score;     /**< (Q_best - mean) / mad, Q8 (INT32_MIN without a best frame) */
    int32_t sequence_score; /**< floor(Q_best / length), Q8 (INT32_MIN without a best frame) */
    uint32_t candidates;    /**< candidates compared: frames in [lowest, t - exclusion_frames) */
    bool loop;              /**< best_frame exists and best_score >= min_score */
    uint32_t matched_frame; /**< best_frame when loop, else HSART_SEQ_NO_FRAME */
} hsart_seq_decision_t;

/**
 * @brief length 12, exclusion 10 frames, min_score 3.25 (Q8 832),
 *        cell_mean_window 256, min_candidates 22, peak_drop 0.1 (Q8 26),
 *        slopes 0.8, 0.89, 1.0, 1.125, 1.25 (Q8 205 228 256 288 320).
 * @return the defaults
 */
HSART_API hsart_seq_config_t hsart_seq_config_default(void);

/**
 * @brief Bind the caller's buffers and validate the configuration. Every
 *        buffer comes with its length in elements, as in every init of
 *        hsart; nothing is read from a buffer before it is written.
 * @param seq      the instance (zeroed on error)
 * @param config   the parameters, copied
 * @param capacity cells per row: at least the memory's capacity
 * @param history_frames frames kept, >= 1: loops reach at most this far back
 * @param rows     HSART_SEQ_ROWS_LENGTH(length, capacity) elements
 * @param rows_len elements at rows
 * @param cell_means capacity elements (written as cells appear)
 * @param cell_means_len elements at cell_means
 * @param history  HSART_SEQ_HISTORY_WORDS(capacity, history_frames) words
 * @param history_words words at history
 * @param candidate_scores history_frames elements (scratch of each update)
 * @param candidate_scores_len elements at candidate_scores
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_LOOP_CONFIG (length,
 *         slope_count, a slope, min_candidates or peak_drop out of range,
 *         exclusion above 2^31, cell_mean_window above
 *         HSART_SEQ_MAX_CELL_MEAN_WINDOW); HSART_ERR_CAPACITY
 *         (capacity above HSART_ART_MAX_CAPACITY, or history_frames 0);
 *         HSART_ERR_BUFFER_TOO_SMALL; HSART_ERR_SIZE_OVERFLOW. On error
 *         seq is zeroed (not initialized).
 */
HSART_API hsart_status_t hsart_seq_init(hsart_seq_t *seq, const hsart_seq_config_t *config, uint32_t capacity,
                                        uint32_t history_frames, int16_t *rows, size_t rows_len,
                                        hsart_seq_cell_t *cell_means, size_t cell_means_len, uint32_t *history,
                                        size_t history_words, int32_t *candidate_scores,
                                        size_t candidate_scores_len);

/**
 * @brief Forget every frame and every cell's mean.
 * @param seq an initialized instance
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED
 */
HSART_API hsart_status_t hsart_seq_reset(hsart_seq_t *seq);

/**
 * @brief Decide for one frame presented with learning.
 *
 * @param seq    an initialized instance
 * @param result the memory's result for this frame (from
 *               hsart_art_present_scores with learning)
 * @param scores the match of every cell for this frame, as that call wrote
 *               them: scored elements (the memory's count after it)
 * @param scored elements at scores: the memory's count after the call
 * @param decision out: this frame's decision, written in full on HSART_OK
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_CAPACITY (a cell or scored beyond the capacity, or
 *         the cell not below scored); HSART_ERR_SIZE_OVERFLOW at frame
 *         2^32 - 1 (the next index would wrap);
 *         HSART_ERR_FRAME_ORDER when frames are not consecutive (the
 *         result's frame must follow the previous one); HSART_ERR_NO_CELL
 *         when result->cell is HSART_ART_NO_CELL (a recognise-only result:
 *         hsart_tracker_t files such frames under their best cell).
 */
HSART_API hsart_status_t hsart_seq_update(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                uint32_t scored, hsart_seq_decision_t *decision);

#ifdef __cplusplus
}
#endif

#endif /* HSART_SEQ_H */
