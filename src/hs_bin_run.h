/*
 * Private to hsart: the HS bins of a run of consecutive 8-bit pixels. With
 * SSE2 (simd.h says when) eight pixels at a time, the rest with hs_bin().
 *
 * In the vector blocks the divisions of SPEC section 1 become counts of
 * comparisons, exact in 16-bit lanes:
 *   s = floor(NS * C / V)        = #{k in 1..NS-1 : k * V <= NS * C}
 *   h = floor(NH * num / (6 C))  = #{k in 1..NH-1 : k * 6C <= NH * num}
 * (each count stops at NS-1, NH-1, which is SPEC's min). Ranges: NS * C and
 * k * V are below 16 * 256, so signed 16-bit compares serve; NH * num <
 * 32 * 1530 and k * 6C < 31 * 1530 exceed 32767, so those are compared as
 * unsigned, biased by 0x8000 into the signed range. Grey and black pixels
 * (C == 0) are forced to bin 0, as in SPEC. The result equals hs_bin() for
 * every colour and bin-count pair: tests/test_hs_quantize.c checks all 2^24
 * colours for seven pairs.
 */
#ifndef HSART_HS_BIN_RUN_H
#define HSART_HS_BIN_RUN_H

#include <stdint.h>
#include <string.h>

#include "hs_internal.h"
#include "simd.h"

#if HSART_SIMD_SSE2

/* Four little-endian 32-bit words from p, p + size, p + 2 size, p + 3 size. */
static inline __m128i hs_load_four(const uint8_t *p, uint32_t size)
{
    uint32_t w0, w1, w2, w3;
    if (size == 4u) {
        return _mm_loadu_si128((const __m128i *)(const void *)p);
    }
    memcpy(&w0, p, 4);
    memcpy(&w1, p + size, 4);
    memcpy(&w2, p + (size_t)2u * size, 4);
    memcpy(&w3, p + (size_t)3u * size, 4);
    return _mm_set_epi32((int)w3, (int)w2, (int)w1, (int)w0);
}

/* Channel at byte offset `offset` of eight pixels, as 16-bit lanes. */
static inline __m128i hs_channel(__m128i lo, __m128i hi, uint32_t offset)
{
    const __m128i byte = _mm_set1_epi32(0xFF);
    const __m128i shift = _mm_cvtsi32_si128((int)(8u * offset));
    return _mm_packs_epi32(_mm_and_si128(_mm_srl_epi32(lo, shift), byte),
                           _mm_and_si128(_mm_srl_epi32(hi, shift), byte));
}

/* The bins of eight pixels given as 16-bit lanes r, g, b <= 255. */
static inline __m128i hs_bin_eight(__m128i r, __m128i g, __m128i b, uint32_t nh, uint32_t ns)
{
    const __m128i bias = _mm_set1_epi16((short)0x8000);
    const __m128i v = _mm_max_epi16(_mm_max_epi16(r, g), b);
    const __m128i c = _mm_sub_epi16(v, _mm_min_epi16(_mm_min_epi16(r, g), b));
    const __m128i chromatic = _mm_xor_si128(_mm_cmpeq_epi16(c, _mm_setzero_si128()), _mm_set1_epi16(-1));
    const __m128i c2 = _mm_add_epi16(c, c);
    const __m128i c6 = _mm_add_epi16(c2, _mm_add_epi16(c2, c2));
    const __m128i is_r = _mm_cmpeq_epi16(v, r);
    const __m128i is_g = _mm_andnot_si128(is_r, _mm_cmpeq_epi16(v, g));
    const __m128i is_b = _mm_andnot_si128(_mm_or_si128(is_r, is_g), _mm_set1_epi16(-1));
    /* The three sectors of SPEC section 1; num < 6C in each. */
    const __m128i num_r = _mm_add_epi16(_mm_sub_epi16(g, b), _mm_and_si128(_mm_cmpgt_epi16(b, g), c6));
    const __m128i num_g = _mm_add_epi16(_mm_sub_epi16(b, r), c2);
    const __m128i num_b = _mm_add_epi16(_mm_sub_epi16(r, g), _mm_add_epi16(c2, c2));
    const __m128i num = _mm_or_si128(_mm_or_si128(_mm_and_si128(is_r, num_r), _mm_and_si128(is_g, num_g)),
                                     _mm_and_si128(is_b, num_b));
    const __m128i scaled_num = _mm_xor_si128(_mm_mullo_epi16(num, _mm_set1_epi16((short)nh)), bias);
    const __m128i scaled_c = _mm_mullo_epi16(c, _mm_set1_epi16((short)ns));
    /* Start at the top bin and step down once per threshold above the value
     * (a true compare is -1). */
    __m128i h = _mm_set1_epi16((short)(nh - 1u)), s = _mm_set1_epi16((short)(ns - 1u));
    __m128i hue_step = _mm_xor_si128(c6, bias), sat_step = v;
    uint32_t k;
    for (k = 1; k < nh; k++) {
        h = _mm_add_epi16(h, _mm_cmpgt_epi16(hue_step, scaled_num));
        hue_step = _mm_add_epi16(hue_step, c6); /* biased k * 6C: the bias is a wrap-around add */
    }
    for (k = 1; k < ns; k++) {
        s = _mm_add_epi16(s, _mm_cmpgt_epi16(sat_step, scaled_c));
        sat_step = _mm_add_epi16(sat_step, v);
    }
    return _mm_and_si128(_mm_add_epi16(_mm_mullo_epi16(h, _mm_set1_epi16((short)ns)), s), chromatic);
}

#endif /* HSART_SIMD_SSE2 */

/*
 * out[i] = hs_bin of pixel i of `count` consecutive pixels of `size` bytes at
 * px (channels at byte offsets ro, go, bo). The 3-byte format's vector blocks
 * read 4 bytes per pixel, so a block of eight runs only while a ninth pixel
 * follows in the run: nothing outside the run is ever read.
 */
static inline void hs_bin_run(const uint8_t *px, uint32_t count, uint32_t size, uint32_t ro, uint32_t go,
                              uint32_t bo, uint32_t nh, uint32_t ns, uint16_t *out)
{
    uint32_t i = 0;
#if HSART_SIMD_SSE2
    const uint32_t spare = size == 4u ? 0u : 1u;
    for (; i + 8u + spare <= count; i += 8u) {
        const uint8_t *p = px + (size_t)i * size;
        const __m128i lo = hs_load_four(p, size), hi = hs_load_four(p + (size_t)4u * size, size);
        const __m128i bins =
            hs_bin_eight(hs_channel(lo, hi, ro), hs_channel(lo, hi, go), hs_channel(lo, hi, bo), nh, ns);
        _mm_storeu_si128((__m128i *)(void *)(out + i), bins);
    }
#endif
    for (; i < count; i++) {
        const uint8_t *p = px + (size_t)i * size;
        out[i] = (uint16_t)hs_bin(p[ro], p[go], p[bo], nh, ns);
    }
}

#endif /* HSART_HS_BIN_RUN_H */
