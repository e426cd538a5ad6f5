/*
 * A firmware that boots with a taught map in flash and learns on top of it.
 *
 * The map (build/map.c, hsart_taught_map) is a memory blob taught on the
 * host on the first pass of a recording (`hsart run --save`) and turned into
 * a C array by `python -m hsart.flashmap`: it stays in flash and
 * hsart_art_init_map reads its weights in place. Its cells recognise and
 * win but never learn; the cells learned after it go to a static RAM buffer
 * of LEARNED cells. The "camera" is build/descriptors.h (descriptors.py):
 * every 2nd frame of the same recording, so first frames the map was taught
 * on, then the revisit it was not. Printed by semihosting: the map, how many
 * frames its cells won, how many cells were learned, the memory's count, the
 * next map (the memory saved: map and learned cells) and the memory after a
 * reset (the map again). Exit status 0, or 1 at the first hsart error (its
 * name printed). docs/firmware.md ("A taught map in flash") generates both
 * headers, builds it and runs it on QEMU's mps2-an385 board (Cortex-M3).
 */
#include <stdint.h>
#include <stdio.h>

#include "descriptors.h"
#include "hsart/hsart.h"
#include "map.h"

enum { DIM = 128, MAP_CELLS_MAX = 32, LEARNED = 16, CELLS = MAP_CELLS_MAX + LEARNED };
/* What a tracker would add per cell (candidate runs, score, sequence rows, cell mean), with the sequence
 * matcher's default length: its arena's bytes for 2 cells less for none, halved, less the memory's own. */
enum { LENGTH = HSART_SEQ_DEFAULT_LENGTH };
#define TRACKER_PER_CELL                                                                                        \
    (4u * (HSART_TRACKER_ARENA_WORDS(DIM, 2, LENGTH, 0) - HSART_TRACKER_ARENA_WORDS(DIM, 0, LENGTH, 0)) / 2u - \
     4u * DIM - sizeof(hsart_cell_t))

/* RAM: the learned cells' weights (the map's stay in flash) and every cell's metadata, map cells included. */
static uint16_t weights[HSART_MAP_WEIGHTS_LENGTH(DIM, CELLS, MAP_CELLS_MAX)];
static hsart_cell_t cells[CELLS];
static hsart_art_t memory;
/* The next map: the memory saved at the end (a robot would write it to flash, hsart_persist_write). */
static union {
    uint32_t align;
    uint8_t bytes[HSART_PERSIST_BLOB_SIZE(DIM, CELLS)];
} next_map;

static int failed(const char *call, hsart_status_t status)
{
    printf("%s: %s\n", call, hsart_status_str(status));
    return 1;
}

int main(void)
{
    hsart_art_config_t config = hsart_art_config_default();
    hsart_art_config_t taught;
    hsart_art_result_t r;
    hsart_status_t status;
    uint32_t map_cells, taught_frames, i;
    uint32_t seen[2] = {0, 0}, map_won[2] = {0, 0}, learned_won[2] = {0, 0}, learned[2] = {0, 0};
    size_t size;

    /* The map's cell count sets the capacity: its cells plus LEARNED (the weights buffer's cells). */
    status = hsart_persist_peek(hsart_taught_map, hsart_taught_map_size, &taught, &map_cells);
    if (status != HSART_OK) {
        return failed("hsart_persist_peek", status);
    }
    if (map_cells > MAP_CELLS_MAX) {
        printf("the map has %u cells, this firmware room for %u\n", (unsigned)map_cells, (unsigned)MAP_CELLS_MAX);
        return 1;
    }
    config.dim = DIM;
    config.capacity = map_cells + LEARNED;
    status = hsart_art_init_map(&memory, &config, hsart_taught_map, hsart_taught_map_size, weights,
                                sizeof weights / sizeof weights[0], cells, sizeof cells / sizeof cells[0]);
    if (status != HSART_OK) {
        return failed("hsart_art_init_map", status);
    }
    taught_frames = memory.frames; /* the map was taught on the recording's frames 0 .. taught_frames - 1 */
    printf("map: %u cells taught on %u frames, %u bytes of flash\n", (unsigned)memory.map_cells,
           (unsigned)taught_frames, (unsigned)hsart_taught_map_size);
    printf("RAM: %u bytes for the map's cells (%u each), %u for %u learned cells (%u each); "
           "a tracker would add %u a cell (sequences of %u)\n",
           (unsigned)(memory.map_cells * sizeof(hsart_cell_t)), (unsigned)sizeof(hsart_cell_t),
           (unsigned)(sizeof weights + LEARNED * sizeof(hsart_cell_t)), (unsigned)LEARNED,
           (unsigned)(sizeof weights / LEARNED + sizeof(hsart_cell_t)), (unsigned)TRACKER_PER_CELL,
           (unsigned)LENGTH);

    for (i = 0; i < DESCRIPTOR_COUNT; i++) {
        const int again = descriptor_frame[i] < taught_frames; /* 1: a frame the map was taught on */
        const uint32_t k = again ? 0u : 1u;
        status = hsart_art_present(&memory, descriptors[i], DESCRIPTOR_DIM, true, &r);
        if (status != HSART_OK) {
            return failed("hsart_art_present", status);
        }
        seen[k]++;
        if (r.is_new) {
            learned[k]++;
        } else if ((uint32_t)r.cell < memory.map_cells) {
            map_won[k]++;
        } else {
            learned_won[k]++;
        }
    }
    for (i = 0; i < 2; i++) {
        printf("%s: %u frames, %u won by map cells, %u by learned cells, %u new cells learned\n",
               i == 0 ? "taught frames again" : "frames not taught", (unsigned)seen[i], (unsigned)map_won[i],
               (unsigned)learned_won[i], (unsigned)learned[i]);
    }
    printf("memory: %u cells (%u map, %u learned), %u frames\n", (unsigned)memory.count,
           (unsigned)memory.map_cells, (unsigned)(memory.count - memory.map_cells), (unsigned)memory.frames);

    /* Saved, the memory is one blob of every cell, map and learned: the next map. */
    status = hsart_persist_save(&memory, next_map.bytes, sizeof next_map.bytes, &size);
    if (status == HSART_OK) {
        status = hsart_persist_check(next_map.bytes, size);
    }
    if (status == HSART_OK) {
        status = hsart_persist_peek(next_map.bytes, size, &taught, &i);
    }
    if (status != HSART_OK) {
        return failed("hsart_persist_save", status);
    }
    printf("next map (hsart_persist_save): %u cells, %u bytes\n", (unsigned)i, (unsigned)size);

    /* A reset forgets what was learned: the memory is the map again. */
    status = hsart_art_reset(&memory);
    if (status != HSART_OK) {
        return failed("hsart_art_reset", status);
    }
    printf("after hsart_art_reset: %u cells, %u frames\n", (unsigned)memory.count, (unsigned)memory.frames);
    return 0;
}
