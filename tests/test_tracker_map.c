/* tracker_map.c: a tracker over a taught map, against a tracker holding the same cells in RAM whose
 * taught cells are put back as taught after each frame. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/map.h"
#include "hsart/persist.h"
#include "hsart/snapshot.h"
#include "hsart/tracker.h"
#include "trajectory_ref.h"

enum { DIM = 32, CAPACITY = 96, LENGTH = 6, HISTORY = 300, PLACES = 50, TAUGHT = 120, LATER = 200 };

static uint32_t map_arena[HSART_TRACKER_MAP_ARENA_WORDS(DIM, CAPACITY, CAPACITY, LENGTH, HISTORY) +
                          (size_t)DIM * CAPACITY]; /* room for any map; tests pass the exact size */
static uint32_t ref_arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint64_t blob_words[4096];
static uint64_t snapshot_words[16384];
static size_t blob_size;
static uint32_t taught_cells;

static hsart_tracker_config_t config(void)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM;
    c.memory.capacity = CAPACITY;
    c.memory.vigilance = 60293; /* 0.92 */
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 8;
    c.sequence.min_score = 512; /* 2.0 */
    c.history = HISTORY;
    /* No gate: same_decisions_as_one_tracker's reference learns a taught cell within the frame, so its
     * trajectory_match may differ from the map's there (checked directly instead). */
    c.min_trajectory_match = 0;
    /* No frame held: the direct reference numbers the history's frames as the camera does. */
    c.hold = 0;
    return c;
}

/* Frame f of a route of PLACES places driven again and again at 0.9 places a frame, with noise. */
static void descriptor(uint32_t f, uint16_t *d)
{
    uint32_t place = (f * 9u / 10u) % PLACES, i, x = f * 2654435761u + 99u;
    for (i = 0; i < DIM; i++) {
        uint32_t base = ((place * 40503u + i * 9973u) * 2246822519u) >> 17;
        x = x * 1664525u + 1013904223u;
        d[i] = (uint16_t)((base & 0x7FFFu) + (x >> 25) * 32u);
    }
}

/* The exact arena, hsart_tracker_map_arena_words: hsart_tracker_arena_words less the map's weights (the
 * macro is a bound: it counts describe scratch, which a tracker of descriptors of another length does not
 * need). */
static size_t map_words(void)
{
    hsart_tracker_config_t c = config();
    size_t words = 0, whole = 0;
    assert_int_equal(hsart_tracker_map_arena_words(&c, taught_cells, &words), HSART_OK);
    assert_int_equal(hsart_tracker_arena_words(&c, &whole), HSART_OK);
    assert_int_equal(words, whole - (size_t)DIM * taught_cells);
    assert_true(words <= HSART_TRACKER_MAP_ARENA_WORDS(DIM, CAPACITY, taught_cells, LENGTH, HISTORY));
    return words;
}

static int setup(void **state)
{
    hsart_tracker_t teach;
    hsart_tracker_config_t c = config();
    hsart_tracker_decision_t d;
    uint16_t a[DIM];
    uint32_t f;
    (void)state;
    if (hsart_tracker_init(&teach, &c, ref_arena, sizeof ref_arena / 4) != HSART_OK) {
        return -1;
    }
    for (f = 0; f < TAUGHT; f++) {
        descriptor(f, a);
        if (hsart_tracker_descriptor(&teach, a, DIM, &d) != HSART_OK) {
            return -1;
        }
    }
    taught_cells = teach.memory.count;
    return hsart_persist_save(&teach.memory, (uint8_t *)blob_words, sizeof blob_words, &blob_size) == HSART_OK ? 0
                                                                                                               : -1;
}

static hsart_status_t init_map(hsart_tracker_t *t, size_t words)
{
    hsart_tracker_config_t c = config();
    return hsart_tracker_init_map(t, &c, (const uint8_t *)blob_words, blob_size, map_arena, words);
}

static void same_decisions_as_one_tracker(void **state)
{
    hsart_tracker_t map, ref, pristine;
    hsart_tracker_config_t c = config();
    hsart_tracker_decision_t dm, dr;
    uint16_t a[DIM];
    uint32_t f, loops = 0, map_wins = 0;
    static int32_t cell_of[LATER];
    (void)state;
    assert_true(taught_cells > 16 && taught_cells < CAPACITY);
    assert_int_equal(init_map(&map, map_words()), HSART_OK);
    assert_int_equal(map.memory.map_cells, taught_cells);
    /* The reference: the same blob loaded into a tracker's RAM (a memory blob loads as a map: frames and
     * sequences start again), its taught cells put back after each frame. */
    assert_int_equal(hsart_tracker_init(&ref, &c, ref_arena, sizeof ref_arena / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&ref, (const uint8_t *)blob_words, blob_size), HSART_OK);
    pristine = map;
    for (f = TAUGHT; f < TAUGHT + LATER; f++) {
        descriptor(f, a);
        assert_int_equal(hsart_tracker_descriptor(&map, a, DIM, &dm), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(&ref, a, DIM, &dr), HSART_OK);
        cell_of[dm.frame] = dm.cell;
        if (dr.cell >= 0 && (uint32_t)dr.cell < taught_cells) {
            /* The reference's taught cell learned from this frame (its weights are put back below), the
             * map's did not: the map's trajectory_match, from its own weights, is the one to check. */
            if (dm.sequence.best_frame != HSART_SEQ_NO_FRAME) {
                assert_int_equal(dm.trajectory_match, direct_trajectory_match(&map.memory, &map.sequence, cell_of, NULL,
                                                                              dm.frame, dm.sequence.best_frame));
            }
            dr.trajectory_match = dm.trajectory_match;
            /* Likewise the newest pair's match; no followed loop hangs on the difference here. */
            if (dm.sequence.best_frame != HSART_SEQ_NO_FRAME && dm.cell >= 0) {
                assert_int_equal(dm.follow_match,
                                 hsart_art_cells_match(&map.memory, (uint32_t)dm.cell,
                                                       (uint32_t)cell_of[dm.sequence.best_frame]));
            }
            dr.follow_match = dm.follow_match;
        }
        assert_memory_equal(&dm, &dr, sizeof dm);
        if (dr.cell >= 0 && (uint32_t)dr.cell < taught_cells) {
            memcpy(ref.memory.weights + (size_t)dr.cell * 2u * DIM,
                   hsart_art_cell_weights(&pristine.memory, (uint32_t)dr.cell), 2u * DIM * sizeof(uint16_t));
            ref.memory.cells[dr.cell].weight_sum = pristine.memory.cells[dr.cell].weight_sum;
            map_wins++;
        }
        loops += dm.sequence.loop;
    }
    assert_true(map_wins > 50);
    assert_true(loops > 0); /* the route is driven again: the sequences find it */
    assert_true(map.memory.count > taught_cells || map_wins == LATER);
}

static void snapshot_saves_and_reset_goes_back(void **state)
{
    hsart_tracker_t map, plain;
    hsart_tracker_config_t c = config();
    hsart_tracker_decision_t d;
    uint16_t a[DIM];
    uint32_t f, j;
    size_t n = 0;
    (void)state;
    assert_int_equal(init_map(&map, map_words()), HSART_OK);
    for (f = 0; f < 150; f++) {
        descriptor(f * 7u + 3u, a);
        assert_int_equal(hsart_tracker_descriptor(&map, a, DIM, &d), HSART_OK);
    }
    /* The whole tracker, map cells included, saves and loads into a tracker in RAM. */
    assert_int_equal(hsart_snapshot_save(&map, (uint8_t *)snapshot_words, sizeof snapshot_words, &n), HSART_OK);
    assert_int_equal(hsart_tracker_init(&plain, &c, ref_arena, sizeof ref_arena / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&plain, (const uint8_t *)snapshot_words, n), HSART_OK);
    assert_int_equal(plain.memory.count, map.memory.count);
    assert_int_equal(plain.frame, map.frame);
    for (j = 0; j < map.memory.count; j++) {
        assert_memory_equal(hsart_art_cell_weights(&plain.memory, j), hsart_art_cell_weights(&map.memory, j),
                            2u * DIM * sizeof(uint16_t));
    }
    /* Loading into a tracker over a map would overwrite the map: refused, nothing changes. */
    assert_int_equal(hsart_snapshot_load(&map, (const uint8_t *)snapshot_words, n), HSART_ERR_MAP);
    assert_int_equal(map.frame, 150);
    assert_int_equal(hsart_tracker_reset(&map), HSART_OK);
    assert_int_equal(map.frame, 0);
    assert_int_equal(map.memory.count, taught_cells);
    assert_int_equal(map.memory.map_cells, taught_cells);
}

static void bad_inputs(void **state)
{
    hsart_tracker_t t;
    hsart_tracker_config_t c = config();
    const uint8_t *blob = (const uint8_t *)blob_words;
    (void)state;
    assert_int_equal(init_map(&t, map_words() - 1u), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(t.initialized, 0);
    {
        size_t words = 0;
        assert_int_equal(hsart_tracker_map_arena_words(NULL, taught_cells, &words), HSART_ERR_NULL_POINTER);
        assert_int_equal(hsart_tracker_map_arena_words(&c, taught_cells, NULL), HSART_ERR_NULL_POINTER);
        assert_int_equal(hsart_tracker_map_arena_words(&c, CAPACITY + 1u, &words), HSART_ERR_CAPACITY);
        assert_int_equal(hsart_tracker_map_arena_words(&c, CAPACITY, &words), HSART_OK); /* a full map */
    }
    assert_int_equal(hsart_tracker_init_map(NULL, &c, blob, blob_size, map_arena, map_words()),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init_map(&t, NULL, blob, blob_size, map_arena, map_words()),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init_map(&t, &c, NULL, blob_size, map_arena, map_words()),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, NULL, map_words()), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size - 1u, map_arena, map_words()),
                     HSART_ERR_TRUNCATED);
    c.learn = 2;
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, map_arena, map_words()),
                     HSART_ERR_LOOP_CONFIG);
    c = config();
    c.min_trajectory_match = 65536;
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, map_arena, map_words()),
                     HSART_ERR_LOOP_CONFIG);
    c = config();
    c.min_recognised = HSART_SEQ_MAX_LENGTH + 1u;
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, map_arena, map_words()),
                     HSART_ERR_LOOP_CONFIG);
    c = config();
    c.memory.dim = DIM * 2u;
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, map_arena, sizeof map_arena / 4),
                     HSART_ERR_DIMENSION);
    c = config();
    c.memory.capacity = taught_cells - 1u;
    assert_int_equal(hsart_tracker_init_map(&t, &c, blob, blob_size, map_arena, sizeof map_arena / 4),
                     HSART_ERR_CAPACITY);
    {
        static uint64_t corrupt[4096];
        memcpy(corrupt, blob_words, blob_size);
        ((uint8_t *)corrupt)[300] ^= 1u; /* a weight: the header is fine, the CRC is not */
        c = config();
        assert_int_equal(hsart_tracker_init_map(&t, &c, (const uint8_t *)corrupt, blob_size, map_arena, map_words()),
                         HSART_ERR_CRC_MISMATCH);
        assert_int_equal(t.initialized, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_decisions_as_one_tracker),
        cmocka_unit_test(snapshot_saves_and_reset_goes_back),
        cmocka_unit_test(bad_inputs),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
