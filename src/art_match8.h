/*
 * Private to art.c: the min-sum of a memory with 8-bit weights
 * (docs/contract.md section 4.6), S8 = |min(I8, w)| over the 2 * dim unorm8
 * weights of a cell, with I8 = (a8, 255 - a8) complement coded from the
 * 8-bit descriptor a8. Portable C, SSE2, AVX2 and Arm's USADA8 give the
 * same sums; the test suite runs the memory's suites on each (USADA8 on
 * armhf under QEMU, and on Cortex-M4F in the benchmark firmware, whose
 * digest must equal the host's).
 *
 * Range: one element contributes min(x, u) + min(255 - x, v) <= 255, so
 * S8 <= 255 * dim < 2^23 and, in a vector lane, the two minima of an
 * element add exactly in 8 bits.
 */
#ifndef HSART_ART_MATCH8_H
#define HSART_ART_MATCH8_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "simd.h"

/* One element x of a8 against its weights u and complement weight v. */
static inline uint32_t art_match8_element(uint32_t x, uint32_t u, uint32_t v)
{
    const uint32_t xc = 255u - x;
    return (x < u ? x : u) + (xc < v ? xc : v);
}

/* S8 of elements from..dim - 1 of the cell whose 2 * dim weights start at w. */
static inline uint32_t art_match8_sum_from(const uint8_t *a, const uint8_t *w, uint32_t dim, uint32_t from)
{
    uint32_t total = 0, i;
    for (i = from; i < dim; i++) {
        total += art_match8_element(a[i], w[i], w[dim + i]);
    }
    return total;
}

#if HSART_SIMD_ARM32
/*
 * Arm cores with the 32-bit SIMD instructions (Cortex-M4, M7, M33 with DSP; ARMv7-A): four bytes a step
 * with USADA8 (a sum of absolute differences), from min(x, y) = (x + y - |x - y|) / 2:
 *     2 S8 = sum (x + (255 - x)) + sum (u + v) - sum |x - u| - sum |(255 - x) - v|,
 * exact (each pair's x + y - |x - y| is even). Every sum is below 2 * 32768 * 255 < 2^24.
 */
static inline uint32_t art_match8_sum_sad(const uint8_t *a, const uint8_t *w, uint32_t dim)
{
    const uint8_t *wc = w + dim;
    uint32_t distance = 0, weights = 0, i;
    for (i = 0; i + 4u <= dim; i += 4u) {
        uint32_t x, u, v;
        memcpy(&x, a + i, 4); /* one load each: the cores that have USADA8 read unaligned words */
        memcpy(&u, w + i, 4);
        memcpy(&v, wc + i, 4);
        distance = __usada8(x, u, distance);
        distance = __usada8(~x, v, distance);
        weights = __usada8(u, 0u, weights);
        weights = __usada8(v, 0u, weights);
    }
    return (255u * i + weights - distance) / 2u + art_match8_sum_from(a, w, dim, i);
}
#endif

#if HSART_SIMD_SSE2
/*
 * SSE2 has an unsigned 8-bit minimum (pminub) and a sum of 8 bytes into a
 * 64-bit lane (psadbw against zero): 16 elements a step, the complement
 * 255 - x as ~x. Each 64-bit lane adds at most dim / 16 sums of 8 bytes,
 * below 2^22: its low 32 bits hold it.
 */
static inline uint32_t art_match8_sum_sse2(const uint8_t *a, const uint8_t *w, uint32_t dim)
{
    const __m128i zero = _mm_setzero_si128(), all = _mm_set1_epi8(-1);
    const uint8_t *wc = w + dim;
    __m128i acc = zero;
    uint32_t i, total;
    for (i = 0; i + 16u <= dim; i += 16u) {
        const __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(a + i));
        const __m128i u = _mm_loadu_si128((const __m128i *)(const void *)(w + i));
        const __m128i v = _mm_loadu_si128((const __m128i *)(const void *)(wc + i));
        const __m128i e = _mm_add_epi8(_mm_min_epu8(x, u), _mm_min_epu8(_mm_xor_si128(x, all), v));
        acc = _mm_add_epi64(acc, _mm_sad_epu8(e, zero));
    }
    total = (uint32_t)_mm_cvtsi128_si32(acc) + (uint32_t)_mm_cvtsi128_si32(_mm_srli_si128(acc, 8));
    return total + art_match8_sum_from(a, w, dim, i);
}
#endif

#if HSART_SIMD_AVX2
/* AVX2: as SSE2, 32 elements a step, the count cells of a block in one call (one per block behind the
 * target attribute). */
__attribute__((target("avx2"))) static void art_match8_sums_avx2(const uint8_t *a, const uint8_t *w, uint32_t dim,
                                                                 uint32_t count, uint32_t *sums)
{
    const __m256i zero = _mm256_setzero_si256(), all = _mm256_set1_epi8(-1);
    uint32_t k, i;
    for (k = 0; k < count; k++) {
        const uint8_t *u0 = w + (size_t)k * 2u * dim, *v0 = u0 + dim;
        __m256i acc = zero;
        __m128i half;
        for (i = 0; i + 32u <= dim; i += 32u) {
            const __m256i x = _mm256_loadu_si256((const __m256i *)(const void *)(a + i));
            const __m256i u = _mm256_loadu_si256((const __m256i *)(const void *)(u0 + i));
            const __m256i v = _mm256_loadu_si256((const __m256i *)(const void *)(v0 + i));
            const __m256i e = _mm256_add_epi8(_mm256_min_epu8(x, u), _mm256_min_epu8(_mm256_xor_si256(x, all), v));
            acc = _mm256_add_epi64(acc, _mm256_sad_epu8(e, zero));
        }
        half = _mm_add_epi64(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
        sums[k] = (uint32_t)_mm_cvtsi128_si32(half) + (uint32_t)_mm_cvtsi128_si32(_mm_srli_si128(half, 8)) +
                  art_match8_sum_from(a, u0, dim, i);
    }
}
#endif

#endif /* HSART_ART_MATCH8_H */
