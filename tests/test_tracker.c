/* tracker.c: the arena, the pipeline against its parts called one by one, a full memory, recognise-only, bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/persist.h"
#include "hsart/tracker.h"
#include "noisy_route.h"
#include "trajectory_ref.h"
#include "weight_formats.h"

enum { DIM = 32, CAPACITY = 64, LENGTH = 6, HISTORY = 200, PLACES = 40, FRAMES = 2 * PLACES + 20 };








/* A 2 x 1 grid of 4 x 4 bins: 32 elements. */
static hsart_tracker_config_t small_config(void)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.describe.grid_cols = 2;
    c.describe.grid_rows = 1;
    c.describe.hue_bins = 4;
    c.describe.sat_bins = 4;
    c.memory.capacity = CAPACITY;
    c.memory.vigilance = 58982; /* 0.9 */
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 8;
    c.sequence.min_score = 512; /* 2.0 */
    c.history = HISTORY;
    return c;
}

static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint32_t arena2[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint16_t stream[FRAMES][DIM];

/* PLACES distinct descriptors, driven twice with noise, then 20 more new places (noisy_route.h). */
static void make_stream(uint32_t seed)
{
    static uint16_t places[PLACES + 20][DIM];
    noisy_route(PLACES, DIM, seed, &places[0][0], &stream[0][0]);
}

/* make_stream's, with the second pass's first `late` frames places never seen (each element inverted): the
 * revisit's first loop comes after them, with frames before it to take back. */
static void make_late_revisit(uint32_t seed, uint32_t late)
{
    uint32_t t, j;
    make_stream(seed);
    for (t = PLACES; t < PLACES + late; t++) {
        for (j = 0; j < DIM; j++) {
            stream[t][j] = (uint16_t)(65535u - stream[t][j]);
        }
    }
}

static void arena_sizes(void **state)
{
    hsart_tracker_config_t c = small_config();
    size_t words = 0;
    (void)state;
    assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_OK);
    assert_true(words <= sizeof arena / sizeof arena[0]);
    /* Exactly what the buffers need (scratch NH * NS = 16 here, the macro reserves dim = 32). */
    assert_int_equal(words, sizeof arena / sizeof arena[0] - (DIM - 16));
    {
        hsart_tracker_ram_t ram;
        assert_int_equal(hsart_tracker_ram(&c, &ram), HSART_OK);
        assert_int_equal(ram.arena, 4u * words);
        assert_int_equal(ram.weights + ram.cells + ram.runs + ram.scores + ram.rows + ram.means + ram.history +
                             ram.candidates + ram.camera + ram.reference + ram.descriptor + ram.scratch,
                         ram.arena);
        assert_int_equal(ram.camera, 4u * c.history);
        assert_int_equal(ram.reference, 2u * DIM);
        assert_int_equal(ram.weights, 4u * DIM * CAPACITY);
        assert_int_equal(ram.cells, sizeof(hsart_cell_t) * CAPACITY);
        assert_int_equal(ram.runs, sizeof(hsart_loop_cell_t) * CAPACITY);
        assert_int_equal(ram.means, sizeof(hsart_seq_cell_t) * CAPACITY);
        assert_int_equal(ram.history, 4u * HSART_SEQ_HISTORY_WORDS(CAPACITY, c.history)); /* 16-bit cells */
        assert_int_equal(ram.candidates, 4u * c.history);
        assert_int_equal(ram.scratch, 4u * 16u);
        assert_int_equal(ram.total, ram.arena + sizeof(hsart_tracker_t));
        assert_true(ram.total <= HSART_TRACKER_RAM_BYTES(DIM, CAPACITY, c.sequence.length, c.history));
        assert_int_equal(hsart_tracker_ram(NULL, &ram), HSART_ERR_NULL_POINTER);
        assert_int_equal(hsart_tracker_ram(&c, NULL), HSART_ERR_NULL_POINTER);
    }
    c.history = 0;
    assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_ERR_CAPACITY);
    c = small_config();
    c.describe.hue_bins = 0;
    assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_ERR_HUE_BINS);
    c = small_config();
    c.sequence.length = 0;
    assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_ERR_LOOP_CONFIG);
    c = small_config();
    c.memory.capacity = HSART_ART_MAX_CAPACITY;
    c.history = UINT32_MAX;
    if (SIZE_MAX <= UINT32_MAX) { /* 32-bit targets (the armhf suite): the weights alone pass size_t */
        assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_ERR_SIZE_OVERFLOW);
    } else {
        assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_OK);
        assert_true(words > (size_t)HSART_ART_MAX_CAPACITY * DIM);
    }
    assert_int_equal(hsart_tracker_arena_words(NULL, &words), HSART_ERR_NULL_POINTER);
}

static void assert_same_decision(const hsart_tracker_decision_t *a, const hsart_tracker_decision_t *b)
{
    assert_int_equal(a->frame, b->frame);
    assert_int_equal(a->cell, b->cell);
    assert_int_equal(a->is_new, b->is_new);
    assert_int_equal(a->learned, b->learned);
    assert_int_equal(a->match_q, b->match_q);
    assert_memory_equal(&a->candidate, &b->candidate, sizeof a->candidate);
    assert_memory_equal(&a->sequence, &b->sequence, sizeof a->sequence);
    assert_int_equal(a->trajectory_match, b->trajectory_match);
    assert_int_equal(a->recognised, b->recognised);
    assert_int_equal(a->follow_match, b->follow_match);
    assert_int_equal(a->followed, b->followed);
    assert_int_equal(a->backfilled, b->backfilled);
}

/* The newest pair's match, as tracker.h states it: 0 unless both frames were filed by learning. */
static uint32_t direct_follow_match(const hsart_art_t *art, const int32_t *cells, const int *learned, uint32_t t,
                                    uint32_t best)
{
    if (!ref_filed_by_learning(cells, learned, t, t) || !ref_filed_by_learning(cells, learned, t, best)) {
        return 0;
    }
    return hsart_art_cells_match(art, (uint32_t)cells[t], (uint32_t)cells[best]);
}

/*
 * keep_path's frame, as tracker.h states it, from the matcher's candidate scores q of frame t (n candidates
 * from lowest): the largest Q (ties: the earliest) within HSART_TRACKER_FOLLOW_TOLERANCE of predicted, and
 * into *score its deviations above the candidates' mean, floor((Q - mean) * 256 / mad), mad at least 1.
 * HSART_SEQ_NO_FRAME when no candidate lies there.
 */
static uint32_t direct_path_frame(const int32_t *q, uint32_t n, uint32_t lowest, uint32_t predicted, int32_t *score)
{
    int64_t sum = 0, dev = 0, mean, mad;
    uint32_t m, best = HSART_SEQ_NO_FRAME;
    for (m = 0; m < n; m++) {
        sum += q[m];
    }
    mean = ref_floor_div(sum, n);
    for (m = 0; m < n; m++) {
        dev += q[m] >= mean ? q[m] - mean : mean - q[m];
    }
    mad = dev / n > 0 ? dev / n : 1;
    for (m = 0; m < n; m++) {
        const uint32_t frame = lowest + m;
        const uint32_t off = frame > predicted ? frame - predicted : predicted - frame;
        if (off <= HSART_TRACKER_FOLLOW_TOLERANCE && (best == HSART_SEQ_NO_FRAME || q[m] > q[best - lowest])) {
            best = frame;
        }
    }
    if (best != HSART_SEQ_NO_FRAME) {
        *score = (int32_t)ref_floor_div((q[best - lowest] - mean) * 256, mad);
    }
    return best;
}

/*
 * The tracker against the memory, the candidate layer and the sequence
 * matcher called one by one, with their own buffers; the tracker's arena
 * full of garbage before init.
 */
static uint32_t equals_its_parts_at(uint32_t min_recognised, int32_t min_follow_score, uint32_t min_follow_match,
                                    uint32_t late, uint32_t keep_path, uint32_t *kept)
{
    static uint16_t weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAPACITY)], scores[CAPACITY];
    static hsart_cell_t cells[CAPACITY];
    static hsart_loop_cell_t runs[CAPACITY];
    static int16_t rows[HSART_SEQ_ROWS_LENGTH(LENGTH, CAPACITY)];
    static hsart_seq_cell_t means[CAPACITY];
    static uint32_t history[HISTORY];
    static int32_t candidates[HISTORY];
    hsart_tracker_config_t c = small_config();
    hsart_art_config_t mc = c.memory;
    hsart_tracker_t tracker;
    hsart_art_t art;
    hsart_loop_t loop;
    hsart_seq_t seq;
    static int32_t cell_of[FRAMES];
    uint32_t t, loops = 0, gated = 0, recognised = 0, followed = 0, predicted = 0, backfilled = 0;
    int previous_loop = 0;
    c.min_recognised = min_recognised;
    c.min_follow_score = min_follow_score;
    c.min_follow_match = min_follow_match;
    c.keep_path = keep_path;
    *kept = 0;
    make_late_revisit(1, late);
    mc.dim = DIM;
    memset(arena, 0xA5, sizeof arena);
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, sizeof arena / sizeof arena[0]), HSART_OK);
    assert_int_equal(tracker.memory.config.dim, DIM);
    assert_int_equal(hsart_art_init(&art, &mc, weights, sizeof weights / 2, cells, CAPACITY), HSART_OK);
    assert_int_equal(hsart_loop_init(&loop, &c.candidate, runs, CAPACITY), HSART_OK);
    assert_int_equal(hsart_seq_init(&seq, &c.sequence, CAPACITY, HISTORY, rows, sizeof rows / 2, means, CAPACITY, history, HISTORY, candidates, HISTORY),
                     HSART_OK);
    for (t = 0; t < FRAMES; t++) {
        hsart_tracker_decision_t got, want;
        hsart_art_result_t r;
        memset(&want, 0, sizeof want);
        assert_int_equal(hsart_tracker_descriptor(&tracker, stream[t], DIM, &got), HSART_OK);
        assert_int_equal(hsart_art_present_scores(&art, stream[t], DIM, true, &r, scores, CAPACITY), HSART_OK);
        assert_int_equal(hsart_loop_update(&loop, &r, &want.candidate), HSART_OK);
        assert_int_equal(hsart_seq_update(&seq, &r, scores, art.count, &want.sequence), HSART_OK);
        want.frame = t;
        want.cell = r.cell;
        want.is_new = r.is_new;
        want.learned = 1;
        want.match_q = r.match_q;
        cell_of[t] = r.cell;
        if (want.sequence.best_frame != HSART_SEQ_NO_FRAME) {
            want.trajectory_match = direct_trajectory_match(&art, &seq, cell_of, NULL, t, want.sequence.best_frame);
            want.recognised = direct_recognised(cell_of, NULL, t, c.sequence.length, art.count,
                                                c.candidate.exclusion_frames, c.sequence.exclusion_frames);
            if (want.sequence.loop && want.trajectory_match < c.min_trajectory_match) {
                if (min_recognised == 0 || want.recognised < min_recognised) {
                    want.sequence.loop = false; /* the gate takes the loop back */
                    want.sequence.matched_frame = HSART_SEQ_NO_FRAME;
                    gated++;
                } else {
                    recognised++; /* the memory's cells pass it */
                }
            }
            want.follow_match = direct_follow_match(&art, cell_of, NULL, t, want.sequence.best_frame);
            {
                /* Following: a loop's path predicts this frame's best frame, within the tolerance. */
                const uint32_t best = want.sequence.best_frame;
                const uint32_t off = best > predicted ? best - predicted : predicted - best;
                const int on_path = predicted != 0 && off <= HSART_TRACKER_FOLLOW_TOLERANCE;
                uint32_t at = best;
                if (!want.sequence.loop && on_path && min_follow_score > 0 &&
                    want.sequence.best_score >= min_follow_score && want.follow_match > 0 &&
                    want.follow_match >= min_follow_match) {
                    want.sequence.loop = true;
                    want.sequence.matched_frame = best;
                    want.followed = 1;
                    followed++;
                } else if (!want.sequence.loop && !on_path && predicted != 0 && keep_path && min_follow_score > 0) {
                    /* The best frame left the path: the path's own frame, if it stands out and matches. */
                    const uint32_t lowest = t + 1u > HISTORY ? t + 1u - HISTORY : 0u;
                    int32_t score = 0;
                    const uint32_t frame = direct_path_frame(candidates, want.sequence.candidates, lowest, predicted,
                                                             &score);
                    const uint32_t match = frame != HSART_SEQ_NO_FRAME
                                               ? direct_follow_match(&art, cell_of, NULL, t, frame) : 0u;
                    if (frame != HSART_SEQ_NO_FRAME && score >= min_follow_score && match > 0 &&
                        match >= min_follow_match) {
                        want.sequence.loop = true;
                        want.sequence.matched_frame = at = frame;
                        want.follow_match = match;
                        want.followed = 1;
                        followed++;
                        (*kept)++;
                    }
                }
                /* the path goes on, or is lost; none is kept without following */
                predicted = min_follow_score > 0 && (want.sequence.loop || on_path) ? at + 1u : 0u;
            }
            if (want.sequence.loop && !want.followed && !previous_loop) {
                /* A loop that starts a path takes back the frames before it along its best trajectory, while
                 * the reference lies in the history and the pair's cells match. */
                const uint32_t best = want.sequence.best_frame;
                const uint32_t slope = direct_best_slope(&seq, cell_of, t, best);
                const uint32_t lowest = t + 1u > HISTORY ? t + 1u - HISTORY : 0u;
                uint32_t i, frames[HSART_SEQ_MAX_LENGTH], matched[HSART_SEQ_MAX_LENGTH];
                size_t n = 99;
                for (i = 1; i <= c.backfill && i < LENGTH && i <= t; i++) {
                    const uint32_t off = ref_offset(slope, i);
                    if (best < lowest + off ||
                        hsart_art_cells_match(&art, (uint32_t)cell_of[t - i], (uint32_t)cell_of[best - off]) <
                            min_follow_match) {
                        break;
                    }
                }
                want.backfilled = i - 1u;
                assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, HSART_SEQ_MAX_LENGTH, &n),
                                 HSART_OK);
                assert_int_equal(n, want.backfilled);
                for (i = 1; i <= n; i++) {
                    assert_int_equal(frames[i - 1u], t - i);
                    assert_int_equal(matched[i - 1u], best - ref_offset(slope, i));
                }
                backfilled += want.backfilled;
            }
        } else {
            predicted = 0; /* no best frame: no path */
        }
        assert_same_decision(&got, &want);
        previous_loop = got.sequence.loop;
        loops += got.sequence.loop;
    }
    if (late > 0) {
        assert_true(backfilled > 0); /* the second pass's first loop takes frames back */
    }
    assert_int_equal(tracker.frame, FRAMES);
    assert_true(loops > PLACES / 2); /* the second pass is found */
    if (min_recognised == 0) {
        assert_true(gated > 0); /* and the gate took back a loop the sequence matcher alone reports */
        assert_int_equal(recognised, 0);
    } else {
        assert_true(recognised > 0); /* and recognised frames passed a loop the trajectory test would not */
    }
    return followed;
}

static void equals_its_parts(void **state)
{
    (void)state;
    uint32_t any_match, some_match, kept, kept_any = 0, keep;
    assert_int_equal(equals_its_parts_at(0, 0, 0, 0, 1, &kept), 0);
    assert_int_equal(kept, 0); /* no following, no path to keep */
    for (keep = 0; keep <= 1; keep++) {
        (void)equals_its_parts_at(HSART_TRACKER_MIN_RECOGNISED, HSART_TRACKER_MIN_FOLLOW_SCORE,
                                  HSART_TRACKER_MIN_FOLLOW_MATCH, 0, keep, &kept);
        kept_any += kept;
        (void)equals_its_parts_at(1, 0, 0, 0, keep, &kept);
        /* The second pass ends where new places begin: the sequences still stand out for a few frames,
         * which following at 0.5 deviations and any match passes as loops, fewer when the newest pair must
         * match 0.69 (the new places' cells match the old ones' less), none at a score of 2^30 / 256. */
        any_match = equals_its_parts_at(0, 128, 0, 0, keep, &kept);
        kept_any += kept;
        some_match = equals_its_parts_at(0, 128, 45220, 0, keep, &kept);
        kept_any += kept;
        assert_true(any_match > some_match && some_match > 0);
        assert_int_equal(equals_its_parts_at(0, 1 << 30, 0, 0, keep, &kept), 0);
        /* A revisit whose first frames are new: its first loop comes later, and takes frames back, at the
         * defaults and with any match. */
        (void)equals_its_parts_at(HSART_TRACKER_MIN_RECOGNISED, HSART_TRACKER_MIN_FOLLOW_SCORE,
                                  HSART_TRACKER_MIN_FOLLOW_MATCH, 3, keep, &kept);
        kept_any += kept;
        (void)equals_its_parts_at(0, 0, 0, 3, keep, &kept);
        if (keep == 0) {
            assert_int_equal(kept_any, 0); /* keep_path 0 keeps no path */
        }
    }
    /* Paths are kept where their best frames leave them: at 0.5 deviations, past the end of the second pass,
     * where following carries its path on into the new places. */
    assert_true(kept_any > 0);
}

/*
 * hsart_tracker_backfill: the frames of the last kept frame's decision only, into arrays long enough for them;
 * none after a held frame, a restart or a reset, and none with backfill 0.
 */
static void backfill_reads_the_last_decision(void **state)
{
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t tracker;
    hsart_tracker_decision_t d;
    uint32_t frames[HSART_SEQ_MAX_LENGTH], matched[HSART_SEQ_MAX_LENGTH], t, taker = 0, backfill;
    size_t n = 99;
    (void)state;
    make_late_revisit(1, 3);
    assert_int_equal(hsart_tracker_backfill(NULL, frames, matched, 1, &n), HSART_ERR_NULL_POINTER);
    memset(&tracker, 0, sizeof tracker);
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, 1, &n), HSART_ERR_NOT_INITIALIZED);
    for (backfill = 0; backfill <= 1; backfill++) {
        c.backfill = backfill ? HSART_TRACKER_BACKFILL : 0u;
        assert_int_equal(hsart_tracker_init(&tracker, &c, arena, sizeof arena / 4), HSART_OK);
        assert_int_equal(hsart_tracker_backfill(&tracker, NULL, NULL, 0, &n), HSART_OK);
        assert_int_equal(n, 0); /* no frame yet */
        for (t = 0; t < FRAMES && taker == 0; t++) {
            assert_int_equal(hsart_tracker_descriptor(&tracker, stream[t], DIM, &d), HSART_OK);
            assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, HSART_SEQ_MAX_LENGTH, &n), HSART_OK);
            assert_int_equal(n, d.backfilled);
            assert_true(n <= c.backfill);
            taker = n > 0 ? t : 0u;
        }
        assert_int_equal(taker == 0, backfill == 0);
    }
    assert_int_equal(hsart_tracker_backfill(NULL, NULL, NULL, 0, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_backfill(&tracker, NULL, matched, 1, &n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, NULL, 1, &n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, d.backfilled - 1u, &n),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(n, d.backfilled); /* the count it needs */
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, d.backfilled, &n), HSART_OK);
    assert_int_equal(frames[0], taker - 1u);
    assert_true(matched[0] < frames[0] && matched[n - 1u] < matched[0]);
    /* A held frame (the same descriptor again, once the hold has its warm-up) repeats the decision, and takes
     * nothing back. */
    assert_int_equal(hsart_tracker_descriptor(&tracker, stream[taker], DIM, &d), HSART_OK);
    assert_int_equal(d.held, 1);
    assert_int_equal(d.backfilled, 0);
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, HSART_SEQ_MAX_LENGTH, &n), HSART_OK);
    assert_int_equal(n, 0);
    assert_int_equal(hsart_tracker_reset(&tracker), HSART_OK);
    assert_int_equal(hsart_tracker_backfill(&tracker, frames, matched, HSART_SEQ_MAX_LENGTH, &n), HSART_OK);
    assert_int_equal(n, 0);
}

/*
 * Capacity 30 for 60 places: once full, every frame is filed under a cell
 * without learning, the frame counter still counts every frame, and the
 * sequence matcher goes on deciding. A frame filed without learning is no
 * recognised frame, and takes no part in the trajectory test: the second
 * pass, filed under the first pass's cells once the memory is full, counts
 * only the frames that learned (each decision equals the direct
 * computations, which leave the others out).
 */
static void full_memory_keeps_deciding(void **state)
{
    static int32_t cell_of[FRAMES];
    static int learned[FRAMES];
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t tracker;
    uint32_t t, decided_after_full = 0, full_frames = 0, filed_under_old = 0, unlearned_pairs = 0;
    (void)state;
    make_stream(2);
    c.memory.capacity = 30;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, sizeof arena / sizeof arena[0]), HSART_OK);
    for (t = 0; t < FRAMES; t++) {
        hsart_tracker_decision_t d;
        assert_int_equal(hsart_tracker_descriptor(&tracker, stream[t], DIM, &d), HSART_OK);
        assert_int_equal(d.frame, t);
        assert_int_equal(d.sequence.frame, t);
        assert_true(d.cell >= 0 && d.cell < 30);
        cell_of[t] = d.cell;
        learned[t] = d.learned;
        if (d.sequence.best_frame != HSART_SEQ_NO_FRAME) {
            const uint32_t all_pairs = direct_trajectory_match(&tracker.memory, &tracker.sequence, cell_of, NULL, t,
                                                               d.sequence.best_frame);
            assert_int_equal(d.trajectory_match, direct_trajectory_match(&tracker.memory, &tracker.sequence, cell_of,
                                                                         learned, t, d.sequence.best_frame));
            unlearned_pairs += all_pairs != d.trajectory_match; /* a pair filed without learning left out */
            assert_int_equal(d.follow_match, direct_follow_match(&tracker.memory, cell_of, learned, t,
                                                                 d.sequence.best_frame));
            assert_int_equal(d.recognised, direct_recognised(cell_of, learned, t, c.sequence.length, 30,
                                                             c.candidate.exclusion_frames,
                                                             c.sequence.exclusion_frames));
            /* without the rule, these would count: filed under a cell first seen long before */
            filed_under_old += direct_recognised(cell_of, NULL, t, c.sequence.length, 30,
                                                 c.candidate.exclusion_frames, c.sequence.exclusion_frames) >
                               d.recognised;
        }
        if (t >= 2 * PLACES - 10 && !learned[t - c.sequence.length]) {
            assert_int_equal(d.recognised, 0); /* the second pass, long after the memory filled */
        }
        if (!d.learned) {
            uint32_t j;
            full_frames++;
            assert_false(d.is_new);
            assert_false(d.candidate.candidate);
            assert_int_equal(tracker.memory.count, 30);
            for (j = 0; j < 30; j++) { /* filed under a resonating cell or the best match */
                assert_true(tracker.scores[j] <= tracker.scores[d.cell]);
            }
            decided_after_full += d.sequence.best_frame != HSART_SEQ_NO_FRAME;
        }
    }
    assert_true(full_frames > 0);
    assert_true(decided_after_full > 0);
    assert_true(filed_under_old > 0);
    assert_true(unlearned_pairs > 0);
    assert_int_equal(tracker.frame, FRAMES);
}

/*
 * A history shorter than a lap: the second pass's frames are filed under the first pass's cells, but that
 * pass is out of the matcher's reach, so no frame of the second pass is recognised (the cells were first
 * seen before the history's oldest frame).
 */
static void a_short_history_recognises_nothing_out_of_reach(void **state)
{
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t tracker;
    uint32_t t, filed_under_old = 0;
    (void)state;
    make_stream(1);
    c.history = 30;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, sizeof arena / sizeof arena[0]), HSART_OK);
    for (t = 0; t < FRAMES; t++) {
        hsart_tracker_decision_t d;
        assert_int_equal(hsart_tracker_descriptor(&tracker, stream[t], DIM, &d), HSART_OK);
        if (t >= PLACES && !d.is_new && tracker.candidate.cells[d.cell].old_first != HSART_LOOP_NO_FRAME &&
            tracker.candidate.cells[d.cell].old_first < PLACES) {
            filed_under_old++; /* a first-pass cell, resonating again */
        }
        if (t >= PLACES + LENGTH && d.sequence.best_frame != HSART_SEQ_NO_FRAME) {
            assert_int_equal(d.recognised, 0);
        }
    }
    assert_true(filed_under_old > PLACES / 2);
}

/* A memory taught on the first pass, loaded into a recognise-only tracker: it never changes, and localises. */
static void recognise_only_localises_against_a_map(void **state)
{
    static uint8_t blob[HSART_PERSIST_BLOB_SIZE(DIM, CAPACITY)], after[HSART_PERSIST_BLOB_SIZE(DIM, CAPACITY)];
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t teach, repeat;
    hsart_tracker_decision_t d;
    size_t n = 0, m = 0;
    uint32_t t, right = 0;
    (void)state;
    make_stream(3);
    assert_int_equal(hsart_tracker_init(&teach, &c, arena, sizeof arena / sizeof arena[0]), HSART_OK);
    for (t = 0; t < PLACES; t++) {
        assert_int_equal(hsart_tracker_descriptor(&teach, stream[t], DIM, &d), HSART_OK);
    }
    assert_int_equal(hsart_persist_save(&teach.memory, blob, sizeof blob, &n), HSART_OK);

    c.learn = 0;
    memset(arena2, 0x5A, sizeof arena2);
    assert_int_equal(hsart_tracker_init(&repeat, &c, arena2, sizeof arena2 / sizeof arena2[0]), HSART_OK);
    assert_int_equal(hsart_tracker_descriptor(&repeat, stream[0], DIM, &d), HSART_OK); /* an empty map */
    assert_int_equal(d.cell, HSART_ART_NO_CELL);
    assert_int_equal(d.sequence.best_frame, HSART_SEQ_NO_FRAME);
    assert_int_equal(hsart_tracker_reset(&repeat), HSART_OK);
    assert_int_equal(hsart_persist_load(&repeat.memory, blob, n), HSART_OK);
    for (t = 0; t < PLACES; t++) { /* the route again, as frames 0.. of the repeating robot */
        assert_int_equal(hsart_tracker_descriptor(&repeat, stream[PLACES + t], DIM, &d), HSART_OK);
        assert_false(d.learned);
        right += d.cell >= 0 && teach.memory.cells[d.cell].first_frame <= t &&
                 teach.memory.cells[d.cell].last_frame >= t;
    }
    assert_int_equal(hsart_persist_save(&repeat.memory, after, sizeof after, &m), HSART_OK);
    assert_int_equal(m, n);
    assert_memory_equal(after, blob, n); /* nothing learned */
    assert_true(right >= PLACES * 9 / 10);
}

/* hsart_tracker_frame equals describe + hsart_tracker_descriptor. */
static void frame_describes_then_decides(void **state)
{
    static uint8_t rgb[24 * 16 * 3];
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t a, b;
    hsart_tracker_decision_t da, db;
    hsart_image_t img;
    uint32_t scratch[16], s = 9, i, t;
    uint16_t desc[DIM];
    (void)state;
    img.data = rgb;
    img.width = 24;
    img.height = 16;
    img.stride = 24 * 3;
    img.format = HSART_PIXEL_RGB888;
    assert_int_equal(hsart_tracker_init(&a, &c, arena, sizeof arena / sizeof arena[0]), HSART_OK);
    assert_int_equal(hsart_tracker_init(&b, &c, arena2, sizeof arena2 / sizeof arena2[0]), HSART_OK);
    for (t = 0; t < 30; t++) {
        for (i = 0; i < sizeof rgb; i++) {
            rgb[i] = (uint8_t)noisy_route_rnd(&s);
        }
        assert_int_equal(hsart_tracker_frame(&a, &img, &da), HSART_OK);
        assert_int_equal(hsart_describe(&img, &c.describe, scratch, 16, desc, DIM), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(&b, desc, DIM, &db), HSART_OK);
        assert_same_decision(&da, &db);
    }
    img.width = 0; /* a bad image: nothing changes */
    assert_int_equal(hsart_tracker_frame(&a, &img, &da), HSART_ERR_IMAGE_SIZE);
    assert_int_equal(a.frame, 30);
    /* A tracker of descriptors of another length takes descriptors, not frames. */
    c.memory.dim = 20;
    assert_int_equal(hsart_tracker_init(&b, &c, arena2, sizeof arena2 / sizeof arena2[0]), HSART_OK);
    assert_int_equal(b.memory.config.dim, 20);
    img.width = 24;
    assert_int_equal(hsart_tracker_frame(&b, &img, &db), HSART_ERR_DIMENSION);
    assert_int_equal(hsart_tracker_descriptor(&b, desc, 20, &db), HSART_OK);
    c.memory.dim = HSART_ART_MAX_DIM + 1;
    assert_int_equal(hsart_tracker_init(&b, &c, arena2, sizeof arena2 / sizeof arena2[0]), HSART_ERR_DIMENSION);
}

static void bad_input(void **state)
{
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t tracker;
    hsart_tracker_decision_t d;
    size_t words = 0;
    (void)state;
    assert_int_equal(hsart_tracker_arena_words(&c, &words), HSART_OK);
    assert_int_equal(hsart_tracker_init(NULL, &c, arena, words), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init(&tracker, NULL, arena, words), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init(&tracker, &c, NULL, words), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_descriptor(&tracker, stream[0], DIM, &d), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words - 1), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(tracker.initialized, 0);
    c.learn = 2;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c = small_config();
    c.min_trajectory_match = 65536;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.min_trajectory_match = 65535; /* the largest: only a pair of identical single-descriptor cells passes */
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c = small_config();
    c.min_recognised = HSART_SEQ_MAX_LENGTH + 1u;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.min_recognised = HSART_SEQ_MAX_LENGTH; /* above the length: never taken */
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c = small_config();
    c.min_follow_score = -1;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.min_follow_score = (1 << 30) + 1;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.min_follow_score = 1 << 30;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c.min_follow_match = 65536;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.min_follow_match = 65535;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c.backfill = HSART_SEQ_MAX_LENGTH;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.backfill = HSART_SEQ_MAX_LENGTH - 1u; /* more than length - 1: length - 1 at most */
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c.keep_path = 2;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    c.keep_path = 0;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    c = small_config();
    c.memory.choice = 0;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_CHOICE);
    c = small_config();
    c.sequence.min_candidates = 1;
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_LOOP_CONFIG);
    assert_int_equal(tracker.initialized, 0);
    {
        /* An RGB565 bin table for other bins is refused at init, not at the first frame. */
        static uint8_t table[HSART_HS_TABLE565_BYTES];
        c = small_config();
        assert_int_equal(hsart_hs_table565(8, 4, table, sizeof table), HSART_OK);
        c.describe.table565 = table; /* the config's bins are 4 x 4 */
        assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_BIN_TABLE);
        assert_int_equal(tracker.initialized, 0);
        assert_int_equal(hsart_hs_table565(4, 4, table, sizeof table), HSART_OK);
#ifdef HSART_NO_TABLE565 /* options.h: any table refused */
        assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_ERR_BIN_TABLE);
#else
        assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
#endif
    }
    c = small_config();
    assert_int_equal(hsart_tracker_init(&tracker, &c, arena, words), HSART_OK);
    assert_int_equal(hsart_tracker_descriptor(&tracker, stream[0], DIM - 1, &d), HSART_ERR_DESCRIPTOR_LENGTH);
    assert_int_equal(hsart_tracker_descriptor(&tracker, NULL, DIM, &d), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_descriptor(&tracker, stream[0], DIM, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(tracker.frame, 0); /* refused frames are not counted */
    assert_int_equal(hsart_tracker_reset(NULL), HSART_ERR_NULL_POINTER);
}

/* A frame of the stream without the stop, numbered as in the stream with it (STOP copies after STOP_AT). */
enum { STOP_AT = 50, STOP = 5 };
static uint32_t shifted(uint32_t f)
{
    return f == UINT32_MAX || f <= STOP_AT ? f : f + STOP;
}

/* A camera that stands still for STOP frames: those frames are held, each repeating the decision before
 * them, and every other decision is the one of the route without the stop, its frames renumbered; with
 * 16-bit and with 8-bit weights. With hold 0 the copies are presented. */
static void a_stop_is_held(void **state)
{
    static uint16_t stopped[FRAMES + STOP][DIM];
    static hsart_tracker_decision_t plain[FRAMES], with_stop[FRAMES + STOP];
    uint32_t f, bits, loops = 0;
    (void)state;
    make_stream(5);
    for (f = 0; f < FRAMES + STOP; f++) {
        const uint32_t from = f <= STOP_AT ? f : f <= STOP_AT + STOP ? STOP_AT : f - STOP;
        memcpy(stopped[f], stream[from], sizeof stopped[f]);
    }
    for (bits = 16; bits >= (TEST_KEEPS_8 ? 8u : 16u); bits -= 8) {
        hsart_tracker_config_t c = small_config();
        hsart_tracker_t a, b;
        c.memory.dim = DIM;
        c.memory.weight_bits = (uint16_t)bits;
        assert_int_equal(hsart_tracker_init(&a, &c, arena, sizeof arena / 4), HSART_OK);
        assert_int_equal(hsart_tracker_init(&b, &c, arena2, sizeof arena2 / 4), HSART_OK);
        for (f = 0; f < FRAMES; f++) {
            assert_int_equal(hsart_tracker_descriptor(&a, stream[f], DIM, &plain[f]), HSART_OK);
            assert_int_equal(plain[f].held, 0); /* a route that moves: nothing held */
            loops += plain[f].sequence.loop;
        }
        for (f = 0; f < FRAMES + STOP; f++) {
            hsart_tracker_decision_t want;
            assert_int_equal(hsart_tracker_descriptor(&b, stopped[f], DIM, &with_stop[f]), HSART_OK);
            if (f > STOP_AT && f <= STOP_AT + STOP) {
                want = plain[STOP_AT];
                want.frame = want.candidate.frame = want.sequence.frame = f;
                want.is_new = want.learned = 0;
                want.held = 1;
            } else {
                want = plain[f <= STOP_AT ? f : f - STOP];
                want.frame = want.candidate.frame = want.sequence.frame = f;
                want.candidate.candidate_frame = shifted(want.candidate.candidate_frame);
                want.candidate.matched_frame = shifted(want.candidate.matched_frame);
                want.sequence.best_frame = shifted(want.sequence.best_frame);
                want.sequence.matched_frame = shifted(want.sequence.matched_frame);
            }
            assert_memory_equal(&with_stop[f], &want, sizeof want);
        }
        assert_int_equal(b.frame, FRAMES + STOP);
        assert_int_equal(b.kept, FRAMES);
        /* No hold: the copies are frames like any other. */
        c.hold = 0;
        assert_int_equal(hsart_tracker_init(&b, &c, arena2, sizeof arena2 / 4), HSART_OK);
        for (f = 0; f < FRAMES + STOP; f++) {
            assert_int_equal(hsart_tracker_descriptor(&b, stopped[f], DIM, &with_stop[f]), HSART_OK);
            assert_int_equal(with_stop[f].held, 0);
        }
        assert_int_equal(b.kept, FRAMES + STOP);
    }
    assert_true(loops > 20); /* the stop lies on the revisit: its held frames repeat loops */
    assert_true(plain[STOP_AT].sequence.loop);
}

/* The hold's threshold: a frame just below hold / 256 of the mean distance is held, one at it is kept; after
 * a held frame the threshold is HSART_TRACKER_HOLD_STAY times as high. */
static void hold_threshold(void **state)
{
    static uint16_t frames[40][DIM];
    hsart_tracker_config_t c = small_config();
    hsart_tracker_t t;
    hsart_tracker_decision_t d;
    uint32_t f, j;
    (void)state;
    c.memory.dim = DIM;
    c.hold = 64; /* 0.25 */
    /* Consecutive frames 1,024 apart (L1): element 0 steps by 1,024, the rest stay. */
    for (f = 0; f < 40; f++) {
        for (j = 0; j < DIM; j++) {
            frames[f][j] = (uint16_t)(j == 0 ? 1024u * f : 30000u);
        }
    }
    assert_int_equal(hsart_tracker_init(&t, &c, arena, sizeof arena / 4), HSART_OK);
    for (f = 0; f <= HSART_TRACKER_HOLD_WARMUP; f++) { /* 21 kept frames: 20 distances, mean 1,024 */
        assert_int_equal(hsart_tracker_descriptor(&t, frames[f], DIM, &d), HSART_OK);
        assert_int_equal(d.held, 0);
    }
    assert_int_equal(t.hold_mean, 1024);
    assert_int_equal(t.hold_frames, HSART_TRACKER_HOLD_WARMUP + 1u);
    {
        uint16_t next[DIM];
        memcpy(next, frames[HSART_TRACKER_HOLD_WARMUP], sizeof next);
        next[1] = (uint16_t)(next[1] + 255u); /* 255 < 1,024 / 4: held */
        assert_int_equal(hsart_tracker_descriptor(&t, next, DIM, &d), HSART_OK);
        assert_int_equal(d.held, 1);
        assert_int_equal(d.frame, HSART_TRACKER_HOLD_WARMUP + 1u);
        next[1] = (uint16_t)(next[1] + 256u); /* 511 < 2 x 256 while the frame before was held: held */
        assert_int_equal(hsart_tracker_descriptor(&t, next, DIM, &d), HSART_OK);
        assert_int_equal(d.held, 1);
        assert_int_equal(t.held_frames, 2);
        next[1] = (uint16_t)(next[1] + 1u); /* 512: kept */
        assert_int_equal(hsart_tracker_descriptor(&t, next, DIM, &d), HSART_OK);
        assert_int_equal(d.held, 0);
        assert_int_equal(t.held_frames, 0);
        assert_int_equal(t.kept, HSART_TRACKER_HOLD_WARMUP + 2u);
        assert_int_equal(t.hold_mean, 1024 + (512 - 1024) / 21); /* the exact mean of 21 distances */
        next[1] = (uint16_t)(next[1] + 256u); /* 256 from the new reference, after a kept frame: kept */
        assert_int_equal(hsart_tracker_descriptor(&t, next, DIM, &d), HSART_OK);
        assert_int_equal(d.held, 0);
    }
    c.hold = 257;
    assert_int_equal(hsart_tracker_init(&t, &c, arena, sizeof arena / 4), HSART_ERR_LOOP_CONFIG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(arena_sizes),
        cmocka_unit_test(equals_its_parts),
        cmocka_unit_test(full_memory_keeps_deciding),
        cmocka_unit_test(a_short_history_recognises_nothing_out_of_reach),
        cmocka_unit_test(recognise_only_localises_against_a_map),
        cmocka_unit_test(frame_describes_then_decides),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(a_stop_is_held),
        cmocka_unit_test(backfill_reads_the_last_decision),
        cmocka_unit_test(hold_threshold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
