/* hsart_status_str: status names, kept in read-only memory (removable). */
#include "hsart/status.h"

#include <stddef.h>

const char *hsart_status_str(int status)
{
#ifdef HSART_NO_ERRMSG
    (void)status;
    return "";
#else
    switch ((hsart_status_t)status) {
#define HSART_NAME(x) \
    case x:           \
        return #x
        HSART_NAME(HSART_OK);
        HSART_NAME(HSART_ERR_NULL_POINTER);
        HSART_NAME(HSART_ERR_BUFFER_TOO_SMALL);
        HSART_NAME(HSART_ERR_SIZE_OVERFLOW);
        HSART_NAME(HSART_ERR_PIXEL_FORMAT);
        HSART_NAME(HSART_ERR_IMAGE_SIZE);
        HSART_NAME(HSART_ERR_STRIDE);
        HSART_NAME(HSART_ERR_HUE_BINS);
        HSART_NAME(HSART_ERR_SAT_BINS);
        HSART_NAME(HSART_ERR_GRID);
        HSART_NAME(HSART_ERR_STEP);
        HSART_NAME(HSART_ERR_ROI);
        HSART_NAME(HSART_ERR_HORIZON);
        HSART_NAME(HSART_ERR_EMPTY_PATCH);
        HSART_NAME(HSART_ERR_NORM);
        HSART_NAME(HSART_ERR_DIMENSION);
        HSART_NAME(HSART_ERR_CHOICE);
        HSART_NAME(HSART_ERR_LEARNING_RATE);
        HSART_NAME(HSART_ERR_MEMORY_FULL);
        HSART_NAME(HSART_ERR_DESCRIPTOR_LENGTH);
        HSART_NAME(HSART_ERR_NOT_INITIALIZED);
        HSART_NAME(HSART_ERR_CAPACITY);
        HSART_NAME(HSART_ERR_LOOP_CONFIG);
        HSART_NAME(HSART_ERR_BAD_MAGIC);
        HSART_NAME(HSART_ERR_UNSUPPORTED_VERSION);
        HSART_NAME(HSART_ERR_HEADER_LENGTH);
        HSART_NAME(HSART_ERR_TRUNCATED);
        HSART_NAME(HSART_ERR_CRC_MISMATCH);
        HSART_NAME(HSART_ERR_CORRUPT);
#undef HSART_NAME
    }
    return "HSART_ERR_UNKNOWN";
#endif
}
