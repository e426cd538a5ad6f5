/* Internals shared by persist.c (blobs in RAM) and journal.c (blobs in flash). */
#ifndef HSART_PERSIST_INTERNAL_H
#define HSART_PERSIST_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"
#include "hsart/stream.h"
#include "compiler.h"

/* Bytes moved per callback: the codec's only buffer, on the stack. */
#define HSART_PERSIST_CHUNK HSART_STREAM_CHUNK

/* The magic "HSAM" that starts every blob, version 1 (persist.h) and 2 (snapshot.h). */
static inline void hsart_magic_put(uint8_t *p)
{
    p[0] = 0x48u; /* 'H' */
    p[1] = 0x53u; /* 'S' */
    p[2] = 0x41u; /* 'A' */
    p[3] = 0x4Du; /* 'M' */
}

static inline int hsart_magic_is(const uint8_t *p)
{
    return p[0] == 0x48u && p[1] == 0x53u && p[2] == 0x41u && p[3] == 0x4Du;
}

/* Little-endian byte order, whatever the host's. */
static inline void hsart_le16_put(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static inline void hsart_le32_put(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

static inline uint16_t hsart_le16_get(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static inline uint32_t hsart_le32_get(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* HSART_OK for an initialized memory, else why not (persist.c and journal.c). */
static inline hsart_status_t hsart_art_check(const hsart_art_t *art)
{
    if (art == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    return art->initialized == HSART_ART_INITIALIZED ? HSART_OK : HSART_ERR_NOT_INITIALIZED;
}

/* The streams of stream.h (never read past the length given to decode). */
typedef hsart_sink_t hsart_persist_sink_t;
typedef hsart_source_t hsart_persist_source_t;

/*
 * Bytes [from, to) of a blob: an encoder given a window hands the sink only
 * those bytes and skips whole fields and arrays outside it without encoding
 * them, so any stretch of a blob costs its length plus a constant per field
 * (journal.c's stepped save). CRC fields inside a window are not computed
 * (the bytes before the window were not seen): the caller supplies them.
 */
typedef struct hsart_window {
    size_t from, to;
} hsart_window_t;

/* Stream art's blob to sink in chunks at increasing offsets; window NULL for the whole blob. */
hsart_status_t hsart_persist_encode(const hsart_art_t *art, hsart_persist_sink_t sink, void *context,
                                    const hsart_window_t *window);

/*
 * Check the blob of length bytes that source reads, completely (header, CRC,
 * fields, fit into dest); then, if load is nonzero, copy it into dest with a
 * second read. dest must be initialized, or NULL for a check only.
 */
hsart_status_t hsart_persist_decode(hsart_art_t *dest, hsart_persist_source_t source, void *context,
                                    size_t length, int load);

#endif /* HSART_PERSIST_INTERNAL_H */
