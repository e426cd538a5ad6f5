/* A tracker whose memory starts from a taught map (hsart_tracker_init_map, include/hsart/map.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/map.h"
#include "hsart/persist.h"
#include "art_internal.h"
#include "tracker_internal.h"

/*
 * The arena of l without the weights of a map of map_cells cells: every buffer after the weights moves
 * back by the map's words. HSART_ERR_CAPACITY when the map has more cells than the capacity.
 */
static hsart_status_t drop_map_weights(hsart_tracker_layout_t *l, const hsart_art_config_t *memory,
                                       uint32_t map_cells)
{
    size_t learned, saved, i;
    if (map_cells > l->cells_len) {
        return HSART_ERR_CAPACITY;
    }
    /* uint16_t elements of the cells the map leaves, at l's dim (the configuration's may be 0: the
     * descriptor's); map_cells <= capacity, so no overflow. */
    learned = (l->cells_len - map_cells) * l->dim * (hsart_art_is_narrow(memory) ? 1u : 2u);
    saved = HSART_TRACKER_HALF_WORDS(l->weights_len) - HSART_TRACKER_HALF_WORDS(learned);
    for (i = 1; i <= HSART_TRACKER_BUFFERS; i++) { /* every offset after the weights' */
        *hsart_tracker_layout_offset(l, i) -= saved;
    }
    l->weights_len = learned;
    return HSART_OK;
}

hsart_status_t hsart_tracker_map_arena_words(const hsart_tracker_config_t *config, uint32_t map_cells,
                                             size_t *words)
{
    hsart_tracker_layout_t l;
    hsart_status_t status;
    if (config == NULL || words == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = hsart_tracker_plan(config, &l);
    if (status == HSART_OK) {
        status = drop_map_weights(&l, &config->memory, map_cells);
    }
    if (status == HSART_OK) {
        *words = l.total;
    }
    return status;
}

hsart_status_t hsart_tracker_init_map(hsart_tracker_t *tracker, const hsart_tracker_config_t *config,
                                      const uint8_t *map, size_t map_size, uint32_t *arena, size_t arena_words)
{
    hsart_tracker_layout_t l;
    hsart_art_config_t memory, taught;
    uint32_t map_cells = 0;
    hsart_status_t status;

    if (tracker == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(tracker, 0, sizeof *tracker);
    if (config == NULL || map == NULL || arena == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!hsart_tracker_options_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    status = hsart_tracker_plan(config, &l);
    if (status == HSART_OK) {
        status = hsart_persist_peek(map, map_size, &taught, &map_cells); /* the header; all of it below */
    }
    if (status != HSART_OK) {
        return status;
    }
    if (taught.dim != l.dim) {
        return HSART_ERR_DIMENSION;
    }
    if (hsart_art_is_narrow(&taught) != hsart_art_is_narrow(&config->memory)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    status = drop_map_weights(&l, &config->memory, map_cells);
    if (status != HSART_OK) {
        return status;
    }
    if (arena_words < l.total) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    memory = config->memory;
    memory.dim = (uint32_t)l.dim;
    status = hsart_art_init_map(&tracker->memory, &memory, map, map_size, (uint16_t *)(void *)(arena + l.weights),
                                l.weights_len, (hsart_cell_t *)(void *)(arena + l.cells), l.cells_len);
    return status == HSART_OK ? hsart_tracker_bind(tracker, config, &l, arena) : status;
}
