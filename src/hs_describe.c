/* The HS descriptor: per-patch hue x saturation histograms (SPEC section 2). */
#include <stdint.h>
#include <string.h>

#include "div_internal.h"
#include "hs_bin_run.h"
#include "hs_internal.h"

/* The region of interest in pixels, resolved from the configuration. */
typedef struct roi {
    uint32_t x, y, width, height;
} roi_t;

hsart_describe_config_t hsart_describe_config_default(void)
{
    hsart_describe_config_t c;
    memset(&c, 0, sizeof c);
    c.hue_bins = 8;
    c.sat_bins = 4;
    c.grid_cols = 2;
    c.grid_rows = 2;
    c.step = 1;
    c.norm = HSART_NORM_SUM;
    c.use_roi = false;
    c.horizon = HSART_HORIZON_AUTO;
    return c;
}

static bool bins_valid(const hsart_describe_config_t *c)
{
    return c->hue_bins >= 1 && c->hue_bins <= HSART_HS_MAX_HUE_BINS && c->sat_bins >= 1 &&
           c->sat_bins <= HSART_HS_MAX_SAT_BINS;
}

static bool grid_valid(const hsart_describe_config_t *c)
{
    return c->grid_cols >= 1 && c->grid_cols <= HSART_HS_MAX_GRID && c->grid_rows >= 1 &&
           c->grid_rows <= HSART_HS_MAX_GRID;
}

size_t hsart_describe_scratch_length(const hsart_describe_config_t *config)
{
    if (config == NULL || !bins_valid(config)) {
        return 0;
    }
    return HSART_DESCRIBE_SCRATCH_LENGTH(config->hue_bins, config->sat_bins);
}

size_t hsart_describe_length(const hsart_describe_config_t *config)
{
    if (config == NULL || !bins_valid(config) || !grid_valid(config)) {
        return 0;
    }
    return HSART_DESCRIBE_LENGTH(config->grid_cols, config->grid_rows, config->hue_bins, config->sat_bins);
}

/* Number of multiples of step in [begin, end): offsets counted in a patch. */
static uint32_t counted(uint32_t begin, uint32_t end, uint32_t step)
{
    uint32_t first = begin / step + (begin % step != 0);
    uint32_t past = end / step + (end % step != 0);
    return past > first ? past - first : 0;
}

/*
 * The first multiple of step at or after begin. Only called for a non-empty
 * patch, where that multiple is below the patch end (< 65536): no overflow.
 */
static uint32_t first_multiple(uint32_t begin, uint32_t step)
{
    return (begin / step + (begin % step != 0)) * step;
}

/* Start offset (from the ROI origin) of cell `i` of `n` over `length`. */
static uint32_t split(uint32_t i, uint32_t length, uint32_t n)
{
    /* i <= 16 and length <= 65535: the product fits in 32 bits. */
    return i * length / n;
}

static hsart_status_t resolve_roi(const hsart_image_t *image, const hsart_describe_config_t *c, roi_t *roi)
{
    if (c->use_roi) {
        if (c->roi_width == 0 || c->roi_height == 0 || c->roi_x >= image->width ||
            c->roi_y >= image->height || c->roi_width > image->width - c->roi_x ||
            c->roi_height > image->height - c->roi_y) {
            return HSART_ERR_ROI;
        }
        roi->x = c->roi_x;
        roi->y = c->roi_y;
        roi->width = c->roi_width;
        roi->height = c->roi_height;
        return HSART_OK;
    }
    roi->x = 0;
    roi->y = 0;
    roi->width = image->width;
    if (c->horizon == HSART_HORIZON_AUTO) {
        roi->height = image->height / 2u;
        /* A one-row image has no rows above its middle. */
        return roi->height == 0 ? HSART_ERR_HORIZON : HSART_OK;
    }
    if (c->horizon == 0 || c->horizon > image->height) {
        return HSART_ERR_HORIZON;
    }
    roi->height = c->horizon;
    return HSART_OK;
}

static hsart_status_t validate(const hsart_image_t *image, const hsart_describe_config_t *c, roi_t *roi)
{
    hsart_status_t status = hsart_image_validate(image);
    uint32_t i;

    if (status != HSART_OK) {
        return status;
    }
    if (c == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (c->hue_bins == 0 || c->hue_bins > HSART_HS_MAX_HUE_BINS) {
        return HSART_ERR_HUE_BINS;
    }
    if (c->sat_bins == 0 || c->sat_bins > HSART_HS_MAX_SAT_BINS) {
        return HSART_ERR_SAT_BINS;
    }
    if (!grid_valid(c)) {
        return HSART_ERR_GRID;
    }
    if (c->step == 0) {
        return HSART_ERR_STEP;
    }
    if (c->norm != HSART_NORM_SUM && c->norm != HSART_NORM_MAX) {
        return HSART_ERR_NORM;
    }
    status = resolve_roi(image, c, roi);
    if (status != HSART_OK) {
        return status;
    }
    /* Every patch counts cols(i) * rows(j) pixels: none may be zero. */
    for (i = 0; i < c->grid_cols; i++) {
        if (counted(split(i, roi->width, c->grid_cols), split(i + 1, roi->width, c->grid_cols), c->step) == 0) {
            return HSART_ERR_EMPTY_PATCH;
        }
    }
    for (i = 0; i < c->grid_rows; i++) {
        if (counted(split(i, roi->height, c->grid_rows), split(i + 1, roi->height, c->grid_rows), c->step) == 0) {
            return HSART_ERR_EMPTY_PATCH;
        }
    }
    return HSART_OK;
}

hsart_status_t hsart_describe_validate(const hsart_image_t *image, const hsart_describe_config_t *config)
{
    roi_t roi;
    return validate(image, config, &roi);
}

/* A rectangle of counted pixels: columns x0, x0+step, ... (n of them), same for rows. */
typedef struct patch {
    uint32_t x0, columns, y0, rows;
} patch_t;

#if HSART_SIMD_SSE2
/*
 * Pixels binned per call of hs_bin_run (bins on the stack, 128 bytes), and
 * the histograms that count them in turn: consecutive pixels often share a
 * bin (sky), and one histogram would make every increment wait for the last.
 */
#define COUNT_RUN 64u
#define COUNT_HISTOGRAMS 4u
#define COUNT_MAX_BINS 64u /* the interleaved histograms' size: 1 KiB of stack */
#endif

/*
 * Count the bins of one patch of an 8-bit format. Called with constant
 * offsets (see count_patch) so that the compiler specialises each format.
 */
static inline void count_888(const hsart_image_t *image, const patch_t *p, uint32_t step, uint32_t ro,
                             uint32_t go, uint32_t bo, uint32_t size, uint32_t nh, uint32_t ns,
                             uint32_t *hist)
{
    const size_t advance = (size_t)step * size;
    uint32_t y, x;
#if HSART_SIMD_SSE2
    if (step == 1u && nh * ns <= COUNT_MAX_BINS) {
        uint32_t counts[COUNT_HISTOGRAMS][COUNT_MAX_BINS];
        uint16_t bins[COUNT_RUN];
        uint32_t k, i;
        memset(counts, 0, sizeof counts);
        for (y = 0; y < p->rows; y++) {
            const uint8_t *px =
                (const uint8_t *)image->data + (size_t)(p->y0 + y) * image->stride + (size_t)p->x0 * size;
            for (x = 0; x < p->columns; x += COUNT_RUN) {
                const uint32_t run = p->columns - x < COUNT_RUN ? p->columns - x : COUNT_RUN;
                hs_bin_run(px + (size_t)x * size, run, size, ro, go, bo, nh, ns, bins);
                for (i = 0; i + COUNT_HISTOGRAMS <= run; i += COUNT_HISTOGRAMS) {
                    counts[0][bins[i]]++;
                    counts[1][bins[i + 1u]]++;
                    counts[2][bins[i + 2u]]++;
                    counts[3][bins[i + 3u]]++;
                }
                for (; i < run; i++) {
                    counts[0][bins[i]]++;
                }
            }
        }
        for (k = 0; k < nh * ns; k++) {
            hist[k] += counts[0][k] + counts[1][k] + counts[2][k] + counts[3][k];
        }
        return;
    }
#endif
    for (y = 0; y < p->rows; y++) {
        const uint8_t *px = (const uint8_t *)image->data + (size_t)(p->y0 + y * step) * image->stride +
                            (size_t)p->x0 * size;
        for (x = 0; x < p->columns; x++, px += advance) {
            hist[hs_bin(px[ro], px[go], px[bo], nh, ns)]++;
        }
    }
}

static void count_565(const hsart_image_t *image, const patch_t *p, uint32_t step, uint32_t nh, uint32_t ns,
                      uint32_t *hist)
{
    uint32_t y, x;
    for (y = 0; y < p->rows; y++) {
        const uint8_t *px = (const uint8_t *)image->data + (size_t)(p->y0 + y * step) * image->stride +
                            (size_t)p->x0 * 2u;
        for (x = 0; x < p->columns; x++, px += (size_t)2u * step) {
            uint32_t r, g, b;
            hs_load_rgb565(px, &r, &g, &b);
            hist[hs_bin(r, g, b, nh, ns)]++;
        }
    }
}

static void count_patch(const hsart_image_t *image, const patch_t *p, const hsart_describe_config_t *c,
                        uint32_t *hist)
{
    const uint32_t nh = c->hue_bins, ns = c->sat_bins, step = c->step;
    switch (image->format) {
    case HSART_PIXEL_RGB888:
        count_888(image, p, step, 0, 1, 2, 3, nh, ns, hist);
        break;
    case HSART_PIXEL_BGR888:
        count_888(image, p, step, 2, 1, 0, 3, nh, ns, hist);
        break;
    case HSART_PIXEL_RGBA8888:
        count_888(image, p, step, 0, 1, 2, 4, nh, ns, hist);
        break;
    case HSART_PIXEL_BGRA8888:
        count_888(image, p, step, 2, 1, 0, 4, nh, ns, hist);
        break;
    case HSART_PIXEL_RGB565:
        count_565(image, p, step, nh, ns, hist);
        break;
    }
}

/* out[k] = floor((hist[k] * 65535 + floor(n / 2)) / n), n >= 1; 64-bit, result <= 65535 when hist[k] <= n. */
static void normalize(const uint32_t *hist, size_t bins, uint32_t n, uint16_t *out)
{
    size_t k;
    for (k = 0; k < bins; k++) {
        out[k] = (uint16_t)hsart_div_small((uint64_t)hist[k] * 65535u + n / 2u, n, 17u); /* < 2^17 */
    }
}

hsart_status_t hsart_describe(const hsart_image_t *image, const hsart_describe_config_t *config,
                              uint32_t *scratch, size_t scratch_len, uint16_t *out, size_t out_len)
{
    roi_t roi;
    hsart_status_t status = validate(image, config, &roi);
    const size_t bins = hsart_describe_scratch_length(config);
    uint32_t i, j;

    if (status != HSART_OK) {
        return status;
    }
    if (scratch == NULL || out == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (scratch_len < bins || out_len < hsart_describe_length(config)) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    for (j = 0; j < config->grid_rows; j++) {
        const uint32_t top = split(j, roi.height, config->grid_rows);
        const uint32_t bottom = split(j + 1, roi.height, config->grid_rows);
        for (i = 0; i < config->grid_cols; i++) {
            const uint32_t left = split(i, roi.width, config->grid_cols);
            const uint32_t right = split(i + 1, roi.width, config->grid_cols);
            const uint32_t step = config->step;
            patch_t p;
            uint32_t n;
            size_t k;

            p.x0 = roi.x + first_multiple(left, step);
            p.columns = counted(left, right, step);
            p.y0 = roi.y + first_multiple(top, step);
            p.rows = counted(top, bottom, step);

            memset(scratch, 0, bins * sizeof *scratch);
            count_patch(image, &p, config, scratch);

            n = p.columns * p.rows; /* <= 65535^2 < 2^32 */
            if (config->norm == HSART_NORM_MAX) {
                n = 0;
                for (k = 0; k < bins; k++) {
                    n = scratch[k] > n ? scratch[k] : n;
                }
            }
            normalize(scratch, bins, n, out + ((size_t)j * config->grid_cols + i) * bins);
        }
    }
    return HSART_OK;
}
