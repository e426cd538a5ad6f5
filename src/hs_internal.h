/*
 * Private to hsart: the per-pixel HS binning, shared by hs_quantize.c and
 * hs_describe.c, inlined so that each pixel-format loop is specialised.
 */
#ifndef HSART_HS_INTERNAL_H
#define HSART_HS_INTERNAL_H

#include <stdint.h>

#include "hsart/hs.h"

/* Shift of the reciprocal table; tools/gen/gen_recip_table.py proves it. */
#define HSART_RECIP_SHIFT 27

/*
 * How the binning divides. By default, by multiplying with a reciprocal from the 1 KiB table
 * (hs_recip_table.c): a Cortex-M0+ has no divider, and a division in software costs it 131 instructions
 * a counted pixel instead of 79. A Cortex-M with a fast divide instruction (ARMv7-M and ARMv8-M Mainline:
 * the M3, M4, M7, M33, 2 to 12 cycles) divides: fewer instructions than the table's load, multiplies and
 * shift (68 a counted pixel instead of 73 on the M3 and M4F) and 1 KiB less flash
 * (examples/firmware/bench.py, tools/footprint.py). ARMv8-M Baseline (the M23), whose divider takes up to
 * 34 cycles, keeps the table. HSART_NO_RECIP_TABLE (options.h) divides everywhere. The quotients are the
 * same either way.
 */
#if defined(HSART_NO_RECIP_TABLE) ||                                                                         \
    (defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M' && defined(__ARM_FEATURE_IDIV) &&              \
     !defined(__ARM_ARCH_8M_BASE__))
#define HS_RECIP_TABLE 0
#else
#define HS_RECIP_TABLE 1
#endif

#if HS_RECIP_TABLE
/* ceil(2^27 / (6 d)), d = 1..255; entry 0 is 0. One table serves both divisions. */
extern const uint32_t hsart_recip_six[256];
#endif

/* floor(a / v) for 1 <= v <= 255 and a <= 16 * v: floor(6 a / (6 v)), and 6 a <= 96 v lies within the
 * table's proven numerators (up to 32 * (6 v - 1)). */
static inline uint32_t hs_div_value(uint32_t a, uint32_t v)
{
#if HS_RECIP_TABLE
    return (6u * a * hsart_recip_six[v]) >> HSART_RECIP_SHIFT;
#else
    return a / v;
#endif
}

/* floor(a / (6 c)) for 1 <= c <= 255 and a <= 32 * (6 c - 1). */
static inline uint32_t hs_div_six_chroma(uint32_t a, uint32_t c)
{
#if HS_RECIP_TABLE
    return (a * hsart_recip_six[c]) >> HSART_RECIP_SHIFT;
#else
    return a / (6u * c);
#endif
}

/*
 * The bin k = h * ns + s of docs/contract.md section 2. Preconditions: r, g, b <= 255,
 * 1 <= nh <= 32, 1 <= ns <= 16 (then every division above is exact).
 * Larger counts are clamped to keep table indices and products in range.
 */
static inline uint32_t hs_bin(uint32_t r, uint32_t g, uint32_t b, uint32_t nh, uint32_t ns)
{
    uint32_t v = r > g ? r : g;
    uint32_t m = r < g ? r : g;
    uint32_t c, s, h, num;

    v = v > b ? v : b;
    m = m < b ? m : b;
    c = v - m;
#if !HS_RECIP_TABLE
    if (c == 0) {
        return 0; /* grey or black: h = 0 and s = 0 */
    }
#endif
    /* The three hue sectors, selected without branches (they are unpredictable). Taken first: then r, g
       and b are dead before the divisions, and fewer values are kept across them. */
    num = v == r ? g + (g < b ? 6u * c : 0u) - b : v == g ? b + 2u * c - r : r + 4u * c - g;
    /* With the table no branch is needed for grey: entry 0 is 0, so c == 0
       (or v == 0) gives s = 0 and h = 0. */
    s = hs_div_value(ns * c, v);
    if (s > ns - 1) {
        s = ns - 1; /* only when m == 0: floor(NS * C / V) == NS */
    }
    /* num < 6C in every branch, so h < nh already: the contract's min() is a no-op. */
    h = hs_div_six_chroma(nh * num, c);
    return h * ns + s;
}

/* Widen one RGB565 word (little-endian at p) to 8-bit channels. */
static inline void hs_load_rgb565(const uint8_t *p, uint32_t *r, uint32_t *g, uint32_t *b)
{
    uint32_t word = (uint32_t)p[0] | ((uint32_t)p[1] << 8);
    uint32_t r5 = word >> 11, g6 = (word >> 5) & 0x3Fu, b5 = word & 0x1Fu;

    *r = (r5 << 3) | (r5 >> 2);
    *g = (g6 << 2) | (g6 >> 4);
    *b = (b5 << 3) | (b5 >> 2);
}

/* The initializer of the descriptor's default configuration (hsart_describe_config_default, and the tracker's
 * default, which holds it). */
#define HS_DESCRIBE_CONFIG_DEFAULTS                                                                              \
    {                                                                                                            \
        .hue_bins = 8, .sat_bins = 4, .grid_cols = 2, .grid_rows = 2, .step = 1, .norm = HSART_NORM_SUM,          \
        .use_roi = false, .horizon = HSART_HORIZON_AUTO                                                          \
    }

/* HSART_OK when the bin counts are in range, else the status of the first that is not (hs.h). */
static inline hsart_status_t hs_bins_status(uint32_t nh, uint32_t ns)
{
    if (nh == 0 || nh > HSART_HS_MAX_HUE_BINS) {
        return HSART_ERR_HUE_BINS;
    }
    return ns == 0 || ns > HSART_HS_MAX_SAT_BINS ? HSART_ERR_SAT_BINS : HSART_OK;
}

/* The 4 bytes after an RGB565 bin table's 65,536 bins (hs.h): its bin counts and "HT". */
static inline void hs_table565_name(uint8_t *table, uint32_t nh, uint32_t ns)
{
    table[65536] = (uint8_t)nh;
    table[65537] = (uint8_t)ns;
    table[65538] = 'H';
    table[65539] = 'T';
}

/* 1 when `table` names bin counts nh, ns (hs_table565_name). */
static inline int hs_table565_is_for(const uint8_t *table, uint32_t nh, uint32_t ns)
{
    return table[65536] == nh && table[65537] == ns && table[65538] == 'H' && table[65539] == 'T';
}

/* The status of a descriptor configuration's bins and grid, in that order (hs_bins_status, then
 * HSART_ERR_GRID): HSART_OK exactly when hsart_describe_length is nonzero (hs_describe.c: the descriptor's
 * check at each frame, and the tracker's plan at init). */
hsart_status_t hs_describe_shape_status(const hsart_describe_config_t *c);

/* HSART_ERR_BIN_TABLE when the configuration has an RGB565 bin table that does not name its bin counts (any
 * table with HSART_NO_TABLE565, options.h), else HSART_OK (hs_describe.c: the descriptor's check at each
 * frame, and the tracker's plan at init). */
hsart_status_t hs_table565_status(const hsart_describe_config_t *c);

/*
 * Byte offsets of R, G and B inside a pixel of an 8-bit format (0 for
 * RGB565, whose channels are bit fields), and the pixel's size in bytes.
 */
typedef struct hs_channel_offsets {
    uint8_t r, g, b, size;
} hs_channel_offsets_t;

/* Offsets and size of a format (hsart_pixel_size); all 0 for an unknown format. Never NULL. */
const hs_channel_offsets_t *hs_channel_offsets(hsart_pixel_format_t format);

#endif /* HSART_HS_INTERNAL_H */
