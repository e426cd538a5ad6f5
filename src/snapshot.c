/* Snapshots of a whole tracker, format version 3 (include/hsart/snapshot.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/persist.h"
#include "hsart/snapshot.h"
#include "persist_internal.h"
#include "stream_internal.h"
#include "seq_internal.h"
#include "art_internal.h"
#include "tracker_internal.h"

#define CHAIN_ENTRY_BYTES 12u
#define MAX_MEAN (1 << 23) /* seq.c clamps cell means to +-2^23 */
#define CRC_BYTES 4u
#define DECISION_FIELDS 21u /* the last kept frame's decision: u32 fields (put_decision) */
#define DECISION_BYTES ((size_t)4u * DECISION_FIELDS)
#define HOLD_BYTES 16u     /* kept (the section's first field), hold_frames, hold_mean, held_frames */

static uint32_t min32(uint32_t a, uint32_t b)
{
    return a < b ? a : b;
}

/* Bytes of the hold's part of the section (snapshot.h): the counts, the reference, the camera frames of the
 * history's kept frames and the last kept frame's decision. */
static uint64_t hold_size(const hsart_tracker_t *t)
{
    return HOLD_BYTES + (t->hold_frames > 0 ? 2u * (uint64_t)t->memory.config.dim : 0u) +
           4u * (uint64_t)min32(t->kept, t->config.history) + DECISION_BYTES;
}

/* Bytes of the tracker section (snapshot.h) as put_section writes them; the caller checks the sum's range. */
static uint64_t section_size(const hsart_tracker_t *t)
{
    const hsart_seq_t *seq = &t->sequence;
    const uint32_t rows = min32(seq->seen, seq->config.length), kept = min32(seq->seen, seq->history_frames);
    uint64_t bytes = 12u + (uint64_t)HSART_LOOP_MAX_CONSISTENCY * CHAIN_ENTRY_BYTES + 16u * (uint64_t)t->memory.count +
                     16u + 8u * (uint64_t)seq->cells_seen + 4u * (uint64_t)kept + hold_size(t);
    uint32_t i;
    for (i = 0; i < rows; i++) {
        bytes += 4u + 2u * (uint64_t)seq->scored[(seq->next - 1u - i) % seq->config.length];
    }
    return bytes;
}

/* A decision's fields but its frame numbers (the kept frame's, from the camera frames) and held (0). */
static void put_decision(hsart_writer_t *w, const hsart_tracker_decision_t *d)
{
    const uint32_t fields[DECISION_FIELDS] = {(uint32_t)d->cell, d->is_new, d->learned, d->match_q,
                                 d->candidate.candidate, d->candidate.candidate_frame, d->candidate.candidate_score,
                                 d->candidate.loop, d->candidate.matched_frame, d->candidate.score,
                                 d->sequence.best_frame, (uint32_t)d->sequence.best_score,
                                 (uint32_t)d->sequence.sequence_score, d->sequence.candidates, d->sequence.loop,
                                 d->sequence.matched_frame, d->trajectory_match, d->recognised, d->follow_match,
                                 d->followed, 0u};
    size_t i;
    for (i = 0; i < DECISION_FIELDS; i++) {
        hsart_writer_u32(w, fields[i]);
    }
}

/* The hold's part of the section (snapshot.h). */
static void put_hold(hsart_writer_t *w, const hsart_tracker_t *t)
{
    const uint32_t h = t->config.history, kept = min32(t->kept, h), dim = t->memory.config.dim;
    const int narrow = hsart_art_is_narrow(&t->memory.config);
    size_t i;
    hsart_writer_u32(w, t->hold_frames);
    hsart_writer_u32(w, t->hold_mean);
    hsart_writer_u32(w, t->held_frames);
    if (t->hold_frames > 0) {
        for (i = hsart_writer_skip(w, 2u, dim); i < dim && hsart_writer_open(w); i++) {
            hsart_writer_u16(w, narrow ? ((const uint8_t *)(const void *)t->reference)[i] : t->reference[i]);
        }
    }
    for (i = hsart_writer_skip(w, 4u, kept); i < kept && hsart_writer_open(w); i++) { /* kept frames t->kept - kept .. */
        hsart_writer_u32(w, t->camera[(t->kept - kept + (uint32_t)i) % h]);
    }
    if (hsart_writer_wants(w, DECISION_BYTES)) {
        put_decision(w, &t->last);
    }
}

/* The tracker section (snapshot.h); a windowed writer skips the arrays outside its window. */
static void put_section(hsart_writer_t *w, const hsart_tracker_t *t)
{
    const hsart_loop_t *loop = &t->candidate;
    const hsart_seq_t *seq = &t->sequence;
    const uint32_t count = t->memory.count, length = seq->config.length;
    const uint32_t rows = min32(seq->seen, length), kept = min32(seq->seen, seq->history_frames);
    size_t i, j;
    hsart_writer_u32(w, t->kept);
    hsart_writer_u32(w, loop->last_frame);
    hsart_writer_u32(w, loop->chain_length);
    hsart_writer_u32(w, loop->chain_head);
    for (i = hsart_writer_skip(w, CHAIN_ENTRY_BYTES, HSART_LOOP_MAX_CONSISTENCY);
         i < HSART_LOOP_MAX_CONSISTENCY && hsart_writer_open(w); i++) {
        hsart_writer_u32(w, loop->chain[i].frame);
        hsart_writer_u32(w, loop->chain[i].matched);
        hsart_writer_u16(w, loop->chain[i].score);
        hsart_writer_u16(w, 0);
    }
    for (j = hsart_writer_skip(w, 16u, count); j < count && hsart_writer_open(w); j++) {
        const hsart_loop_cell_t *c = &loop->cells[j];
        hsart_writer_u32(w, c->run_first);
        hsart_writer_u32(w, c->run_last);
        hsart_writer_u32(w, c->old_first);
        hsart_writer_u32(w, c->old_last);
    }
    hsart_writer_u32(w, seq->start);
    hsart_writer_u32(w, seq->next);
    hsart_writer_u32(w, seq->seen);
    hsart_writer_u32(w, seq->cells_seen);
    for (i = 0; i < rows && hsart_writer_open(w); i++) { /* frame next - 1 - i */
        const uint32_t slot = (seq->next - 1u - (uint32_t)i) % length;
        const int16_t *row = seq->rows + (size_t)slot * seq->capacity;
        if (hsart_writer_wants(w, 4u + 2u * (size_t)seq->scored[slot])) {
            hsart_writer_u32(w, seq->scored[slot]);
            for (j = hsart_writer_skip(w, 2u, seq->scored[slot]); j < seq->scored[slot] && hsart_writer_open(w);
                 j++) {
                hsart_writer_u16(w, (uint16_t)row[j]);
            }
        }
    }
    for (j = hsart_writer_skip(w, 8u, seq->cells_seen); j < seq->cells_seen && hsart_writer_open(w); j++) {
        hsart_writer_u32(w, (uint32_t)seq->cell_means[j].mean);
        hsart_writer_u32(w, seq->cell_means[j].frames);
    }
    if (seq->history_frames == 0) {
        return; /* not reached: init refuses a history of 0 frames */
    }
    for (i = hsart_writer_skip(w, 4u, kept); i < kept && hsart_writer_open(w); i++) { /* frames next - kept .. */
        hsart_writer_u32(w, hsart_seq_history_get(seq, (seq->next - kept + (uint32_t)i) % seq->history_frames));
    }
    put_hold(w, t);
}

static hsart_status_t check_tracker(const hsart_tracker_t *t)
{
    if (t == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    return t->initialized == HSART_TRACKER_INITIALIZED ? HSART_OK : HSART_ERR_NOT_INITIALIZED;
}

/* The lengths of the memory blob and of the section, each within u32, and the total within size_t. */
static hsart_status_t lengths(const hsart_tracker_t *t, size_t *memory, size_t *section, size_t *total)
{
    uint64_t s;
    hsart_status_t status = hsart_persist_size(&t->memory, memory);
    if (status != HSART_OK) {
        return status;
    }
    s = section_size(t);
    if (*memory > UINT32_MAX || s > UINT32_MAX ||
        (uint64_t)HSART_SNAPSHOT_HEADER_LENGTH + *memory + s + CRC_BYTES > SIZE_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    *section = (size_t)s;
    *total = HSART_SNAPSHOT_HEADER_LENGTH + *memory + *section + CRC_BYTES;
    return HSART_OK;
}

hsart_status_t hsart_snapshot_size(const hsart_tracker_t *tracker, size_t *size)
{
    size_t memory, section;
    hsart_status_t status = check_tracker(tracker);
    if (status == HSART_OK && size == NULL) {
        status = HSART_ERR_NULL_POINTER;
    }
    return status == HSART_OK ? lengths(tracker, &memory, &section, size) : status;
}

/* The header (snapshot.h); *crc becomes its CRC-32. */
HSART_NOINLINE static hsart_status_t encode_header(const hsart_tracker_t *tracker, size_t memory, size_t section,
                                                   hsart_persist_sink_t sink, void *context,
                                                   const hsart_window_t *window, uint32_t *crc)
{
    uint8_t magic[4];
    hsart_writer_t w;
    hsart_writer_start(&w, sink, context, window);
    hsart_magic_put(magic);
    hsart_writer_put(&w, magic, sizeof magic);
    hsart_writer_u16(&w, HSART_SNAPSHOT_VERSION);
    hsart_writer_u16(&w, HSART_SNAPSHOT_HEADER_LENGTH);
    hsart_writer_u32(&w, (uint32_t)memory);
    hsart_writer_u32(&w, (uint32_t)section);
    hsart_writer_u32(&w, tracker->frame);
    hsart_writer_u32(&w, tracker->sequence.config.length);
    hsart_writer_u32(&w, tracker->sequence.history_frames);
    hsart_writer_u32(&w, tracker->follow);
    hsart_writer_flush(&w);
    *crc = w.crc;
    return w.status;
}

/* The tracker section from offset at, the CRC carried on from crc, then the CRC-32 of the whole. */
HSART_NOINLINE static hsart_status_t encode_section(const hsart_tracker_t *tracker, size_t at, uint32_t crc,
                                                    hsart_persist_sink_t sink, void *context,
                                                    const hsart_window_t *window)
{
    uint8_t bytes[CRC_BYTES];
    hsart_writer_t w;
    hsart_writer_start(&w, sink, context, window);
    w.at = at;
    w.crc = crc;
    put_section(&w, tracker);
    hsart_writer_flush(&w);
    hsart_le32_put(bytes, w.crc);
    hsart_writer_put(&w, bytes, sizeof bytes);
    hsart_writer_flush(&w);
    return w.status;
}

hsart_status_t hsart_snapshot_encode(const hsart_tracker_t *tracker, hsart_persist_sink_t sink, void *context,
                                     const hsart_window_t *window)
{
    hsart_offset_stream_t inner;
    hsart_window_t shifted;
    size_t memory, section, total;
    uint32_t crc = 0;
    hsart_status_t status = check_tracker(tracker);
    if (status == HSART_OK && sink == NULL) {
        status = HSART_ERR_NULL_POINTER;
    }
    if (status == HSART_OK) {
        status = lengths(tracker, &memory, &section, &total);
    }
    if (status == HSART_OK) {
        status = encode_header(tracker, memory, section, sink, context, window, &crc);
    }
    if (status != HSART_OK) {
        return status;
    }
    /* The memory blob streams through an offset sink that carries the CRC on. */
    inner.sink = sink;
    inner.source = NULL;
    inner.context = context;
    inner.offset = HSART_SNAPSHOT_HEADER_LENGTH;
    inner.crc = crc;
    status = hsart_persist_encode(&tracker->memory, hsart_offset_sink, &inner,
                                  hsart_window_shift(window, HSART_SNAPSHOT_HEADER_LENGTH, &shifted));
    return status == HSART_OK
               ? encode_section(tracker, HSART_SNAPSHOT_HEADER_LENGTH + memory, inner.crc, sink, context, window)
               : status;
}

hsart_status_t hsart_snapshot_write(const hsart_tracker_t *tracker, hsart_sink_t sink, void *context)
{
    return hsart_snapshot_encode(tracker, sink, context, NULL);
}

hsart_status_t hsart_snapshot_read(hsart_tracker_t *tracker, hsart_source_t source, void *context, size_t length)
{
    return hsart_snapshot_decode(tracker, source, context, length, 1);
}

hsart_status_t hsart_snapshot_save(const hsart_tracker_t *tracker, uint8_t *out, size_t out_len, size_t *written)
{
    hsart_memory_span_t span;
    size_t size = 0;
    hsart_status_t status = hsart_snapshot_size(tracker, &size);
    if (status != HSART_OK) {
        return status;
    }
    if (out == NULL || written == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (out_len < size) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    span.out = out;
    span.in = NULL;
    status = hsart_snapshot_encode(tracker, hsart_memory_sink, &span, NULL);
    if (status == HSART_OK) {
        *written = size;
    }
    return status;
}

/* What the header and the embedded memory say, checked. */
typedef struct header {
    uint32_t version, memory, section, frame, length, history, follow;
    uint32_t dim, count, narrow; /* of the embedded memory; narrow: its weight format is 8-bit */
    size_t end; /* header + memory + section: where the CRC is */
} header_t;

/* The header and the CRC over everything before it (snapshot.h's order). */
HSART_NOINLINE static hsart_status_t read_header(hsart_persist_source_t source, void *context, size_t length, header_t *h)
{
    uint8_t bytes[HSART_SNAPSHOT_HEADER_LENGTH];
    hsart_status_t status;
    uint32_t crc = 0;
    size_t i, n;
    if (length < HSART_SNAPSHOT_HEADER_LENGTH + CRC_BYTES) {
        return HSART_ERR_TRUNCATED;
    }
    if ((status = source(context, 0, bytes, sizeof bytes)) != HSART_OK) {
        return status;
    }
    if (!hsart_magic_is(bytes)) {
        return HSART_ERR_BAD_MAGIC;
    }
    h->version = hsart_le16_get(bytes + 4);
    if (h->version != HSART_SNAPSHOT_VERSION && h->version != 2u) {
        return HSART_ERR_UNSUPPORTED_VERSION;
    }
    if (hsart_le16_get(bytes + 6) != HSART_SNAPSHOT_HEADER_LENGTH) {
        return HSART_ERR_HEADER_LENGTH;
    }
    h->memory = hsart_le32_get(bytes + 8);
    h->section = hsart_le32_get(bytes + 12);
    h->frame = hsart_le32_get(bytes + 16);
    h->length = hsart_le32_get(bytes + 20);
    h->history = hsart_le32_get(bytes + 24);
    h->follow = hsart_le32_get(bytes + 28);
    /* The lengths are u32: their sum fits 64 bits. */
    if ((uint64_t)HSART_SNAPSHOT_HEADER_LENGTH + h->memory + h->section + CRC_BYTES > SIZE_MAX) {
        return HSART_ERR_CORRUPT;
    }
    h->end = (size_t)HSART_SNAPSHOT_HEADER_LENGTH + h->memory + h->section;
    if (length < h->end + CRC_BYTES) {
        return HSART_ERR_TRUNCATED;
    }
    if (length > h->end + CRC_BYTES) {
        return HSART_ERR_CORRUPT;
    }
    /* Every byte once for the CRC, through the header's buffer (the stack is the journal's budget too). */
    for (i = 0; i < h->end && status == HSART_OK; i += n) {
        n = h->end - i < sizeof bytes ? h->end - i : sizeof bytes;
        status = source(context, i, bytes, n);
        crc = hsart_crc32(crc, bytes, n);
    }
    if (status == HSART_OK) {
        status = source(context, h->end, bytes, CRC_BYTES);
    }
    if (status != HSART_OK) {
        return status;
    }
    if (crc != hsart_le32_get(bytes)) {
        return HSART_ERR_CRC_MISMATCH;
    }
    /* follow: none (0), or a best frame + 1, the best frame before the previous frame (read_section checks it
     * against the kept frames). */
    if ((h->follow != 0 && h->follow >= h->frame) || h->length == 0 || h->length > HSART_SEQ_MAX_LENGTH ||
        h->history == 0 || h->memory < HSART_PERSIST_HEADER_LENGTH) {
        return HSART_ERR_CORRUPT;
    }
    return HSART_OK;
}

/* The embedded memory blob, checked in full (load 0) or loaded into dest; then its dim and count. */
static hsart_status_t read_memory(hsart_persist_source_t source, void *context, header_t *h, hsart_art_t *dest,
                                  int load)
{
    uint8_t field[6];
    hsart_offset_stream_t inner;
    hsart_status_t status;
    inner.sink = NULL;
    inner.source = source;
    inner.context = context;
    inner.offset = HSART_SNAPSHOT_HEADER_LENGTH;
    inner.crc = 0;
    status = hsart_persist_decode(dest, hsart_offset_source, &inner, h->memory, load);
    /* persist.h's layout, checked by the decode: dim at 8, the weight format at 22, count at 24. */
    if (status == HSART_OK && (status = source(context, HSART_SNAPSHOT_HEADER_LENGTH + 8u, field, 4)) == HSART_OK) {
        h->dim = hsart_le32_get(field);
        status = source(context, HSART_SNAPSHOT_HEADER_LENGTH + 22u, field, 6);
        h->narrow = hsart_le16_get(field) != 0u;
        h->count = hsart_le32_get(field + 2);
    }
    return status;
}

static int frame_or_none_before(uint32_t f, uint32_t frame)
{
    return f == HSART_LOOP_NO_FRAME || f < frame;
}

/* A decision as put_decision wrote it, checked against the frames (camera) and the count; 1 when valid. */
static int read_decision(hsart_reader_t *r, const header_t *h, hsart_tracker_decision_t *d)
{
    uint32_t f[DECISION_FIELDS], i;
    for (i = 0; i < DECISION_FIELDS; i++) {
        f[i] = hsart_reader_u32(r);
    }
    memset(d, 0, sizeof *d);
    d->cell = (int32_t)f[0];
    d->is_new = (uint8_t)f[1];
    d->learned = (uint8_t)f[2];
    d->match_q = (uint16_t)f[3];
    d->candidate.candidate = f[4] != 0;
    d->candidate.candidate_frame = f[5];
    d->candidate.candidate_score = (uint16_t)f[6];
    d->candidate.loop = f[7] != 0;
    d->candidate.matched_frame = f[8];
    d->candidate.score = (uint16_t)f[9];
    d->sequence.best_frame = f[10];
    d->sequence.best_score = (int32_t)f[11];
    d->sequence.sequence_score = (int32_t)f[12];
    d->sequence.candidates = f[13];
    d->sequence.loop = f[14] != 0;
    d->sequence.matched_frame = f[15];
    d->trajectory_match = f[16];
    d->recognised = f[17];
    d->follow_match = f[18];
    d->followed = f[19];
    return (d->cell == HSART_ART_NO_CELL || (d->cell >= 0 && (uint32_t)d->cell < h->count)) && f[1] <= 1u &&
           f[2] <= 1u && f[3] <= 65535u && f[4] <= 1u && frame_or_none_before(f[5], h->frame) && f[6] <= 65535u &&
           f[7] <= 1u && frame_or_none_before(f[8], h->frame) && f[9] <= 65535u &&
           frame_or_none_before(f[10], h->frame) && f[13] <= h->history && f[14] <= 1u &&
           frame_or_none_before(f[15], h->frame) && f[16] <= 65535u && f[17] <= h->length && f[18] <= 65535u &&
           f[19] <= 1u && f[20] == 0u;
}

/* The hold's part of a version-3 section (snapshot.h), after the history; 1 when valid. */
static int read_hold(hsart_reader_t *r, const header_t *h, uint32_t presented, hsart_tracker_t *apply)
{
    const uint32_t frames = hsart_reader_u32(r), mean = hsart_reader_u32(r), held = hsart_reader_u32(r);
    const uint32_t kept = min32(presented, h->history);
    hsart_tracker_decision_t last;
    uint32_t i, previous = 0;
    /* held: the frames since the last kept one, all of them held (presented <= frame, read_section). */
    int ok = frames <= presented && frames <= HSART_TRACKER_HOLD_WINDOW + 1u && mean <= (1u << 30) &&
             held <= h->frame - presented && (held == 0 || frames > 0);
    if (apply != NULL) {
        apply->hold_frames = frames;
        apply->hold_mean = mean;
        apply->held_frames = held;
    }
    for (i = 0; frames > 0 && i < h->dim && ok && r->status == HSART_OK; i++) {
        const uint16_t v = hsart_reader_u16(r);
        ok &= !h->narrow || v <= 255u;
        if (apply != NULL && h->narrow) {
            ((uint8_t *)(void *)apply->reference)[i] = (uint8_t)v;
        } else if (apply != NULL) {
            apply->reference[i] = v;
        }
    }
    for (i = 0; i < kept && ok && r->status == HSART_OK; i++) { /* kept frames presented - kept .. , increasing */
        const uint32_t k = presented - kept + i, camera = hsart_reader_u32(r);
        ok &= camera >= k && camera < h->frame && (i == 0 || camera > previous);
        previous = camera;
        if (apply != NULL) {
            apply->camera[k % h->history] = camera;
        }
    }
    ok &= read_decision(r, h, &last) || presented == 0; /* before any kept frame: the zeroed decision, unused */
    if (apply != NULL && ok) {
        /* The last kept frame's own number, as put_decision left it out. */
        last.frame = last.candidate.frame = last.sequence.frame = kept > 0 ? previous : 0u;
        apply->last = presented > 0 ? last : apply->last;
    }
    return ok;
}

/*
 * Read the tracker section; check every field (apply NULL), or write it
 * into a tracker already checked (apply not NULL). 1 when it is valid.
 */
static int read_section(hsart_persist_source_t source, void *context, const header_t *h, hsart_tracker_t *apply)
{
    hsart_reader_t r;
    uint32_t presented, last, chain_length, chain_head, start, next, seen, cells_seen, rows, kept, i, j;
    int ok = 1;
    hsart_reader_start(&r, source, context, h->end - h->section, h->end);
    /* The layers' frames are the kept ones (version 3); in version 2 every frame was kept. */
    presented = h->version == 2u ? h->frame : hsart_reader_u32(&r);
    last = hsart_reader_u32(&r);
    chain_length = hsart_reader_u32(&r);
    chain_head = hsart_reader_u32(&r);
    ok &= presented <= h->frame && (h->follow == 0 || h->follow < presented) &&
          frame_or_none_before(last, presented) && chain_length <= HSART_LOOP_MAX_CONSISTENCY &&
          chain_head < HSART_LOOP_MAX_CONSISTENCY;
    if (apply != NULL) {
        apply->kept = presented;
        apply->candidate.last_frame = last;
        apply->candidate.chain_length = chain_length;
        apply->candidate.chain_head = chain_head;
    }
    for (i = 0; i < HSART_LOOP_MAX_CONSISTENCY; i++) {
        hsart_loop_candidate_t c;
        c.frame = hsart_reader_u32(&r);
        c.matched = hsart_reader_u32(&r);
        c.score = hsart_reader_u16(&r);
        ok &= hsart_reader_u16(&r) == 0;
        if (apply != NULL) {
            apply->candidate.chain[i] = c;
        }
    }
    for (j = 0; j < h->count; j++) {
        hsart_loop_cell_t c;
        c.run_first = hsart_reader_u32(&r);
        c.run_last = hsart_reader_u32(&r);
        c.old_first = hsart_reader_u32(&r);
        c.old_last = hsart_reader_u32(&r);
        ok &= frame_or_none_before(c.run_first, presented) && frame_or_none_before(c.run_last, presented) &&
              frame_or_none_before(c.old_first, presented) && frame_or_none_before(c.old_last, presented);
        if (apply != NULL) {
            apply->candidate.cells[j] = c;
        }
    }
    start = hsart_reader_u32(&r);
    next = hsart_reader_u32(&r);
    seen = hsart_reader_u32(&r);
    cells_seen = hsart_reader_u32(&r);
    /* seen frames were start .. next - 1, the last of them the tracker's previous frame. */
    ok &= cells_seen <= h->count && (seen == 0 || (next == presented && next > start && seen == next - start));
    rows = min32(seen, h->length);
    kept = min32(seen, h->history);
    if (apply != NULL) {
        hsart_seq_t *seq = &apply->sequence;
        seq->start = start;
        seq->next = next;
        seq->seen = seen;
        seq->cells_seen = cells_seen;
        for (i = 0; i < h->length; i++) {
            seq->scored[i] = 0; /* rows of frames before start read as absent */
        }
    }
    for (i = 0; i < rows && ok && r.status == HSART_OK; i++) {
        const uint32_t scored = hsart_reader_u32(&r), slot = (next - 1u - i) % h->length;
        ok &= scored <= h->count;
        if (apply != NULL) {
            apply->sequence.scored[slot] = scored;
        }
        for (j = 0; j < scored && ok && r.status == HSART_OK; j++) {
            const int16_t z = (int16_t)hsart_reader_u16(&r);
            if (apply != NULL) {
                apply->sequence.rows[(size_t)slot * apply->sequence.capacity + j] = z;
            }
        }
        if (apply != NULL && ok && scored <= apply->sequence.capacity) { /* the cells the row did not score: 0 (seq.c) */
            memset(apply->sequence.rows + (size_t)slot * apply->sequence.capacity + scored, 0,
                   (size_t)(apply->sequence.capacity - scored) * sizeof(int16_t));
        }
    }
    for (j = 0; j < cells_seen && ok && r.status == HSART_OK; j++) {
        const int32_t mean = (int32_t)hsart_reader_u32(&r);
        const uint32_t frames = hsart_reader_u32(&r);
        ok &= mean >= -MAX_MEAN && mean <= MAX_MEAN && frames <= HSART_SEQ_MAX_CELL_MEAN_WINDOW;
        if (apply != NULL) {
            apply->sequence.cell_means[j].mean = mean;
            apply->sequence.cell_means[j].frames = frames;
        }
    }
    for (i = 0; i < kept && ok && r.status == HSART_OK; i++) {
        const uint32_t cell = hsart_reader_u32(&r);
        ok &= cell < h->count;
        if (apply != NULL) {
            hsart_seq_history_set(&apply->sequence, (next - kept + i) % apply->sequence.history_frames, cell);
        }
    }
    if (h->version == 2u) {
        if (apply != NULL) { /* every frame was kept: camera frame k is kept frame k; no reference yet */
            for (i = 0; i < min32(presented, h->history); i++) {
                const uint32_t k = presented - 1u - i;
                apply->camera[k % h->history] = k;
            }
        }
    } else if (ok) {
        ok &= read_hold(&r, h, presented, apply);
    }
    return ok && r.status == HSART_OK && hsart_reader_offset(&r) == h->end;
}

hsart_status_t hsart_snapshot_decode(hsart_tracker_t *tracker, hsart_persist_source_t source, void *context,
                                     size_t length, int load)
{
    uint8_t start[6];
    header_t h;
    hsart_status_t status = check_tracker(tracker);
    if (status == HSART_OK && source == NULL) {
        status = HSART_ERR_NULL_POINTER;
    }
    if (status != HSART_OK) {
        return status;
    }
    if (length >= sizeof start && (status = source(context, 0, start, sizeof start)) != HSART_OK) {
        return status;
    }
    if (length >= sizeof start && hsart_magic_is(start) && hsart_le16_get(start + 4) == 1u) {
        /* Version 1: the memory only; frames, candidates and sequences start again. */
        status = hsart_persist_decode(&tracker->memory, source, context, length, 0);
        if (status != HSART_OK || !load) {
            return status; /* nothing changed */
        }
        status = hsart_persist_decode(&tracker->memory, source, context, length, 1);
        if (status != HSART_OK) {
            (void)hsart_tracker_reset(tracker); /* the second read differed: empty, never half-loaded */
            return status;
        }
        return hsart_tracker_restart(tracker);
    }
    status = read_header(source, context, length, &h);
    if (status == HSART_OK) {
        status = read_memory(source, context, &h, NULL, 0);
    }
    if (status != HSART_OK) {
        return status;
    }
    if (!read_section(source, context, &h, NULL)) {
        return HSART_ERR_CORRUPT;
    }
    if (h.dim != tracker->memory.config.dim) {
        return HSART_ERR_DIMENSION;
    }
    if (h.narrow != (uint32_t)hsart_art_is_narrow(&tracker->memory.config)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    if (h.count > tracker->memory.config.capacity || h.history != tracker->sequence.history_frames) {
        return HSART_ERR_CAPACITY;
    }
    if (h.length != tracker->sequence.config.length) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (tracker->memory.map != NULL) {
        return HSART_ERR_MAP; /* the arena holds only the cells learned after the map (map.h) */
    }
    if (!load) {
        return HSART_OK;
    }
    /* Everything is checked: from here on only a failing read can fail. */
    status = read_memory(source, context, &h, &tracker->memory, 1);
    if (status == HSART_OK) {
        status = hsart_tracker_restart(tracker);
    }
    if (status == HSART_OK && !read_section(source, context, &h, tracker)) {
        status = HSART_ERR_FLASH; /* the second read differed from the first */
    }
    if (status != HSART_OK) {
        (void)hsart_tracker_reset(tracker); /* empty, never half-loaded */
        return status;
    }
    tracker->frame = h.frame;
    tracker->follow = h.follow;
    return status;
}

hsart_status_t hsart_snapshot_load(hsart_tracker_t *tracker, const uint8_t *data, size_t length)
{
    hsart_memory_span_t span;
    hsart_status_t status = check_tracker(tracker);
    if (status != HSART_OK) {
        return status;
    }
    if (data == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    span.out = NULL;
    span.in = data;
    return hsart_snapshot_decode(tracker, hsart_memory_source, &span, length, 1);
}

hsart_status_t hsart_snapshot_peek(const uint8_t *data, size_t length, hsart_art_config_t *memory, uint32_t *count,
                                   uint32_t *sequence_length, uint32_t *history)
{
    hsart_memory_span_t span;
    header_t h;
    hsart_status_t status;
    if (data == NULL || memory == NULL || count == NULL || sequence_length == NULL || history == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (length >= 6 && hsart_magic_is(data) && hsart_le16_get(data + 4) == 1u) {
        status = hsart_persist_check(data, length); /* version 1: a memory, no sequences */
        if (status == HSART_OK) {
            status = hsart_persist_peek(data, length, memory, count);
            *sequence_length = *history = 0;
        }
        return status;
    }
    span.out = NULL;
    span.in = data;
    status = read_header(hsart_memory_source, &span, length, &h);
    if (status == HSART_OK) {
        status = read_memory(hsart_memory_source, &span, &h, NULL, 0);
    }
    if (status == HSART_OK && !read_section(hsart_memory_source, &span, &h, NULL)) {
        status = HSART_ERR_CORRUPT;
    }
    if (status == HSART_OK) {
        status = hsart_persist_peek(data + HSART_SNAPSHOT_HEADER_LENGTH, h.memory, memory, count);
        *sequence_length = h.length;
        *history = h.history;
    }
    return status;
}
