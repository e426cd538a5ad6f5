/* A bounded working memory over a tracker (include/hsart/wm.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/persist.h"
#include "art_internal.h"
#include "hsart/wm.h"
#include "persist_internal.h"
#include "seq_internal.h"
#include "tracker_internal.h"

#define MAX_RETRIEVE 64u
#define RECORD_HEADER 40u /* id, activations, first and last frame, the candidate's runs (4), the cell's mean
                            * match (i32, Q16) and its frames (u32): 4 bytes each */
#define CRC_BYTES 4u

hsart_wm_config_t hsart_wm_config_default(void)
{
    hsart_wm_config_t c;
    c.retrieve = 16;
    c.anchors = 0;
    return c;
}

/* The arena after the tracker's: words of each buffer, in order. */
typedef struct layout {
    size_t tracker, ids, touched, dirty, frame_ids, record, total, record_bytes;
} layout_t;

static hsart_status_t plan(const hsart_tracker_config_t *t, layout_t *l)
{
    hsart_tracker_layout_t tl;
    hsart_status_t status = hsart_tracker_plan(t, &tl);
    size_t slots, words[5], i;
    if (status != HSART_OK) {
        return status;
    }
    slots = tl.cells_len;
    l->record_bytes = RECORD_HEADER + hsart_art_cell_bytes(&tl.memory) + CRC_BYTES;
    l->tracker = tl.total;
    /* ids, touched: a word a slot; dirty: a byte a slot; frame ids: a word a frame; one record. */
    words[0] = slots;
    words[1] = slots;
    words[2] = (slots + 3u) / 4u;
    words[3] = t->history;
    words[4] = (l->record_bytes + 3u) / 4u;
    l->total = tl.total;
    for (i = 0; i < 5; i++) {
        if (l->total > SIZE_MAX / 4u - words[i]) {
            return HSART_ERR_SIZE_OVERFLOW;
        }
        l->total += words[i];
    }
    l->ids = l->tracker;
    l->touched = l->ids + words[0];
    l->dirty = l->touched + words[1];
    l->frame_ids = l->dirty + words[2];
    l->record = l->frame_ids + words[3];
    return HSART_OK;
}

hsart_status_t hsart_wm_record_bytes(const hsart_tracker_config_t *tracker, size_t *bytes)
{
    layout_t l;
    hsart_status_t status;
    if (tracker == NULL || bytes == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = plan(tracker, &l);
    if (status == HSART_OK) {
        *bytes = l.record_bytes;
    }
    return status;
}

hsart_status_t hsart_wm_arena_words(const hsart_tracker_config_t *tracker, size_t *words)
{
    layout_t l;
    hsart_status_t status;
    if (tracker == NULL || words == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = plan(tracker, &l);
    if (status == HSART_OK) {
        *words = l.total;
    }
    return status;
}

hsart_status_t hsart_wm_init(hsart_wm_t *wm, const hsart_tracker_config_t *tracker, const hsart_wm_config_t *config,
                             const hsart_cell_store_t *store, uint32_t *arena, size_t arena_words)
{
    layout_t l;
    hsart_wm_config_t c;
    hsart_status_t status;
    uint32_t slots, i;
    if (wm == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(wm, 0, sizeof *wm);
    if (tracker == NULL || config == NULL || store == NULL || arena == NULL || store->write == NULL ||
        store->read == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    c = *config;
    if (tracker->learn != 1u || c.retrieve == 0 || c.retrieve > MAX_RETRIEVE) {
        return HSART_ERR_LOOP_CONFIG;
    }
    slots = tracker->memory.capacity;
    if (c.anchors == 0) {
        c.anchors = slots / 2u > 0 ? slots / 2u : 1u;
    }
    /* The anchors, this frame's cell and its neighbours, and the free slot must fit; slot numbers fit the
     * history's 16-bit entries with room for the mark of a cell in the store. */
    if (slots >= 65536u || store->capacity == 0 || store->capacity > (uint32_t)INT32_MAX || c.anchors > slots ||
        slots - c.anchors < c.retrieve + 2u) {
        return HSART_ERR_CAPACITY;
    }
    status = plan(tracker, &l);
    if (status != HSART_OK) {
        return status;
    }
    if (arena_words < l.total) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    status = hsart_tracker_init(&wm->tracker, tracker, arena, l.tracker);
    if (status != HSART_OK) {
        memset(wm, 0, sizeof *wm);
        return status;
    }
    wm->tracker.sequence.score_candidates = hsart_seq_scores_away; /* the terms of frames away imputed */
    wm->config = c;
    wm->store = *store;
    wm->ids = arena + l.ids;
    wm->touched = arena + l.touched;
    wm->dirty = (uint8_t *)(void *)(arena + l.dirty);
    wm->frame_ids = arena + l.frame_ids;
    wm->record = (uint8_t *)(void *)(arena + l.record);
    for (i = 0; i < tracker->history; i++) {
        wm->frame_ids[i] = HSART_WM_NO_ID;
    }
    wm->anchor_step = 1;
    wm->initialized = HSART_WM_INITIALIZED;
    return HSART_OK;
}

static int is_anchor(const hsart_wm_t *wm, uint32_t id)
{
    return (id & (wm->anchor_step - 1u)) == 0u;
}

static uint8_t *slot_weights(const hsart_wm_t *wm, uint32_t slot)
{
    return (uint8_t *)(void *)wm->tracker.memory.weights + (size_t)slot * hsart_art_cell_bytes(&wm->tracker.memory.config);
}

/* Every history entry of slot `from` becomes `to` (hsart_seq_away_mark: the cell left). */
static void relabel(hsart_wm_t *wm, uint32_t from, uint32_t to)
{
    hsart_seq_t *seq = &wm->tracker.sequence;
    uint32_t h;
    for (h = 0; h < seq->history_frames; h++) {
        if (hsart_seq_history_get(seq, h) == from) {
            hsart_seq_history_set(seq, h, to);
        }
    }
}

/* The slot's cell as a record in wm->record: little-endian fields, the weights, a CRC-32 of all before it. */
static size_t encode(const hsart_wm_t *wm, uint32_t slot)
{
    const hsart_tracker_t *t = &wm->tracker;
    const hsart_cell_t *cell = &t->memory.cells[slot];
    const hsart_loop_cell_t *runs = &t->candidate.cells[slot];
    const size_t n = hsart_art_cell_bytes(&t->memory.config);
    const uint8_t *w = slot_weights(wm, slot);
    uint8_t *r = wm->record;
    size_t i;
    hsart_le32_put(r, wm->ids[slot]);
    hsart_le32_put(r + 4, cell->activations);
    hsart_le32_put(r + 8, cell->first_frame);
    hsart_le32_put(r + 12, cell->last_frame);
    hsart_le32_put(r + 16, runs->run_first);
    hsart_le32_put(r + 20, runs->run_last);
    hsart_le32_put(r + 24, runs->old_first);
    hsart_le32_put(r + 28, runs->old_last);
    /* A cell the centring has not set up (none is without centring) has an empty mean: its buffer entry
     * was never written. */
    hsart_le32_put(r + 32, slot < t->sequence.cells_seen ? (uint32_t)t->sequence.cell_means[slot].mean : 0u);
    hsart_le32_put(r + 36, slot < t->sequence.cells_seen ? t->sequence.cell_means[slot].frames : 0u);
    if (hsart_art_is_narrow(&t->memory.config)) {
        memcpy(r + RECORD_HEADER, w, n);
    } else {
        const uint16_t *w16 = (const uint16_t *)(const void *)w;
        for (i = 0; i < n / 2u; i++) {
            hsart_le16_put(r + RECORD_HEADER + 2u * i, w16[i]);
        }
    }
    hsart_le32_put(r + RECORD_HEADER + n, hsart_crc32(0, r, RECORD_HEADER + n));
    return RECORD_HEADER + n + CRC_BYTES;
}

/* Copy slot `from` into slot `to` (to < from): weights, metadata, runs, matches, mean, bookkeeping. */
static void move_slot(hsart_wm_t *wm, uint32_t from, uint32_t to)
{
    hsart_tracker_t *t = &wm->tracker;
    hsart_seq_t *seq = &t->sequence;
    uint32_t r;
    memcpy(slot_weights(wm, to), slot_weights(wm, from), hsart_art_cell_bytes(&t->memory.config));
    t->memory.cells[to] = t->memory.cells[from];
    t->candidate.cells[to] = t->candidate.cells[from];
    seq->cell_means[to] = seq->cell_means[from];
    for (r = 0; r < seq->config.length; r++) {
        seq->rows[(size_t)r * seq->capacity + to] = seq->rows[(size_t)r * seq->capacity + from];
    }
    relabel(wm, from, to);
    wm->ids[to] = wm->ids[from];
    wm->touched[to] = wm->touched[from];
    wm->dirty[to] = wm->dirty[from];
}

/* The least recently touched slot that may leave (not an anchor, not touched at frame `now`), or count. */
static uint32_t victim(const hsart_wm_t *wm, uint32_t now)
{
    const uint32_t count = wm->tracker.memory.count;
    uint32_t s, best = count;
    for (s = 0; s < count; s++) {
        /* A cell whose id the store cannot take (a full store) never leaves. */
        if (wm->touched[s] != now && !is_anchor(wm, wm->ids[s]) && wm->ids[s] < wm->store.capacity &&
            (best == count || wm->touched[s] < wm->touched[best])) {
            best = s;
        }
    }
    return best;
}

/* Free one slot: the victim's cell to the store (when it changed), the last slot moved into its place. */
static hsart_status_t evict(hsart_wm_t *wm, uint32_t now)
{
    hsart_art_t *memory = &wm->tracker.memory;
    hsart_seq_t *seq = &wm->tracker.sequence;
    const uint32_t s = victim(wm, now), last = memory->count - 1u;
    uint32_t r;
    if (s == memory->count) {
        return HSART_ERR_CAPACITY; /* not reached: init leaves room beyond the anchors and the neighbours */
    }
    if (wm->dirty[s]) {
        const size_t n = encode(wm, s);
        if (wm->store.write(wm->store.context, wm->ids[s], wm->record, n) != 0) {
            return HSART_ERR_FLASH;
        }
        wm->writes++;
    }
    relabel(wm, s, hsart_seq_away_mark(&wm->tracker.sequence));
    if (s != last) {
        move_slot(wm, last, s);
    }
    memory->count = last;
    if (wm->tracker.sequence.cells_seen > last) {
        wm->tracker.sequence.cells_seen = last; /* the last slot's mean is set up again when it is reused */
    }
    for (r = 0; r < seq->config.length; r++) {
        /* The freed slot matched no earlier frame, as a slot never used: its next cell's sequences start at 0. */
        seq->rows[(size_t)r * seq->capacity + last] = 0;
    }
    return HSART_OK;
}

/* Bring cell `id` back from the store into slot count (free), as it was when it left. */
static hsart_status_t retrieve(hsart_wm_t *wm, uint32_t id, uint32_t now)
{
    hsart_tracker_t *t = &wm->tracker;
    hsart_seq_t *seq = &t->sequence;
    const uint32_t slot = t->memory.count;
    const size_t n = hsart_art_cell_bytes(&t->memory.config), bytes = RECORD_HEADER + n + CRC_BYTES;
    const uint8_t *r = wm->record;
    hsart_cell_t *cell = &t->memory.cells[slot];
    uint8_t *w = slot_weights(wm, slot);
    uint32_t h;
    size_t i;
    if (wm->store.read(wm->store.context, id, wm->record, bytes) != 0) {
        return HSART_ERR_FLASH;
    }
    wm->reads++;
    if (hsart_le32_get(r + RECORD_HEADER + n) != hsart_crc32(0, r, RECORD_HEADER + n)) {
        return HSART_ERR_CRC_MISMATCH;
    }
    if (hsart_le32_get(r) != id || hsart_le32_get(r + 8) > hsart_le32_get(r + 12) ||
        hsart_le32_get(r + 12) >= t->memory.frames || hsart_le32_get(r + 4) == 0 ||
        hsart_le32_get(r + 36) > seq->config.cell_mean_window ||
        (int32_t)hsart_le32_get(r + 32) > HSART_SEQ_CELL_MEAN_MAX ||
        (int32_t)hsart_le32_get(r + 32) < -HSART_SEQ_CELL_MEAN_MAX) {
        return HSART_ERR_CORRUPT; /* another cell's record, frames this memory has not seen, a mean out of range */
    }
    if (hsart_art_is_narrow(&t->memory.config)) {
        memcpy(w, r + RECORD_HEADER, n);
    } else {
        for (i = 0; i < n / 2u; i++) {
            ((uint16_t *)(void *)w)[i] = hsart_le16_get(r + RECORD_HEADER + 2u * i);
        }
    }
    cell->weight_sum = hsart_art_weight_sum(&t->memory.config, w);
    cell->activations = hsart_le32_get(r + 4);
    cell->first_frame = hsart_le32_get(r + 8);
    cell->last_frame = hsart_le32_get(r + 12);
    t->candidate.cells[slot].run_first = hsart_le32_get(r + 16);
    t->candidate.cells[slot].run_last = hsart_le32_get(r + 20);
    t->candidate.cells[slot].old_first = hsart_le32_get(r + 24);
    t->candidate.cells[slot].old_last = hsart_le32_get(r + 28);
    /* Its mean as it was last written: a cell that leaves unchanged keeps the mean of its last write. */
    seq->cell_means[slot].mean = (int32_t)hsart_le32_get(r + 32);
    seq->cell_means[slot].frames = hsart_le32_get(r + 36);
    for (h = 0; h < seq->history_frames; h++) { /* the frames filed under it point at it again */
        if (wm->frame_ids[h] == id) {
            hsart_seq_history_set(seq, h, slot);
        }
    }
    t->memory.count = slot + 1u;
    seq->cells_seen = slot + 1u; /* its mean is set up */
    wm->ids[slot] = id;
    wm->touched[slot] = now;
    wm->dirty[slot] = 0;
    return HSART_OK;
}

/* The slot of cell id, or the count when it is away. */
static uint32_t slot_of(const hsart_wm_t *wm, uint32_t id)
{
    uint32_t s;
    for (s = 0; s < wm->tracker.memory.count && wm->ids[s] != id; s++) {
    }
    return s;
}

/* The kept frame of camera frame `camera`, one of the history's (the tracker names no other): the camera
 * frames of the kept frames increase (tracker.h). */
static uint32_t kept_of(const hsart_tracker_t *t, uint32_t camera)
{
    const uint32_t h = t->config.history, newest = t->kept - 1u;
    uint32_t lo = newest >= h - 1u ? newest - (h - 1u) : 0u, hi = newest;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2u;
        if (t->camera[mid % h] < camera) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* The bookkeeping of the frame just decided, then the neighbours back and a free slot (wm.h); the
 * decision's cell becomes its id, which moves do not change. Frames are the kept ones, as the tracker's
 * history numbers them; a held frame was not presented: nothing to do, and its decision, the last kept
 * frame's, already names an id. */
static hsart_status_t after_frame(hsart_wm_t *wm, hsart_tracker_decision_t *d)
{
    hsart_art_t *memory = &wm->tracker.memory;
    const uint32_t h = wm->tracker.sequence.history_frames;
    const uint32_t now = wm->tracker.kept - 1u, ring = now % h; /* the tracker counted this frame */
    hsart_status_t status = HSART_OK;
    uint32_t g, stretch, id, last;
    if (d->held) {
        return HSART_OK;
    }
    wm->frame_ids[ring] = HSART_WM_NO_ID;
    if (d->cell < 0) {
        return HSART_OK;
    }
    if (d->is_new) {
        if (wm->next_id >= wm->store.capacity) {
            status = HSART_ERR_CAPACITY; /* no id left for it in the store: it stays, never to leave */
        }
        wm->ids[d->cell] = wm->next_id++;
        /* Anchors: ids that are multiples of the step, at most config.anchors of them. */
        while ((wm->next_id - 1u) / wm->anchor_step + 1u > wm->config.anchors) {
            wm->anchor_step *= 2u;
        }
    }
    if (d->learned) {
        wm->dirty[d->cell] = 1;
    }
    wm->touched[d->cell] = now;
    g = wm->ids[d->cell];
    wm->frame_ids[ring] = g;
    d->cell = (int32_t)g; /* < 2^31 - 1: hsart_wm_descriptor refuses a frame before next_id gets there */
    wm->tracker.last.cell = d->cell; /* what the frames held after it repeat */
    /* The stretch the robot is on: after a loop, its matched frame's. The frame's own cell may be a new
     * one, or another lap's, while the matched frame's trajectory runs through cells that are away. */
    stretch = g;
    if (d->sequence.loop) {
        const uint32_t matched = wm->frame_ids[kept_of(&wm->tracker, d->sequence.matched_frame) % h];
        stretch = matched != HSART_WM_NO_ID ? matched : g;
    }
    last = stretch + wm->config.retrieve;
    if (last < wm->next_id) {
        /* Those in a slot are touched first, so that making room for the others never evicts one of them. */
        for (id = stretch + 1u; id <= last; id++) {
            const uint32_t s = slot_of(wm, id);
            if (s < memory->count) {
                wm->touched[s] = now;
            }
        }
        for (id = stretch + 1u; status == HSART_OK && id <= last; id++) {
            if (slot_of(wm, id) < memory->count) {
                continue;
            }
            if (memory->count + 1u >= memory->config.capacity) {
                status = evict(wm, now);
            }
            if (status == HSART_OK) {
                status = retrieve(wm, id, now);
            }
        }
    }
    if (memory->count >= memory->config.capacity) {
        const hsart_status_t freed = evict(wm, now);
        status = status == HSART_OK ? freed : status;
    }
    return status;
}

hsart_status_t hsart_wm_descriptor(hsart_wm_t *wm, const uint16_t *descriptor, size_t length,
                                   hsart_tracker_decision_t *decision)
{
    hsart_status_t status;
    if (wm == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (wm->initialized != HSART_WM_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (wm->next_id >= (uint32_t)INT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW; /* ids are the decisions' int32 cells */
    }
    status = hsart_tracker_descriptor(&wm->tracker, descriptor, length, decision);
    return status == HSART_OK ? after_frame(wm, decision) : status;
}

hsart_status_t hsart_wm_frame(hsart_wm_t *wm, const hsart_image_t *image, hsart_tracker_decision_t *decision)
{
    hsart_tracker_t *t;
    hsart_status_t status;
    if (wm == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (wm->initialized != HSART_WM_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    t = &wm->tracker;
    status = hsart_tracker_describe_image(t, image);
    return status == HSART_OK ? hsart_wm_descriptor(wm, t->descriptor, t->memory.config.dim, decision) : status;
}
