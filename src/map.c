/* A taught map: a memory blob used in place as the first cells of a memory (include/hsart/map.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/map.h"
#include "hsart/persist.h"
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
    const uint32_t per_cell = 2u * art->config.dim;
    const int narrow = art->config.weight_bits == 8u;
    const uint8_t *meta = art->map_blob + CELLS_AT;
    uint32_t j, i;

    for (j = 0; j < art->map_cells; j++, meta += CELL_BYTES) {
        const size_t first = (size_t)j * per_cell;
        uint32_t sum = 0; /* < 2 * 32768 * 65536 = 2^32 */
        for (i = 0; i < per_cell; i++) {
            sum += narrow ? ((const uint8_t *)art->map)[first + i] : ((const uint16_t *)art->map)[first + i];
        }
        /* In unorm16 units (art.h): 257 times an 8-bit sum, below 2^32. */
        art->cells[j].weight_sum = narrow ? sum * 257u : sum;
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
    if ((taught.weight_bits == 8u) != (config->weight_bits == 8u)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    if (map_cells > config->capacity) {
        return HSART_ERR_CAPACITY;
    }
    /* The weights start at the even offset 40 + 12 * count; 8-bit ones are bytes, usable anywhere. */
    map_weights = map + CELLS_AT + (size_t)map_cells * CELL_BYTES;
    if (taught.weight_bits != 8u && !usable_in_place(map_weights)) {
        return HSART_ERR_MAP;
    }
    /* The learned cells only: 2 * dim uint16_t elements a map cell, dim with 8-bit weights. */
    need_weights -= (size_t)map_cells * (taught.weight_bits == 8u ? 1u : 2u) * config->dim;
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
