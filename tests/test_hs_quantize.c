/* hs_quantize.c and the binning in hs_internal.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/hs.h"
#include "ref_hs.h"

/* Every colour_stride()-th colour (or row of 4096 colours) of the 2^24-colour sweeps: 1 (all of them)
 * unless HSART_TEST_COLOUR_STRIDE says otherwise. tools/test.sh sets 251 under valgrind (it checks
 * memory, not arithmetic) and 7 under qemu-user; the other stages run the whole sweeps. */
static uint32_t colour_stride(void)
{
    const char *text = getenv("HSART_TEST_COLOUR_STRIDE");
    long stride = text != NULL ? strtol(text, NULL, 10) : 1;
    return stride >= 1 && stride <= 65535 ? (uint32_t)stride : 1u;
}

/* All 2^24 colours, for every bin-count pair that stresses the limits. */
static void every_colour_matches_division(void **state)
{
    static const uint32_t pairs[][2] = {{8, 4}, {32, 16}, {1, 1}, {7, 3}, {32, 1}, {1, 16}, {12, 5}};
    const uint32_t stride = colour_stride();
    size_t p;
    (void)state;
    for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
        uint32_t nh = pairs[p][0], ns = pairs[p][1], rgb;
        for (rgb = 0; rgb < (1u << 24); rgb += stride) {
            int r = (int)(rgb >> 16), g = (int)((rgb >> 8) & 0xFF), b = (int)(rgb & 0xFF);
            uint32_t got = hsart_hs_bin((uint8_t)r, (uint8_t)g, (uint8_t)b, nh, ns);
            if (got != ref_hs_bin(r, g, b, (int)nh, (int)ns)) {
                fail_msg("colour %06x with %u x %u bins: %u, expected %u", (unsigned)rgb, (unsigned)nh,
                         (unsigned)ns, (unsigned)got, (unsigned)ref_hs_bin(r, g, b, (int)nh, (int)ns));
            }
        }
    }
}

static void known_colours(void **state)
{
    (void)state;
    assert_int_equal(hsart_hs_bin(0, 0, 0, 8, 4), 0);         /* black */
    assert_int_equal(hsart_hs_bin(200, 200, 200, 8, 4), 0);   /* grey */
    assert_int_equal(hsart_hs_bin(255, 0, 0, 8, 4), 0 * 4 + 3); /* red: h 0, s 3 (clamped from 4) */
    assert_int_equal(hsart_hs_bin(0, 255, 0, 8, 4), 2 * 4 + 3); /* green: 120 deg -> floor(8/3) = 2 */
    assert_int_equal(hsart_hs_bin(0, 0, 255, 8, 4), 5 * 4 + 3); /* blue: 240 deg -> floor(16/3) = 5 */
    assert_int_equal(hsart_hs_bin(255, 0, 1, 8, 4), 7 * 4 + 3); /* just below 360 deg */
    assert_int_equal(hsart_hs_bin(100, 75, 75, 8, 4), 0 * 4 + 1); /* s = floor(4 * 25 / 100) = 1 exactly */
}

/* One image of every format holding the same colours gives the same map. */
static void formats_agree(void **state)
{
    enum { W = 5, H = 3 };
    uint8_t rgb[H][W][3], bgr[H][W * 3 + 7], rgba[H][W][4], bgra[H][W][4], rgb565[H][W * 2];
    uint16_t expected[W * H], got[W * H];
    int x, y;
    (void)state;
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            /* Colours exactly representable in RGB565 (widening is the identity on them). */
            uint32_t r5 = (uint32_t)(x * 7 + y * 3) & 31u, g6 = (uint32_t)(x * 13 + y * 29) & 63u,
                     b5 = (uint32_t)(x * 5 + y * 17) & 31u;
            uint8_t r = (uint8_t)((r5 << 3) | (r5 >> 2)), g = (uint8_t)((g6 << 2) | (g6 >> 4)),
                    b = (uint8_t)((b5 << 3) | (b5 >> 2));
            uint16_t word = (uint16_t)((r5 << 11) | (g6 << 5) | b5);
            rgb[y][x][0] = r, rgb[y][x][1] = g, rgb[y][x][2] = b;
            bgr[y][3 * x] = b, bgr[y][3 * x + 1] = g, bgr[y][3 * x + 2] = r;
            rgba[y][x][0] = r, rgba[y][x][1] = g, rgba[y][x][2] = b, rgba[y][x][3] = 0xEE;
            bgra[y][x][0] = b, bgra[y][x][1] = g, bgra[y][x][2] = r, bgra[y][x][3] = 0x11;
            rgb565[y][2 * x] = (uint8_t)(word & 0xFF), rgb565[y][2 * x + 1] = (uint8_t)(word >> 8);
            expected[y * W + x] = (uint16_t)ref_hs_bin(r, g, b, 8, 4);
        }
    }
    {
        const hsart_image_t images[] = {
            {rgb, W, H, sizeof rgb[0], HSART_PIXEL_RGB888},
            {bgr, W, H, sizeof bgr[0], HSART_PIXEL_BGR888},
            {rgba, W, H, sizeof rgba[0], HSART_PIXEL_RGBA8888},
            {bgra, W, H, sizeof bgra[0], HSART_PIXEL_BGRA8888},
            {rgb565, W, H, sizeof rgb565[0], HSART_PIXEL_RGB565},
        };
        size_t i;
        for (i = 0; i < sizeof images / sizeof images[0]; i++) {
            memset(got, 0xFF, sizeof got);
            assert_int_equal(hsart_hs_quantize(&images[i], 8, 4, got, W * H), HSART_OK);
            assert_memory_equal(got, expected, sizeof got);
        }
    }
}

/*
 * hs_quantize (on x86 hosts the AVX2 loop where the CPU has it, SSE2 in the
 * _sse2 build, portable in the _options build) equals the per-pixel hs_bin
 * on every colour: rows of 4096 colours, 4096 rows, in every 8-bit layout
 * for every bin-count pair (the AVX2 loop is specialised for 8 x 4 and for
 * each pixel size).
 */
static void every_colour_through_quantize(void **state)
{
    static const uint32_t pairs[][2] = {{8, 4}, {32, 16}, {1, 1}, {7, 3}, {32, 1}, {1, 16}, {12, 5}};
    static const struct {
        hsart_pixel_format_t format;
        uint32_t size, r, g, b, pairs;
    } layouts[] = {{HSART_PIXEL_RGB888, 3, 0, 1, 2, 7},
                   {HSART_PIXEL_BGR888, 3, 2, 1, 0, 7},
                   {HSART_PIXEL_RGBA8888, 4, 0, 1, 2, 7},
                   {HSART_PIXEL_BGRA8888, 4, 2, 1, 0, 7}};
    static uint8_t row[4096 * 4];
    static uint16_t bins[4096];
    const uint32_t stride = colour_stride();
    size_t l, p;
    uint32_t y, x;
    (void)state;
    for (l = 0; l < sizeof layouts / sizeof layouts[0]; l++) {
        const hsart_image_t img = {row, 4096, 1, 4096 * layouts[l].size, layouts[l].format};
        for (p = 0; p < layouts[l].pairs; p++) {
            const uint32_t nh = pairs[p][0], ns = pairs[p][1];
            for (y = 0; y < 4096; y += stride) {
                for (x = 0; x < 4096; x++) {
                    uint8_t *px = row + x * layouts[l].size;
                    const uint32_t rgb = y * 4096 + x;
                    px[layouts[l].r] = (uint8_t)(rgb >> 16);
                    px[layouts[l].g] = (uint8_t)(rgb >> 8);
                    px[layouts[l].b] = (uint8_t)rgb;
                    if (layouts[l].size == 4) {
                        px[3] = (uint8_t)(x * 37); /* alpha, ignored */
                    }
                }
                assert_int_equal(hsart_hs_quantize(&img, nh, ns, bins, 4096), HSART_OK);
                for (x = 0; x < 4096; x++) {
                    const uint32_t rgb = y * 4096 + x;
                    const uint32_t want =
                        hsart_hs_bin((uint8_t)(rgb >> 16), (uint8_t)(rgb >> 8), (uint8_t)rgb, nh, ns);
                    if (bins[x] != want) {
                        fail_msg("format %d, colour %06x, %u x %u bins: %u, expected %u", (int)layouts[l].format,
                                 (unsigned)rgb, (unsigned)nh, (unsigned)ns, (unsigned)bins[x], (unsigned)want);
                    }
                }
            }
        }
    }
}

/* ref_hs_bin of the RGB565 word (little-endian) at px, widened as docs/contract.md section 2 says. */
static uint32_t ref_rgb565_bin(const uint8_t *px, uint32_t nh, uint32_t ns)
{
    const uint32_t word = (uint32_t)px[0] | ((uint32_t)px[1] << 8);
    const uint32_t r5 = word >> 11, g6 = (word >> 5) & 63u, b5 = word & 31u;
    return ref_hs_bin((int)((r5 << 3) | (r5 >> 2)), (int)((g6 << 2) | (g6 >> 4)), (int)((b5 << 3) | (b5 >> 2)),
                      (int)nh, (int)ns);
}

/* Every RGB565 word, as rows of 256 words (the vector loops' blocks), for every bin-count pair. */
static void every_rgb565_word(void **state)
{
    static const uint32_t pairs[][2] = {{8, 4}, {32, 16}, {1, 1}, {7, 3}, {32, 1}, {1, 16}, {12, 5}};
    static uint8_t words[65536 * 2];
    static uint16_t bins[65536];
    const hsart_image_t img = {words, 256, 256, 256 * 2, HSART_PIXEL_RGB565};
    uint32_t w, p;
    (void)state;
    for (w = 0; w < 65536u; w++) {
        words[2u * w] = (uint8_t)w;
        words[2u * w + 1u] = (uint8_t)(w >> 8);
    }
    for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
        assert_int_equal(hsart_hs_quantize(&img, pairs[p][0], pairs[p][1], bins, 65536), HSART_OK);
        for (w = 0; w < 65536u; w++) {
            if (bins[w] != ref_rgb565_bin(words + 2u * w, pairs[p][0], pairs[p][1])) {
                fail_msg("RGB565 word %04x, %u x %u bins: %u, expected %u", (unsigned)w, (unsigned)pairs[p][0],
                         (unsigned)pairs[p][1], (unsigned)bins[w],
                         (unsigned)ref_rgb565_bin(words + 2u * w, pairs[p][0], pairs[p][1]));
            }
        }
    }
}

/*
 * Every row length from 1 to 70 (runs shorter than one vector block, whole
 * blocks, and every tail after one to four blocks), in every format, for
 * the default bins and a pair that takes the unspecialised loop, with the
 * row ending exactly at the end of a static array (sanitizers see any read
 * past it).
 */
static void every_run_length(void **state)
{
    static const hsart_pixel_format_t formats[] = {HSART_PIXEL_RGB888, HSART_PIXEL_BGR888, HSART_PIXEL_RGBA8888,
                                                   HSART_PIXEL_BGRA8888, HSART_PIXEL_RGB565};
    static const uint32_t pairs[][2] = {{8, 4}, {7, 3}};
    static uint8_t tail[70 * 4];
    uint16_t bins[70 + 1];
    uint32_t seed = 7, width, x, p;
    size_t f;
    (void)state;
    for (f = 0; f < sizeof formats / sizeof formats[0]; f++) {
        const uint32_t size = (uint32_t)hsart_pixel_size(formats[f]);
        for (width = 1; width <= 70; width++) {
            uint8_t *data = tail + sizeof tail - width * size;
            const hsart_image_t img = {data, width, 1, width * size, formats[f]};
            for (x = 0; x < width * size; x++) {
                seed = seed * 1664525u + 1013904223u;
                data[x] = (uint8_t)(seed >> 24);
            }
            for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
                const uint32_t nh = pairs[p][0], ns = pairs[p][1];
                bins[width] = 0xBEEF; /* nothing is written past the row */
                assert_int_equal(hsart_hs_quantize(&img, nh, ns, bins, width), HSART_OK);
                for (x = 0; x < width; x++) {
                    const uint32_t want = formats[f] == HSART_PIXEL_RGB565
                                              ? ref_rgb565_bin(data + x * size, nh, ns)
                                              : ref_pixel_bin(data + x * size, formats[f], nh, ns);
                    assert_int_equal(bins[x], want);
                }
                assert_int_equal(bins[width], 0xBEEF);
            }
        }
    }
}

static void bad_arguments(void **state)
{
    uint8_t px[2][6] = {{0}};
    uint16_t out[4] = {7, 7, 7, 7};
    hsart_image_t img = {px, 2, 2, 6, HSART_PIXEL_RGB888};
    (void)state;
    assert_int_equal(hsart_hs_quantize(NULL, 8, 4, out, 4), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_hs_quantize(&img, 8, 4, NULL, 4), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_hs_quantize(&img, 0, 4, out, 4), HSART_ERR_HUE_BINS);
    assert_int_equal(hsart_hs_quantize(&img, 33, 4, out, 4), HSART_ERR_HUE_BINS);
    assert_int_equal(hsart_hs_quantize(&img, 8, 0, out, 4), HSART_ERR_SAT_BINS);
    assert_int_equal(hsart_hs_quantize(&img, 8, 17, out, 4), HSART_ERR_SAT_BINS);
    assert_int_equal(hsart_hs_quantize(&img, 8, 4, out, 3), HSART_ERR_BUFFER_TOO_SMALL);
    img.stride = 5;
    assert_int_equal(hsart_hs_quantize(&img, 8, 4, out, 4), HSART_ERR_STRIDE);
    assert_int_equal(out[0], 7); /* nothing written on error */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(known_colours),
        cmocka_unit_test(formats_agree),
        cmocka_unit_test(bad_arguments),
        cmocka_unit_test(every_colour_matches_division),
        cmocka_unit_test(every_colour_through_quantize),
        cmocka_unit_test(every_rgb565_word),
        cmocka_unit_test(every_run_length),
    };
    return cmocka_run_group_tests_name("hs_quantize", tests, NULL, NULL);
}
