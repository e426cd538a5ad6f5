/* The RGB565 bin table (include/hsart/hs.h, hsart_hs_table565): the binning of every word, looked up. */
#include <stdint.h>

#include "hs_internal.h"

hsart_status_t hsart_hs_table565(uint32_t hue_bins, uint32_t sat_bins, uint8_t *table, size_t table_len)
{
    const hsart_status_t status = hs_bins_status(hue_bins, sat_bins);
    uint32_t w;
    if (table == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (status != HSART_OK) {
        return status;
    }
    if (hue_bins * sat_bins > HSART_HS_TABLE565_MAX_BINS) {
        return HSART_ERR_BIN_TABLE;
    }
    if (table_len < HSART_HS_TABLE565_BYTES) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    for (w = 0; w < 65536u; w++) {
        const uint8_t word[2] = {(uint8_t)w, (uint8_t)(w >> 8)}; /* little-endian, as in an image */
        uint32_t r, g, b;
        hs_load_rgb565(word, &r, &g, &b);
        /* below NH * NS <= 256; the exported binning, not its inline copy: filled once, smaller code */
        table[w] = (uint8_t)hsart_hs_bin((uint8_t)r, (uint8_t)g, (uint8_t)b, hue_bins, sat_bins);
    }
    hs_table565_name(table, hue_bins, sat_bins);
    return HSART_OK;
}
