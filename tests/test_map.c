/* map.c and the map's side of art.c: a memory whose first cells are a taught blob, read in place. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "flash_sim.h"
#include "hsart/art.h"
#include "hsart/journal.h"
#include "hsart/map.h"
#include "hsart/persist.h"

/* 37 taught cells: blocks of the scan (16 cells) straddle the map's end in both directions. */
enum { DIM = 16, CAP = 96, TAUGHT_FRAMES = 150, LATER_FRAMES = 300, BLOB_WORDS = 8192 };

static uint16_t teach_weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)], ref_weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
static uint16_t map_weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
static hsart_cell_t teach_cells[CAP], ref_cells[CAP], map_cells[CAP];
static uint64_t blob_words[BLOB_WORDS]; /* the taught blob, aligned */
static uint64_t copy_words[BLOB_WORDS + 1];
static size_t blob_size;

/* Frame f's descriptor: a route of 60 places driven around again and again, with noise. */
static void descriptor(uint32_t f, uint16_t *d)
{
    uint32_t place = (f * 7u / 5u) % 60u, i, x = f * 2654435761u + 12345u;
    for (i = 0; i < DIM; i++) {
        uint32_t base = ((place * 40503u + i * 9973u) * 2246822519u) >> 16; /* the place's colours */
        x = x * 1664525u + 1013904223u;
        d[i] = (uint16_t)((base & 0xFFFFu) / 2u + (x >> 26) * 64u);
    }
}

static hsart_art_config_t config(void)
{
    hsart_art_config_t c = hsart_art_config_default();
    c.dim = DIM;
    c.capacity = CAP;
    c.vigilance = 62000;
    return c;
}

static const uint8_t *blob(void)
{
    return (const uint8_t *)blob_words;
}

static int setup(void **state)
{
    hsart_art_t teach;
    hsart_art_config_t c = config();
    hsart_art_result_t r;
    uint16_t d[DIM];
    uint32_t f;
    (void)state;
    if (hsart_art_init(&teach, &c, teach_weights, sizeof teach_weights / 2, teach_cells, CAP) != HSART_OK) {
        return -1;
    }
    for (f = 0; f < TAUGHT_FRAMES; f++) {
        descriptor(f, d);
        if (hsart_art_present(&teach, d, DIM, true, &r) != HSART_OK) {
            return -1;
        }
    }
    return hsart_persist_save(&teach, (uint8_t *)blob_words, sizeof blob_words, &blob_size) == HSART_OK ? 0 : -1;
}

static hsart_status_t init_map(hsart_art_t *art)
{
    hsart_art_config_t c = config();
    return hsart_art_init_map(art, &c, blob(), blob_size, map_weights, sizeof map_weights / 2, map_cells, CAP);
}

/* The reference: one memory holding every cell in RAM, whose taught cells are put back as taught after
 * each win (the map's cells never learn). */
static void put_back(hsart_art_t *ref, const hsart_art_t *taught, const hsart_art_result_t *r)
{
    if (r->cell >= 0 && (uint32_t)r->cell < taught->map_cells) {
        memcpy(ref->weights + (size_t)r->cell * 2u * DIM, hsart_art_cell_weights(taught, (uint32_t)r->cell),
               2u * DIM * sizeof(uint16_t));
        ref->cells[r->cell].weight_sum = taught->cells[r->cell].weight_sum;
    }
}

static void assert_same_memory(const hsart_art_t *a, const hsart_art_t *b)
{
    uint32_t j;
    assert_int_equal(a->count, b->count);
    assert_int_equal(a->frames, b->frames);
    for (j = 0; j < a->count; j++) {
        assert_memory_equal(&a->cells[j], &b->cells[j], sizeof(hsart_cell_t));
        assert_memory_equal(hsart_art_cell_weights(a, j), hsart_art_cell_weights(b, j), 2u * DIM * sizeof(uint16_t));
    }
}

static void same_results_as_one_memory(void **state)
{
    hsart_art_t map, ref, pristine;
    hsart_art_config_t c = config();
    hsart_art_result_t rm, rr;
    uint16_t d[DIM], sm[CAP], sr[CAP];
    uint32_t f, map_wins = 0, learned = 0, taught_cells;
    (void)state;
    assert_int_equal(init_map(&map), HSART_OK);
    taught_cells = map.map_cells;
    assert_true(taught_cells > 16 && taught_cells % 16 != 0); /* blocks straddle the map's end */
    assert_int_equal(map.count, taught_cells);
    assert_int_equal(map.frames, TAUGHT_FRAMES);
    assert_int_equal(hsart_art_init(&ref, &c, ref_weights, sizeof ref_weights / 2, ref_cells, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&ref, blob(), blob_size), HSART_OK);
    assert_same_memory(&map, &ref);
    pristine = map; /* the taught cells' weights, read through the blob */
    for (f = TAUGHT_FRAMES; f < TAUGHT_FRAMES + LATER_FRAMES; f++) {
        descriptor(f, d);
        memset(sm, 0xA5, sizeof sm);
        memset(sr, 0xA5, sizeof sr);
        /* Recognise-only first, then with learning: both equal, every cell's match too. */
        assert_int_equal(hsart_art_present_scores(&map, d, DIM, false, &rm, sm, CAP), HSART_OK);
        assert_int_equal(hsart_art_present_scores(&ref, d, DIM, false, &rr, sr, CAP), HSART_OK);
        assert_memory_equal(&rm, &rr, sizeof rm);
        assert_memory_equal(sm, sr, sizeof sm);
        assert_int_equal(hsart_art_present_scores(&map, d, DIM, true, &rm, sm, CAP), HSART_OK);
        assert_int_equal(hsart_art_present_scores(&ref, d, DIM, true, &rr, sr, CAP), HSART_OK);
        assert_memory_equal(&rm, &rr, sizeof rm);
        assert_memory_equal(sm, sr, sizeof sm);
        put_back(&ref, &pristine, &rr);
        map_wins += rm.cell >= 0 && (uint32_t)rm.cell < taught_cells;
        learned += rm.is_new;
        assert_same_memory(&map, &ref);
    }
    assert_true(map_wins > 50); /* the route is driven again over the map */
    assert_true(learned > 0 && map.count < CAP);
    assert_int_equal(map.map_cells, taught_cells);
}

static void map_is_never_written(void **state)
{
    hsart_art_t map;
    hsart_art_result_t r;
    uint16_t d[DIM];
    uint32_t f;
    static uint64_t before[BLOB_WORDS];
    (void)state;
    memcpy(before, blob_words, sizeof before);
    assert_int_equal(init_map(&map), HSART_OK);
    for (f = 0; f < 400; f++) {
        descriptor(f * 3u, d);
        assert_int_equal(hsart_art_present(&map, d, DIM, true, &r), HSART_OK);
    }
    assert_memory_equal(before, blob_words, sizeof before);
}

static void save_writes_map_and_learned_cells(void **state)
{
    hsart_art_t map, plain;
    hsart_art_config_t c = config();
    hsart_art_result_t r;
    uint16_t d[DIM];
    uint32_t f;
    size_t size = 0;
    static uint64_t saved[BLOB_WORDS];
    (void)state;
    assert_int_equal(init_map(&map), HSART_OK);
    for (f = TAUGHT_FRAMES; f < TAUGHT_FRAMES + LATER_FRAMES; f++) {
        descriptor(f + 1000u, d); /* new places too */
        assert_int_equal(hsart_art_present(&map, d, DIM, true, &r), HSART_OK);
    }
    assert_true(map.count > map.map_cells);
    assert_int_equal(hsart_persist_save(&map, (uint8_t *)saved, sizeof saved, &size), HSART_OK);
    assert_int_equal(hsart_art_init(&plain, &c, ref_weights, sizeof ref_weights / 2, ref_cells, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&plain, (const uint8_t *)saved, size), HSART_OK);
    assert_same_memory(&map, &plain);
    /* The saved memory is a map in its turn. */
    assert_int_equal(hsart_art_init_map(&plain, &c, (const uint8_t *)saved, size, ref_weights, sizeof ref_weights / 2,
                                        ref_cells, CAP),
                     HSART_OK);
    assert_same_memory(&map, &plain);
}

static void reset_goes_back_to_the_map(void **state)
{
    hsart_art_t map, fresh;
    hsart_art_result_t r;
    uint16_t d[DIM];
    uint32_t f;
    static hsart_cell_t fresh_cells[CAP];
    static uint16_t fresh_weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
    hsart_art_config_t c = config();
    (void)state;
    assert_int_equal(init_map(&map), HSART_OK);
    for (f = 0; f < 200; f++) {
        descriptor(f + 77u, d);
        assert_int_equal(hsart_art_present(&map, d, DIM, true, &r), HSART_OK);
    }
    assert_int_equal(hsart_art_reset(&map), HSART_OK);
    assert_int_equal(hsart_art_init_map(&fresh, &c, blob(), blob_size, fresh_weights, sizeof fresh_weights / 2,
                                        fresh_cells, CAP),
                     HSART_OK);
    assert_same_memory(&map, &fresh);
}

static void bad_inputs(void **state)
{
    hsart_art_t art, map;
    hsart_art_config_t c = config();
    const size_t wl = sizeof map_weights / 2;
    uint32_t taught;
    uint8_t *odd = (uint8_t *)copy_words + 1;
    (void)state;
    assert_int_equal(init_map(&map), HSART_OK);
    taught = map.map_cells;
    assert_int_equal(hsart_art_init_map(NULL, &c, blob(), blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init_map(&art, NULL, blob(), blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(art.initialized, 0);
    assert_int_equal(hsart_art_init_map(&art, &c, NULL, blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, NULL, wl, map_cells, CAP), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights, wl, NULL, CAP), HSART_ERR_NULL_POINTER);
    /* The blob is checked as hsart_persist_check checks it. */
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size - 1u, map_weights, wl, map_cells, CAP),
                     HSART_ERR_TRUNCATED);
    memcpy(copy_words, blob_words, blob_size);
    ((uint8_t *)copy_words)[200] ^= 1u;
    assert_int_equal(hsart_art_init_map(&art, &c, (uint8_t *)copy_words, blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_CRC_MISMATCH);
    /* At an odd address the weights cannot be read in place. */
    memcpy(odd, blob_words, blob_size);
    assert_int_equal(hsart_art_init_map(&art, &c, odd, blob_size, map_weights, wl, map_cells, CAP), HSART_ERR_MAP);
    assert_int_equal(art.initialized, 0);
    c.dim = DIM + 1u;
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_DIMENSION);
    c = config();
    c.capacity = taught - 1u;
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights, wl, map_cells, CAP),
                     HSART_ERR_CAPACITY);
    c = config();
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights,
                                        HSART_MAP_WEIGHTS_LENGTH(DIM, CAP, taught) - 1u, map_cells, CAP),
                     HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights, wl, map_cells, CAP - 1u),
                     HSART_ERR_BUFFER_TOO_SMALL);
    /* Exactly the learned cells' weights are enough; a full map needs no weights buffer at all. */
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, map_weights,
                                        HSART_MAP_WEIGHTS_LENGTH(DIM, CAP, taught), map_cells, CAP),
                     HSART_OK);
    c.capacity = taught;
    assert_int_equal(HSART_MAP_WEIGHTS_LENGTH(DIM, taught, taught), 0);
    assert_int_equal(hsart_art_init_map(&art, &c, blob(), blob_size, NULL, 0, map_cells, taught), HSART_OK);
    {
        uint16_t d[DIM];
        hsart_art_result_t r;
        uint32_t f;
        hsart_status_t s = HSART_OK;
        for (f = 0; f < 400 && s == HSART_OK; f++) {
            descriptor(f + 5000u, d);
            s = hsart_art_present(&art, d, DIM, true, &r);
        }
        assert_int_equal(s, HSART_ERR_MEMORY_FULL); /* nothing changes, as without a map */
        assert_int_equal(art.count, taught);
    }
    /* A load would overwrite the map: refused, the memory unchanged. */
    assert_int_equal(hsart_persist_load(&map, blob(), blob_size), HSART_ERR_MAP);
    assert_int_equal(map.count, taught);
}

/* The journal's load into a memory with a map is refused as the blob's load is: HSART_ERR_MAP, unchanged. */
static void journal_load_refused(void **state)
{
    static sim_t sim;
    hsart_flash_t flash;
    hsart_art_t map, plain;
    hsart_art_config_t c = config();
    uint32_t taught;
    (void)state;
    flash = sim_flash(&sim);
    assert_int_equal(hsart_journal_slot_size(&flash, blob_size, &flash.slot_size), HSART_OK);
    assert_true(2u * flash.slot_size <= FLASH_BYTES);
    assert_int_equal(hsart_art_init(&plain, &c, ref_weights, sizeof ref_weights / 2, ref_cells, CAP), HSART_OK);
    assert_int_equal(hsart_persist_load(&plain, blob(), blob_size), HSART_OK);
    assert_int_equal(hsart_journal_save(&flash, &plain, NULL), HSART_OK);
    assert_int_equal(init_map(&map), HSART_OK);
    taught = map.count;
    assert_int_equal(hsart_journal_load(&flash, &map, NULL), HSART_ERR_MAP);
    assert_int_equal(map.count, taught);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_results_as_one_memory),
        cmocka_unit_test(map_is_never_written),
        cmocka_unit_test(save_writes_map_and_learned_cells),
        cmocka_unit_test(reset_goes_back_to_the_map),
        cmocka_unit_test(bad_inputs),
        cmocka_unit_test(journal_load_refused),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
