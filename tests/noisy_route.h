/* The route the tracker's suites drive (test_tracker.c, weight_bits.c): descriptors, no images. */
#ifndef HSART_TESTS_NOISY_ROUTE_H
#define HSART_TESTS_NOISY_ROUTE_H

#include <stddef.h>
#include <stdint.h>

/* A linear congruential step; the top 24 bits of the state. */
static inline uint32_t noisy_route_rnd(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/*
 * places + 20 distinct descriptors of dim unorm16 elements drawn from seed (into places_out, (places + 20) * dim
 * elements), then the stream (2 * places + 20 frames of dim, row by row): the first places driven twice, then
 * the 20 others, each frame its place's descriptor with noise of -300 .. +300 an element, clamped.
 */
static inline void noisy_route(uint32_t places, uint32_t dim, uint32_t seed, uint16_t *places_out, uint16_t *stream)
{
    const uint32_t frames = 2u * places + 20u;
    uint32_t p, j, t, s = seed;
    for (p = 0; p < places + 20u; p++) {
        for (j = 0; j < dim; j++) {
            places_out[(size_t)p * dim + j] = (uint16_t)(noisy_route_rnd(&s) & 0xFFFFu);
        }
    }
    for (t = 0; t < frames; t++) {
        p = t < places ? t : t - places;
        for (j = 0; j < dim; j++) {
            const int32_t v = (int32_t)places_out[(size_t)p * dim + j] + (int32_t)(noisy_route_rnd(&s) % 601u) - 300;
            stream[(size_t)t * dim + j] = (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v);
        }
    }
}

#endif /* HSART_TESTS_NOISY_ROUTE_H */
