/**
 * @file map.h
 * @brief A taught map: a memory blob in read-only memory (memory-mapped
 *        flash, a const array), used in place, under a memory that learns
 *        on top of it.
 *
 * A robot taught a route carries its memory as a blob (persist.h, format
 * version 1) in flash. hsart_art_init_map makes a memory whose first cells
 * are the blob's: their weights are read from the blob where it lies, with
 * no copy, and only their metadata (16 bytes a cell, hsart_cell_t) is in
 * RAM. The cells learned after them go to the caller's weights buffer. At
 * dim 128 a map cell costs 524 bytes of flash and 16 of RAM; a learned cell
 * 512 + 16 bytes of RAM.
 *
 * The map's cells never learn: a presentation they win advances their
 * metadata (activations, last_frame) and the frame count as for any cell,
 * but their weights stay as taught (flash is not rewritten per frame). Every
 * result, and every cell's match (hsart_art_present_scores), is otherwise
 * that of one memory holding all the cells, in the same order
 * (tests/test_map.c checks it frame by frame). hsart_persist_save and
 * hsart_persist_write save the whole memory, map and learned cells, as one
 * blob: the next map, for instance.
 *
 * Using the blob in place needs a little-endian host (the blob's u16 weights
 * are little-endian) and weights aligned to 2 bytes: the blob itself at an
 * even address (its weights start at the even offset 40 + 12 * count). The
 * blob must stay where it is, unchanged, while the memory is in use.
 * `python -m hsart.flashmap` writes a blob as a C array to link into a
 * firmware (docs/firmware.md).
 */
#ifndef HSART_MAP_H
#define HSART_MAP_H

#include "hsart/api.h"

#include <stddef.h>
#include <stdint.h>

#include "hsart/art.h"
#include "hsart/status.h"
#include "hsart/tracker.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Elements (uint16_t) of the weights buffer of a memory of capacity cells
 * whose first map_cells come from a map: the learned cells' weights, 0 when
 * none can be learned or the arguments are out of range.
 */
#define HSART_MAP_WEIGHTS_LENGTH(dim, capacity, map_cells) \
    ((capacity) > (map_cells) ? HSART_ART_WEIGHTS_LENGTH(dim, (capacity) - (map_cells)) : (size_t)0)

/**
 * @brief Bind a memory to a map and to buffers for the cells learned after
 *        it. The memory starts as the map was saved: its cells, their
 *        metadata, its frame count and its vigilance, choice and learning
 *        rate (as hsart_persist_load sets them); config gives dim, which must
 *        be the map's, and capacity, the cells in all, map included.
 *
 * Cost: the checks of hsart_persist_check (one pass over the blob, CRC
 * included) and one sum of each map cell's weights.
 *
 * @param art         the instance (marked uninitialized on error)
 * @param config      dim and capacity (>= the map's cells); the rest is the map's
 * @param map         the blob, at an even address, in read-only memory; it
 *                    must outlive the memory, unchanged
 * @param map_size    its bytes
 * @param weights     HSART_MAP_WEIGHTS_LENGTH(dim, capacity, map cells) elements
 *                    (NULL allowed when that is 0)
 * @param weights_len elements at weights
 * @param cells       capacity elements (the map's cells' metadata too)
 * @param cells_len   elements at cells
 * @return HSART_OK; HSART_ERR_NULL_POINTER; any status of
 *         hsart_persist_check for a blob that is not a valid memory;
 *         HSART_ERR_DIMENSION (config's dim out of range or not the map's);
 *         HSART_ERR_WEIGHT_BITS (config's weight_bits not the map's, or not
 *         0, 8 or 16);
 *         HSART_ERR_CAPACITY (capacity above HSART_ART_MAX_CAPACITY or below
 *         the map's cells); HSART_ERR_SIZE_OVERFLOW; HSART_ERR_MAP (a
 *         big-endian host, or the blob at an odd address);
 *         HSART_ERR_BUFFER_TOO_SMALL.
 */
HSART_API hsart_status_t hsart_art_init_map(hsart_art_t *art, const hsart_art_config_t *config, const uint8_t *map,
                                            size_t map_size, uint16_t *weights, size_t weights_len,
                                            hsart_cell_t *cells, size_t cells_len);

/**
 * Words (uint32_t) of the arena of a tracker over a map of map_cells cells
 * (hsart_tracker_init_map): HSART_TRACKER_ARENA_WORDS less the map's
 * weights, dim words a cell. Evaluates its arguments more than once.
 */
#define HSART_TRACKER_MAP_ARENA_WORDS(dim, capacity, map_cells, length, history) \
    (HSART_TRACKER_ARENA_WORDS(dim, capacity, length, history) - (size_t)(dim) * (size_t)(map_cells))

/**
 * @brief uint32_t words of the arena of a tracker over a map of map_cells
 *        cells (hsart_tracker_init_map): hsart_tracker_arena_words less the
 *        map's weights, dim words a cell.
 * @param config    the configuration (memory.capacity counts the map's cells too)
 * @param map_cells the map's cells (hsart_persist_peek gives them)
 * @param words     out: the arena's length in uint32_t words
 * @return HSART_OK; the statuses of hsart_tracker_arena_words;
 *         HSART_ERR_CAPACITY when map_cells is above the capacity.
 */
HSART_API hsart_status_t hsart_tracker_map_arena_words(const hsart_tracker_config_t *config, uint32_t map_cells,
                                                       size_t *words);

/**
 * @brief hsart_tracker_init whose memory starts from a map
 *        (hsart_art_init_map): the map's weights stay in place, and the
 *        arena holds everything else, the learned cells' weights included.
 *
 * config->memory.capacity counts every cell, the map's included; the map's
 * dim must be the tracker's descriptor length (or config->memory.dim).
 * The tracker starts at frame 0 with no sequence and no candidate run: as
 * after loading a memory blob into a tracker, the map's cells are places
 * already known, and the frames and sequences start again. A reset goes
 * back to the map. Snapshots of the tracker (snapshot.h, journal.h) save
 * the map's cells with the rest; loading one into a tracker over a map is
 * refused (HSART_ERR_MAP).
 *
 * @param tracker     the instance (zeroed on error)
 * @param config      the configuration, copied
 * @param map         a memory blob at an even address, unchanged while the tracker runs
 * @param map_size    its bytes
 * @param arena       arena_words words, caller memory
 * @param arena_words at least hsart_tracker_map_arena_words (bounded by
 *                    HSART_TRACKER_MAP_ARENA_WORDS(dim, capacity, map cells,
 *                    length, history))
 * @return HSART_OK; HSART_ERR_NULL_POINTER; the statuses of
 *         hsart_tracker_init; HSART_ERR_DIMENSION (the map's dim is not the
 *         tracker's); HSART_ERR_CAPACITY (more map cells than the capacity);
 *         HSART_ERR_BUFFER_TOO_SMALL; then those of hsart_art_init_map (the
 *         blob's checks, HSART_ERR_MAP). The map's header is read before
 *         the arena's size is checked, the whole blob after.
 */
HSART_API hsart_status_t hsart_tracker_init_map(hsart_tracker_t *tracker, const hsart_tracker_config_t *config,
                                                const uint8_t *map, size_t map_size, uint32_t *arena,
                                                size_t arena_words);

#ifdef __cplusplus
}
#endif

#endif /* HSART_MAP_H */
