/**
 * @file persist.h
 * @brief The memory's storage format: a versioned, CRC-checked byte blob.
 *
 * A memory (configuration, frame counter, per-cell metadata and weights) is
 * written byte by byte, little-endian, whatever the host's byte order, and
 * read back only after every byte and field has been checked. Never a
 * struct cast: the same blob loads identically on any target.
 *
 * Format version 1 (offsets in bytes; u16/u32 little-endian):
 *
 *  offset  size  field
 *  0       4     magic "HSAM" (0x48 0x53 0x41 0x4D)
 *  4       2     format version, 1
 *  6       2     header length H, 40 in version 1 (the payload starts at H)
 *  8       4     dim, 1..HSART_ART_MAX_DIM
 *  12      4     capacity of the memory that was saved, 0..HSART_ART_MAX_CAPACITY
 *  16      2     vigilance rho_q (unorm16)
 *  18      2     choice alpha_q, >= 1
 *  20      2     learning rate beta_q, >= 1
 *  22      2     weight format: 0 for unorm16 weights, 8 for unorm8 (art.h)
 *  24      4     count: committed cells, <= capacity
 *  28      4     frames: presentations with learning
 *  32      4     payload length P = count * (12 + B * dim), B = 4 (unorm16) or 2 (unorm8)
 *  36      4     reserved, 0
 *  H       12*count  per cell j: activations, first_frame, last_frame (u32 each)
 *  H+12*count  B*dim*count  weights, cell by cell, 2 * dim u16 (or u8) each
 *  H+P     4     CRC-32 of bytes [0, H + P): zlib.crc32, reflected 0xEDB88320
 *
 * Cell weight sums are not stored: loading recomputes them. Loading checks,
 * in this order and each with its own status: the length against the header
 * (HSART_ERR_TRUNCATED), magic (HSART_ERR_BAD_MAGIC), version
 * (HSART_ERR_UNSUPPORTED_VERSION), header length (HSART_ERR_HEADER_LENGTH),
 * the weight format and the payload length against dim and count
 * (HSART_ERR_CORRUPT), the total
 * against the given length (HSART_ERR_TRUNCATED when shorter,
 * HSART_ERR_CORRUPT when longer: trailing bytes are not part of a blob),
 * CRC (HSART_ERR_CRC_MISMATCH), then the range of every field
 * (HSART_ERR_CORRUPT): the configuration as hsart_art_init checks it,
 * count <= capacity, reserved fields 0, and per cell activations >= 1,
 * first_frame <= last_frame < frames, first frames increasing with the cell
 * index, activations <= last_frame - first_frame + 1, and the activations
 * summing to frames (each learning presentation activates one cell).
 * Then a build that keeps one weight format (HSART_WEIGHT_BITS, options.h)
 * refuses a sound blob of the other (HSART_ERR_WEIGHT_BITS), in a check
 * too. Last, the destination: dim must equal its dim (HSART_ERR_DIMENSION), the
 * weight format its own (HSART_ERR_WEIGHT_BITS) and count fit its capacity
 * (HSART_ERR_CAPACITY). Nothing is read past the
 * given length, and a failed load leaves the destination unchanged.
 *
 * Later format versions will keep reading version 1 (tests/data holds a
 * version-1 blob that must always load).
 */
#ifndef HSART_PERSIST_H
#define HSART_PERSIST_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"
#include "hsart/stream.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The format version this build writes; it reads versions 1..this. */
#define HSART_PERSIST_VERSION 1u
/** Header length of version 1, in bytes. */
#define HSART_PERSIST_HEADER_LENGTH 40u
/** Bytes per cell in the payload: 12 of metadata plus 4 per descriptor element. */
#define HSART_PERSIST_CELL_BYTES(dim) (12u + 4u * (size_t)(dim))
/** Bytes per cell with 8-bit weights: 12 of metadata plus 2 per descriptor element. */
#define HSART_PERSIST_CELL8_BYTES(dim) (12u + 2u * (size_t)(dim))

/**
 * Bytes of a version-1 blob of count cells of length dim, for static
 * buffers; 0 when dim is out of range or the size overflows size_t.
 * Evaluates its arguments more than once.
 */
#define HSART_PERSIST_BLOB_SIZE(dim, count)                                                         \
    (((dim) >= 1u && (dim) <= HSART_ART_MAX_DIM &&                                                 \
      (size_t)(count) <= (SIZE_MAX - HSART_PERSIST_HEADER_LENGTH - 4u) / HSART_PERSIST_CELL_BYTES(dim)) \
         ? HSART_PERSIST_HEADER_LENGTH + (size_t)(count) * HSART_PERSIST_CELL_BYTES(dim) + 4u           \
         : (size_t)0)

/** HSART_PERSIST_BLOB_SIZE for a memory with 8-bit weights (weight format 8 at offset 22). */
#define HSART_PERSIST_BLOB8_SIZE(dim, count)                                                          \
    (((dim) >= 1u && (dim) <= HSART_ART_MAX_DIM &&                                                  \
      (size_t)(count) <= (SIZE_MAX - HSART_PERSIST_HEADER_LENGTH - 4u) / HSART_PERSIST_CELL8_BYTES(dim)) \
         ? HSART_PERSIST_HEADER_LENGTH + (size_t)(count) * HSART_PERSIST_CELL8_BYTES(dim) + 4u           \
         : (size_t)0)

/**
 * @brief CRC-32 (reflected polynomial 0xEDB88320, init and final xor
 *        0xFFFFFFFF), the value zlib.crc32 computes.
 *
 * Chainable: crc = hsart_crc32(hsart_crc32(0, a, n), b, m) equals the CRC of
 * a followed by b. Bitwise, no table: 8 shifts per byte.
 * @param crc  0 to start, or the CRC of the preceding bytes
 * @param data may be NULL only when length is 0
 * @param length bytes at data
 * @return the CRC-32 of the preceding bytes followed by data
 */
HSART_API uint32_t hsart_crc32(uint32_t crc, const uint8_t *data, size_t length);

/**
 * @brief Bytes needed to save art: HSART_PERSIST_BLOB_SIZE(dim, count), or
 *        HSART_PERSIST_BLOB8_SIZE with 8-bit weights.
 * @param art  an initialized memory
 * @param size out: the blob's bytes
 * @return HSART_OK, HSART_ERR_NULL_POINTER, HSART_ERR_NOT_INITIALIZED or
 *         HSART_ERR_SIZE_OVERFLOW (the size does not fit size_t).
 */
HSART_API hsart_status_t hsart_persist_size(const hsart_art_t *art, size_t *size);

/**
 * @brief Write art into out as a version-1 blob.
 * @param art     an initialized memory, unchanged
 * @param out     the blob's buffer
 * @param out_len bytes available at out
 * @param written out: bytes written (the size query's value); may be NULL
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_SIZE_OVERFLOW; HSART_ERR_BUFFER_TOO_SMALL (nothing written).
 */
HSART_API hsart_status_t hsart_persist_save(const hsart_art_t *art, uint8_t *out, size_t out_len, size_t *written);

/**
 * @brief Read the configuration and cell count of a blob, checking its
 *        header only (magic, version, header length, lengths), not its CRC.
 *
 * For callers that size the destination from the blob (the Python shim):
 * call hsart_persist_check first, since the CRC is not verified here.
 * @param data   the blob
 * @param length bytes at data
 * @param config out: dim, capacity, vigilance, choice, learning rate and
 *               weight_bits (16 or 8) as saved
 * @param count  out: committed cells; may be NULL
 * @return HSART_OK or the header statuses listed in the file comment, the
 *         range of every field (HSART_ERR_CORRUPT), or HSART_ERR_WEIGHT_BITS
 *         for the format a build with HSART_WEIGHT_BITS left out.
 */
HSART_API hsart_status_t hsart_persist_peek(const uint8_t *data, size_t length, hsart_art_config_t *config,
                                  uint32_t *count);

/**
 * @brief Check a whole blob (header, CRC, every field) without loading it.
 *
 * For a blob that arrives over a link, or before allocating the memory that
 * peek sized: a peeked header is not yet covered by the CRC.
 * @param data   the blob
 * @param length bytes at data
 * @return HSART_OK, HSART_ERR_NULL_POINTER or a status of the file comment
 *         (never HSART_ERR_DIMENSION or HSART_ERR_CAPACITY).
 */
HSART_API hsart_status_t hsart_persist_check(const uint8_t *data, size_t length);

/**
 * @brief Load a blob into an initialized memory.
 *
 * The memory keeps its buffers and capacity; it takes the blob's vigilance,
 * choice, learning rate, cells and frame counter. The blob's saved capacity
 * may differ from the destination's; its count must fit.
 * @param art    an initialized memory
 * @param data   the blob
 * @param length bytes at data
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED; or
 *         the statuses of the file comment. On error art is unchanged.
 */
HSART_API hsart_status_t hsart_persist_load(hsart_art_t *art, const uint8_t *data, size_t length);

/**
 * @brief Stream art's version-1 blob to a sink (stream.h): the bytes
 *        hsart_persist_save writes, in chunks of at most
 *        HSART_STREAM_CHUNK at increasing offsets, with no buffer of the
 *        blob's size.
 * @param art     an initialized memory, unchanged
 * @param sink    receives the blob (stream.h)
 * @param context passed to sink
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_SIZE_OVERFLOW; or the first status the sink returned.
 */
HSART_API hsart_status_t hsart_persist_write(const hsart_art_t *art, hsart_sink_t sink, void *context);

/**
 * @brief Load a blob of length bytes from a source (stream.h) into an
 *        initialized memory, as hsart_persist_load does.
 *
 * The source is read twice: a full check first, which changes nothing when
 * it fails, then the copy. If the source fails or gives other bytes during
 * the copy, art is left empty (count 0, frames 0), never half-copied, and
 * the status is the source's, or HSART_ERR_CRC_MISMATCH (the bytes changed).
 * @param art     an initialized memory
 * @param source  reads the blob (stream.h), twice
 * @param context passed to source
 * @param length  the blob's bytes
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED; the
 *         statuses of the file comment; or the source's status.
 */
HSART_API hsart_status_t hsart_persist_read(hsart_art_t *art, hsart_source_t source, void *context, size_t length);

#ifdef __cplusplus
}
#endif

#endif /* HSART_PERSIST_H */
