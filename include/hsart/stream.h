/**
 * @file stream.h
 * @brief Blobs as byte streams: a memory (persist.h) or a tracker
 *        (snapshot.h) saved to a sink and loaded from a source, so that it
 *        goes to a UART, an SD card or flash without a RAM copy of its size.
 *
 * A sink receives a blob in order: bytes [at, at + n) with at increasing
 * from 0 and no gap, n at most HSART_STREAM_CHUNK, from a buffer that is
 * valid only during the call. A source returns bytes [at, at + n) of the
 * blob, never past the length given to the load, n at most
 * HSART_STREAM_READ_MAX (a header is read whole); a load reads the blob twice (first to check every byte and field,
 * then to copy), so a source must be able to read an offset again: flash,
 * a file, an SD card, RAM (a one-way link such as a UART needs the blob in
 * a buffer first, or hsart_persist_check/hsart_snapshot_peek over it).
 * Callbacks return HSART_OK, or any other status to stop the transfer: the
 * call then returns that status.
 */
#ifndef HSART_STREAM_H
#define HSART_STREAM_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The most bytes a sink is given in one call. */
#define HSART_STREAM_CHUNK 32u
/** The most bytes a source is asked for in one call: a memory blob's header. */
#define HSART_STREAM_READ_MAX 40u

/** Receive bytes [at, at + n) of a blob being saved; HSART_OK to go on. */
typedef hsart_status_t (*hsart_sink_t)(void *context, size_t at, const uint8_t *bytes, size_t n);

/** Read bytes [at, at + n) of a blob being loaded into bytes; HSART_OK on success. */
typedef hsart_status_t (*hsart_source_t)(void *context, size_t at, uint8_t *bytes, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* HSART_STREAM_H */
