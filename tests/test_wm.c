/*
 * wm.c: a working memory with room for every cell is the plain tracker, from descriptors and from images;
 * a small one keeps its bookkeeping consistent frame by frame, moves whole cells through the store, and still finds a
 * revisit of cells that had left; bad inputs and failing stores.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../src/seq_internal.h" /* private: the history ring's entries */
#include "hsart/persist.h" /* hsart_crc32, to forge a record whose CRC holds */
#include "hsart/wm.h"
#include "trajectory_ref.h"
#include "weight_formats.h"

enum { DIM = 16, LENGTH = 4, HISTORY = 600, PLACES = 120, FRAMES = 480, MAX_IDS = 512, SLOTS = 40 };
enum { RECORD_MAX = 40 + 4 * DIM + 4 };

/* The store: records by id, with injected failures. */
typedef struct store {
    uint8_t bytes[MAX_IDS][RECORD_MAX];
    uint8_t held[MAX_IDS];
    uint32_t reads[MAX_IDS]; /* reads of each id */
    int fail_write, fail_read, corrupt_read, other_read, bad_mean;
} store_t;

static store_t store;

static int store_write(void *context, uint32_t id, const uint8_t *record, size_t length)
{
    store_t *s = context;
    if (s->fail_write || id >= MAX_IDS || length > RECORD_MAX) {
        return -1;
    }
    memcpy(s->bytes[id], record, length);
    s->held[id] = 1;
    return 0;
}

static int store_read(void *context, uint32_t id, uint8_t *record, size_t length)
{
    store_t *s = context;
    if (s->other_read) { /* another cell's record, intact */
        for (id = 0; id < MAX_IDS && !(s->held[id] && id != (uint32_t)s->other_read - 1u); id++) {
        }
    }
    if (s->fail_read || id >= MAX_IDS || !s->held[id] || length > RECORD_MAX) {
        return -1;
    }
    memcpy(record, s->bytes[id], length);
    s->reads[id]++;
    if (s->corrupt_read) {
        record[length / 2] ^= 1u;
    }
    if (s->bad_mean) { /* a mean of more frames than the window, under a CRC that holds */
        uint32_t c;
        record[36] = record[37] = 0xFF;
        c = hsart_crc32(0, record, length - 4u);
        record[length - 4u] = (uint8_t)c;
        record[length - 3u] = (uint8_t)(c >> 8);
        record[length - 2u] = (uint8_t)(c >> 16);
        record[length - 1u] = (uint8_t)(c >> 24);
    }
    return 0;
}

static hsart_cell_store_t store_of(store_t *s)
{
    hsart_cell_store_t c;
    memset(s, 0, sizeof *s);
    c.context = s;
    c.write = store_write;
    c.read = store_read;
    c.capacity = MAX_IDS;
    return c;
}

static uint32_t rnd(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* A route past PLACES places (3 frames each, with noise), then back past the first 40 again: frames
 * 0..359 are new ground, 360..479 revisit frames 0..119. */
static uint16_t route[FRAMES][DIM];
/* The same route with the revisit's frames changed by up to +/-REVISIT_NOISE: too far from the first
 * pass's cells to resonate with them (the revisit commits cells of its own), near enough to be matched. */
enum { REVISIT_NOISE = 6000 };
static uint16_t changed_route[FRAMES][DIM];

static uint16_t noisy(uint16_t x, uint32_t noise, uint32_t *seed)
{
    const int32_t v = (int32_t)x + (int32_t)(rnd(seed) % (2u * noise + 1u)) - (int32_t)noise;
    return (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v);
}

static int setup(void **state)
{
    static uint16_t places[PLACES][DIM];
    uint32_t seed = 5, p, f, j;
    (void)state;
    for (p = 0; p < PLACES; p++) {
        for (j = 0; j < DIM; j++) {
            places[p][j] = (uint16_t)(rnd(&seed) & 0xFFFFu);
        }
    }
    for (f = 0; f < FRAMES; f++) {
        p = f < 360u ? f / 3u : (f - 360u) / 3u;
        for (j = 0; j < DIM; j++) {
            route[f][j] = noisy(places[p % PLACES][j], 400, &seed);
            changed_route[f][j] = f < 360u ? route[f][j] : noisy(places[p % PLACES][j], REVISIT_NOISE, &seed);
        }
    }
    return 0;
}

static hsart_tracker_config_t config(uint32_t capacity, uint16_t weight_bits)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM;
    c.memory.capacity = capacity;
    c.memory.vigilance = 60000;
    c.memory.weight_bits = weight_bits;
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 4;
    c.sequence.exclusion_frames = c.candidate.exclusion_frames = 4;
    c.history = HISTORY;
    c.hold = 0; /* the policy's tests present every frame; holding_frames holds them */
    return c;
}

static uint32_t arena[1u << 16];
static uint32_t plain_arena[1u << 16];

static void wm_start(hsart_wm_t *wm, const hsart_tracker_config_t *tracker)
{
    const hsart_tracker_config_t c = *tracker;
    const uint32_t slots = c.memory.capacity;
    const uint16_t weight_bits = c.memory.weight_bits;
    hsart_wm_config_t w = hsart_wm_config_default();
    const hsart_cell_store_t s = store_of(&store);
    size_t words = 0;
    w.retrieve = 8; /* for SLOTS slots: the default 16 suits hundreds */
    assert_int_equal(hsart_wm_arena_words(&c, &words), HSART_OK);
    assert_true(words <= sizeof arena / 4);
    /* The macros bound it, and their own part (beyond the tracker's macro) bounds the working memory's part
     * (beyond the tracker's arena): the slack of the tracker's bound does not cover for them. */
    {
        const size_t macro = weight_bits == 8 ? HSART_WM_ARENA8_WORDS(DIM, slots, LENGTH, HISTORY)
                                              : HSART_WM_ARENA_WORDS(DIM, slots, LENGTH, HISTORY);
        const size_t tracker_macro = weight_bits == 8 ? HSART_TRACKER_ARENA8_WORDS(DIM, slots, LENGTH, HISTORY)
                                                      : HSART_TRACKER_ARENA_WORDS(DIM, slots, LENGTH, HISTORY);
        size_t tracker_words = 0;
        assert_int_equal(hsart_tracker_arena_words(&c, &tracker_words), HSART_OK);
        assert_true(words <= macro);
        assert_true(words - tracker_words <= macro - tracker_macro);
    }
    assert_int_equal(hsart_wm_init(wm, &c, &w, &s, arena, words), HSART_OK);
}

static void wm_init(hsart_wm_t *wm, uint32_t slots, uint16_t weight_bits)
{
    const hsart_tracker_config_t c = config(slots, weight_bits);
    wm_start(wm, &c);
}

/* The slot of cell id, or the count of cells in the slots when it is in the store. */
static uint32_t slot_of(const hsart_wm_t *wm, uint32_t id)
{
    uint32_t s;
    for (s = 0; s < wm->tracker.memory.count && wm->ids[s] != id; s++) {
    }
    return s;
}

/* 1 when cell id is in one of the working memory's slots. */
static int resident(const hsart_wm_t *wm, uint32_t id)
{
    return slot_of(wm, id) < wm->tracker.memory.count;
}

/* Every frame of the history points at the slot of its cell, or at the mark of a cell in the store. */
static void assert_consistent(const hsart_wm_t *wm)
{
    const hsart_seq_t *seq = &wm->tracker.sequence;
    const uint32_t count = wm->tracker.memory.count, slots = wm->tracker.memory.config.capacity;
    uint32_t h, a;
    assert_true(count < slots); /* a slot free for the next frame */
    for (h = 0; h < seq->history_frames; h++) {
        const uint32_t id = wm->frame_ids[h], e = hsart_seq_history_get(seq, h);
        if (id == HSART_WM_NO_ID) {
            continue;
        }
        if (e < count) {
            assert_int_equal(wm->ids[e], id);
        } else {
            assert_int_equal(e, slots);
            assert_false(resident(wm, id));
        }
    }
    for (a = 0; a < wm->next_id; a += wm->anchor_step) { /* every anchor is in a slot */
        assert_true(resident(wm, a));
    }
}

/* A working memory and a plain tracker of configuration c over the route decide alike, frame by frame;
 * the loops and the held frames they report. */
static void decides_as_the_tracker(hsart_wm_t *wm, hsart_tracker_t *plain, const hsart_tracker_config_t *c,
                                   uint32_t *loops, uint32_t *held)
{
    uint32_t f;
    wm_start(wm, c);
    assert_int_equal(hsart_tracker_init(plain, c, plain_arena, sizeof plain_arena / 4), HSART_OK);
    *loops = *held = 0;
    for (f = 0; f < FRAMES; f++) {
        hsart_tracker_decision_t a, b;
        assert_int_equal(hsart_wm_descriptor(wm, route[f], DIM, &a), HSART_OK);
        assert_int_equal(hsart_tracker_descriptor(plain, route[f], DIM, &b), HSART_OK);
        assert_memory_equal(&a, &b, sizeof a);
        *loops += a.sequence.loop;
        *held += a.held;
    }
}

/* With a slot for every cell the route commits (and the free one), nothing moves: the plain tracker. */
static void room_for_every_cell_is_the_tracker(void **state)
{
    hsart_wm_t wm;
    hsart_tracker_t plain;
    const hsart_tracker_config_t c = config(MAX_IDS, 16);
    uint32_t loops, held;
    (void)state;
    decides_as_the_tracker(&wm, &plain, &c, &loops, &held);
    assert_int_equal(loops, 119); /* the figure small_memory_finds_the_revisit compares with */
    assert_int_equal(held, 0);
    assert_int_equal(wm.reads + wm.writes, 0);
    assert_int_equal(wm.next_id, plain.memory.count);
}

/*
 * hsart_wm_frame describes an image as hsart_tracker_frame does (one description, tracker.c's), and with
 * room for every cell decides as the plain tracker; a working memory of descriptors of another length
 * refuses images with HSART_ERR_DIMENSION, as the tracker does.
 */
static void images_are_described_as_the_tracker_does(void **state)
{
    enum { W = 16, H = 16, PLACE_IMAGES = 10, IMAGES = 30 };
    static uint8_t pixels[PLACE_IMAGES][W * H * 3];
    hsart_wm_t wm;
    hsart_tracker_t plain;
    hsart_tracker_config_t c = config(SLOTS, 16);
    hsart_tracker_decision_t a, b;
    hsart_image_t image = {NULL, W, H, W * 3u, HSART_PIXEL_RGB888};
    uint32_t seed = 11, f, i, loops = 0;
    (void)state;
    for (f = 0; f < PLACE_IMAGES; f++) { /* each place its own colours: four of them, in quarters, and noise */
        uint8_t colour[4][3];
        for (i = 0; i < 12u; i++) {
            colour[i / 3u][i % 3u] = (uint8_t)rnd(&seed);
        }
        for (i = 0; i < W * H * 3u; i++) {
            const uint32_t x = i / 3u % W, y = i / 3u / W, quarter = (y >= H / 2u) * 2u + (x >= W / 2u);
            const uint32_t v = colour[quarter][i % 3u] + rnd(&seed) % 9u;
            pixels[f][i] = (uint8_t)(v > 255u ? 255u : v);
        }
    }
    c.memory.dim = 0; /* the descriptor's length (wm_start's macros are for DIM) */
    {
        const hsart_wm_config_t w = hsart_wm_config_default();
        const hsart_cell_store_t st = store_of(&store);
        size_t words = 0;
        assert_int_equal(hsart_wm_arena_words(&c, &words), HSART_OK);
        assert_true(words <= sizeof arena / 4);
        assert_int_equal(hsart_wm_init(&wm, &c, &w, &st, arena, words), HSART_OK);
    }
    assert_int_equal(hsart_tracker_init(&plain, &c, plain_arena, sizeof plain_arena / 4), HSART_OK);
    for (f = 0; f < IMAGES; f++) { /* the ten places three times over: loops on the later passes */
        image.data = pixels[f % PLACE_IMAGES];
        assert_int_equal(hsart_wm_frame(&wm, &image, &a), HSART_OK);
        assert_int_equal(hsart_tracker_frame(&plain, &image, &b), HSART_OK);
        assert_memory_equal(&a, &b, sizeof a);
        loops += a.sequence.loop;
    }
    assert_true(loops > 0);
    assert_int_equal(wm.reads + wm.writes, 0);

    c = config(SLOTS, 16); /* descriptors of DIM elements, not the image's 128 */
    wm_start(&wm, &c);
    assert_int_equal(hsart_wm_frame(&wm, &image, &a), HSART_ERR_DIMENSION);
    assert_int_equal(hsart_tracker_init(&plain, &c, plain_arena, sizeof plain_arena / 4), HSART_OK);
    assert_int_equal(hsart_tracker_frame(&plain, &image, &b), HSART_ERR_DIMENSION);
}

/*
 * SLOTS slots for a route of about 200 cells: cells leave for the store and come back. Frame by frame
 * the bookkeeping is consistent; the revisit is found (loops matched into the first pass, none
 * elsewhere), and every cell that came back holds the weights it left with.
 */
static void small_memory_finds_the_revisit(uint16_t weight_bits)
{
    hsart_wm_t wm;
    static int32_t cell_of[FRAMES];
    uint32_t f, loops = 0, wrong = 0, tested = 0, with_away = 0;
    wm_init(&wm, SLOTS, weight_bits);
    for (f = 0; f < FRAMES; f++) {
        hsart_tracker_decision_t d;
        const uint32_t moves = wm.reads + wm.writes;
        assert_int_equal(hsart_wm_descriptor(&wm, route[f], DIM, &d), HSART_OK);
        assert_consistent(&wm);
        if (d.sequence.best_frame != HSART_SEQ_NO_FRAME && wm.reads + wm.writes == moves) {
            /* The trajectory test over the slots, the cells away skipped, on a frame after which no cell
             * moved (the test ran before the moves): the history (it does not wrap here) holds each frame's
             * slot, or the capacity for a cell away. */
            const uint16_t *history = (const uint16_t *)(const void *)wm.tracker.sequence.history;
            uint32_t g, away = 0;
            for (g = 0; g <= f; g++) {
                cell_of[g] = history[g];
                /* away among the frames the trajectory can pair: the last LENGTH, and the best frame's
                 * last 2 x LENGTH (slopes up to 1.25) */
                const uint32_t b = d.sequence.best_frame;
                away += (g + LENGTH > f || (g <= b && g + 2u * LENGTH > b)) && history[g] >= wm.tracker.memory.count;
            }
            assert_int_equal(d.trajectory_match, direct_trajectory_match(&wm.tracker.memory, &wm.tracker.sequence,
                                                                         cell_of, NULL, f, d.sequence.best_frame));
            tested++;
            with_away += away > 0;
        }
        if (d.sequence.loop) {
            const uint32_t m = d.sequence.matched_frame;
            loops++;
            wrong += !(f >= 360u && m + 360u + 12u >= f && m + 360u <= f + 12u);
        }
    }
    assert_true(wm.next_id >= 3u * SLOTS); /* far more cells than slots */
    assert_true(wm.writes > 0 && wm.reads > 0);
    assert_true(wm.reads < FRAMES); /* fewer than one a frame */
    /* The plain tracker finds 119 loops on this route, all right: at least 80 % of them, none wrong. */
    assert_true(loops * 5u >= 119u * 4u);
    assert_int_equal(wrong, 0);
    assert_true(tested > 300u && with_away > 50u); /* 355 and 96: through frames whose cells are away */
}

/*
 * With the hold (the route shows each place for 3 frames, so many frames are held): with a slot for every
 * cell the working memory decides as the plain tracker does, and with a few slots it still finds the
 * revisit, no loop wrong, and files each held frame under the id of the frame it repeats.
 */
static void holding_frames(void **state)
{
    hsart_wm_t wm;
    hsart_tracker_t plain;
    hsart_tracker_config_t c = config(MAX_IDS, 16);
    uint32_t f, held, loops, wrong = 0;
    (void)state;
    c.hold = HSART_TRACKER_HOLD;
    decides_as_the_tracker(&wm, &plain, &c, &loops, &held);
    assert_true(held > FRAMES / 4 && wm.tracker.kept == FRAMES - held && loops > 100);
    c = config(SLOTS, 16);
    c.hold = HSART_TRACKER_HOLD;
    wm_start(&wm, &c);
    loops = 0;
    for (f = 0; f < FRAMES; f++) {
        hsart_tracker_decision_t d;
        int32_t before = wm.tracker.last.cell;
        assert_int_equal(hsart_wm_descriptor(&wm, route[f], DIM, &d), HSART_OK);
        assert_consistent(&wm);
        if (d.held) {
            assert_int_equal(d.cell, before); /* the id the last kept frame was filed under */
        }
        if (d.sequence.loop) {
            const uint32_t m = d.sequence.matched_frame; /* camera frames, as the plain tracker's */
            loops++;
            wrong += !(f >= 360u && m + 360u + 12u >= f && m + 360u <= f + 12u);
        }
    }
    assert_true(wm.next_id >= 2u * SLOTS && wm.reads > 0);
    assert_true(loops > 60);
    assert_int_equal(wrong, 0);
}

static void small_memory_16_bits(void **state)
{
    (void)state;
    small_memory_finds_the_revisit(16);
}

#if TEST_KEEPS_8
static void small_memory_8_bits(void **state)
{
    (void)state;
    small_memory_finds_the_revisit(8);
}
#endif

/*
 * After a loop, the cells that follow its matched frame's cell are in the slots and touched at this frame:
 * the stretch the robot is driving again comes back, whichever cell the frame itself was filed under (a
 * new cell, or another pass's). Checked on every loop whose stretch is not among the newest cells; on
 * some of them cells of that stretch were away
 * before the frame and outside the neighbours of the frame's own cell, so that only this rule brings them
 * back. On every frame, no cell that was in a slot when the frame came is read from the store during it
 * (the neighbours in a slot are touched before room is made for the others).
 */
static void a_loop_brings_its_stretch_back(void **state)
{
    hsart_wm_t wm;
    hsart_tracker_config_t c = config(SLOTS, 16);
    uint32_t f, loops = 0, only_by_the_loop = 0;
    (void)state;
    c.min_trajectory_match = 0; /* the sequence score alone: the revisit's cells are not the first pass's */
    wm_start(&wm, &c);
    for (f = 0; f < FRAMES; f++) {
        hsart_tracker_decision_t d;
        static uint8_t was_resident[MAX_IDS];
        static uint32_t reads_before[MAX_IDS];
        const uint32_t ids_before = wm.next_id, r = wm.config.retrieve;
        uint32_t id, matched, g;
        for (id = 0; id < ids_before; id++) {
            was_resident[id] = (uint8_t)resident(&wm, id);
            reads_before[id] = store.reads[id];
        }
        assert_int_equal(hsart_wm_descriptor(&wm, changed_route[f], DIM, &d), HSART_OK);
        for (id = 0; id < ids_before; id++) {
            assert_true(!was_resident[id] || store.reads[id] == reads_before[id]);
        }
        if (!d.sequence.loop) {
            continue;
        }
        matched = wm.frame_ids[d.sequence.matched_frame % HISTORY];
        assert_true(matched != HSART_WM_NO_ID);
        if (matched + r >= wm.next_id) {
            continue; /* among the newest cells: nothing to bring back */
        }
        loops++;
        g = (uint32_t)d.cell;
        for (id = matched + 1u; id <= matched + r; id++) {
            const uint32_t s = slot_of(&wm, id);
            assert_true(s < wm.tracker.memory.count);
            assert_int_equal(wm.touched[s], f);
            /* away before, and not one the frame's own cell would bring back (g + 1 .. g + r, when
             * g + r < next_id) */
            only_by_the_loop += id < ids_before && !was_resident[id] && (g + r >= wm.next_id || id <= g || id > g + r);
        }
    }
    assert_true(loops > 50u);
    assert_true(only_by_the_loop > 0u);
}

static uint32_t le32(const uint8_t *r)
{
    return r[0] | (r[1] << 8) | (r[2] << 16) | ((uint32_t)r[3] << 24);
}

/* A record written and read back restores the cell exactly: weights, metadata, runs, mean. */
static void records_round_trip(void **state)
{
    hsart_wm_t wm;
    uint32_t f, checked = 0;
    (void)state;
    wm_init(&wm, SLOTS, 16);
    for (f = 0; f < 360u; f++) {
        hsart_tracker_decision_t d;
        assert_int_equal(hsart_wm_descriptor(&wm, route[f], DIM, &d), HSART_OK);
    }
    /* Cells 0.. left long ago; the revisit brings them back: compare with their stored records. */
    for (f = 360u; f < FRAMES; f++) {
        hsart_tracker_decision_t d;
        static uint8_t was_resident[MAX_IDS];
        const uint32_t ids_before = wm.next_id;
        uint32_t s, id;
        for (id = 0; id < ids_before; id++) {
            was_resident[id] = (uint8_t)resident(&wm, id);
        }
        assert_int_equal(hsart_wm_descriptor(&wm, route[f], DIM, &d), HSART_OK);
        for (s = 0; s < wm.tracker.memory.count; s++) {
            id = wm.ids[s];
            if (id < ids_before && !was_resident[id] && wm.dirty[s] == 0 && store.held[id]) { /* read back now */
                const hsart_loop_cell_t *runs = &wm.tracker.candidate.cells[s];
                const uint8_t *r = store.bytes[id];
                const uint16_t *w = hsart_art_cell_weights(&wm.tracker.memory, s);
                uint32_t i;
                for (i = 0; i < 2u * DIM; i++) {
                    assert_int_equal(w[i], r[40 + 2 * i] | (r[41 + 2 * i] << 8));
                }
                assert_int_equal(wm.tracker.memory.cells[s].activations, le32(r + 4));
                assert_int_equal(wm.tracker.memory.cells[s].first_frame, le32(r + 8));
                assert_int_equal(wm.tracker.memory.cells[s].last_frame, le32(r + 12));
                assert_int_equal(runs->run_first, le32(r + 16));
                assert_int_equal(runs->run_last, le32(r + 20));
                assert_int_equal(runs->old_first, le32(r + 24));
                assert_int_equal(runs->old_last, le32(r + 28));
                /* Its mean match comes back with it (the centring of docs/contract.md 7.3). */
                assert_int_equal((uint32_t)wm.tracker.sequence.cell_means[s].mean, le32(r + 32));
                assert_int_equal(wm.tracker.sequence.cell_means[s].frames, le32(r + 36));
                checked++;
            }
        }
    }
    assert_true(checked > 5);
}

/* Frames from *f on, until one fails (or `to`): that frame's status; *f is the frame after it. */
static hsart_status_t run_until_failure(hsart_wm_t *wm, uint32_t *f, uint32_t to)
{
    hsart_tracker_decision_t d;
    hsart_status_t status = HSART_OK;
    for (; *f < to && status == HSART_OK; (*f)++) {
        status = hsart_wm_descriptor(wm, route[*f], DIM, &d);
    }
    return status;
}

static void bad_inputs_and_failing_stores(void **state)
{
    hsart_wm_t wm;
    hsart_tracker_config_t c = config(SLOTS, 16);
    hsart_wm_config_t w = hsart_wm_config_default();
    hsart_cell_store_t s = store_of(&store);
    hsart_tracker_decision_t d;
    size_t words = 0, bytes = 0;
    uint32_t f;
    (void)state;
    assert_int_equal(w.retrieve, 16);
    assert_int_equal(w.anchors, 0);
    w.retrieve = 8;
    assert_int_equal(hsart_wm_arena_words(&c, &words), HSART_OK);
    assert_int_equal(hsart_wm_record_bytes(&c, &bytes), HSART_OK);
    assert_int_equal(bytes, 40 + 4 * DIM + 4);
    c.memory.weight_bits = 8;
#if !TEST_KEEPS_8
    assert_int_equal(hsart_wm_record_bytes(&c, &bytes), HSART_ERR_WEIGHT_BITS); /* left out of this build */
#else
    assert_int_equal(hsart_wm_record_bytes(&c, &bytes), HSART_OK);
    assert_int_equal(bytes, 40 + 2 * DIM + 4);
#endif
    c.memory.weight_bits = 16;
    assert_int_equal(hsart_wm_record_bytes(NULL, &bytes), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_wm_arena_words(&c, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_wm_init(NULL, &c, &w, &s, arena, words), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_wm_init(&wm, &c, &w, NULL, arena, words), HSART_ERR_NULL_POINTER);
    s.read = NULL;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_NULL_POINTER);
    s = store_of(&store);
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words - 1), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(wm.initialized, 0);
    w.retrieve = 0;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_LOOP_CONFIG);
    w.retrieve = 65;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_LOOP_CONFIG);
    w.retrieve = 8;
    c.learn = 0;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_LOOP_CONFIG);
    c.learn = 1;
    w.anchors = SLOTS - 9; /* 8 neighbours and 2 slots no longer fit */
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_CAPACITY);
    w.anchors = SLOTS + 1;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_CAPACITY);
    w.anchors = 0;
    s.capacity = 0;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_CAPACITY);
    s.capacity = 0x80000000u;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_ERR_CAPACITY);
    s.capacity = MAX_IDS;
    assert_int_equal(hsart_wm_descriptor(&wm, route[0], DIM, &d), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_wm_descriptor(NULL, route[0], DIM, &d), HSART_ERR_NULL_POINTER);

    /* A store that fails to write: the frame counts, the cell stays; it leaves once the store works. */
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_OK);
    for (f = 0; f < 200u; f++) {
        store.fail_write = f >= 100u && f < 110u;
        assert_int_equal(hsart_wm_descriptor(&wm, route[f], DIM, &d),
                         store.fail_write && wm.tracker.memory.count + 1u >= SLOTS ? HSART_ERR_FLASH : HSART_OK);
        assert_int_equal(d.frame, f);
        assert_true(wm.tracker.memory.count <= SLOTS);
    }
    assert_true(wm.tracker.memory.count < SLOTS);
    /* A record that comes back damaged is refused: the cell stays in the store. */
    store.corrupt_read = 1;
    {
        const uint64_t reads = wm.reads;
        f = 360u;
        assert_int_equal(run_until_failure(&wm, &f, FRAMES), HSART_ERR_CRC_MISMATCH);
        assert_true(wm.reads > reads);
    }
    store.corrupt_read = 0;
    store.other_read = 1; /* cell 0's record is never asked for here: it is an anchor */
    assert_int_equal(run_until_failure(&wm, &f, FRAMES), HSART_ERR_CORRUPT);
    store.other_read = 0;
    store.bad_mean = 1; /* a record whose CRC holds but whose mean does not fit the matcher */
    assert_int_equal(run_until_failure(&wm, &f, FRAMES), HSART_ERR_CORRUPT);
    store.bad_mean = 0;
    store.fail_read = 1;
    assert_int_equal(run_until_failure(&wm, &f, FRAMES), HSART_ERR_FLASH);
    store.fail_read = 0;

    /* A store for 50 cells on a route of 120: the 51st new cell is refused a place in it and stays. */
    s.capacity = 50;
    assert_int_equal(hsart_wm_init(&wm, &c, &w, &s, arena, words), HSART_OK);
    f = 0;
    assert_int_equal(run_until_failure(&wm, &f, 360u), HSART_ERR_CAPACITY);
    assert_int_equal(wm.next_id, 51);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(room_for_every_cell_is_the_tracker),
        cmocka_unit_test(images_are_described_as_the_tracker_does),
        cmocka_unit_test(holding_frames),
        cmocka_unit_test(small_memory_16_bits),
#if TEST_KEEPS_8
        cmocka_unit_test(small_memory_8_bits),
#endif
        cmocka_unit_test(a_loop_brings_its_stretch_back),
        cmocka_unit_test(records_round_trip),
        cmocka_unit_test(bad_inputs_and_failing_stores),
    };
    return cmocka_run_group_tests_name("wm", tests, setup, NULL);
}
