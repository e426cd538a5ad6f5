/*
 * journal.c with a memory: the A/B flash journal on a simulated NOR flash,
 * with a power cut at every byte written and during every erase of a save,
 * for every program unit from 1 to 256 bytes (test_journal_tracker.c: the
 * same for a tracker's snapshot, and the stepped save).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fixture_memory.h"
#include "flash_sim.h"
#include "hsart/journal.h"
#include "hsart/persist.h"

enum { BASE = 2 * SECTOR, BLOB_MAX = 4096 };

static sim_t sim;

static hsart_flash_t flash_for(sim_t *s, uint32_t slot_size)
{
    hsart_flash_t f;
    memset(&f, 0, sizeof f);
    f.context = s;
    f.read = sim_read;
    f.write = sim_write;
    f.erase = sim_erase;
    f.sector_size = SECTOR;
    f.base = BASE;
    f.slot_size = slot_size;
    f.program_unit = s->unit;
    return f;
}

/* Slot bytes for the fixture's largest blob, with the simulated flash's unit. */
static uint32_t slot_size(void)
{
    hsart_flash_t f = flash_for(&sim, 0);
    uint32_t size = 0;
    assert_int_equal(hsart_journal_slot_size(&f, HSART_PERSIST_BLOB_SIZE(FIX_DIM, FIX_CAP), &size), HSART_OK);
    assert_true(BASE + 2 * size <= FLASH_BYTES);
    return size;
}

static void sim_erased(sim_t *s)
{
    sim_erased_with_unit(s, 1);
}

static size_t blob_of(const hsart_art_t *art, uint8_t *blob)
{
    size_t n = 0;
    assert_int_equal(hsart_persist_save(art, blob, BLOB_MAX, &n), HSART_OK);
    return n;
}

/* The memory after `frames` frames of stream 1: snapshot k of a robot's day. */
static void snapshot(fixture_t *f, uint32_t frames)
{
    fixture_init(f, FIX_CAP);
    fixture_feed(f, 1, 0, frames);
}

/* An erased flash holding snapshot s1 (20 frames); s2 (30 frames) is ready to save. */
static hsart_flash_t flash_with_first_snapshot(fixture_t *s1, fixture_t *s2)
{
    hsart_flash_t flash;
    sim_erased(&sim);
    flash = flash_for(&sim, slot_size());
    snapshot(s1, 20);
    snapshot(s2, 30);
    assert_int_equal(hsart_journal_save(&flash, &s1->art, NULL), HSART_OK);
    return flash;
}

static void slot_sizes(void **state)
{
    hsart_flash_t f;
    uint32_t size = 0, unit;
    const size_t blob = HSART_PERSIST_BLOB_SIZE(FIX_DIM, FIX_CAP);
    (void)state;
    sim_erased(&sim);
    f = flash_for(&sim, 0);
    assert_int_equal(hsart_journal_slot_size(&f, blob, &size), HSART_OK);
    assert_int_equal(size % SECTOR, 0);
    assert_true(size >= 24 + blob && size < SECTOR + 24 + blob); /* unit 1: 16 + L + 8 */
    assert_int_equal(size, HSART_JOURNAL_SLOT_SIZE(blob, SECTOR, 1u));
    f.sector_size = 4096;
    assert_int_equal(hsart_journal_slot_size(&f, HSART_PERSIST_BLOB_SIZE(128, 1000), &size), HSART_OK);
    assert_int_equal(size, 524288); /* 24 + 44 + 1000 * 524 = 524068 bytes: 128 sectors */
    for (unit = 1; unit <= HSART_JOURNAL_MAX_UNIT; unit *= 2) {
        f.program_unit = unit;
        f.sector_size = 256;
        assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_OK);
        /* header, blob and marker each padded to the unit, then whole sectors */
        assert_int_equal(size, HSART_JOURNAL_SLOT_SIZE(1001, 256u, unit));
        assert_true(size >= (unit > 16 ? unit : 16) + (1001 + unit - 1) / unit * unit + (unit > 8 ? unit : 8));
    }
    f.program_unit = 0; /* 0 is byte-writable, as 1 */
    assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_OK);
    assert_int_equal(size, HSART_JOURNAL_SLOT_SIZE(1001, 256u, 1u));
    f.program_unit = 3; /* not a power of two */
    assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_ERR_FLASH_LAYOUT);
    f.program_unit = 512; /* above HSART_JOURNAL_MAX_UNIT */
    assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_ERR_FLASH_LAYOUT);
    f.program_unit = 64;
    f.sector_size = 32; /* the unit must divide the sector */
    assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_ERR_FLASH_LAYOUT);
    f.program_unit = 1;
    f.sector_size = 0;
    assert_int_equal(hsart_journal_slot_size(&f, 1001, &size), HSART_ERR_FLASH_LAYOUT);
    f.sector_size = SECTOR;
    assert_int_equal(hsart_journal_slot_size(&f, (size_t)0xFFFFFFF0u, &size), HSART_ERR_SIZE_OVERFLOW);
    assert_int_equal(hsart_journal_slot_size(&f, 8, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_slot_size(NULL, 8, &size), HSART_ERR_NULL_POINTER);
}

static void save_load_alternates_slots(void **state)
{
    hsart_flash_t flash;
    fixture_t a, got;
    uint8_t want[BLOB_MAX], have[BLOB_MAX];
    uint32_t seq = 0, k;
    size_t n;
    (void)state;
    sim_erased(&sim);
    flash = flash_for(&sim, slot_size());
    fixture_init(&got, FIX_CAP);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_ERR_NO_SNAPSHOT);
    for (k = 1; k <= 5; k++) {
        snapshot(&a, 10 * k);
        assert_int_equal(hsart_journal_save(&flash, &a.art, &seq), HSART_OK);
        assert_int_equal(seq, k);
        /* Odd sequences in slot A, even in slot B. */
        assert_memory_equal(sim.bytes + BASE + (k % 2 ? 0 : flash.slot_size), "HSJR", 4);
        fixture_init(&got, FIX_CAP);
        assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
        assert_int_equal(seq, k);
        n = blob_of(&a.art, want);
        assert_int_equal(blob_of(&got.art, have), n);
        assert_memory_equal(have, want, n);
    }
    assert_int_equal(sim.overwrites, 0);
}

/*
 * Save snapshot `next` over a flash that holds snapshots 1..previous, with
 * the power cut before operation `cut`, for every cut; then power up and load.
 */
static void power_cut_at_every_operation(uint32_t previous, uint32_t unit)
{
    static sim_t before;
    hsart_flash_t flash;
    fixture_t old_mem, new_mem, got;
    uint8_t old_blob[BLOB_MAX], new_blob[BLOB_MAX], have[BLOB_MAX];
    size_t old_n = 0, new_n, have_n;
    unsigned long total, cut, loaded_old = 0, loaded_new = 0;
    uint32_t k, seq;

    sim_erased_with_unit(&sim, unit);
    sim_erased_with_unit(&before, unit);
    flash = flash_for(&before, slot_size());
    for (k = 1; k <= previous; k++) {
        snapshot(&old_mem, 12 * k);
        assert_int_equal(hsart_journal_save(&flash, &old_mem.art, NULL), HSART_OK);
    }
    if (previous > 0) {
        old_n = blob_of(&old_mem.art, old_blob);
    }
    snapshot(&new_mem, 12 * (previous + 1) + 5);
    new_n = blob_of(&new_mem.art, new_blob);

    sim = before;
    sim.ops = 0;
    flash = flash_for(&sim, slot_size());
    assert_int_equal(hsart_journal_save(&flash, &new_mem.art, NULL), HSART_OK);
    total = sim.ops;
    assert_true(total > new_n); /* every byte of the blob, the record, the marker and the erases */

    for (cut = 0; cut <= total; cut++) {
        sim = before;
        sim.budget = (long)cut;
        assert_int_equal(hsart_journal_save(&flash, &new_mem.art, NULL), cut < total ? HSART_ERR_FLASH : HSART_OK);
        sim.off = 0; /* power back */
        sim.budget = -1;
        fixture_init(&got, FIX_CAP);
        if (previous == 0 && cut < total) {
            hsart_status_t status = hsart_journal_load(&flash, &got.art, &seq);
            assert_true(status == HSART_ERR_NO_SNAPSHOT || status == HSART_OK);
            if (status != HSART_OK) {
                assert_int_equal(got.art.count, 0);
                continue;
            }
        } else {
            assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
        }
        have_n = blob_of(&got.art, have);
        if (have_n == new_n && memcmp(have, new_blob, new_n) == 0) {
            loaded_new++;
            assert_int_equal(seq, previous + 1);
        } else {
            assert_int_equal(have_n, old_n);
            assert_memory_equal(have, old_blob, old_n);
            assert_int_equal(seq, previous);
            loaded_old++;
        }
        assert_int_equal(sim.overwrites, 0);
        assert_int_equal(sim.misaligned, 0);
    }
    /* Only the complete save (and a cut after the marker's last byte: none) gives the new one. */
    assert_int_equal(loaded_new, 1);
    if (previous > 0) {
        assert_int_equal(loaded_old, total);
    }
}

static void power_cut_first_save(void **state)
{
    (void)state;
    power_cut_at_every_operation(0, 1);
}

static void power_cut_second_save(void **state)
{
    (void)state;
    power_cut_at_every_operation(1, 1);
}

static void power_cut_with_both_slots_full(void **state)
{
    (void)state;
    power_cut_at_every_operation(2, 1);
    power_cut_at_every_operation(3, 1);
}

/* Every program unit: aligned whole-unit writes only, and the power-cut guarantees. */
static void power_cut_with_every_unit(void **state)
{
    uint32_t unit;
    (void)state;
    for (unit = 2; unit <= HSART_JOURNAL_MAX_UNIT; unit *= 2) {
        power_cut_at_every_operation(0, unit);
        power_cut_at_every_operation(2, unit);
    }
}

static void corrupt_newest_falls_back_and_is_overwritten(void **state)
{
    hsart_flash_t flash;
    fixture_t s1, s2, s3, got;
    uint8_t want[BLOB_MAX], have[BLOB_MAX];
    uint32_t seq = 0;
    size_t n;
    (void)state;
    flash = flash_with_first_snapshot(&s1, &s2);
    assert_int_equal(hsart_journal_save(&flash, &s2.art, NULL), HSART_OK);
    sim.bytes[BASE + flash.slot_size + 16 + 100] ^= 0x04; /* a bit in slot B's blob */
    fixture_init(&got, FIX_CAP);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
    assert_int_equal(seq, 1);
    n = blob_of(&s1.art, want);
    assert_int_equal(blob_of(&got.art, have), n);
    assert_memory_equal(have, want, n);
    /* The next save goes into the corrupt slot and keeps slot A's snapshot. */
    snapshot(&s3, 40);
    assert_int_equal(hsart_journal_save(&flash, &s3.art, &seq), HSART_OK);
    assert_int_equal(seq, 2);
    assert_memory_equal(sim.bytes + BASE + flash.slot_size, "HSJR", 4);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
    assert_int_equal(got.art.frames, 40);
    /* Both slots corrupt: no snapshot. */
    sim.bytes[BASE + 16 + 60] ^= 0x01;
    sim.bytes[BASE + flash.slot_size + 16 + 60] ^= 0x01;
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_ERR_NO_SNAPSHOT);
    assert_int_equal(got.art.frames, 40); /* unchanged */
}

/* Rewrite slot k's sequence number, keeping its record CRC and commit marker valid. */
static void set_sequence(const hsart_flash_t *flash, uint32_t k, uint32_t seq)
{
    uint8_t *slot = sim.bytes + BASE + k * flash->slot_size;
    uint32_t length = slot[8] | slot[9] << 8 | slot[10] << 16 | (uint32_t)slot[11] << 24, crc, i;
    for (i = 0; i < 4; i++) {
        slot[4 + i] = (uint8_t)(seq >> (8 * i));
        slot[16 + length + 4 + i] = (uint8_t)(seq >> (8 * i));
    }
    crc = hsart_crc32(0, slot, 12);
    for (i = 0; i < 4; i++) {
        slot[12 + i] = (uint8_t)(crc >> (8 * i));
    }
}

static void sequence_wraps_around(void **state)
{
    hsart_flash_t flash;
    fixture_t s1, s2, got;
    uint32_t seq = 0;
    (void)state;
    flash = flash_with_first_snapshot(&s1, &s2);
    set_sequence(&flash, 0, 0xFFFFFFFFu);
    assert_int_equal(hsart_journal_save(&flash, &s2.art, &seq), HSART_OK);
    assert_int_equal(seq, 0);
    fixture_init(&got, FIX_CAP);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
    assert_int_equal(seq, 0);
    assert_int_equal(got.art.frames, 30);
}

static void device_errors(void **state)
{
    hsart_flash_t flash;
    fixture_t s1, s2, got;
    uint32_t seq = 0;
    (void)state;
    flash = flash_with_first_snapshot(&s1, &s2);
    sim.fail_write = 1;
    assert_int_equal(hsart_journal_save(&flash, &s2.art, NULL), HSART_ERR_FLASH);
    sim.fail_write = 0;
    sim.fail_erase = 1;
    assert_int_equal(hsart_journal_save(&flash, &s2.art, NULL), HSART_ERR_FLASH);
    sim.fail_erase = 0;
    sim.fail_read = 1;
    fixture_init(&got, FIX_CAP);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_ERR_FLASH);
    assert_int_equal(hsart_journal_save(&flash, &s2.art, NULL), HSART_ERR_FLASH);
    sim.fail_read = 0;
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_OK);
    assert_int_equal(got.art.frames, 20);
}

/* A read failing at any point of a load: the memory is unchanged, or (when the
 * copy had begun) empty; never partly loaded. */
static void read_failure_at_every_read(void **state)
{
    hsart_flash_t flash;
    fixture_t s1, s2, got, before;
    unsigned long total, n, emptied = 0;
    (void)state;
    flash = flash_with_first_snapshot(&s1, &s2);
    assert_int_equal(hsart_journal_save(&flash, &s2.art, NULL), HSART_OK);
    fixture_init(&got, FIX_CAP);
    sim.reads = 0;
    assert_int_equal(hsart_journal_load(&flash, &got.art, NULL), HSART_OK);
    total = sim.reads;
    for (n = 0; n < total; n++) {
        snapshot(&got, 7); /* some other content to protect */
        before = got;
        sim.reads_left = (long)n;
        assert_int_equal(hsart_journal_load(&flash, &got.art, NULL), HSART_ERR_FLASH);
        sim.reads_left = -1;
        if (got.art.count == 0) {
            emptied++;
            assert_int_equal(got.art.frames, 0);
        } else {
            assert_memory_equal(got.weights, before.weights, sizeof got.weights);
            assert_memory_equal(got.cells, before.cells, sizeof got.cells);
            assert_int_equal(got.art.frames, before.art.frames);
        }
    }
    assert_true(emptied > 0 && emptied < total); /* both cases were reached */
}

static void layout_and_argument_errors(void **state)
{
    hsart_flash_t flash, bad;
    fixture_t s1, got;
    hsart_art_t blank;
    uint32_t seq;
    (void)state;
    memset(&blank, 0, sizeof blank);
    sim_erased(&sim);
    flash = flash_for(&sim, slot_size());
    snapshot(&s1, 20);
    fixture_init(&got, FIX_CAP);
    bad = flash;
    bad.sector_size = 0;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    assert_int_equal(hsart_journal_load(&bad, &got.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.base = SECTOR / 2;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.slot_size = flash.slot_size + 1;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.slot_size = 0;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.base = 0xFFFFF000u;
    bad.slot_size = 0x1000u;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.program_unit = 6;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_FLASH_LAYOUT);
    assert_int_equal(hsart_journal_load(&bad, &got.art, NULL), HSART_ERR_FLASH_LAYOUT);
    bad = flash;
    bad.erase = NULL;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_save(NULL, &s1.art, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_save(&flash, NULL, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_journal_save(&flash, &blank, NULL), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_load(&flash, &blank, NULL), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_journal_load(&flash, NULL, NULL), HSART_ERR_NULL_POINTER);
    /* A slot too small for the blob: refused before anything is erased. */
    bad = flash;
    bad.sector_size = 64;
    bad.slot_size = 64;
    assert_true(HSART_PERSIST_BLOB_SIZE(FIX_DIM, s1.art.count) > 64 - 24);
    sim.ops = 0;
    assert_int_equal(hsart_journal_save(&bad, &s1.art, NULL), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(sim.ops, 0);
    /* A valid snapshot that does not fit the destination. */
    assert_int_equal(hsart_journal_save(&flash, &s1.art, NULL), HSART_OK);
    {
        fixture_t small;
        fixture_init(&small, s1.art.count - 1);
        assert_int_equal(hsart_journal_load(&flash, &small.art, &seq), HSART_ERR_CAPACITY);
        assert_int_equal(small.art.count, 0);
    }
    /* A flash of zeros holds nothing. */
    memset(sim.bytes, 0, sizeof sim.bytes);
    assert_int_equal(hsart_journal_load(&flash, &got.art, &seq), HSART_ERR_NO_SNAPSHOT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(slot_sizes),
        cmocka_unit_test(save_load_alternates_slots),
        cmocka_unit_test(power_cut_first_save),
        cmocka_unit_test(power_cut_second_save),
        cmocka_unit_test(power_cut_with_both_slots_full),
        cmocka_unit_test(power_cut_with_every_unit),
        cmocka_unit_test(corrupt_newest_falls_back_and_is_overwritten),
        cmocka_unit_test(sequence_wraps_around),
        cmocka_unit_test(device_errors),
        cmocka_unit_test(read_failure_at_every_read),
        cmocka_unit_test(layout_and_argument_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
