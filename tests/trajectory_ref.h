/* Direct computations of the matcher's and the tracker's rules, shared by their tests. */
#ifndef HSART_TESTS_TRAJECTORY_REF_H
#define HSART_TESTS_TRAJECTORY_REF_H

#include <stdint.h>

#include "hsart/art.h"
#include "hsart/seq.h"

/* floor(a / b) for b > 0, toward minus infinity. */
static inline int64_t ref_floor_div(int64_t a, int64_t b)
{
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

/* off_v(i) of docs/contract.md 6.3. */
static inline uint32_t ref_offset(uint32_t slope, uint32_t i)
{
    return (slope * i + 128u) / 256u;
}

/*
 * tracker.h's trajectory_match, computed directly for a tracker whose frames start at 0 (cells: every
 * frame's cell, by frame; seq: its sequence matcher after frame t, for the rows): the slope whose Q_v(t, best)
 * is the largest (the first of equals), then the mean over i < length of the match of the cells of frames
 * t - i and best - off_v(i), while the query frame is seen and the reference frame is in the history, but
 * for the pairs with a cell not below the memory's count (a working memory's mark of a cell away) and, with
 * learned (whether each frame learned; NULL: every frame did), the pairs with a frame filed after the last
 * frame up to t that learned into its cell, or into a cell no frame learned into (a loaded memory's).
 */
static inline int ref_filed_by_learning(const int32_t *cells, const int *learned, uint32_t t, uint32_t u)
{
    uint32_t v;
    if (learned == NULL) {
        return 1;
    }
    for (v = t + 1; v-- > 0;) {
        if (cells[v] == cells[u] && learned[v]) {
            return u <= v;
        }
    }
    return 0; /* no learning frame: a loaded cell, which the frame did not resonate with */
}

/* The slope (Q8) whose Q_v(t, best) is the largest, the first of equals (docs/contract.md 6.3). */
static inline uint32_t direct_best_slope(const hsart_seq_t *seq, const int32_t *cells, uint32_t t, uint32_t best)
{
    const uint32_t length = seq->config.length, history = seq->history_frames;
    const uint32_t lowest = t + 1u > history ? t + 1u - history : 0u;
    uint32_t v, i, slope = 0;
    int64_t best_q = INT64_MIN;
    for (v = 0; v < seq->config.slope_count; v++) {
        int64_t q = 0;
        for (i = 0; i < length && i <= t && ref_offset(seq->config.slopes[v], i) + lowest <= best; i++) {
            const uint32_t row = (t - i) % length, cell = (uint32_t)cells[best - ref_offset(seq->config.slopes[v], i)];
            q += cell < seq->scored[row] ? seq->rows[(size_t)row * seq->capacity + cell] : 0;
        }
        if (q > best_q) {
            best_q = q;
            slope = seq->config.slopes[v];
        }
    }
    return slope;
}

static inline uint32_t direct_trajectory_match(const hsart_art_t *art, const hsart_seq_t *seq, const int32_t *cells,
                                               const int *learned, uint32_t t, uint32_t best)
{
    const uint32_t length = seq->config.length, history = seq->history_frames;
    const uint32_t lowest = t + 1u > history ? t + 1u - history : 0u;
    const uint32_t slope = direct_best_slope(seq, cells, t, best);
    uint32_t i, sum = 0, pairs = 0;
    for (i = 0; i < length && i <= t && ref_offset(slope, i) + lowest <= best; i++) {
        const uint32_t a = (uint32_t)cells[t - i], b = (uint32_t)cells[best - ref_offset(slope, i)];
        uint32_t k, both = 0;
        if (a >= art->count || b >= art->count || !ref_filed_by_learning(cells, learned, t, t - i) ||
            !ref_filed_by_learning(cells, learned, t, best - ref_offset(slope, i))) {
            continue;
        }
        if (art->config.weight_bits == 8) {
            const uint8_t *wa = hsart_art_cell_weights8(art, a), *wb = hsart_art_cell_weights8(art, b);
            for (k = 0; k < 2u * art->config.dim; k++) {
                both += 257u * (wa[k] < wb[k] ? wa[k] : wb[k]);
            }
        } else {
            const uint16_t *wa = hsart_art_cell_weights(art, a), *wb = hsart_art_cell_weights(art, b);
            for (k = 0; k < 2u * art->config.dim; k++) {
                both += wa[k] < wb[k] ? wa[k] : wb[k];
            }
        }
        sum += both / art->config.dim;
        pairs++;
    }
    return pairs ? sum / pairs : 0;
}

/*
 * tracker.h's recognised, computed directly from every frame's cell (cells[u], frames from 0 to t) and
 * whether it learned (learned[u]; NULL: every frame did): of the last `length` frames u = t - i (i <= t),
 * those whose cell is below count, whose first frame is at least exclusion frames before u, and that are
 * not after the cell's last learning frame up to t. A cell's first frame is the first frame of the run
 * before its latest run, or of its only run, over its learning frames (runs split where the cell is away
 * more than run_gap frames, as the single-frame candidate's runs do); a cell with no learning frame has none.
 */
static inline uint32_t direct_recognised(const int32_t *cells, const int *learned, uint32_t t, uint32_t length,
                                         uint32_t count, uint32_t run_gap, uint32_t exclusion)
{
    uint32_t i, recognised = 0;
    for (i = 0; i < length && i <= t; i++) {
        const int32_t cell = cells[t - i];
        uint32_t u, last = 0, latest = 0, before = UINT32_MAX;
        int seen = 0;
        if (cell < 0 || (uint32_t)cell >= count) {
            continue;
        }
        for (u = 0; u <= t; u++) {
            if (cells[u] != cell || (learned != NULL && !learned[u])) {
                continue;
            }
            if (!seen || u - last > run_gap) { /* a run starts */
                before = seen ? latest : UINT32_MAX;
                latest = u;
            }
            seen = 1;
            last = u;
        }
        recognised += seen && t - i <= last && t - i - (before != UINT32_MAX ? before : latest) >= exclusion;
    }
    return recognised;
}

#endif /* HSART_TESTS_TRAJECTORY_REF_H */
