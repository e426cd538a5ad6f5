/*
 * A minimal firmware: one hsart tracker over camera frames, one call per
 * frame, all memory static. The "camera" here draws QQVGA RGB565 frames of
 * a route of 40 places driven twice; on the second pass the tracker reports
 * each revisit (a loop closure) with the frame it matches. docs/firmware.md
 * builds and runs it on QEMU's mps2-an385 board (Cortex-M3), with Meson
 * and with Make.
 */
#include <stdint.h>
#include <stdio.h>

#include "hsart/hsart.h"

enum { WIDTH = 160, HEIGHT = 120, PLACES = 40, PASSES = 2 };
enum { DIM = 128, CAPACITY = 48, LENGTH = HSART_SEQ_DEFAULT_LENGTH, HISTORY = 128 }; /* the defaults' dim and length */

/* 16-bit weights, or 8-bit ones (half the weights' RAM) in a build that keeps only those (HSART_WEIGHT_BITS=8,
 * include/hsart/options.h). */
#if defined(HSART_WEIGHT_BITS) && HSART_WEIGHT_BITS == 8
#define WEIGHT_BITS 8u
#define ARENA_WORDS HSART_TRACKER_ARENA8_WORDS(DIM, CAPACITY, LENGTH, HISTORY)
#define RAM_BYTES HSART_TRACKER_RAM8_BYTES(DIM, CAPACITY, LENGTH, HISTORY)
#else
#define WEIGHT_BITS 16u
#define ARENA_WORDS HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, LENGTH, HISTORY)
#define RAM_BYTES HSART_TRACKER_RAM_BYTES(DIM, CAPACITY, LENGTH, HISTORY)
#endif

static uint32_t arena[ARENA_WORDS];
static uint16_t frame[WIDTH * HEIGHT]; /* the camera's buffer (RGB565) */
static hsart_tracker_t tracker;

static uint32_t hash(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    return x ^ (x >> 16);
}

/* Place p seen on pass `pass`: four blocks of colour above the horizon, a grey road below, some noise. */
static void camera(uint32_t p, uint32_t pass)
{
    uint32_t x, y;
    for (y = 0; y < HEIGHT; y++) {
        for (x = 0; x < WIDTH; x++) {
            const uint32_t block = (y < HEIGHT / 4 ? 0u : 2u) + (x < WIDTH / 2 ? 0u : 1u);
            const uint32_t colour = hash(p * 4u + block);
            const uint32_t noise = hash((p * 131u + pass) * 65536u + y * WIDTH + x) & 3u;
            frame[y * WIDTH + x] = y >= HEIGHT / 2 ? (uint16_t)0x8410u /* grey */
                                                   : (uint16_t)((colour & 0xFFFFu) ^ noise);
        }
    }
}

int main(void)
{
    hsart_tracker_config_t config = hsart_tracker_config_default();
    hsart_tracker_decision_t d;
    hsart_image_t image = {frame, WIDTH, HEIGHT, WIDTH * 2u, HSART_PIXEL_RGB565};
    hsart_status_t status;
    uint32_t t, loops = 0;

    config.memory.capacity = CAPACITY;
    config.memory.weight_bits = WEIGHT_BITS;
    config.history = HISTORY;
    status = hsart_tracker_init(&tracker, &config, arena, sizeof arena / sizeof arena[0]);
    if (status != HSART_OK) {
        /* The number, not hsart_status_str's name: its table would add about 1 KiB of flash. */
        printf("hsart_tracker_init: status %d (include/hsart/status.h)\n", (int)status);
        return 2;
    }
    printf("tracker: %u bytes of RAM\n", (unsigned)RAM_BYTES);
    for (t = 0; t < PLACES * PASSES; t++) {
        camera(t % PLACES, t / PLACES);
        status = hsart_tracker_frame(&tracker, &image, &d);
        if (status != HSART_OK) {
            printf("hsart_tracker_frame: status %d (include/hsart/status.h)\n", (int)status);
            return 2;
        }
        if (d.sequence.loop) {
            printf("frame %u: loop with frame %u\n", (unsigned)d.frame, (unsigned)d.sequence.matched_frame);
            loops++;
        }
    }
    printf("%u frames, %u cells, %u loops\n", (unsigned)t, (unsigned)tracker.memory.count, (unsigned)loops);
    return loops > 0 ? 0 : 1;
}
