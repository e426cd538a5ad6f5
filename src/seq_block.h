/*
 * The sequence matcher's portable scoring of a block of candidates, shared by seq.c (frames away score 0)
 * and seq_away.c (a working memory's matcher: the terms of frames away imputed, docs/contract.md 7.3).
 * One definition, two instantiations: impute is a constant at each, so each keeps only its own loop.
 */
#ifndef HSART_SEQ_BLOCK_H
#define HSART_SEQ_BLOCK_H

#include <stdint.h>
#include <string.h>

#include "hsart/seq.h"
#include "seq_internal.h"

/*
 * Q(t, m) of the n <= SEQ_BLOCK candidates m0 .. m0 + n - 1 (m0 = lowest + back, the oldest frame in the history
 * plus back; m0's history slot slot_m; frame t's row at slot) into out: for each of the slopes from_slope ..
 * to_slope - 1 (from_slope < to_slope) the sum along the trajectory (seq.h), then the best over them. With
 * impute (a working memory's matcher, wm.h), a slope's sum S with a > 0 terms of frames away out of its e terms becomes
 * floor(S * (e + a) / e): each away term counts as S / e, the mean term with the away ones at 0. Term by
 * term over the block:
 * at term i the candidates' reference frames m0 + j - off_v(i) are consecutive, so the inner loop walks
 * the history ring and one row of z, with the block's sums in a small array a Cortex-M0+ keeps in reach.
 * The row of frame t - i is stepped back, the ring's slot found by conditional adds, never divided for:
 * the loop runs history x length x slopes times per frame, and a Cortex-M0 has no divider.
 */
#ifndef SEQ_BLOCK /* candidates a block: an includer may take fewer (seq_away.c), for a smaller frame */
#define SEQ_BLOCK 32u
#endif

static inline void seq_block_scores(const hsart_seq_t *seq, uint32_t t, uint32_t back, uint32_t n, uint32_t slot,
                                    uint32_t slot_m, uint32_t from_slope, uint32_t to_slope, int32_t *out,
                                    const int impute)
{
    const uint32_t k = seq->config.length, frames = seq->history_frames;
    const uint32_t queries = t - seq->start; /* the query at most this far */
    const int wide = seq->history_width != 2u; /* the ring's entries (seq_internal.h) */
    /* Entries one at a time, each cell tested against the row's count: 32-bit ones, and without impute a
     * working memory's where rows' tails are not 0 (its entries may be the away mark, the capacity, past a
     * row's end; hsart_seq_best_slope). Otherwise hsart_seq_add_terms16's runs. */
    const int one_by_one = wide || (!impute && HSART_SEQ_ZERO_TAILS && seq->score_candidates != NULL);
    const uint32_t *history32 = seq->history;
    const uint16_t *history16 = (const uint16_t *)(const void *)seq->history;
    int32_t q[SEQ_BLOCK];                    /* |q| <= 64 * 32768 = 2^21 */
    uint8_t terms[SEQ_BLOCK], aways[SEQ_BLOCK]; /* with impute: per candidate, terms and terms away (<= 64) */
    uint32_t v, j;
    for (v = from_slope; v < to_slope; v++) {
        const uint32_t slope = seq->config.slopes[v];
        uint32_t row = slot, i, step = 128; /* step = slope * i + 128: off(i) = step >> 8 */
        memset(q, 0, sizeof q);
        if (impute) {
            memset(terms, 0, sizeof terms);
            memset(aways, 0, sizeof aways);
        }
        for (i = 0; i < k && i <= queries; i++, step += slope) {
            const uint32_t off = step >> 8;
            /* the row of frame t - i: its z and its scored cells, together for hsart_seq_add_terms16 */
            const hsart_seq_diag_row_t line = {seq->rows + (size_t)row * seq->capacity, seq->scored[row]};
            const int16_t *z = line.z;
            const uint32_t scored = line.scored;
            /* Candidates before `first` reach past the history at this term (and at the later ones). */
            uint32_t h, first = off > back ? off - back : 0;
            if (first >= n) {
                break;
            }
            /* The slot of frame m0 + first - off: slot_m + first - off, within [0, frames). */
            h = slot_m + first;
            while (h >= frames) {
                h -= frames;
            }
            h = h >= off ? h - off : h + frames - off; /* off <= back + first < frames */
            if (one_by_one) {
                for (j = first; j < n; j++) {
                    const uint32_t cell = wide ? history32[h] : history16[h]; /* the cell of frame m0 + j - off */
                    if (impute) {
                        terms[j]++;
                        aways[j] = (uint8_t)(aways[j] + (cell == hsart_seq_away_mark(seq)));
                    }
                    if (cell < scored) {
                        q[j] += z[cell];
                    }
                    h = h + 1u == frames ? 0 : h + 1u;
                }
            } else if (!impute) {
                for (j = first; j < n; h = 0) { /* up to the ring's end, then from its start */
                    const uint32_t run = frames - h < n - j ? frames - h : n - j; /* >= 1 */
#if HSART_SEQ_ZERO_TAILS
                    hsart_seq_add_terms16(q + j, q + j + run, history16 + h, z); /* seq_internal.h */
#else
                    hsart_seq_add_terms16(q + j, q + j + run, history16 + h, &line);
#endif
                    j += run;
                }
            } else { /* a working memory's: count the terms and those away too */
                const uint16_t *at = history16 + h, *end = history16 + frames;
                int32_t *sum = q + first;
                while (sum < q + n) {
                    const uint32_t cell = *at++;
                    terms[sum - q]++;
                    aways[sum - q] = (uint8_t)(aways[sum - q] + (cell == hsart_seq_away_mark(seq)));
                    if (cell < scored) {
                        *sum += z[cell];
                    }
                    sum++;
                    if (at == end) {
                        at = history16;
                    }
                }
            }
            row = row == 0 ? k - 1u : row - 1u;
        }
        for (j = 0; impute && j < n; j++) {
            const int32_t e = terms[j], a = aways[j];
            if (a > 0) { /* |q| * (e + a) <= 2^21 * 128 = 2^28 */
                q[j] = hsart_seq_floor_div(q[j] * (e + a), e);
            }
        }
        for (j = 0; j < n; j++) {
            if (v == from_slope || q[j] > out[j]) {
                out[j] = q[j];
            }
        }
    }
}

/* Q(t, m) over the slopes from_slope .. to_slope - 1 of the n candidates from m0 (history slot slot_m; lowest,
 * the oldest frame in the history, <= m0) into out, a block at a time. */
static inline void seq_scores_from(const hsart_seq_t *seq, uint32_t t, uint32_t m0, uint32_t n, uint32_t lowest,
                                   uint32_t slot, uint32_t slot_m, uint32_t from_slope, uint32_t to_slope,
                                   int32_t *out, const int impute)
{
    uint32_t back = m0 - lowest, h = slot_m;
    while (n > 0) {
        const uint32_t block = n < SEQ_BLOCK ? n : SEQ_BLOCK;
        seq_block_scores(seq, t, back, block, slot, h, from_slope, to_slope, out, impute);
        back += block;
        out += block;
        n -= block;
        h += block;
        while (h >= seq->history_frames) {
            h -= seq->history_frames;
        }
    }
}

/* Q(t, m) of the n candidates from lowest (history slot slot_m) into out, over every slope (slope_count >= 1,
 * config_is_valid). */
static inline void seq_all_scores(const hsart_seq_t *seq, uint32_t t, uint32_t n, uint32_t lowest, uint32_t slot,
                                  uint32_t slot_m, int32_t *out, const int impute)
{
    seq_scores_from(seq, t, lowest, n, lowest, slot, slot_m, 0, seq->config.slope_count, out, impute);
}

#endif /* HSART_SEQ_BLOCK_H */
