/*
 * Private to art.c: S_j = |min(I, w_j)|, the hot loop of present.
 *
 * I = (a, 65535 - a) is complement-coded from the descriptor a once per
 * call (art_match_init); art_match_sum then reads the 2 * dim weights of one
 * cell once. Two implementations give identical sums: portable C, and SSE2
 * on x86 hosts (simd.h). The test suite runs every unit test on both.
 */
#ifndef HSART_ART_MATCH_H
#define HSART_ART_MATCH_H

#include <stdbool.h>
#include <stdint.h>

#include "simd.h"

/*
 * Largest dim the SSE2 path serves: it keeps the biased input on the stack
 * (4 * dim bytes, 1 KiB). Longer descriptors take the portable loop.
 */
#define ART_MATCH_SIMD_MAX_DIM 256u

typedef struct art_match {
    const uint16_t *a; /* the descriptor, dim elements */
    uint32_t dim;
#if HSART_SIMD_SSE2
    bool simd;                                      /* dim <= ART_MATCH_SIMD_MAX_DIM */
    int16_t biased[2u * ART_MATCH_SIMD_MAX_DIM]; /* I - 32768, element by element */
#endif
} art_match_t;

/*
 * Portable: blocks of ART_MATCH_LANES independent sums with a constant trip
 * count, so that compilers vectorize them even at -O2 (GCC's cheap cost
 * model); on a Cortex-M they stay a compare, a select and an add per element.
 * Each lane sums at most 2 * 32768 / ART_MATCH_LANES values below 2^16.
 */
#define ART_MATCH_LANES 16u

static inline uint32_t art_match_sum_portable(const uint16_t *a, const uint16_t *w, uint32_t dim)
{
    uint32_t lane[ART_MATCH_LANES] = {0};
    uint32_t total = 0, i, k;
    const uint16_t *wc = w + dim;
    for (i = 0; i + ART_MATCH_LANES <= dim; i += ART_MATCH_LANES) {
        for (k = 0; k < ART_MATCH_LANES; k++) {
            uint16_t x = a[i + k], y = w[i + k];
            uint16_t xc = (uint16_t)(65535u - x), yc = wc[i + k];
            lane[k] += (uint32_t)(x < y ? x : y) + (uint32_t)(xc < yc ? xc : yc);
        }
    }
    for (; i < dim; i++) {
        uint16_t x = a[i], y = w[i];
        uint16_t xc = (uint16_t)(65535u - x), yc = wc[i];
        total += (uint32_t)(x < y ? x : y) + (uint32_t)(xc < yc ? xc : yc);
    }
    for (k = 0; k < ART_MATCH_LANES; k++) {
        total += lane[k];
    }
    return total;
}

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

/* Prepare the matcher for descriptor a of length dim (1..HSART_ART_MAX_DIM). */
static inline void art_match_init(art_match_t *m, const uint16_t *a, uint32_t dim)
{
    m->a = a;
    m->dim = dim;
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

/* S = |min(I, w)| over the 2 * dim weights w of one cell. */
static inline uint32_t art_match_sum(const art_match_t *m, const uint16_t *w)
{
#if HSART_SIMD_SSE2
    if (m->simd) {
        return art_match_sum_sse2(m->biased, w, 2u * m->dim);
    }
#endif
    return art_match_sum_portable(m->a, w, m->dim);
}

#endif /* HSART_ART_MATCH_H */
