/*
 * Test-only reference of SPEC section 1, written with plain division and in
 * the SPEC's own words, to check the library's reciprocal arithmetic.
 */
#ifndef HSART_TEST_REF_HS_H
#define HSART_TEST_REF_HS_H

#include <stdint.h>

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

#endif
