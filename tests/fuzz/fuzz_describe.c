/*
 * libFuzzer target: the descriptor and the quantizer over random sizes,
 * strides, formats and configurations. The image buffer is allocated at its
 * exact size, so that AddressSanitizer sees any read past it.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hsart/hs.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Consume one byte of the input (0 when it runs out). */
static uint32_t take(const uint8_t **data, size_t *size)
{
    uint32_t v = 0;
    if (*size > 0) {
        v = **data;
        (*data)++;
        (*size)--;
    }
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hsart_describe_config_t c = hsart_describe_config_default();
    hsart_image_t image;
    uint32_t scratch[HSART_DESCRIBE_SCRATCH_LENGTH(HSART_HS_MAX_HUE_BINS, HSART_HS_MAX_SAT_BINS)];
    static uint16_t out[HSART_DESCRIBE_LENGTH(HSART_HS_MAX_GRID, HSART_HS_MAX_GRID, HSART_HS_MAX_HUE_BINS,
                                              HSART_HS_MAX_SAT_BINS)];
    static uint16_t bins[64 * 64];
    uint8_t *pixels;
    size_t bytes, i, pixel;
    hsart_status_t valid, status;

    memset(&image, 0, sizeof image);
    image.width = take(&data, &size) % 65u;  /* 0 included: an error */
    image.height = take(&data, &size) % 65u;
    image.format = (hsart_pixel_format_t)(take(&data, &size) % 6u); /* 5: unknown */
    pixel = hsart_pixel_size(image.format);
    image.stride = (size_t)image.width * (pixel ? pixel : 1) + take(&data, &size) % 8u;
    if (take(&data, &size) & 1u) {
        image.stride = image.stride > 0 ? image.stride - 1 : 0; /* maybe too short: an error */
    }
    c.hue_bins = take(&data, &size) % 34u;
    c.sat_bins = take(&data, &size) % 18u;
    c.grid_cols = take(&data, &size) % 18u;
    c.grid_rows = take(&data, &size) % 18u;
    c.step = take(&data, &size) % 5u;
    c.norm = (hsart_norm_t)(take(&data, &size) % 3u);
    c.use_roi = (take(&data, &size) & 1u) != 0;
    c.roi_x = take(&data, &size) % 70u;
    c.roi_y = take(&data, &size) % 70u;
    c.roi_width = take(&data, &size) % 70u;
    c.roi_height = take(&data, &size) % 70u;
    c.horizon = take(&data, &size);
    if (c.horizon >= 200u) {
        c.horizon = HSART_HORIZON_AUTO;
    }

    bytes = image.height > 0 ? image.stride * (image.height - 1u) + (size_t)image.width * (pixel ? pixel : 1) : 0;
    pixels = malloc(bytes ? bytes : 1);
    if (pixels == NULL) {
        return 0;
    }
    for (i = 0; i < bytes; i++) {
        pixels[i] = size > 0 ? data[i % size] : (uint8_t)i;
    }
    image.data = pixels;

    valid = hsart_describe_validate(&image, &c);
    status = hsart_describe(&image, &c, scratch, sizeof scratch / sizeof scratch[0], out, sizeof out / sizeof out[0]);
    if (status != valid) {
        abort(); /* describe must fail exactly as validate says */
    }
    if (status == HSART_OK && c.norm == HSART_NORM_SUM) {
        /* Each patch sums to about 65535: within half a unit per bin. */
        size_t per = (size_t)c.hue_bins * c.sat_bins, p, k;
        for (p = 0; p < (size_t)c.grid_cols * c.grid_rows; p++) {
            uint32_t sum = 0;
            for (k = 0; k < per; k++) {
                sum += out[p * per + k];
            }
            if (sum + per / 2u + 1u < 65535u || sum > 65535u + per / 2u + 1u) {
                abort();
            }
        }
    }
    (void)hsart_hs_quantize(&image, c.hue_bins, c.sat_bins, bins, (size_t)image.width * image.height);
    free(pixels);
    return 0;
}
