/*
 * Benchmark firmware: instructions per frame of each per-frame stage at
 * QQVGA (160 x 120) RGB565, 256 view cells and the default sequence
 * settings (length 12, 5 slopes) with a full history of 4,096 frames.
 *
 * Under QEMU with `-icount shift=0` every instruction advances the virtual
 * clock by 1 ns, and the SysTick of QEMU's mps2 boards counts that clock at
 * 25 MHz: one tick is 40 instructions. The ratio is measured at start-up
 * with a loop of known length (two instructions an iteration), so the
 * counts stay right if a QEMU version clocks SysTick otherwise. Counts are
 * instructions, not cycles: a lower bound (each instruction takes one cycle
 * or more; loads, branches and, on Cortex-M0+, multiplies of more than 1
 * cycle add to it). Each stage is measured call by call and averaged over
 * several frames; the counts go to stderr.
 *
 * Stdout carries everything the stages computed, folded into one FNV-1a
 * digest: tests/cross_probe.py builds the same file for the host and
 * requires the same lines, so the counted code is also shown to compute
 * what the host computes (the sequence matcher's candidate scores included).
 *
 * Frames are synthetic and deterministic (make_frame): a drive past blocks
 * of colour under a sky, the blocks shifting with the frame index.
 *
 * Stages (examples/firmware/bench.py builds this for Cortex-M0+, M3 and M4F,
 * runs it and prints the table of docs/performance.md):
 *   describe      hsart_describe of one QQVGA frame (and of one QVGA frame:
 *                 two sizes give the cost per pixel), with the arithmetic
 *                 binning and with an RGB565 bin table (hsart_hs_table565,
 *                 whose filling is counted once);
 *   present       hsart_art_present_scores without learning over 128 and
 *                 256 cells (two counts give the cost per cell), and
 *                 hsart_art_present_scores8 over 256 cells of 8-bit weights;
 *   seq           hsart_seq_update with 256 cells at 1,024 and 4,085
 *                 candidates (a history of 4,096 frames, exclusion 10:
 *                 filling it and full), which give the cost per candidate;
 *   tracker       hsart_tracker_frame on a full memory of 256 cells (two
 *                 passes over the cells) with a history of 256 frames;
 *   loop          hsart_loop_update, the single-frame candidate.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hsart/hsart.h"

enum {
    WIDTH = 160, HEIGHT = 120,       /* QQVGA */
    BIG_WIDTH = 320, BIG_HEIGHT = 240, /* QVGA, for the cost per pixel */
    DIM = 128, CELLS = 256,
    HISTORY = 4096,                  /* the sequence matcher's */
    TRACKER_HISTORY = 256,           /* the tracker's: a full history within its fill */
    REPEAT = 4                       /* frames averaged per count */
};

/* All state is static, as a firmware reserves it at link time. */
static uint16_t frame[BIG_WIDTH * BIG_HEIGHT];
static uint32_t arena[HSART_TRACKER_ARENA_WORDS(DIM, CELLS, HSART_SEQ_DEFAULT_LENGTH, TRACKER_HISTORY)];
static uint32_t scratch[DIM];
static uint8_t table565[HSART_HS_TABLE565_BYTES]; /* RGB565 bins by lookup, filled at start (flash in a product) */
static uint16_t descriptor[DIM];
static uint8_t descriptor8[DIM];
static uint16_t weights8[HSART_ART_WEIGHTS8_LENGTH(DIM, CELLS)];
static hsart_cell_t cells8[CELLS];
static uint16_t scores[CELLS];
static int16_t rows[HSART_SEQ_ROWS_LENGTH(HSART_SEQ_DEFAULT_LENGTH, CELLS)];
static hsart_seq_cell_t means[CELLS];
static uint32_t history[HSART_SEQ_HISTORY_WORDS(CELLS, HISTORY)];
static int32_t candidate_scores[HISTORY];

static uint32_t digest = 2166136261u;

static void mix(uint32_t v)
{
    int i;
    for (i = 0; i < 4; i++) {
        digest = (digest ^ ((v >> (8 * i)) & 0xFFu)) * 16777619u;
    }
}

/* --- counting ------------------------------------------------------------ */

#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define COUNTED 1
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static uint32_t per_tick = 1; /* instructions per SysTick tick, measured */

/* SysTick counts down from 2^24 - 1 on the processor clock, no interrupt. */
static uint32_t ticks(void)
{
    return SYST_CVR;
}

static uint32_t elapsed(uint32_t start)
{
    return ((start - SYST_CVR) & 0xFFFFFFu) * per_tick;
}

/* n iterations of two instructions (subs, bne): Thumb-1, so it runs on every M profile. */
static void spin(uint32_t n)
{
    __asm__ volatile(".syntax unified\n1: subs %0, %0, #1\n bne 1b" : "+l"(n) : : "cc");
}

static void counting_start(void)
{
    const uint32_t n = 1u << 20;
    uint32_t t0, t;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, processor clock */
    t0 = ticks();
    spin(n);
    t = (t0 - ticks()) & 0xFFFFFFu;
    per_tick = (2u * n + t / 2u) / t; /* 40 on QEMU 7.2's mps2 boards with -icount shift=0 */
    fprintf(stderr, "instructions per SysTick tick: %u\n", (unsigned)per_tick);
}
#else
#define COUNTED 0
static uint32_t ticks(void)
{
    return 0;
}

static uint32_t elapsed(uint32_t start)
{
    (void)start;
    return 0;
}

static void counting_start(void)
{
    fprintf(stderr, "instructions are counted on the Cortex-M targets under QEMU only\n");
}
#endif

/* One stage's count: instructions per call, averaged over `calls`. */
static void report(const char *stage, uint64_t instructions, uint32_t calls)
{
    if (COUNTED) {
        fprintf(stderr, "count %s: %lu instructions\n", stage, (unsigned long)(instructions / calls));
    }
}

/* --- frames -------------------------------------------------------------- */

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 16;
}

static uint16_t rgb565(uint32_t r, uint32_t g, uint32_t b)
{
    return (uint16_t)(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3));
}

/*
 * Frame f of the synthetic drive at w x h: a sky (blue, lighter towards the
 * horizon) above blocks of colour that scroll by 3 pixels a frame, whose
 * heights and colours follow the block's index along the route, on grey
 * ground; a little noise everywhere.
 */
static void make_frame(uint16_t *px, uint32_t w, uint32_t h, uint32_t f)
{
    static const uint8_t palette[8][3] = {{200, 60, 40},  {60, 160, 70},  {220, 200, 60}, {90, 90, 200},
                                          {170, 80, 170}, {230, 140, 40}, {70, 170, 170}, {150, 150, 150}};
    const uint32_t block = w / 5u, horizon = h * 11u / 20u;
    uint32_t seed = 12345u + f, x, y;
    for (y = 0; y < h; y++) {
        for (x = 0; x < w; x++) {
            const uint32_t along = x + 3u * f, index = along / block;
            const uint32_t mix_index = index * 2654435761u >> 24; /* the block's colour and height */
            const uint32_t top = horizon - (horizon * (20u + (mix_index & 63u))) / 100u;
            const uint32_t noise = lcg(&seed) & 15u;
            uint32_t r, g, b;
            if (y >= horizon) {
                r = g = b = 90u + (y - horizon) + noise;
            } else if (y >= top && (along % block) > block / 8u) {
                const uint8_t *c = palette[mix_index & 7u];
                r = c[0] + noise;
                g = c[1] + noise;
                b = c[2] - noise;
            } else {
                r = 80u + y * 60u / horizon + noise;
                g = 120u + y * 60u / horizon + noise;
                b = 230u + noise / 2u;
            }
            px[y * w + x] = rgb565(r > 255u ? 255u : r, g > 255u ? 255u : g, b > 255u ? 255u : b);
        }
    }
}

/* --- stages -------------------------------------------------------------- */

static hsart_image_t image_of(uint32_t w, uint32_t h)
{
    hsart_image_t image;
    image.data = frame;
    image.width = w;
    image.height = h;
    image.stride = w * 2u;
    image.format = HSART_PIXEL_RGB565;
    return image;
}

/* describe of REPEAT frames from `first` at w x h, through `table` when not NULL: instructions per frame. */
static uint64_t count_describe(uint32_t w, uint32_t h, uint32_t first, const uint8_t *table, int *failures)
{
    hsart_describe_config_t dc = hsart_describe_config_default();
    const hsart_image_t image = image_of(w, h);
    uint64_t total = 0;
    uint32_t f, i, t0;
    dc.table565 = table;
    for (f = first; f < first + REPEAT; f++) {
        make_frame(frame, w, h, f);
        t0 = ticks();
        *failures += hsart_describe(&image, &dc, scratch, DIM, descriptor, DIM) != HSART_OK;
        total += elapsed(t0);
        for (i = 0; i < DIM; i++) {
            mix(descriptor[i]);
        }
    }
    return total / REPEAT;
}

/* present without learning (nothing changes) of REPEAT frames' descriptors; narrowed first (not counted)
 * for a memory of 8-bit weights. */
static uint64_t count_present(hsart_art_t *memory, uint32_t first, int *failures)
{
    const hsart_describe_config_t dc = hsart_describe_config_default();
    const hsart_image_t image = image_of(WIDTH, HEIGHT);
    const int narrow = memory->config.weight_bits == 8u;
    hsart_art_result_t r;
    uint64_t total = 0;
    uint32_t f, i, t0;
    for (f = first; f < first + REPEAT; f++) {
        make_frame(frame, WIDTH, HEIGHT, f);
        *failures += hsart_describe(&image, &dc, scratch, DIM, descriptor, DIM) != HSART_OK;
        *failures += hsart_art_narrow(descriptor, DIM, descriptor8) != HSART_OK;
        t0 = ticks();
        *failures += (narrow ? hsart_art_present_scores8(memory, descriptor8, DIM, false, &r, scores, CELLS)
                             : hsart_art_present_scores(memory, descriptor, DIM, false, &r, scores, CELLS)) != HSART_OK;
        total += elapsed(t0);
        mix((uint32_t)r.cell);
        mix(r.match);
        for (i = 0; i < memory->count; i++) {
            mix(scores[i]);
        }
    }
    return total / REPEAT;
}

/* A memory of 8-bit weights committing a cell for each of the tracker's first CELLS frames (vigilance 1.0). */
static void fill_memory8(hsart_art_t *memory, int *failures)
{
    const hsart_describe_config_t dc = hsart_describe_config_default();
    const hsart_image_t image = image_of(WIDTH, HEIGHT);
    hsart_art_config_t c = hsart_art_config_default();
    hsart_art_result_t r;
    uint32_t f;
    c.capacity = CELLS;
    c.vigilance = 65535u;
    c.weight_bits = 8u;
    *failures += hsart_art_init(memory, &c, weights8, sizeof weights8 / sizeof weights8[0], cells8, CELLS) != HSART_OK;
    for (f = 0; f < CELLS && *failures == 0; f++) {
        make_frame(frame, WIDTH, HEIGHT, f);
        *failures += hsart_describe(&image, &dc, scratch, DIM, descriptor, DIM) != HSART_OK;
        *failures += hsart_art_narrow(descriptor, DIM, descriptor8) != HSART_OK;
        *failures += hsart_art_present8(memory, descriptor8, DIM, true, &r) != HSART_OK;
    }
    mix(memory->count);
}

/*
 * The sequence matcher on its own, fed a route's worth of cells and scores
 * (cheaper to make than frames): a new cell every 4 frames up to 256, each
 * frame filed under the latest cell (later, cells revisited in a shuffled
 * order), with matches drawn around 0.6 and the frame's cell above the
 * others. Counts the update that decides among 1,024 candidates (frame
 * 1,034, 256 cells) and those with 4,085 (a full history).
 */
static void count_seq(uint64_t *filling, uint64_t *full, int *failures)
{
    const hsart_seq_config_t config = hsart_seq_config_default();
    hsart_seq_t seq;
    hsart_art_result_t r;
    hsart_seq_decision_t d;
    uint32_t seed = 99u, t, j, t0, i;
    uint64_t count;
    *filling = *full = 0;
    *failures += hsart_seq_init(&seq, &config, CELLS, HISTORY, rows, sizeof rows / sizeof rows[0], means, CELLS,
                                history, sizeof history / sizeof history[0], candidate_scores, HISTORY) != HSART_OK;
    memset(&r, 0, sizeof r);
    for (t = 0; t < HISTORY + REPEAT; t++) {
        const uint32_t cell = t / 4u < CELLS ? t / 4u : (t / 3u * 97u) % CELLS, cells = t / 4u < CELLS ? cell + 1u : CELLS;
        for (j = 0; j < cells; j++) {
            scores[j] = (uint16_t)(36000u + lcg(&seed) % 12000u + (j == cell ? 12000u : 0u));
        }
        r.cell = (int32_t)cell;
        r.frame = t;
        t0 = ticks();
        *failures += hsart_seq_update(&seq, &r, scores, cells, &d) != HSART_OK;
        count = elapsed(t0);
        if (t == 1034u) {
            *filling = count;
        } else if (t >= HISTORY) {
            *full += count;
            for (i = 0; i < d.candidates; i++) {
                mix((uint32_t)candidate_scores[i]);
            }
        }
        if (t % 64u == 0 || t >= HISTORY) {
            mix(d.best_frame);
            mix((uint32_t)d.best_score);
            mix((uint32_t)d.sequence_score);
            mix(d.candidates);
            mix(d.loop);
        }
    }
    *full /= REPEAT;
}

int main(void)
{
    hsart_tracker_config_t cfg = hsart_tracker_config_default();
    hsart_tracker_t tracker;
    hsart_tracker_decision_t d;
    hsart_loop_t loop;
    static hsart_loop_cell_t loop_cells[CELLS];
    hsart_loop_decision_t ld;
    hsart_art_result_t lr;
    hsart_art_t memory8;
    const hsart_image_t image = image_of(WIDTH, HEIGHT);
    uint64_t describe_small, describe_big, table_small, table_big, table_fill, present_half = 0, present_full,
        present8 = 0, seq_filling, seq_full, tracker_full = 0, loop_cost = 0;
    uint32_t f, t0;
    int failures = 0;

    counting_start();
    describe_small = count_describe(WIDTH, HEIGHT, 1000u, NULL, &failures);
    describe_big = count_describe(BIG_WIDTH, BIG_HEIGHT, 2000u, NULL, &failures);
    t0 = ticks();
    failures += hsart_hs_table565(8, 4, table565, sizeof table565) != HSART_OK;
    table_fill = elapsed(t0);
    table_small = count_describe(WIDTH, HEIGHT, 1000u, table565, &failures); /* the same frames, the same digest */
    table_big = count_describe(BIG_WIDTH, BIG_HEIGHT, 2000u, table565, &failures);

    /* A tracker whose every frame commits a cell (vigilance 1.0): 256 cells after 256 frames. */
    cfg.memory.capacity = CELLS;
    cfg.memory.vigilance = 65535u;
    cfg.history = TRACKER_HISTORY;
    failures += hsart_tracker_init(&tracker, &cfg, arena, sizeof arena / sizeof arena[0]) != HSART_OK;
    for (f = 0; f < CELLS + REPEAT && failures == 0; f++) {
        if (f == CELLS / 2u) {
            present_half = count_present(&tracker.memory, 3000u, &failures); /* 128 cells */
        }
        make_frame(frame, WIDTH, HEIGHT, f);
        t0 = ticks();
        failures += hsart_tracker_frame(&tracker, &image, &d) != HSART_OK;
        if (f >= CELLS) {
            tracker_full += elapsed(t0); /* full: a second pass files the frame under its best cell */
        }
        mix((uint32_t)d.cell);
        mix(d.is_new);
        mix(d.match_q);
        mix(d.sequence.best_frame);
        mix((uint32_t)d.sequence.best_score);
    }
    tracker_full /= REPEAT;
    present_full = count_present(&tracker.memory, 3000u, &failures); /* 256 cells */
    fill_memory8(&memory8, &failures);
    if (failures == 0) {
        present8 = count_present(&memory8, 3000u, &failures); /* 256 cells of 8-bit weights */
    }

    /* The single-frame candidate over a revisit of the first cells. */
    failures += hsart_loop_init(&loop, &cfg.candidate, loop_cells, CELLS) != HSART_OK;
    memset(&lr, 0, sizeof lr);
    for (f = 0; f < 2u * CELLS && failures == 0; f++) {
        lr.frame = f;
        lr.cell = (int32_t)((f / 2u) % CELLS);
        lr.is_new = f < CELLS && f % 2u == 0;
        lr.match_q = (uint16_t)(50000u + f);
        t0 = ticks();
        failures += hsart_loop_update(&loop, &lr, &ld) != HSART_OK;
        loop_cost += elapsed(t0);
        mix(ld.candidate_frame);
        mix(ld.loop);
    }
    loop_cost /= 2u * CELLS;

    count_seq(&seq_filling, &seq_full, &failures);

    report("describe 160x120", describe_small, 1);
    report("describe 320x240", describe_big, 1);
    report("describe 160x120, RGB565 table", table_small, 1);
    report("describe 320x240, RGB565 table", table_big, 1);
    report("RGB565 table, filled once", table_fill, 1);
    report("present 128 cells", present_half, 1);
    report("present 256 cells", present_full, 1);
    report("present 256 cells, 8-bit weights", present8, 1);
    report("seq 1024 candidates", seq_filling, 1);
    report("seq 4085 candidates", seq_full, 1);
    report("loop", loop_cost, 1);
    report("tracker 256 cells full, history 256", tracker_full, 1);
    report("frame describe+present+seq", describe_small + present_full + seq_full, 1);

    printf("cells %u failures %d\n", (unsigned)tracker.memory.count, failures);
    printf("digest %08x\n", (unsigned)digest);
    return failures == 0 ? 0 : 1;
}
