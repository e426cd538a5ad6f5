/* The version-1 storage format of a memory (include/hsart/persist.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/persist.h"
#include "art_internal.h"
#include "persist_internal.h"
#include "stream_internal.h"

#define CRC_BYTES 4u

uint32_t hsart_crc32(uint32_t crc, const uint8_t *data, size_t length)
{
    size_t i;
    int bit;
    crc = ~crc;
    for (i = 0; i < length; i++) {
        crc ^= data[i];
        for (bit = 0; bit < 8; bit++) {
            /* Branchless: xor the polynomial when the low bit is set. */
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return ~crc;
}

/* --- Header ------------------------------------------------------------ */

typedef struct header {
    hsart_art_config_t config;
    uint32_t count;
    uint32_t frames;
    uint32_t payload;   /* payload length field */
    uint32_t reserved;  /* both reserved fields or'ed */
    size_t total;       /* header + payload + CRC */
} header_t;

/* The weight format field at offset 22: 0 for unorm16 weights (what every earlier version wrote there, a
 * reserved 0), 8 for unorm8. */
#define FORMAT_AT 22u
#define FORMAT_UNORM8 8u

static size_t blob_size(uint32_t dim, uint32_t count, int narrow)
{
    return narrow ? HSART_PERSIST_BLOB8_SIZE(dim, count) : HSART_PERSIST_BLOB_SIZE(dim, count);
}



static void header_write(const hsart_art_t *art, uint8_t *h)
{
    memset(h, 0, HSART_PERSIST_HEADER_LENGTH);
    hsart_magic_put(h);
    hsart_le16_put(h + 4, HSART_PERSIST_VERSION);
    hsart_le16_put(h + 6, HSART_PERSIST_HEADER_LENGTH);
    hsart_le32_put(h + 8, art->config.dim);
    hsart_le32_put(h + 12, art->config.capacity);
    hsart_le16_put(h + 16, art->config.vigilance);
    hsart_le16_put(h + 18, art->config.choice);
    hsart_le16_put(h + 20, art->config.learning_rate);
    hsart_le16_put(h + FORMAT_AT, hsart_art_is_narrow(&art->config) ? FORMAT_UNORM8 : 0u);
    hsart_le32_put(h + 24, art->count);
    hsart_le32_put(h + 28, art->frames);
    /* count <= capacity and the buffers exist, so the payload fits; the
     * size query checked that it fits 32 bits. */
    hsart_le32_put(h + 32, (uint32_t)(blob_size(art->config.dim, art->count, hsart_art_is_narrow(&art->config)) -
                                      HSART_PERSIST_HEADER_LENGTH - CRC_BYTES));
}

/*
 * Parse and check the header in h, of which avail bytes are valid, of a blob
 * of length bytes. Only what the lengths need is checked here; the ranges of
 * the configuration come after the CRC (fields_check).
 */
static hsart_status_t header_read(const uint8_t *h, size_t avail, size_t length, header_t *out)
{
    uint32_t format;
    if (avail < 4) {
        return HSART_ERR_TRUNCATED;
    }
    if (!hsart_magic_is(h)) {
        return HSART_ERR_BAD_MAGIC;
    }
    if (avail < 8) {
        return HSART_ERR_TRUNCATED;
    }
    if (hsart_le16_get(h + 4) == 0 || hsart_le16_get(h + 4) > HSART_PERSIST_VERSION) {
        return HSART_ERR_UNSUPPORTED_VERSION;
    }
    if (hsart_le16_get(h + 6) != HSART_PERSIST_HEADER_LENGTH) {
        return HSART_ERR_HEADER_LENGTH;
    }
    if (avail < HSART_PERSIST_HEADER_LENGTH) {
        return HSART_ERR_TRUNCATED;
    }
    format = hsart_le16_get(h + FORMAT_AT);
    if (format != 0u && format != FORMAT_UNORM8) {
        return HSART_ERR_CORRUPT; /* no such format: the payload's length cannot follow */
    }
    memset(out, 0, sizeof *out);
    out->config.dim = hsart_le32_get(h + 8);
    out->config.capacity = hsart_le32_get(h + 12);
    out->config.vigilance = hsart_le16_get(h + 16);
    out->config.choice = hsart_le16_get(h + 18);
    out->config.learning_rate = hsart_le16_get(h + 20);
    out->config.weight_bits = format == FORMAT_UNORM8 ? 8u : 16u;
    out->reserved = hsart_le32_get(h + 36);
    out->count = hsart_le32_get(h + 24);
    out->frames = hsart_le32_get(h + 28);
    out->payload = hsart_le32_get(h + 32);
    /* The payload length must follow from dim, count and the weight format, which locate the CRC. */
    out->total = blob_size(out->config.dim, out->count, format == FORMAT_UNORM8);
    if (out->total == 0 || out->total - HSART_PERSIST_HEADER_LENGTH - CRC_BYTES != out->payload) {
        return HSART_ERR_CORRUPT;
    }
    if (length < out->total) {
        return HSART_ERR_TRUNCATED;
    }
    if (length > out->total) {
        return HSART_ERR_CORRUPT; /* trailing bytes: not this blob */
    }
    return HSART_OK;
}

/* The blob's weights are unorm8. From the header itself, not hsart_art_is_narrow: a build that keeps one
 * format (HSART_WEIGHT_BITS) still reads and checks a blob of the other before it refuses it. */
static int header_narrow(const header_t *h)
{
    return h->config.weight_bits == 8u;
}

/* The configuration's ranges, as hsart_art_init checks them. */
static int fields_valid(const header_t *h)
{
    return h->config.dim >= 1 && h->config.dim <= HSART_ART_MAX_DIM &&
           h->config.capacity <= HSART_ART_MAX_CAPACITY && h->count <= h->config.capacity &&
           h->config.choice >= 1 && h->config.learning_rate >= 1 && h->reserved == 0 && h->frames >= h->count;
}

/* --- Encoding ------------------------------------------------------------ */

hsart_status_t hsart_persist_encode(const hsart_art_t *art, hsart_persist_sink_t sink, void *context,
                                    const hsart_window_t *window)
{
    uint8_t h[HSART_PERSIST_HEADER_LENGTH], crc[CRC_BYTES];
    hsart_writer_t w;
    uint32_t j;
    size_t i, n, in_map;

    hsart_writer_start(&w, sink, context, window);
    header_write(art, h);
    hsart_writer_put(&w, h, sizeof h);
    for (j = (uint32_t)hsart_writer_skip(&w, 12u, art->count); j < art->count && hsart_writer_open(&w); j++) {
        hsart_writer_u32(&w, art->cells[j].activations);
        hsart_writer_u32(&w, art->cells[j].first_frame);
        hsart_writer_u32(&w, art->cells[j].last_frame);
    }
    /* The map's cells' weights (map.h), then the learned cells', 2 or 1 bytes each. */
    n = (size_t)art->count * 2u * art->config.dim;
    in_map = (size_t)art->map_cells * 2u * art->config.dim;
    if (hsart_art_is_narrow(&art->config)) {
        const uint8_t *map = (const uint8_t *)art->map, *learned = (const uint8_t *)(const void *)art->weights;
        for (i = hsart_writer_skip(&w, 1u, n); i < n && hsart_writer_open(&w); i++) {
            hsart_writer_put(&w, i < in_map ? map + i : learned + (i - in_map), 1u);
        }
    } else {
        const uint16_t *map = (const uint16_t *)art->map;
        for (i = hsart_writer_skip(&w, 2u, n); i < n && hsart_writer_open(&w); i++) {
            hsart_writer_u16(&w, i < in_map ? map[i] : art->weights[i - in_map]);
        }
    }
    hsart_writer_flush(&w);
    hsart_le32_put(crc, w.crc);
    hsart_writer_put(&w, crc, sizeof crc);
    hsart_writer_flush(&w);
    return w.status;
}

/* --- Decoding ------------------------------------------------------------ */

/*
 * Pass 1 over the payload: CRC and per-cell ranges. Returns the CRC status
 * first, then HSART_ERR_CORRUPT, as the file comment of persist.h orders them.
 */
static hsart_status_t payload_check(hsart_reader_t *r, const header_t *h, uint32_t header_crc)
{
    uint8_t crc_bytes[CRC_BYTES];
    uint64_t activations_sum = 0;
    uint32_t j, previous_first = 0;
    size_t i, weights;
    int valid = fields_valid(h);

    r->crc = header_crc;
    for (j = 0; j < h->count; j++) {
        uint32_t activations = hsart_reader_u32(r), first = hsart_reader_u32(r), last = hsart_reader_u32(r);
        valid = valid && activations >= 1 && first <= last && last < h->frames &&
                (j == 0 || first > previous_first) && activations - 1u <= last - first;
        activations_sum += activations;
        previous_first = first;
    }
    weights = (size_t)h->count * 2u * h->config.dim * (header_narrow(h) ? 1u : 2u); /* bytes */
    for (i = 0; i < weights; i++) {
        uint8_t byte;
        hsart_reader_get(r, &byte, 1u);
    }
    if (r->status != HSART_OK) {
        return r->status;
    }
    r->status = r->source(r->context, h->total - CRC_BYTES, crc_bytes, CRC_BYTES);
    if (r->status != HSART_OK) {
        return r->status;
    }
    if (hsart_le32_get(crc_bytes) != r->crc) {
        return HSART_ERR_CRC_MISMATCH;
    }
    if (!valid || activations_sum != h->frames) {
        return HSART_ERR_CORRUPT;
    }
    return HSART_OK;
}

/* Pass 2: copy into dest, recomputing weight sums; the CRC is checked again. */
static hsart_status_t payload_copy(hsart_reader_t *r, const header_t *h, uint32_t header_crc,
                                   uint32_t expected_crc, hsart_art_t *dest)
{
    const uint32_t dim = h->config.dim;
    uint32_t j;
    size_t i;

    r->crc = header_crc;
    for (j = 0; j < h->count; j++) {
        dest->cells[j].activations = hsart_reader_u32(r);
        dest->cells[j].first_frame = hsart_reader_u32(r);
        dest->cells[j].last_frame = hsart_reader_u32(r);
    }
    for (j = 0; j < h->count; j++) {
        uint8_t *w = (uint8_t *)(void *)dest->weights + (size_t)j * hsart_art_cell_bytes(&h->config);
        if (hsart_art_is_narrow(&h->config)) {
            hsart_reader_get(r, w, 2u * (size_t)dim);
        } else {
            for (i = 0; i < 2u * (size_t)dim; i++) {
                ((uint16_t *)(void *)w)[i] = hsart_reader_u16(r);
            }
        }
        dest->cells[j].weight_sum = hsart_art_weight_sum(&h->config, w);
    }
    if (r->status != HSART_OK || r->crc != expected_crc) {
        /* The source changed or failed between the passes: leave a
         * consistent, empty memory rather than a half-copied one. */
        dest->count = 0;
        dest->frames = 0;
        return r->status != HSART_OK ? r->status : HSART_ERR_CRC_MISMATCH;
    }
    dest->config.vigilance = h->config.vigilance;
    dest->config.choice = h->config.choice;
    dest->config.learning_rate = h->config.learning_rate;
    dest->count = h->count;
    dest->frames = h->frames;
    return HSART_OK;
}

/*
 * Read and check the header; *crc is the CRC of its bytes. A function of its
 * own, so that the header's bytes leave the stack before the payload passes.
 */
static hsart_status_t header_fetch(hsart_persist_source_t source, void *context, size_t length, header_t *header,
                                   uint32_t *crc)
{
    uint8_t h[HSART_PERSIST_HEADER_LENGTH];
    size_t avail = length < sizeof h ? length : sizeof h;
    hsart_status_t status = source(context, 0, h, avail);
    if (status != HSART_OK) {
        return status;
    }
    *crc = hsart_crc32(0, h, avail);
    return header_read(h, avail, length, header);
}

/* The payload of the blob: after the header, before the CRC. */
static void reader_start(hsart_reader_t *r, hsart_persist_source_t source, void *context, const header_t *header)
{
    hsart_reader_start(r, source, context, HSART_PERSIST_HEADER_LENGTH, header->total - CRC_BYTES);
}

hsart_status_t hsart_persist_decode(hsart_art_t *dest, hsart_persist_source_t source, void *context,
                                    size_t length, int load)
{
    header_t header;
    hsart_reader_t r;
    uint32_t header_crc = 0, payload_crc;
    hsart_status_t status = header_fetch(source, context, length, &header, &header_crc);

    if (status != HSART_OK) {
        return status;
    }
    reader_start(&r, source, context, &header);
    status = payload_check(&r, &header, header_crc);
    if (status != HSART_OK) {
        return status;
    }
    if (!hsart_art_weight_bits_kept(header.config.weight_bits)) {
        return HSART_ERR_WEIGHT_BITS; /* a sound blob of the format this build left out (HSART_WEIGHT_BITS) */
    }
    if (dest == NULL) {
        return HSART_OK; /* a check only */
    }
    if (dest->map != NULL) {
        return HSART_ERR_MAP; /* its weights buffer holds only the cells learned after the map */
    }
    if (header.config.dim != dest->config.dim) {
        return HSART_ERR_DIMENSION;
    }
    if (header_narrow(&header) != hsart_art_is_narrow(&dest->config)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    if (header.count > dest->config.capacity) {
        return HSART_ERR_CAPACITY;
    }
    if (!load) {
        return HSART_OK;
    }
    payload_crc = r.crc;
    reader_start(&r, source, context, &header);
    return payload_copy(&r, &header, header_crc, payload_crc, dest);
}

/* --- Blobs in RAM ---------------------------------------------------------- */

hsart_status_t hsart_persist_size(const hsart_art_t *art, size_t *size)
{
    hsart_status_t status = hsart_art_check(art);
    size_t bytes;
    if (status != HSART_OK) {
        return status;
    }
    if (size == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    bytes = blob_size(art->config.dim, art->count, hsart_art_is_narrow(&art->config));
    /* The payload length is a u32 field. */
    if (bytes == 0 || (uint64_t)bytes - HSART_PERSIST_HEADER_LENGTH - CRC_BYTES > UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    *size = bytes;
    return HSART_OK;
}

hsart_status_t hsart_persist_save(const hsart_art_t *art, uint8_t *out, size_t out_len, size_t *written)
{
    hsart_memory_span_t span;
    size_t need;
    hsart_status_t status = hsart_persist_size(art, &need);
    if (status != HSART_OK) {
        return status;
    }
    if (out == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (out_len < need) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    span.out = out;
    span.in = NULL;
    status = hsart_persist_encode(art, hsart_memory_sink, &span, NULL);
    if (status == HSART_OK && written != NULL) {
        *written = need;
    }
    return status;
}

hsart_status_t hsart_persist_write(const hsart_art_t *art, hsart_sink_t sink, void *context)
{
    size_t need;
    hsart_status_t status = hsart_persist_size(art, &need);
    if (status == HSART_OK && sink == NULL) {
        status = HSART_ERR_NULL_POINTER;
    }
    return status == HSART_OK ? hsart_persist_encode(art, sink, context, NULL) : status;
}

hsart_status_t hsart_persist_read(hsart_art_t *art, hsart_source_t source, void *context, size_t length)
{
    hsart_status_t status = hsart_art_check(art);
    if (status == HSART_OK && source == NULL) {
        status = HSART_ERR_NULL_POINTER;
    }
    return status == HSART_OK ? hsart_persist_decode(art, source, context, length, 1) : status;
}

hsart_status_t hsart_persist_peek(const uint8_t *data, size_t length, hsart_art_config_t *config,
                                  uint32_t *count)
{
    header_t header;
    hsart_status_t status;
    if (data == NULL || config == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = header_read(data, length < HSART_PERSIST_HEADER_LENGTH ? length : HSART_PERSIST_HEADER_LENGTH,
                         length, &header);
    if (status != HSART_OK) {
        return status;
    }
    if (!fields_valid(&header)) {
        return HSART_ERR_CORRUPT;
    }
    if (!hsart_art_weight_bits_kept(header.config.weight_bits)) {
        return HSART_ERR_WEIGHT_BITS; /* the format this build left out (HSART_WEIGHT_BITS) */
    }
    *config = header.config;
    if (count != NULL) {
        *count = header.count;
    }
    return HSART_OK;
}

hsart_status_t hsart_persist_check(const uint8_t *data, size_t length)
{
    hsart_memory_span_t span;
    if (data == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    span.out = NULL;
    span.in = data;
    return hsart_persist_decode(NULL, hsart_memory_source, &span, length, 0);
}

hsart_status_t hsart_persist_load(hsart_art_t *art, const uint8_t *data, size_t length)
{
    hsart_memory_span_t span;
    hsart_status_t status = hsart_art_check(art);
    if (status != HSART_OK) {
        return status;
    }
    if (data == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    span.out = NULL;
    span.in = data;
    return hsart_persist_decode(art, hsart_memory_source, &span, length, 1);
}
