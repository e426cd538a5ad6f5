/* A taught map: a memory blob used in place as the first cells of a memory (include/hsart/map.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/map.h"
#include "hsart/persist.h"
#include "art_internal.h"
#include "map_internal.h"
#include "persist_internal.h"

/* Offsets in a version-1 blob (persist.h). */
#define FRAMES_AT 28u
#define CELLS_AT HSART_PERSIST_HEADER_LENGTH
#define CELL_BYTES 12u

/* The blob's u16 weights can be read in place: a little-endian host and an even address. */
static int usable_in_place(const uint8_t *weights)
{
    const uint16_t probe = 1u;
    uint8_t low;
    memcpy(&low, &probe, 1);
    return low == 1u && ((uintptr_t)(const void *)weights & 1u) == 0u;
}

hsart_status_t hsart_map_restore(hsart_art_t *art)
{
    const size_t cell_bytes = hsart_art_cell_bytes(&art->config);
    const uint8_t *meta = art->map_blob + CELLS_AT;
    uint32_t j;

    for (j = 0; j < art->map_cells; j++, meta += CELL_BYTES) {
        art->cells[j].weight_sum =
            hsart_art_weight_sum(&art->config, (const uint8_t *)art->map + (size_t)j * cell_bytes);
        art->cells[j].activations = hsart_le32_get(meta);
        art->cells[j].first_frame = hsart_le32_get(meta + 4);
        art->cells[j].last_frame = hsart_le32_get(meta + 8);
    }
    art->count = art->map_cells;
    art->frames = hsart_le32_get(art->map_blob + FRAMES_AT);
    return HSART_OK;
}

hsart_status_t hsart_art_init_map(hsart_art_t *art, const hsart_art_config_t *config, const uint8_t *map,
                                  size_t map_size, uint16_t *weights, size_t weights_len, hsart_cell_t *cells,
                                  size_t cells_len)
{
    hsart_art_config_t taught;
    size_t need_weights, need_cells;
    uint32_t map_cells;
    const uint8_t *map_weights;
    hsart_status_t status;

    if (art == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(art, 0, sizeof *art);
    if (config == NULL || map == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = hsart_persist_check(map, map_size);
    if (status == HSART_OK) {
        status = hsart_persist_peek(map, map_size, &taught, &map_cells);
    }
    if (status == HSART_OK) {
        status = hsart_art_buffer_lengths(config, &need_weights, &need_cells);
    }
    if (status != HSART_OK) {
        return status;
    }
    if (taught.dim != config->dim) {
        return HSART_ERR_DIMENSION;
    }
    if (hsart_art_is_narrow(&taught) != hsart_art_is_narrow(config)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    if (map_cells > config->capacity) {
        return HSART_ERR_CAPACITY;
    }
    /* The weights start at the even offset 40 + 12 * count; 8-bit ones are bytes, usable anywhere. */
    map_weights = map + CELLS_AT + (size_t)map_cells * CELL_BYTES;
    if (!hsart_art_is_narrow(&taught) && !usable_in_place(map_weights)) {
        return HSART_ERR_MAP;
    }
    need_weights -= (size_t)map_cells * hsart_art_cell_bytes(&taught) / 2u; /* the learned cells only: uint16_t */
    if ((need_weights > 0 && weights == NULL) || (need_cells > 0 && cells == NULL)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (weights_len < need_weights || cells_len < need_cells) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    art->config = *config;
    art->config.weight_bits = taught.weight_bits; /* 8 or 16, as the config's */
    art->config.vigilance = taught.vigilance;
    art->config.choice = taught.choice;
    art->config.learning_rate = taught.learning_rate;
    art->weights = weights;
    art->cells = cells;
    art->map = map_weights;
    art->map_blob = map;
    art->map_cells = map_cells;
    art->restore_map = hsart_map_restore;
    art->initialized = HSART_ART_INITIALIZED;
    return hsart_map_restore(art);
}
