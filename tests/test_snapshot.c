/* snapshot.c: resuming at every frame gives the uninterrupted decisions; damaged, foreign and version-1 data. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/persist.h"
#include "hsart/snapshot.h"

enum { DIM = 32, CAPACITY = 40, LENGTH = 6, HISTORY = 50, PLACES = 30, FRAMES = 110 };

static uint32_t arena_a[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint32_t arena_b[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint16_t stream[FRAMES][DIM];
static hsart_tracker_decision_t straight[FRAMES], scratch[FRAMES];
static uint8_t blob[64 * 1024], copy[64 * 1024];
static const char *v1_path;

static uint32_t rnd(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static hsart_tracker_config_t config(void)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM; /* descriptors only */
    c.memory.capacity = CAPACITY;
    c.memory.vigilance = 58982; /* 0.9 */
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 6;
    c.sequence.min_score = 384; /* 1.5 */
    c.sequence.exclusion_frames = c.candidate.exclusion_frames = 5;
    c.candidate.consistency = 2;
    c.history = HISTORY; /* shorter than the route: the ring wraps */
    c.min_trajectory_match = 65000; /* strict enough that frames fail it, */
    c.min_follow_score = 128;       /* and following passes some of them (0.5) */
    c.min_follow_match = 0;
    return c;
}

/* Three passes over 30 places (the third with other noise), then new places until the memory is full;
 * the camera stands still for a few frames in each revisit (frames the tracker holds). */
static void make_stream(void)
{
    static uint16_t places[FRAMES][DIM];
    uint32_t t, j, s = 7;
    for (t = 0; t < FRAMES; t++) {
        for (j = 0; j < DIM; j++) {
            places[t][j] = (uint16_t)(rnd(&s) & 0xFFFFu);
        }
    }
    for (t = 0; t < FRAMES; t++) {
        const uint32_t p = t < 3 * PLACES ? t % PLACES : t;
        for (j = 0; j < DIM; j++) {
            int32_t v = (int32_t)places[p][j] + (int32_t)(rnd(&s) % 801u) - 400;
            stream[t][j] = (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v);
        }
    }
    for (t = 40; t < 44; t++) {
        memcpy(stream[t], stream[39], sizeof stream[t]);
    }
    for (t = 75; t < 78; t++) {
        memcpy(stream[t], stream[74], sizeof stream[t]);
    }
}

static void run(hsart_tracker_t *t, uint32_t from, uint32_t to, hsart_tracker_decision_t *out)
{
    uint32_t f;
    for (f = from; f < to; f++) {
        assert_int_equal(hsart_tracker_descriptor(t, stream[f], DIM, &out[f]), HSART_OK);
    }
}

static int setup(void **state)
{
    hsart_tracker_config_t c = config();
    hsart_tracker_t t;
    uint32_t f, loops = 0, full = 0, followed = 0, tested = 0, held = 0, held_loops = 0;
    (void)state;
    make_stream();
    assert_int_equal(hsart_tracker_init(&t, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&t, 0, FRAMES, straight);
    for (f = 0; f < FRAMES; f++) {
        loops += straight[f].sequence.loop + straight[f].candidate.loop;
        full += !straight[f].learned;
        followed += straight[f].followed;
        tested += straight[f].sequence.loop && !straight[f].followed;
        held += straight[f].held;
        held_loops += straight[f].held && straight[f].sequence.loop;
    }
    assert_int_equal(held, 7); /* the two stops, held */
    assert_true(held_loops > 0);
    assert_true(loops > 10); /* the proof means something: loops of both layers, */
    assert_true(full > 0);   /* a memory that fills up, */
    assert_true(followed > 0 && tested > 0); /* and loops followed from loops that passed the tests */
    return 0;
}

/* For every split point k: run 0..k-1, save, load into a fresh tracker whose arena holds garbage, run the rest. */
static void every_split_point_resumes_exactly(void **state)
{
    static hsart_tracker_decision_t got[FRAMES];
    hsart_tracker_config_t c = config();
    uint32_t k, f;
    (void)state;
    for (k = 0; k <= FRAMES; k++) {
        hsart_tracker_t a, b;
        size_t n = 0, size = 0;
        assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
        run(&a, 0, k, got);
        assert_int_equal(hsart_snapshot_size(&a, &size), HSART_OK);
        assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
        assert_int_equal(n, size);
        assert_true(n <= HSART_SNAPSHOT_MAX_SIZE(DIM, CAPACITY, LENGTH, HISTORY));
        memset(arena_b, (int)(0x5Au + k), sizeof arena_b);
        assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
        assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_OK);
        assert_int_equal(b.frame, k);
        run(&b, k, FRAMES, got);
        for (f = k; f < FRAMES; f++) {
            assert_memory_equal(&got[f], &straight[f], sizeof got[f]);
        }
    }
}

/*
 * With no exclusion and a slope of 1/256 a sequence reads frames newer than the query frames it is matched
 * against, so cells that a query frame's row did not score: loaded over a tracker that has scored more
 * cells in every row, they count 0 as in the uninterrupted run (snapshot.c clears them).
 */
static void cells_a_row_did_not_score_resume_as_zero(void **state)
{
    static hsart_tracker_decision_t want[FRAMES], got[FRAMES];
    hsart_tracker_config_t c = config();
    hsart_tracker_t a, b;
    size_t n = 0;
    uint32_t k, f, loops = 0;
    (void)state;
    c.sequence.exclusion_frames = 0;
    c.sequence.slope_count = 1;
    c.sequence.slopes[0] = 1;
    c.min_trajectory_match = 0; /* its trajectories stay on one reference frame: the loops are the matcher's */
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, FRAMES, want);
    for (f = 0; f < FRAMES; f++) {
        loops += want[f].sequence.loop;
    }
    assert_true(loops > 0);
    for (k = 1; k < FRAMES; k += 6) {
        assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
        run(&a, 0, k, got);
        assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
        assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
        run(&b, 0, FRAMES, scratch); /* every row scored every cell */
        assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_OK);
        run(&b, k, FRAMES, got);
        for (f = k; f < FRAMES; f++) {
            assert_memory_equal(&got[f], &want[f], sizeof got[f]);
        }
    }
}

/* Every single damaged byte is refused, and the destination keeps what it had. */
static void damaged_bytes_change_nothing(void **state)
{
    hsart_tracker_config_t c = config();
    hsart_tracker_t a, b;
    size_t n = 0, before = 0, i, again = 0;
    (void)state;
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, 70, scratch);
    assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
    assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
    run(&b, 0, 20, scratch);
    assert_int_equal(hsart_snapshot_save(&b, copy, sizeof copy, &before), HSART_OK);
    for (i = 0; i < n; i++) {
        static uint8_t bad[64 * 1024], check[64 * 1024];
        memcpy(bad, blob, n);
        bad[i] ^= 0x10;
        assert_int_not_equal(hsart_snapshot_load(&b, bad, n), HSART_OK);
        assert_int_equal(hsart_snapshot_save(&b, check, sizeof check, &again), HSART_OK);
        assert_int_equal(again, before);
        assert_memory_equal(check, copy, before);
    }
    assert_int_equal(hsart_snapshot_load(&b, blob, n - 1), HSART_ERR_TRUNCATED);
    assert_int_equal(hsart_snapshot_load(&b, blob, n + 1), HSART_ERR_CORRUPT);
    assert_int_equal(hsart_snapshot_load(&b, blob, 3), HSART_ERR_TRUNCATED);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_OK);
    assert_int_equal(b.frame, 70);
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/* copy: the snapshot blob of n bytes with the u32 at offset `at` set to value, and its CRC made right again. */
static void resealed(size_t n, size_t at, uint32_t value)
{
    memcpy(copy, blob, n);
    put32(copy + at, value);
    put32(copy + n - 4u, hsart_crc32(0, copy, n - 4u));
}

/* A field out of its range, with the CRC made right again: HSART_ERR_CORRUPT. */
static void fields_out_of_range(void **state)
{
    hsart_tracker_config_t c = config();
    hsart_tracker_t a, b;
    size_t n = 0, memory, section, i;
    (void)state;
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, 60, scratch);
    assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
    assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
    memory = (size_t)blob[8] | (size_t)blob[9] << 8 | (size_t)blob[10] << 16;
    section = HSART_SNAPSHOT_HEADER_LENGTH + memory;
    {
        /* after kept: chain_length 33, chain_head 32, cell 0's run_first a frame not yet seen */
        static const size_t offsets[] = {8, 12, 400 + 0};
        static const uint32_t values[] = {33, 32, 0x00FFFFFEu};
        for (i = 0; i < 3; i++) {
            resealed(n, section + offsets[i], values[i]);
            assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_ERR_CORRUPT);
        }
    }
    {
        /* The header's follow (offset 28): a matched frame + 1 at or after the snapshot's next kept frame
         * (56: 60 frames, 4 of them held). */
        const uint32_t follows[] = {56, 57, 0xFFFFFFFFu};
        assert_int_equal(a.kept, 56);
        for (i = 0; i < 3; i++) {
            resealed(n, 28, follows[i]);
            assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_ERR_CORRUPT);
        }
        /* 55 (a matched frame 54, before the previous kept frame, 55) loads, and a reset forgets it. */
        resealed(n, 28, 55);
        assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_OK);
        assert_int_equal(b.follow, 55);
        assert_int_equal(hsart_tracker_reset(&b), HSART_OK);
        assert_int_equal(b.follow, 0);
    }
    {
        /* The hold's part, from the section's end: hold_frames, hold_mean, held_frames, the reference (DIM u16), the
         * camera frames of the history's kept frames (increasing, each at least its kept frame and before
         * the snapshot's frame), the last kept frame's decision (21 u32), then the CRC. */
        const size_t decision = n - 4u - 84u, camera = decision - 4u * HISTORY, frames = camera - 2u * DIM - 12u;
        const struct { size_t at; uint32_t value; } bad[] = {
            {frames, 66u},                     /* more than the window + 1 */
            {frames + 4u, (1u << 30) + 1u},    /* a mean above 2^30 */
            {frames + 8u, 5u},                 /* more frames held than the 4 since the last kept one */
            {camera, 0xFFFFFFF0u},             /* not before the snapshot's frame */
            {camera + 4u, 0u},                 /* not increasing, and below its kept frame */
            {decision, 40u},                   /* a cell not in the memory */
            {decision + 4u * 14u, 2u},         /* sequence.loop not 0 or 1 */
            {decision + 4u * 20u, 1u},         /* held */
        };
        assert_true(a.hold_frames > 0 && a.kept > HISTORY);
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            resealed(n, bad[i].at, bad[i].value);
            assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_ERR_CORRUPT);
        }
    }
    assert_int_equal(b.frame, 0);
}

/* A version-2 snapshot (no hold: every frame kept) resumes exactly, and its tracker holds frames from then
 * on once it has seen enough of them. Made from a version-3 one of a tracker that holds none: the section
 * without its first field (kept) and its hold part. */
static void version_2_resumes(void **state)
{
    static hsart_tracker_decision_t later[FRAMES];
    hsart_tracker_config_t c = config();
    hsart_tracker_t a, b;
    const uint32_t k = 60;
    size_t n = 0, memory, section, tail, f;
    (void)state;
    c.hold = 0;
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, k, scratch);
    assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
    memory = (size_t)blob[8] | (size_t)blob[9] << 8 | (size_t)blob[10] << 16;
    section = (size_t)blob[12] | (size_t)blob[13] << 8 | (size_t)blob[14] << 16;
    tail = 16u + 2u * DIM + 4u * HISTORY + 84u - 4u; /* the hold's part but kept */
    memcpy(copy, blob, 32u + memory);
    memcpy(copy + 32u + memory, blob + 32u + memory + 4u, section - 4u - tail);
    copy[4] = 2;
    put32(copy + 12, (uint32_t)(section - 4u - tail));
    n = 32u + memory + section - 4u - tail + 4u;
    put32(copy + n - 4u, hsart_crc32(0, copy, n - 4u));
    c.hold = HSART_TRACKER_HOLD;
    assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_OK);
    assert_int_equal(b.frame, k);
    assert_int_equal(b.kept, k);
    assert_int_equal(b.hold_frames, 0);
    run(&a, k, FRAMES, scratch);
    run(&b, k, FRAMES, later);
    for (f = k; f < FRAMES; f++) {
        assert_int_equal(later[f].held, 0); /* the stop at 75 comes too soon after the load */
        if (f == k && scratch[k - 1u].sequence.loop) {
            /* A version-2 snapshot keeps no last decision: the first frame after it starts a path, and takes
             * back frames (of the run before the save), where the uninterrupted tracker's loop goes on. */
            assert_int_equal(scratch[f].backfilled, 0);
            later[f].backfilled = 0;
        }
        assert_memory_equal(&later[f], &scratch[f], sizeof later[f]);
    }
}

/* Destinations that do not fit, each refused with its own status. */
static void foreign_destinations(void **state)
{
    hsart_tracker_config_t c = config(), other;
    hsart_tracker_t a, b;
    size_t n = 0;
    (void)state;
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, 40, scratch);
    assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
    {
        /* What a caller needs to size a tracker for it, without one. */
        hsart_art_config_t mc;
        uint32_t count = 0, length = 0, history = 0;
        assert_int_equal(hsart_snapshot_peek(blob, n, &mc, &count, &length, &history), HSART_OK);
        assert_int_equal(mc.dim, DIM);
        assert_int_equal(mc.capacity, CAPACITY);
        assert_int_equal(count, a.memory.count);
        assert_int_equal(length, LENGTH);
        assert_int_equal(history, HISTORY);
        memcpy(copy, blob, n);
        copy[n / 2] ^= 1;
        assert_int_equal(hsart_snapshot_peek(copy, n, &mc, &count, &length, &history), HSART_ERR_CRC_MISMATCH);
        assert_int_equal(hsart_snapshot_peek(blob, n - 1, &mc, &count, &length, &history), HSART_ERR_TRUNCATED);
        assert_int_equal(hsart_snapshot_peek(NULL, n, &mc, &count, &length, &history), HSART_ERR_NULL_POINTER);
    }
    other = c;
    other.memory.dim = DIM - 1;
    assert_int_equal(hsart_tracker_init(&b, &other, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_DIMENSION);
    other = c;
    other.memory.capacity = 5;
    assert_int_equal(hsart_tracker_init(&b, &other, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_CAPACITY);
    other = c;
    other.history = HISTORY - 1;
    assert_int_equal(hsart_tracker_init(&b, &other, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_CAPACITY);
    other = c;
    other.sequence.length = LENGTH - 1;
    assert_int_equal(hsart_tracker_init(&b, &other, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_LOOP_CONFIG);
    other = c;
    other.sequence.min_score = 10000; /* thresholds are the destination's own: fine */
    assert_int_equal(hsart_tracker_init(&b, &other, arena_b, sizeof arena_b / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_OK);
    blob[4] = 4;
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_UNSUPPORTED_VERSION);
    blob[0] = 'X';
    assert_int_equal(hsart_snapshot_load(&b, blob, n), HSART_ERR_BAD_MAGIC);
    assert_int_equal(hsart_snapshot_load(NULL, blob, n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_snapshot_load(&b, NULL, n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_snapshot_save(&b, blob, 10, &n), HSART_ERR_BUFFER_TOO_SMALL);
    memset(&b, 0, sizeof b);
    assert_int_equal(hsart_snapshot_load(&b, copy, n), HSART_ERR_NOT_INITIALIZED);
}

/* The committed version-1 blob loads as a memory: frames and sequences start again. */
static void version_1_loads_the_memory(void **state)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    hsart_art_config_t mc;
    hsart_tracker_t t;
    hsart_tracker_decision_t d;
    static uint32_t arena[HSART_TRACKER_ARENA_WORDS(16, 40, HSART_SEQ_DEFAULT_LENGTH, 64)];
    size_t n;
    uint32_t count = 0;
    FILE *f = fopen(v1_path, "rb");
    (void)state;
    assert_non_null(f);
    n = fread(blob, 1, sizeof blob, f);
    fclose(f);
    assert_int_equal(hsart_persist_peek(blob, n, &mc, &count), HSART_OK);
    {
        hsart_art_config_t peeked;
        uint32_t peeked_count = 0, length = 1, history = 1;
        assert_int_equal(hsart_snapshot_peek(blob, n, &peeked, &peeked_count, &length, &history), HSART_OK);
        assert_int_equal(peeked.dim, mc.dim);
        assert_int_equal(peeked_count, count);
        assert_int_equal(length, 0); /* a memory: no sequences saved */
        assert_int_equal(history, 0);
    }
    c.memory = mc; /* its dim and capacity */
    assert_true(mc.dim == 16 && mc.capacity == 40);
    c.history = 64;
    assert_int_equal(hsart_tracker_init(&t, &c, arena, sizeof arena / 4), HSART_OK);
    assert_int_equal(hsart_snapshot_load(&t, blob, n), HSART_OK);
    assert_int_equal(t.memory.count, count);
    assert_int_equal(t.frame, 0);
    {
        size_t m = 0;
        assert_int_equal(hsart_persist_save(&t.memory, copy, sizeof copy, &m), HSART_OK);
        assert_int_equal(m, n);
        assert_memory_equal(copy, blob, n); /* the memory, byte for byte */
    }
    assert_int_equal(hsart_tracker_descriptor(&t, hsart_art_cell_weights(&t.memory, 0), mc.dim, &d), HSART_OK);
    assert_int_equal(d.frame, 0);
    assert_int_equal(d.sequence.frame, 0);
}

/* A sink that checks the stream contract (in order, chunks of at most HSART_STREAM_CHUNK) into a buffer. */
typedef struct recorder {
    uint8_t *bytes;
    size_t next;
    size_t fail_at; /* the call that fails, counted from 1; 0: none */
    size_t calls;
    int flip_second_pass; /* a source whose bytes change after the first pass */
    size_t reads_past_end;
} recorder_t;

static hsart_status_t record_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    recorder_t *r = (recorder_t *)context;
    assert_int_equal(at, r->next);
    assert_true(n >= 1 && n <= HSART_STREAM_CHUNK);
    if (++r->calls == r->fail_at) {
        return HSART_ERR_FLASH;
    }
    memcpy(r->bytes + at, bytes, n);
    r->next += n;
    return HSART_OK;
}

static hsart_status_t replay_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    recorder_t *r = (recorder_t *)context;
    assert_true(n >= 1 && n <= HSART_STREAM_READ_MAX && at + n <= r->next);
    if (++r->calls == r->fail_at) {
        return HSART_ERR_TRUNCATED;
    }
    memcpy(bytes, r->bytes + at, n);
    if (r->flip_second_pass && r->calls > r->reads_past_end) {
        bytes[0] ^= 0x01;
    }
    return HSART_OK;
}

/* hsart_snapshot_write streams what hsart_snapshot_save writes; hsart_snapshot_read loads it back. */
static void streams_to_a_sink_and_from_a_source(void **state)
{
    hsart_tracker_config_t c = config();
    hsart_tracker_t a, b;
    recorder_t r;
    size_t n = 0, m = 0, first_pass;
    (void)state;
    assert_int_equal(hsart_tracker_init(&a, &c, arena_a, sizeof arena_a / 4), HSART_OK);
    run(&a, 0, 80, scratch);
    assert_int_equal(hsart_snapshot_save(&a, blob, sizeof blob, &n), HSART_OK);
    memset(&r, 0, sizeof r);
    r.bytes = copy;
    assert_int_equal(hsart_snapshot_write(&a, record_sink, &r), HSART_OK);
    assert_int_equal(r.next, n);
    assert_memory_equal(copy, blob, n);
    /* A sink that fails stops the stream with its status. */
    r.next = 0;
    r.calls = 0;
    r.fail_at = 7;
    assert_int_equal(hsart_snapshot_write(&a, record_sink, &r), HSART_ERR_FLASH);
    assert_int_equal(r.next, 6 * HSART_STREAM_CHUNK);
    assert_int_equal(hsart_snapshot_write(&a, NULL, &r), HSART_ERR_NULL_POINTER);
    /* Loading from a source: the same tracker, byte for byte. */
    memcpy(copy, blob, n);
    memset(&r, 0, sizeof r);
    r.bytes = copy;
    r.next = n;
    assert_int_equal(hsart_tracker_init(&b, &c, arena_b, sizeof arena_b / 4), HSART_OK);
    run(&b, 0, 10, scratch);
    assert_int_equal(hsart_snapshot_read(&b, replay_source, &r, n), HSART_OK);
    assert_int_equal(hsart_snapshot_save(&b, copy + n, sizeof copy - n, &m), HSART_OK);
    assert_int_equal(m, n);
    assert_memory_equal(copy + n, blob, n);
    /* The check's reads: a destination of another history fails after all of them. */
    {
        hsart_tracker_config_t other = c;
        hsart_tracker_t d;
        other.history = HISTORY - 1;
        assert_int_equal(hsart_tracker_init(&d, &other, arena_a, sizeof arena_a / 4), HSART_OK);
        r.calls = 0;
        assert_int_equal(hsart_snapshot_read(&d, replay_source, &r, n), HSART_ERR_CAPACITY);
        first_pass = r.calls;
    }
    /* A source whose bytes change after the check: reset, never half-loaded. */
    r.calls = 0;
    r.flip_second_pass = 1;
    r.reads_past_end = first_pass + 2;
    assert_int_not_equal(hsart_snapshot_read(&b, replay_source, &r, n), HSART_OK);
    assert_int_equal(b.frame, 0);
    assert_int_equal(b.memory.count, 0);
    /* A source that fails during the check changes nothing. */
    assert_int_equal(hsart_snapshot_read(&b, replay_source, &r, 0), HSART_ERR_TRUNCATED);
    run(&b, 0, 10, scratch);
    r.calls = 0;
    r.flip_second_pass = 0;
    r.fail_at = 3;
    assert_int_equal(hsart_snapshot_read(&b, replay_source, &r, n), HSART_ERR_TRUNCATED);
    assert_int_equal(b.frame, 10);
    assert_int_equal(hsart_snapshot_read(&b, NULL, &r, n), HSART_ERR_NULL_POINTER);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_split_point_resumes_exactly),
        cmocka_unit_test(cells_a_row_did_not_score_resume_as_zero),
        cmocka_unit_test(damaged_bytes_change_nothing),
        cmocka_unit_test(fields_out_of_range),
        cmocka_unit_test(foreign_destinations),
        cmocka_unit_test(version_1_loads_the_memory),
        cmocka_unit_test(version_2_resumes),
        cmocka_unit_test(streams_to_a_sink_and_from_a_source),
    };
    if (argc < 2) {
        fprintf(stderr, "usage: %s tests/data/memory_v1.bin\n", argv[0]);
        return 2;
    }
    v1_path = argv[1];
    return cmocka_run_group_tests(tests, setup, NULL);
}
