/*
 * The 8-bit weight format (art.h, docs/contract.md section 4.6): narrowing,
 * sizes and checks, the min-sum loops, the rules against the 16-bit memory,
 * slow learning, storage, a map, a tracker and the flash journal.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../src/art_match.h" /* private: the 8-bit min-sum loops */
#include "flash_sim.h"
#include "hsart/art.h"
#include "hsart/journal.h"
#include "hsart/map.h"
#include "hsart/persist.h"
#include "hsart/snapshot.h"
#include "hsart/tracker.h"
#include "weight_formats.h"

enum { DIM = 40, CAP = 64, FRAMES = 400 };

/* A small deterministic generator. */
static uint32_t next(uint32_t *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    return *seed >> 8;
}

/* An 8-bit value biased towards the extremes and towards a few levels, so that ties and resonance occur. */
static uint8_t next_byte(uint32_t *seed)
{
    const uint32_t r = next(seed);
    switch (r & 7u) {
    case 0:
        return 0;
    case 1:
        return 255;
    default:
        return (uint8_t)((r >> 3) & 0xF0u);
    }
}

static hsart_art_config_t config(uint16_t bits, uint16_t vigilance, uint16_t beta)
{
    hsart_art_config_t c = hsart_art_config_default();
    c.dim = DIM;
    c.capacity = CAP;
    c.vigilance = vigilance;
    c.learning_rate = beta;
    c.weight_bits = bits;
    return c;
}

/* Every unorm16 value rounds to round(a * 255 / 65535), also in place. */
static void narrowing_rounds_every_value(void **state)
{
    static uint16_t all[65536];
    static uint8_t out[65536];
    uint32_t a;
    (void)state;
    for (a = 0; a < 65536u; a++) {
        all[a] = (uint16_t)a;
    }
    assert_int_equal(hsart_art_narrow(all, 65536u, out), HSART_OK);
    for (a = 0; a < 65536u; a++) {
        assert_int_equal(out[a], (a * 255u + 32767u) / 65535u);
    }
    assert_int_equal(hsart_art_narrow(all, 65536u, (uint8_t *)(void *)all), HSART_OK); /* in place */
    assert_memory_equal(all, out, sizeof out);
    assert_int_equal(hsart_art_narrow(NULL, 1, out), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_narrow(all, 1, NULL), HSART_ERR_NULL_POINTER);
}

static void sizes_and_checks(void **state)
{
    static uint16_t weights[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static hsart_cell_t cells[CAP];
    hsart_art_config_t c = config(8, 60000, 65535);
    hsart_art_t art;
    hsart_art_result_t r;
    uint16_t wide[DIM] = {0}, scores[CAP];
    uint8_t narrow[DIM] = {0};
    size_t w = 0, n = 0;
    (void)state;
    assert_int_equal(HSART_ART_WEIGHTS8_LENGTH(128, 1000), 128000);
    assert_int_equal(HSART_ART_WEIGHTS8_LENGTH(0, 10), 0);
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_OK);
    assert_int_equal(w, DIM * CAP);
    c.weight_bits = 16;
#if TEST_KEEPS_16
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_OK);
    assert_int_equal(w, 2 * DIM * CAP);
#else
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_ERR_WEIGHT_BITS); /* left out of this build */
#endif
    c.weight_bits = 3;
    assert_int_equal(hsart_art_buffer_lengths(&c, &w, &n), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP, cells, CAP), HSART_ERR_WEIGHT_BITS);
    c.weight_bits = 0; /* 16 */
#if TEST_KEEPS_16
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP, cells, CAP), HSART_ERR_BUFFER_TOO_SMALL);
    c.capacity = CAP / 2;
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP, cells, CAP), HSART_OK);
    assert_int_equal(art.config.weight_bits, 16);
    assert_int_equal(hsart_art_present8(&art, narrow, DIM, true, &r), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(hsart_art_present(&art, wide, DIM, true, &r), HSART_OK);
    assert_null(hsart_art_cell_weights8(&art, 0));
    assert_non_null(hsart_art_cell_weights(&art, 0));
#else
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP, cells, CAP), HSART_ERR_WEIGHT_BITS);
#endif

    c = config(8, 60000, 65535);
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP - 1, cells, CAP), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_art_init(&art, &c, weights, DIM * CAP, cells, CAP), HSART_OK);
    assert_int_equal(hsart_art_present(&art, wide, DIM, true, &r), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(hsart_art_present_scores(&art, wide, DIM, true, &r, scores, CAP), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(art.count, 0);
    assert_int_equal(hsart_art_present8(&art, narrow, DIM - 1, true, &r), HSART_ERR_DESCRIPTOR_LENGTH);
    assert_int_equal(hsart_art_present_scores8(&art, narrow, DIM, true, &r, scores, CAP - 1),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_art_present_scores8(&art, narrow, DIM, true, &r, NULL, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_present8(&art, NULL, DIM, true, &r), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_present8(&art, narrow, DIM, true, &r), HSART_OK);
    assert_true(r.is_new);
    assert_int_equal(r.match, DIM * 65535u);
    assert_int_equal(r.input_norm, DIM * 65535u);
    assert_int_equal(art.cells[0].weight_sum, DIM * 65535u);
    assert_null(hsart_art_cell_weights(&art, 0));
    assert_non_null(hsart_art_cell_weights8(&art, 0));
    assert_int_equal(hsart_art_cell_weights8(&art, 0)[DIM], 255); /* the complement of 0 */
}

/* S8 = |min(I8, w)| written out. */
static uint32_t reference_match8(const uint8_t *a, const uint8_t *w, uint32_t dim)
{
    uint32_t s = 0, i;
    for (i = 0; i < 2 * dim; i++) {
        const uint32_t x = i < dim ? a[i] : 255u - a[i - dim];
        s += x < w[i] ? x : w[i];
    }
    return s;
}

/* The 8-bit loops (portable, SSE2, AVX2 by variant), every length 1 to 300 and block size, arbitrary weights. */
static void sums_of_every_block(void **state)
{
    enum { LONGEST = 300 };
    static uint8_t w[ART_MATCH_BLOCK * 2 * LONGEST];
    static uint8_t a[LONGEST];
    uint32_t sums[ART_MATCH_BLOCK];
    art_match_t m;
    uint32_t seed = 99, dim, count, k, i;
    (void)state;
    for (dim = 1; dim <= LONGEST; dim++) {
        for (i = 0; i < dim; i++) {
            a[i] = (uint8_t)next(&seed);
        }
        for (i = 0; i < ART_MATCH_BLOCK * 2 * dim; i++) {
            w[i] = dim % 7 == 0 ? 255 : (uint8_t)next(&seed); /* every 7th length: the largest sums */
        }
        art_match_init8(&m, a, dim);
        for (count = 1; count <= ART_MATCH_BLOCK; count++) {
            art_match8_sums(&m, w, count, sums);
            for (k = 0; k < count; k++) {
                assert_int_equal(sums[k], reference_match8(a, w + 2 * dim * k, dim));
            }
        }
    }
}

#if TEST_KEEPS_16 /* the comparisons with a 16-bit memory or tracker */
/*
 * With fast learning (beta 1) the 8-bit memory on a8 is the 16-bit memory on a8 * 257 exactly: every
 * weight stays 257 times its 8-bit one (min commutes with the scale), so S = 257 * S8 and every result,
 * score and weight sum are the same. Several vigilances, the memory filling up.
 */
static void same_as_sixteen_bits_with_fast_learning(void **state)
{
    static uint16_t w16[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)], w8[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static hsart_cell_t c16[CAP], c8[CAP];
    static const uint16_t vigilances[] = {0, 40000, 56000, 62000};
    uint32_t seed = 2024, v, f, i, j;
    (void)state;
    for (v = 0; v < sizeof vigilances / sizeof vigilances[0]; v++) {
        hsart_art_config_t c = config(16, vigilances[v], 65535);
        hsart_art_t wide, narrow;
        assert_int_equal(hsart_art_init(&wide, &c, w16, sizeof w16 / 2, c16, CAP), HSART_OK);
        c.weight_bits = 8;
        assert_int_equal(hsart_art_init(&narrow, &c, w8, sizeof w8 / 2, c8, CAP), HSART_OK);
        for (f = 0; f < FRAMES; f++) {
            uint8_t a8[DIM];
            uint16_t a16[DIM], s16[CAP], s8[CAP];
            hsart_art_result_t r16, r8;
            const bool learn = f % 5 != 4;
            hsart_status_t st16, st8;
            for (i = 0; i < DIM; i++) {
                a8[i] = next_byte(&seed);
                a16[i] = (uint16_t)(a8[i] * 257u);
            }
            st16 = hsart_art_present_scores(&wide, a16, DIM, learn, &r16, s16, CAP);
            st8 = hsart_art_present_scores8(&narrow, a8, DIM, learn, &r8, s8, CAP);
            assert_int_equal(st8, st16);
            if (st16 != HSART_OK) {
                continue; /* full */
            }
            assert_memory_equal(&r8, &r16, sizeof r16);
            assert_memory_equal(s8, s16, wide.count * sizeof s16[0]);
        }
        assert_int_equal(narrow.count, wide.count);
        assert_int_equal(narrow.frames, wide.frames);
        assert_memory_equal(c8, c16, wide.count * sizeof c16[0]);
        for (j = 0; j < wide.count; j++) {
            const uint16_t *x = hsart_art_cell_weights(&wide, j);
            const uint8_t *y = hsart_art_cell_weights8(&narrow, j);
            for (i = 0; i < 2 * DIM; i++) {
                assert_int_equal(x[i], y[i] * 257u);
            }
            /* Two cells' match counts 8-bit weights as 257 times their value: the 16-bit memory's. */
            for (i = 0; i < wide.count; i++) {
                assert_int_equal(hsart_art_cells_match(&narrow, j, i), hsart_art_cells_match(&wide, j, i));
            }
        }
    }
}

#endif

/* Slow learning: the winner's bytes follow floor((beta * min(I8, w) + (65535 - beta) * w + 32767) / 65535). */
static void slow_learning_rule(void **state)
{
    static uint16_t weights[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static hsart_cell_t cells[CAP];
    hsart_art_config_t c = config(8, 0, 20000); /* vigilance 0: cell 0 always resonates */
    hsart_art_t art;
    hsart_art_result_t r;
    uint8_t a[DIM], before[2 * DIM];
    uint32_t seed = 5, f, i;
    (void)state;
    assert_int_equal(hsart_art_init(&art, &c, weights, sizeof weights / 2, cells, CAP), HSART_OK);
    for (f = 0; f < 50; f++) {
        uint32_t sum = 0, s8;
        for (i = 0; i < DIM; i++) {
            a[i] = (uint8_t)next(&seed);
        }
        if (art.count > 0) {
            memcpy(before, hsart_art_cell_weights8(&art, 0), sizeof before);
        }
        assert_int_equal(hsart_art_present8(&art, a, DIM, true, &r), HSART_OK);
        assert_int_equal(r.cell, 0);
        if (f == 0) {
            continue;
        }
        s8 = reference_match8(a, before, DIM);
        assert_int_equal(r.match, 257u * s8);
        assert_int_equal(r.match_q, (uint16_t)((uint64_t)r.match * 65535u / (DIM * 65535u)));
        for (i = 0; i < 2 * DIM; i++) {
            const uint32_t x = i < DIM ? a[i] : 255u - a[i - DIM], old = before[i];
            const uint32_t lo = x < old ? x : old;
            const uint32_t expected = (20000u * lo + (65535u - 20000u) * old + 32767u) / 65535u;
            assert_int_equal(hsart_art_cell_weights8(&art, 0)[i], expected);
            sum += expected;
        }
        assert_int_equal(art.cells[0].weight_sum, 257u * sum);
    }
}

/* A memory of 8-bit weights fed a fixed stream; fills *art from the buffers given. */
static void learn_stream(hsart_art_t *art, uint16_t *weights, hsart_cell_t *cells, uint32_t frames)
{
    hsart_art_config_t c = config(8, 40000, 30000);
    hsart_art_result_t r;
    uint32_t seed = 31, f, i;
    assert_int_equal(hsart_art_init(art, &c, weights, HSART_ART_WEIGHTS8_LENGTH(DIM, CAP), cells, CAP), HSART_OK);
    for (f = 0; f < frames; f++) {
        uint8_t a[DIM];
        for (i = 0; i < DIM; i++) {
            a[i] = next_byte(&seed);
        }
        assert_int_equal(hsart_art_present8(art, a, DIM, true, &r), HSART_OK);
    }
}

/* The blob of an 8-bit memory: format 8 at offset 22, 2 bytes a weight; loads only into an 8-bit memory. */
static void storage(void **state)
{
    static uint16_t weights[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)], again[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static uint16_t wide[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
    static hsart_cell_t cells[CAP], cells2[CAP];
    static uint8_t blob[HSART_PERSIST_BLOB8_SIZE(DIM, CAP)], resaved[sizeof blob];
    hsart_art_t art, loaded, sixteen;
    hsart_art_config_t peeked, c = config(8, 0, 1);
    size_t size = 0, written = 0;
    uint32_t count = 0, j;
    (void)state;
    learn_stream(&art, weights, cells, 120);
    assert_true(art.count > 3);
    assert_int_equal(hsart_persist_size(&art, &size), HSART_OK);
    assert_int_equal(size, HSART_PERSIST_BLOB8_SIZE(DIM, art.count));
    assert_int_equal(size, 40 + art.count * (12 + 2 * DIM) + 4);
    assert_int_equal(hsart_persist_save(&art, blob, sizeof blob, &written), HSART_OK);
    assert_int_equal(blob[22], 8);
    assert_int_equal(blob[23], 0);
    assert_int_equal(hsart_persist_check(blob, size), HSART_OK);
    assert_int_equal(hsart_persist_peek(blob, size, &peeked, &count), HSART_OK);
    assert_int_equal(peeked.weight_bits, 8);
    assert_int_equal(count, art.count);

    assert_int_equal(hsart_art_init(&loaded, &c, again, sizeof again / 2, cells2, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&loaded, blob, size), HSART_OK);
    assert_int_equal(loaded.count, art.count);
    for (j = 0; j < art.count; j++) {
        assert_memory_equal(hsart_art_cell_weights8(&loaded, j), hsart_art_cell_weights8(&art, j), 2 * DIM);
        assert_int_equal(cells2[j].weight_sum, cells[j].weight_sum);
    }
    assert_int_equal(hsart_persist_save(&loaded, resaved, sizeof resaved, &written), HSART_OK);
    assert_memory_equal(resaved, blob, size);

    c.weight_bits = 16;
#if TEST_KEEPS_16
    assert_int_equal(hsart_art_init(&sixteen, &c, wide, sizeof wide / 2, cells2, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&sixteen, blob, size), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(sixteen.count, 0);
#else
    assert_int_equal(hsart_art_init(&sixteen, &c, wide, sizeof wide / 2, cells2, CAP), HSART_ERR_WEIGHT_BITS);
#endif
    blob[22] = 3; /* no such format: the payload length cannot follow */
    assert_int_equal(hsart_persist_check(blob, size), HSART_ERR_CORRUPT);
    blob[22] = 0; /* 16-bit: the length no longer matches the header */
    assert_int_equal(hsart_persist_check(blob, size), HSART_ERR_CORRUPT);
}

/* A map of 8-bit weights is read in place at any address: recognition equals a memory loaded from it. */
static void map_in_place(void **state)
{
    static uint16_t weights[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)], learned[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static uint16_t ram[HSART_ART_WEIGHTS8_LENGTH(DIM, CAP)];
    static hsart_cell_t cells[CAP], map_cells[CAP], ram_cells[CAP];
    static uint8_t storage_bytes[HSART_PERSIST_BLOB8_SIZE(DIM, CAP) + 1];
    uint8_t *blob = storage_bytes + 1; /* an odd address */
    hsart_art_t art, over_map, in_ram;
    hsart_art_config_t c = config(8, 0, 1);
    size_t size = 0;
    uint32_t seed = 8, f, i;
    (void)state;
    learn_stream(&art, weights, cells, 80);
    assert_int_equal(hsart_persist_save(&art, blob, sizeof storage_bytes - 1, &size), HSART_OK);
    assert_int_equal(hsart_art_init_map(&over_map, &c, blob, size, learned, sizeof learned / 2, map_cells, CAP),
                     HSART_OK);
    assert_int_equal(over_map.map_cells, art.count);
    assert_int_equal(hsart_art_init(&in_ram, &c, ram, sizeof ram / 2, ram_cells, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&in_ram, blob, size), HSART_OK);
    for (f = 0; f < 60; f++) {
        uint8_t a[DIM];
        uint16_t s1[CAP], s2[CAP];
        hsart_art_result_t r1, r2;
        for (i = 0; i < DIM; i++) {
            a[i] = next_byte(&seed);
        }
        assert_int_equal(hsart_art_present_scores8(&over_map, a, DIM, false, &r1, s1, CAP), HSART_OK);
        assert_int_equal(hsart_art_present_scores8(&in_ram, a, DIM, false, &r2, s2, CAP), HSART_OK);
        assert_memory_equal(&r1, &r2, sizeof r1);
        assert_memory_equal(s1, s2, art.count * sizeof s1[0]);
    }
    c.weight_bits = 16;
    assert_int_equal(hsart_art_init_map(&over_map, &c, blob, size, learned, sizeof learned / 2, map_cells, CAP),
                     HSART_ERR_WEIGHT_BITS);
}

#if TEST_KEEPS_16
/* Trackers on a stream of descriptors exactly representable in 8 bits (a = a8 * 257), fast learning. */
static hsart_tracker_config_t tracker_config(uint16_t bits)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM;
    c.memory.capacity = CAP;
    c.memory.vigilance = 56000;
    c.memory.weight_bits = bits;
    c.history = 256;
    c.sequence.length = 4;
    c.sequence.exclusion_frames = 8;
    c.candidate.exclusion_frames = 8;
    return c;
}

/*
 * An 8-bit tracker decides what the 16-bit one decides on the same (exactly representable) descriptors,
 * frame by frame, including after the memory is full; its snapshot reloads into an 8-bit tracker only.
 */
static void tracker_same_decisions(void **state)
{
    enum { WORDS = HSART_TRACKER_ARENA_WORDS(DIM, CAP, 4, 256) };
    static uint32_t arena16[WORDS], arena8[WORDS], arena_again[WORDS];
    static uint8_t snap[HSART_SNAPSHOT_MAX_SIZE(DIM, CAP, 4, 256)];
    static uint16_t route[90][DIM];
    hsart_tracker_config_t c16 = tracker_config(16), c8 = tracker_config(8);
    hsart_tracker_t t16, t8, again;
    size_t words16 = 0, words8 = 0, size = 0;
    uint32_t seed = 77, f, i, best_frames = 0, recognised = 0;
    (void)state;
    assert_int_equal(hsart_tracker_arena_words(&c16, &words16), HSART_OK);
    assert_int_equal(hsart_tracker_arena_words(&c8, &words8), HSART_OK);
    assert_int_equal(words16 - words8, DIM * CAP / 2); /* half the weights */
    /* The macros are bounds (they count a describe scratch this tracker of dim 40 does not need). */
    assert_int_equal(HSART_TRACKER_ARENA_WORDS(DIM, CAP, 4, 256) - HSART_TRACKER_ARENA8_WORDS(DIM, CAP, 4, 256),
                     DIM * CAP / 2);
    assert_true(words8 <= HSART_TRACKER_ARENA8_WORDS(DIM, CAP, 4, 256));
    assert_int_equal(hsart_tracker_init(&t16, &c16, arena16, WORDS), HSART_OK);
    assert_int_equal(hsart_tracker_init(&t8, &c8, arena8, words8), HSART_OK);
    for (f = 0; f < 90; f++) {
        for (i = 0; i < DIM; i++) {
            route[f][i] = (uint16_t)(next_byte(&seed) * 257u);
        }
    }
    for (f = 0; f < 300; f++) {
        hsart_tracker_decision_t d16, d8;
        uint16_t a[DIM];
        /* The route over three times (revisits, more cells than the capacity), some frames repeated. */
        memcpy(a, route[(f + (f % 7 == 0)) % 90], sizeof a);
        assert_int_equal(hsart_tracker_descriptor(&t16, a, DIM, &d16), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(&t8, a, DIM, &d8), HSART_OK);
        assert_memory_equal(&d8, &d16, sizeof d16);
        best_frames += d8.sequence.best_frame != HSART_SEQ_NO_FRAME;
        recognised += !d8.learned;
    }
    /* The stream exercised the sequence matcher and the full memory's recognise-only path. */
    assert_true(best_frames > 100);
    assert_true(recognised > 0);
    assert_int_equal(hsart_snapshot_save(&t8, snap, sizeof snap, &size), HSART_OK);
    assert_int_equal(hsart_tracker_init(&again, &c16, arena_again, WORDS), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&again, snap, size), HSART_ERR_WEIGHT_BITS);
    assert_int_equal(hsart_tracker_init(&again, &c8, arena_again, WORDS), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&again, snap, size), HSART_OK);
    assert_int_equal(again.memory.count, t8.memory.count);
    {
        hsart_tracker_decision_t d1, d2;
        assert_int_equal(hsart_tracker_descriptor(&again, route[3], DIM, &d1), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(&t8, route[3], DIM, &d2), HSART_OK);
        assert_memory_equal(&d1, &d2, sizeof d1);
    }
    {
        hsart_tracker_decision_t d;
        assert_int_equal(hsart_tracker_descriptor(&t8, route[0], DIM - 1, &d), HSART_ERR_DESCRIPTOR_LENGTH);
    }
}

#endif

/* A small 8-bit tracker through the flash journal: it resumes exactly, and only as an 8-bit tracker. */
static void journal_keeps_the_format(void **state)
{
    enum { D = 8, C = 14, L = 4, H = 24, N = 60 };
    static sim_t sim;
    static uint32_t a1[HSART_TRACKER_ARENA_WORDS(D, C, L, H)], a2[HSART_TRACKER_ARENA_WORDS(D, C, L, H)];
    static uint16_t frames[N][D];
    hsart_tracker_config_t c = hsart_tracker_config_default();
    hsart_tracker_t t, resumed;
    hsart_flash_t flash;
    uint32_t seed = 3, f, i;
    (void)state;
    c.memory.dim = D;
    c.memory.capacity = C;
    c.memory.vigilance = 58982;
    c.memory.weight_bits = 8;
    c.sequence.length = L;
    c.sequence.min_candidates = 4;
    c.sequence.exclusion_frames = c.candidate.exclusion_frames = 4;
    c.history = H;
    for (f = 0; f < N; f++) {
        for (i = 0; i < D; i++) {
            frames[f][i] = (uint16_t)(next_byte(&seed) * 257u + (f % 12 == 0 ? 0 : next(&seed) % 200u));
        }
    }
    flash = sim_flash(&sim);
    assert_int_equal(hsart_journal_slot_size(&flash, HSART_SNAPSHOT_MAX_SIZE(D, C, L, H), &flash.slot_size), HSART_OK);
    assert_true(2u * flash.slot_size <= FLASH_BYTES);
    assert_int_equal(hsart_tracker_init(&t, &c, a1, sizeof a1 / 4), HSART_OK);
    for (f = 0; f < N / 2; f++) {
        hsart_tracker_decision_t d;
        assert_int_equal(hsart_tracker_descriptor(&t, frames[f], D, &d), HSART_OK);
    }
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, NULL), HSART_OK);
    c.memory.weight_bits = 16;
#if TEST_KEEPS_16
    assert_int_equal(hsart_tracker_init(&resumed, &c, a2, sizeof a2 / 4), HSART_OK);
    assert_int_equal(hsart_journal_load_tracker(&flash, &resumed, NULL), HSART_ERR_WEIGHT_BITS);
#else
    assert_int_equal(hsart_tracker_init(&resumed, &c, a2, sizeof a2 / 4), HSART_ERR_WEIGHT_BITS);
#endif
    c.memory.weight_bits = 8;
    assert_int_equal(hsart_tracker_init(&resumed, &c, a2, sizeof a2 / 4), HSART_OK);
    assert_int_equal(hsart_journal_load_tracker(&flash, &resumed, NULL), HSART_OK);
    for (f = N / 2; f < N; f++) {
        hsart_tracker_decision_t d1, d2;
        assert_int_equal(hsart_tracker_descriptor(&t, frames[f], D, &d1), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(&resumed, frames[f], D, &d2), HSART_OK);
        assert_memory_equal(&d1, &d2, sizeof d1);
    }
    assert_int_equal(sim.overwrites + sim.misaligned, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(narrowing_rounds_every_value),
        cmocka_unit_test(sizes_and_checks),
        cmocka_unit_test(sums_of_every_block),
#if TEST_KEEPS_16
        cmocka_unit_test(same_as_sixteen_bits_with_fast_learning),
#endif
        cmocka_unit_test(slow_learning_rule),
        cmocka_unit_test(storage),
        cmocka_unit_test(map_in_place),
#if TEST_KEEPS_16
        cmocka_unit_test(tracker_same_decisions),
#endif
        cmocka_unit_test(journal_keeps_the_format),
    };
    return cmocka_run_group_tests_name("art8", tests, NULL, NULL);
}
