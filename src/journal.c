/* Power-loss-safe A/B storage of a memory in flash (include/hsart/journal.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/journal.h"
#include "hsart/persist.h"
#include "persist_internal.h"

#define RECORD_BYTES 16u /* magic, sequence, blob length, CRC of the first 12 */
#define COMMIT_BYTES 8u  /* commit magic, sequence */
#define SLOTS 2u

static const uint8_t record_magic[4] = {0x48u, 0x53u, 0x4Au, 0x52u}; /* "HSJR" */
static const uint8_t commit_magic[4] = {0x48u, 0x53u, 0x4Au, 0x43u}; /* "HSJC" */

/* What one slot holds. */
typedef struct slot {
    int complete;          /* record, blob and commit marker all valid */
    hsart_status_t status; /* of the blob check: OK, or why it does not fit the memory */
    uint32_t sequence;
    uint32_t length; /* blob bytes */
} slot_t;

/* Streams between the codec and the flash callbacks. */
typedef struct flash_stream {
    const hsart_flash_t *flash;
    uint32_t offset; /* flash address of the blob's byte 0 */
} flash_stream_t;

static hsart_status_t flash_source(void *context, size_t at, uint8_t *bytes, size_t n)
{
    const flash_stream_t *s = (const flash_stream_t *)context;
    /* at + n <= the blob length, which fits the slot: no wrap. */
    return s->flash->read(s->flash->context, s->offset + (uint32_t)at, bytes, n) == 0 ? HSART_OK : HSART_ERR_FLASH;
}

static hsart_status_t flash_sink(void *context, size_t at, const uint8_t *bytes, size_t n)
{
    const flash_stream_t *s = (const flash_stream_t *)context;
    return s->flash->write(s->flash->context, s->offset + (uint32_t)at, bytes, n) == 0 ? HSART_OK : HSART_ERR_FLASH;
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

static hsart_status_t layout_check(const hsart_flash_t *flash)
{
    if (flash == NULL || flash->read == NULL || flash->write == NULL || flash->erase == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (flash->sector_size == 0 || flash->slot_size == 0 || flash->base % flash->sector_size != 0 ||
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

/*
 * Read slot k: record header, commit marker and a full check of the blob,
 * and of its fit into art unless art is NULL (art is not changed). Only a
 * failing read is an error; a torn or corrupt slot is just not complete.
 */
static hsart_status_t slot_probe(const hsart_flash_t *flash, uint32_t k, hsart_art_t *art, slot_t *slot)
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
        flash->slot_size < RECORD_BYTES + COMMIT_BYTES ||
        slot->length > flash->slot_size - RECORD_BYTES - COMMIT_BYTES) {
        return HSART_OK;
    }
    if (flash->read(flash->context, at + RECORD_BYTES + slot->length, commit, sizeof commit) != 0) {
        return HSART_ERR_FLASH;
    }
    if (!is_magic(commit, commit_magic) || hsart_le32_get(commit + 4) != slot->sequence) {
        return HSART_OK;
    }
    stream.flash = flash;
    stream.offset = at + RECORD_BYTES;
    status = hsart_persist_decode(art, flash_source, &stream, slot->length, 0);
    if (status == HSART_ERR_FLASH) {
        return status;
    }
    /* A valid blob that does not fit art is complete all the same. */
    slot->complete = status == HSART_OK || status == HSART_ERR_DIMENSION || status == HSART_ERR_CAPACITY;
    slot->status = status;
    return HSART_OK;
}

/* Probe both slots; *newest is the complete slot with the newest sequence, or -1. */
static hsart_status_t slots_probe(const hsart_flash_t *flash, hsart_art_t *art, slot_t slots[SLOTS], int *newest)
{
    uint32_t k;
    *newest = -1;
    for (k = 0; k < SLOTS; k++) {
        hsart_status_t status = slot_probe(flash, k, art, &slots[k]);
        if (status != HSART_OK) {
            return status;
        }
        if (slots[k].complete && (*newest < 0 || newer(slots[k].sequence, slots[*newest].sequence))) {
            *newest = (int)k;
        }
    }
    return HSART_OK;
}

hsart_status_t hsart_journal_slot_size(uint32_t dim, uint32_t capacity, uint32_t sector_size, uint32_t *slot_size)
{
    uint64_t bytes;
    if (slot_size == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (dim == 0 || dim > HSART_ART_MAX_DIM) {
        return HSART_ERR_DIMENSION;
    }
    if (sector_size == 0) {
        return HSART_ERR_FLASH_LAYOUT;
    }
    /* In 64 bits: capacity * (12 + 4 * dim) < 2^31 * 2^18. */
    bytes = HSART_JOURNAL_OVERHEAD + HSART_PERSIST_HEADER_LENGTH + 4u +
            (uint64_t)capacity * (12u + 4u * (uint64_t)dim);
    bytes = (bytes + sector_size - 1u) / sector_size * sector_size;
    if (bytes > UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    *slot_size = (uint32_t)bytes;
    return HSART_OK;
}

hsart_status_t hsart_journal_save(const hsart_flash_t *flash, const hsart_art_t *art, uint32_t *sequence)
{
    uint8_t record[RECORD_BYTES], commit[COMMIT_BYTES];
    slot_t slots[SLOTS];
    flash_stream_t stream;
    uint32_t target, seq, at;
    uint64_t end, sector; /* the slot may end at 2^32 */
    size_t length;
    int newest;
    hsart_status_t status;

    if ((status = layout_check(flash)) != HSART_OK || (status = hsart_art_check(art)) != HSART_OK ||
        (status = hsart_persist_size(art, &length)) != HSART_OK) {
        return status;
    }
    if (length > flash->slot_size || flash->slot_size - length < RECORD_BYTES + COMMIT_BYTES) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    /* Which slot holds the newest complete snapshot, whatever it would fit. */
    if ((status = slots_probe(flash, NULL, slots, &newest)) != HSART_OK) {
        return status;
    }
    /* Never touch the slot with the newest complete snapshot. */
    target = newest == 0 ? 1u : 0u;
    seq = newest < 0 ? 1u : slots[newest].sequence + 1u;
    at = slot_address(flash, target);

    end = (uint64_t)at + RECORD_BYTES + length + COMMIT_BYTES;
    for (sector = at; sector < end; sector += flash->sector_size) {
        if (flash->erase(flash->context, (uint32_t)sector) != 0) {
            return HSART_ERR_FLASH;
        }
    }
    memcpy(record, record_magic, 4);
    hsart_le32_put(record + 4, seq);
    hsart_le32_put(record + 8, (uint32_t)length);
    hsart_le32_put(record + 12, hsart_crc32(0, record, 12));
    if (flash->write(flash->context, at, record, sizeof record) != 0) {
        return HSART_ERR_FLASH;
    }
    stream.flash = flash;
    stream.offset = at + RECORD_BYTES;
    if ((status = hsart_persist_encode(art, flash_sink, &stream)) != HSART_OK) {
        return status;
    }
    /* The commit marker goes last: until it is written, the slot is torn. */
    memcpy(commit, commit_magic, 4);
    hsart_le32_put(commit + 4, seq);
    if (flash->write(flash->context, at + RECORD_BYTES + (uint32_t)length, commit, sizeof commit) != 0) {
        return HSART_ERR_FLASH;
    }
    if (sequence != NULL) {
        *sequence = seq;
    }
    return HSART_OK;
}

hsart_status_t hsart_journal_load(const hsart_flash_t *flash, hsart_art_t *art, uint32_t *sequence)
{
    slot_t slots[SLOTS];
    flash_stream_t stream;
    int newest;
    hsart_status_t status;

    if ((status = layout_check(flash)) != HSART_OK || (status = hsart_art_check(art)) != HSART_OK ||
        (status = slots_probe(flash, art, slots, &newest)) != HSART_OK) {
        return status;
    }
    if (newest < 0) {
        return HSART_ERR_NO_SNAPSHOT;
    }
    if (slots[newest].status != HSART_OK) {
        return slots[newest].status;
    }
    stream.flash = flash;
    stream.offset = slot_address(flash, (uint32_t)newest) + RECORD_BYTES;
    status = hsart_persist_decode(art, flash_source, &stream, slots[newest].length, 1);
    if (status == HSART_OK && sequence != NULL) {
        *sequence = slots[newest].sequence;
    }
    return status;
}
