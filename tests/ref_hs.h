/*
 * Test-only reference of docs/contract.md section 2, written with plain division and in
 * the contract's own words, to check the library's reciprocal arithmetic.
 */
#ifndef HSART_TEST_REF_HS_H
#define HSART_TEST_REF_HS_H

#include <stdint.h>

#include "hsart/hs.h"

static inline uint32_t ref_hs_bin(int r, int g, int b, int nh, int ns)
{
    int v = r > g ? (r > b ? r : b) : (g > b ? g : b);
    int m = r < g ? (r < b ? r : b) : (g < b ? g : b);
    int c = v - m, s, h, num;

    s = v == 0 ? 0 : (ns * c) / v;
    if (s > ns - 1) {
        s = ns - 1;
    }
    if (c == 0) {
        h = 0;
    } else {
        if (v == r) {
            num = g - b;
            if (num < 0) {
                num += 6 * c;
            }
        } else if (v == g) {
            num = b - r + 2 * c;
        } else {
            num = r - g + 4 * c;
        }
        h = (nh * num) / (6 * c);
        if (h > nh - 1) {
            h = nh - 1;
        }
    }
    return (uint32_t)(h * ns + s);
}

/* ref_hs_bin of the pixel at px in an 8-bit format (RGB888, BGR888, RGBA8888, BGRA8888; alpha ignored). */
static inline uint32_t ref_pixel_bin(const uint8_t *px, hsart_pixel_format_t format, uint32_t nh, uint32_t ns)
{
    const int bgr = format == HSART_PIXEL_BGR888 || format == HSART_PIXEL_BGRA8888;
    return ref_hs_bin(bgr ? px[2] : px[0], px[1], bgr ? px[0] : px[2], (int)nh, (int)ns);
}

#endif
