/**
 * @file journal.h
 * @brief Power-loss-safe storage in flash of a tracker's snapshot
 *        (snapshot.h) or of a memory (persist.h): a two-slot (A/B) journal
 *        over caller callbacks, saved in one call or in bounded steps.
 *
 * Two slots of slot_size bytes, A at base and B at base + slot_size, each a
 * whole number of erase sectors. A save writes into the slot that does not
 * hold the newest complete snapshot: it checks both slots, erases the
 * sectors of the target slot that the new snapshot needs, programs a
 * record header and the blob, and last a commit marker. A power cut at any
 * moment of a save therefore touches only the slot being written, and the
 * other slot still holds the previous snapshot. Loading picks the complete,
 * valid slot with the newest sequence number, and falls back to the other
 * slot when the newest is damaged.
 *
 * Slot layout (u32 little-endian), with u the program unit and U(x) the
 * byte count x rounded up to a multiple of u:
 *
 *  offset         size  field
 *  0              4     magic "HSJR"
 *  4              4     sequence number (serial arithmetic: newer = larger mod 2^32)
 *  8              4     blob length L
 *  12             4     CRC-32 of bytes 0..11
 *  16             -     0xFF up to U(16)
 *  U(16)          L     the blob: a snapshot (version 3) or a memory blob (version 1)
 *  U(16) + L      -     0xFF up to B = U(16) + U(L), then up to C = B + U(8) - 8
 *  C              4     commit magic "HSJC"
 *  C + 4          4     sequence number again
 *
 * The marker ends its unit: its last byte is the last one a save programs.
 * With a program unit of 1 the blob is at 16 and the marker right after it,
 * the layout of journals written before the unit existed. The unit is part
 * of the layout: a journal is loaded with the unit it was saved with.
 *
 * A slot is complete when its record header (magic, CRC), its commit marker
 * (magic, the same sequence) and its blob's CRC (in both formats the blob's
 * last 4 bytes are the CRC-32 of the bytes before) are valid. A save never
 * writes the slot that holds the newest complete snapshot. A load takes the
 * newest slot whose blob also passes every check of its format, else the
 * other one; when that newest valid blob does not fit the destination
 * (another dim, too many cells), the load says so (the status of the
 * format's load) rather than falling back to an older snapshot.
 *
 * Flash model: erase sets a whole sector to 0xFF. A save programs erased
 * bytes only, at increasing offsets; every write starts at a multiple of
 * the program unit and is a whole number of units, at most
 * HSART_JOURNAL_WRITE_MAX(unit) bytes, from a buffer aligned as a uint64_t
 * (so 8-byte ECC flash, STM32L4, and 32-byte flash words, STM32H7, are
 * served); the padding is programmed as 0xFF. Reads may be at any offset
 * and of any length.
 *
 * No RAM buffer of the blob's size is needed: a save encodes the blob
 * piecewise and a load reads the slot twice (check, then copy), so a
 * failed load leaves the destination unchanged.
 *
 * Stepped save: hsart_journal_begin (or _begin_tracker), then
 * hsart_journal_step until it returns HSART_OK. Each step makes one flash
 * call, no more: a read of at most 32 bytes (checking the slots: about L/32
 * steps per slot), one sector erase, one write, or the commit marker's
 * write. Its CPU work is the bytes of that call (encoding and the CRC,
 * about HSART_JOURNAL_WRITE_MAX(unit) bytes) plus a constant per field and
 * per sequence row of the blob format, since the encoder skips to the
 * step's bytes. The memory or tracker must not change from begin to the
 * last step (no hsart_tracker_frame, no learning in between): a step that
 * finds its frame counter or cell count changed returns
 * HSART_ERR_CHANGED, and the save ends with the target slot uncommitted,
 * the other slot's snapshot intact. The one-call saves run the same steps.
 */
#ifndef HSART_JOURNAL_H
#define HSART_JOURNAL_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"
#include "hsart/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The largest program unit, bytes. */
#define HSART_JOURNAL_MAX_UNIT 256u
/** x rounded up to a multiple of the program unit u (a power of two; 0 counts as 1). */
#define HSART_JOURNAL_ALIGN(x, u) ((u) > 1u ? ((size_t)(x) + (u) - 1u) / (u) * (u) : (size_t)(x))
/** The most bytes of one write: 32, or one unit when the unit is larger. */
#define HSART_JOURNAL_WRITE_MAX(u) ((u) > 32u ? (size_t)(u) : (size_t)32u)
/**
 * Slot bytes for a blob of blob bytes: header, blob and marker, each padded
 * to the unit, rounded up to whole sectors (constant arguments small enough
 * not to overflow; hsart_journal_slot_size checks).
 */
#define HSART_JOURNAL_SLOT_SIZE(blob, sector, unit)                                                       \
    ((HSART_JOURNAL_ALIGN(16u, unit) + HSART_JOURNAL_ALIGN(blob, unit) + HSART_JOURNAL_ALIGN(8u, unit) +   \
      (sector) - 1u) / (sector) * (sector))

/**
 * The flash device. Each callback returns 0 on success and anything else on
 * failure (the journal then returns HSART_ERR_FLASH). Offsets are absolute
 * flash addresses as the callbacks define them.
 */
typedef struct hsart_flash {
    void *context; /**< passed to every callback */
    /** Read length bytes at offset into data. */
    int (*read)(void *context, uint32_t offset, uint8_t *data, size_t length);
    /** Program length bytes at offset (erased before by erase); data is aligned as a uint64_t. */
    int (*write)(void *context, uint32_t offset, const uint8_t *data, size_t length);
    /** Erase the sector that starts at offset (a multiple of sector_size). */
    int (*erase)(void *context, uint32_t offset);
    uint32_t sector_size; /**< erase granularity in bytes, >= 1, a multiple of program_unit */
    uint32_t base;        /**< offset of slot A, a multiple of sector_size */
    uint32_t slot_size;   /**< bytes per slot, a multiple of sector_size; base + 2 * slot_size <= 2^32 */
    uint32_t program_unit; /**< write granularity in bytes: 0 or 1 (any byte), or a power of two up to
                                HSART_JOURNAL_MAX_UNIT (8 for STM32L4, 32 for STM32H7) */
} hsart_flash_t;

/** A stepped save in progress (caller memory; fields are private). */
typedef struct hsart_journal_saver {
    const hsart_flash_t *flash;     /**< the flash saved to */
    const hsart_art_t *art;         /**< the memory saved (its own, or the tracker's) */
    const hsart_tracker_t *tracker; /**< the tracker saved, or NULL for a memory */
    uint32_t frame;                 /**< the frame counter at begin */
    uint32_t count;                 /**< the cell count at begin */
    uint32_t blob;                  /**< blob bytes */
    uint32_t inner;                 /**< a snapshot's embedded memory blob bytes */
    uint32_t phase;                 /**< the step to do */
    uint32_t at;                    /**< its progress, bytes */
    uint32_t slot;                  /**< the slot being checked */
    uint32_t crc;                   /**< running CRC-32 of the blob */
    uint32_t inner_crc;             /**< running CRC-32 of the embedded memory blob */
    uint32_t complete[2];           /**< each slot holds a complete snapshot */
    uint32_t sequences[2];          /**< each slot's sequence number */
    uint32_t lengths[2];            /**< each slot's blob length */
    uint32_t target;                /**< the slot written */
    uint32_t sequence;              /**< the new snapshot's sequence number */
    int32_t status;                 /**< an hsart_status_t: HSART_IN_PROGRESS, or how the save ended */
    uint32_t initialized;           /**< set by begin */
    /** One write's bytes, aligned for the write callback. */
    union {
        uint8_t bytes[HSART_JOURNAL_MAX_UNIT]; /**< the bytes */
        uint64_t align;                       /**< the write callbacks' data alignment */
    } buffer;
} hsart_journal_saver_t;

/**
 * @brief Slot bytes for a blob of blob_size bytes on this flash (its
 *        sector_size and program_unit; slot_size and base are not read):
 *        HSART_JOURNAL_SLOT_SIZE. The blob's size: hsart_snapshot_size or
 *        HSART_SNAPSHOT_MAX_SIZE for a tracker, hsart_persist_size or
 *        HSART_PERSIST_BLOB_SIZE for a memory.
 * @param flash     the device: sector_size and program_unit
 * @param blob_size bytes of the blob to store
 * @param slot_size out: bytes per slot, whole sectors
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_FLASH_LAYOUT
 *         (sector_size 0, program_unit not a power of two up to
 *         HSART_JOURNAL_MAX_UNIT or not dividing sector_size);
 *         HSART_ERR_SIZE_OVERFLOW (above 2^32 - 1 bytes).
 */
HSART_API hsart_status_t hsart_journal_slot_size(const hsart_flash_t *flash, size_t blob_size, uint32_t *slot_size);

/**
 * @brief Save a tracker's snapshot (snapshot.h) into the slot that does not
 *        hold the newest complete snapshot; stack: a saver and the codec.
 * @param flash    the device and its layout
 * @param tracker  an initialized tracker, unchanged
 * @param sequence out: the new snapshot's sequence number; may be NULL
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_FLASH_LAYOUT; HSART_ERR_SIZE_OVERFLOW;
 *         HSART_ERR_BUFFER_TOO_SMALL (the blob does not fit a slot; nothing
 *         is erased); HSART_ERR_FLASH. *sequence is written on success only.
 */
HSART_API hsart_status_t hsart_journal_save_tracker(const hsart_flash_t *flash, const hsart_tracker_t *tracker,
                                                    uint32_t *sequence);

/**
 * @brief Load the newest complete snapshot into an initialized tracker of
 *        the same configuration (or a memory blob, as hsart_snapshot_load).
 * @param flash    the device and its layout
 * @param tracker  an initialized tracker
 * @param sequence out: the loaded snapshot's sequence number; may be NULL
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_FLASH_LAYOUT; HSART_ERR_FLASH; HSART_ERR_NO_SNAPSHOT
 *         when no slot holds a complete valid snapshot; or the load status
 *         of snapshot.h (HSART_ERR_DIMENSION, HSART_ERR_CAPACITY,
 *         HSART_ERR_LOOP_CONFIG, HSART_ERR_WEIGHT_BITS, HSART_ERR_MAP) when
 *         the newest valid snapshot does not fit the tracker. On error the tracker is unchanged, except when a read
 *         fails, or the flash changes, between the check and the copy: the
 *         tracker is then reset (empty, frame 0), never half-loaded.
 */
HSART_API hsart_status_t hsart_journal_load_tracker(const hsart_flash_t *flash, hsart_tracker_t *tracker,
                                                    uint32_t *sequence);

/**
 * @brief Save a memory's version-1 blob (persist.h); as
 *        hsart_journal_save_tracker otherwise.
 * @param flash    the device and its layout
 * @param art      an initialized memory, unchanged
 * @param sequence out: the new snapshot's sequence number; may be NULL
 * @return as hsart_journal_save_tracker
 */
HSART_API hsart_status_t hsart_journal_save(const hsart_flash_t *flash, const hsart_art_t *art, uint32_t *sequence);

/**
 * @brief Load the newest complete memory blob into an initialized memory.
 * @param flash    the device and its layout
 * @param art      an initialized memory
 * @param sequence out: the loaded snapshot's sequence number; may be NULL
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_FLASH_LAYOUT; HSART_ERR_FLASH; HSART_ERR_NO_SNAPSHOT;
 *         the load status of persist.h (HSART_ERR_DIMENSION,
 *         HSART_ERR_CAPACITY, HSART_ERR_WEIGHT_BITS, HSART_ERR_MAP) when the
 *         newest valid blob does not fit art;
 *         HSART_ERR_UNSUPPORTED_VERSION when it is a tracker's snapshot
 *         (load it with hsart_journal_load_tracker). On error art is
 *         unchanged, except when a read fails, or the flash changes, between
 *         the check and the copy: art is then left empty (count 0).
 */
HSART_API hsart_status_t hsart_journal_load(const hsart_flash_t *flash, hsart_art_t *art, uint32_t *sequence);

/**
 * @brief Start a stepped save of a tracker's snapshot (see the file
 *        comment); no flash call yet. saver, flash and tracker must stay
 *        valid until the save ends.
 * @param saver   caller memory for the save's state (set up here)
 * @param flash   the device and its layout
 * @param tracker an initialized tracker; it must not change until the save ends
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_FLASH_LAYOUT; HSART_ERR_SIZE_OVERFLOW;
 *         HSART_ERR_BUFFER_TOO_SMALL (the blob does not fit a slot).
 */
HSART_API hsart_status_t hsart_journal_begin_tracker(hsart_journal_saver_t *saver, const hsart_flash_t *flash,
                                                     const hsart_tracker_t *tracker);

/**
 * @brief Start a stepped save of a memory; as hsart_journal_begin_tracker.
 * @param saver caller memory for the save's state (set up here)
 * @param flash the device and its layout
 * @param art   an initialized memory; it must not change until the save ends
 * @return as hsart_journal_begin_tracker
 */
HSART_API hsart_status_t hsart_journal_begin(hsart_journal_saver_t *saver, const hsart_flash_t *flash,
                                             const hsart_art_t *art);

/**
 * @brief One step of a save: one flash call at most.
 * @param saver    a save started by hsart_journal_begin_tracker or hsart_journal_begin
 * @param sequence out, when the save completes: the new snapshot's sequence
 *        number; may be NULL
 * @return HSART_IN_PROGRESS while steps remain; HSART_OK when the snapshot
 *         is committed (further steps return HSART_OK again);
 *         HSART_ERR_FLASH; HSART_ERR_CHANGED (the memory or tracker changed
 *         since begin); HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED
 *         (no begin). An error ends the save; later steps return it again.
 */
HSART_API hsart_status_t hsart_journal_step(hsart_journal_saver_t *saver, uint32_t *sequence);

#ifdef __cplusplus
}
#endif

#endif /* HSART_JOURNAL_H */
