/* Per-pixel HS bin maps (docs/contract.md section 2). */
#include <stdint.h>

#include "hs_bin_run.h"
#include "hs_internal.h"

uint32_t hsart_hs_bin(uint8_t r, uint8_t g, uint8_t b, uint32_t hue_bins, uint32_t sat_bins)
{
    return hs_bin(r, g, b, hue_bins, sat_bins);
}

hsart_status_t hsart_hs_quantize(const hsart_image_t *image, uint32_t hue_bins, uint32_t sat_bins,
                                 uint16_t *bins, size_t bins_len)
{
    hsart_status_t status = hsart_image_validate(image);
    hs_channel_offsets_t o;
    uint32_t x, y;

    if (status != HSART_OK) {
        return status;
    }
    status = hs_bins_status(hue_bins, sat_bins);
    if (status != HSART_OK) {
        return status;
    }
    if (bins == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    /* Both sides are <= 65535, so the product fits in size_t (>= 32 bits). */
    if (bins_len < (size_t)image->width * image->height) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    o = *hs_channel_offsets(image->format); /* a copy: the stores to bins cannot change it */
#if HSART_SIMD_AVX2
    if (hsart_cpu_has_avx2()) {
        const uint32_t size = o.size;
        for (y = 0; y < image->height; y++) {
            hs_bin_run_avx2((const uint8_t *)image->data + (size_t)y * image->stride, image->width, size, o.r, o.g,
                            o.b, hue_bins, sat_bins, bins + (size_t)y * image->width);
        }
        return HSART_OK;
    }
#endif
    for (y = 0; y < image->height; y++) {
        const uint8_t *row = (const uint8_t *)image->data + (size_t)y * image->stride;
        uint16_t *out = bins + (size_t)y * image->width;
        if (image->format == HSART_PIXEL_RGB565) {
            for (x = 0; x < image->width; x++) {
                uint32_t r, g, b;
                hs_load_rgb565(row + (size_t)2u * x, &r, &g, &b);
                out[x] = (uint16_t)hs_bin(r, g, b, hue_bins, sat_bins);
            }
        } else {
            hs_bin_run(row, image->width, o.size, o.r, o.g, o.b, hue_bins, sat_bins, out);
        }
    }
    return HSART_OK;
}
