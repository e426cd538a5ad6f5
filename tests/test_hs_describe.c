/* hs_describe.c: geometry, normalization and every bad configuration. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/hs.h"
#include "ref_hs.h"

enum { W = 8, H = 8 };
static uint8_t pixels[H][W][3];
static const hsart_image_t image = {pixels, W, H, W * 3, HSART_PIXEL_RGB888};

/* Top-left quadrant red, top-right green, bottom half blue; (1,1) grey. */
static int setup(void **state)
{
    int x, y;
    (void)state;
    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            uint8_t *p = pixels[y][x];
            p[0] = p[1] = p[2] = 0;
            if (y >= H / 2) {
                p[2] = 255;
            } else if (x < W / 2) {
                p[0] = 255;
            } else {
                p[1] = 255;
            }
        }
    }
    memset(pixels[1][1], 90, 3);
    return 0;
}

static void default_config_histograms(void **state)
{
    hsart_describe_config_t cfg = hsart_describe_config_default();
    uint32_t scratch[32];
    uint16_t out[128];
    (void)state;
    assert_int_equal(hsart_describe_length(&cfg), 128);
    assert_int_equal(hsart_describe_scratch_length(&cfg), 32);
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, out, 128), HSART_OK);
    /* Default ROI is rows 0..3; patches are 4 x 2 pixels. Patch 0 (top-left, rows 0-1): 7 red + 1 grey. */
    assert_int_equal(out[0 * 32 + 3], (7 * 65535 + 4) / 8); /* red: h 0, s 3 */
    assert_int_equal(out[0 * 32 + 0], (1 * 65535 + 4) / 8); /* grey: bin 0 */
    assert_int_equal(out[1 * 32 + 2 * 4 + 3], 65535);     /* patch 1: all green */
    assert_int_equal(out[2 * 32 + 3], 65535);             /* patch 2 (rows 2-3, left): red */
    assert_int_equal(out[3 * 32 + 2 * 4 + 3], 65535);
}

static void max_norm_and_step(void **state)
{
    hsart_describe_config_t cfg = hsart_describe_config_default();
    uint32_t scratch[32];
    uint16_t out[32];
    (void)state;
    cfg.grid_cols = 1;
    cfg.grid_rows = 1;
    cfg.use_roi = true;
    cfg.roi_x = 1, cfg.roi_y = 1, cfg.roi_width = 7, cfg.roi_height = 7;
    cfg.step = 2;
    /* Counted pixels: x, y in {1, 3, 5, 7}: 16 pixels; grey (1,1); red (3,1),(1,3),(3,3): 3;
       green (5,1),(7,1),(5,3),(7,3): 4; blue rows 5 and 7: 8. */
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, out, 32), HSART_OK);
    assert_int_equal(out[0], (65535 + 8) / 16);
    assert_int_equal(out[3], (3 * 65535 + 8) / 16);
    assert_int_equal(out[11], (4 * 65535 + 8) / 16);
    assert_int_equal(out[23], (8 * 65535 + 8) / 16);
    cfg.norm = HSART_NORM_MAX;
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, out, 32), HSART_OK);
    assert_int_equal(out[23], 65535);
    assert_int_equal(out[11], (4 * 65535 + 4) / 8);
    assert_int_equal(out[3], (3 * 65535 + 4) / 8);
    assert_int_equal(out[0], (65535 + 4) / 8);
}

static void horizon(void **state)
{
    hsart_describe_config_t cfg = hsart_describe_config_default();
    uint32_t scratch[32];
    uint16_t out[128];
    (void)state;
    cfg.horizon = 8; /* whole image: bottom patches are blue */
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, out, 128), HSART_OK);
    assert_int_equal(out[2 * 32 + 5 * 4 + 3], 65535);
}

static hsart_status_t status_of(const hsart_describe_config_t *cfg)
{
    uint32_t scratch[HSART_HS_MAX_BINS];
    static uint16_t out[HSART_DESCRIBE_LENGTH(HSART_HS_MAX_GRID, HSART_HS_MAX_GRID, 32, 16)];
    hsart_status_t validated = hsart_describe_validate(&image, cfg);
    hsart_status_t described = hsart_describe(&image, cfg, scratch, HSART_HS_MAX_BINS, out, sizeof out / 2);
    assert_int_equal(validated, described);
    return described;
}

static void bad_configurations(void **state)
{
    const hsart_describe_config_t good = hsart_describe_config_default();
    hsart_describe_config_t c;
    (void)state;
#define WITH(change) (c = good, change, status_of(&c))
    assert_int_equal(WITH((void)0), HSART_OK);
    assert_int_equal(WITH(c.hue_bins = 0), HSART_ERR_HUE_BINS);
    assert_int_equal(WITH(c.hue_bins = 33), HSART_ERR_HUE_BINS);
    assert_int_equal(WITH(c.sat_bins = 0), HSART_ERR_SAT_BINS);
    assert_int_equal(WITH(c.sat_bins = 17), HSART_ERR_SAT_BINS);
    assert_int_equal(WITH(c.grid_cols = 0), HSART_ERR_GRID);
    assert_int_equal(WITH(c.grid_rows = 17), HSART_ERR_GRID);
    assert_int_equal(WITH(c.step = 0), HSART_ERR_STEP);
    assert_int_equal(WITH(c.norm = (hsart_norm_t)2), HSART_ERR_NORM);
    assert_int_equal(WITH(c.horizon = 0), HSART_ERR_HORIZON);
    assert_int_equal(WITH(c.horizon = 9), HSART_ERR_HORIZON);
    assert_int_equal(WITH((c.use_roi = true, c.roi_width = 0, c.roi_height = 2)), HSART_ERR_ROI);
    assert_int_equal(WITH((c.use_roi = true, c.roi_width = 9, c.roi_height = 2)), HSART_ERR_ROI);
    assert_int_equal(WITH((c.use_roi = true, c.roi_x = 8, c.roi_width = 1, c.roi_height = 1)), HSART_ERR_ROI);
    assert_int_equal(WITH((c.use_roi = true, c.roi_x = 4, c.roi_width = 5, c.roi_height = 1)), HSART_ERR_ROI);
    assert_int_equal(WITH((c.use_roi = true, c.roi_y = UINT32_MAX, c.roi_width = 1, c.roi_height = 2)),
                     HSART_ERR_ROI);
    /* 5 columns over the 8-pixel width: cells 1 or 2 wide, some hold no multiple of step 3. */
    assert_int_equal(WITH((c.grid_cols = 5, c.step = 3)), HSART_ERR_EMPTY_PATCH);
    assert_int_equal(WITH(c.grid_cols = 9), HSART_ERR_EMPTY_PATCH); /* a 0-pixel column */
    assert_int_equal(WITH(c.grid_rows = 5), HSART_ERR_EMPTY_PATCH); /* 5 rows over 4 ROI rows */
    assert_int_equal(WITH(c.step = 5), HSART_ERR_EMPTY_PATCH);
    assert_int_equal(WITH(c.step = UINT32_MAX), HSART_ERR_EMPTY_PATCH);
    assert_int_equal(WITH((c.grid_cols = 8, c.grid_rows = 4)), HSART_OK); /* one pixel per patch */
#undef WITH
}

static void bad_buffers(void **state)
{
    hsart_describe_config_t cfg = hsart_describe_config_default();
    hsart_image_t img = image;
    uint32_t scratch[32];
    uint16_t out[128];
    (void)state;
    memset(out, 0xAB, sizeof out);
    assert_int_equal(hsart_describe(NULL, &cfg, scratch, 32, out, 128), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_describe(&image, NULL, scratch, 32, out, 128), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_describe(&image, &cfg, NULL, 32, out, 128), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, NULL, 128), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 31, out, 128), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(hsart_describe(&image, &cfg, scratch, 32, out, 127), HSART_ERR_BUFFER_TOO_SMALL);
    img.stride = W * 3 - 1;
    assert_int_equal(hsart_describe(&img, &cfg, scratch, 32, out, 128), HSART_ERR_STRIDE);
    assert_int_equal(out[0], 0xABAB); /* nothing written */
    cfg.hue_bins = 0;
    assert_int_equal(hsart_describe_length(&cfg), 0);
    assert_int_equal(hsart_describe_scratch_length(&cfg), 0);
    assert_int_equal(hsart_describe_length(NULL), 0);
}

/*
 * docs/contract.md section 3 in its own words, over the per-pixel reference bin: the
 * descriptor of a random image, for configurations that take each counting
 * path (on x86 hosts at step 1: AVX2 blocks counted in pairs up to 32 bins,
 * one by one above, where the CPU has AVX2; SSE2 runs with interleaved
 * histograms up to 64 bins in the _sse2 build; the plain loop otherwise)
 * and odd patch widths (run tails).
 */
/* ref_pixel_bin, and RGB565 widened as docs/contract.md section 2 says. */
static uint32_t reference_bin(const uint8_t *px, hsart_pixel_format_t format, uint32_t nh, uint32_t ns)
{
    if (format == HSART_PIXEL_RGB565) {
        const uint32_t word = (uint32_t)px[0] | ((uint32_t)px[1] << 8);
        const uint32_t r5 = word >> 11, g6 = (word >> 5) & 63u, b5 = word & 31u;
        return ref_hs_bin((int)((r5 << 3) | (r5 >> 2)), (int)((g6 << 2) | (g6 >> 4)), (int)((b5 << 3) | (b5 >> 2)),
                          (int)nh, (int)ns);
    }
    return ref_pixel_bin(px, format, nh, ns);
}

static void reference_descriptor(const hsart_image_t *img, const hsart_describe_config_t *c, uint16_t *out)
{
    static uint32_t hist[512];
    const uint32_t bins = c->hue_bins * c->sat_bins;
    const uint32_t x0 = c->use_roi ? c->roi_x : 0, y0 = c->use_roi ? c->roi_y : 0;
    const uint32_t w = c->use_roi ? c->roi_width : img->width;
    const uint32_t h = c->use_roi ? c->roi_height : img->height / 2;
    const uint32_t size = (uint32_t)hsart_pixel_size(img->format);
    uint32_t i, j, x, y, k;
    for (j = 0; j < c->grid_rows; j++) {
        for (i = 0; i < c->grid_cols; i++) {
            uint32_t n = 0, most = 0;
            memset(hist, 0, sizeof hist);
            for (y = y0 + j * h / c->grid_rows; y < y0 + (j + 1) * h / c->grid_rows; y++) {
                for (x = x0 + i * w / c->grid_cols; x < x0 + (i + 1) * w / c->grid_cols; x++) {
                    const uint8_t *px = (const uint8_t *)img->data + y * img->stride + x * size;
                    if ((x - x0) % c->step == 0 && (y - y0) % c->step == 0) {
                        hist[reference_bin(px, (hsart_pixel_format_t)img->format, c->hue_bins, c->sat_bins)]++;
                        n++;
                    }
                }
            }
            for (k = 0; k < bins; k++) {
                most = hist[k] > most ? hist[k] : most;
            }
            n = c->norm == HSART_NORM_MAX ? most : n;
            for (k = 0; k < bins; k++) {
                out[(j * c->grid_cols + i) * bins + k] = (uint16_t)((hist[k] * 65535ull + n / 2) / n);
            }
        }
    }
}

static void random_images_match_reference(void **state)
{
    enum { RW = 203, RH = 77 };
    static uint8_t data[RH * RW * 4];
    static uint16_t got[16 * 512], want[16 * 512];
    static uint32_t scratch[512];
    static const hsart_pixel_format_t formats[] = {HSART_PIXEL_RGB888, HSART_PIXEL_BGR888, HSART_PIXEL_RGBA8888,
                                                   HSART_PIXEL_BGRA8888, HSART_PIXEL_RGB565};
    uint32_t seed = 99, f, v, i;
    (void)state;
    for (i = 0; i < sizeof data; i++) {
        seed = seed * 1664525u + 1013904223u;
        /* Runs of equal bytes too, as in sky: the same bin many times in a row. */
        data[i] = (uint8_t)((seed >> 28) < 4 ? 200 : seed >> 24);
    }
    for (f = 0; f < sizeof formats / sizeof formats[0]; f++) {
        const uint32_t size = (uint32_t)hsart_pixel_size(formats[f]);
        const hsart_image_t img = {data, RW, RH, RW * size, formats[f]};
        for (v = 0; v < 7; v++) {
            hsart_describe_config_t c = hsart_describe_config_default();
            switch (v) {
            case 1: c.hue_bins = 32, c.sat_bins = 16; break; /* over 64 bins: the plain loop */
            case 2: c.hue_bins = 7, c.sat_bins = 3, c.grid_cols = 3, c.grid_rows = 5; break;
            case 3: c.step = 2, c.norm = HSART_NORM_MAX; break;
            case 4: c.use_roi = true, c.roi_x = 13, c.roi_y = 5, c.roi_width = 171, c.roi_height = 70, c.grid_cols = 4;
                break;
            case 5: c.hue_bins = 16, c.sat_bins = 4, c.grid_cols = 16, c.grid_rows = 1; break; /* 12-13 px runs */
            case 6: c.hue_bins = 8, c.sat_bins = 4, c.grid_cols = 9, c.grid_rows = 3; break; /* 22-23 px runs */
            default: break;
            }
            assert_int_equal(hsart_describe(&img, &c, scratch, 512, got, 16 * 512), HSART_OK);
            reference_descriptor(&img, &c, want);
            assert_memory_equal(got, want, hsart_describe_length(&c) * sizeof got[0]);
        }
    }
}

/*
 * Every patch width from 1 to 70 (shorter than one vector block, whole
 * blocks, every tail after one to four blocks), in every format, for bin
 * counts that take each counting path, with the last row ending exactly
 * at the end of a static array (sanitizers see any read past it).
 */
static void every_patch_width(void **state)
{
    enum { ROWS = 3 };
    static const hsart_pixel_format_t formats[] = {HSART_PIXEL_RGB888, HSART_PIXEL_BGR888, HSART_PIXEL_RGBA8888,
                                                   HSART_PIXEL_BGRA8888, HSART_PIXEL_RGB565};
    static const uint32_t pairs[][2] = {{8, 4}, {7, 3}, {16, 4}, {32, 16}};
    static uint8_t tail[ROWS * 70 * 4];
    static uint32_t scratch[512];
    static uint16_t got[512], want[512];
    uint32_t seed = 5, width, x, p;
    size_t f;
    (void)state;
    for (f = 0; f < sizeof formats / sizeof formats[0]; f++) {
        const uint32_t size = (uint32_t)hsart_pixel_size(formats[f]);
        for (width = 1; width <= 70; width++) {
            uint8_t *data = tail + sizeof tail - ROWS * width * size;
            const hsart_image_t img = {data, width, ROWS, width * size, formats[f]};
            for (x = 0; x < ROWS * width * size; x++) {
                seed = seed * 1664525u + 1013904223u;
                /* Black pixels too: bin 0 is where the vector tails park what they count twice. */
                data[x] = (uint8_t)((seed >> 29) == 0 ? 0 : seed >> 24);
            }
            for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
                hsart_describe_config_t c = hsart_describe_config_default();
                c.hue_bins = pairs[p][0], c.sat_bins = pairs[p][1];
                c.grid_cols = 1, c.grid_rows = 1;
                c.horizon = ROWS;
                assert_int_equal(hsart_describe(&img, &c, scratch, 512, got, 512), HSART_OK);
                c.use_roi = true, c.roi_x = 0, c.roi_y = 0, c.roi_width = width, c.roi_height = ROWS;
                reference_descriptor(&img, &c, want);
                assert_memory_equal(got, want, hsart_describe_length(&c) * sizeof got[0]);
            }
        }
    }
}

/* Every RGB565 word's entry is the reference bin of its widened colour, for each pair of bin counts; the
 * 4 bytes after them name the counts. */
static void table565_bins_every_word(void **state)
{
    static uint8_t table[HSART_HS_TABLE565_BYTES];
    static const uint32_t pairs[][2] = {{8, 4}, {1, 1}, {7, 3}, {16, 4}, {32, 8}, {16, 16}, {5, 16}};
    uint32_t p, w;
    (void)state;
    for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++) {
        memset(table, 0xEE, sizeof table);
        assert_int_equal(hsart_hs_table565(pairs[p][0], pairs[p][1], table, sizeof table), HSART_OK);
        for (w = 0; w < 65536u; w++) {
            const uint8_t word[2] = {(uint8_t)w, (uint8_t)(w >> 8)};
            assert_int_equal(table[w], reference_bin(word, HSART_PIXEL_RGB565, pairs[p][0], pairs[p][1]));
        }
        assert_int_equal(table[65536], pairs[p][0]);
        assert_int_equal(table[65537], pairs[p][1]);
        assert_memory_equal(table + 65538, "HT", 2);
    }
}

/* hsart_describe with a table equals it without, on random RGB565 images and every kind of configuration. */
static void table565_describes_alike(void **state)
{
    enum { RW = 203, RH = 77 };
    static uint8_t data[RH * RW * 2], table[HSART_HS_TABLE565_BYTES];
    static uint16_t got[16 * 256], want[16 * 256];
    static uint32_t scratch[256];
    const hsart_image_t img = {data, RW, RH, RW * 2, HSART_PIXEL_RGB565};
    uint32_t seed = 7, v, i;
    (void)state;
    for (i = 0; i < sizeof data; i++) {
        seed = seed * 1664525u + 1013904223u;
        data[i] = (uint8_t)((seed >> 28) < 4 ? 200 : seed >> 24);
    }
    for (v = 0; v < 5; v++) {
        hsart_describe_config_t c = hsart_describe_config_default();
        switch (v) {
        case 1: c.hue_bins = 16, c.sat_bins = 16; break; /* 256 bins, the most a table holds */
        case 2: c.hue_bins = 7, c.sat_bins = 3, c.grid_cols = 3, c.grid_rows = 5; break;
        case 3: c.step = 2, c.norm = HSART_NORM_MAX; break;
        case 4: c.use_roi = true, c.roi_x = 13, c.roi_y = 5, c.roi_width = 171, c.roi_height = 70; break;
        default: break;
        }
        assert_int_equal(hsart_describe(&img, &c, scratch, 256, want, 16 * 256), HSART_OK);
        assert_int_equal(hsart_hs_table565(c.hue_bins, c.sat_bins, table, sizeof table), HSART_OK);
        c.table565 = table;
        memset(got, 0xAB, sizeof got);
#ifdef HSART_NO_TABLE565 /* options.h: every pixel binned, any table refused before a pixel is read */
        assert_int_equal(hsart_describe(&img, &c, scratch, 256, got, 16 * 256), HSART_ERR_BIN_TABLE);
        assert_int_equal(hsart_describe_validate(&img, &c), HSART_ERR_BIN_TABLE);
        assert_int_equal(got[0], 0xABAB); /* nothing written */
#else
        assert_int_equal(hsart_describe(&img, &c, scratch, 256, got, 16 * 256), HSART_OK);
        assert_memory_equal(got, want, hsart_describe_length(&c) * sizeof got[0]);
#endif
    }
}

/* A table for other bin counts, or not from hsart_hs_table565, is refused; so is a table hsart cannot make. */
static void table565_bad_input(void **state)
{
    static uint8_t table[HSART_HS_TABLE565_BYTES];
    static uint16_t out[128];
    static uint32_t scratch[32];
    hsart_describe_config_t c = hsart_describe_config_default();
    uint32_t i;
    (void)state;
    assert_int_equal(hsart_hs_table565(8, 4, NULL, sizeof table), HSART_ERR_NULL_POINTER);
    assert_int_equal(hsart_hs_table565(0, 4, table, sizeof table), HSART_ERR_HUE_BINS);
    assert_int_equal(hsart_hs_table565(8, HSART_HS_MAX_SAT_BINS + 1u, table, sizeof table), HSART_ERR_SAT_BINS);
    assert_int_equal(hsart_hs_table565(32, 16, table, sizeof table), HSART_ERR_BIN_TABLE); /* 512 bins */
    memset(table, 0x5A, sizeof table);
    assert_int_equal(hsart_hs_table565(8, 4, table, sizeof table - 1u), HSART_ERR_BUFFER_TOO_SMALL);
    assert_int_equal(table[0], 0x5A); /* nothing written */
    assert_int_equal(hsart_hs_table565(8, 4, table, sizeof table), HSART_OK);
    {
        static uint8_t px[4 * 4 * 2];
        const hsart_image_t img = {px, 4, 4, 8, HSART_PIXEL_RGB565};
        c.table565 = table;
#ifdef HSART_NO_TABLE565 /* options.h: even a table for these bins is refused */
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_ERR_BIN_TABLE);
        assert_int_equal(hsart_describe_validate(&img, &c), HSART_ERR_BIN_TABLE);
        c.table565 = NULL;
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_OK);
        (void)i;
#else
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_OK);
        c.sat_bins = 3; /* a table for 8 x 4 under 8 x 3 */
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_ERR_BIN_TABLE);
        assert_int_equal(hsart_describe_validate(&img, &c), HSART_ERR_BIN_TABLE);
        c.sat_bins = 4;
        table[65539] = 0; /* not a table of hsart_hs_table565 */
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_ERR_BIN_TABLE);
        table[65539] = 'T';
        /* Its footer intact, one entry beyond the 32 bins (flash gone bad): refused while counting, no
         * histogram written past the scratch (sanitizers check), out all zero. */
        px[2 * 2] = 0x34, px[2 * 2 + 1] = 0x12; /* word 0x1234 at (2, 0): the second patch */
        table[0x1234] = 200;
        c.step = 2; /* the plain loops, on every host */
        c.use_roi = true, c.roi_x = 0, c.roi_y = 0, c.roi_width = 4, c.roi_height = 4;
        memset(out, 0xAB, sizeof out);
        assert_int_equal(hsart_describe(&img, &c, scratch, 32, out, 128), HSART_ERR_BIN_TABLE);
        for (i = 0; i < 128; i++) {
            assert_int_equal(out[i], 0);
        }
#endif
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(default_config_histograms, setup),
        cmocka_unit_test_setup(max_norm_and_step, setup),
        cmocka_unit_test_setup(horizon, setup),
        cmocka_unit_test_setup(bad_configurations, setup),
        cmocka_unit_test_setup(bad_buffers, setup),
        cmocka_unit_test(random_images_match_reference),
        cmocka_unit_test(every_patch_width),
        cmocka_unit_test(table565_bins_every_word),
        cmocka_unit_test(table565_describes_alike),
        cmocka_unit_test(table565_bad_input),
    };
    return cmocka_run_group_tests_name("hs_describe", tests, NULL, NULL);
}
