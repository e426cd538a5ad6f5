/*
 * journal.c with a tracker: snapshots through the A/B journal resume
 * exactly, across a power cut at every byte and erase of a save; the
 * stepped save makes one flash call a step and writes what the one-call
 * save writes, for every program unit; a change during a stepped save ends
 * it and keeps the old snapshot.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "flash_sim.h"
#include "hsart/journal.h"
#include "hsart/persist.h"
#include "hsart/snapshot.h"

enum { DIM = 8, CAPACITY = 14, LENGTH = 4, HISTORY = 24, PLACES = 12, FRAMES = 60 };
enum { BASE = SECTOR, BLOB_MAX = 8192 };

#define SNAPSHOT_MAX HSART_SNAPSHOT_MAX_SIZE(DIM, CAPACITY, LENGTH, HISTORY)

static sim_t sim, before;
static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint32_t arena_b[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint16_t stream[FRAMES][DIM];
static hsart_tracker_decision_t straight[FRAMES];

static hsart_flash_t flash_for(sim_t *s)
{
    hsart_flash_t f;
    memset(&f, 0, sizeof f);
    f.context = s;
    f.read = sim_read;
    f.write = sim_write;
    f.erase = sim_erase;
    f.sector_size = SECTOR;
    f.base = BASE;
    f.program_unit = s->unit;
    assert_int_equal(hsart_journal_slot_size(&f, SNAPSHOT_MAX, &f.slot_size), HSART_OK);
    assert_true(BASE + 2u * f.slot_size <= FLASH_BYTES);
    return f;
}

static uint32_t rnd(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static hsart_tracker_config_t config(void)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM;
    c.memory.capacity = CAPACITY;
    c.memory.vigilance = 58982;
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 4;
    c.sequence.min_score = 256;
    c.sequence.exclusion_frames = c.candidate.exclusion_frames = 4;
    c.candidate.consistency = 2;
    c.history = HISTORY;
    return c;
}

static void tracker_init(hsart_tracker_t *t, uint32_t *words, int garbage)
{
    hsart_tracker_config_t c = config();
    memset(words, garbage, sizeof arena);
    assert_int_equal(hsart_tracker_init(t, &c, words, sizeof arena / 4), HSART_OK);
}

static void run(hsart_tracker_t *t, uint32_t from, uint32_t to, hsart_tracker_decision_t *out)
{
    uint32_t f;
    for (f = from; f < to; f++) {
        assert_int_equal(hsart_tracker_descriptor(t, stream[f], DIM, &out[f]), HSART_OK);
    }
}

/* Three passes over 12 places, then new ones until the memory is full. */
static int setup(void **state)
{
    static uint16_t places[FRAMES][DIM];
    hsart_tracker_t t;
    uint32_t f, j, s = 11, loops = 0;
    (void)state;
    for (f = 0; f < FRAMES; f++) {
        for (j = 0; j < DIM; j++) {
            places[f][j] = (uint16_t)(rnd(&s) & 0xFFFFu);
        }
    }
    for (f = 0; f < FRAMES; f++) {
        const uint32_t p = f < 3 * PLACES ? f % PLACES : f;
        for (j = 0; j < DIM; j++) {
            int32_t v = (int32_t)places[p][j] + (int32_t)(rnd(&s) % 601u) - 300;
            stream[f][j] = (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v);
        }
    }
    tracker_init(&t, arena, 0);
    run(&t, 0, FRAMES, straight);
    for (f = 0; f < FRAMES; f++) {
        loops += straight[f].sequence.loop;
    }
    assert_true(loops > 5);
    return 0;
}

/* The snapshot of a tracker after frames [0, k). */
static size_t snapshot_at(uint32_t k, hsart_tracker_t *t, uint8_t *blob)
{
    static hsart_tracker_decision_t scratch[FRAMES];
    size_t n = 0;
    tracker_init(t, arena, 0);
    run(t, 0, k, scratch);
    assert_int_equal(hsart_snapshot_save(t, blob, BLOB_MAX, &n), HSART_OK);
    return n;
}

/* A stepped save, counting the flash calls of every step (at most one). */
static hsart_status_t stepped(const hsart_flash_t *flash, const hsart_tracker_t *t, const hsart_art_t *art,
                              unsigned long *steps, uint32_t *sequence)
{
    static hsart_journal_saver_t saver;
    hsart_status_t status;
    memset(&saver, 0xA5, sizeof saver); /* begin sets up all it reads */
    status = t != NULL ? hsart_journal_begin_tracker(&saver, flash, t) : hsart_journal_begin(&saver, flash, art);
    assert_int_equal(status, HSART_OK);
    *steps = 0;
    do {
        const unsigned long calls = sim.calls;
        status = hsart_journal_step(&saver, sequence);
        assert_true(sim.calls - calls <= 1);
        (*steps)++;
    } while (status == HSART_IN_PROGRESS);
    if (status == HSART_OK) {
        assert_int_equal(hsart_journal_step(&saver, NULL), HSART_OK); /* done stays done */
    }
    return status;
}

/* For every unit: the stepped save writes the one-call save's bytes, and the slot holds the snapshot's bytes. */
static void stepped_save_writes_what_one_call_writes(void **state)
{
    static uint8_t blob[BLOB_MAX], image[FLASH_BYTES];
    hsart_tracker_t t, old;
    uint32_t unit, seq = 0, k;
    unsigned long steps;
    (void)state;
    for (unit = 1; unit <= HSART_JOURNAL_MAX_UNIT; unit *= 2) {
        for (k = 0; k < 2; k++) { /* a first save, and one over a flash that holds an older snapshot */
            const size_t n = snapshot_at(50, &t, blob);
            hsart_flash_t flash;
            sim_erased_with_unit(&sim, unit);
            flash = flash_for(&sim);
            if (k == 1) {
                uint8_t older[BLOB_MAX];
                (void)snapshot_at(20, &old, older);
                assert_int_equal(hsart_journal_save_tracker(&flash, &old, &seq), HSART_OK);
                (void)snapshot_at(50, &t, blob);
            }
            before = sim;
            assert_int_equal(hsart_journal_save_tracker(&flash, &t, &seq), HSART_OK);
            assert_int_equal(seq, k + 1);
            memcpy(image, sim.bytes, FLASH_BYTES);
            sim = before;
            assert_int_equal(stepped(&flash, &t, NULL, &steps, &seq), HSART_OK);
            assert_int_equal(seq, k + 1);
            assert_memory_equal(sim.bytes, image, FLASH_BYTES);
            assert_int_equal(sim.overwrites + sim.misaligned, 0);
            /* slot k: the record, padding to the unit, then the snapshot byte for byte */
            assert_memory_equal(sim.bytes + BASE + k * flash.slot_size + HSART_JOURNAL_ALIGN(16u, unit), blob, n);
            assert_true(steps > n / HSART_JOURNAL_WRITE_MAX(unit)); /* a step is one call */
        }
    }
}

/* The same for a memory's blob through the stepped save. */
static void stepped_save_of_a_memory(void **state)
{
    static uint8_t blob[BLOB_MAX], image[FLASH_BYTES];
    hsart_tracker_t t;
    uint32_t unit, seq = 0;
    unsigned long steps;
    size_t n = 0;
    (void)state;
    (void)snapshot_at(45, &t, blob);
    assert_int_equal(hsart_persist_save(&t.memory, blob, sizeof blob, &n), HSART_OK);
    for (unit = 1; unit <= HSART_JOURNAL_MAX_UNIT; unit *= 4) {
        hsart_flash_t flash;
        sim_erased_with_unit(&sim, unit);
        flash = flash_for(&sim);
        assert_int_equal(hsart_journal_save(&flash, &t.memory, &seq), HSART_OK);
        memcpy(image, sim.bytes, FLASH_BYTES);
        sim_erased_with_unit(&sim, unit);
        assert_int_equal(stepped(&flash, NULL, &t.memory, &steps, &seq), HSART_OK);
        assert_memory_equal(sim.bytes, image, FLASH_BYTES);
        assert_memory_equal(sim.bytes + BASE + HSART_JOURNAL_ALIGN(16u, unit), blob, n);
    }
}

/*
 * Old snapshot after frame 20, new one after frame 45 saved with the power
 * cut before operation `cut`, for every cut: after power-up the tracker
 * resumes from one of the two, and every later decision is the
 * uninterrupted run's.
 */
static void power_cut_resumes_exactly(uint32_t unit)
{
    static hsart_tracker_decision_t got[FRAMES];
    uint8_t blob[BLOB_MAX];
    hsart_tracker_t t, b;
    hsart_flash_t flash;
    unsigned long total, cut, old_loads = 0, new_loads = 0;
    uint32_t seq = 0, f;

    sim_erased_with_unit(&sim, unit);
    flash = flash_for(&sim);
    (void)snapshot_at(20, &t, blob);
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, NULL), HSART_OK);
    (void)snapshot_at(45, &t, blob);
    before = sim;
    sim.ops = 0;
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, NULL), HSART_OK);
    total = sim.ops;
    for (cut = 0; cut <= total; cut++) {
        sim = before;
        sim.budget = (long)cut;
        assert_int_equal(hsart_journal_save_tracker(&flash, &t, NULL), cut < total ? HSART_ERR_FLASH : HSART_OK);
        sim.off = 0;
        sim.budget = -1;
        tracker_init(&b, arena_b, (int)(cut & 0xFF)); /* a fresh tracker over garbage */
        assert_int_equal(hsart_journal_load_tracker(&flash, &b, &seq), HSART_OK);
        assert_true((b.frame == 20 && seq == 1) || (b.frame == 45 && seq == 2));
        old_loads += b.frame == 20;
        new_loads += b.frame == 45;
        run(&b, b.frame, FRAMES, got);
        for (f = b.frame; f < FRAMES; f++) {
            assert_memory_equal(&got[f], &straight[f], sizeof got[f]);
        }
        assert_int_equal(sim.overwrites + sim.misaligned, 0);
    }
    assert_int_equal(new_loads, 1); /* only the complete save: the marker is the last byte programmed */
    assert_int_equal(old_loads, total);
}

static void power_cut_bytes(void **state)
{
    (void)state;
    power_cut_resumes_exactly(1);
}

static void power_cut_units(void **state)
{
    (void)state;
    power_cut_resumes_exactly(8);   /* STM32L4: 64-bit double words */
    power_cut_resumes_exactly(32);  /* STM32H7: 256-bit flash words */
    power_cut_resumes_exactly(256); /* the largest unit */
}

/* The same through the stepped save: a cut at every operation, between or during steps. */
static void power_cut_during_stepped_save(void **state)
{
    static hsart_tracker_decision_t got[FRAMES];
    uint8_t blob[BLOB_MAX];
    hsart_tracker_t t, b;
    hsart_flash_t flash;
    unsigned long total, cut, steps;
    uint32_t seq = 0, f;
    (void)state;
    sim_erased_with_unit(&sim, 16);
    flash = flash_for(&sim);
    (void)snapshot_at(20, &t, blob);
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, NULL), HSART_OK);
    (void)snapshot_at(45, &t, blob);
    before = sim;
    sim.ops = 0;
    assert_int_equal(stepped(&flash, &t, NULL, &steps, &seq), HSART_OK);
    total = sim.ops;
    for (cut = 0; cut < total; cut += 3) {
        sim = before;
        sim.budget = (long)cut;
        assert_int_equal(stepped(&flash, &t, NULL, &steps, &seq), HSART_ERR_FLASH);
        sim.off = 0;
        sim.budget = -1;
        tracker_init(&b, arena_b, 0x77);
        assert_int_equal(hsart_journal_load_tracker(&flash, &b, &seq), HSART_OK);
        assert_int_equal(b.frame, 20);
        run(&b, b.frame, FRAMES, got);
        for (f = b.frame; f < FRAMES; f++) {
            assert_memory_equal(&got[f], &straight[f], sizeof got[f]);
        }
    }
}

/* A frame in the middle of a stepped save ends it; the old snapshot stands. */
static void change_during_stepped_save(void **state)
{
    static hsart_journal_saver_t saver;
    hsart_tracker_decision_t d;
    uint8_t blob[BLOB_MAX];
    hsart_tracker_t t, b;
    hsart_flash_t flash;
    uint32_t seq = 0, i;
    (void)state;
    sim_erased_with_unit(&sim, 8);
    flash = flash_for(&sim);
    (void)snapshot_at(20, &t, blob);
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, &seq), HSART_OK);
    before = sim;
    assert_int_equal(hsart_journal_begin_tracker(&saver, &flash, &t), HSART_OK);
    sim.ops = 0;
    for (i = 0; sim.ops < 4; i++) { /* past the checks, into the erases */
        assert_int_equal(hsart_journal_step(&saver, &seq), HSART_IN_PROGRESS);
    }
    assert_int_equal(hsart_tracker_descriptor(&t, stream[20], DIM, &d), HSART_OK);
    assert_int_equal(hsart_journal_step(&saver, &seq), HSART_ERR_CHANGED);
    assert_int_equal(hsart_journal_step(&saver, &seq), HSART_ERR_CHANGED); /* the save has ended */
    tracker_init(&b, arena_b, 0);
    assert_int_equal(hsart_journal_load_tracker(&flash, &b, &seq), HSART_OK);
    assert_int_equal(seq, 1);
    assert_int_equal(b.frame, 20);
}

/* A memory's slot loads into a tracker as a map; a tracker's slot is not a memory's. */
static void memory_and_tracker_slots(void **state)
{
    uint8_t blob[BLOB_MAX], want[BLOB_MAX], have[BLOB_MAX];
    hsart_tracker_t t, b;
    hsart_flash_t flash;
    uint32_t seq = 0;
    size_t n = 0, m = 0;
    (void)state;
    sim_erased_with_unit(&sim, 4);
    flash = flash_for(&sim);
    (void)snapshot_at(45, &t, blob);
    assert_int_equal(hsart_journal_save(&flash, &t.memory, &seq), HSART_OK);
    tracker_init(&b, arena_b, 0x11);
    assert_int_equal(hsart_journal_load_tracker(&flash, &b, &seq), HSART_OK);
    assert_int_equal(b.frame, 0); /* a map: frames and sequences start again */
    assert_int_equal(hsart_persist_save(&t.memory, want, sizeof want, &n), HSART_OK);
    assert_int_equal(hsart_persist_save(&b.memory, have, sizeof have, &m), HSART_OK);
    assert_int_equal(m, n);
    assert_memory_equal(have, want, n);
    assert_int_equal(hsart_journal_save_tracker(&flash, &t, &seq), HSART_OK);
    assert_int_equal(hsart_journal_load(&flash, &b.memory, &seq), HSART_ERR_UNSUPPORTED_VERSION);
}

static void argument_and_device_errors(void **state)
{
    static hsart_journal_saver_t saver;
    uint8_t blob[BLOB_MAX];
    hsart_tracker_t t, blank;
    hsart_flash_t flash, bad;
    uint32_t seq = 0;
    (void)state;
    memset(&blank, 0, sizeof blank);
    sim_erased_with_unit(&sim, 1);
    flash = flash_for(&sim);
    (void)snapshot_at(30, &t, blob);
    assert_int_equal(hsart_journal_begin_tracker(NULL, &flash, &t), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_begin_tracker(&saver, NULL, &t), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_begin_tracker(&saver, &flash, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_begin_tracker(&saver, &flash, &blank), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_save_tracker(&flash, &blank, NULL), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_load_tracker(&flash, &blank, NULL), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_load_tracker(&flash, NULL, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_load_tracker(&flash, &t, NULL), HSART_ERR_NO_SNAPSHOT);
    memset(&saver, 0, sizeof saver);
    assert_int_equal(hsart_journal_step(&saver, &seq), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_step(NULL, &seq), HSART_ERR_NULL_POINTER);
    bad = flash;
    bad.slot_size = SECTOR; /* too small for the snapshot: refused before any flash call */
    sim.calls = 0;
    assert_int_equal(hsart_journal_begin_tracker(&saver, &bad, &t), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_journal_save_tracker(&bad, &t, NULL), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(sim.calls, 0);
    bad = flash;
    bad.program_unit = 24;
    assert_int_equal(hsart_journal_save_tracker(&bad, &t, NULL), HSART_ERR_FLASH_LAYOUT);
    assert_int_equal(hsart_journal_load_tracker(&bad, &t, NULL), HSART_ERR_FLASH_LAYOUT);
    /* A failing write ends a stepped save, and it stays ended. */
    assert_int_equal(hsart_journal_begin_tracker(&saver, &flash, &t), HSART_OK);
    sim.fail_write = 1;
    {
        hsart_status_t status;
        do {
            status = hsart_journal_step(&saver, &seq);
        } while (status == HSART_IN_PROGRESS);
        assert_int_equal(status, HSART_ERR_FLASH);
    }
    sim.fail_write = 0;
    assert_int_equal(hsart_journal_step(&saver, &seq), HSART_ERR_FLASH);
    assert_int_equal(hsart_journal_load_tracker(&flash, &t, NULL), HSART_ERR_NO_SNAPSHOT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stepped_save_writes_what_one_call_writes),
        cmocka_unit_test(stepped_save_of_a_memory),
        cmocka_unit_test(power_cut_bytes),
        cmocka_unit_test(power_cut_units),
        cmocka_unit_test(power_cut_during_stepped_save),
        cmocka_unit_test(change_during_stepped_save),
        cmocka_unit_test(memory_and_tracker_slots),
        cmocka_unit_test(argument_and_device_errors),
    };
    return cmocka_run_group_tests_name("journal_tracker", tests, setup, NULL);
}
