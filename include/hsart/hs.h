/**
 * @file hs.h
 * @brief The vision module: hue x saturation binning and the HS descriptor.
 *
 * Integer only, no allocation, no global state. The definitions are those of
 * docs/contract.md sections 2 and 3, reproduced where each function is documented.
 *
 * Units and formats
 * - Pixels are 8-bit per channel (RGB565 is widened to 8 bits first).
 * - Bin index k = h * sat_bins + s (hue-major), 0 <= k < hue_bins * sat_bins.
 * - Descriptor elements are unorm16: v stands for v / 65535.
 */
#ifndef HSART_HS_H
#define HSART_HS_H

#include "hsart/api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest hue bin count. */
#define HSART_HS_MAX_HUE_BINS 32u
/** Largest saturation bin count. */
#define HSART_HS_MAX_SAT_BINS 16u
/** Largest number of bins of one patch (HSART_HS_MAX_HUE_BINS * HSART_HS_MAX_SAT_BINS). */
#define HSART_HS_MAX_BINS 512u
/** Largest grid columns, and rows. */
#define HSART_HS_MAX_GRID 16u
/** Largest image width or height, so that a patch's pixel count fits 32 bits. */
#define HSART_HS_MAX_IMAGE_SIDE 65535u

/** Pixel formats. Values are part of the ABI. */
typedef enum hsart_pixel_format {
    HSART_PIXEL_RGB888 = 0,   /**< 3 bytes: R, G, B */
    HSART_PIXEL_BGR888 = 1,   /**< 3 bytes: B, G, R (OpenCV's order) */
    HSART_PIXEL_RGBA8888 = 2, /**< 4 bytes: R, G, B, A (alpha ignored) */
    HSART_PIXEL_BGRA8888 = 3, /**< 4 bytes: B, G, R, A (alpha ignored) */
    HSART_PIXEL_RGB565 = 4    /**< 2 bytes, little-endian word, R in bits 15..11, G 10..5, B 4..0 */
} hsart_pixel_format_t;

/**
 * An image in caller memory; hsart only reads it.
 *
 * Pixel (x, y) starts at byte y * stride + x * hsart_pixel_size(format) of
 * data. Rows may be padded: stride >= width * hsart_pixel_size(format).
 * data needs no alignment (RGB565 words are read byte by byte).
 */
typedef struct hsart_image {
    const void *data;            /**< first byte of row 0 */
    uint32_t width;              /**< pixels, 1..HSART_HS_MAX_IMAGE_SIDE */
    uint32_t height;             /**< pixels, 1..HSART_HS_MAX_IMAGE_SIDE */
    size_t stride;               /**< bytes from the start of one row to the next */
    uint32_t format;             /**< layout of one pixel: an hsart_pixel_format_t value (a fixed-width
                                      field, so -fshort-enums does not change the layout) */
} hsart_image_t;

/**
 * @brief Bytes per pixel of a format.
 * @param format a pixel format
 * @return 2, 3 or 4; 0 for an unknown format
 */
HSART_API size_t hsart_pixel_size(hsart_pixel_format_t format);

/**
 * @brief Check an image's format, size, stride and pointer.
 * @param image the image
 * @return HSART_OK, HSART_ERR_NULL_POINTER, HSART_ERR_PIXEL_FORMAT,
 *         HSART_ERR_IMAGE_SIZE, HSART_ERR_STRIDE, or HSART_ERR_SIZE_OVERFLOW
 *         when the last byte's offset, (height-1)*stride + width*pixel size,
 *         does not fit in size_t.
 */
HSART_API hsart_status_t hsart_image_validate(const hsart_image_t *image);

/**
 * @brief Bin of one 8-bit RGB colour (docs/contract.md section 2).
 *
 * With V = max(r,g,b), m = min(r,g,b), C = V - m:
 * - s = 0 if V == 0, else min(NS - 1, floor(NS * C / V));
 * - h = 0 if C == 0; else num = G - B (+ 6C if negative) when V == R,
 *   B - R + 2C when V == G, R - G + 4C otherwise, and
 *   h = min(NH - 1, floor(NH * num / (6C)));
 * - returns h * NS + s.
 *
 * Scaling and overflow: all intermediates are below 2^32 (NS * C <= 4080,
 * NH * num <= 48928). The two divisions are exact, either by division (on a
 * Cortex-M with a fast divide instruction, or with HSART_NO_RECIP_TABLE) or
 * (elsewhere) by a proven 32-bit reciprocal from the generated table.
 *
 * Not checked here (this is the per-pixel primitive): out-of-range bin
 * counts give an unspecified bin, never undefined behaviour.
 * @param r        red, 0..255
 * @param g        green, 0..255
 * @param b        blue, 0..255
 * @param hue_bins NH, 1..HSART_HS_MAX_HUE_BINS
 * @param sat_bins NS, 1..HSART_HS_MAX_SAT_BINS
 * @return the bin h * NS + s, below NH * NS
 */
HSART_API uint32_t hsart_hs_bin(uint8_t r, uint8_t g, uint8_t b, uint32_t hue_bins, uint32_t sat_bins);

/**
 * @brief Bin index of every pixel of an image.
 *
 * @param image   any format, any stride (see hsart_image_t)
 * @param hue_bins 1..HSART_HS_MAX_HUE_BINS
 * @param sat_bins 1..HSART_HS_MAX_SAT_BINS
 * @param bins    out: width * height bin indices, row-major, no padding
 * @param bins_len elements available at bins
 * @return HSART_OK; the statuses of hsart_image_validate; HSART_ERR_HUE_BINS,
 *         HSART_ERR_SAT_BINS; HSART_ERR_BUFFER_TOO_SMALL. Nothing is written
 *         on error.
 */
HSART_API hsart_status_t hsart_hs_quantize(const hsart_image_t *image, uint32_t hue_bins, uint32_t sat_bins,
                                 uint16_t *bins, size_t bins_len);

/** Bytes of an RGB565 bin table: a bin for each of the 65,536 words, then 4 bytes naming its bins. */
#define HSART_HS_TABLE565_BYTES 65540u
/** Most bins an RGB565 bin table holds: one byte a word. */
#define HSART_HS_TABLE565_MAX_BINS 256u

/**
 * @brief The bin of every RGB565 word, for hsart_describe_config_t.table565.
 *
 * table[w] = hsart_hs_bin of word w widened to 8 bits a channel (as
 * hsart_describe widens it), for w = 0 .. 65535; then table[65536] =
 * hue_bins, table[65537] = sat_bins and table[65538 .. 65539] = "HT",
 * which hsart_describe checks against its configuration (the footer: it
 * does not read the 65,536 entries each frame, but refuses, while
 * counting, an entry at or beyond NH * NS). A table is a
 * lookup of the binning, never another binning: with it, hsart_describe
 * gives the same descriptor, at 13 to 20 instructions a counted RGB565
 * pixel instead of 73 to 79 on Cortex-M (docs/performance.md), for 64 KiB
 * of flash or RAM. Fill it once: at boot into RAM, or on a host into an array
 * linked into flash (tools/table565.py writes one as C).
 *
 * @param hue_bins  NH, 1..HSART_HS_MAX_HUE_BINS
 * @param sat_bins  NS, 1..HSART_HS_MAX_SAT_BINS, with NH * NS <= HSART_HS_TABLE565_MAX_BINS
 * @param table     out: HSART_HS_TABLE565_BYTES bytes
 * @param table_len bytes at table
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_HUE_BINS,
 *         HSART_ERR_SAT_BINS; HSART_ERR_BIN_TABLE (NH * NS above 256);
 *         HSART_ERR_BUFFER_TOO_SMALL. Nothing is written on error.
 */
HSART_API hsart_status_t hsart_hs_table565(uint32_t hue_bins, uint32_t sat_bins, uint8_t *table, size_t table_len);

/** Normalization of one patch histogram. Values are part of the ABI. */
typedef enum hsart_norm {
    HSART_NORM_SUM = 0, /**< d = round(c * 65535 / n_p): the patch's elements sum to about 65535 */
    HSART_NORM_MAX = 1  /**< d = round(c * 65535 / max_k c): the largest element is 65535 */
} hsart_norm_t;

/** hsart_describe_config_t.horizon value: use floor(height / 2). */
#define HSART_HORIZON_AUTO UINT32_MAX

/**
 * Descriptor configuration (docs/contract.md section 3). Start from
 * hsart_describe_config_default() and change what you need.
 *
 * The region of interest (the visual-attention window) is
 * (roi_x, roi_y, roi_width, roi_height) when use_roi is true, otherwise
 * (0, 0, width, horizon): the rows above the horizon.
 */
typedef struct hsart_describe_config {
    uint32_t hue_bins;  /**< NH, 1..HSART_HS_MAX_HUE_BINS; default 8 */
    uint32_t sat_bins;  /**< NS, 1..HSART_HS_MAX_SAT_BINS; default 4 */
    uint32_t grid_cols; /**< gx, 1..HSART_HS_MAX_GRID; default 2 */
    uint32_t grid_rows; /**< gy, 1..HSART_HS_MAX_GRID; default 2 */
    uint32_t step;      /**< count every step-th column and row of the ROI, >= 1; default 1 */
    uint32_t norm;      /**< an hsart_norm_t value (fixed width, as format); default HSART_NORM_SUM */
    bool use_roi;       /**< true: the roi_* fields; false (default): horizon */
    uint32_t roi_x;     /**< first column, pixels */
    uint32_t roi_y;     /**< first row, pixels */
    uint32_t roi_width; /**< columns, >= 1, roi_x + roi_width <= image width */
    uint32_t roi_height;/**< rows, >= 1, roi_y + roi_height <= image height */
    uint32_t horizon;   /**< rows above the horizon, 1..height, or HSART_HORIZON_AUTO (default) */
    const uint8_t *table565; /**< NULL (default), or a table of HSART_HS_TABLE565_BYTES from hsart_hs_table565
                                  for these bin counts: RGB565 pixels are then binned by one lookup each
                                  (the same bins; on x86 with AVX2 at step 1 the vector binning is faster
                                  and the table is not read). Read only; may be in flash. A build with
                                  HSART_NO_TABLE565 (options.h) refuses any table: HSART_ERR_BIN_TABLE */
} hsart_describe_config_t;

/** @brief The default configuration: 8 x 4 bins, 2 x 2 grid, step 1, sum, horizon at H/2. @return it */
HSART_API hsart_describe_config_t hsart_describe_config_default(void);

/** Descriptor length for a grid and bin counts, for static arrays (constant arguments only). */
#define HSART_DESCRIBE_LENGTH(grid_cols, grid_rows, hue_bins, sat_bins) \
    ((size_t)(grid_cols) * (size_t)(grid_rows) * (size_t)(hue_bins) * (size_t)(sat_bins))
/** Scratch length (uint32_t elements) of hsart_describe, for static arrays. */
#define HSART_DESCRIBE_SCRATCH_LENGTH(hue_bins, sat_bins) ((size_t)(hue_bins) * (size_t)(sat_bins))

/**
 * @brief Descriptor length gx * gy * NH * NS (elements).
 * @param config the configuration
 * @return the length, at most 16*16*512 = 131072; 0 when config is NULL or
 *         its bins or grid are out of range
 */
HSART_API size_t hsart_describe_length(const hsart_describe_config_t *config);

/**
 * @brief Scratch length of hsart_describe.
 * @param config the configuration
 * @return NH * NS (uint32_t elements); 0 when config is NULL or the bins are out of range
 */
HSART_API size_t hsart_describe_scratch_length(const hsart_describe_config_t *config);

/**
 * @brief Check a configuration against an image, before any pixel is read.
 *
 * Each bad combination has its own status, tested in this order:
 * the image (see hsart_image_validate), HSART_ERR_NULL_POINTER (config),
 * HSART_ERR_HUE_BINS, HSART_ERR_SAT_BINS, HSART_ERR_GRID, HSART_ERR_STEP,
 * HSART_ERR_NORM, HSART_ERR_BIN_TABLE (table565 not a table of
 * hsart_hs_table565 for these bin counts, or any table in a build with
 * HSART_NO_TABLE565), HSART_ERR_ROI or
 * HSART_ERR_HORIZON, HSART_ERR_EMPTY_PATCH.
 * @param image  the image
 * @param config the configuration
 * @return HSART_OK or the first of those statuses that applies
 */
HSART_API hsart_status_t hsart_describe_validate(const hsart_image_t *image, const hsart_describe_config_t *config);

/**
 * @brief The HS descriptor of an image (docs/contract.md section 3).
 *
 * Patch (i, j) of the gx x gy grid covers columns
 * [x0 + floor(i*w/gx), x0 + floor((i+1)*w/gx)) and rows
 * [y0 + floor(j*h/gy), y0 + floor((j+1)*h/gy)) of the ROI (x0, y0, w, h);
 * pixel (x, y) counts when (x - x0) and (y - y0) are multiples of step.
 * out[p * NH*NS + k] is the normalized count of bin k in patch p = j*gx + i
 * (row-major, top-left first).
 *
 * Scaling and overflow: counts are uint32 (a patch has fewer than 2^32
 * pixels since each side is <= 65535); normalization computes
 * (c * 65535 + floor(n / 2)) / n in 64 bits, rounding half up, where n is
 * n_p (sum) or the patch's largest count (max). Results are <= 65535.
 *
 * Cost: about c_px * P + c_0 instructions, P the counted pixels
 * (ceil(w / step) * ceil(h / step) of the ROI). At RGB565, 8 x 4 bins and
 * 2 x 2 patches, built with -Os: c_px = 79 (Cortex-M0+, the reciprocal
 * table), 68 (Cortex-M3 and M4F, the divide instruction); c_0 = 40,500
 * (M0+, which divides in software: the normalization's divisions) and
 * 30,000 (M3, M4F). 160 x 120 (P = 9,600): 0.80 M instructions on the M0+,
 * 0.68 M on the M3 and M4F. With an RGB565 bin
 * table (table565): c_px = 20 (M0+), 13 (M3) and 15 (M4F), the same c_0;
 * 0.23 M, 0.16 M and 0.17 M at 160 x 120. Instructions, not cycles, counted under
 * QEMU (examples/firmware/bench.py, docs/performance.md).
 *
 * @param image       the image (any format and stride, see hsart_image_t)
 * @param config      the configuration
 * @param scratch     caller memory of hsart_describe_scratch_length() uint32_t
 * @param scratch_len elements at scratch
 * @param out         out: hsart_describe_length() elements
 * @param out_len     elements at out
 * @return HSART_OK; any status of hsart_describe_validate;
 *         HSART_ERR_NULL_POINTER or HSART_ERR_BUFFER_TOO_SMALL for scratch
 *         or out. Nothing is written to out on error, but for
 *         HSART_ERR_BIN_TABLE from a table entry at or beyond NH * NS found
 *         while counting (a table whose footer is intact and whose entries
 *         are not): out is then all zero.
 */
HSART_API hsart_status_t hsart_describe(const hsart_image_t *image, const hsart_describe_config_t *config,
                              uint32_t *scratch, size_t scratch_len, uint16_t *out, size_t out_len);

#ifdef __cplusplus
}
#endif

#endif /* HSART_HS_H */
