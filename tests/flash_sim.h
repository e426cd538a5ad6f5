/*
 * A simulated NOR flash for the journal tests (test_journal.c,
 * test_journal_tracker.c): erase sets a sector to 0xFF, a write can only
 * clear bits, and the power can be cut after any number of bytes written
 * and sectors erased. It checks the journal's rules as it goes: no byte
 * written twice without an erase, every write whole program units at unit
 * offsets from a buffer aligned as a uint64_t.
 */
#ifndef HSART_TESTS_FLASH_SIM_H
#define HSART_TESTS_FLASH_SIM_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hsart/journal.h"

enum { SECTOR = 256, FLASH_BYTES = 16384 };

/* The alignment of uint64_t: journal.h promises it for the data of every write. */
struct align_probe {
    char c;
    uint64_t x;
};
#define WRITE_ALIGN offsetof(struct align_probe, x)

typedef struct sim {
    uint8_t bytes[FLASH_BYTES];
    long budget;     /* operations before the power cut; -1: no cut */
    int off;         /* the power is cut: every operation fails */
    int overwrites;  /* bytes written without an erase first: a journal bug */
    int misaligned;  /* writes that broke the unit or alignment rule: a journal bug */
    int fail_read;   /* injected device errors */
    int fail_write;
    int fail_erase;
    long reads_left; /* reads that succeed before reads fail; -1: no limit */
    uint32_t unit;   /* program unit: writes must be whole, aligned units */
    unsigned long reads;
    unsigned long calls; /* every callback call */
    unsigned long ops;   /* one per byte written and per sector erased */
} sim_t;

static int consume(sim_t *s)
{
    if (s->off || s->budget == 0) {
        s->off = 1;
        return 0;
    }
    if (s->budget > 0) {
        s->budget--;
    }
    s->ops++;
    return 1;
}

static int sim_read(void *context, uint32_t offset, uint8_t *data, size_t length)
{
    sim_t *s = (sim_t *)context;
    s->calls++;
    if (s->off || s->fail_read || offset + length > FLASH_BYTES || s->reads_left == 0) {
        return -1;
    }
    if (s->reads_left > 0) {
        s->reads_left--;
    }
    s->reads++;
    memcpy(data, s->bytes + offset, length);
    return 0;
}

static int sim_write(void *context, uint32_t offset, const uint8_t *data, size_t length)
{
    sim_t *s = (sim_t *)context;
    size_t i;
    s->calls++;
    if (s->fail_write || offset + length > FLASH_BYTES) {
        return -1;
    }
    /* journal.h: whole units at unit offsets, at most max(32, unit) bytes, data aligned as a uint64_t. */
    if (offset % s->unit != 0 || length % s->unit != 0 || length == 0 ||
        length > (s->unit > 32 ? s->unit : 32) || (uintptr_t)data % WRITE_ALIGN != 0) {
        s->misaligned++;
        return -1;
    }
    for (i = 0; i < length; i++) {
        if (!consume(s)) {
            return -1; /* the bytes before the cut are written */
        }
        s->overwrites += s->bytes[offset + i] != 0xFF;
        s->bytes[offset + i] &= data[i];
    }
    return 0;
}

static int sim_erase(void *context, uint32_t offset)
{
    sim_t *s = (sim_t *)context;
    uint32_t i;
    s->calls++;
    if (s->fail_erase || offset % SECTOR != 0 || offset + SECTOR > FLASH_BYTES) {
        return -1;
    }
    if (!consume(s)) {
        /* Cut during the erase: half the sector erased, the rest scrambled. */
        for (i = 0; i < SECTOR; i++) {
            s->bytes[offset + i] = i < SECTOR / 2 ? 0xFF : (uint8_t)(s->bytes[offset + i] ^ (0x5A + i));
        }
        return -1;
    }
    memset(s->bytes + offset, 0xFF, SECTOR);
    return 0;
}

/* An erased flash of program unit `unit`, no cut, no failure. */
static void sim_erased_with_unit(sim_t *s, uint32_t unit);

/* The journal's view of an erased simulated flash of program unit 1 from offset 0: its callbacks and
 * sectors; the caller sizes the slots (hsart_journal_slot_size). */
static inline hsart_flash_t sim_flash(sim_t *s)
{
    hsart_flash_t flash;
    memset(&flash, 0, sizeof flash);
    sim_erased_with_unit(s, 1);
    flash.context = s;
    flash.read = sim_read;
    flash.write = sim_write;
    flash.erase = sim_erase;
    flash.sector_size = SECTOR;
    flash.program_unit = 1;
    return flash;
}

/* An erased flash of program unit `unit`, no cut, no failure. */
static void sim_erased_with_unit(sim_t *s, uint32_t unit)
{
    memset(s, 0, sizeof *s);
    memset(s->bytes, 0xFF, sizeof s->bytes);
    s->budget = -1;
    s->reads_left = -1;
    s->unit = unit;
}

#endif /* HSART_TESTS_FLASH_SIM_H */
