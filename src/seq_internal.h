/* The sequence matcher's history ring, shared by seq.c and snapshot.c. */
#ifndef HSART_SEQ_INTERNAL_H
#define HSART_SEQ_INTERNAL_H

#include <stdint.h>

#include "hsart/seq.h"

/* The matcher's default exclusion_frames, which the tracker's default gives its candidate layer too. */
#define HSART_SEQ_DEFAULT_EXCLUSION 10u

/* The initializer of the matcher's default configuration (hsart_seq_config_default, and the tracker's default,
 * which holds it): min_score 3.25 mean absolute deviations above the candidates' mean (docs/results.md),
 * peak_drop 0.1, slopes 0.8 .. 1.25. */
#define HSART_SEQ_CONFIG_DEFAULTS                                                                                \
    {                                                                                                            \
        .length = HSART_SEQ_DEFAULT_LENGTH, .exclusion_frames = HSART_SEQ_DEFAULT_EXCLUSION,                     \
        .min_score = 832, .cell_mean_window = 256, .min_candidates = 22, .peak_drop = 26, .slope_count = 5,      \
        .slopes = {205, 228, 256, 288, 320}                                                                      \
    }

/* The end of hsart_seq_init for a zeroed seq whose buffers the caller has checked (non-NULL, at least their
 * lengths for this configuration, capacity and history_frames), with capacity at most HSART_ART_MAX_CAPACITY
 * and history_frames nonzero: HSART_ERR_LOOP_CONFIG or HSART_ERR_SIZE_OVERFLOW (*seq untouched), as
 * hsart_seq_init, or HSART_OK with *seq bound. hsart_tracker_bind calls it, its plan having made those checks. */
hsart_status_t hsart_seq_bind(hsart_seq_t *seq, const hsart_seq_config_t *config, uint32_t capacity,
                              uint32_t history_frames, int16_t *rows, hsart_seq_cell_t *cell_means, uint32_t *history,
                              int32_t *candidate_scores);

/* hsart_seq_update after its checks of the instance (non-NULL arguments, scores too when scored > 0; seq bound
 * by hsart_seq_init or hsart_seq_bind, its configuration as they accepted it): its checks of the frame, then
 * the update, with hsart_seq_update's statuses. hsart_tracker_descriptor calls it for its own matcher, which its
 * init bound and nothing but a load of a snapshot (checked) changes. */
hsart_status_t hsart_seq_advance(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                 uint32_t scored, hsart_seq_decision_t *decision);

/* The cell of the frame in slot h of the ring: uint16_t or uint32_t entries (seq.h). */
static inline uint32_t hsart_seq_history_get(const hsart_seq_t *seq, uint32_t h)
{
    return seq->history_width == 2u ? ((const uint16_t *)(const void *)seq->history)[h] : seq->history[h];
}

/* cell < capacity, which fits the entries. */
static inline void hsart_seq_history_set(hsart_seq_t *seq, uint32_t h, uint32_t cell)
{
    if (seq->history_width == 2u) {
        ((uint16_t *)(void *)seq->history)[h] = (uint16_t)cell;
    } else {
        seq->history[h] = cell;
    }
}

/* Bound of a cell's running mean match (hsart_seq_cell_t.mean, Q16): a mean of values |z * 256| <= 2^23
 * stays within +-2^23 (seq.h, Formats). seq.c clamps to it; a working memory's record is checked against it. */
#define HSART_SEQ_CELL_MEAN_MAX (1 << 23)

/* off_v(i) = floor((v * i + 128) / 256): the reference frames slope v (Q8) steps back at term i (seq.h). */
static inline uint32_t hsart_seq_off(uint32_t slope, uint32_t i)
{
    return (slope * i + 128u) >> 8;
}

/* floor(a / b) for b > 0, toward minus infinity: C99's quotient toward zero, less 1 when the remainder is
 * negative (a < 0, not a multiple of b). One division (__aeabi_idivmod gives both on Cortex-M0). */
static inline int32_t hsart_seq_floor_div(int32_t a, int32_t b)
{
    return a / b - (a % b < 0);
}

/* Frames still in the history after an update: min(seen, history_frames); they are [t + 1 - reach, t]
 * for the frame t just filed (docs/contract.md 6.3, `lowest`). */
static inline uint32_t hsart_seq_reach(const hsart_seq_t *seq)
{
    return seq->seen < seq->history_frames ? seq->seen : seq->history_frames;
}

/* The candidates of frame t, whose history's oldest frame is lowest: the frames [lowest, t - exclusion_frames),
 * max(0, t - lowest - exclusion_frames) of them (docs/contract.md 6.3, `n_c`). */
static inline uint32_t hsart_seq_candidate_count(const hsart_seq_t *seq, uint32_t t, uint32_t lowest)
{
    return t - lowest > seq->config.exclusion_frames ? t - lowest - seq->config.exclusion_frames : 0u;
}

/* The history entry of a frame whose cell is away (wm.h): the capacity, which no row ever scores. */
static inline uint32_t hsart_seq_away_mark(const hsart_seq_t *seq)
{
    return seq->capacity;
}

/*
 * 1 when every row of normalized matches holds 0 for the cells its frame did not score (from its scored
 * count to the capacity: seq.c's normalize writes them, snapshot.c restores them), so that the plain
 * matcher's inner loop adds a row's value for any cell below the capacity without testing it against the
 * row's count: 7 instructions an entry instead of 10 on a Cortex-M3. 0 on ARMv6-M (Cortex-M0, M0+),
 * whose core keeps the test, for its 8 KiB goal with the size options (tools/footprint.py): the zeroing
 * costs more code there than the test. The same values either way.
 */
#if defined(__ARM_ARCH_6M__)
#define HSART_SEQ_ZERO_TAILS 0
#else
#define HSART_SEQ_ZERO_TAILS 1
#endif

/* What hsart_seq_add_terms16 reads of a row: with HSART_SEQ_ZERO_TAILS its z alone (it tests no cell), without
 * its z and its scored cells; by pointer, so that the call has four arguments, all in registers (none on the
 * stack of the plain matcher's deepest frame, seq_block.h). */
#if HSART_SEQ_ZERO_TAILS
typedef int16_t hsart_seq_terms_row_t;
#else
typedef hsart_seq_diag_row_t hsart_seq_terms_row_t;
#endif

/* sum[j] += z[cell] for the 16-bit history entries cell = at[j] of sum[0 .. stop - sum), sum < stop, where
 * cell < scored (with HSART_SEQ_ZERO_TAILS, for every cell below the capacity), z and scored those of the row:
 * the inner loop of a plain matcher's scores (seq_block.h), over entries that do not wrap. Out of line
 * (seq.c). */
void hsart_seq_add_terms16(int32_t *sum, const int32_t *stop, const uint16_t *at, const hsart_seq_terms_row_t *row);

/* Q(t, m) over the slopes from_slope .. to_slope - 1 (from_slope < to_slope <= slope_count) of the n candidates
 * m0 .. m0 + n - 1 of the last update (frame t = next - 1, whose history's oldest frame is lowest: lowest <= m0,
 * m0 + n <= t) into out, the terms of frames away counted 0: the plain matcher's, term by term (seq_block.h,
 * seq.c), for hsart_seq_update and hsart_seq_best_slope. */
void hsart_seq_plain_scores(const hsart_seq_t *seq, uint32_t m0, uint32_t n, uint32_t from_slope, uint32_t to_slope,
                            int32_t *out);

/* The index in config.slopes of the slope whose trajectory from candidate m scores best for the last
 * update's frame t = next - 1 (Q_v(t, m) of docs/contract.md 6.3, the terms of frames away counted 0; ties:
 * the first), for frames lowest <= m < t of that update. length x slope_count terms. */
uint32_t hsart_seq_best_slope(const hsart_seq_t *seq, uint32_t m);

/* Of the candidates of the last update (frame t, which made a decision) in frames [from, to] whose own
 * frame's cell is not away, the one with the largest Q (ties: the earliest) into *frame, and its score against
 * every candidate as decide scores the best: floor((Q - mean) * 256 / mad), Q8 deviations. INT32_MIN, *frame
 * unchanged, when there is none. At most to - from + 1 reads. */
int32_t hsart_seq_path_frame(const hsart_seq_t *seq, uint32_t t, uint32_t from, uint32_t to, uint32_t *frame);

/* The diagonal scorer's plan from seq->config (seq_diag.c): seq->diag.usable is 1 when the configuration
 * fits its bounds (seq.h, HSART_SEQ_DIAG_*). */
void hsart_seq_diag_plan(hsart_seq_t *seq);

/* Q(t, m) of the n candidates from lowest (history slot slot_m; reach frames in the history; the row of
 * frame t at slot) into seq->candidate_scores, for a plain matcher with 16-bit history entries, a usable plan and length
 * rows: t - start >= length - 1 (seq_diag.c). The same values as seq_block.h's. */
void hsart_seq_diag_scores(hsart_seq_t *seq, uint32_t n, uint32_t reach, uint32_t slot, uint32_t slot_m);

/* A working memory's hsart_seq_t.score_candidates (seq_away.c): the n candidates' Q with the terms of frames
 * away imputed (docs/contract.md section 7.3). */
void hsart_seq_scores_away(const hsart_seq_t *seq, uint32_t t, uint32_t n, int32_t *out);

#endif /* HSART_SEQ_INTERNAL_H */
