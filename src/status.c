/* hsart_status_str: status names, kept in read-only memory (removable). */
#include "hsart/status.h"

#include <stddef.h>
#include <stdint.h>

#ifndef HSART_NO_ERRMSG
/* Every status, once: the negated values (mod 256: HSART_IN_PROGRESS is 255) and the names follow it. */
#define HSART_STATUSES(X)                                                                                     \
    X(HSART_OK) X(HSART_IN_PROGRESS)                                                                          \
    X(HSART_ERR_NULL_POINTER) X(HSART_ERR_BUFFER_TOO_SMALL) X(HSART_ERR_SIZE_OVERFLOW)                        \
    X(HSART_ERR_PIXEL_FORMAT) X(HSART_ERR_IMAGE_SIZE) X(HSART_ERR_STRIDE) X(HSART_ERR_HUE_BINS)               \
    X(HSART_ERR_SAT_BINS) X(HSART_ERR_GRID) X(HSART_ERR_STEP) X(HSART_ERR_ROI) X(HSART_ERR_HORIZON)           \
    X(HSART_ERR_EMPTY_PATCH) X(HSART_ERR_NORM) X(HSART_ERR_BIN_TABLE)                                         \
    X(HSART_ERR_DIMENSION) X(HSART_ERR_CHOICE) X(HSART_ERR_LEARNING_RATE) X(HSART_ERR_MEMORY_FULL)            \
    X(HSART_ERR_DESCRIPTOR_LENGTH) X(HSART_ERR_NOT_INITIALIZED) X(HSART_ERR_CAPACITY) X(HSART_ERR_MAP)           \
    X(HSART_ERR_WEIGHT_BITS)                                                                                  \
    X(HSART_ERR_LOOP_CONFIG) X(HSART_ERR_FRAME_ORDER) X(HSART_ERR_NO_CELL)                                    \
    X(HSART_ERR_BAD_MAGIC) X(HSART_ERR_UNSUPPORTED_VERSION) X(HSART_ERR_HEADER_LENGTH) X(HSART_ERR_TRUNCATED) \
    X(HSART_ERR_CRC_MISMATCH) X(HSART_ERR_CORRUPT) X(HSART_ERR_FLASH) X(HSART_ERR_NO_SNAPSHOT)                \
    X(HSART_ERR_FLASH_LAYOUT) X(HSART_ERR_CHANGED)

#define HSART_NEGATED(x) (uint8_t)(-(x)),
#define HSART_NAME(x) #x "\0"
static const uint8_t negated[] = {HSART_STATUSES(HSART_NEGATED)};
/* The names back to back, each ended by its NUL: no pointer table (firmware flash). */
static const char names[] = HSART_STATUSES(HSART_NAME);
#endif

const char *hsart_status_str(int status)
{
#ifdef HSART_NO_ERRMSG
    (void)status;
    return "";
#else
    const char *name = names;
    size_t i;
    for (i = 0; i < sizeof negated && status <= 1 && status >= -254; i++) {
        if (negated[i] == (uint8_t)-status) {
            return name;
        }
        while (*name++ != '\0') {
        }
    }
    return "HSART_ERR_UNKNOWN";
#endif
}
