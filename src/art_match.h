/*
 * Private to art.c: S_j = |min(I, w_j)|, the hot loop of present.
 *
 * I = (a, 65535 - a) is complement-coded from the descriptor a once per
 * call (art_match_init); art_match_sums then reads the 2 * dim weights of
 * each cell of a block once. Four implementations give identical sums:
 * portable C, SSE2 on x86 hosts, AVX2 where the x86 CPU has it, and two
 * elements a step on Arm cores with the 32-bit SIMD instructions (simd.h
 * says when). The test suite runs the memory's suites on each (the Arm one
 * under qemu-user's armhf, and in the Cortex-M4F firmware's digest).
 */
#ifndef HSART_ART_MATCH_H
#define HSART_ART_MATCH_H

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "art_match8.h"
#include "simd.h"

/*
 * Largest dim the SSE2 path serves: it keeps the biased input on the stack
 * (4 * dim bytes, 1 KiB). Longer descriptors take the portable loop.
 */
#define ART_MATCH_SIMD_MAX_DIM 256u

typedef struct art_match {
    const uint16_t *a;  /* the descriptor, dim elements (a memory with 16-bit weights) */
    const uint8_t *a8;  /* or the 8-bit descriptor (8-bit weights, art_match8.h); NULL otherwise */
    uint32_t dim;
#if HSART_SIMD_AVX2
    bool avx2; /* the CPU has AVX2: art_match_sums_avx2, any dim */
#endif
#if HSART_SIMD_SSE2
    bool simd;                                      /* dim <= ART_MATCH_SIMD_MAX_DIM */
    int16_t biased[2u * ART_MATCH_SIMD_MAX_DIM]; /* I - 32768, element by element */
#endif
} art_match_t;

/*
 * The match of one element of a and its complement, x, u, v <= 65535:
 * min(x, u) + min(65535 - x, v) <= 65535. (32-bit arguments: with 16-bit
 * ones the Cortex-M0+ core at -Os measured 68 bytes larger.)
 */
static inline uint32_t art_match_element(uint32_t x, uint32_t u, uint32_t v)
{
    const uint32_t xc = 65535u - x;
    return (x < u ? x : u) + (xc < v ? xc : v);
}

/*
 * Portable: blocks of ART_MATCH_LANES independent sums with a constant trip
 * count, so that compilers vectorize them even at -O2 (GCC's cheap cost
 * model). On a Cortex-M, which has no vector unit for them, one sum: 96 bytes
 * less code on the M0+ and 21 to 36 % fewer instructions a cell
 * (examples/firmware/bench.py).
 * Each lane sums at most 2 * 32768 / ART_MATCH_LANES values below 2^16.
 */
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define ART_MATCH_LANES 1u /* Cortex-M: no vector unit to feed; one sum is smaller code */
#else
#define ART_MATCH_LANES 16u
#endif

static inline uint32_t art_match_sum_portable(const uint16_t *a, const uint16_t *w, uint32_t dim)
{
    uint32_t lane[ART_MATCH_LANES] = {0};
    uint32_t total = 0, i, k;
    const uint16_t *wc = w + dim;
    for (i = 0; i + ART_MATCH_LANES <= dim; i += ART_MATCH_LANES) {
        for (k = 0; k < ART_MATCH_LANES; k++) {
            lane[k] += art_match_element(a[i + k], w[i + k], wc[i + k]);
        }
    }
    for (; i < dim; i++) {
        total += art_match_element(a[i], w[i], wc[i]);
    }
    for (k = 0; k < ART_MATCH_LANES; k++) {
        total += lane[k];
    }
    return total;
}

#if HSART_SIMD_ARM32
/*
 * Arm cores with the 32-bit SIMD instructions (Cortex-M4, M7, M33 with DSP; ARMv7-A): two elements a step.
 * USUB16 sets each halfword's GE flags where x >= u, and SEL then takes u there and x elsewhere: min(x, u)
 * in both halfwords; 65535 - x of a halfword is its bitwise not. A halfword's min(x, u) + min(65535 - x, v)
 * <= 65535 (art_match_element), so UADD16 adds the two minima with no carry between the halfwords. The
 * same sums as the portable loop.
 */
static inline uint32_t art_match_sum_arm32(const uint16_t *a, const uint16_t *w, uint32_t dim)
{
    const uint16_t *wc = w + dim;
    uint32_t total = 0, i;
    for (i = 0; i + 2u <= dim; i += 2u) {
        uint32_t x, u, v, min_u, min_v, both;
        memcpy(&x, a + i, 4); /* one load each: the cores that have these instructions read unaligned words */
        memcpy(&u, w + i, 4);
        memcpy(&v, wc + i, 4);
        (void)__usub16(x, u); /* the GE flags, for SEL */
        min_u = __sel(u, x);   /* min(x, u), each halfword */
        (void)__usub16(~x, v);
        min_v = __sel(v, ~x);  /* min(65535 - x, v) */
        both = __uadd16(min_u, min_v);
        total += (both & 0xFFFFu) + (both >> 16);
    }
    for (; i < dim; i++) {
        total += art_match_element(a[i], w[i], wc[i]);
    }
    return total;
}
#endif

#if HSART_SIMD_SSE2
/*
 * SSE2 has no unsigned 16-bit min, so both sides are biased by -32768 into
 * the signed range, where pminsw keeps their order: min(x, y) - 32768 =
 * min(x - 32768, y - 32768). The weights are biased as they are loaded (an
 * XOR with 0x8000), the input once per call. pmaddwd by 1 adds pairs of
 * biased minima into 32-bit lanes; each lane adds at most n / 4 values in
 * [-32768, 32767] (n = 2 * dim <= 512), far from int32's limits.
 */
static inline uint32_t art_match_sum_sse2(const int16_t *biased, const uint16_t *w, uint32_t n)
{
    const __m128i bias = _mm_set1_epi16((short)0x8000);
    const __m128i ones = _mm_set1_epi16(1);
    __m128i even = _mm_setzero_si128(), odd = _mm_setzero_si128();
    int32_t lanes[4];
    uint32_t i, total;

    for (i = 0; i + 16u <= n; i += 16u) {
        const __m128i y0 = _mm_xor_si128(_mm_loadu_si128((const __m128i *)(const void *)(w + i)), bias);
        const __m128i y1 = _mm_xor_si128(_mm_loadu_si128((const __m128i *)(const void *)(w + i + 8u)), bias);
        const __m128i x0 = _mm_loadu_si128((const __m128i *)(const void *)(biased + i));
        const __m128i x1 = _mm_loadu_si128((const __m128i *)(const void *)(biased + i + 8u));
        even = _mm_add_epi32(even, _mm_madd_epi16(_mm_min_epi16(x0, y0), ones));
        odd = _mm_add_epi32(odd, _mm_madd_epi16(_mm_min_epi16(x1, y1), ones));
    }
    _mm_storeu_si128((__m128i *)(void *)lanes, _mm_add_epi32(even, odd));
    /* Undo the bias in uint32 arithmetic (modulo 2^32): exact, because the
     * true sum, at most n * 65535, is below 2^32. */
    total = (uint32_t)lanes[0] + (uint32_t)lanes[1] + (uint32_t)lanes[2] + (uint32_t)lanes[3] + i * 32768u;
    for (; i < n; i++) {
        total += (uint32_t)((biased[i] < (int16_t)(w[i] ^ 0x8000u) ? biased[i] : (int16_t)(w[i] ^ 0x8000u)) + 32768);
    }
    return total;
}
#endif

#if HSART_SIMD_AVX2
/*
 * AVX2, four cells at once. AVX2 has an unsigned 16-bit min and needs no
 * bias. For one element, min(a, u) + min(65535 - a, v) <= 65535 whatever
 * the weights u, v, so the two minima of an element add exactly in a 16-bit
 * lane (vpaddw). That sum e is widened by pmaddwd by 1 after an XOR with
 * 0x8000 (e - 32768 as int16): each 32-bit lane adds at most dim / 8 values
 * in [-32768, 32767] (dim <= HSART_ART_MAX_DIM), far from int32's limits.
 * Each 16 elements of the input are loaded and complemented (~a, one XOR)
 * once for the four cells, and the four sums are reduced together (three
 * horizontal adds). sums[c] = S of the 2 * dim weights at w[c].
 */
__attribute__((target("avx2"), always_inline)) static inline void art_match_sum4_avx2(const uint16_t *a,
                                                                                     const uint16_t *const w[4],
                                                                                     uint32_t dim, uint32_t *sums)
{
    const __m256i bias = _mm256_set1_epi16((short)0x8000);
    const __m256i ones = _mm256_set1_epi16(1);
    const __m256i all = _mm256_set1_epi16(-1);
    __m256i acc[4];
    uint32_t i, c;

    for (c = 0; c < 4u; c++) {
        acc[c] = _mm256_setzero_si256();
    }
    for (i = 0; i + 16u <= dim; i += 16u) {
        const __m256i x = _mm256_loadu_si256((const __m256i *)(const void *)(a + i));
        const __m256i xc = _mm256_xor_si256(x, all);
        for (c = 0; c < 4u; c++) {
            const uint16_t *u = w[c] + i, *v = u + dim;
            const __m256i e = _mm256_add_epi16(_mm256_min_epu16(x, _mm256_loadu_si256((const __m256i *)(const void *)u)),
                                               _mm256_min_epu16(xc, _mm256_loadu_si256((const __m256i *)(const void *)v)));
            acc[c] = _mm256_add_epi32(acc[c], _mm256_madd_epi16(_mm256_xor_si256(e, bias), ones));
        }
    }
    {
        /* Cell c's lanes end in element c of the 128-bit sum. The bias of
         * the i sums e is undone in uint32 (modulo 2^32): exact, the true
         * sum is at most dim * 65535 < 2^32. */
        const __m256i t = _mm256_hadd_epi32(_mm256_hadd_epi32(acc[0], acc[1]), _mm256_hadd_epi32(acc[2], acc[3]));
        __m128i four = _mm_add_epi32(_mm256_castsi256_si128(t), _mm256_extracti128_si256(t, 1));
        four = _mm_add_epi32(four, _mm_set1_epi32((int)(i * 32768u)));
        _mm_storeu_si128((__m128i *)(void *)sums, four);
    }
    for (; i < dim; i++) {
        for (c = 0; c < 4u; c++) {
            sums[c] += art_match_element(a[i], w[c][i], w[c][dim + i]);
        }
    }
}

/* The cells of one block in one call, four at a time: the constants above
 * stay in registers and no call is made per cell. A last group of one to
 * three cells repeats its last cell to fill the four. */
__attribute__((target("avx2"))) static void art_match_sums_avx2(const uint16_t *a, const uint16_t *w, uint32_t dim,
                                                                uint32_t count, uint32_t *sums)
{
    const size_t row = 2u * (size_t)dim;
    uint32_t k, c, last[4];
    const uint16_t *cells[4];
    for (k = 0; k + 4u <= count; k += 4u) {
        for (c = 0; c < 4u; c++) {
            cells[c] = w + (size_t)(k + c) * row;
        }
        art_match_sum4_avx2(a, cells, dim, sums + k);
    }
    if (k < count) {
        for (c = 0; c < 4u; c++) {
            cells[c] = w + (size_t)(k + c < count ? k + c : count - 1u) * row;
        }
        art_match_sum4_avx2(a, cells, dim, last);
        for (c = 0; k + c < count; c++) {
            sums[k + c] = last[c];
        }
    }
}
#endif

/* Prepare the matcher for descriptor a of length dim (1..HSART_ART_MAX_DIM). */
static inline void art_match_init(art_match_t *m, const uint16_t *a, uint32_t dim)
{
    m->a = a;
    m->a8 = NULL;
    m->dim = dim;
#if HSART_SIMD_AVX2
    m->avx2 = hsart_cpu_has_avx2();
    if (m->avx2) {
        m->simd = false; /* nor is the SSE2 input below */
        return;
    }
#endif
#if HSART_SIMD_SSE2
    m->simd = dim <= ART_MATCH_SIMD_MAX_DIM;
    if (m->simd) {
        uint32_t i;
        for (i = 0; i < dim; i++) {
            m->biased[i] = (int16_t)((int32_t)a[i] - 32768);        /* a - 32768 */
            m->biased[dim + i] = (int16_t)(32767 - (int32_t)a[i]); /* (65535 - a) - 32768 */
        }
    }
#endif
}

/*
 * sums[k] = S = |min(I, w_k)| for the count cells stored one after another
 * from w (2 * dim weights each; count <= ART_MATCH_BLOCK). On x86 a block
 * is 16 cells, so that the AVX2 loop, behind its target attribute, is one
 * call per block rather than per cell; without vector code a block is one
 * cell, which the compiler folds away (smaller firmware).
 */
#if HSART_SIMD_SSE2
#define ART_MATCH_BLOCK 16u
#else
#define ART_MATCH_BLOCK 1u
#endif

/* Prepare the matcher for the 8-bit descriptor a8 of a memory with 8-bit weights. */
static inline void art_match_init8(art_match_t *m, const uint8_t *a8, uint32_t dim)
{
    m->a = NULL;
    m->a8 = a8;
    m->dim = dim;
#if HSART_SIMD_AVX2
    m->avx2 = hsart_cpu_has_avx2();
#endif
#if HSART_SIMD_SSE2
    m->simd = false; /* the 16-bit input; art_match8_sum_sse2 serves any dim */
#endif
}

/* sums[k] = S8 of the count cells stored one after another from w (2 * dim bytes each). */
static inline void art_match8_sums(const art_match_t *m, const uint8_t *w, uint32_t count, uint32_t *sums)
{
    uint32_t k;
#if HSART_SIMD_AVX2
    if (m->avx2) {
        art_match8_sums_avx2(m->a8, w, m->dim, count, sums);
        return;
    }
#endif
    for (k = 0; k < count; k++) {
        const uint8_t *wk = w + (size_t)k * 2u * m->dim;
#if HSART_SIMD_SSE2
        sums[k] = art_match8_sum_sse2(m->a8, wk, m->dim);
#elif HSART_SIMD_ARM32
        sums[k] = art_match8_sum_sad(m->a8, wk, m->dim);
#else
        sums[k] = art_match8_sum_from(m->a8, wk, m->dim, 0);
#endif
    }
}

static inline void art_match_sums(const art_match_t *m, const uint16_t *w, uint32_t count, uint32_t *sums)
{
    uint32_t k;
#if HSART_SIMD_AVX2
    if (m->avx2) {
        art_match_sums_avx2(m->a, w, m->dim, count, sums);
        return;
    }
#endif
    for (k = 0; k < count; k++) {
        const uint16_t *wk = w + (size_t)k * 2u * m->dim;
#if HSART_SIMD_SSE2
        if (m->simd) {
            sums[k] = art_match_sum_sse2(m->biased, wk, 2u * m->dim);
            continue;
        }
#endif
#if HSART_SIMD_ARM32
        sums[k] = art_match_sum_arm32(m->a, wk, m->dim);
#else
        sums[k] = art_match_sum_portable(m->a, wk, m->dim);
#endif
    }
}

#endif /* HSART_ART_MATCH_H */
