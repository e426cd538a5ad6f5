/*
 * Prints everything a loaded blob holds, and what the memory then does, as
 * text that must be identical on every target (tests/cross_probe.py runs it
 * natively and on a big-endian target under qemu-user, and compares).
 *   persist_probe BLOB
 * Exit status 0 when the blob loads, re-saves to the same bytes and survives
 * a round trip through the flash journal; 1 otherwise.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hsart/hsart.h"

enum { MAX_BYTES = 1 << 16, MAX_WEIGHTS = 1 << 15, MAX_CELLS = 128, FLASH_BYTES = 1 << 17 };

static uint8_t blob[MAX_BYTES], again[MAX_BYTES];
static uint16_t weights[MAX_WEIGHTS], weights2[MAX_WEIGHTS];
static hsart_cell_t cells[MAX_CELLS], cells2[MAX_CELLS];
static uint8_t flash[FLASH_BYTES];

static int ram_read(void *c, uint32_t at, uint8_t *d, size_t n)
{
    (void)c;
    memcpy(d, flash + at, n);
    return 0;
}

static int ram_write(void *c, uint32_t at, const uint8_t *d, size_t n)
{
    (void)c;
    memcpy(flash + at, d, n);
    return 0;
}

static int ram_erase(void *c, uint32_t at)
{
    (void)c;
    memset(flash + at, 0xFF, 256);
    return 0;
}

static const char *byte_order(void)
{
    const uint16_t one = 1;
    return *(const uint8_t *)&one == 1 ? "little" : "big";
}

int main(int argc, char **argv)
{
    hsart_art_config_t c;
    hsart_art_t art, art2;
    hsart_flash_t f;
    uint32_t count, j, i, h = 2166136261u, s = 1, seq = 0;
    size_t n, m = 0;
    FILE *file;
    int status;

    if (argc != 2 || (file = fopen(argv[1], "rb")) == NULL) {
        fprintf(stderr, "usage: persist_probe BLOB\n");
        return 1;
    }
    n = fread(blob, 1, sizeof blob, file);
    fclose(file);
    fprintf(stderr, "host byte order: %s\n", byte_order());
    status = hsart_persist_peek(blob, n, &c, &count);
    printf("peek %s dim %u capacity %u vigilance %u choice %u rate %u count %u\n", hsart_status_str(status),
           (unsigned)c.dim, (unsigned)c.capacity, c.vigilance, c.choice, c.learning_rate, (unsigned)count);
    if (status != HSART_OK || c.dim > 512 || count > MAX_CELLS || (size_t)c.dim * 2u * count > MAX_WEIGHTS) {
        return 1;
    }
    c.capacity = MAX_CELLS < MAX_WEIGHTS / (2u * c.dim) ? MAX_CELLS : MAX_WEIGHTS / (2u * c.dim);
    if (hsart_art_init(&art, &c, weights, MAX_WEIGHTS, cells, MAX_CELLS) != HSART_OK ||
        (status = hsart_persist_load(&art, blob, n)) != HSART_OK) {
        printf("load %s\n", hsart_status_str(status));
        return 1;
    }
    printf("frames %u\n", (unsigned)art.frames);
    for (j = 0; j < art.count; j++) {
        const uint16_t *w = hsart_art_cell_weights(&art, j);
        for (i = 0; i < 2u * c.dim; i++) {
            h = (h ^ w[i]) * 16777619u; /* FNV-1a over values, not bytes */
        }
        printf("cell %u activations %u first %u last %u sum %u\n", (unsigned)j, (unsigned)cells[j].activations,
               (unsigned)cells[j].first_frame, (unsigned)cells[j].last_frame, (unsigned)cells[j].weight_sum);
    }
    printf("weights fnv1a %08x\n", (unsigned)h);
    for (i = 0; i < 30; i++) {
        uint16_t a[512];
        hsart_art_result_t r;
        for (j = 0; j < c.dim; j++) {
            s = s * 1664525u + 1013904223u;
            a[j] = (uint16_t)(j == 0 || i % 3 ? s >> 16 : weights[j]);
        }
        status = hsart_art_present(&art, a, c.dim, i % 4 != 0, &r);
        printf("present %u %s cell %d new %d match %u q %u frame %u\n", (unsigned)i, hsart_status_str(status),
               (int)r.cell, (int)r.is_new, (unsigned)r.match, r.match_q, (unsigned)r.frame);
    }
    /* The loaded blob re-saves to the same bytes (capacity field aside). */
    if (hsart_art_init(&art2, &c, weights2, MAX_WEIGHTS, cells2, MAX_CELLS) != HSART_OK ||
        hsart_persist_load(&art2, blob, n) != HSART_OK || hsart_persist_save(&art2, again, sizeof again, &m) != HSART_OK ||
        m != n || memcmp(again + 16, blob + 16, n - 20) != 0) {
        printf("re-save differs\n");
        return 1;
    }
    /* And through the flash journal. */
    memset(flash, 0xFF, sizeof flash);
    memset(&f, 0, sizeof f);
    f.read = ram_read;
    f.write = ram_write;
    f.erase = ram_erase;
    f.sector_size = 256;
    f.slot_size = FLASH_BYTES / 2;
    status = hsart_journal_save(&f, &art, &seq);
    if (status == HSART_OK) {
        status = hsart_journal_load(&f, &art2, &seq);
    }
    printf("journal %s seq %u frames %u crc %08x\n", hsart_status_str(status), (unsigned)seq, (unsigned)art2.frames,
           (unsigned)hsart_crc32(0, flash, FLASH_BYTES));
    return status == HSART_OK ? 0 : 1;
}
