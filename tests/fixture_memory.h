/*
 * A small memory with varied content for the persistence tests: seeded
 * descriptors around a few centres, learning rate 0.5, so that weights,
 * activations and frames all differ between cells.
 */
#ifndef HSART_TESTS_FIXTURE_MEMORY_H
#define HSART_TESTS_FIXTURE_MEMORY_H

#include <stdint.h>
#include <string.h>

#include "hsart/art.h"

enum { FIX_DIM = 8, FIX_CAP = 24 };

typedef struct fixture {
    hsart_art_t art;
    uint16_t weights[HSART_ART_WEIGHTS_LENGTH(FIX_DIM, FIX_CAP)];
    hsart_cell_t cells[FIX_CAP];
} fixture_t;

static uint32_t fixture_rand(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* Descriptor number i of the stream seeded by seed: one of 5 centres plus noise. */
static void fixture_descriptor(uint32_t seed, uint32_t i, uint16_t *a)
{
    uint32_t s = seed * 7919u + i * 104729u, centre, k;
    centre = fixture_rand(&s) % 5u;
    for (k = 0; k < FIX_DIM; k++) {
        uint32_t base = (centre * 9973u + k * 15013u) % 60000u;
        a[k] = (uint16_t)(base + fixture_rand(&s) % 5000u);
    }
}

static void fixture_init(fixture_t *f, uint32_t capacity)
{
    hsart_art_config_t c = hsart_art_config_default();
    memset(f, 0, sizeof *f);
    c.dim = FIX_DIM;
    c.capacity = capacity;
    c.vigilance = 62000;
    c.learning_rate = 32768;
    (void)hsart_art_init(&f->art, &c, f->weights, sizeof f->weights / sizeof f->weights[0], f->cells, FIX_CAP);
}

/* Present frames [from, to) of stream seed with learning. */
static void fixture_feed(fixture_t *f, uint32_t seed, uint32_t from, uint32_t to)
{
    uint16_t a[FIX_DIM];
    hsart_art_result_t r;
    uint32_t i;
    for (i = from; i < to; i++) {
        fixture_descriptor(seed, i, a);
        (void)hsart_art_present(&f->art, a, FIX_DIM, true, &r);
    }
}

#endif /* HSART_TESTS_FIXTURE_MEMORY_H */
