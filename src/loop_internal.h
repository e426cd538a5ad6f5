/* Internals of the candidate layer (include/hsart/loop.h), shared by loop.c and tracker.c. */
#ifndef HSART_LOOP_INTERNAL_H
#define HSART_LOOP_INTERNAL_H

#include <stdint.h>

#include "hsart/loop.h"

/* The default exclusion_frames of the candidate layer (and of the sequence matcher, seq_internal.h). */
#define HSART_LOOP_DEFAULT_EXCLUSION 10u

/* The initializer of the candidate layer's default configuration with that exclusion (hsart_loop_config_default:
 * HSART_LOOP_DEFAULT_EXCLUSION; the tracker's default: its sequence's). */
#define HSART_LOOP_CONFIG_DEFAULTS(exclusion_)                                                                   \
    {                                                                                                            \
        .exclusion_frames = (exclusion_), .consistency = 3, .tolerance = 2, .min_match = 0, .max_gap = 1          \
    }

/* The end of hsart_loop_init for a zeroed loop whose cells (non-NULL unless capacity is 0) and capacity (at most
 * HSART_ART_MAX_CAPACITY) the caller has checked: HSART_ERR_LOOP_CONFIG (*loop untouched), or HSART_OK with
 * *loop bound and reset. hsart_tracker_bind calls it, its plan having bounded the capacity. */
hsart_status_t hsart_loop_bind(hsart_loop_t *loop, const hsart_loop_config_t *config, hsart_loop_cell_t *cells,
                               uint32_t capacity);

/* hsart_loop_update after its checks of the instance (non-NULL arguments; loop bound by hsart_loop_init or
 * hsart_loop_bind, its consistency as they accepted it): its checks of the frame, then the update, with
 * hsart_loop_update's statuses. hsart_tracker_descriptor calls it for its own candidate layer, which its init
 * bound. */
hsart_status_t hsart_loop_advance(hsart_loop_t *loop, const hsart_art_result_t *result, hsart_loop_decision_t *decision);

#endif /* HSART_LOOP_INTERNAL_H */
