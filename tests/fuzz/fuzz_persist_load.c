/*
 * libFuzzer target: the blob loader (persist.h) on arbitrary bytes.
 * A blob that loads must survive a save and load again unchanged.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hsart/persist.h"

enum { MAX_DIM = 256, MAX_CELLS = 64 };

static uint16_t weights[2 * MAX_DIM * MAX_CELLS];
static hsart_cell_t cells[MAX_CELLS];
static uint8_t again[HSART_PERSIST_BLOB_SIZE(MAX_DIM, MAX_CELLS)];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hsart_art_config_t config;
    hsart_art_t art;
    uint32_t count = 0;
    size_t n = 0;
    hsart_status_t checked = hsart_persist_check(data, size);

    if (hsart_persist_peek(data, size, &config, &count) != HSART_OK) {
        if (checked == HSART_OK) {
            abort(); /* a blob that checks must peek */
        }
        return 0;
    }
    if (config.dim > MAX_DIM) {
        config.dim = 8; /* still exercise the dimension check */
    }
    config.capacity = count < MAX_CELLS ? count : MAX_CELLS;
    if (hsart_art_init(&art, &config, weights, 2u * config.dim * MAX_CELLS, cells, MAX_CELLS) != HSART_OK) {
        return 0;
    }
    if (hsart_persist_load(&art, data, size) != HSART_OK) {
        if (art.count != 0 || art.frames != 0) {
            abort(); /* a failed load changed the memory */
        }
        return 0;
    }
    if (checked != HSART_OK || hsart_persist_save(&art, again, sizeof again, &n) != HSART_OK || n != size ||
        memcmp(again + 16, data + 16, size - 20) != 0 || hsart_persist_check(again, n) != HSART_OK) {
        abort(); /* loaded content does not round-trip */
    }
    return 0;
}
