/* seq.c: the sequence score against a direct computation, the history ring, ties, bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../src/seq_internal.h" /* private: the history ring, a working memory's scoring */
#include "hsart/seq.h"
#include "trajectory_ref.h"

enum { CELLS = 6, FRAMES = 80, LEN = 5 };

static int16_t rows[HSART_SEQ_ROWS_LENGTH(HSART_SEQ_MAX_LENGTH, CELLS)];
static hsart_seq_cell_t means[CELLS];
static uint32_t history[FRAMES];
static int32_t candidates[FRAMES];
/* A matcher for more cells than 16 bits index: its history ring holds uint32_t entries. */
enum { WIDE = 65537, WIDE_LEN = 8 };
static int16_t wide_rows[HSART_SEQ_ROWS_LENGTH(WIDE_LEN, WIDE)];
static hsart_seq_cell_t wide_means[WIDE];

/* The whole run, kept in full, for the direct computation. */
static uint16_t all_scores[FRAMES][CELLS];
static uint32_t all_scored[FRAMES], all_cells[FRAMES];
/* Frames whose cell is away (a working memory's history entries, wm.h): 1 from the frame they left on. */
static uint8_t all_away[FRAMES];

static uint32_t rnd(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static hsart_art_result_t result_at(uint32_t frame, uint32_t cell)
{
    hsart_art_result_t r;
    memset(&r, 0, sizeof r);
    r.frame = frame;
    r.cell = (int32_t)cell;
    return r;
}

/* z of cell c at frame f, straight from seq.h's definition. */
static int32_t z_of(uint32_t f, uint32_t c)
{
    uint32_t n = all_scored[f], j;
    int64_t sum = 0, dev = 0, mean, mad, z;
    if (c >= n) {
        return 0;
    }
    for (j = 0; j < n; j++) {
        sum += all_scores[f][j];
    }
    mean = sum / n;
    for (j = 0; j < n; j++) {
        dev += all_scores[f][j] > mean ? all_scores[f][j] - mean : mean - all_scores[f][j];
    }
    mad = dev / n ? dev / n : 1;
    z = ((int64_t)all_scores[f][c] - mean) * 256 / mad;
    return (int32_t)(z > 32767 ? 32767 : z < -32768 ? -32768 : z);
}

/*
 * z of cell c at frame f centred on the cell's mean over the earlier frames
 * (seq.h, Formats), the mean rebuilt from frame 0 on every call. window 0: z.
 */
static int32_t centred_of(uint32_t f, uint32_t c, uint32_t window)
{
    int64_t mean = 0, centred, floor_mean;
    uint32_t g, n = 0;
    if (window == 0 || c >= all_scored[f]) {
        return z_of(f, c);
    }
    for (g = 0; g < f; g++) {
        if (c < all_scored[g]) {
            n = n < window ? n + 1 : window;
            mean += ((int64_t)z_of(g, c) * 256 - mean) / n; /* C99: truncation toward zero */
        }
    }
    floor_mean = mean >= 0 ? mean / 256 : -((-mean + 255) / 256);
    centred = z_of(f, c) - floor_mean;
    return (int32_t)(centred > 32767 ? 32767 : centred < -32768 ? -32768 : centred);
}

/* Q(t, m) of every candidate m = lowest + index into q, straight from seq.h; returns their count. */
static uint32_t direct_scores(const hsart_seq_config_t *c, uint32_t t, uint32_t keep, int64_t *q)
{
    uint32_t lowest = t + 1 > keep ? t + 1 - keep : 0, n = 0, m, i, v;
    for (m = lowest; m + c->exclusion_frames < t; m++) {
        int64_t top = INT64_MIN;
        for (v = 0; v < c->slope_count; v++) {
            int64_t sum_v = 0, terms = 0, away = 0;
            for (i = 0; i < c->length && i <= t; i++) {
                uint32_t off = (c->slopes[v] * i + 128u) / 256u;
                if (off > m - lowest) {
                    break;
                }
                terms++;
                if (all_away[m - off]) {
                    away++;
                } else {
                    sum_v += centred_of(t - i, all_cells[m - off], c->cell_mean_window);
                }
            }
            if (away > 0) {
                sum_v = ref_floor_div(sum_v * (terms + away), terms);
            }
            top = sum_v > top ? sum_v : top;
        }
        q[n++] = top;
    }
    return n;
}

/*
 * The decision for query t with a history of `keep` frames, straight from
 * seq.h: every candidate's Q over every slope, then the mean, deviation,
 * best, peak and its centre. Frames start at 0 here. With frames away (all_away, the
 * working memory's matcher of docs/contract.md 7.3): a slope's sum over the
 * other terms S, plus S / e for each of its a > 0 terms away out of e
 * (floor(S (e + a) / e)); candidates whose own frame is away left out of the mean, the
 * deviation and the best.
 */
static hsart_seq_decision_t direct(const hsart_seq_config_t *c, uint32_t t, uint32_t keep)
{
    static int64_t q[FRAMES];
    hsart_seq_decision_t d;
    uint32_t lowest = t + 1 > keep ? t + 1 - keep : 0, n, m, best = 0, lo, hi, known;
    int64_t sum = 0, dev = 0, mean, mad, limit;
    memset(&d, 0, sizeof d);
    d.frame = t;
    d.best_frame = d.matched_frame = HSART_SEQ_NO_FRAME;
    d.best_score = d.sequence_score = INT32_MIN;
    n = direct_scores(c, t, keep, q);
    d.candidates = n;
    if (n < c->min_candidates) {
        return d;
    }
    for (m = 0, known = 0; m < n; m++) {
        if (!all_away[lowest + m]) {
            sum += q[m];
            best = known == 0 || q[m] > q[best] ? m : best;
            known++;
        }
    }
    d.candidates = known;
    if (known < c->min_candidates) {
        return d;
    }
    mean = ref_floor_div(sum, known);
    for (m = 0; m < n; m++) {
        if (!all_away[lowest + m]) {
            dev += q[m] > mean ? q[m] - mean : mean - q[m];
        }
    }
    mad = dev / known ? dev / known : 1;
    limit = q[best] - (q[best] - mean) * c->peak_drop / 256;
    for (lo = best; lo > 0 && best - lo < c->length && q[lo - 1] >= limit; lo--) {
    }
    for (hi = best; hi + 1 < n && hi - best < c->length && q[hi + 1] >= limit; hi++) {
    }
    {
        /* the peak's centre: heights in 256ths of the best's, squared, their weighted mean to the nearest */
        int64_t w, weights = 0, moment = 0;
        for (m = lo; m <= hi; m++) {
            w = (q[m] - limit + 1) * 256 / (q[best] - limit + 1);
            weights += w * w;
            moment += (int64_t)(m - lo) * w * w;
        }
        d.best_frame = lowest + lo + (uint32_t)((moment + (weights - 1) / 2) / weights);
    }
    d.best_score = (int32_t)((q[best] - mean) * 256 / mad);
    d.sequence_score = (int32_t)ref_floor_div(q[best], c->length);
    d.loop = d.best_score >= c->min_score;
    d.matched_frame = d.loop ? d.best_frame : HSART_SEQ_NO_FRAME;
    return d;
}

/* The matcher over capacity cells (CELLS, or WIDE for 32-bit history entries) against the direct computation. */
static void run_on_away(hsart_seq_config_t c, uint32_t keep, uint32_t seed, uint32_t capacity, uint32_t away_every)
{
    hsart_seq_t seq;
    hsart_seq_decision_t d;
    uint32_t t, j, s = seed, count = 0, found = 0;
    memset(all_away, 0, sizeof all_away);
    /* The match buffers as a caller's memory may hold them: what a row did not score must count as 0. */
    memset(rows, 0x5A, sizeof rows);
    memset(wide_rows, 0x5A, sizeof wide_rows);
    if (capacity == WIDE) {
        assert_true(c.length <= WIDE_LEN);
        assert_int_equal(hsart_seq_init(&seq, &c, WIDE, keep, wide_rows, sizeof wide_rows / sizeof wide_rows[0],
                                        wide_means, WIDE, history, FRAMES, candidates, FRAMES),
                         HSART_OK);
        assert_int_equal(seq.history_width, 4);
    } else {
        assert_int_equal(hsart_seq_init(&seq, &c, CELLS, keep, rows, sizeof rows / sizeof rows[0], means, CELLS,
                                        history, HSART_SEQ_HISTORY_WORDS(CELLS, keep), candidates, keep),
                         HSART_OK);
        assert_int_equal(seq.history_width, 2);
    }
    if (away_every > 0) {
        seq.score_candidates = hsart_seq_scores_away; /* as hsart_wm_init sets it */
    }
    for (t = 0; t < FRAMES; t++) {
        hsart_art_result_t r;
        hsart_seq_decision_t want;
        uint32_t cell;
        if (count < CELLS && (t < 3 || rnd(&s) % 5 == 0)) {
            cell = count++;
        } else {
            cell = (t / 2) % count; /* a route that comes back around */
        }
        all_cells[t] = cell;
        all_scored[t] = count;
        for (j = 0; j < count; j++) {
            all_scores[t][j] = (uint16_t)(j == cell ? 60000 + rnd(&s) % 5000 : 20000 + rnd(&s) % 30000);
        }
        if (away_every > 0 && t > 0 && rnd(&s) % away_every == 0) {
            /* A frame of the history leaves, as a working memory marks it (wm.h): its entry is the away
             * mark; the one after it too, now and then, so that runs of frames away are scored. */
            const uint32_t reach = t < keep ? t : keep, f = t - 1u - rnd(&s) % reach;
            all_away[f] = 1;
            hsart_seq_history_set(&seq, f % keep, hsart_seq_away_mark(&seq));
            if (f + 1u < t && rnd(&s) % 2u == 0) {
                all_away[f + 1u] = 1;
                hsart_seq_history_set(&seq, (f + 1u) % keep, hsart_seq_away_mark(&seq));
            }
        }
        r = result_at(t, cell);
        assert_int_equal(hsart_seq_update(&seq, &r, all_scores[t], count, &d), HSART_OK);
        want = direct(&c, t, keep);
        assert_int_equal(d.frame, t);
        assert_int_equal(d.candidates, want.candidates);
        assert_int_equal(d.best_frame, want.best_frame);
        assert_int_equal(d.best_score, want.best_score);
        assert_int_equal(d.sequence_score, want.sequence_score);
        assert_int_equal(d.loop, want.loop);
        assert_int_equal(d.matched_frame, want.matched_frame);
        if (d.best_frame != HSART_SEQ_NO_FRAME) {
            assert_true(d.best_frame + c.exclusion_frames < t && d.best_frame + keep > t);
        }
        found += d.loop;
    }
    assert_true(found > 0);
}

static void run_on(hsart_seq_config_t c, uint32_t keep, uint32_t seed, uint32_t capacity)
{
    run_on_away(c, keep, seed, capacity, 0);
}

static void run_with(hsart_seq_config_t c, uint32_t keep, uint32_t seed)
{
    run_on(c, keep, seed, CELLS);
}

/* One slope (1.0), as versions before 0.3 searched, and a low threshold. */
static void run(uint32_t k, uint32_t exclusion, uint32_t keep, uint32_t window, uint32_t seed)
{
    hsart_seq_config_t c = hsart_seq_config_default();
    c.length = k;
    c.exclusion_frames = exclusion;
    c.min_score = 200;
    c.cell_mean_window = window;
    c.min_candidates = 2;
    c.slope_count = 1;
    c.slopes[0] = 256;
    run_with(c, keep, seed);
}

static void matches_the_direct_computation(void **state)
{
    (void)state;
    run(LEN, 10, FRAMES, 0, 1); /* no centring */
    run(1, 0, FRAMES, 0, 2);
    run(12, 4, FRAMES, 0, 3);
    run(HSART_SEQ_MAX_LENGTH, 3, FRAMES, 0, 4);
    run(LEN, 10, FRAMES, 256, 1); /* the default window: the exact running mean here */
    run(12, 4, FRAMES, 256, 3);
    run(LEN, 6, FRAMES, 3, 7); /* a short window: the capped, exponential mean */
    run(1, 0, FRAMES, 1, 8);   /* window 1: each cell centred on its previous value */
}

static void history_ring_bounds_the_reach(void **state)
{
    (void)state;
    run(LEN, 5, 30, 0, 5); /* wraps twice and more */
    run(3, 2, 8, 0, 6);
    run(LEN, 5, 30, 256, 9);
}

/*
 * The default slopes and decision (peak, minimum of candidates), every
 * slope alone from the flattest to the steepest, and many slopes at once,
 * against the direct computation.
 */
static void slopes_and_decision_match_the_direct_computation(void **state)
{
    static const uint16_t alone[] = {1, 100, 205, 255, 256, 257, 320, 512, HSART_SEQ_MAX_SLOPE};
    hsart_seq_config_t c = hsart_seq_config_default();
    uint32_t i;
    (void)state;
    c.exclusion_frames = 4;
    c.min_candidates = 8;
    c.min_score = 300;
    c.length = LEN;
    run_with(c, FRAMES, 11);
    run_with(c, 30, 12); /* with the ring wrapping */
    c.cell_mean_window = 0;
    c.peak_drop = HSART_SEQ_ONE; /* the widest peak */
    run_with(c, FRAMES, 13);
    c.peak_drop = 0; /* only equal scores */
    run_with(c, FRAMES, 14);
    c.peak_drop = 26;
    c.slope_count = 1;
    for (i = 0; i < sizeof alone / sizeof alone[0]; i++) {
        c.slopes[0] = alone[i];
        c.min_score = 0; /* every decided frame is a loop, whatever the slope */
        run_with(c, FRAMES, 20 + i);
    }
    c.slope_count = HSART_SEQ_MAX_SLOPES;
    for (i = 0; i < HSART_SEQ_MAX_SLOPES; i++) {
        c.slopes[i] = (uint16_t)(128 + 24 * i);
    }
    c.length = 12;
    run_with(c, FRAMES, 40);
}

/*
 * Reference frames newer than the query frame they are scored against (no exclusion, a slope of 1/256:
 * every term reads the candidate's own frame), so that their cells, created after that query frame, are
 * cells its row did not score: they count 0, whatever the caller's buffer held there (run_on_away poisons
 * it), on every path.
 */
static void cells_a_row_did_not_score_count_zero(void **state)
{
    hsart_seq_config_t c = hsart_seq_config_default();
    (void)state;
    c.exclusion_frames = 0;
    c.length = 12;
    c.slope_count = 1;
    c.slopes[0] = 1;
    c.min_candidates = 2;
    c.min_score = 0;
    c.cell_mean_window = 0;
    run_with(c, FRAMES, 60);
    run_with(c, 20, 61); /* with the ring wrapping */
    c.cell_mean_window = 256;
    run_with(c, FRAMES, 62);
}

/*
 * Every candidate's score, not only the decision, against the direct computation, over random
 * configurations: the default length and slopes (the written-out codelet of seq_codelet.h), then lengths 1
 * to 20, 1 to 8 slopes from 1/256 to 4, no exclusion to 12 frames, histories that wrap, centring on and off.
 * Each path of seq.c (AVX2, the diagonals of seq_diag.c with and without the codelet, the blocks of
 * seq_block.h) takes some of them: the scores are the same integers on every one.
 */
static void random_configurations_score_every_candidate_alike(void **state)
{
    static int64_t want[FRAMES];
    uint32_t s = 77, trial;
    (void)state;
    memset(all_away, 0, sizeof all_away);
    for (trial = 0; trial < 12; trial++) {
        hsart_seq_config_t c = hsart_seq_config_default();
        hsart_seq_t seq;
        hsart_seq_decision_t d;
        uint32_t t, j, v, count = 0, keep = 2u + rnd(&s) % (FRAMES - 1u);
        c.min_candidates = 2;
        if (trial > 0) { /* the first: the default length and slopes, which seq_codelet.h writes out */
            c.length = 1u + rnd(&s) % 20u;
            c.exclusion_frames = rnd(&s) % 13u;
            c.cell_mean_window = rnd(&s) % 2u ? 256u : 0u;
            c.slope_count = 1u + rnd(&s) % 8u;
            for (v = 0; v < c.slope_count; v++) {
                c.slopes[v] =
                    (uint16_t)(rnd(&s) % 4u == 0 ? 1u + rnd(&s) % HSART_SEQ_MAX_SLOPE : 192u + rnd(&s) % 160u);
            }
        }
        memset(rows, 0x5A, sizeof rows);
        assert_int_equal(hsart_seq_init(&seq, &c, CELLS, keep, rows, sizeof rows / sizeof rows[0], means, CELLS,
                                        history, HSART_SEQ_HISTORY_WORDS(CELLS, keep), candidates, keep),
                         HSART_OK);
#ifndef HSART_NO_SEQ_DIAG
        assert_int_equal(seq.diag.codelet, trial == 0); /* the defaults, and only they, take the codelet */
#endif
        for (t = 0; t < FRAMES; t++) {
            hsart_art_result_t r;
            uint32_t n, cell;
            if (count < CELLS && (t < 2 || rnd(&s) % 4 == 0)) {
                cell = count++;
            } else {
                cell = rnd(&s) % 3u == 0 ? rnd(&s) % count : (t / 3) % count;
            }
            all_cells[t] = cell;
            all_scored[t] = count;
            for (j = 0; j < count; j++) {
                all_scores[t][j] = (uint16_t)(j == cell ? 55000 + rnd(&s) % 10000 : rnd(&s) % 50000);
            }
            r = result_at(t, cell);
            assert_int_equal(hsart_seq_update(&seq, &r, all_scores[t], count, &d), HSART_OK);
            n = direct_scores(&c, t, keep, want);
            assert_int_equal(d.candidates, n);
            if (n >= c.min_candidates) {
                for (j = 0; j < n; j++) {
                    assert_int_equal(candidates[j], want[j]);
                }
            }
        }
    }
}

/* 16-bit and 32-bit history entries decide alike, as the direct computation does. */
static void history_of_either_width(void **state)
{
    hsart_seq_config_t c = hsart_seq_config_default();
    (void)state;
    c.length = LEN;
    c.min_score = 200;
    c.min_candidates = 2;
    run_on(c, FRAMES, 51, WIDE);
    run_on(c, 30, 52, WIDE); /* the ring wraps */
    run_on(c, 30, 52, CELLS);
    assert_int_equal(HSART_SEQ_HISTORY_WORDS(65536u, 5u), 3);
    assert_int_equal(HSART_SEQ_HISTORY_WORDS(65537u, 5u), 5);
}

/*
 * A working memory's matcher (score_candidates set, wm.h): with frames of the history away, the terms of
 * frames away are imputed and candidates away left out, against the direct computation; with the
 * default slopes, one slope, a short length and the ring wrapping, and either history width.
 */
static void frames_away_are_imputed(void **state)
{
    hsart_seq_config_t c = hsart_seq_config_default();
    (void)state;
    c.exclusion_frames = 4;
    c.min_candidates = 8;
    c.min_score = 300;
    c.length = LEN;
    run_on_away(c, FRAMES, 61, CELLS, 3);
    run_on_away(c, 30, 62, CELLS, 2); /* the ring wraps: many frames away at once */
    run_on_away(c, FRAMES, 63, WIDE, 3);
    c.length = 12;
    c.cell_mean_window = 0;
    run_on_away(c, FRAMES, 64, CELLS, 5);
    c.slope_count = 1;
    c.slopes[0] = 320;
    run_on_away(c, FRAMES, 65, CELLS, 4);
}

static void bad_input(void **state)
{
    hsart_seq_config_t c = hsart_seq_config_default();
    hsart_seq_t seq;
    hsart_seq_decision_t d;
    hsart_art_result_t r = result_at(0, 0);
    uint16_t scores[CELLS] = {1, 2, 3, 4, 5, 6};
    (void)state;
    assert_int_equal(hsart_seq_init(NULL, &c, CELLS, FRAMES, rows, 100, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_init(&seq, NULL, CELLS, FRAMES, rows, 100, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, NULL, 100, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 100, means, CELLS, NULL, FRAMES, candidates, FRAMES), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 100, means, CELLS, history, FRAMES, NULL, FRAMES), HSART_ERR_NULL_POINTER);
    /* Every buffer with its own length: one short of what it needs is refused. */
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history,
                                    HSART_SEQ_HISTORY_WORDS(CELLS, FRAMES) - 1, candidates, FRAMES),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history,
                                    HSART_SEQ_HISTORY_WORDS(CELLS, FRAMES), candidates, FRAMES - 1),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(seq.initialized, 0);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS - 1, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, 0, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_CAPACITY);
    assert_int_equal(hsart_seq_init(&seq, &c, HSART_ART_MAX_CAPACITY + 1u, 1, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                     HSART_ERR_CAPACITY);
    c.length = 0;
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_LOOP_CONFIG);
    c.length = HSART_SEQ_MAX_LENGTH + 1;
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, sizeof rows / 2, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_LOOP_CONFIG);
    c.length = 12;
    c.exclusion_frames = 0x80000001u;
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_ERR_LOOP_CONFIG);
    c.exclusion_frames = 10;
    c.cell_mean_window = HSART_SEQ_MAX_CELL_MEAN_WINDOW + 1;
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                     HSART_ERR_LOOP_CONFIG);
    c.cell_mean_window = HSART_SEQ_MAX_CELL_MEAN_WINDOW;
    {
        /* Each new field out of its range, one at a time. */
        hsart_seq_config_t b = c;
        b.min_candidates = 1;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b = c;
        b.peak_drop = HSART_SEQ_ONE + 1;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b = c;
        b.slope_count = 0;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b.slope_count = HSART_SEQ_MAX_SLOPES + 1;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b = c;
        b.slopes[b.slope_count - 1] = 0;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b.slopes[b.slope_count - 1] = HSART_SEQ_MAX_SLOPE + 1;
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_ERR_LOOP_CONFIG);
        b.slopes[b.slope_count - 1] = HSART_SEQ_MAX_SLOPE; /* the steepest is allowed */
        assert_int_equal(hsart_seq_init(&seq, &b, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES),
                         HSART_OK);
    }
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, NULL, CELLS, history, FRAMES, candidates, FRAMES),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS - 1, history, FRAMES, candidates, FRAMES),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_seq_init(&seq, &c, CELLS, FRAMES, rows, 12 * CELLS, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_OK);
    assert_int_equal(hsart_seq_update(NULL, &r, scores, 1, &d), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_update(&seq, NULL, scores, 1, &d), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_update(&seq, &r, NULL, 1, &d), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, CELLS + 1, &d), HSART_ERR_CAPACITY);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 0, &d), HSART_ERR_CAPACITY); /* cell 0 not scored */
    r.cell = HSART_ART_NO_CELL;
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_ERR_NO_CELL);
    r.cell = 0;
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_OK);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_ERR_FRAME_ORDER); /* frame 0 again */
    r.frame = 2;
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_ERR_FRAME_ORDER); /* frame 1 skipped */
    r.frame = 1;
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_OK);
    assert_int_equal(hsart_seq_reset(&seq), HSART_OK);
    r.frame = 7; /* after a reset any frame may start */
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_OK);
    seq.config.length = 0; /* damaged */
    r.frame = 8;
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 1, &d), HSART_ERR_NOT_INITIALIZED);
}

/*
 * Every frame filed under cell 0, with the same scores, in sequences of one
 * frame: every candidate scores alike, so the best stands 0 deviations above
 * them and the peak's middle is the earliest frame (its peak reaches one
 * frame to each side, length 1); uncentred each sequence scores 1.0,
 * centred on its cell's mean the always-matching cell scores 0.
 */
static void one_cell_every_frame(void **state)
{
    static const uint32_t windows[] = {0, 256};
    hsart_seq_config_t c = hsart_seq_config_default();
    hsart_seq_t seq;
    hsart_seq_decision_t d;
    hsart_art_result_t r;
    uint16_t scores[2] = {50000, 10000};
    uint32_t t, w;
    (void)state;
    c.length = 1;
    c.exclusion_frames = 0;
    c.min_candidates = 2;
    c.min_score = 0;
    for (w = 0; w < 2; w++) {
        c.cell_mean_window = windows[w];
        assert_int_equal(hsart_seq_init(&seq, &c, 2, FRAMES, rows, CELLS, means, CELLS, history, FRAMES, candidates, FRAMES), HSART_OK);
        for (t = 0; t < 6; t++) {
            r = result_at(t, 0);
            assert_int_equal(hsart_seq_update(&seq, &r, scores, 2, &d), HSART_OK);
            assert_int_equal(d.candidates, t);
            if (t >= 2) {
                assert_int_equal(d.best_frame, 0);
                assert_int_equal(d.best_score, 0);
                /* (50000 - 30000) / 20000 deviations = 1.0, less the cell's mean 1.0 when centred */
                assert_int_equal(d.sequence_score, windows[w] ? 0 : 256);
                assert_true(d.loop);
            } else {
                assert_int_equal(d.best_frame, HSART_SEQ_NO_FRAME); /* fewer than min_candidates */
                assert_false(d.loop);
            }
        }
    }
    assert_int_equal(means[0].frames, 6);
    assert_int_equal(means[0].mean, 256 * 256); /* Q16 of z = 256 */
    assert_int_equal(means[1].mean, -256 * 256);
    assert_int_equal(hsart_seq_reset(&seq), HSART_OK);
    r = result_at(0, 0);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 2, &d), HSART_OK);
    assert_int_equal(means[0].frames, 1); /* the reset forgot the means */
    /* A means buffer changed by hand: no overflow (the sanitizer stage runs this), the count back in range. */
    means[0].mean = INT32_MIN;
    means[0].frames = UINT32_MAX;
    r = result_at(1, 0);
    assert_int_equal(hsart_seq_update(&seq, &r, scores, 2, &d), HSART_OK);
    assert_int_equal(means[0].frames, 256);
}

/*
 * hsart_seq_path_frame on candidate scores written by hand after a run whose history ring has wrapped: the
 * largest Q in [from, to] among the candidates (ties: the earliest), frames away skipped, the window clamped to
 * the candidates, and the score floor((Q - mean) * 256 / mad) of the last decision's mean and deviation,
 * negative ones rounded down. None outside the candidates.
 */
static void path_frame_reads_the_last_candidates(void **state)
{
    enum { KEEP = 16, T = 40 };
    hsart_seq_config_t c = hsart_seq_config_default();
    hsart_seq_t seq;
    hsart_seq_decision_t d;
    hsart_art_result_t r;
    uint16_t scores[2] = {50000, 10000};
    uint32_t t, frame = 12345, m;
    const uint32_t lowest = T + 1u - KEEP, n = KEEP - 1u - 2u; /* exclusion 2: candidates [25, 38) */
    (void)state;
    c.length = 3;
    c.exclusion_frames = 2;
    c.min_candidates = 2;
    assert_int_equal(hsart_seq_init(&seq, &c, 2, KEEP, rows, CELLS, means, CELLS, history, KEEP, candidates, KEEP),
                     HSART_OK);
    for (t = 0; t <= T; t++) {
        r = result_at(t, t % 2u);
        assert_int_equal(hsart_seq_update(&seq, &r, scores, 2, &d), HSART_OK);
    }
    assert_int_equal(d.candidates, n);
    for (m = 0; m < n; m++) {
        candidates[m] = (int32_t)(m * 10u);
    }
    candidates[5] = candidates[7] = 500; /* frames 30 and 32 tie */
    candidates[6] = -300;                /* frame 31 */
    seq.candidate_mean = 100;
    seq.candidate_mad = 7;
    assert_int_equal(hsart_seq_path_frame(&seq, T, 28, 34, &frame), (500 - 100) * 256 / 7);
    assert_int_equal(frame, 30); /* the earlier of the tie */
    hsart_seq_history_set(&seq, 30 % KEEP, hsart_seq_away_mark(&seq)); /* frame 30's cell is away */
    assert_int_equal(hsart_seq_path_frame(&seq, T, 28, 34, &frame), (500 - 100) * 256 / 7);
    assert_int_equal(frame, 32);
    assert_int_equal(hsart_seq_path_frame(&seq, T, 31, 31, &frame), -((400 * 256 + 6) / 7)); /* floor */
    assert_int_equal(frame, 31);
    /* Clamped at the first candidate and at the last: [0, 26] is 25 and 26; [36, 90] is 36 and 37. */
    assert_int_equal(hsart_seq_path_frame(&seq, T, 0, 26, &frame), ref_floor_div((10 - 100) * 256, 7));
    assert_int_equal(frame, 26);
    assert_int_equal(hsart_seq_path_frame(&seq, T, 36, 90, &frame), (120 - 100) * 256 / 7);
    assert_int_equal(frame, lowest + n - 1u);
    frame = 12345;
    assert_int_equal(hsart_seq_path_frame(&seq, T, 0, lowest - 1u, &frame), INT32_MIN); /* before the history */
    assert_int_equal(hsart_seq_path_frame(&seq, T, lowest + n, 90, &frame), INT32_MIN); /* too recent */
    assert_int_equal(hsart_seq_path_frame(&seq, T, 30, 30, &frame), INT32_MIN); /* only frame 30, away */
    assert_int_equal(frame, 12345);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_the_direct_computation),
        cmocka_unit_test(history_ring_bounds_the_reach),
        cmocka_unit_test(slopes_and_decision_match_the_direct_computation),
        cmocka_unit_test(random_configurations_score_every_candidate_alike),
        cmocka_unit_test(history_of_either_width),
        cmocka_unit_test(frames_away_are_imputed),
        cmocka_unit_test(cells_a_row_did_not_score_count_zero),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(one_cell_every_frame),
        cmocka_unit_test(path_frame_reads_the_last_candidates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
