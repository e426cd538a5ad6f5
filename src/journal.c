/* Power-loss-safe A/B storage of a snapshot or a memory in flash (include/hsart/journal.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/journal.h"
#include "hsart/persist.h"
#include "hsart/snapshot.h"
#include "persist_internal.h"
#include "stream_internal.h"
#include "tracker_internal.h"

#define RECORD_BYTES 16u /* magic, sequence, blob length, CRC of the first 12 */
#define COMMIT_BYTES 8u  /* commit magic, sequence */
#define CRC_BYTES 4u
#define SLOTS 2u
#define SAVER_INITIALIZED 0x48534A53u /* "HSJS" */

static const uint8_t record_magic[4] = {0x48u, 0x53u, 0x4Au, 0x52u}; /* "HSJR" */
static const uint8_t commit_magic[4] = {0x48u, 0x53u, 0x4Au, 0x43u}; /* "HSJC" */

/* The steps of a save, in order. */
enum phase { CHECK_RECORD, CHECK_COMMIT, CHECK_BLOB, CHECK_CRC, ERASE, PROGRAM, COMMIT, DONE };

/* What a load puts a slot's blob into: a tracker, or a memory. */
typedef struct destination {
    hsart_tracker_t *tracker;
    hsart_art_t *art;
} destination_t;

/* What one slot holds, for a load. */
typedef struct slot {
    int complete;          /* record, commit marker and blob all valid */
    hsart_status_t status; /* of the blob check: OK, or why it does not fit the destination */
    uint32_t sequence;
    uint32_t length; /* blob bytes */
} slot_t;

/* Streams between the codecs and the flash callbacks. */
typedef struct flash_stream {
    const hsart_flash_t *flash;
    uint32_t offset; /* flash address of the blob's byte 0 */
} flash_stream_t;

/* A save's window of the blob, to the saver's buffer. */
typedef struct window_sink {
    uint8_t *buffer; /* buffer[0] is blob byte `from` */
    size_t from;
} window_sink_t;

static hsart_status_t flash_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    const flash_stream_t *s = (const flash_stream_t *)context;
    /* at + n <= the blob length, which fits the slot: no wrap. */
    return s->flash->read(s->flash->context, s->offset + (uint32_t)at, bytes, n) == 0 ? HSART_OK : HSART_ERR_FLASH;
}

static hsart_status_t window_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    const window_sink_t *s = (const window_sink_t *)context;
    memcpy(s->buffer + (at - s->from), bytes, n);
    return HSART_OK;
}

/* The 4 bytes at p equal magic (the core uses no libc beyond memcpy and memset). */
static int is_magic(const uint8_t *p, const uint8_t *magic)
{
    return p[0] == magic[0] && p[1] == magic[1] && p[2] == magic[2] && p[3] == magic[3];
}

/* Serial-number order: a is newer than b (RFC 1982 style, mod 2^32). */
static int newer(uint32_t a, uint32_t b)
{
    uint32_t d = a - b;
    return d != 0 && d < 0x80000000u;
}

static uint32_t unit_of(const hsart_flash_t *flash)
{
    return flash->program_unit > 1u ? flash->program_unit : 1u;
}

/* x rounded up to the unit; x < 2^32 and the callers check the sums. */
static uint32_t align_up(uint32_t x, uint32_t unit)
{
    return (uint32_t)(((uint64_t)x + unit - 1u) / unit * unit);
}

/* The sector size and program unit are usable. */
static int unit_valid(const hsart_flash_t *flash)
{
    const uint32_t u = unit_of(flash);
    return flash->sector_size != 0 && u <= HSART_JOURNAL_MAX_UNIT && (u & (u - 1u)) == 0 &&
           flash->sector_size % u == 0;
}

static hsart_status_t layout_check(const hsart_flash_t *flash)
{
    if (flash == NULL || flash->read == NULL || flash->write == NULL || flash->erase == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!unit_valid(flash) || flash->slot_size == 0 || flash->base % flash->sector_size != 0 ||
        flash->slot_size % flash->sector_size != 0 ||
        (uint64_t)flash->base + (uint64_t)SLOTS * flash->slot_size > 0x100000000u) {
        return HSART_ERR_FLASH_LAYOUT;
    }
    return HSART_OK;
}

static uint32_t slot_address(const hsart_flash_t *flash, uint32_t k)
{
    return flash->base + k * flash->slot_size;
}

/* Offset of the blob within a slot: the record header padded to the unit. */
static uint32_t blob_offset(const hsart_flash_t *flash)
{
    return align_up(RECORD_BYTES, unit_of(flash));
}

/* Offset of the marker's unit; the marker is its last 8 bytes, the last ones a save programs. */
static uint64_t commit_offset(const hsart_flash_t *flash, uint32_t length)
{
    const uint32_t u = unit_of(flash);
    return blob_offset(flash) + ((uint64_t)length + u - 1u) / u * u;
}

/* Bytes a slot image of a blob of length bytes takes: header, blob and marker, each padded to the unit. */
static uint64_t image_bytes(const hsart_flash_t *flash, uint32_t length)
{
    return commit_offset(flash, length) + align_up(COMMIT_BYTES, unit_of(flash));
}

static uint32_t marker_offset(const hsart_flash_t *flash, uint32_t length)
{
    return (uint32_t)(image_bytes(flash, length) - COMMIT_BYTES);
}

/* A blob of length bytes fits a slot of this flash. */
static int fits(const hsart_flash_t *flash, uint64_t length)
{
    return length <= UINT32_MAX && length >= CRC_BYTES && image_bytes(flash, (uint32_t)length) <= flash->slot_size;
}

hsart_status_t hsart_journal_slot_size(const hsart_flash_t *flash, size_t blob_size, uint32_t *slot_size)
{
    uint64_t bytes;
    if (flash == NULL || slot_size == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!unit_valid(flash)) {
        return HSART_ERR_FLASH_LAYOUT;
    }
    if (blob_size > UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    bytes = image_bytes(flash, (uint32_t)blob_size);
    bytes = (bytes + flash->sector_size - 1u) / flash->sector_size * flash->sector_size;
    if (bytes > UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    *slot_size = (uint32_t)bytes;
    return HSART_OK;
}

/* --- Loading ------------------------------------------------------------- */

/* Check (load 0) or load the blob that source reads into the destination, or only check it (dest NULL). */
static hsart_status_t decode(const destination_t *dest, flash_stream_t *stream, uint32_t length, int load)
{
    if (dest != NULL && dest->tracker != NULL) {
        return hsart_snapshot_decode(dest->tracker, flash_source, stream, length, load);
    }
    return hsart_persist_decode(dest != NULL ? dest->art : NULL, flash_source, stream, length, load);
}

/* A valid blob that the destination cannot take (a load's status, not a damaged slot). */
static int valid_but_unfit(hsart_status_t status)
{
    return status == HSART_ERR_DIMENSION || status == HSART_ERR_CAPACITY || status == HSART_ERR_LOOP_CONFIG ||
           status == HSART_ERR_UNSUPPORTED_VERSION || status == HSART_ERR_WEIGHT_BITS || status == HSART_ERR_MAP;
}

/*
 * Read slot k: record header, commit marker and a full check of the blob
 * and of its fit into the destination (which is not changed). Only a
 * failing read is an error; a torn or corrupt slot is just not complete.
 */
static hsart_status_t slot_probe(const hsart_flash_t *flash, uint32_t k, const destination_t *dest, slot_t *slot)
{
    uint8_t record[RECORD_BYTES], commit[COMMIT_BYTES];
    const uint32_t at = slot_address(flash, k);
    flash_stream_t stream;
    hsart_status_t status;

    memset(slot, 0, sizeof *slot);
    if (flash->read(flash->context, at, record, sizeof record) != 0) {
        return HSART_ERR_FLASH;
    }
    slot->sequence = hsart_le32_get(record + 4);
    slot->length = hsart_le32_get(record + 8);
    if (!is_magic(record, record_magic) || hsart_le32_get(record + 12) != hsart_crc32(0, record, 12) ||
        !fits(flash, slot->length)) {
        return HSART_OK;
    }
    if (flash->read(flash->context, at + marker_offset(flash, slot->length), commit, sizeof commit) != 0) {
        return HSART_ERR_FLASH;
    }
    if (!is_magic(commit, commit_magic) || hsart_le32_get(commit + 4) != slot->sequence) {
        return HSART_OK;
    }
    stream.flash = flash;
    stream.offset = at + blob_offset(flash);
    status = decode(dest, &stream, slot->length, 0);
    if (status == HSART_ERR_FLASH) {
        return status;
    }
    slot->complete = status == HSART_OK || valid_but_unfit(status);
    slot->status = status;
    return HSART_OK;
}

static hsart_status_t journal_load(const hsart_flash_t *flash, const destination_t *dest, uint32_t *sequence)
{
    slot_t slots[SLOTS];
    flash_stream_t stream;
    uint32_t k;
    int newest = -1;
    hsart_status_t status = layout_check(flash);

    for (k = 0; k < SLOTS && status == HSART_OK; k++) {
        status = slot_probe(flash, k, dest, &slots[k]);
        if (status == HSART_OK && slots[k].complete &&
            (newest < 0 || newer(slots[k].sequence, slots[newest].sequence))) {
            newest = (int)k;
        }
    }
    if (status != HSART_OK) {
        return status;
    }
    if (newest < 0) {
        return HSART_ERR_NO_SNAPSHOT;
    }
    if (slots[newest].status != HSART_OK) {
        return slots[newest].status;
    }
    stream.flash = flash;
    stream.offset = slot_address(flash, (uint32_t)newest) + blob_offset(flash);
    status = decode(dest, &stream, slots[newest].length, 1);
    if (status == HSART_OK && sequence != NULL) {
        *sequence = slots[newest].sequence;
    }
    return status;
}

hsart_status_t hsart_journal_load(const hsart_flash_t *flash, hsart_art_t *art, uint32_t *sequence)
{
    destination_t dest;
    hsart_status_t status = hsart_art_check(art);
    if (status != HSART_OK) {
        return status;
    }
    dest.tracker = NULL;
    dest.art = art;
    return journal_load(flash, &dest, sequence);
}

hsart_status_t hsart_journal_load_tracker(const hsart_flash_t *flash, hsart_tracker_t *tracker, uint32_t *sequence)
{
    destination_t dest;
    if (tracker == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (tracker->initialized != HSART_TRACKER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    dest.tracker = tracker;
    dest.art = NULL;
    return journal_load(flash, &dest, sequence);
}

/* --- Saving, step by step -------------------------------------------------- */

static hsart_status_t begin(hsart_journal_saver_t *saver, const hsart_flash_t *flash, const hsart_art_t *art,
                            const hsart_tracker_t *tracker, size_t blob, size_t inner)
{
    hsart_status_t status = layout_check(flash);
    if (status != HSART_OK) {
        return status;
    }
    if (art == NULL) {
        return HSART_ERR_NULL_POINTER; /* not reached: the size queries refused it */
    }
    if (!fits(flash, blob)) {
        return blob > UINT32_MAX ? HSART_ERR_SIZE_OVERFLOW : HSART_ERR_BUFFER_TOO_SMALL;
    }
    memset(saver, 0, sizeof *saver);
    saver->flash = flash;
    saver->art = art;
    saver->tracker = tracker;
    saver->frame = tracker != NULL ? tracker->frame : art->frames;
    saver->count = art->count;
    saver->blob = (uint32_t)blob;
    saver->inner = (uint32_t)inner;
    saver->phase = CHECK_RECORD;
    saver->status = HSART_IN_PROGRESS;
    saver->initialized = SAVER_INITIALIZED;
    return HSART_OK;
}

hsart_status_t hsart_journal_begin(hsart_journal_saver_t *saver, const hsart_flash_t *flash, const hsart_art_t *art)
{
    size_t blob = 0;
    hsart_status_t status = saver == NULL ? HSART_ERR_NULL_POINTER : hsart_persist_size(art, &blob);
    return status == HSART_OK ? begin(saver, flash, art, NULL, blob, 0) : status;
}

hsart_status_t hsart_journal_begin_tracker(hsart_journal_saver_t *saver, const hsart_flash_t *flash,
                                           const hsart_tracker_t *tracker)
{
    size_t blob = 0, inner = 0;
    hsart_status_t status = saver == NULL ? HSART_ERR_NULL_POINTER : hsart_snapshot_size(tracker, &blob);
    if (status == HSART_OK) {
        status = hsart_persist_size(&tracker->memory, &inner);
    }
    return status == HSART_OK ? begin(saver, flash, &tracker->memory, tracker, blob, inner) : status;
}

/* Slot checks, one read a step: a slot is complete when its record, its marker and its blob's CRC hold. */
static hsart_status_t check_step(hsart_journal_saver_t *s)
{
    const hsart_flash_t *flash = s->flash;
    const uint32_t at = slot_address(flash, s->slot);
    const uint32_t length = s->lengths[s->slot];
    uint8_t *b = s->buffer.bytes;
    int next_slot = 0;

    if (s->phase == CHECK_RECORD) {
        if (flash->read(flash->context, at, b, RECORD_BYTES) != 0) {
            return HSART_ERR_FLASH;
        }
        s->sequences[s->slot] = hsart_le32_get(b + 4);
        s->lengths[s->slot] = hsart_le32_get(b + 8);
        next_slot = !is_magic(b, record_magic) || hsart_le32_get(b + 12) != hsart_crc32(0, b, 12) ||
                    !fits(flash, s->lengths[s->slot]);
        s->phase = CHECK_COMMIT;
    } else if (s->phase == CHECK_COMMIT) {
        if (flash->read(flash->context, at + marker_offset(flash, length), b, COMMIT_BYTES) != 0) {
            return HSART_ERR_FLASH;
        }
        next_slot = !is_magic(b, commit_magic) || hsart_le32_get(b + 4) != s->sequences[s->slot];
        s->phase = length > CRC_BYTES ? CHECK_BLOB : CHECK_CRC;
        s->at = 0;
        s->crc = 0;
    } else if (s->phase == CHECK_BLOB) {
        const uint32_t n = length - CRC_BYTES - s->at < HSART_PERSIST_CHUNK ? length - CRC_BYTES - s->at
                                                                              : HSART_PERSIST_CHUNK;
        if (flash->read(flash->context, at + blob_offset(flash) + s->at, b, n) != 0) {
            return HSART_ERR_FLASH;
        }
        s->crc = hsart_crc32(s->crc, b, n);
        s->at += n;
        if (s->at == length - CRC_BYTES) {
            s->phase = CHECK_CRC;
        }
    } else { /* CHECK_CRC */
        if (flash->read(flash->context, at + blob_offset(flash) + length - CRC_BYTES, b, CRC_BYTES) != 0) {
            return HSART_ERR_FLASH;
        }
        s->complete[s->slot] = hsart_le32_get(b) == s->crc;
        next_slot = 1;
    }
    if (next_slot) {
        s->slot++;
        s->phase = s->slot < SLOTS ? CHECK_RECORD : ERASE;
        s->at = 0;
    }
    if (s->phase == ERASE) {
        /* Never touch the slot with the newest complete snapshot. */
        const int newest = s->complete[1] && (!s->complete[0] || newer(s->sequences[1], s->sequences[0])) ? 1
                           : s->complete[0]                                                          ? 0
                                                                                                     : -1;
        s->target = newest == 0 ? 1u : 0u;
        s->sequence = newest < 0 ? 1u : s->sequences[newest] + 1u;
    }
    return HSART_OK;
}

/* Bytes of the slot image [0, commit offset) that one step programs, from slot offset at. */
static uint32_t program_bytes(const hsart_journal_saver_t *s)
{
    const uint32_t end = (uint32_t)commit_offset(s->flash, s->blob);
    const uint32_t most = (uint32_t)HSART_JOURNAL_WRITE_MAX(unit_of(s->flash));
    return end - s->at < most ? end - s->at : most;
}

/*
 * The blob's bytes [from, to) are in b as the windowed encoder gave them,
 * CRC fields aside: compute those from the running CRCs, which this step's
 * bytes then extend, in order. The outer CRC covers all but the last 4
 * bytes; a snapshot's embedded memory blob (at HSART_SNAPSHOT_HEADER_LENGTH,
 * inner bytes) has its own.
 */
static void crc_fields(hsart_journal_saver_t *s, uint8_t *b, size_t from, size_t to)
{
    const size_t inner_from = HSART_SNAPSHOT_HEADER_LENGTH;
    const size_t inner_crc_at = inner_from + s->inner - CRC_BYTES;
    uint8_t field[CRC_BYTES];
    size_t p;
    for (p = from; p < to; p++) {
        uint8_t *byte = b + (p - from);
        if (s->tracker != NULL && p >= inner_crc_at && p < inner_crc_at + CRC_BYTES) {
            hsart_le32_put(field, s->inner_crc);
            *byte = field[p - inner_crc_at];
        } else if (s->tracker != NULL && p >= inner_from && p < inner_crc_at) {
            s->inner_crc = hsart_crc32(s->inner_crc, byte, 1);
        }
        if (p < (size_t)s->blob - CRC_BYTES) {
            s->crc = hsart_crc32(s->crc, byte, 1);
        } else {
            hsart_le32_put(field, s->crc);
            *byte = field[p - (s->blob - CRC_BYTES)];
        }
    }
}

/* The next piece of the slot image into the buffer: record header, padding, blob bytes. */
static hsart_status_t image_piece(hsart_journal_saver_t *s, uint32_t n)
{
    const uint32_t blob_at = blob_offset(s->flash);
    uint8_t *b = s->buffer.bytes;
    memset(b, 0xFF, n);
    if (s->at < RECORD_BYTES) { /* the record is the first write: at 0, at least 16 bytes */
        memcpy(b, record_magic, 4);
        hsart_le32_put(b + 4, s->sequence);
        hsart_le32_put(b + 8, s->blob);
        hsart_le32_put(b + 12, hsart_crc32(0, b, 12));
    }
    if (s->at + n > blob_at && s->at < blob_at + s->blob) {
        hsart_window_t window;
        window_sink_t sink;
        hsart_status_t status;
        const uint32_t skip = s->at < blob_at ? blob_at - s->at : 0; /* buffer bytes before the blob */
        window.from = s->at + skip - blob_at;
        window.to = s->at + n - blob_at < s->blob ? s->at + n - blob_at : s->blob;
        sink.buffer = b + skip;
        sink.from = window.from;
        status = s->tracker != NULL ? hsart_snapshot_encode(s->tracker, window_sink, &sink, &window)
                                    : hsart_persist_encode(s->art, window_sink, &sink, &window);
        if (status != HSART_OK) {
            return status;
        }
        crc_fields(s, b + skip, window.from, window.to);
    }
    return HSART_OK;
}

static hsart_status_t write_step(hsart_journal_saver_t *s)
{
    const hsart_flash_t *flash = s->flash;
    const uint32_t slot = slot_address(flash, s->target);
    uint8_t *b = s->buffer.bytes;
    hsart_status_t status;

    if (s->phase == ERASE) {
        const uint64_t end = image_bytes(flash, s->blob);
        if (flash->erase(flash->context, slot + s->at) != 0) {
            return HSART_ERR_FLASH;
        }
        s->at += flash->sector_size;
        if (s->at >= end) {
            s->phase = PROGRAM;
            s->at = 0;
            s->crc = 0;
            s->inner_crc = 0;
        }
    } else if (s->phase == PROGRAM) {
        const uint32_t n = program_bytes(s);
        if ((status = image_piece(s, n)) != HSART_OK) {
            return status;
        }
        if (flash->write(flash->context, slot + s->at, b, n) != 0) {
            return HSART_ERR_FLASH;
        }
        s->at += n;
        if (s->at == commit_offset(flash, s->blob)) {
            s->phase = COMMIT;
        }
    } else { /* COMMIT: the marker goes last; until it is written, the slot is torn */
        const uint32_t n = align_up(COMMIT_BYTES, unit_of(flash));
        memset(b, 0xFF, n);
        memcpy(b + n - COMMIT_BYTES, commit_magic, 4);
        hsart_le32_put(b + n - 4u, s->sequence);
        if (flash->write(flash->context, slot + (uint32_t)commit_offset(flash, s->blob), b, n) != 0) {
            return HSART_ERR_FLASH;
        }
        s->phase = DONE;
    }
    return HSART_OK;
}

hsart_status_t hsart_journal_step(hsart_journal_saver_t *saver, uint32_t *sequence)
{
    hsart_status_t status;
    if (saver == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (saver->initialized != SAVER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (saver->status != HSART_IN_PROGRESS) {
        return (hsart_status_t)saver->status;
    }
    if ((saver->tracker != NULL ? saver->tracker->frame : saver->art->frames) != saver->frame ||
        saver->art->count != saver->count) {
        status = HSART_ERR_CHANGED;
    } else {
        status = saver->phase < ERASE ? check_step(saver) : write_step(saver);
    }
    if (status == HSART_OK && saver->phase == DONE) {
        if (sequence != NULL) {
            *sequence = saver->sequence;
        }
        saver->status = HSART_OK;
        return HSART_OK;
    }
    if (status != HSART_OK) {
        saver->status = status;
        return status;
    }
    return HSART_IN_PROGRESS;
}

/* Every step of a save, in one call. */
static hsart_status_t run(hsart_journal_saver_t *saver, hsart_status_t status, uint32_t *sequence)
{
    if (status != HSART_OK) {
        return status;
    }
    do {
        status = hsart_journal_step(saver, sequence);
    } while (status == HSART_IN_PROGRESS);
    return status;
}

hsart_status_t hsart_journal_save(const hsart_flash_t *flash, const hsart_art_t *art, uint32_t *sequence)
{
    hsart_journal_saver_t saver;
    return run(&saver, hsart_journal_begin(&saver, flash, art), sequence);
}

hsart_status_t hsart_journal_save_tracker(const hsart_flash_t *flash, const hsart_tracker_t *tracker,
                                          uint32_t *sequence)
{
    hsart_journal_saver_t saver;
    return run(&saver, hsart_journal_begin_tracker(&saver, flash, tracker), sequence);
}
