/**
 * @file snapshot.h
 * @brief A snapshot of a whole tracker (format version 3): the memory and
 *        everything the loop decisions need, so a robot that is switched
 *        off and on closes loops against what it saw before.
 *
 * Resuming is exact: a tracker that saves after frame k and loads into a
 * fresh tracker of the same configuration makes, for every later frame,
 * the decisions the uninterrupted tracker makes. The memory takes the
 * saved vigilance, choice and learning rate with its cells (as
 * hsart_persist_load); the single-frame candidate's and the sequence
 * matcher's settings (min_score, exclusion, slopes, ...) stay the loading
 * tracker's own; the state is the saved one.
 *
 * Format version 3 (offsets in bytes; u16/u32 little-endian, i16/i32 two's
 * complement little-endian; never a struct cast):
 *
 *  offset  size  field
 *  0       4     magic "HSAM" (0x48 0x53 0x41 0x4D), as version 1
 *  4       2     format version, 3 (a version-2 snapshot loads: storage-format.md 3.4)
 *  6       2     header length H, 32
 *  8       4     M: length of the memory blob that follows
 *  12      4     S: length of the tracker section
 *  16      4     frame: the tracker's next frame index
 *  20      4     sequence length L of the saved tracker, 1..HSART_SEQ_MAX_LENGTH
 *  24      4     history length of the saved tracker, >= 1
 *  28      4     follow: the kept frame a loop's path predicts for the next frame's best + 1, or 0
 *  H       M     the memory: a complete version-1 blob (persist.h), its own CRC included
 *  H+M     S     the tracker section:
 *                 kept: the next kept frame's index (u32, <= frame; the layers' frames are kept frames);
 *                 candidate layer: last_frame (< kept), chain_length (<= 32), chain_head (< 32) (u32 each);
 *                 32 chain entries: frame u32, matched u32, score u16, reserved u16 (0);
 *                 per committed cell: run_first, run_last, old_first, old_last (u32 each,
 *                 HSART_LOOP_NO_FRAME or a kept frame < kept);
 *                 sequence matcher: start, next, seen, cells_seen (u32 each; seen > 0
 *                 needs next == kept, cells_seen <= cells);
 *                 R = min(seen, L) rows, newest frame first: scored u32 (<= cells), then
 *                 scored i16 normalized matches;
 *                 cells_seen cell means: mean i32, frames u32 (<= 65535);
 *                 K = min(seen, history) cells of the newest frames, oldest first, u32 each (< cells)
 *                 the hold: hold_frames, hold_mean, held_frames (u32 each), the reference (dim u16, when
 *                 hold_frames > 0), min(kept, history) camera frames of the newest kept frames (u32,
 *                 increasing), the last kept frame's decision (21 u32; docs/storage-format.md 3.2)
 *  H+M+S   4     CRC-32 of bytes [0, H + M + S), as version 1's
 *
 * Loading checks, each with its own status and before anything changes:
 * the length against the header (HSART_ERR_TRUNCATED, HSART_ERR_CORRUPT
 * for trailing bytes), magic, version (1, 2 or 3), header length, the CRC,
 * the embedded memory blob as hsart_persist_check does, every field of the
 * tracker section against the ranges above (HSART_ERR_CORRUPT), then the
 * destination, in this order: dim (HSART_ERR_DIMENSION), the weight format
 * (HSART_ERR_WEIGHT_BITS), capacity and
 * history (HSART_ERR_CAPACITY: the cells must fit, the history equal the
 * saved one), sequence length (HSART_ERR_LOOP_CONFIG, equal). A version-1 blob loads the memory only: frames,
 * candidates and sequences start again (tests/data/memory_v1.bin).
 */
#ifndef HSART_SNAPSHOT_H
#define HSART_SNAPSHOT_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/persist.h"
#include "hsart/status.h"
#include "hsart/stream.h"
#include "hsart/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The snapshot format version this library writes. */
#define HSART_SNAPSHOT_VERSION 3u
/** Header length of versions 2 and 3. */
#define HSART_SNAPSHOT_HEADER_LENGTH 32u

/**
 * The largest snapshot of a tracker of (dim, capacity, length, history), in
 * bytes, for a static buffer (constant arguments small enough not to
 * overflow; hsart_snapshot_size gives the size now).
 */
#define HSART_SNAPSHOT_MAX_SIZE(dim, capacity, length, history)                                                    \
    (HSART_SNAPSHOT_HEADER_LENGTH + HSART_PERSIST_BLOB_SIZE(dim, capacity) /* header, memory */                   \
     + 12u + 32u * 12u + 16u * (size_t)(capacity)                          /* candidate layer */                  \
     + 16u + (size_t)(length) * (4u + 2u * (size_t)(capacity))             /* sequence state, rows */             \
     + 8u * (size_t)(capacity) + 4u * (size_t)(history)                    /* means, history */                   \
     + 16u + 2u * (size_t)(dim) + 4u * (size_t)(history) + 84u             /* kept, the hold, its decision */     \
     + 4u)                                                                 /* CRC */

/**
 * @brief Bytes hsart_snapshot_save will write for the tracker now (it
 *        grows with the cells and, up to length and history, the frames).
 * @param tracker an initialized tracker
 * @param size    out: the snapshot's bytes
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_SIZE_OVERFLOW.
 */
HSART_API hsart_status_t hsart_snapshot_size(const hsart_tracker_t *tracker, size_t *size);

/**
 * @brief Write the tracker's snapshot (version 3) to out.
 * @param tracker an initialized tracker, unchanged
 * @param out     the snapshot's buffer
 * @param out_len bytes available at out
 * @param written out: bytes written
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_BUFFER_TOO_SMALL (nothing written); HSART_ERR_SIZE_OVERFLOW.
 */
HSART_API hsart_status_t hsart_snapshot_save(const hsart_tracker_t *tracker, uint8_t *out, size_t out_len, size_t *written);

/**
 * @brief Check a snapshot (version 3 or 2) or a memory blob (version 1) in full,
 *        without a tracker, and say what a tracker needs to load it: the
 *        memory's configuration and cell count, the sequence length and the
 *        history length (both 0 for version 1, which saves no sequences).
 * @param data            the snapshot or blob
 * @param length          bytes at data
 * @param memory          out: the memory's configuration as saved
 * @param count           out: committed cells
 * @param sequence_length out: the saved tracker's sequence length (0 for version 1)
 * @param history         out: the saved tracker's history length (0 for version 1)
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the load's statuses about the
 *         data (not those about a destination).
 */
HSART_API hsart_status_t hsart_snapshot_peek(const uint8_t *data, size_t length, hsart_art_config_t *memory,
                                             uint32_t *count, uint32_t *sequence_length, uint32_t *history);

/**
 * @brief Load a snapshot (version 3 or 2) or a memory blob (version 1) into an
 *        initialized tracker; on any error the tracker is unchanged.
 * @param tracker an initialized tracker of the saved dim, sequence length and history
 * @param data    the snapshot or blob
 * @param length  bytes at data
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED; and
 *         the statuses listed in the file comment.
 */
HSART_API hsart_status_t hsart_snapshot_load(hsart_tracker_t *tracker, const uint8_t *data, size_t length);

/**
 * @brief Stream the tracker's snapshot to a sink (stream.h): the bytes
 *        hsart_snapshot_save writes, in chunks of at most
 *        HSART_STREAM_CHUNK at increasing offsets, with no buffer of the
 *        snapshot's size. Stack: one chunk and the codec's frames.
 * @param tracker an initialized tracker, unchanged
 * @param sink    receives the snapshot (stream.h)
 * @param context passed to sink
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_SIZE_OVERFLOW; or the first status the sink returned
 *         (the bytes before it were delivered).
 */
HSART_API hsart_status_t hsart_snapshot_write(const hsart_tracker_t *tracker, hsart_sink_t sink, void *context);

/**
 * @brief Load a snapshot (version 3 or 2) or memory blob (version 1) of length
 *        bytes from a source (stream.h), as hsart_snapshot_load does.
 *
 * The source is read twice: a full check first, which changes nothing when
 * it fails, then the copy. If the source fails or gives other bytes during
 * the copy, the tracker is reset (empty, frame 0), never half-loaded, and
 * the status is the source's, or HSART_ERR_CRC_MISMATCH or HSART_ERR_FLASH
 * (the bytes changed).
 * @param tracker an initialized tracker
 * @param source  reads the snapshot (stream.h), twice
 * @param context passed to source
 * @param length  the snapshot's bytes
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED; the
 *         statuses of the file comment; or the source's status.
 */
HSART_API hsart_status_t hsart_snapshot_read(hsart_tracker_t *tracker, hsart_source_t source, void *context,
                                             size_t length);

#ifdef __cplusplus
}
#endif

#endif /* HSART_SNAPSHOT_H */
