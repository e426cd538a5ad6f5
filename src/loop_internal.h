/* Internals of the candidate layer (include/hsart/loop.h), shared by loop.c and tracker.c. */
#ifndef HSART_LOOP_INTERNAL_H
#define HSART_LOOP_INTERNAL_H

#include <stdint.h>

#include "hsart/loop.h"

/* The end of hsart_loop_init for a zeroed loop whose cells (non-NULL unless capacity is 0) and capacity (at most
 * HSART_ART_MAX_CAPACITY) the caller has checked: HSART_ERR_LOOP_CONFIG (*loop untouched), or HSART_OK with
 * *loop bound and reset. hsart_tracker_bind calls it, its plan having bounded the capacity. */
hsart_status_t hsart_loop_bind(hsart_loop_t *loop, const hsart_loop_config_t *config, hsart_loop_cell_t *cells,
                               uint32_t capacity);

#endif /* HSART_LOOP_INTERNAL_H */
