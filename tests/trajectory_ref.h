/* A direct computation of the tracker's trajectory_match, shared by the tracker's tests. */
#ifndef HSART_TESTS_TRAJECTORY_REF_H
#define HSART_TESTS_TRAJECTORY_REF_H

#include <stdint.h>

#include "hsart/art.h"

/*
 * tracker.h's trajectory_match, computed directly: the mean over i < length of the match of the cells of
 * frames t - i and best - i, for the pairs whose query frame is seen (frames start at 0 here) and whose
 * reference frame is still in the history (cells: every frame's cell, by frame).
 */
static inline uint32_t direct_trajectory_match(const hsart_art_t *art, const int32_t *cells, uint32_t length,
                                               uint32_t history, uint32_t t, uint32_t best)
{
    const uint32_t lowest = t + 1u > history ? t + 1u - history : 0u;
    uint32_t i, sum = 0, pairs = 0;
    for (i = 0; i < length && i <= t && best >= lowest + i; i++) {
        const uint32_t a = (uint32_t)cells[t - i], b = (uint32_t)cells[best - i];
        const uint16_t *wa = hsart_art_cell_weights(art, a), *wb = hsart_art_cell_weights(art, b);
        uint32_t k, both = 0;
        for (k = 0; k < 2u * art->config.dim; k++) {
            both += wa[k] < wb[k] ? wa[k] : wb[k];
        }
        sum += both / art->config.dim;
        pairs++;
    }
    return pairs ? sum / pairs : 0;
}

#endif /* HSART_TESTS_TRAJECTORY_REF_H */
