/*
 * One weight format a build (HSART_WEIGHT_BITS, options.h): for each of 16 and 8 bits, either the digest of a
 * tracker's run over a fixed stream of descriptors (its decisions, then the memory's blob) or, for a format the
 * build left out, its refusal at every door.
 *
 * Prints one line a format, "16 <digest>" or "16 refused" (then 8), and exits 1 on the first check that fails.
 * tests/same_digests.py runs it built against the full library and against a one-format one: a format kept must
 * give the full library's digest, byte for byte; a format left out must be refused.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hsart/map.h"
#include "hsart/persist.h"
#include "hsart/tracker.h"
#include "noisy_route.h"
#include "weight_formats.h"

enum { DIM = 32, CAPACITY = 64, LENGTH = 6, HISTORY = 200, PLACES = 40, FRAMES = 2 * PLACES + 20 };

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            fprintf(stderr, "weight_bits.c:%d: check failed: %s\n", __LINE__, #cond); \
            return 1;                                                                   \
        }                                                                               \
    } while (0)

static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)];
static uint16_t stream[FRAMES][DIM];
static uint8_t blob[HSART_PERSIST_BLOB_SIZE(DIM, CAPACITY)], converted[HSART_PERSIST_BLOB_SIZE(DIM, CAPACITY)];

/* Whether this build keeps the format: the test is compiled with the library's HSART_WEIGHT_BITS. */
static int kept(uint32_t bits)
{
    return bits == 16u ? TEST_KEEPS_16 : TEST_KEEPS_8;
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/*
 * The blob of `count` cells at blob (persist.h) written again in the other weight format into converted: its
 * format field, its payload length, each weight narrowed (w >> 8) or widened (b * 257), a new CRC. A sound
 * blob this build cannot write itself. Returns its bytes.
 */
static size_t other_format(uint32_t count, int to_narrow)
{
    const size_t header = HSART_PERSIST_HEADER_LENGTH, metadata = 12u * count, weights = 2u * DIM * count;
    const size_t total = header + metadata + weights * (to_narrow ? 1u : 2u) + 4u;
    size_t i;
    memcpy(converted, blob, header + metadata);
    converted[22] = (uint8_t)(to_narrow ? 8u : 0u);
    converted[23] = 0;
    put_u32(converted + 32, (uint32_t)(total - header - 4u));
    for (i = 0; i < weights; i++) {
        uint8_t *to = converted + header + metadata;
        const uint8_t *from = blob + header + metadata;
        if (to_narrow) {
            to[i] = from[2u * i + 1u]; /* the high byte of the little-endian u16 */
        } else {
            to[2u * i] = to[2u * i + 1u] = from[i]; /* b * 257 */
        }
    }
    put_u32(converted + total - 4u, hsart_crc32(0, converted, total - 4u));
    return total;
}

/* PLACES distinct descriptors, driven twice with noise, then 20 new places: new cells, learning, loops. */
static void make_stream(uint32_t seed)
{
    static uint16_t places[PLACES + 20][DIM];
    noisy_route(PLACES, DIM, seed, &places[0][0], &stream[0][0]);
}

static hsart_tracker_config_t config(uint32_t bits)
{
    hsart_tracker_config_t c = hsart_tracker_config_default();
    c.memory.dim = DIM;
    c.memory.capacity = CAPACITY;
    c.memory.vigilance = 58982; /* 0.9 */
    c.memory.weight_bits = (uint16_t)bits;
    c.sequence.length = LENGTH;
    c.sequence.min_candidates = 8;
    c.sequence.min_score = 512; /* 2.0 */
    c.history = HISTORY;
    return c;
}

/* FNV-1a, 64-bit, over n bytes. */
static uint64_t fnv(uint64_t h, const void *data, size_t n)
{
    const uint8_t *p = (const uint8_t *)data;
    size_t i;
    for (i = 0; i < n; i++) {
        h = (h ^ p[i]) * 1099511628211u;
    }
    return h;
}

static uint64_t fnv_u32(uint64_t h, uint32_t v)
{
    uint8_t b[4];
    b[0] = (uint8_t)v;
    b[1] = (uint8_t)(v >> 8);
    b[2] = (uint8_t)(v >> 16);
    b[3] = (uint8_t)(v >> 24);
    return fnv(h, b, 4);
}

/* The digest of the decisions over the stream and of the blob saved after it; 1 when a step fails. */
static int run(uint32_t bits, uint64_t *digest)
{
    const hsart_tracker_config_t c = config(bits);
    hsart_tracker_t t;
    hsart_tracker_decision_t d;
    uint64_t h = 14695981039346656037u;
    size_t written = 0;
    uint32_t f, loops = 0;
    CHECK(hsart_tracker_init(&t, &c, arena, sizeof arena / sizeof arena[0]) == HSART_OK);
    for (f = 0; f < FRAMES; f++) {
        CHECK(hsart_tracker_descriptor(&t, stream[f], DIM, &d) == HSART_OK);
        h = fnv_u32(h, (uint32_t)d.cell);
        h = fnv_u32(h, d.match_q);
        h = fnv_u32(h, (uint32_t)d.is_new);
        h = fnv_u32(h, (uint32_t)d.candidate.candidate_frame);
        h = fnv_u32(h, (uint32_t)d.sequence.best_frame);
        h = fnv_u32(h, (uint32_t)d.sequence.matched_frame);
        h = fnv_u32(h, (uint32_t)d.sequence.best_score);
        loops += d.sequence.loop;
    }
    CHECK(loops > 0); /* the revisit is found: the digest covers loops, not only new cells */
    CHECK(hsart_persist_save(&t.memory, blob, sizeof blob, &written) == HSART_OK);
    *digest = fnv(h, blob, written);
    return 0;
}

/* Every door refuses a format the build left out, with HSART_ERR_WEIGHT_BITS; 1 when one does not. */
static int refused(uint32_t bits)
{
    const hsart_tracker_config_t c = config(bits);
    const uint32_t other = bits == 8u ? 16u : 8u;
    const hsart_tracker_config_t k = config(other);
    hsart_tracker_t t;
    hsart_tracker_decision_t d;
    hsart_art_t art;
    hsart_art_result_t r;
    hsart_art_config_t peeked;
    size_t words = 0, weights_len = 0, cells_len = 0, written = 0, size;
    uint32_t count = 0, f, cells;
    uint8_t narrow[DIM];

    CHECK(hsart_tracker_arena_words(&c, &words) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_tracker_map_arena_words(&c, 0, &words) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_tracker_init(&t, &c, arena, sizeof arena / sizeof arena[0]) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_art_buffer_lengths(&c.memory, &weights_len, &cells_len) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_art_init(&art, &c.memory, (uint16_t *)(void *)arena, sizeof arena / 2u,
                         (hsart_cell_t *)(void *)(arena + sizeof arena / 8u), CAPACITY) == HSART_ERR_WEIGHT_BITS);

    /* A memory of the kept format takes no descriptor of the other. */
    CHECK(hsart_tracker_init(&t, &k, arena, sizeof arena / sizeof arena[0]) == HSART_OK);
    memset(narrow, 0, sizeof narrow);
    if (bits == 8u) {
        CHECK(hsart_art_present8(&t.memory, narrow, DIM, true, &r) == HSART_ERR_WEIGHT_BITS);
    } else {
        CHECK(hsart_art_present(&t.memory, stream[0], DIM, true, &r) == HSART_ERR_WEIGHT_BITS);
    }
    CHECK(t.memory.count == 0);

    /* A damaged format field is damage, not the other format: an empty blob's fails its CRC, one with cells
     * its payload's length (the journal falls back from either to an older slot, journal.h). */
    CHECK(hsart_persist_save(&t.memory, blob, sizeof blob, &written) == HSART_OK);
    CHECK(written == HSART_PERSIST_HEADER_LENGTH + 4u);
    blob[22] ^= 8u;
    CHECK(hsart_persist_check(blob, written) == HSART_ERR_CRC_MISMATCH);
    for (f = 0; f < 6; f++) {
        CHECK(hsart_tracker_descriptor(&t, stream[f], DIM, &d) == HSART_OK);
    }
    cells = t.memory.count;
    CHECK(cells > 1);
    CHECK(hsart_persist_save(&t.memory, blob, sizeof blob, &written) == HSART_OK);
    blob[22] ^= 8u;
    CHECK(hsart_persist_check(blob, written) == HSART_ERR_CORRUPT);
    blob[22] ^= 8u;

    /* A sound blob of the other format, with cells: refused when checked, peeked, loaded or mapped, the
     * memory and the tracker unchanged. */
    size = other_format(cells, bits == 8u);
    CHECK(hsart_persist_check(converted, size) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_persist_peek(converted, size, &peeked, &count) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_persist_load(&t.memory, converted, size) == HSART_ERR_WEIGHT_BITS);
    CHECK(t.memory.count == cells);
    CHECK(hsart_art_init_map(&art, &k.memory, converted, size, (uint16_t *)(void *)arena, sizeof arena / 2u,
                             (hsart_cell_t *)(void *)(arena + sizeof arena / 8u), CAPACITY) == HSART_ERR_WEIGHT_BITS);
    CHECK(hsart_tracker_init_map(&t, &k, converted, size, arena, sizeof arena / sizeof arena[0]) == HSART_ERR_WEIGHT_BITS);
    /* The blob it came from is sound: the same checks pass on it. */
    CHECK(hsart_persist_check(blob, written) == HSART_OK);
    CHECK(hsart_tracker_init_map(&t, &k, blob, written, arena, sizeof arena / sizeof arena[0]) == HSART_OK);
    return 0;
}

int main(void)
{
    uint32_t bits;
    make_stream(7);
    for (bits = 16; bits >= 8; bits -= 8) {
        if (kept(bits)) {
            uint64_t digest = 0;
            if (run(bits, &digest) != 0) {
                return 1;
            }
            printf("%u %016llx\n", (unsigned)bits, (unsigned long long)digest);
        } else {
            if (refused(bits) != 0) {
                return 1;
            }
            printf("%u refused\n", (unsigned)bits);
        }
    }
    return 0;
}
