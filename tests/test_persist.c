/* persist.c: CRC-32, the version-1 blob, and every way loading can fail. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fixture_memory.h"
#include "hsart/persist.h"

enum { BLOB_MAX = 8192 };

static const char *v1_blob_path; /* argv[1]: tests/data/memory_v1.bin */

static size_t save(const fixture_t *f, uint8_t *blob)
{
    size_t n = 0;
    assert_int_equal(hsart_persist_save(&f->art, blob, BLOB_MAX, &n), HSART_OK);
    return n;
}

/* f after `frames` frames of stream seed, and its blob; returns the blob's length. */
static size_t trained(fixture_t *f, uint32_t seed, uint32_t frames, uint8_t *blob)
{
    fixture_init(f, FIX_CAP);
    fixture_feed(f, seed, 0, frames);
    return save(f, blob);
}

/* Rewrite the trailing CRC after editing a blob, so that only the edited field is wrong. */
static void reseal(uint8_t *blob, size_t n)
{
    uint32_t crc = hsart_crc32(0, blob, n - 4);
    blob[n - 4] = (uint8_t)crc;
    blob[n - 3] = (uint8_t)(crc >> 8);
    blob[n - 2] = (uint8_t)(crc >> 16);
    blob[n - 1] = (uint8_t)(crc >> 24);
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/* Every observable part of a memory. */
static void assert_same_memory(const hsart_art_t *a, const hsart_art_t *b)
{
    assert_int_equal(a->config.dim, b->config.dim);
    assert_int_equal(a->config.vigilance, b->config.vigilance);
    assert_int_equal(a->config.choice, b->config.choice);
    assert_int_equal(a->config.learning_rate, b->config.learning_rate);
    assert_int_equal(a->count, b->count);
    assert_int_equal(a->frames, b->frames);
    assert_memory_equal(a->cells, b->cells, a->count * sizeof(hsart_cell_t));
    assert_memory_equal(a->weights, b->weights, (size_t)a->count * 2u * a->config.dim * sizeof(uint16_t));
}

static void crc32_known_values(void **state)
{
    static const uint8_t check[] = "123456789";
    (void)state;
    assert_int_equal(hsart_crc32(0, check, 9), 0xCBF43926u); /* the CRC-32 check value */
    assert_int_equal(hsart_crc32(0, NULL, 0), 0);
    assert_int_equal(hsart_crc32(hsart_crc32(0, check, 4), check + 4, 5), 0xCBF43926u);
}

static void size_query(void **state)
{
    fixture_t f;
    uint8_t blob[BLOB_MAX];
    size_t size = 0, n = 0;
    (void)state;
    fixture_init(&f, FIX_CAP);
    assert_int_equal(hsart_persist_size(&f.art, &size), HSART_OK);
    assert_int_equal(size, HSART_PERSIST_BLOB_SIZE(FIX_DIM, 0));
    assert_int_equal(size, 44);
    fixture_feed(&f, 1, 0, 40);
    assert_true(f.art.count > 3 && f.art.count < FIX_CAP);
    assert_int_equal(hsart_persist_size(&f.art, &size), HSART_OK);
    assert_int_equal(size, HSART_PERSIST_BLOB_SIZE(FIX_DIM, f.art.count));
    assert_int_equal(size, 40 + f.art.count * (12 + 4 * FIX_DIM) + 4);
    assert_int_equal(hsart_persist_save(&f.art, blob, size - 1, &n), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_persist_save(&f.art, blob, size, &n), HSART_OK);
    assert_int_equal(n, size);
    assert_int_equal(HSART_PERSIST_BLOB_SIZE(0, 1), 0);
    assert_int_equal(HSART_PERSIST_BLOB_SIZE(HSART_ART_MAX_DIM + 1, 1), 0);
    assert_int_equal(HSART_PERSIST_BLOB_SIZE(HSART_ART_MAX_DIM, SIZE_MAX), 0);
}

static void layout_is_little_endian(void **state)
{
    fixture_t f;
    uint8_t blob[BLOB_MAX];
    size_t n;
    (void)state;
    n = trained(&f, 2, 30, blob);
    assert_memory_equal(blob, "HSAM", 4);
    assert_int_equal(blob[4] | blob[5] << 8, 1);
    assert_int_equal(blob[6] | blob[7] << 8, 40);
    assert_int_equal(blob[8], FIX_DIM);
    assert_int_equal(blob[12], FIX_CAP);
    assert_int_equal(blob[16] | blob[17] << 8, 62000);
    assert_int_equal(blob[24], f.art.count);
    assert_int_equal(blob[28], 30);
    /* Cell 0's activations, then the first weight of cell 0. */
    assert_int_equal(blob[40] | blob[41] << 8, f.art.cells[0].activations);
    assert_int_equal(blob[40 + 12 * f.art.count] | blob[41 + 12 * f.art.count] << 8, f.art.weights[0]);
    assert_int_equal((uint32_t)(blob[n - 4] | blob[n - 3] << 8 | blob[n - 2] << 16 | (uint32_t)blob[n - 1] << 24),
                     hsart_crc32(0, blob, n - 4));
}

static void round_trip_then_identical_results(void **state)
{
    fixture_t a, b;
    uint8_t blob[BLOB_MAX];
    size_t n;
    uint32_t i;
    (void)state;
    fixture_init(&a, FIX_CAP);
    fixture_feed(&a, 3, 0, 50);
    n = save(&a, blob);
    fixture_init(&b, 20); /* another capacity, enough for the cells */
    fixture_feed(&b, 9, 0, 5); /* and other content, to be replaced */
    b.art.config.vigilance = 1;
    assert_int_equal(hsart_persist_load(&b.art, blob, n), HSART_OK);
    assert_same_memory(&a.art, &b.art);
    assert_int_equal(b.art.config.capacity, 20);
    for (i = 50; i < 80; i++) {
        uint16_t d[FIX_DIM];
        hsart_art_result_t ra, rb;
        fixture_descriptor(3, i, d);
        assert_int_equal(hsart_art_present(&a.art, d, FIX_DIM, i % 3 != 0, &ra), HSART_OK);
        assert_int_equal(hsart_art_present(&b.art, d, FIX_DIM, i % 3 != 0, &rb), HSART_OK);
        assert_memory_equal(&ra, &rb, sizeof ra);
    }
    assert_same_memory(&a.art, &b.art);
}

/* A RAM blob seen through the stream callbacks of stream.h, checking their contract. */
typedef struct span {
    uint8_t *bytes;
    size_t next, length;
    int change_after; /* reads after which the source's bytes change (0: never) */
    int reads;
} span_t;

static hsart_status_t span_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    span_t *s = (span_t *)context;
    assert_int_equal(at, s->next);
    assert_true(n >= 1 && n <= HSART_STREAM_CHUNK);
    memcpy(s->bytes + at, bytes, n);
    s->next += n;
    return HSART_OK;
}

static hsart_status_t span_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    span_t *s = (span_t *)context;
    assert_true(n >= 1 && n <= HSART_STREAM_READ_MAX && at + n <= s->length);
    memcpy(bytes, s->bytes + at, n);
    if (++s->reads > s->change_after && s->change_after > 0) {
        bytes[n - 1] ^= 0x80;
    }
    return HSART_OK;
}

/* hsart_persist_write gives hsart_persist_save's bytes; hsart_persist_read loads them, or nothing. */
static void streams(void **state)
{
    fixture_t a, b;
    uint8_t blob[BLOB_MAX], streamed[BLOB_MAX];
    span_t s;
    size_t n;
    int reads;
    (void)state;
    n = trained(&a, 3, 50, blob);
    memset(&s, 0, sizeof s);
    s.bytes = streamed;
    assert_int_equal(hsart_persist_write(&a.art, span_sink, &s), HSART_OK);
    assert_int_equal(s.next, n);
    assert_memory_equal(streamed, blob, n);
    assert_int_equal(hsart_persist_write(&a.art, NULL, &s), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_write(NULL, span_sink, &s), HSART_ERR_NULL_POINTER);
    s.length = n;
    (void)trained(&b, 9, 5, streamed + n);
    assert_int_equal(hsart_persist_read(&b.art, span_source, &s, n), HSART_OK);
    assert_same_memory(&a.art, &b.art);
    reads = s.reads;
    /* Bytes that change between the check and the copy: an empty memory, never a half-copied one. */
    (void)trained(&b, 9, 5, streamed + n);
    s.reads = 0;
    s.change_after = reads - reads / 4; /* in the copy, the second pass */
    assert_int_equal(hsart_persist_read(&b.art, span_source, &s, n), HSART_ERR_CRC_MISMATCH);
    assert_int_equal(b.art.count, 0);
    assert_int_equal(b.art.frames, 0);
    assert_int_equal(hsart_persist_read(&b.art, NULL, &s, n), HSART_ERR_NULL_POINTER);
}

static void empty_memory_round_trip(void **state)
{
    fixture_t a, b;
    uint8_t blob[BLOB_MAX];
    size_t n;
    (void)state;
    fixture_init(&a, 0);
    n = save(&a, blob);
    fixture_init(&b, 0);
    assert_int_equal(hsart_persist_load(&b.art, blob, n), HSART_OK);
    assert_int_equal(b.art.count, 0);
}

/* A load that fails must leave the destination exactly as it was. */
static void assert_load_fails_unchanged(const uint8_t *blob, size_t n, hsart_status_t expected)
{
    fixture_t d, before;
    fixture_init(&d, FIX_CAP);
    fixture_feed(&d, 11, 0, 20);
    before = d;
    if (expected != HSART_OK) {
        assert_int_equal(hsart_persist_load(&d.art, blob, n), expected);
        assert_int_equal(hsart_persist_check(blob, n), expected);
    } else {
        assert_int_not_equal(hsart_persist_load(&d.art, blob, n), HSART_OK);
        assert_int_not_equal(hsart_persist_check(blob, n), HSART_OK);
    }
    assert_memory_equal(d.weights, before.weights, sizeof d.weights);
    assert_memory_equal(d.cells, before.cells, sizeof d.cells);
    assert_int_equal(d.art.count, before.art.count);
    assert_int_equal(d.art.frames, before.art.frames);
    assert_memory_equal(&d.art.config, &before.art.config, sizeof d.art.config);
}

static void every_truncation_fails(void **state)
{
    fixture_t f;
    uint8_t blob[BLOB_MAX];
    size_t n, len;
    (void)state;
    n = trained(&f, 4, 40, blob);
    for (len = 0; len < n; len++) {
        /* A copy of exactly len bytes on the heap, so that ASan sees any over-read. */
        uint8_t *copy = malloc(len ? len : 1);
        assert_non_null(copy);
        memcpy(copy, blob, len);
        assert_load_fails_unchanged(copy, len, HSART_ERR_TRUNCATED);
        free(copy);
    }
}

static void every_bit_flip_fails(void **state)
{
    fixture_t f;
    uint8_t blob[BLOB_MAX];
    size_t n, bit;
    (void)state;
    n = trained(&f, 5, 40, blob);
    for (bit = 0; bit < 8 * n; bit++) {
        blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        assert_load_fails_unchanged(blob, n, HSART_OK /* any error */);
        blob[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
}

static void random_garbage_fails(void **state)
{
    uint8_t blob[BLOB_MAX];
    uint32_t s = 12345, trial;
    size_t i;
    (void)state;
    for (trial = 0; trial < 2000; trial++) {
        size_t n = fixture_rand(&s) % 600u;
        for (i = 0; i < n; i++) {
            blob[i] = (uint8_t)fixture_rand(&s);
        }
        if (trial % 2 == 1 && n >= 8) { /* a valid start, so the later checks are reached too */
            memcpy(blob, "HSAM\x01\x00\x28\x00", 8);
        }
        assert_load_fails_unchanged(blob, n, HSART_OK /* any error */);
    }
}

static void each_failure_has_its_status(void **state)
{
    fixture_t f;
    uint8_t blob[BLOB_MAX], edit[BLOB_MAX + 1];
    size_t n, cell0;
    (void)state;
    n = trained(&f, 6, 40, blob);
    cell0 = 40;

#define EDIT(stmt, status)                          \
    do {                                            \
        memcpy(edit, blob, n);                      \
        stmt;                                       \
        reseal(edit, n);                            \
        assert_load_fails_unchanged(edit, n, status); \
    } while (0)
    EDIT(edit[0] = 'X', HSART_ERR_BAD_MAGIC);
    EDIT(edit[4] = 0, HSART_ERR_UNSUPPORTED_VERSION);
    EDIT(edit[4] = 2, HSART_ERR_UNSUPPORTED_VERSION);
    EDIT(edit[6] = 41, HSART_ERR_HEADER_LENGTH);
    EDIT(edit[32] ^= 1, HSART_ERR_CORRUPT);                 /* payload length */
    EDIT(put32(edit + 8, 0), HSART_ERR_CORRUPT);            /* dim 0 */
    EDIT(put32(edit + 12, f.art.count - 1), HSART_ERR_CORRUPT); /* count > capacity */
    EDIT(edit[18] = edit[19] = 0, HSART_ERR_CORRUPT);       /* choice 0 */
    EDIT(edit[20] = edit[21] = 0, HSART_ERR_CORRUPT);       /* learning rate 0 */
    EDIT(edit[22] = 1, HSART_ERR_CORRUPT);                  /* reserved */
    EDIT(edit[36] = 1, HSART_ERR_CORRUPT);                  /* reserved */
    EDIT(put32(edit + 28, f.art.frames + 1), HSART_ERR_CORRUPT); /* activations do not sum to frames */
    EDIT(put32(edit + cell0, 0), HSART_ERR_CORRUPT);        /* activations 0 */
    EDIT(put32(edit + cell0 + 8, f.art.frames), HSART_ERR_CORRUPT); /* last_frame >= frames */
    EDIT(put32(edit + cell0 + 12 + 4, 0), HSART_ERR_CORRUPT);       /* cell 1's first frame not after cell 0's */
#undef EDIT
    /* The unedited blob loads. */
    {
        fixture_t d;
        fixture_init(&d, FIX_CAP);
        assert_int_equal(hsart_persist_load(&d.art, blob, n), HSART_OK);
    }
    memcpy(edit, blob, n);
    edit[n - 1] ^= 0x80;
    assert_load_fails_unchanged(edit, n, HSART_ERR_CRC_MISMATCH);
    memcpy(edit, blob, n);
    edit[n] = 0;
    assert_load_fails_unchanged(edit, n + 1, HSART_ERR_CORRUPT); /* a trailing byte */
    /* The destination: another dim, or too few cells. */
    {
        hsart_art_t other;
        hsart_art_config_t c = hsart_art_config_default();
        static uint16_t w[HSART_ART_WEIGHTS_LENGTH(FIX_DIM + 1, FIX_CAP)];
        static hsart_cell_t cl[FIX_CAP];
        fixture_t small;
        c.dim = FIX_DIM + 1;
        c.capacity = FIX_CAP;
        assert_int_equal(hsart_art_init(&other, &c, w, sizeof w / 2, cl, FIX_CAP), HSART_OK);
        assert_int_equal(hsart_persist_check(blob, n), HSART_OK);
        assert_int_equal(hsart_persist_load(&other, blob, n), HSART_ERR_DIMENSION);
        assert_int_equal(other.count, 0);
        fixture_init(&small, f.art.count - 1);
        assert_int_equal(hsart_persist_load(&small.art, blob, n), HSART_ERR_CAPACITY);
        assert_int_equal(small.art.count, 0);
    }
}

/* Blobs from writers that cast structs: a big-endian one, and a raw dump of the instance. */
static void wrong_endian_and_struct_dumps_fail(void **state)
{
    static const size_t u16_fields[] = {4, 6, 16, 18, 20, 22}, u32_fields[] = {8, 12, 24, 28, 32, 36};
    fixture_t f;
    uint8_t blob[BLOB_MAX];
    size_t n, i;
    uint8_t t;
    (void)state;
    n = trained(&f, 8, 30, blob);
    for (i = 0; i < sizeof u16_fields / sizeof u16_fields[0]; i++) {
        t = blob[u16_fields[i]];
        blob[u16_fields[i]] = blob[u16_fields[i] + 1];
        blob[u16_fields[i] + 1] = t;
    }
    for (i = 0; i < sizeof u32_fields / sizeof u32_fields[0]; i++) {
        uint8_t *p = blob + u32_fields[i];
        t = p[0], p[0] = p[3], p[3] = t;
        t = p[1], p[1] = p[2], p[2] = t;
    }
    reseal(blob, n);
    assert_load_fails_unchanged(blob, n, HSART_ERR_UNSUPPORTED_VERSION); /* version 1 reads as 256 */
    memcpy(blob, &f.art, sizeof f.art);
    assert_load_fails_unchanged(blob, n, HSART_ERR_BAD_MAGIC);
}

static void bad_arguments(void **state)
{
    fixture_t f;
    hsart_art_t blank;
    hsart_art_config_t c;
    uint8_t blob[BLOB_MAX];
    size_t n;
    uint32_t count = 0;
    (void)state;
    memset(&blank, 0, sizeof blank);
    fixture_init(&f, FIX_CAP);
    fixture_feed(&f, 7, 0, 10);
    n = save(&f, blob);
    assert_int_equal(hsart_persist_size(NULL, &n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_size(&f.art, NULL), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_size(&blank, &n), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_persist_save(&f.art, NULL, BLOB_MAX, &n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_save(&blank, blob, BLOB_MAX, &n), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_persist_load(NULL, blob, n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_load(&f.art, NULL, n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_load(&blank, blob, n), HSART_ERR_NOT_INITIALIZED);
    assert_int_equal(hsart_persist_check(NULL, n), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_peek(NULL, n, &c, &count), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_peek(blob, n, NULL, &count), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_persist_peek(blob, n, &c, &count), HSART_OK);
    assert_int_equal(c.dim, FIX_DIM);
    assert_int_equal(c.capacity, FIX_CAP);
    assert_int_equal(c.vigilance, 62000);
    assert_int_equal(count, f.art.count);
    assert_int_equal(hsart_persist_peek(blob, n - 1, &c, &count), HSART_ERR_TRUNCATED);
    assert_int_equal(hsart_persist_peek(blob, 3, &c, &count), HSART_ERR_TRUNCATED);
}

/* The committed version-1 blob loads, and saving it again gives the same bytes. */
static void committed_v1_blob_loads(void **state)
{
    static uint8_t blob[1 << 16], again[1 << 16];
    static uint16_t w[1 << 15];
    static hsart_cell_t cl[64];
    hsart_art_config_t c;
    hsart_art_t art;
    uint32_t count;
    size_t n, m = 0;
    FILE *file;
    (void)state;
    assert_non_null(v1_blob_path);
    file = fopen(v1_blob_path, "rb");
    assert_non_null(file);
    n = fread(blob, 1, sizeof blob, file);
    fclose(file);
    assert_true(n > 44 && n < sizeof blob);
    assert_int_equal(hsart_persist_peek(blob, n, &c, &count), HSART_OK);
    assert_true(count <= 64 && HSART_ART_WEIGHTS_LENGTH(c.dim, count) <= sizeof w / 2);
    c.capacity = count;
    assert_int_equal(hsart_art_init(&art, &c, w, sizeof w / 2, cl, 64), HSART_OK);
    assert_int_equal(hsart_persist_load(&art, blob, n), HSART_OK);
    assert_int_equal(art.count, count);
    /* The saved capacity differs from this one; patch it back to compare bytes. */
    assert_int_equal(hsart_persist_save(&art, again, sizeof again, &m), HSART_OK);
    assert_int_equal(m, n);
    memcpy(again + 12, blob + 12, 4);
    reseal(again, m);
    assert_memory_equal(again, blob, n);
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc32_known_values),
        cmocka_unit_test(size_query),
        cmocka_unit_test(layout_is_little_endian),
        cmocka_unit_test(round_trip_then_identical_results),
        cmocka_unit_test(empty_memory_round_trip),
        cmocka_unit_test(every_truncation_fails),
        cmocka_unit_test(every_bit_flip_fails),
        cmocka_unit_test(random_garbage_fails),
        cmocka_unit_test(each_failure_has_its_status),
        cmocka_unit_test(wrong_endian_and_struct_dumps_fail),
        cmocka_unit_test(bad_arguments),
        cmocka_unit_test(committed_v1_blob_loads),
        cmocka_unit_test(streams),
    };
    v1_blob_path = argc > 1 ? argv[1] : NULL;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
