/*
 * Private to hsart: the HS bins of a run of consecutive pixels. With SSE2
 * (simd.h says when) eight 8-bit pixels at a time, the rest with hs_bin();
 * with AVX2, where the CPU has it (the second half of this file), sixteen
 * pixels of any format at a time.
 *
 * In the vector blocks the divisions of docs/contract.md section 2 become counts of
 * comparisons, exact in 16-bit lanes:
 *   s = floor(NS * C / V)        = #{k in 1..NS-1 : k * V <= NS * C}
 *   h = floor(NH * num / (6 C))  = #{k in 1..NH-1 : k * 6C <= NH * num}
 * (each count stops at NS-1, NH-1, which is the contract's min). Ranges: NS * C and
 * k * V are below 16 * 256, so signed 16-bit compares serve; NH * num <
 * 32 * 1530 and k * 6C < 31 * 1530 exceed 32767, so those are compared as
 * unsigned, biased by 0x8000 into the signed range. Grey and black pixels
 * (C == 0) are forced to bin 0, as in the contract. The result equals hs_bin() for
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
    /* The three sectors of docs/contract.md section 2; num < 6C in each. */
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

#if HSART_SIMD_AVX2
/*
 * AVX2, sixteen pixels a step in 16-bit lanes, for the CPUs that have it
 * (simd.h: compiled behind the target attribute, chosen at run time).
 * Here the two divisions of docs/contract.md section 2 are restoring (shift-and-
 * subtract) divisions, one compare per quotient bit instead of one per bin:
 *   h = floor(N / D), N = NH * num, D = 6C: with L = ceil(log2 NH) bits,
 *     N < NH * D <= 2^L * D, so for k = L-1 .. 0 "if N >= D << k then
 *     N -= D << k and h += 2^k" gives the quotient exactly, h < NH (the contract's
 *     min is a no-op);
 *   s = floor(N / V), N = NS * C - (1 if m == 0): when m > 0, C < V and
 *     N < NS * V; when m == 0 (C == V), N = NS * V - 1 and s = NS - 1,
 *     which is the contract's min(NS - 1, NS). Black (V == 0) gives N = -1 < 0 and
 *     s = 0.
 * Ranges: D << k <= 16 * 1530 and NS * C <= 4080 fit signed 16-bit
 * compares; N = NH * num <= 32 * 1529 exceeds 32767 when NH >= 22, so the
 * first hue bit is then compared unsigned (max_epu16). Grey (C == 0) has
 * num == 0 in every sector (r == g == b) and divides by max(6C, 6) instead:
 * h = 0, s = 0, bin 0, as the contract says, with no final mask. Each bit adds its
 * weight (NS << k for hue, 1 << k for saturation) to the bin h * NS + s
 * directly. tests/test_hs_quantize.c checks every colour in every 8-bit
 * format, and every RGB565 word, for seven bin-count pairs against hs_bin().
 */
#define HS_AVX2 __attribute__((target("avx2"), always_inline)) static inline

/* Bits of the restoring division of a quotient below n: ceil(log2 n), 0 for n == 1. */
static inline uint32_t hs_quotient_bits(uint32_t n)
{
    uint32_t bits = 0;
    while ((1u << bits) < n) {
        bits++;
    }
    return bits;
}

/* N >= D << k, signed or (first hue bit, NH >= 22) unsigned: subtract it and add the weight. */
HS_AVX2 void hs_quotient_bit_avx2(__m256i *n, __m256i d, __m256i weight, int wide, int last, __m256i *bin)
{
    if (wide) {
        const __m256i ge = _mm256_cmpeq_epi16(_mm256_max_epu16(*n, d), *n);
        *bin = _mm256_add_epi16(*bin, _mm256_and_si256(ge, weight));
        if (!last) {
            *n = _mm256_sub_epi16(*n, _mm256_and_si256(ge, d));
        }
    } else {
        const __m256i lt = _mm256_cmpgt_epi16(d, *n);
        *bin = _mm256_add_epi16(*bin, _mm256_andnot_si256(lt, weight));
        if (!last) {
            *n = _mm256_sub_epi16(*n, _mm256_andnot_si256(lt, d));
        }
    }
}

/*
 * The bins of sixteen pixels given as 16-bit lanes r, g, b <= 255, for
 * 1 <= nh <= 32 and 1 <= ns <= 16. Inlined with constant nh and ns where
 * the caller can (the default 8 x 4): the bit loops unroll and the
 * multiplications become shifts.
 */
HS_AVX2 __m256i hs_bin_sixteen_avx2(__m256i r, __m256i g, __m256i b, uint32_t nh, uint32_t ns)
{
    const __m256i zero = _mm256_setzero_si256();
    const __m256i v = _mm256_max_epu16(_mm256_max_epu16(r, g), b);
    const __m256i m = _mm256_min_epu16(_mm256_min_epu16(r, g), b);
    const __m256i c = _mm256_sub_epi16(v, m);
    const __m256i c1 = _mm256_max_epi16(c, _mm256_set1_epi16(1)); /* grey: num == 0, any D > 0 gives h = 0 */
    const __m256i c2 = _mm256_add_epi16(c1, c1);
    const __m256i c4 = _mm256_add_epi16(c2, c2);
    const __m256i c6 = _mm256_add_epi16(c4, c2);
    /* The three sectors of docs/contract.md section 2 (V == R first, then V == G); num < 6C in each. */
    const __m256i num_r = _mm256_add_epi16(_mm256_sub_epi16(g, b), _mm256_and_si256(_mm256_cmpgt_epi16(b, g), c6));
    const __m256i num_g = _mm256_add_epi16(_mm256_sub_epi16(b, r), c2);
    const __m256i num_b = _mm256_add_epi16(_mm256_sub_epi16(r, g), c4);
    const __m256i num_gb = _mm256_blendv_epi8(num_b, num_g, _mm256_cmpeq_epi16(v, g));
    const __m256i num = _mm256_blendv_epi8(num_gb, num_r, _mm256_cmpeq_epi16(v, r));
    const uint32_t hue_bits = hs_quotient_bits(nh), sat_bits = hs_quotient_bits(ns);
    __m256i hue_n = _mm256_mullo_epi16(num, _mm256_set1_epi16((short)nh));
    __m256i sat_n = _mm256_add_epi16(_mm256_mullo_epi16(c, _mm256_set1_epi16((short)ns)), _mm256_cmpeq_epi16(m, zero));
    __m256i bin = zero;
    uint32_t k;
    if (hue_bits != 0) {
        __m256i d = _mm256_sll_epi16(c6, _mm_cvtsi32_si128((int)hue_bits - 1));
        __m256i w = _mm256_set1_epi16((short)(ns << (hue_bits - 1u)));
        for (k = hue_bits; k-- > 0;) {
            hs_quotient_bit_avx2(&hue_n, d, w, nh >= 22u && k + 1u == hue_bits, k == 0, &bin);
            d = _mm256_srli_epi16(d, 1);
            w = _mm256_srli_epi16(w, 1);
        }
    }
    if (sat_bits != 0) {
        __m256i d = _mm256_sll_epi16(v, _mm_cvtsi32_si128((int)sat_bits - 1));
        __m256i w = _mm256_set1_epi16((short)(1u << (sat_bits - 1u)));
        for (k = sat_bits; k-- > 0;) {
            hs_quotient_bit_avx2(&sat_n, d, w, 0, k == 0, &bin);
            d = _mm256_srli_epi16(d, 1);
            w = _mm256_srli_epi16(w, 1);
        }
    }
    return bin;
}

/*
 * The vpshufb controls that take sixteen pixels of an 8-bit format apart.
 * The pixels are loaded as two registers of four pixels per 128-bit lane,
 * A = pixels 0-3 | 8-11 and B = pixels 4-7 | 12-15; `rg` puts a lane's
 * four R bytes in 16-bit words 0-3 and its G bytes in words 4-7, `b` its
 * B bytes in words 0-3. A 3-byte format's pixels 12-15 are loaded from
 * byte 32, so that nothing past pixel 15 is read: that lane starts 4 bytes
 * in.
 */
typedef struct hs_unpack_avx2 {
    __m256i a_rg, a_b, b_rg, b_b;
} hs_unpack_avx2_t;

HS_AVX2 void hs_unpack_init_avx2(hs_unpack_avx2_t *u, uint32_t size, uint32_t ro, uint32_t go, uint32_t bo)
{
    uint8_t control[4][32];
    size_t reg, lane, j;
    memset(control, 0x80, sizeof control); /* 0x80: a zero byte */
    for (reg = 0; reg < 2u; reg++) {
        for (lane = 0; lane < 2u; lane++) {
            const uint32_t start = reg == 1u && lane == 1u && size == 3u ? 4u : 0u;
            uint8_t *rg = control[2u * reg] + 16u * lane, *b = control[2u * reg + 1u] + 16u * lane;
            for (j = 0; j < 4u; j++) {
                const uint32_t pixel = start + (uint32_t)j * size;
                rg[2u * j] = (uint8_t)(pixel + ro);
                rg[8u + 2u * j] = (uint8_t)(pixel + go);
                b[2u * j] = (uint8_t)(pixel + bo);
            }
        }
    }
    u->a_rg = _mm256_loadu_si256((const __m256i *)(const void *)control[0]);
    u->a_b = _mm256_loadu_si256((const __m256i *)(const void *)control[1]);
    u->b_rg = _mm256_loadu_si256((const __m256i *)(const void *)control[2]);
    u->b_b = _mm256_loadu_si256((const __m256i *)(const void *)control[3]);
}

/* 16-bit lanes r, g, b of the sixteen pixels of `size` (3 or 4) bytes at p, in order. */
HS_AVX2 void hs_unpack_avx2(const uint8_t *p, const hs_unpack_avx2_t *u, uint32_t size, __m256i *r, __m256i *g,
                            __m256i *b)
{
    const size_t four = (size_t)4u * size;
    const __m256i a = _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)(const void *)p)),
        _mm_loadu_si128((const __m128i *)(const void *)(p + 2u * four)), 1);
    const __m256i bb = _mm256_inserti128_si256(
        _mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)(const void *)(p + four))),
        _mm_loadu_si128((const __m128i *)(const void *)(p + 3u * four - (size == 3u ? 4u : 0u))), 1);
    const __m256i a_rg = _mm256_shuffle_epi8(a, u->a_rg), b_rg = _mm256_shuffle_epi8(bb, u->b_rg);
    *r = _mm256_unpacklo_epi64(a_rg, b_rg);
    *g = _mm256_unpackhi_epi64(a_rg, b_rg);
    *b = _mm256_unpacklo_epi64(_mm256_shuffle_epi8(a, u->a_b), _mm256_shuffle_epi8(bb, u->b_b));
}

/*
 * 16-bit lanes r, g, b of sixteen RGB565 words at p, widened as
 * hs_load_rgb565 does: (x << 3) | (x >> 2) of a 5-bit x is floor(x * 33 / 4),
 * the high half of (x << 11) * 264; (y << 2) | (y >> 4) of a 6-bit y is
 * floor(y * 65 / 16), the high half of (y << 5) * 8320. Both products are
 * exact.
 */
HS_AVX2 void hs_unpack_rgb565_avx2(const uint8_t *p, __m256i *r, __m256i *g, __m256i *b)
{
    const __m256i w = _mm256_loadu_si256((const __m256i *)(const void *)p);
    const __m256i five = _mm256_set1_epi16(264), six = _mm256_set1_epi16(8320);
    *r = _mm256_mulhi_epu16(_mm256_and_si256(w, _mm256_set1_epi16((short)0xF800)), five);
    *g = _mm256_mulhi_epu16(_mm256_and_si256(w, _mm256_set1_epi16(0x07E0)), six);
    *b = _mm256_mulhi_epu16(_mm256_slli_epi16(w, 11), five);
}

/* 16-bit lanes r, g, b of the sixteen pixels at p: RGB565 (size 2) or an 8-bit format. */
HS_AVX2 void hs_load_sixteen_avx2(const uint8_t *p, const hs_unpack_avx2_t *u, uint32_t size, __m256i *r,
                                  __m256i *g, __m256i *b)
{
    if (size == 2u) {
        hs_unpack_rgb565_avx2(p, r, g, b);
    } else {
        hs_unpack_avx2(p, u, size, r, g, b);
    }
}

HS_AVX2 void hs_bin_run_avx2_body(const uint8_t *px, uint32_t count, uint32_t size, uint32_t ro, uint32_t go,
                                  uint32_t bo, uint32_t nh, uint32_t ns, uint16_t *out)
{
    hs_unpack_avx2_t u;
    __m256i r, g, b;
    uint32_t i = 0;
    if (size != 2u) {
        hs_unpack_init_avx2(&u, size, ro, go, bo);
    }
    for (; i + 16u <= count; i += 16u) {
        hs_load_sixteen_avx2(px + (size_t)i * size, &u, size, &r, &g, &b);
        _mm256_storeu_si256((__m256i *)(void *)(out + i), hs_bin_sixteen_avx2(r, g, b, nh, ns));
    }
    if (i < count && i != 0) {
        /* The last 1-15 pixels, as the run's last sixteen (some binned twice, the same). */
        hs_load_sixteen_avx2(px + (size_t)(count - 16u) * size, &u, size, &r, &g, &b);
        _mm256_storeu_si256((__m256i *)(void *)(out + count - 16u), hs_bin_sixteen_avx2(r, g, b, nh, ns));
    } else if (i < count) {
        /* A run of 1-15 pixels, through a copy: nothing past the run is read or written. */
        uint8_t last[64] = {0};
        uint16_t bins[16];
        memcpy(last, px + (size_t)i * size, (size_t)(count - i) * size);
        hs_load_sixteen_avx2(last, &u, size, &r, &g, &b);
        _mm256_storeu_si256((__m256i *)(void *)bins, hs_bin_sixteen_avx2(r, g, b, nh, ns));
        memcpy(out + i, bins, (size_t)(count - i) * sizeof bins[0]);
    }
}

/*
 * out[i] = hs_bin of pixel i of `count` consecutive pixels of `size` bytes
 * (2: RGB565; 3 or 4: channels at byte offsets ro, go, bo), sixteen at a
 * time. Reads and writes nothing outside the run. Specialised for each
 * pixel size, and for the default 8 x 4 bins.
 */
__attribute__((target("avx2"), unused)) static void hs_bin_run_avx2(const uint8_t *px, uint32_t count,
                                                                    uint32_t size, uint32_t ro, uint32_t go,
                                                                    uint32_t bo, uint32_t nh, uint32_t ns,
                                                                    uint16_t *out)
{
    const int fixed = nh == 8u && ns == 4u;
    switch (size) {
    case 2u:
        fixed ? hs_bin_run_avx2_body(px, count, 2u, 0, 0, 0, 8u, 4u, out)
              : hs_bin_run_avx2_body(px, count, 2u, 0, 0, 0, nh, ns, out);
        break;
    case 3u:
        fixed ? hs_bin_run_avx2_body(px, count, 3u, ro, go, bo, 8u, 4u, out)
              : hs_bin_run_avx2_body(px, count, 3u, ro, go, bo, nh, ns, out);
        break;
    default:
        fixed ? hs_bin_run_avx2_body(px, count, 4u, ro, go, bo, 8u, 4u, out)
              : hs_bin_run_avx2_body(px, count, 4u, ro, go, bo, nh, ns, out);
        break;
    }
}
#endif /* HSART_SIMD_AVX2 */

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
