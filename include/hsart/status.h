/**
 * @file status.h
 * @brief Status codes returned by every hsart function that can fail.
 *
 * HSART_OK is zero; every error is negative and names one distinct cause, so
 * that a caller (or the Python shim) can tell exactly what was wrong. One
 * positive value, HSART_IN_PROGRESS, is no error: a stepped operation
 * (hsart_journal_step) has steps left.
 *
 * Outputs on error: a call that returns an error writes none of its output
 * parameters and changes no instance, except where its comment says
 * otherwise: the init functions, which leave the instance zeroed or marked
 * uninitialized; hsart_art_present's HSART_ERR_MEMORY_FULL, which writes
 * the result; and the loads whose source fails or changes between their
 * check and their copy, which leave the destination empty rather than half
 * loaded (persist.h, snapshot.h, journal.h).
 * The numeric values are part of the ABI: new codes are only ever appended.
 */
#ifndef HSART_STATUS_H
#define HSART_STATUS_H

#include "hsart/api.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Every status an hsart function returns (values are part of the ABI). */
typedef enum hsart_status {
    HSART_OK = 0,
    HSART_IN_PROGRESS = 1, /**< not an error: a stepped save has steps left (journal.h) */
    /* Arguments common to all modules. */
    HSART_ERR_NULL_POINTER = -1,     /**< a required pointer is NULL */
    HSART_ERR_BUFFER_TOO_SMALL = -2, /**< an output or scratch buffer is shorter than required */
    HSART_ERR_SIZE_OVERFLOW = -3,    /**< a size computation does not fit in size_t / uint32_t */
    /* Images and the descriptor (hs.h). */
    HSART_ERR_PIXEL_FORMAT = -10, /**< unknown pixel format */
    HSART_ERR_IMAGE_SIZE = -11,   /**< width or height is 0 or above HSART_HS_MAX_IMAGE_SIDE */
    HSART_ERR_STRIDE = -12,       /**< row stride smaller than width * bytes per pixel */
    HSART_ERR_HUE_BINS = -13,     /**< hue bins 0 or above HSART_HS_MAX_HUE_BINS */
    HSART_ERR_SAT_BINS = -14,     /**< saturation bins 0 or above HSART_HS_MAX_SAT_BINS */
    HSART_ERR_GRID = -15,         /**< grid columns or rows 0 or above HSART_HS_MAX_GRID */
    HSART_ERR_STEP = -16,         /**< pixel step 0 */
    HSART_ERR_ROI = -17,          /**< region of interest empty or outside the image */
    HSART_ERR_HORIZON = -18,      /**< horizon row 0 or below the last image row */
    HSART_ERR_EMPTY_PATCH = -19,  /**< some patch of the grid counts no pixel */
    HSART_ERR_NORM = -20,         /**< unknown normalization */
    HSART_ERR_BIN_TABLE = -21,    /**< an RGB565 bin table made for other bin counts, or not made by
                                       hsart_hs_table565, or any in a build with HSART_NO_TABLE565 (options.h); or
                                       bin counts above 256 bins for one */
    /* The visual memory (art.h). */
    HSART_ERR_DIMENSION = -30,         /**< descriptor length 0 or above HSART_ART_MAX_DIM */
    HSART_ERR_CHOICE = -31,            /**< choice parameter alpha_q is 0 */
    HSART_ERR_LEARNING_RATE = -32,     /**< learning rate beta_q is 0 */
    HSART_ERR_MEMORY_FULL = -33,       /**< a new cell is needed but the memory holds capacity cells */
    HSART_ERR_DESCRIPTOR_LENGTH = -34, /**< descriptor length differs from the memory's dimension */
    HSART_ERR_NOT_INITIALIZED = -35,   /**< the instance was not set up by its init function */
    HSART_ERR_CAPACITY = -36,          /**< capacity above HSART_ART_MAX_CAPACITY */
    HSART_ERR_MAP = -37,               /**< a map cannot be read in place (a big-endian host, an odd address),
                                            or a load would overwrite a memory's map (map.h) */
    HSART_ERR_WEIGHT_BITS = -38,       /**< weight_bits not 0, 8 or 16, or a descriptor, blob or map of the other
                                            weight format than the memory's (art.h), or of the format a
                                            build with HSART_WEIGHT_BITS left out (options.h) */
    /* Loop-closure detection (loop.h). */
    HSART_ERR_LOOP_CONFIG = -40, /**< a loop-detector parameter is out of its documented range */
    HSART_ERR_FRAME_ORDER = -41, /**< a frame that does not follow the previous one (loop.h, seq.h) */
    HSART_ERR_NO_CELL = -42,     /**< a result without a cell (recognise-only) given to the sequence matcher */
    /* Persistence (persist.h, journal.h). */
    HSART_ERR_BAD_MAGIC = -50,           /**< data does not start with the hsart magic */
    HSART_ERR_UNSUPPORTED_VERSION = -51, /**< format version not known to this build */
    HSART_ERR_HEADER_LENGTH = -52,       /**< header length field inconsistent */
    HSART_ERR_TRUNCATED = -53,           /**< data shorter than its header announces */
    HSART_ERR_CRC_MISMATCH = -54,        /**< CRC-32 does not match the content */
    HSART_ERR_CORRUPT = -55,             /**< a field is out of its valid range */
    HSART_ERR_FLASH = -56,               /**< a flash callback reported a failure */
    HSART_ERR_NO_SNAPSHOT = -57,         /**< no journal slot holds a complete, valid snapshot */
    HSART_ERR_FLASH_LAYOUT = -58,        /**< sector size 0, a bad program unit, or slots not whole sectors or past 2^32 */
    HSART_ERR_CHANGED = -59              /**< the memory or tracker changed during a stepped save (journal.h) */
} hsart_status_t;

/**
 * @brief The name of a status, e.g. "HSART_ERR_STRIDE".
 *
 * Always returns a valid NUL-terminated string in read-only memory; unknown
 * values give "HSART_ERR_UNKNOWN". With HSART_NO_ERRMSG defined (see
 * options.h) every status gives the empty string and the table is removed.
 * @param status any value, an hsart_status_t or not
 * @return the status's name
 */
HSART_API const char *hsart_status_str(int status);

#ifdef __cplusplus
}
#endif

#endif /* HSART_STATUS_H */
