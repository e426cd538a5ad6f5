/* Sequence matching over view cells (include/hsart/seq.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/seq.h"
#include "compiler.h"
#include "div_internal.h"
#include "seq_block.h"
#include "seq_internal.h"
#include "simd.h"

/* The default slopes: 0.8 to 1.25 reference frames per query frame, 1.0 among them. */
hsart_seq_config_t hsart_seq_config_default(void)
{
    /* A constant copied out: smaller in flash than the stores that would build it. */
    static const hsart_seq_config_t defaults = HSART_SEQ_CONFIG_DEFAULTS;
    return defaults;
}

static bool config_is_valid(const hsart_seq_config_t *c)
{
    uint32_t i;
    if (c->length == 0 || c->length > HSART_SEQ_MAX_LENGTH || c->exclusion_frames > 0x80000000u ||
        c->cell_mean_window > HSART_SEQ_MAX_CELL_MEAN_WINDOW || c->min_candidates < 2 ||
        c->min_candidates > 0x80000000u || c->peak_drop > HSART_SEQ_ONE || c->slope_count == 0 ||
        c->slope_count > HSART_SEQ_MAX_SLOPES) {
        return false;
    }
    for (i = 0; i < c->slope_count; i++) {
        if (c->slopes[i] == 0 || c->slopes[i] > HSART_SEQ_MAX_SLOPE) {
            return false;
        }
    }
    return true;
}

hsart_status_t hsart_seq_init(hsart_seq_t *seq, const hsart_seq_config_t *config, uint32_t capacity,
                              uint32_t history_frames, int16_t *rows, size_t rows_len, hsart_seq_cell_t *cell_means,
                              size_t cell_means_len, uint32_t *history, size_t history_words,
                              int32_t *candidate_scores, size_t candidate_scores_len)
{
    if (seq == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(seq, 0, sizeof *seq);
    /* the cells' buffers may be NULL without cells; tested without branches (one path after it, not two) */
    if (config == NULL || history == NULL || candidate_scores == NULL ||
        ((capacity > 0) & ((rows == NULL) | (cell_means == NULL)))) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!config_is_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (capacity > HSART_ART_MAX_CAPACITY || history_frames == 0) {
        return HSART_ERR_CAPACITY;
    }
    /* length x capacity elements of int16_t within size_t: capacity <= floor(max / length), length >= 1 */
    if (capacity > SIZE_MAX / sizeof(int16_t) / config->length) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    if (rows_len < HSART_SEQ_ROWS_LENGTH(config->length, capacity) || cell_means_len < capacity ||
        history_words < HSART_SEQ_HISTORY_WORDS(capacity, history_frames) || candidate_scores_len < history_frames) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    return hsart_seq_bind(seq, config, capacity, history_frames, rows, cell_means, history, candidate_scores);
}

hsart_status_t hsart_seq_bind(hsart_seq_t *seq, const hsart_seq_config_t *config, uint32_t capacity,
                              uint32_t history_frames, int16_t *rows, hsart_seq_cell_t *cell_means, uint32_t *history,
                              int32_t *candidate_scores)
{
    if (!config_is_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    /* as hsart_seq_init: length x capacity elements of int16_t within size_t */
    if (capacity > SIZE_MAX / sizeof(int16_t) / config->length) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    seq->config = *config;
    seq->rows = rows;
    seq->cell_means = cell_means;
    seq->capacity = capacity;
    seq->history = history;
    seq->history_width = HSART_SEQ_HISTORY_WIDTH(capacity);
    seq->candidate_scores = candidate_scores;
    seq->history_frames = history_frames;
#ifndef HSART_NO_SEQ_DIAG
    hsart_seq_diag_plan(seq);
#endif
    seq->initialized = HSART_SEQ_INITIALIZED;
    return HSART_OK;
}

hsart_status_t hsart_seq_reset(hsart_seq_t *seq)
{
    if (seq == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (seq->initialized != HSART_SEQ_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    seq->seen = 0;
    seq->start = 0;
    seq->next = 0;
    seq->cells_seen = 0;
    return HSART_OK;
}

static int16_t clamp_int16(int32_t x)
{
    return (int16_t)(x > INT16_MAX ? INT16_MAX : x < INT16_MIN ? INT16_MIN : x);
}

/*
 * Row `row` <- the scores centred on their mean, over their mean absolute deviation, Q8; with
 * HSART_SEQ_ZERO_TAILS its cells from n to the capacity, which the frame did not score, 0 (what 6.3 counts
 * for them: the plain matcher's inner loop adds them without a test).
 */
HSART_NOINLINE static void normalize(int16_t *row, const uint16_t *scores, uint32_t n, uint32_t capacity)
{
    uint64_t sum = 0, dev = 0;
    uint32_t j, mean, mad;
    for (j = 0; j < n; j++) {
        sum += scores[j];
    }
    mean = n ? hsart_div_small(sum, n, 17u) : 0; /* <= 65535 */
    for (j = 0; j < n; j++) {
        dev += scores[j] >= mean ? scores[j] - mean : mean - scores[j];
    }
    mad = n ? hsart_div_small(dev, n, 17u) : 0;
    if (mad == 0) {
        mad = 1;
    }
    for (j = 0; j < n; j++) {
        /* |s - mean| * 256 < 2^24: int32. */
        int32_t z = (((int32_t)scores[j] - (int32_t)mean) * HSART_SEQ_ONE) / (int32_t)mad;
        row[j] = clamp_int16(z);
    }
#if HSART_SEQ_ZERO_TAILS
    memset(row + n, 0, (size_t)(capacity - n) * sizeof *row);
#else
    (void)capacity;
#endif
}

/*
 * Centre row[j] on cell j's mean of the earlier frames, then fold the
 * uncentred value into that mean (seq.h, Formats). Cells beyond cells_seen
 * appear here for the first time and start from an empty mean.
 */
HSART_NOINLINE static void centre_on_cells(hsart_seq_t *seq, int16_t *row, uint32_t n)
{
    const uint32_t window = seq->config.cell_mean_window;
    uint32_t j;
    for (; seq->cells_seen < n; seq->cells_seen++) {
        seq->cell_means[seq->cells_seen].mean = 0;
        seq->cell_means[seq->cells_seen].frames = 0;
    }
    for (j = 0; j < n; j++) {
        hsart_seq_cell_t *cell = &seq->cell_means[j];
        const int32_t z = row[j];
        /* 1..window. A mean made of values |z * 256| <= 2^23 stays within them; the
         * clamp only matters for a buffer changed by hand, and keeps the
         * arithmetic below inside int32 whatever it holds. */
        const uint32_t frames = cell->frames < window ? cell->frames + 1u : window;
        const int32_t mean = cell->mean > HSART_SEQ_CELL_MEAN_MAX    ? HSART_SEQ_CELL_MEAN_MAX
                             : cell->mean < -HSART_SEQ_CELL_MEAN_MAX ? -HSART_SEQ_CELL_MEAN_MAX
                                                                     : cell->mean;
        /* floor(mean / 256) by a shift of the mean made non-negative (C99's >>
         * of a negative value is implementation-defined): 2^23 / 256 = 32768. */
        const int32_t centred = z - ((int32_t)((uint32_t)(mean + HSART_SEQ_CELL_MEAN_MAX) >> 8) - 32768);
        cell->frames = frames;
        cell->mean = mean + (z * 256 - mean) / (int32_t)frames;
        row[j] = clamp_int16(centred);
    }
}

#if HSART_SIMD_AVX2
/*
 * On x86 with AVX2: the candidates' scores Q(t, m), the same values, with
 * the terms the slopes have in common computed once.
 *
 * Slope v's trajectory from candidate m reads frame t - i against frame
 * m - off_v(i). Beside the diagonal (slope 1.0, off(i) = i) from the same
 * candidate it is shifted by d_v(i) = off_v(i) - i frames, which stays
 * constant over runs of i: over a run [a, b] of shift d, v's terms are
 * terms a..b of the diagonal from candidate m - d. With P_j(x) the sum of
 * the first j terms of the diagonal from frame x (P_0 = 0),
 *
 *     Q_v(t, m) = sum over the runs [a, b] of v: P_{b+1}(m - d) - P_a(m - d)
 *
 * so the history is read once per candidate, along the diagonal (length
 * reads of a cell and of its z), and each slope adds two sums per run: with
 * the default slopes the shifts are -2..3 and 5 x 12 reads become 12 reads
 * and 19 additions a candidate. Terms the definition makes 0 (a reference
 * frame older than lowest or newer than t, a query frame before the first,
 * a cell the query frame did not score) are 0 in P; P_j is an exact integer
 * (|P_j| <= 64 * 32768 = 2^21), so every Q is the same value, bit for bit.
 *
 * Blocks of SEQ_WIDE_BLOCK candidates: first the cells of the frames the
 * block's diagonals read (INT32_MAX for a frame outside the history, which
 * no row scored), then P_j of every diagonal at the kept j, eight diagonals
 * at a time (one gather of z per term; a gather reads 32 bits at an int16
 * and keeps the half it wants: the low one in the row at slot 0, the high
 * one, from the element before, in the others, so that no read leaves the
 * buffer), then each slope's Q from the sums, eight candidates at a time.
 * Configurations whose runs do not fit the plan below, and length 1, take
 * the portable loop.
 */
enum {
    SEQ_WIDE_BLOCK = 64,   /* candidates per block */
    SEQ_WIDE_SHIFTS = 8,   /* dmax - dmin + 1 at most */
    SEQ_WIDE_SUMS = 12,    /* values of j kept */
    SEQ_WIDE_TERMS = 64,   /* sums read per candidate, all slopes */
    SEQ_WIDE_X = SEQ_WIDE_BLOCK + 8 + SEQ_WIDE_SHIFTS /* diagonals per block, rounded to 8 */
};

typedef struct seq_plan {
    int32_t dmin, dmax;                      /* the runs' shifts */
    uint32_t sums, terms;
    uint8_t sum_j[SEQ_WIDE_SUMS];            /* the values of j whose P_j is kept, increasing */
    uint8_t runs[HSART_SEQ_MAX_SLOPES];      /* runs of each slope */
    uint8_t term_sum[SEQ_WIDE_TERMS];        /* per slope: its runs' P_{b+1}, then their P_a (a > 0) */
    uint8_t term_at[SEQ_WIDE_TERMS];         /* dmax - d: where candidate m's diagonal m - d is */
} seq_plan_t;

/* The plan over `count` terms, or false when the configuration's runs do not fit it. */
static bool seq_plan(const hsart_seq_config_t *c, uint32_t count, seq_plan_t *p)
{
    int8_t shift[SEQ_WIDE_TERMS];
    uint8_t j_of[SEQ_WIDE_TERMS];
    uint32_t v, i, t;
    memset(p, 0, sizeof *p);
    for (v = 0; v < c->slope_count; v++) {
        uint32_t step = 128u, runs = 0, first = p->terms;
        int32_t d = 0;
        for (i = 1; i <= count; i++) {
            int32_t next = 0;
            step += c->slopes[v];
            if (i < count) {
                next = (int32_t)(step >> 8) - (int32_t)i; /* the shift of term i */
                if (next == d) {
                    continue;
                }
            }
            /* the run [a, i - 1] of shift d: + P_i, - P_a; the slope's 2 x runs - 1 terms must fit */
            if (first + 2u * runs + 1u > SEQ_WIDE_TERMS || d < -(SEQ_WIDE_SHIFTS - 1) || d > SEQ_WIDE_SHIFTS - 1) {
                return false;
            }
            p->dmin = d < p->dmin ? d : p->dmin;
            p->dmax = d > p->dmax ? d : p->dmax;
            j_of[first + runs] = (uint8_t)i;
            shift[first + runs++] = (int8_t)d;
            d = next;
        }
        /* then the starts a > 0 of the runs after the first: the end of the run before */
        for (i = 1; i < runs; i++) {
            j_of[first + runs + i - 1u] = j_of[first + i - 1u];
            shift[first + runs + i - 1u] = shift[first + i];
        }
        p->terms = first + 2u * runs - 1u;
        p->runs[v] = (uint8_t)runs;
    }
    if (p->dmax - p->dmin >= SEQ_WIDE_SHIFTS) {
        return false;
    }
    for (t = 0; t < p->terms; t++) { /* the kept j, and each term's index among them */
        uint32_t s = 0, u;
        while (s < p->sums && p->sum_j[s] < j_of[t]) {
            s++;
        }
        if (s == p->sums || p->sum_j[s] != j_of[t]) {
            if (p->sums == SEQ_WIDE_SUMS) {
                return false;
            }
            for (u = p->sums; u > s; u--) { /* shift up one place (no memmove in the core) */
                p->sum_j[u] = p->sum_j[u - 1u];
            }
            p->sum_j[s] = j_of[t];
            p->sums++;
        }
    }
    for (t = 0; t < p->terms; t++) {
        uint32_t s = 0;
        while (p->sum_j[s] != j_of[t]) {
            s++;
        }
        p->term_sum[t] = (uint8_t)s;
        p->term_at[t] = (uint8_t)(p->dmax - shift[t]);
    }
    return true;
}

/*
 * Q of the n candidates [lowest, lowest + n) into q with the plan, over
 * `count` terms (query frames t - i, i < count); reach frames are in the
 * history, from lowest, at slots from `first`.
 */
__attribute__((target("avx2"))) static void seq_scores_avx2(const hsart_seq_t *seq, const seq_plan_t *p,
                                                            uint32_t count, uint32_t slot, uint32_t first,
                                                            uint32_t reach, uint32_t n, int32_t *q)
{
    const uint32_t k = seq->config.length, frames = seq->history_frames;
    const int *base[HSART_SEQ_MAX_LENGTH]; /* per term i: the row's gather base, its half, its cells */
    int shift[HSART_SEQ_MAX_LENGTH], scored[HSART_SEQ_MAX_LENGTH];
    int32_t cells[SEQ_WIDE_X + HSART_SEQ_MAX_LENGTH]; /* of the frames the block's diagonals read */
    int32_t sums[SEQ_WIDE_SUMS * SEQ_WIDE_X];         /* P_{sum_j[s]} of the block's diagonals, s-major */
    uint32_t at[SEQ_WIDE_TERMS];                      /* each term's sums, from a candidate's position */
    int32_t best[SEQ_WIDE_BLOCK];
    uint32_t i, c0, t, row = slot;
    for (i = 0; i < count; i++) {
        const int16_t *z = seq->rows + (size_t)row * seq->capacity;
        shift[i] = row == 0 ? 16 : 0; /* the low half: shifted up first */
        base[i] = (const int *)(const void *)(row == 0 ? z : z - 1);
        scored[i] = (int)seq->scored[row];
        row = row == 0 ? k - 1u : row - 1u;
    }
    for (t = 0; t < p->terms; t++) {
        at[t] = p->term_sum[t] * (uint32_t)SEQ_WIDE_X + p->term_at[t];
    }
    for (c0 = 0; c0 < n; c0 += SEQ_WIDE_BLOCK) {
        const uint32_t nb = n - c0 < SEQ_WIDE_BLOCK ? n - c0 : SEQ_WIDE_BLOCK;
        /* diagonals x = c0 - dmax + xi (from lowest), xi < nx; frames F = x - i */
        const int32_t x0 = (int32_t)c0 - p->dmax, f0 = x0 - (int32_t)(count - 1u);
        const uint32_t nx = (nb + 7u + (uint32_t)(p->dmax - p->dmin)) & ~7u;
        const uint32_t nf = nx + count - 1u;
        uint32_t xi, v, s = 0;
        if (f0 >= 0 && (uint32_t)f0 + nf <= reach && first + (uint32_t)f0 + nf <= frames && seq->history_width == 2u) {
            /* every frame in the history, no wrap: widen the 16-bit cells, eight at a time */
            const uint16_t *h16 = (const uint16_t *)(const void *)seq->history + first + (uint32_t)f0;
            for (xi = 0; xi + 8u <= nf; xi += 8u) {
                _mm256_storeu_si256((__m256i *)(void *)(cells + xi),
                                    _mm256_cvtepu16_epi32(_mm_loadu_si128((const __m128i *)(const void *)(h16 + xi))));
            }
            for (; xi < nf; xi++) {
                cells[xi] = h16[xi];
            }
        } else {
            for (xi = 0; xi < nf; xi++) {
                const int32_t f = f0 + (int32_t)xi;
                uint32_t h;
                if (f < 0 || (uint32_t)f >= reach) {
                    cells[xi] = INT32_MAX;
                    continue;
                }
                h = first + (uint32_t)f; /* first < frames, f < reach <= frames */
                cells[xi] = (int32_t)hsart_seq_history_get(seq, h >= frames ? h - frames : h);
            }
        }
        /* P_j of every diagonal, term i of all of them at a time (independent gathers): the running sum goes
         * into sums[s] for the first kept j >= i + 1, read from the sums before it at the first term after one
         * (the plan's last j is count: every sums[s] is written) */
        for (i = 0; i < count; i++) {
            const __m256i limit = _mm256_set1_epi32(scored[i]);
            const __m128i up = _mm_cvtsi32_si128(shift[i]);
            const int32_t *cell = cells + count - 1u - i;
            int32_t *to = sums + (size_t)s * SEQ_WIDE_X;
            const int32_t *from = i == 0 ? NULL : s > 0 && i == p->sum_j[s - 1u] ? to - SEQ_WIDE_X : to;
            for (xi = 0; xi < nx; xi += 8u) {
                const __m256i c = _mm256_loadu_si256((const __m256i *)(const void *)(cell + xi));
                const __m256i z = _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base[i], c,
                                                              _mm256_cmpgt_epi32(limit, c), 2);
                __m256i y = _mm256_srai_epi32(_mm256_sll_epi32(z, up), 16);
                if (from != NULL) {
                    y = _mm256_add_epi32(y, _mm256_loadu_si256((const __m256i *)(const void *)(from + xi)));
                }
                _mm256_storeu_si256((__m256i *)(void *)(to + xi), y);
            }
            s += i + 1u == p->sum_j[s];
        }
        for (xi = 0; xi < nb; xi += 8u) {
            const int32_t *from = sums + xi;
            __m256i top = _mm256_set1_epi32(INT32_MIN);
            t = 0;
            for (v = 0; v < seq->config.slope_count; v++) {
                __m256i qv = _mm256_loadu_si256((const __m256i *)(const void *)(from + at[t++]));
                uint32_t r;
                for (r = 1; r < p->runs[v]; r++, t++) {
                    qv = _mm256_add_epi32(qv, _mm256_loadu_si256((const __m256i *)(const void *)(from + at[t])));
                }
                for (r = 1; r < p->runs[v]; r++, t++) {
                    qv = _mm256_sub_epi32(qv, _mm256_loadu_si256((const __m256i *)(const void *)(from + at[t])));
                }
                top = _mm256_max_epi32(top, qv);
            }
            _mm256_storeu_si256((__m256i *)(void *)(best + xi), top);
        }
        memcpy(q + c0, best, nb * sizeof best[0]);
    }
}
#endif

/*
 * Out of line, so that its values stay in registers: inlined into hsart_seq_update, GCC at -Os kept five of
 * them on the stack and reloaded them at every entry, 18 instructions an entry on the Cortex-M3
 * (examples/firmware/bench.py counts what it takes now). With HSART_SEQ_ZERO_TAILS no test of the cell: a
 * plain matcher's history holds cells below the capacity, and a row's cells it did not score are 0.
 */
HSART_NOINLINE void hsart_seq_add_terms16(int32_t *sum, const int32_t *stop, const uint16_t *at,
                                          const hsart_seq_terms_row_t *row)
{
#if HSART_SEQ_ZERO_TAILS
    const int16_t *z = row;
    do { /* sum < stop: the loop's test at its end, one branch an entry fewer */
        *sum += z[*at++];
    } while (++sum < stop);
#else
    const int16_t *z = row->z;
    const uint32_t scored = row->scored;
    do {
        const uint32_t cell = *at++;
        if (cell < scored) {
            *sum += z[cell];
        }
    } while (++sum < stop);
#endif
}

/* 1 when the frame in history slot h is filed under a cell that is away (its entry is the capacity, wm.h). */
static int away(const hsart_seq_t *seq, uint32_t h)
{
    return hsart_seq_history_get(seq, h) == hsart_seq_away_mark(seq);
}

/*
 * The matched frame's index in the peak q[lo .. hi] whose bound is limit and whose top is q[top]
 * (contract 6.4): the candidates' mean index weighted by the square of their height above the bound, each
 * height in 256ths of the top's, rounded to the nearest (ties: the earlier). A flat peak gives its middle;
 * a lopsided peak's is nearer its best. Heights <= 256, so a weight <= 2^16, their
 * sum over at most 2 L + 1 <= 129 candidates < 2^24, times offsets of at most 2 L < 2^31.
 */
static uint32_t peak_centre(const int32_t *q, uint32_t lo, uint32_t hi, uint32_t top, int32_t limit)
{
    const uint32_t height = (uint32_t)(q[top] - limit) + 1u; /* < 2^22 */
    uint32_t m, w, sum = 256u * 256u, moment = (top - lo) * 256u * 256u; /* the top's height is 256 */
    for (m = lo; m <= hi; m++) {
        if (m != top) {
            w = (uint32_t)(q[m] - limit + 1) * 256u / height; /* q[m] >= limit: 1 .. height, times 256 < 2^30 */
            w *= w;
            sum += w;
            moment += (m - lo) * w;
        }
    }
    return lo + (moment + (sum - 1u) / 2u) / sum;
}

/*
 * The decision over the n candidate scores Q (seq.h), the first candidate's history slot first: the
 * candidates whose own frame's cell is away are not compared (not in the mean, the deviation or the
 * best); over the others, the best and its scale against them; then the centre of its peak, over every
 * candidate's Q, as scored.
 */
HSART_NOINLINE static void decide(hsart_seq_t *seq, const int32_t *q, uint32_t n, uint32_t first, uint32_t lowest,
                   hsart_seq_decision_t *decision)
{
    const uint32_t k = seq->config.length;
    uint32_t m, h, best_m = n, lo, hi, known = 0;
    int64_t sum = 0;
    uint64_t dev = 0;
    int32_t mean, mad, limit;
    uint32_t score;
    for (m = 0, h = first; m < n; m++, h = h + 1u == seq->history_frames ? 0 : h + 1u) {
        if (away(seq, h)) {
            continue;
        }
        known++;
        sum += q[m];
        if (best_m == n || q[m] > q[best_m]) { /* ties: the earliest */
            best_m = m;
        }
    }
    decision->candidates = known;
    if (known < seq->config.min_candidates || k == 0) {
        return; /* no decision; known >= min_candidates >= 2 and 1 <= length otherwise (config_is_valid; k tested
                 * for the static analyser, which does not see that) */
    }
    /* mean = floor(sum / known), within the range of q */
    mean = sum >= 0 ? (int32_t)hsart_div_small((uint64_t)sum, known, 24u)
                    : -(int32_t)hsart_div_small((uint64_t)-sum + known - 1u, known, 24u);
    for (m = 0, h = first; m < n; m++, h = h + 1u == seq->history_frames ? 0 : h + 1u) {
        if (known == n || !away(seq, h)) { /* no frame away (every plain tracker): no history read */
            dev += (uint32_t)(q[m] >= mean ? q[m] - mean : mean - q[m]); /* < 2^22 */
        }
    }
    mad = (int32_t)hsart_div_small(dev, known, 24u); /* < 2^22: means and deviations of Q are below 2^23 */
    if (mad == 0) {
        mad = 1;
    }
    /* limit = Q_best - floor((Q_best - mean) * peak_drop / 256): (Q_best - mean) < 2^22, times 256 < 2^30. */
    limit = q[best_m] - (int32_t)(((uint32_t)(q[best_m] - mean) * seq->config.peak_drop) >> 8);
    lo = best_m;
    hi = best_m;
    while (lo > 0 && best_m - lo < k && q[lo - 1] >= limit) {
        lo--;
    }
    while (hi + 1 < n && hi - best_m < k && q[hi + 1] >= limit) {
        hi++;
    }
    seq->candidate_mean = mean;
    seq->candidate_mad = mad;
    score = (uint32_t)(q[best_m] - mean) * (uint32_t)HSART_SEQ_ONE / (uint32_t)mad; /* < 2^30 */
    decision->best_frame = lowest + peak_centre(q, lo, hi, best_m, limit);
    decision->best_score = (int32_t)score;
    /* floor(Q_best / length): |Q| <= 2^21 (seq.h, Formats), so Q_best + length * 2^21 is in [0, 2^28) */
    decision->sequence_score = (int32_t)(((uint32_t)q[best_m] + (k << 21)) / k) - (1 << 21);
    decision->loop = decision->best_score >= seq->config.min_score;
    decision->matched_frame = decision->loop ? decision->best_frame : HSART_SEQ_NO_FRAME;
}

int32_t hsart_seq_path_frame(const hsart_seq_t *seq, uint32_t t, uint32_t from, uint32_t to, uint32_t *frame)
{
    const uint32_t lowest = t + 1u - hsart_seq_reach(seq);
    const uint32_t n = hsart_seq_candidate_count(seq, t, lowest);
    const int32_t *q = seq->candidate_scores;
    uint32_t m, best = n;
    if (to < lowest || from >= lowest + n) {
        return INT32_MIN;
    }
    for (m = from > lowest ? from - lowest : 0; m < n && lowest + m <= to; m++) {
        /* a few frames: the history slot of each by its own modulo */
        if (!away(seq, (lowest + m) % seq->history_frames) && (best == n || q[m] > q[best])) { /* ties: earliest */
            best = m;
        }
    }
    if (best == n) {
        return INT32_MIN;
    }
    *frame = lowest + best;
    /* |Q - mean| < 2^22 (decide): times 256 fits int32. */
    return hsart_seq_floor_div((q[best] - seq->candidate_mean) * HSART_SEQ_ONE, seq->candidate_mad);
}

/*
 * The plain matcher's scores term by term (seq_block.h), where the diagonals (seq_diag.c) do not take the
 * configuration or the history, and hsart_seq_best_slope's one candidate a slope at a time: out of line, so
 * that its block's sums are not in hsart_seq_update's frame while the diagonals run (the stack budget is for
 * the deepest path), and one copy for both callers.
 */
HSART_NOINLINE void hsart_seq_plain_scores(const hsart_seq_t *seq, uint32_t m0, uint32_t n, uint32_t from_slope,
                                           uint32_t to_slope, int32_t *out)
{
    const uint32_t t = seq->next - 1u; /* the last update's frame */
    seq_scores_from(seq, t, m0, n, t + 1u - hsart_seq_reach(seq), t % seq->config.length, m0 % seq->history_frames,
                    from_slope, to_slope, out, 0);
}

/*
 * Frame t, filed under cell: its row of z from its scores (normalize, centre_on_cells) and its history
 * entry. Out of line: what it holds is not in hsart_seq_update's frame while the scorers run (the stack
 * budget is for the deepest path).
 */
HSART_NOINLINE static void file_frame(hsart_seq_t *seq, uint32_t t, uint32_t cell, const uint16_t *scores,
                                      uint32_t scored)
{
    const uint32_t slot = t % seq->config.length;
    int16_t *row = seq->rows + (size_t)slot * seq->capacity;
    normalize(row, scores, scored, seq->capacity);
    if (seq->config.cell_mean_window > 0) {
        centre_on_cells(seq, row, scored);
    }
    seq->scored[slot] = scored;
    hsart_seq_history_set(seq, t % seq->history_frames, cell);
    seq->next = t + 1;
    seq->seen += seq->seen < UINT32_MAX;
}

hsart_status_t hsart_seq_update(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                uint32_t scored, hsart_seq_decision_t *decision)
{
    if (seq == NULL || result == NULL || decision == NULL || (scores == NULL && scored > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (seq->initialized != HSART_SEQ_INITIALIZED || !config_is_valid(&seq->config) || seq->history_frames == 0 ||
        seq->candidate_scores == NULL) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    return hsart_seq_advance(seq, result, scores, scored, decision);
}

hsart_status_t hsart_seq_advance(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                 uint32_t scored, hsart_seq_decision_t *decision)
{
    uint32_t t, n, lowest, reach, slot_m;

    if (result->cell < 0) {
        return HSART_ERR_NO_CELL;
    }
    /* cell < scored <= capacity: the cell is in range too */
    if (scored > seq->capacity || (uint32_t)result->cell >= scored) {
        return HSART_ERR_CAPACITY;
    }
    t = result->frame;
    if (seq->seen > 0 && t != seq->next) {
        return HSART_ERR_FRAME_ORDER;
    }
    if (t == UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW; /* next would wrap */
    }
    if (seq->seen == 0) {
        seq->start = t;
    }

    file_frame(seq, t, (uint32_t)result->cell, scores, scored);

    memset(decision, 0, sizeof *decision);
    decision->frame = t;
    decision->best_frame = HSART_SEQ_NO_FRAME;
    decision->matched_frame = HSART_SEQ_NO_FRAME;
    decision->best_score = INT32_MIN;
    decision->sequence_score = INT32_MIN;

    /* Frames still in the history: [lowest, t]. Candidates: [lowest, t - exclusion). */
    reach = hsart_seq_reach(seq);
    lowest = t + 1 - reach;
    n = hsart_seq_candidate_count(seq, t, lowest);
    decision->candidates = n;
    if (n < seq->config.min_candidates) {
        return HSART_OK;
    }
    slot_m = lowest % seq->history_frames;
#if HSART_SIMD_AVX2
    if (seq->config.length > 1u && seq->score_candidates == NULL && hsart_cpu_has_avx2()) {
        const uint32_t queries = t - seq->start, count = seq->config.length <= queries ? seq->config.length : queries + 1u;
        seq_plan_t plan;
        if (seq_plan(&seq->config, count, &plan)) {
            seq_scores_avx2(seq, &plan, count, t % seq->config.length, slot_m, reach, n, seq->candidate_scores);
            decide(seq, seq->candidate_scores, n, slot_m, lowest, decision);
            return HSART_OK;
        }
    }
#endif
    if (seq->score_candidates != NULL) { /* a working memory's (wm.h) */
        seq->score_candidates(seq, t, n, seq->candidate_scores);
#ifndef HSART_NO_SEQ_DIAG
    } else if (seq->diag.usable && seq->history_width == 2u && t - seq->start + 1u >= seq->config.length) {
        hsart_seq_diag_scores(seq, n, reach, t % seq->config.length, slot_m);
#endif
    } else {
        hsart_seq_plain_scores(seq, lowest, n, 0, seq->config.slope_count, seq->candidate_scores);
    }
    decide(seq, seq->candidate_scores, n, slot_m, lowest, decision);
    return HSART_OK;
}
