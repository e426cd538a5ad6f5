/* The HS descriptor: per-patch hue x saturation histograms (docs/contract.md section 3). */
#include <stdint.h>
#include <string.h>

#include "compiler.h"
#include "div_internal.h"
#include "hs_bin_run.h"
#include "hs_internal.h"

/* The region of interest in pixels, resolved from the configuration. */
typedef struct roi {
    uint32_t x, y, width, height;
} roi_t;

hsart_describe_config_t hsart_describe_config_default(void)
{
    /* A constant copied out: smaller in flash than the stores that would build it. */
    static const hsart_describe_config_t defaults = HS_DESCRIBE_CONFIG_DEFAULTS;
    return defaults;
}

static bool bins_valid(const hsart_describe_config_t *c)
{
    return hs_bins_status(c->hue_bins, c->sat_bins) == HSART_OK;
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

hsart_status_t hs_describe_shape_status(const hsart_describe_config_t *c)
{
    const hsart_status_t status = hs_bins_status(c->hue_bins, c->sat_bins);
    return status != HSART_OK || grid_valid(c) ? status : HSART_ERR_GRID;
}

size_t hsart_describe_length(const hsart_describe_config_t *config)
{
    if (config == NULL || hs_describe_shape_status(config) != HSART_OK) {
        return 0;
    }
    return HSART_DESCRIBE_LENGTH(config->grid_cols, config->grid_rows, config->hue_bins, config->sat_bins);
}

/* Start offset (from the ROI origin) of cell `i` of `n` over `length`. */
static uint32_t split(uint32_t i, uint32_t length, uint32_t n)
{
    /* i <= 16 and length <= 65535: the product fits in 32 bits. */
    return i * length / n;
}

/* ceil(x / step): the multiples of step below x. */
static uint32_t multiples_below(uint32_t x, uint32_t step)
{
    return x / step + (x % step != 0);
}

/*
 * Part i of the n parts of a side of `length` pixels: the number of its offsets counted at `step` (the
 * multiples of step in [split(i), split(i + 1))), and in *first the first of them. *first is meaningful
 * only for a part that counts any: then it is below the part's end (< 65536), and cannot overflow.
 */
static uint32_t part_counted(uint32_t i, uint32_t n, uint32_t length, uint32_t step, uint32_t *first)
{
    const uint32_t first_index = multiples_below(split(i, length, n), step);
    const uint32_t past = multiples_below(split(i + 1u, length, n), step);
    *first = first_index * step;
    return past > first_index ? past - first_index : 0;
}

/* 1 when each of the n parts of a side of `length` pixels counts at least one pixel at `step`. */
static HSART_NOINLINE int every_part_counted(uint32_t length, uint32_t n, uint32_t step)
{
    uint32_t i, first;
    for (i = 0; i < n; i++) {
        if (part_counted(i, n, length, step, &first) == 0) {
            return 0;
        }
    }
    return 1;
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

hsart_status_t hs_table565_status(const hsart_describe_config_t *c)
{
#ifdef HSART_NO_TABLE565 /* options.h: this build bins every pixel, so any table is refused */
    return c->table565 == NULL ? HSART_OK : HSART_ERR_BIN_TABLE;
#else
    return c->table565 == NULL || hs_table565_is_for(c->table565, c->hue_bins, c->sat_bins) ? HSART_OK
                                                                                            : HSART_ERR_BIN_TABLE;
#endif
}

static hsart_status_t validate(const hsart_image_t *image, const hsart_describe_config_t *c, roi_t *roi)
{
    hsart_status_t status = hsart_image_validate(image);

    if (status != HSART_OK) {
        return status;
    }
    if (c == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = hs_describe_shape_status(c);
    if (status != HSART_OK) {
        return status;
    }
    if (c->step == 0) {
        return HSART_ERR_STEP;
    }
    if (c->norm != HSART_NORM_SUM && c->norm != HSART_NORM_MAX) {
        return HSART_ERR_NORM;
    }
    status = hs_table565_status(c);
    if (status != HSART_OK) {
        return status;
    }
    status = resolve_roi(image, c, roi);
    if (status != HSART_OK) {
        return status;
    }
    /* Every patch counts cols(i) * rows(j) pixels: none may be zero. */
    if (!every_part_counted(roi->width, c->grid_cols, c->step) ||
        !every_part_counted(roi->height, c->grid_rows, c->step)) {
        return HSART_ERR_EMPTY_PATCH;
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

/* Row `row` of patch p's first counted pixel, for pixels of `size` bytes: the row is the patch's y0 + row. A
 * row's last counted pixel is (columns - 1) * step pixels on: the loops stop there, so that no pointer past
 * the image is formed (on its last row, x0 + columns * step may lie beyond it when step > 1). */
static inline const uint8_t *patch_row(const hsart_image_t *image, const patch_t *p, uint32_t row, size_t size)
{
    return (const uint8_t *)image->data + (size_t)(p->y0 + row) * image->stride + (size_t)p->x0 * size;
}

/*
 * Count the bins of one patch of an 8-bit format, its channels at byte
 * offsets ro, go, bo of pixels of `size` bytes. One loop serves the four
 * formats: an index register costs a load no more than a constant offset.
 */
static inline void count_888(const hsart_image_t *image, const patch_t *p, uint32_t step, uint32_t ro,
                             uint32_t go, uint32_t bo, uint32_t size, uint32_t nh, uint32_t ns,
                             uint32_t *hist)
{
    const size_t advance = (size_t)step * size;
    uint32_t y;
#if HSART_SIMD_SSE2
    if (step == 1u && nh * ns <= COUNT_MAX_BINS) {
        uint32_t counts[COUNT_HISTOGRAMS][COUNT_MAX_BINS];
        uint16_t bins[COUNT_RUN];
        uint32_t k, i, x;
        memset(counts, 0, sizeof counts);
        for (y = 0; y < p->rows; y++) {
            const uint8_t *px = patch_row(image, p, y, size);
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
        const uint8_t *px = patch_row(image, p, y * step, size);
        const uint8_t *const last = px + (p->columns - 1u) * advance; /* columns >= 1 (validate) */
        for (;;) {
            hist[hs_bin(px[ro], px[go], px[bo], nh, ns)]++;
            if (px == last) {
                break;
            }
            px += advance;
        }
    }
}

#if HSART_SIMD_AVX2
/*
 * AVX2 (the CPU has it, simd.h): sixteen pixels binned per step
 * (hs_bin_run.h), then counted.
 * - Up to COUNT_PAIR_BINS bins, in pairs: one vpmaddwd makes the eight
 *   indices a * K + b of adjacent bins a, b (K = NH * NS), and one
 *   increment of a K x K pair histogram counts two pixels. Two pair
 *   histograms take the increments in turn, so that a run of equal pairs
 *   (sky) makes two chains of stores, not one; they are folded back into
 *   the K bins (row and column sums) once per patch. 8 KiB of stack.
 * - More bins: one increment per pixel, into COUNT_HISTOGRAMS interleaved
 *   histograms (up to 8 KiB).
 * A row's last 1-15 pixels are binned as the row's last sixteen, the
 * lanes counted already set to bin 0; in a row of fewer than sixteen, they
 * are copied into a zeroed block, whose padding is black, bin 0. Either
 * way 16 - tail pixels too many are counted in bin 0 per row, and taken
 * off at the end. Nothing outside the patch's rows is read; the software
 * prefetch (a hint, never a fault) touches the same columns a few rows
 * below, inside the image.
 */
#define COUNT_PAIR_BINS 32u
#define COUNT_PAIR_COPIES 2u
/* Entries between the copies, so that the same entry of two copies is never 4 KiB apart (4K aliasing). */
#define COUNT_SKEW 16u
/* Prefetch distance: about this many bytes of the patch ahead, at least one row and at most ..._ROWS. */
#define COUNT_PREFETCH_BYTES 3072u
#define COUNT_PREFETCH_ROWS 16u
/* Entries of the counting array: two pair histograms, or COUNT_HISTOGRAMS histograms of up to 512 bins. */
#define COUNT_PAIR_ENTRIES (COUNT_PAIR_COPIES * (COUNT_PAIR_BINS * COUNT_PAIR_BINS + COUNT_SKEW))
#define COUNT_SINGLE_ENTRIES (COUNT_HISTOGRAMS * (HSART_HS_MAX_BINS + COUNT_SKEW))
#define COUNT_ENTRIES (COUNT_PAIR_ENTRIES > COUNT_SINGLE_ENTRIES ? COUNT_PAIR_ENTRIES : COUNT_SINGLE_ENTRIES)

static const uint16_t count_keep[32] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                        0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu,
                                        0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu, 0xFFFFu};

/* Count sixteen bins: in pairs (into two copies) or one by one (into four); copy c starts at counts + c * copy. */
__attribute__((target("avx2"), always_inline)) static inline void count_sixteen_avx2(__m256i bins, bool paired,
                                                                                   __m256i weights,
                                                                                   uint32_t *counts,
                                                                                   uint32_t copy)
{
    uint32_t i;
    if (paired) {
        uint32_t index[8];
        _mm256_storeu_si256((__m256i *)(void *)index, _mm256_madd_epi16(bins, weights));
        for (i = 0; i < 8u; i += 2u) {
            counts[index[i]]++;
            counts[copy + index[i + 1u]]++;
        }
    } else {
        uint16_t run[16];
        _mm256_storeu_si256((__m256i *)(void *)run, bins);
        for (i = 0; i < 16u; i += 4u) {
            counts[run[i]]++;
            counts[copy + run[i + 1u]]++;
            counts[2u * copy + run[i + 2u]]++;
            counts[3u * copy + run[i + 3u]]++;
        }
    }
}

__attribute__((target("avx2"), always_inline)) static inline void count_avx2_body(const hsart_image_t *image,
                                                                                 const patch_t *p, uint32_t size,
                                                                                 uint32_t ro, uint32_t go,
                                                                                 uint32_t bo, uint32_t nh,
                                                                                 uint32_t ns, uint32_t *hist)
{
    /* Pair histograms, or COUNT_HISTOGRAMS histograms of up to HSART_HS_MAX_BINS bins: 8 KiB either way. */
    uint32_t counts[COUNT_ENTRIES];
    const uint32_t k = nh * ns, blocks = p->columns / 16u, tail = p->columns % 16u;
    const bool paired = k <= COUNT_PAIR_BINS;
    const uint32_t copy = (paired ? k * k : k) + COUNT_SKEW; /* offset of the second copy */
    const uint32_t row_bytes = p->columns * size; /* 2 .. 4 * 65535 */
    const uint32_t rows_in = COUNT_PREFETCH_BYTES / row_bytes;
    const uint32_t ahead_rows = rows_in < 1u ? 1u : rows_in > COUNT_PREFETCH_ROWS ? COUNT_PREFETCH_ROWS : rows_in;
    const __m256i weights = _mm256_set1_epi32((int)((1u << 16) | k)); /* a * K + b * 1 */
    /* Lanes 16 - tail .. 15 kept: keep[i] = 0xFFFF for i >= 16 - tail. */
    const __m256i keep = _mm256_loadu_si256((const __m256i *)(const void *)(count_keep + tail));
    hs_unpack_avx2_t u;
    uint32_t y, x, a, b;

    if (size != 2u) {
        hs_unpack_init_avx2(&u, size, ro, go, bo);
    }
    memset(counts, 0, (size_t)(paired ? COUNT_PAIR_COPIES : COUNT_HISTOGRAMS) * copy * sizeof counts[0]);
    for (y = 0; y < p->rows; y++) {
        const uint8_t *px = patch_row(image, p, y, size);
        __m256i cr, cg, cb;
        if (p->y0 + y + ahead_rows < image->height) {
            const uint8_t *const below = px + (size_t)ahead_rows * image->stride;
            for (x = 0; x < row_bytes; x += 64u) {
                _mm_prefetch((const char *)(below + x), _MM_HINT_T0);
            }
            _mm_prefetch((const char *)(below + row_bytes - 1u), _MM_HINT_T0);
        }
        for (x = 0; x < blocks; x++, px += (size_t)16u * size) {
            hs_load_sixteen_avx2(px, &u, size, &cr, &cg, &cb);
            count_sixteen_avx2(hs_bin_sixteen_avx2(cr, cg, cb, nh, ns), paired, weights, counts, copy);
        }
        if (tail != 0 && blocks != 0) {
            /* The row's last sixteen pixels again, the first 16 - tail (counted above) masked to bin 0. */
            hs_load_sixteen_avx2(px - (size_t)(16u - tail) * size, &u, size, &cr, &cg, &cb);
            count_sixteen_avx2(_mm256_and_si256(hs_bin_sixteen_avx2(cr, cg, cb, nh, ns), keep), paired, weights,
                               counts, copy);
        } else if (tail != 0) {
            uint8_t last[64] = {0};
            memcpy(last, px, (size_t)tail * size);
            hs_load_sixteen_avx2(last, &u, size, &cr, &cg, &cb);
            count_sixteen_avx2(hs_bin_sixteen_avx2(cr, cg, cb, nh, ns), paired, weights, counts, copy);
        }
    }
    if (paired) {
        /* Pair (a, b) counts once for bin a (row sums) and once for bin b (column sums). */
        for (a = 0; a < k; a++) {
            uint32_t row = 0;
            for (b = 0; b < k; b++) {
                const uint32_t n = counts[a * k + b] + counts[copy + a * k + b];
                row += n;
                hist[b] += n;
            }
            hist[a] += row;
        }
    } else {
        for (b = 0; b < k; b++) {
            hist[b] += counts[b] + counts[copy + b] + counts[2u * copy + b] + counts[3u * copy + b];
        }
    }
    /* The padding's black pixels, modulo 2^32: hist[0] held at least that many. */
    hist[0] -= p->rows * (tail != 0 ? 16u - tail : 0u);
}

/* Count the bins of one patch at step 1, specialised for each pixel size and for the default 8 x 4 bins. */
__attribute__((target("avx2"))) static void count_avx2(const hsart_image_t *image, const patch_t *p,
                                                       uint32_t nh, uint32_t ns, uint32_t *hist)
{
    const hs_channel_offsets_t *o = hs_channel_offsets((hsart_pixel_format_t)image->format);
    const int fixed = nh == 8u && ns == 4u;
    switch (o->size) {
    case 2u:
        fixed ? count_avx2_body(image, p, 2u, 0, 0, 0, 8u, 4u, hist)
              : count_avx2_body(image, p, 2u, 0, 0, 0, nh, ns, hist);
        break;
    case 3u:
        fixed ? count_avx2_body(image, p, 3u, o->r, o->g, o->b, 8u, 4u, hist)
              : count_avx2_body(image, p, 3u, o->r, o->g, o->b, nh, ns, hist);
        break;
    default:
        fixed ? count_avx2_body(image, p, 4u, o->r, o->g, o->b, 8u, 4u, hist)
              : count_avx2_body(image, p, 4u, o->r, o->g, o->b, nh, ns, hist);
        break;
    }
}
#endif

static void count_565(const hsart_image_t *image, const patch_t *p, uint32_t step, uint32_t nh, uint32_t ns,
                      uint32_t *hist)
{
    const size_t advance = (size_t)2u * step;
    uint32_t y;
    for (y = 0; y < p->rows; y++) {
        const uint8_t *px = patch_row(image, p, y * step, 2u);
        const uint8_t *const last = px + (p->columns - 1u) * advance; /* columns >= 1 (validate) */
        for (;;) {
            uint32_t r, g, b;
            hs_load_rgb565(px, &r, &g, &b);
            hist[hs_bin(r, g, b, nh, ns)]++;
            if (px == last) {
                break;
            }
            px += advance;
        }
    }
}

#ifndef HSART_NO_TABLE565
/* RGB565 through the caller's bin table: one lookup a pixel. An entry at or above the bins (a table whose
 * footer is intact but whose entries are not, say flash gone bad) is counted nowhere: false, and the caller
 * reports it. */
static bool count_565_table(const hsart_image_t *image, const patch_t *p, uint32_t step, const uint8_t *table,
                            uint32_t bins, uint32_t *hist)
{
    const size_t advance = (size_t)2u * step;
    uint32_t y, over = 0;
    for (y = 0; y < p->rows; y++) {
        const uint8_t *px = patch_row(image, p, y * step, 2u);
        const uint8_t *const last = px + (p->columns - 1u) * advance; /* columns >= 1 (validate) */
        for (;;) {
            const uint32_t bin = table[(uint32_t)px[0] | ((uint32_t)px[1] << 8)];
            if (bin < bins) {
                hist[bin]++;
            } else {
                over++;
            }
            if (px == last) {
                break;
            }
            px += advance;
        }
    }
    return over == 0;
}
#endif

/* The bins of one patch into hist; false when an RGB565 bin table holds an entry beyond the bins. */
static bool count_patch(const hsart_image_t *image, const patch_t *p, const hsart_describe_config_t *c,
                        bool avx2, uint32_t *hist)
{
    const uint32_t nh = c->hue_bins, ns = c->sat_bins, step = c->step;
#if HSART_SIMD_AVX2
    if (avx2 && step == 1u) { /* a table, if any, is not read: the same bins, sixteen pixels at a time */
        count_avx2(image, p, nh, ns, hist);
        return true;
    }
#endif
    (void)avx2;
    if (image->format == HSART_PIXEL_RGB565) {
#ifndef HSART_NO_TABLE565 /* else validate refused any table */
        if (c->table565 != NULL) {
            return count_565_table(image, p, step, c->table565, nh * ns, hist);
        }
#endif
        count_565(image, p, step, nh, ns, hist);
    } else {
        /* The 8-bit formats through their channel offsets: one loop for the four (validate knew the format). */
        const hs_channel_offsets_t *o = hs_channel_offsets((hsart_pixel_format_t)image->format);
        count_888(image, p, step, o->r, o->g, o->b, o->size, nh, ns, hist);
    }
    return true;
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
#if HSART_SIMD_AVX2
    const bool avx2 = hsart_cpu_has_avx2();
#else
    const bool avx2 = false;
#endif
    size_t bins, length;
    uint16_t *patch_out = out;
    uint32_t i, j;

    if (status != HSART_OK) {
        return status;
    }
    if (scratch == NULL || out == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    /* The configuration is valid here: the two lengths without hsart_describe_*length's checks again. */
    bins = HSART_DESCRIBE_SCRATCH_LENGTH(config->hue_bins, config->sat_bins);
    length = HSART_DESCRIBE_LENGTH(config->grid_cols, config->grid_rows, config->hue_bins, config->sat_bins);
    if (scratch_len < bins || out_len < length) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    for (j = 0; j < config->grid_rows; j++) {
        for (i = 0; i < config->grid_cols; i++, patch_out += bins) {
            patch_t p;
            uint32_t n;
            size_t k;

            p.columns = part_counted(i, config->grid_cols, roi.width, config->step, &p.x0);
            p.rows = part_counted(j, config->grid_rows, roi.height, config->step, &p.y0);
            p.x0 += roi.x;
            p.y0 += roi.y;

            memset(scratch, 0, bins * sizeof *scratch);
            if (!count_patch(image, &p, config, avx2, scratch)) {
                /* A corrupted table, found only now: no descriptor, the patches done so far undone. */
                memset(out, 0, length * sizeof *out);
                return HSART_ERR_BIN_TABLE;
            }

            n = p.columns * p.rows; /* <= 65535^2 < 2^32 */
            if (config->norm == HSART_NORM_MAX) {
                n = 0;
                for (k = 0; k < bins; k++) {
                    n = scratch[k] > n ? scratch[k] : n;
                }
            }
            normalize(scratch, bins, n, patch_out);
        }
    }
    return HSART_OK;
}
