/*
 * The firmware tools/footprint.py links against each target's libhsart.a, with --gc-sections: it runs the
 * tracker (hsart_tracker_config_default, hsart_tracker_init, hsart_tracker_frame) as examples/minimal does,
 * and calls nothing else of hsart. What the link keeps of libhsart.a is the core a firmware pays in flash.
 */
#include <stdint.h>

#include "hsart/hsart.h"

/* Small: picolibc's default rv32 link has little RAM, and the code linked does not depend on these. */
enum { WIDTH = 80, HEIGHT = 60, DIM = 128, CAPACITY = 8, HISTORY = 32 };

static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CAPACITY, HSART_SEQ_DEFAULT_LENGTH, HISTORY)];
static uint16_t frame[WIDTH * HEIGHT];
static hsart_tracker_t tracker;

int main(void)
{
    hsart_tracker_config_t config = hsart_tracker_config_default();
    hsart_tracker_decision_t decision;
    hsart_image_t image = {frame, WIDTH, HEIGHT, WIDTH * 2u, HSART_PIXEL_RGB565};
    config.memory.capacity = CAPACITY;
    config.history = HISTORY;
    if (hsart_tracker_init(&tracker, &config, arena, sizeof arena / sizeof arena[0]) != HSART_OK) {
        return 1;
    }
    return hsart_tracker_frame(&tracker, &image, &decision) == HSART_OK ? 0 : 1;
}
