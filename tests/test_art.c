/* art.c: buffer sizes, init checks, the present rules, full memory, ties, the min-sum loops. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../src/art_match.h" /* private: which min-sum loop runs */
#include "hsart/art.h"

enum { DIM = 4, CAP = 3 };

static uint16_t weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
static hsart_cell_t cells[HSART_ART_CELLS_LENGTH(CAP)];

static hsart_art_config_t config(uint16_t vigilance)
{
    hsart_art_config_t c = hsart_art_config_default();
    c.dim = DIM;
    c.capacity = CAP;
    c.vigilance = vigilance;
    return c;
}

static void sizes(void **state)
{
    hsart_art_config_t c = hsart_art_config_default();
    size_t w = 0, n = 0;
    (void)state;
    assert_int_equal(HSART_ART_WEIGHTS_LENGTH(128, 1000), 256000);
    assert_int_equal(HSART_ART_WEIGHTS_LENGTH(0, 10), 0);
    assert_int_equal(HSART_ART_WEIGHTS_LENGTH(HSART_ART_MAX_DIM + 1, 10), 0);
    assert_int_equal(HSART_ART_WEIGHTS_LENGTH(128, HSART_ART_MAX_CAPACITY + 1ull), 0);
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_OK);
    assert_int_equal(w, 2 * 128 * 1024);
    assert_int_equal(n, 1024);
    c.dim = 0;
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_ERR_DIMENSION);
    c.dim = HSART_ART_MAX_DIM + 1;
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_ERR_DIMENSION);
    c.dim = HSART_ART_MAX_DIM;
    c.capacity = HSART_ART_MAX_CAPACITY + 1u;
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_ERR_CAPACITY);
    c.capacity = HSART_ART_MAX_CAPACITY;
    /* 2^31 cells of 2^16 elements of 2 bytes: 2^48 bytes fit 64-bit size_t only. */
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), sizeof(size_t) >= 8 ? HSART_OK : HSART_ERR_SIZE_OVERFLOW);
    assert_int_equal(hsart_art_buffer_lengths(NULL, &w, &n), HSART_ERR_NULL_POINTER);
    assert_int_equal(sizeof(hsart_cell_t), 16);
}

static void init_checks(void **state)
{
    hsart_art_t art;
    hsart_art_config_t c = config(60000);
    hsart_art_result_t r;
    uint16_t a[DIM] = {0};
    (void)state;
    assert_int_equal(hsart_art_init(NULL, &c, weights, sizeof weights / 2, cells, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init(&art, NULL, weights, sizeof weights / 2, cells, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init(&art, &c, NULL, sizeof weights / 2, cells, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, NULL, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2 - 1, cells, CAP),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP - 1),
                     HSART_ERR_BUFFER_TOO_SMALL);
    /* A damaged instance: dim 0 would divide by |I| = 0. */
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    art.config.dim = 0;
    assert_int_equal(hsart_art_present(&art, a, 0, true, &r), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP - 1),
                     HSART_ERR_BUFFER_TOO_SMALL);
    /* A failed init leaves the instance unusable, never half set up. */
    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_art_reset(&art), HSART_ERR_NOT_INITIALIZED);
    c.choice = 0;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_ERR_CHOICE);
    c.choice = 1;
    c.learning_rate = 0;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_ERR_LEARNING_RATE);
    c.learning_rate = 1;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    c.capacity = 0; /* no cell: buffers may be NULL */
    assert_int_equal(hsart_art_init(&art, &c, NULL, 0, NULL, 0), HSART_OK);
    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_ERR_MEMORY_FULL);
    assert_int_equal(hsart_art_present(&art, a, DIM, false, &r), HSART_OK);
    assert_int_equal(r.cell, HSART_ART_NO_CELL);
    assert_int_equal(hsart_art_present(&art, a, DIM - 1, false, &r), HSART_ERR_DESCRIPTOR_LENGTH);
    assert_int_equal(hsart_art_present(&art, NULL, DIM, false, &r), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_present(&art, a, DIM, false, NULL), HSART_ERR_NULL_POINTER);
}

/* A hand-computed sequence: commit, resonate and learn, mismatch, full. */
static void present_rules(void **state)
{
    hsart_art_t art;
    hsart_art_config_t c = config(0);
    hsart_art_result_t r;
    const uint16_t a[DIM] = {60000, 0, 30000, 65535};
    const uint16_t b[DIM] = {50000, 1000, 30000, 65535};
    const uint16_t far[DIM] = {0, 65535, 0, 0};
    (void)state;
    c.vigilance = 62000; /* threshold 62000 * 4 = 248000 of |I| = 262140 */
    c.learning_rate = 32768;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);

    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_OK);
    assert_true(r.is_new);
    assert_int_equal(r.cell, 0);
    assert_int_equal(r.match, 4 * 65535);
    assert_int_equal(r.match_q, 65535);
    assert_int_equal(weights[0], 60000);
    assert_int_equal(weights[DIM + 0], 5535);
    assert_int_equal(cells[0].weight_sum, 4 * 65535);

    /* S = min(a,b) + min(~a,~b) = (50000+0+30000+65535) + (5535+64535+35535+0) = 251140 >= 248000. */
    assert_int_equal(hsart_art_present(&art, b, DIM, true, &r), HSART_OK);
    assert_false(r.is_new);
    assert_int_equal(r.cell, 0);
    assert_int_equal(r.match, 251140);
    assert_int_equal(r.match_q, (uint16_t)((251140ull * 65535) / 262140));
    assert_int_equal(r.previous_frame, 0);
    assert_int_equal(r.frame, 1);
    /* w0 = (32768 * 50000 + 32767 * 60000 + 32767) / 65535 = 55000 (exactly 54999.9...+) */
    assert_int_equal(weights[0], (uint16_t)((32768u * 50000u + 32767u * 60000u + 32767u) / 65535u));
    assert_int_equal(weights[1], 0);
    assert_int_equal(cells[0].activations, 2);
    assert_int_equal(cells[0].last_frame, 1);

    assert_int_equal(hsart_art_present(&art, far, DIM, true, &r), HSART_OK);
    assert_true(r.is_new);
    assert_int_equal(r.cell, 1);
    assert_int_equal(art.frames, 3);
    assert_int_equal(art.count, 2);
}

static void full_memory_changes_nothing(void **state)
{
    hsart_art_t art;
    hsart_art_config_t c = config(65535);
    hsart_art_result_t r;
    uint16_t a[DIM] = {1, 2, 3, 4}, copy[sizeof weights / 2];
    hsart_cell_t cells_copy[CAP];
    uint32_t k;
    (void)state;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    for (k = 0; k < CAP; k++) {
        a[0] = (uint16_t)(1000 * k);
        assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_OK);
        assert_true(r.is_new);
    }
    memcpy(copy, weights, sizeof copy);
    memcpy(cells_copy, cells, sizeof cells_copy);
    a[0] = 9999;
    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_ERR_MEMORY_FULL);
    assert_memory_equal(copy, weights, sizeof copy);
    assert_memory_equal(cells_copy, cells, sizeof cells_copy);
    assert_int_equal(art.count, CAP);
    assert_int_equal(art.frames, CAP);
    assert_int_equal(hsart_art_reset(&art), HSART_OK);
    assert_int_equal(art.count, 0);
    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_OK);
    assert_true(r.is_new);
}

/* Two cells with the same S and |w|: the lower index wins, whatever the order of equality. */
static void tie_goes_to_lowest_index(void **state)
{
    hsart_art_t art;
    hsart_art_config_t c = config(65535);
    hsart_art_result_t r;
    const uint16_t left[DIM] = {40000, 20000, 0, 0}, right[DIM] = {20000, 40000, 0, 0};
    const uint16_t middle[DIM] = {30000, 30000, 0, 0}, far[DIM] = {0, 0, 65535, 65535};
    (void)state;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    assert_int_equal(hsart_art_present(&art, left, DIM, true, &r), HSART_OK);
    assert_int_equal(hsart_art_present(&art, right, DIM, true, &r), HSART_OK);
    assert_int_equal(r.cell, 1);
    art.config.vigilance = 0; /* everything passes */
    assert_int_equal(art.frames % 2, 0); /* the pass runs forward */
    assert_int_equal(hsart_art_present(&art, middle, DIM, false, &r), HSART_OK);
    assert_int_equal(r.cell, 0);
    assert_false(r.is_new);
    assert_null(hsart_art_cell_weights(&art, 2));
    assert_ptr_equal(hsart_art_cell_weights(&art, 1), weights + 2 * DIM);
    /* A third cell, far from middle, makes the frame count odd: the pass
     * runs backward (2, 1, 0) and must still give the tie to cell 0. */
    art.config.vigilance = 65535;
    assert_int_equal(hsart_art_present(&art, far, DIM, true, &r), HSART_OK);
    assert_int_equal(r.cell, 2);
    assert_int_equal(art.frames % 2, 1);
    art.config.vigilance = 0;
    assert_int_equal(hsart_art_present(&art, middle, DIM, false, &r), HSART_OK);
    assert_int_equal(r.cell, 0);
}

/*
 * Every cell count from 1 to 40 (the pass reads blocks of 16 cells), in both
 * directions (even and odd frame counts): equal cells tie and the lowest
 * index wins; a single best cell at any index wins; every score is written.
 */
static void every_count_both_directions(void **state)
{
    enum { MOST = 40 };
    static uint16_t w[HSART_ART_WEIGHTS_LENGTH(DIM, MOST)];
    static hsart_cell_t many[MOST];
    const uint16_t probe[DIM] = {30000, 1000, 65535, 0};
    uint16_t scores[MOST];
    hsart_art_t art;
    hsart_art_config_t c = config(0);
    hsart_art_result_t r;
    uint32_t count, best, j, i, parity;
    (void)state;
    c.capacity = MOST;
    assert_int_equal(hsart_art_init(&art, &c, w, sizeof w / 2, many, MOST), HSART_OK);
    for (count = 1; count <= MOST; count++) {
        for (best = 0; best <= count; best++) { /* best == count: all cells equal */
            for (j = 0; j < count; j++) {
                for (i = 0; i < DIM; i++) {
                    /* Cell best holds the probe itself; the others differ in element 0. */
                    const uint16_t a = j == best ? probe[i] : (uint16_t)(i == 0 ? 20000 : probe[i]);
                    w[2 * DIM * j + i] = a;
                    w[2 * DIM * j + DIM + i] = (uint16_t)(65535u - a);
                }
                many[j].weight_sum = DIM * 65535u;
            }
            art.count = count;
            for (parity = 0; parity < 2; parity++) {
                art.frames = parity;
                memset(scores, 0, sizeof scores);
                assert_int_equal(hsart_art_present_scores(&art, probe, DIM, false, &r, scores, MOST), HSART_OK);
                assert_int_equal(r.cell, best == count ? 0 : (int32_t)best);
                for (j = 0; j < count; j++) {
                    /* S = dim * 65535 for the probe's own cell; 10000 less for element 0 otherwise. */
                    const uint32_t s = DIM * 65535u - (j == best ? 0u : 10000u);
                    assert_int_equal(scores[j], s / DIM);
                }
            }
        }
    }
}

/* The min-sum loop follows the CPU: AVX2 exactly where the processor has it (simd.h). */
static void simd_path_follows_cpu(void **state)
{
    const uint16_t a[DIM] = {1, 2, 3, 4};
    art_match_t m;
    (void)state;
    art_match_init(&m, a, DIM);
#if HSART_SIMD_AVX2
    assert_int_equal(m.avx2, __builtin_cpu_supports("avx2") != 0);
    assert_false(m.avx2 && m.simd);
#elif HSART_SIMD_SSE2
    assert_true(m.simd);
#else
    skip(); /* the portable loop is the only one */
#endif
}

/* The largest dimension: sums near 2^32 must not wrap. */
static void largest_dimension(void **state)
{
    static uint16_t big_weights[HSART_ART_WEIGHTS_LENGTH(HSART_ART_MAX_DIM, 2)];
    static uint16_t a[HSART_ART_MAX_DIM], b[HSART_ART_MAX_DIM];
    hsart_cell_t big_cells[2];
    hsart_art_t art;
    hsart_art_config_t c = hsart_art_config_default();
    hsart_art_result_t r;
    (void)state;
    c.dim = HSART_ART_MAX_DIM;
    c.capacity = 2;
    c.vigilance = 65535;
    memset(a, 0xFF, sizeof a);
    assert_int_equal(hsart_art_init(&art, &c, big_weights, sizeof big_weights / 2, big_cells, 2), HSART_OK);
    assert_int_equal(hsart_art_present(&art, a, HSART_ART_MAX_DIM, true, &r), HSART_OK);
    assert_int_equal(r.input_norm, HSART_ART_MAX_DIM * 65535u);
    assert_int_equal(big_cells[0].weight_sum, HSART_ART_MAX_DIM * 65535u);
    assert_int_equal(hsart_art_present(&art, a, HSART_ART_MAX_DIM, true, &r), HSART_OK);
    assert_int_equal(r.cell, 0);
    assert_int_equal(r.match, HSART_ART_MAX_DIM * 65535u);
    assert_int_equal(hsart_art_present(&art, b, HSART_ART_MAX_DIM, true, &r), HSART_OK);
    assert_true(r.is_new); /* S = 0 for the complement of everything */
}

/* present_scores: floor(S_j / dim) for every earlier cell, 65535 for a new one, nothing else changes. */
static void scores_of_every_cell(void **state)
{
    hsart_art_t art, plain;
    hsart_art_config_t c = config(65535); /* every distinct descriptor commits */
    hsart_art_result_t r, r2;
    static uint16_t w2[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
    static hsart_cell_t c2[CAP];
    const uint16_t a[DIM] = {60000, 0, 30000, 65535}, b[DIM] = {50000, 1000, 30000, 65535};
    uint16_t scores[CAP] = {7, 7, 7};
    (void)state;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    assert_int_equal(hsart_art_init(&plain, &c, w2, sizeof w2 / 2, c2, CAP), HSART_OK);
    assert_int_equal(hsart_art_present_scores(&art, a, DIM, true, &r, scores, CAP), HSART_OK);
    assert_int_equal(scores[0], 65535); /* the new cell */
    assert_int_equal(scores[1], 7);     /* not written */
    assert_int_equal(hsart_art_present_scores(&art, b, DIM, true, &r, scores, CAP), HSART_OK);
    assert_true(r.is_new);
    /* S_0 = min-sums of (b, 1 - b) against w_0 = (a, 1 - a): 50000 + 0 + 30000 + 65535 + 5535 + 64535 + 35535 + 0. */
    assert_int_equal(scores[0], (50000u + 0 + 30000 + 65535 + 5535 + 64535 + 35535 + 0) / DIM);
    assert_int_equal(scores[1], 65535);
    /* The same decisions as present. */
    assert_int_equal(hsart_art_present(&plain, a, DIM, true, &r2), HSART_OK);
    assert_int_equal(hsart_art_present(&plain, b, DIM, true, &r2), HSART_OK);
    assert_memory_equal(&r, &r2, sizeof r);
    assert_memory_equal(weights, w2, sizeof w2);
    assert_int_equal(hsart_art_present_scores(&art, a, DIM, true, &r, scores, CAP - 1), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_art_present_scores(&art, a, DIM, true, &r, NULL, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_present_scores(NULL, a, DIM, true, &r, scores, CAP), HSART_ERR_NULL_POINTER);
}

/* Two cells' match: floor(|w_a AND w_b| / dim), symmetric, |w| / dim for a cell and itself, 0 for a cell not
 * committed or no memory. */
static void match_of_two_cells(void **state)
{
    hsart_art_t art;
    hsart_art_config_t c = config(65535);
    hsart_art_result_t r;
    const uint16_t a[DIM] = {60000, 0, 30000, 65535}, b[DIM] = {50000, 1000, 30000, 65535};
    (void)state;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    assert_int_equal(hsart_art_present(&art, a, DIM, true, &r), HSART_OK);
    assert_int_equal(hsart_art_present(&art, b, DIM, true, &r), HSART_OK);
    assert_int_equal(art.count, 2);
    /* w_0 = (a, 1 - a), w_1 = (b, 1 - b): the minima 50000 0 30000 65535, 5535 64535 35535 0. */
    assert_int_equal(hsart_art_cells_match(&art, 0, 1), (50000u + 0 + 30000 + 65535 + 5535 + 64535 + 35535 + 0) / DIM);
    assert_int_equal(hsart_art_cells_match(&art, 1, 0), hsart_art_cells_match(&art, 0, 1));
    assert_int_equal(hsart_art_cells_match(&art, 0, 0), 65535); /* one descriptor learned: |w| = dim * 65535 */
    assert_int_equal(hsart_art_cells_match(&art, 0, 2), 0);     /* not committed */
    assert_int_equal(hsart_art_cells_match(&art, 2, 0), 0);
    assert_int_equal(hsart_art_cells_match(NULL, 0, 0), 0);
}

/* S = |min(I, w)| written out: I = (a, 65535 - a), w the 2 * dim weights of one cell. */
static uint32_t reference_match(const uint16_t *a, const uint16_t *w, uint32_t dim)
{
    uint32_t s = 0, i;
    for (i = 0; i < 2 * dim; i++) {
        const uint32_t x = i < dim ? a[i] : 65535u - a[i - dim];
        s += x < w[i] ? x : w[i];
    }
    return s;
}

/* A small deterministic generator, biased towards the extremes 0 and 65535. */
static uint16_t next_value(uint32_t *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    switch (*seed >> 29) {
    case 0:
        return 0;
    case 1:
        return 65535;
    default:
        return (uint16_t)(*seed >> 12);
    }
}

/*
 * The match S = |min(I, w)| of one cell with arbitrary weights (not only those
 * learning reaches) equals a plain sum, for every length from 1 to 300: each
 * block size and tail of the vector loops, and past the longest descriptor the
 * SSE2 path serves (256). The default build runs AVX2 on a CPU that has it,
 * the _sse2 variant SSE2 and the _options variant the portable loops.
 */
static void match_of_every_length(void **state)
{
    enum { LONGEST = 300 };
    static uint16_t w[2 * LONGEST];
    static uint16_t a[LONGEST];
    hsart_cell_t cell;
    hsart_art_t art;
    hsart_art_config_t c = hsart_art_config_default();
    hsart_art_result_t r;
    uint32_t seed = 12345, dim, i, round;
    (void)state;
    c.capacity = 1;
    c.vigilance = 0; /* the only cell always wins: r.match is its S */
    for (dim = 1; dim <= LONGEST; dim++) {
        c.dim = dim;
        for (round = 0; round < 4; round++) {
            uint32_t expected, weight_sum = 0;
            for (i = 0; i < dim; i++) {
                a[i] = next_value(&seed);
            }
            for (i = 0; i < 2 * dim; i++) {
                w[i] = round == 0 ? 65535 : next_value(&seed); /* round 0: the largest sum */
                weight_sum += w[i];
            }
            expected = reference_match(a, w, dim);
            assert_int_equal(hsart_art_init(&art, &c, w, 2 * dim, &cell, 1), HSART_OK);
            art.count = 1;
            cell.weight_sum = weight_sum;
            cell.activations = 1;
            cell.first_frame = cell.last_frame = 0;
            assert_int_equal(hsart_art_present(&art, a, dim, false, &r), HSART_OK);
            assert_int_equal(r.cell, 0);
            assert_int_equal(r.match, expected);
        }
    }
}

/*
 * The matcher itself (private art_match.h), block by block: every length 1 to
 * 300 and every block size 1 to 16 (the AVX2 loop takes four cells at a
 * time, then the rest one by one), arbitrary weights, against a plain sum.
 */
static void sums_of_every_block(void **state)
{
    enum { LONGEST = 300 };
    static uint16_t w[ART_MATCH_BLOCK * 2 * LONGEST];
    static uint16_t a[LONGEST];
    uint32_t sums[ART_MATCH_BLOCK];
    art_match_t m;
    uint32_t seed = 777, dim, count, k, i;
    (void)state;
    for (dim = 1; dim <= LONGEST; dim++) {
        for (i = 0; i < dim; i++) {
            a[i] = next_value(&seed);
        }
        for (i = 0; i < ART_MATCH_BLOCK * 2 * dim; i++) {
            w[i] = next_value(&seed);
        }
        art_match_init(&m, a, dim);
        for (count = 1; count <= ART_MATCH_BLOCK; count++) {
            art_match_sums(&m, w, count, sums);
            for (k = 0; k < count; k++) {
                assert_int_equal(sums[k], reference_match(a, w + 2 * dim * k, dim));
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(scores_of_every_cell),
        cmocka_unit_test(match_of_two_cells),
        cmocka_unit_test(sizes),
        cmocka_unit_test(init_checks),
        cmocka_unit_test(present_rules),
        cmocka_unit_test(full_memory_changes_nothing),
        cmocka_unit_test(tie_goes_to_lowest_index),
        cmocka_unit_test(largest_dimension),
        cmocka_unit_test(match_of_every_length),
        cmocka_unit_test(every_count_both_directions),
        cmocka_unit_test(sums_of_every_block),
        cmocka_unit_test(simd_path_follows_cpu),
    };
    return cmocka_run_group_tests_name("art", tests, NULL, NULL);
}
