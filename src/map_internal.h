/* The map's part of hsart_art_reset (art.c calls it through hsart_art_t.restore_map), in map.c. */
#ifndef HSART_MAP_INTERNAL_H
#define HSART_MAP_INTERNAL_H

#include "hsart/art.h"
#include "hsart/status.h"

/* Put an initialized memory with a map back as the map was attached: count, frames, and each map cell's
 * metadata read from the blob, its weight sum recomputed. */
hsart_status_t hsart_map_restore(hsart_art_t *art);

#endif /* HSART_MAP_INTERNAL_H */
