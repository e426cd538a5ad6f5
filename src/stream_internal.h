/*
 * Chunked byte streams with a running CRC-32, shared by the codecs
 * (persist.c, snapshot.c) and their users (journal.c): the only buffer is
 * one chunk of HSART_PERSIST_CHUNK bytes, so a blob goes to or comes from
 * flash, a UART or RAM without a copy of its size.
 */
#ifndef HSART_STREAM_INTERNAL_H
#define HSART_STREAM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "persist_internal.h"

/*
 * Bytes to a sink at increasing offsets, from offset `at` on. A windowed
 * writer (persist_internal.h) hands the sink only the bytes of its window,
 * unbuffered, and computes no CRC.
 */
typedef struct hsart_writer {
    uint8_t chunk[HSART_PERSIST_CHUNK];
    size_t fill;
    size_t at; /* stream offset of chunk[0] */
    uint32_t crc; /* CRC-32 of every byte flushed */
    hsart_persist_sink_t sink;
    void *context;
    hsart_status_t status; /* the first failure, sticky */
    int windowed;
    hsart_window_t window; /* when windowed, in this writer's offsets */
} hsart_writer_t;

/* A writer at offset 0 with CRC 0; window NULL for every byte. */
void hsart_writer_start(hsart_writer_t *w, hsart_persist_sink_t sink, void *context, const hsart_window_t *window);
void hsart_writer_flush(hsart_writer_t *w);
void hsart_writer_put(hsart_writer_t *w, const uint8_t *bytes, size_t n);
/*
 * Nonzero when the next n bytes are wanted (always, unless windowed); else
 * they are skipped (the offset moves on) and the caller must not put them.
 */
int hsart_writer_wants(hsart_writer_t *w, size_t n);
/*
 * For an array of n items of `item` bytes each: how many leading items lie
 * wholly before the window; they are skipped. Put the rest while
 * hsart_writer_open: past the window's end nothing more reaches the sink.
 */
size_t hsart_writer_skip(hsart_writer_t *w, size_t item, size_t n);
int hsart_writer_open(const hsart_writer_t *w);
/*
 * The window of a stream that starts `offset` bytes into the stream of
 * `window` (a blob inside a blob), clamped at 0; NULL stays NULL.
 */
const hsart_window_t *hsart_window_shift(const hsart_window_t *window, size_t offset, hsart_window_t *shifted);
void hsart_writer_u16(hsart_writer_t *w, uint16_t v);
void hsart_writer_u32(hsart_writer_t *w, uint32_t v);

/* Bytes from a source, never past `end`: a failed or short read gives zeros and a sticky status. */
typedef struct hsart_reader {
    uint8_t chunk[HSART_PERSIST_CHUNK];
    size_t fill, pos;
    size_t at;  /* stream offset of the next byte to fetch */
    size_t end; /* bytes past end are never fetched */
    uint32_t crc; /* CRC-32 of every byte fetched */
    hsart_persist_source_t source;
    void *context;
    hsart_status_t status;
} hsart_reader_t;

/* A reader of [at, end) with CRC 0. */
void hsart_reader_start(hsart_reader_t *r, hsart_persist_source_t source, void *context, size_t at, size_t end);
void hsart_reader_get(hsart_reader_t *r, uint8_t *bytes, size_t n);
uint16_t hsart_reader_u16(hsart_reader_t *r);
uint32_t hsart_reader_u32(hsart_reader_t *r);
/* Bytes the reader has handed out: the next byte's stream offset. */
size_t hsart_reader_offset(const hsart_reader_t *r);

/* A blob in RAM, as a sink (out) or a source (in). */
typedef struct hsart_memory_span {
    uint8_t *out;
    const uint8_t *in;
} hsart_memory_span_t;

hsart_status_t hsart_memory_sink(void *context, size_t at, const uint8_t *bytes, size_t n);
hsart_status_t hsart_memory_source(void *context, size_t at, uint8_t *bytes, size_t n);

/* A stream that starts `offset` bytes into another (a blob inside a blob, a slot in flash). */
typedef struct hsart_offset_stream {
    hsart_persist_sink_t sink;
    hsart_persist_source_t source;
    void *context;
    size_t offset;
    uint32_t crc; /* CRC-32 of every byte that went through the sink */
} hsart_offset_stream_t;

hsart_status_t hsart_offset_sink(void *context, size_t at, const uint8_t *bytes, size_t n);
hsart_status_t hsart_offset_source(void *context, size_t at, uint8_t *bytes, size_t n);

#endif /* HSART_STREAM_INTERNAL_H */
