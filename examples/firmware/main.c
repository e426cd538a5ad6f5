/*
 * Example firmware: the whole hsart pipeline over camera frames compiled in
 * (frames.h, RGB565 from a DCMI-style camera), with static buffers only.
 *
 * Per frame one call, hsart_tracker_frame: descriptor -> visual memory ->
 * single-frame candidate and sequence matching (4-frame sequences here).
 * Halfway, the whole tracker is saved as a snapshot and resumed in a second
 * tracker, as after a power cycle; both then see the rest of the frames and
 * must decide alike. A loop that starts a path takes back frames before it
 * (hsart_tracker_backfill): those that were no loop are reported then, as
 * loops of their own. At the end the whole tracker goes through the flash
 * journal (a RAM-backed flash with 8-byte program units, as STM32L4's) in
 * bounded steps, and loads back into the second tracker. Every output goes into one
 * FNV-1a digest, printed with the counts by semihosting (or stdout on the
 * host, where tests/cross_probe.py builds the same file and compares the
 * digests). Exit status 0 when every call returned HSART_OK.
 *
 * Built for QEMU's mps2-an385 board (Cortex-M3) with examples/minimal/startup.c; see
 * docs/firmware.md.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "frames.h"
#include "hsart/hsart.h"

enum { DIM = 128, CAPACITY = 64, LENGTH = 4, SECTOR = 1024, UNIT = 8 };
#define SNAPSHOT_MAX HSART_SNAPSHOT_MAX_SIZE(DIM, CAPACITY, LENGTH, DEMO_FRAMES)
#define SLOT HSART_JOURNAL_SLOT_SIZE(SNAPSHOT_MAX, SECTOR, UNIT)

/* All state is static: what a firmware reserves at link time. */
static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, DEMO_FRAMES)];
static uint32_t arena_resumed[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, DEMO_FRAMES)];
static uint8_t blob[SNAPSHOT_MAX]; /* the whole tracker */
static uint8_t flash[2u * SLOT];    /* the journal's two slots */
static hsart_journal_saver_t saver;

static uint32_t digest = 2166136261u;
static uint8_t was_loop[HSART_SEQ_MAX_LENGTH]; /* frame t's loop at t % 64: the frames a loop may take back */

static void mix(uint32_t v)
{
    int i;
    for (i = 0; i < 4; i++) {
        digest = (digest ^ ((v >> (8 * i)) & 0xFFu)) * 16777619u;
    }
}

static int flash_read(void *c, uint32_t at, uint8_t *d, size_t n)
{
    (void)c;
    memcpy(d, flash + at, n);
    return 0;
}

static int flash_write(void *c, uint32_t at, const uint8_t *d, size_t n)
{
    size_t i;
    (void)c;
    for (i = 0; i < n; i++) {
        flash[at + i] &= d[i]; /* NOR flash: programming clears bits */
    }
    return 0;
}

static int flash_erase(void *c, uint32_t at)
{
    (void)c;
    memset(flash + at, 0xFF, SECTOR);
    return 0;
}

int main(void)
{
    hsart_tracker_config_t cfg = hsart_tracker_config_default();
    hsart_tracker_t tracker, resumed;
    hsart_tracker_decision_t d, r;
    hsart_flash_t fl = {NULL, flash_read, flash_write, flash_erase, SECTOR, 0, SLOT, UNIT};
    hsart_image_t image;
    uint32_t t, loops = 0, candidates = 0, snapshot = 0, steps = 0, crc, taken = 0;
    uint32_t back[HSART_SEQ_MAX_LENGTH], back_matched[HSART_SEQ_MAX_LENGTH];
    size_t n = 0, count = 0, k;
    hsart_status_t status;
    int failures = 0;

    /* For this short, coarse sequence (32 x 24, every 3rd frame): a lower
     * vigilance, short sequences, a short exclusion window, few candidates. */
    cfg.memory.capacity = CAPACITY;
    cfg.memory.vigilance = 64000; /* 0.977 */
    cfg.candidate.consistency = 1;
    cfg.candidate.exclusion_frames = cfg.sequence.exclusion_frames = 3;
    cfg.sequence.length = LENGTH;
    cfg.sequence.min_score = HSART_SEQ_ONE; /* 1.0 */
    cfg.sequence.min_candidates = 4;
    cfg.history = DEMO_FRAMES;
    failures += hsart_tracker_init(&tracker, &cfg, arena, sizeof arena / sizeof arena[0]) != HSART_OK;
    image.width = DEMO_WIDTH;
    image.height = DEMO_HEIGHT;
    image.stride = DEMO_WIDTH * 2u;
    image.format = HSART_PIXEL_RGB565;

    for (t = 0; t < DEMO_FRAMES && failures == 0; t++) {
        uint32_t i;
        if (t == DEMO_FRAMES / 2) { /* a power cycle: the whole tracker saved, then resumed */
            failures += hsart_snapshot_save(&tracker, blob, sizeof blob, &n) != HSART_OK;
            failures += hsart_tracker_init(&resumed, &cfg, arena_resumed,
                                           sizeof arena_resumed / sizeof arena_resumed[0]) != HSART_OK;
            failures += hsart_snapshot_load(&resumed, blob, n) != HSART_OK;
            mix((uint32_t)n);
            mix(hsart_crc32(0, blob, n));
        }
        image.data = demo_frames[t];
        failures += hsart_tracker_frame(&tracker, &image, &d) != HSART_OK;
        if (t >= DEMO_FRAMES / 2) {
            failures += hsart_tracker_frame(&resumed, &image, &r) != HSART_OK;
            failures += memcmp(&r, &d, sizeof d) != 0; /* decides as if it had never stopped */
        }
        for (i = 0; i < DIM; i++) {
            mix(tracker.descriptor[i]);
        }
        mix((uint32_t)d.cell);
        mix(d.is_new);
        mix(d.match_q);
        mix(d.candidate.candidate);
        mix(d.candidate.candidate_frame);
        mix(d.sequence.best_frame);
        mix((uint32_t)d.sequence.best_score);
        mix(d.sequence.loop);
        candidates += d.candidate.candidate;
        loops += d.sequence.loop;
        if (d.sequence.loop) {
            printf("frame %u: loop with frame %u, score %d/256 deviations\n", (unsigned)t,
                   (unsigned)d.sequence.matched_frame, (int)d.sequence.best_score);
        }
        /* The frames this loop takes back: those that were no loop are loops now. */
        failures += hsart_tracker_backfill(&tracker, back, back_matched, HSART_SEQ_MAX_LENGTH, &count) != HSART_OK;
        for (k = 0; k < count; k++) {
            mix(back[k]);
            mix(back_matched[k]);
            if (!was_loop[back[k] % HSART_SEQ_MAX_LENGTH]) {
                was_loop[back[k] % HSART_SEQ_MAX_LENGTH] = 1;
                taken++;
                printf("frame %u: taken back, loop with frame %u\n", (unsigned)back[k], (unsigned)back_matched[k]);
            }
        }
        was_loop[t % HSART_SEQ_MAX_LENGTH] = d.sequence.loop;
    }

    /* Keep the whole tracker in flash: the journal, saved a step at a time (one
     * flash call each, so a control loop can interleave them); it loads back. */
    memset(flash, 0xFF, sizeof flash);
    status = hsart_journal_begin_tracker(&saver, &fl, &tracker);
    while (status == HSART_OK || status == HSART_IN_PROGRESS) {
        steps++;
        if ((status = hsart_journal_step(&saver, &snapshot)) == HSART_OK) {
            break;
        }
    }
    failures += status != HSART_OK;
    failures += hsart_tracker_init(&resumed, &cfg, arena_resumed, sizeof arena_resumed / sizeof arena_resumed[0]) !=
                HSART_OK;
    failures += hsart_journal_load_tracker(&fl, &resumed, &snapshot) != HSART_OK;
    failures += hsart_snapshot_save(&tracker, blob, sizeof blob, &n) != HSART_OK;
    crc = hsart_crc32(0, blob, n);
    failures += hsart_snapshot_save(&resumed, blob, sizeof blob, &n) != HSART_OK;
    failures += hsart_crc32(0, blob, n) != crc; /* the same tracker, byte for byte */
    mix(snapshot);
    mix(steps);
    mix(hsart_crc32(0, flash, sizeof flash));

    printf("frames %u cells %u candidates %u loops %u taken back %u failures %d\n", (unsigned)DEMO_FRAMES,
           (unsigned)tracker.memory.count, (unsigned)candidates, (unsigned)loops, (unsigned)taken, failures);
    printf("digest %08x\n", (unsigned)digest);
    return failures == 0 ? 0 : 1;
}
