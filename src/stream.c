/* Chunked byte streams with a running CRC-32 (stream_internal.h). */
#include <string.h>

#include "hsart/persist.h"
#include "stream_internal.h"

void hsart_writer_start(hsart_writer_t *w, hsart_persist_sink_t sink, void *context, const hsart_window_t *window)
{
    memset(w, 0, sizeof *w);
    w->sink = sink;
    w->context = context;
    if (window != NULL) {
        w->windowed = 1;
        w->window = *window;
    }
}

const hsart_window_t *hsart_window_shift(const hsart_window_t *window, size_t offset, hsart_window_t *shifted)
{
    if (window == NULL) {
        return NULL;
    }
    shifted->from = window->from > offset ? window->from - offset : 0;
    shifted->to = window->to > offset ? window->to - offset : 0;
    return shifted;
}

int hsart_writer_wants(hsart_writer_t *w, size_t n)
{
    if (!w->windowed || (w->at < w->window.to && w->at + n > w->window.from)) {
        return 1;
    }
    w->at += n;
    return 0;
}

size_t hsart_writer_skip(hsart_writer_t *w, size_t item, size_t n)
{
    size_t k = 0;
    if (w->windowed && w->at < w->window.from) {
        k = (w->window.from - w->at) / item;
        k = k < n ? k : n;
        w->at += k * item;
    }
    return k;
}

int hsart_writer_open(const hsart_writer_t *w)
{
    return !w->windowed || w->at < w->window.to;
}

/* A windowed put: the part of [at, at + n) inside the window goes straight to the sink. */
static void put_windowed(hsart_writer_t *w, const uint8_t *bytes, size_t n)
{
    const size_t lo = w->at > w->window.from ? w->at : w->window.from;
    const size_t hi = w->at + n < w->window.to ? w->at + n : w->window.to;
    if (lo < hi && w->status == HSART_OK) {
        w->status = w->sink(w->context, lo, bytes + (lo - w->at), hi - lo);
    }
    w->at += n;
}

void hsart_writer_flush(hsart_writer_t *w)
{
    if (w->status == HSART_OK && w->fill > 0) {
        w->crc = hsart_crc32(w->crc, w->chunk, w->fill);
        w->status = w->sink(w->context, w->at, w->chunk, w->fill);
    }
    w->at += w->fill;
    w->fill = 0;
}

void hsart_writer_put(hsart_writer_t *w, const uint8_t *bytes, size_t n)
{
    size_t i;
    if (w->windowed) {
        put_windowed(w, bytes, n);
        return;
    }
    for (i = 0; i < n; i++) {
        if (w->fill == sizeof w->chunk) {
            hsart_writer_flush(w);
        }
        w->chunk[w->fill++] = bytes[i];
    }
}

void hsart_writer_u16(hsart_writer_t *w, uint16_t v)
{
    uint8_t b[2];
    hsart_le16_put(b, v);
    hsart_writer_put(w, b, 2);
}

void hsart_writer_u32(hsart_writer_t *w, uint32_t v)
{
    uint8_t b[4];
    hsart_le32_put(b, v);
    hsart_writer_put(w, b, 4);
}

void hsart_reader_start(hsart_reader_t *r, hsart_persist_source_t source, void *context, size_t at, size_t end)
{
    memset(r, 0, sizeof *r);
    r->source = source;
    r->context = context;
    r->at = at;
    r->end = end;
}

void hsart_reader_get(hsart_reader_t *r, uint8_t *bytes, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        if (r->pos == r->fill) {
            size_t want = r->end - r->at < sizeof r->chunk ? r->end - r->at : sizeof r->chunk;
            r->pos = 0;
            r->fill = want;
            if (r->at >= r->end && r->status == HSART_OK) {
                r->status = HSART_ERR_TRUNCATED; /* past the end: zeros, never a read */
            }
            if (r->status == HSART_OK) {
                r->status = r->source(r->context, r->at, r->chunk, want);
            }
            if (r->status != HSART_OK) {
                memset(r->chunk, 0, sizeof r->chunk);
                r->fill = sizeof r->chunk;
            }
            r->crc = hsart_crc32(r->crc, r->chunk, want);
            r->at += want;
        }
        bytes[i] = r->chunk[r->pos++];
    }
}

uint16_t hsart_reader_u16(hsart_reader_t *r)
{
    uint8_t b[2];
    hsart_reader_get(r, b, 2);
    return hsart_le16_get(b);
}

uint32_t hsart_reader_u32(hsart_reader_t *r)
{
    uint8_t b[4];
    hsart_reader_get(r, b, 4);
    return hsart_le32_get(b);
}

size_t hsart_reader_offset(const hsart_reader_t *r)
{
    return r->at - (r->fill - r->pos);
}

hsart_status_t hsart_memory_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    memcpy(((hsart_memory_span_t *)context)->out + at, bytes, n);
    return HSART_OK;
}

hsart_status_t hsart_memory_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    memcpy(bytes, ((hsart_memory_span_t *)context)->in + at, n);
    return HSART_OK;
}

hsart_status_t hsart_offset_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    hsart_offset_stream_t *s = (hsart_offset_stream_t *)context;
    s->crc = hsart_crc32(s->crc, bytes, n);
    return s->sink(s->context, s->offset + at, bytes, n);
}

hsart_status_t hsart_offset_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    const hsart_offset_stream_t *s = (const hsart_offset_stream_t *)context;
    return s->source(s->context, s->offset + at, bytes, n);
}
