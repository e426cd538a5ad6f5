/*
 * Internals of the memory's two weight formats (include/hsart/art.h, docs/contract.md section 4.6),
 * shared by art.c, map.c, persist.c, tracker.c, tracker_map.c, snapshot.c and wm.c.
 */
#ifndef HSART_ART_INTERNAL_H
#define HSART_ART_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"

#define HSART_UNORM8_SCALE 257u /* 65535 / 255: an 8-bit value in unorm16 units */

#if defined(HSART_WEIGHT_BITS) && HSART_WEIGHT_BITS != 8 && HSART_WEIGHT_BITS != 16
#error "HSART_WEIGHT_BITS is 8 or 16 (options.h), or left undefined for both"
#endif

/* The initializer of the memory's default configuration for descriptors of dim elements
 * (hsart_art_config_default: 128; the tracker's default: 0, the descriptor's length). */
#define HSART_ART_CONFIG_DEFAULTS(dim_)                                                                          \
    {                                                                                                            \
        .dim = (dim_), .capacity = 1024, .vigilance = 64224, /* floor(0.98 * 65535 + 0.5) */                     \
            .choice = 66,                                    /* floor(0.001 * 65535 + 0.5) */                    \
            .learning_rate = 65535                           /* 1 */                                             \
    }

/* Whether this build keeps the weight format weight_bits names (0 or 16: unorm16, 8: unorm8): both unless
 * HSART_WEIGHT_BITS (options.h) keeps one. */
static inline int hsart_art_weight_bits_kept(uint32_t weight_bits)
{
#if defined(HSART_WEIGHT_BITS) && HSART_WEIGHT_BITS == 8
    return weight_bits == 8u;
#elif defined(HSART_WEIGHT_BITS)
    return weight_bits != 8u;
#else
    (void)weight_bits;
    return 1;
#endif
}

/*
 * The configuration's weights are unorm8 (weight_bits 8). With HSART_WEIGHT_BITS a constant, so that the
 * other format's code folds away: only for a configuration whose format the build keeps, which every
 * memory's is (hsart_art_buffer_lengths refuses the other, and so does every reader of a blob's header).
 */
static inline int hsart_art_is_narrow(const hsart_art_config_t *config)
{
#ifdef HSART_WEIGHT_BITS
    (void)config;
    return HSART_WEIGHT_BITS == 8;
#else
    return config->weight_bits == 8u;
#endif
}

/* Bytes of one cell's 2 * dim weights: 2 or 1 a weight. */
static inline size_t hsart_art_cell_bytes(const hsart_art_config_t *config)
{
    return (size_t)config->dim * (hsart_art_is_narrow(config) ? 2u : 4u);
}

/* |w| of one cell's 2 * dim weights in unorm16 units (257 times the bytes' sum with 8-bit weights):
 * below 2 * 32768 * 65536 = 2^32 either way. */
static inline uint32_t hsart_art_weight_sum(const hsart_art_config_t *config, const void *weights)
{
    const size_t n = 2u * (size_t)config->dim;
    uint32_t sum = 0;
    size_t i;
    if (hsart_art_is_narrow(config)) {
        for (i = 0; i < n; i++) {
            sum += ((const uint8_t *)weights)[i];
        }
        return sum * HSART_UNORM8_SCALE;
    }
    for (i = 0; i < n; i++) {
        sum += ((const uint16_t *)weights)[i];
    }
    return sum;
}

/* The end of hsart_art_init once hsart_art_buffer_lengths has accepted config and the buffers are known to
 * fit (non-NULL, at least its lengths): HSART_ERR_CHOICE or HSART_ERR_LEARNING_RATE (*art untouched), or
 * HSART_OK with *art bound to them. hsart_tracker_init calls it after its plan, which made those checks. */
hsart_status_t hsart_art_bind(hsart_art_t *art, const hsart_art_config_t *config, uint16_t *weights,
                              hsart_cell_t *cells);

/* hsart_art_present_scores (narrow 0) or hsart_art_present_scores8 (narrow 1) with a scores buffer known to
 * be non-NULL and of the memory's capacity: the same checks but the buffer's, the same result. The tracker
 * presents so, into its own scores buffer (tracker.c). */
hsart_status_t hsart_art_present_bound(hsart_art_t *art, const void *descriptor, int narrow, size_t length, bool learn_now,
                                      hsart_art_result_t *result, uint16_t *scores);

#endif /* HSART_ART_INTERNAL_H */
