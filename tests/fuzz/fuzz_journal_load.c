/*
 * libFuzzer target: the flash journal's loader over an arbitrary flash
 * image. The first input bytes choose the sector and slot sizes; the rest is
 * the flash content (0xFF beyond it, as erased flash).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hsart/journal.h"

enum { FLASH_BYTES = 8192, DIM = 8, CELLS = 32 };

static uint8_t flash_bytes[FLASH_BYTES];
static uint16_t weights[2 * DIM * CELLS];
static hsart_cell_t cells[CELLS];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int image_read(void *context, uint32_t offset, uint8_t *out, size_t length)
{
    (void)context;
    if (offset > FLASH_BYTES || length > FLASH_BYTES - offset) {
        return -1;
    }
    memcpy(out, flash_bytes + offset, length);
    return 0;
}

static int refuse_write(void *context, uint32_t offset, const uint8_t *in, size_t length)
{
    (void)context, (void)offset, (void)in, (void)length;
    abort(); /* loading never writes */
}

static int refuse_erase(void *context, uint32_t offset)
{
    (void)context, (void)offset;
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hsart_flash_t flash;
    hsart_art_config_t config = hsart_art_config_default();
    hsart_art_t art;
    uint32_t seq;

    if (size < 2) {
        return 0;
    }
    memset(&flash, 0, sizeof flash);
    flash.read = image_read;
    flash.write = refuse_write;
    flash.erase = refuse_erase;
    flash.sector_size = 16u << (data[0] % 4u);       /* 16..128 */
    flash.slot_size = flash.sector_size * (1u + data[1] % 64u);
    flash.base = 0;
    memset(flash_bytes, 0xFF, sizeof flash_bytes);
    memcpy(flash_bytes, data + 2, size - 2 < FLASH_BYTES ? size - 2 : FLASH_BYTES);
    config.dim = DIM;
    config.capacity = CELLS;
    if (hsart_art_init(&art, &config, weights, sizeof weights / 2, cells, CELLS) != HSART_OK) {
        abort();
    }
    if (hsart_journal_load(&flash, &art, &seq) != HSART_OK && (art.count != 0 || art.frames != 0)) {
        abort(); /* a failed load changed the memory */
    }
    return 0;
}
