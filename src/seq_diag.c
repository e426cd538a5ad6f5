/*
 * The plain matcher's candidate scores Q(t, m) on targets without AVX2, read along diagonals: the same
 * values as the term-by-term blocks of seq_block.h, with 69 to 72 % fewer instructions a candidate on
 * Cortex-M at the default configuration, whose loops src/seq_codelet.h writes out, and 35 to 39 % fewer
 * for the others (examples/firmware/bench.py).
 *
 * Slope v's trajectory from candidate m reads frame t - i against frame m - off_v(i). Beside the diagonal
 * (slope 1.0) from the same candidate it is shifted by d_v(i) = off_v(i) - i frames, which is constant over
 * runs [a, b] of i. With P_j(x) the sum of the first j terms of the diagonal from frame x
 * (P_j(x) = sum_{i<j} z_{t-i}[cell(x - i)], a term 0 where frame x - i is outside the history or its cell
 * was not scored by row t - i),
 *
 *     Q_v(t, m) = sum over the runs [a, b] of slope v: P_{b+1}(m - d) - P_a(m - d)      (P_0 = 0)
 *
 * so each diagonal's terms are read once and each slope adds or subtracts a few prefix sums: with the
 * default slopes (shifts -2 .. 3) 12 reads and 19 additions a candidate instead of 60 reads. The sums are
 * exact integers (|P_j| <= 16 x 32768), so every Q is the same value, bit for bit.
 *
 * Candidate m needs diagonals m - dmax .. m - dmin. The diagonals are taken in order, each one's prefix
 * sums at the lengths some slope reads (the plan's kept lengths) written into a ring of the last
 * W = dmax - dmin + 1 diagonals, twice (at its row and W rows on), so that candidate m = x + dmin, complete
 * once diagonal x is in, reads every sum it needs at a fixed offset from x's row: the plan's `at`. The plan
 * is made once, at init; when it is the default configuration's, the loops that read it are replaced by
 * seq_codelet.h's, the same plan written out as constants.
 */
#include <stdint.h>
#include <string.h>

#include "compiler.h"
#include "seq_internal.h"

#ifndef HSART_NO_SEQ_DIAG /* options.h: the term-by-term scorer only */

/* Adds to sum term i of a diagonal whose frame t - i's entry in the history is `cell`; row: the rows of z
 * (hsart_seq_diag_t.row_of; seq_codelet.h). A macro, not a function: GCC at -Os called a function for
 * each term. */
#if HSART_SEQ_ZERO_TAILS /* every history entry is a cell below the capacity; unscored cells read 0 */
#define SEQ_CODELET_ADD(sum, row, i, cell) ((sum) += (row)[i].z[cell])
#else
#define SEQ_CODELET_ADD(sum, row, i, cell)                                                                    \
    do {                                                                                                      \
        const uint32_t term_cell = (cell);                                                                    \
        if (term_cell < (row)[i].scored) {                                                                    \
            (sum) += (row)[i].z[term_cell];                                                                   \
        }                                                                                                     \
    } while (0)
#endif
#include "seq_codelet.h"

/* The shift of slope v's term i: off_v(i) - i (seq.h). */
static int32_t shift_of(uint32_t slope, uint32_t i)
{
    return (int32_t)hsart_seq_off(slope, i) - (int32_t)i;
}

/* The end b + 1 of the run [a, b] of terms of equal shift, a < k, of slope `slope`, and that shift into
 * *shift. Out of line: the planner walks the runs twice. */
HSART_NOINLINE static uint32_t run_end(uint32_t slope, uint32_t a, uint32_t k, int32_t *shift)
{
    const int32_t d = shift_of(slope, a);
    uint32_t end = a + 1u;
    *shift = d;
    while (end < k && shift_of(slope, end) == d) {
        end++;
    }
    return end;
}

/* 1 when plan p of configuration c is the one src/seq_codelet.h is written for: the plan is a function of
 * the length and the slopes alone (tools/gen/gen_seq_codelet.py makes it by the same rules), and the ring
 * the codelet writes is laid out as the plan's, which diagonal_scores steps through. */
static uint8_t is_codelet(const hsart_seq_diag_t *p, const hsart_seq_config_t *c)
{
    uint32_t v;
    if (c->length != SEQ_CODELET_LENGTH || c->slope_count != SEQ_CODELET_SLOPES || p->width != SEQ_CODELET_WIDTH ||
        p->dmax != SEQ_CODELET_DMAX || p->kept != SEQ_CODELET_KEPT) {
        return 0;
    }
    for (v = 0; v < SEQ_CODELET_SLOPES; v++) {
        if (c->slopes[v] != seq_codelet_slopes[v]) {
            return 0;
        }
    }
    return 1;
}

/* Where each slope's prefix sums are, from the newest diagonal's row, into p->at: for its runs [a, b] the
 * P_{b + 1} it adds, then the P_a with a > 0 it subtracts; index_of: a kept length's index among them.
 * False when the plan's terms are full. */
static int plan_sums(hsart_seq_diag_t *p, const hsart_seq_config_t *c, const uint8_t *index_of, int32_t dmin)
{
    const uint32_t k = c->length;
    uint32_t v, a, end, subtract, count = 0;
    for (v = 0; v < c->slope_count; v++) {
        for (subtract = 0; subtract < 2u; subtract++) {
            uint8_t *const terms = subtract ? &p->subs[v] : &p->adds[v];
            for (a = 0; a < k; a = end) {
                int32_t d;
                uint32_t read;
                end = run_end(c->slopes[v], a, k, &d);
                read = subtract ? a : end; /* the prefix length read; P_0 = 0 is not */
                if (read > 0) {
                    if (count == HSART_SEQ_DIAG_TERMS) {
                        return 0;
                    }
                    p->at[count++] = (uint8_t)((p->width - (uint32_t)(d - dmin)) * p->kept + index_of[read]);
                    (*terms)++;
                }
            }
        }
    }
    return 1;
}

/* seq->diag is all zero on entry: hsart_seq_bind, its one caller, takes a zeroed seq (hsart_seq_init clears it;
 * hsart_tracker_bind's tracker is zeroed). */
void hsart_seq_diag_plan(hsart_seq_t *seq)
{
    hsart_seq_diag_t *p = &seq->diag;
    const hsart_seq_config_t *c = &seq->config;
    const uint32_t k = c->length, slopes = c->slope_count;
    uint8_t index_of[HSART_SEQ_DIAG_LENGTH + 1u]; /* kept length j: its index among them */
    uint32_t kept = 0, v, a, end, j;
    int32_t dmin = 0, dmax = 0;
    if (k > HSART_SEQ_DIAG_LENGTH) {
        return;
    }
    /* the shifts' range, and the kept lengths: the ends b + 1 of every slope's runs [a, b] (their starts
       a > 0 are the ends of the runs before) */
    for (v = 0; v < slopes; v++) {
        for (a = 0; a < k; a = end) {
            int32_t d;
            end = run_end(c->slopes[v], a, k, &d);
            dmin = d < dmin ? d : dmin;
            dmax = d > dmax ? d : dmax;
            kept |= 1u << end; /* k <= 16: bits 1..16 */
        }
    }
    p->length = (uint8_t)k;
    for (j = 1; j <= k; j++) {
        p->kept_at[j - 1u] = (uint8_t)(kept >> j & 1u);
        if (kept >> j & 1u) {
            index_of[j] = p->kept++;
        }
    }
    p->width = (uint8_t)(dmax - dmin + 1);
    p->dmax = (uint8_t)dmax;
    if (2u * p->width * p->kept > HSART_SEQ_DIAG_SUMS || !plan_sums(p, c, index_of, dmin)) {
        memset(p, 0, sizeof *p); /* the configuration does not fit the plan's bounds: no plan */
        return;
    }
    p->usable = 1;
    p->codelet = is_codelet(p, c);
}

/*
 * Diagonal x's prefix sums at the kept lengths into sums and sums + twice (its row and the row W on), when
 * its frames x - k + 1 .. x are all in the history, in the ring's slots before `top` without a wrap (top:
 * the slot after frame x's). Out of line, so that GCC at -Os keeps its pointers in registers, and one
 * loop with a flag a term: as a loop for each kept length, GCC recomputed where its pointers end after
 * each, 20 instructions a length (the loop runs length times a candidate; examples/firmware/bench.py).
 */
HSART_NOINLINE static void diagonal_fast(const hsart_seq_diag_t *p, int32_t *sums, uint32_t twice,
                                         const uint16_t *top)
{
    const hsart_seq_diag_row_t *row = p->row_of, *const end = p->row_of + p->length;
    const uint8_t *kept = p->kept_at;
    int32_t sum = 0;
    do {
        const uint32_t cell = *--top;
#if HSART_SEQ_ZERO_TAILS /* every history entry is a cell below the capacity; unscored cells read 0 */
        sum += row->z[cell];
#else
        if (cell < row->scored) {
            sum += row->z[cell];
        }
#endif
        if (*kept++) {
            sums[twice] = sum;
            *sums++ = sum;
        }
    } while (++row < end);
}

/* The same for a diagonal some of whose frames are outside the history or across the ring's wrap: each
 * term checked (frame x - i is at slot slot_m + x - i of the ring, modulo its length). Out of line, as is
 * candidate_q, so that diagonal_scores keeps its own values in registers (on Cortex-M0+, 12 instructions
 * a candidate fewer, and 14 bytes). */
HSART_NOINLINE static void diagonal_checked(const hsart_seq_t *seq, const hsart_seq_diag_t *p, int32_t *sums,
                                            uint32_t twice, int32_t x, uint32_t reach, uint32_t slot_m)
{
    const uint16_t *history = (const uint16_t *)(const void *)seq->history;
    const uint32_t frames = seq->history_frames;
    uint32_t i;
    int32_t sum = 0;
    for (i = 0; i < p->length; i++) {
        const int32_t f = x - (int32_t)i;
        if (f >= 0 && (uint32_t)f < reach) {
            const uint32_t slot = slot_m + (uint32_t)f; /* slot_m < frames, f < reach <= frames */
            const uint32_t cell = history[slot >= frames ? slot - frames : slot];
            if (cell < p->row_of[i].scored) {
                sum += p->row_of[i].z[cell];
            }
        }
        if (p->kept_at[i]) {
            sums[twice] = sum;
            *sums++ = sum;
        }
    }
}

/* Q of the candidate whose newest diagonal's sums are at `sums`: the best slope's sum of its runs. */
HSART_NOINLINE static int32_t candidate_q(const hsart_seq_diag_t *p, const int32_t *sums, uint32_t slopes)
{
    const uint8_t *at = p->at;
    int32_t best = INT32_MIN;
    uint32_t v, n;
    for (v = 0; v < slopes; v++) {
        int32_t q = 0;
        for (n = p->adds[v]; n > 0; n--) {
            q += sums[*at++];
        }
        for (n = p->subs[v]; n > 0; n--) {
            q -= sums[*at++];
        }
        best = q > best ? q : best;
    }
    return best;
}

/*
 * seq_codelet.h's diagonal (out of line as diagonal_fast is) and its Q. On ARMv6-M (Thumb-1, whose loads
 * and stores reach 124 bytes past their base and none before it) both are out of line with their pointers
 * as arguments of their own: the rows, the second copy, the diagonal's first frame, the Q's first sum. Given
 * p, sums and top, GCC folded them into constant offsets from those, beyond a load's reach, an address
 * computed for each (407 instructions a candidate on Cortex-M0+ instead of 330; examples/firmware/bench.py).
 * Elsewhere the offsets cost nothing and the arguments would.
 */
#if defined(__ARM_ARCH_6M__)
HSART_NOINLINE static void codelet_sums(const hsart_seq_diag_row_t *row, int32_t *sums, int32_t *copy,
                                        const uint16_t *first)
{
    seq_codelet_diagonal(row, sums, copy, first);
}
#define diagonal_codelet(p, sums, twice, top) \
    codelet_sums((p)->row_of, (sums), (sums) + (twice), (top) - SEQ_CODELET_LENGTH)

HSART_NOINLINE static int32_t codelet_q(const int32_t *from_base)
{
    return seq_codelet_q(from_base);
}
#else
HSART_NOINLINE static void diagonal_codelet(const hsart_seq_diag_t *p, int32_t *sums, uint32_t twice,
                                            const uint16_t *top)
{
    (void)twice; /* the codelet's: SEQ_CODELET_WIDTH x SEQ_CODELET_KEPT */
    seq_codelet_diagonal(p->row_of, sums, sums + (size_t)SEQ_CODELET_WIDTH * SEQ_CODELET_KEPT,
                         top - SEQ_CODELET_LENGTH);
}
#define codelet_q seq_codelet_q
#endif

/*
 * The candidates' scores, diagonal by diagonal; codelet (hsart_seq_diag_t.codelet) takes seq_codelet.h's
 * written-out loops for the default configuration, the plan's loops otherwise. One loop for both (at -Os
 * GCC made one of it even when called with each as a constant).
 */
static inline void diagonal_scores(hsart_seq_t *seq, uint32_t n, uint32_t reach, uint32_t slot_m,
                                   const int codelet)
{
    hsart_seq_diag_t *p = &seq->diag;
    int32_t *const out = seq->candidate_scores;
    const uint32_t k = seq->config.length, slopes = seq->config.slope_count, kept = p->kept;
    const uint32_t frames = seq->history_frames, twice = p->width * kept;
    const uint16_t *history = (const uint16_t *)(const void *)seq->history;
    int32_t *sums = p->sums;                                 /* x's row of the ring */
    int32_t x = -(int32_t)p->dmax;                           /* the newest diagonal */
    int32_t m = x + (int32_t)p->dmax - (int32_t)p->width + 1; /* x + dmin: its candidate */
    uint32_t h = slot_m;                                     /* the ring's slot of frame x, once x >= 0 */
    for (;;) {
        if (x >= (int32_t)k - 1 && (uint32_t)x < reach && h + 1u >= k) {
            if (codelet) {
                diagonal_codelet(p, sums, twice, history + h + 1u);
            } else {
                diagonal_fast(p, sums, twice, history + h + 1u);
            }
        } else {
            diagonal_checked(seq, p, sums, twice, x, reach, slot_m);
        }
        if (m >= 0) { /* m < n */
            out[m] = codelet ? codelet_q(sums + SEQ_CODELET_Q_BASE) : candidate_q(p, sums, slopes);
            if ((uint32_t)m + 1u == n) {
                return;
            }
        }
        sums = sums + kept == p->sums + twice ? p->sums : sums + kept;
        m++;
        if (++x > 0) {
            h = h + 1u == frames ? 0 : h + 1u;
        }
    }
}

void hsart_seq_diag_scores(hsart_seq_t *seq, uint32_t n, uint32_t reach, uint32_t slot, uint32_t slot_m)
{
    hsart_seq_diag_t *p = &seq->diag;
    const uint32_t k = seq->config.length;
    uint32_t i, row = slot;
    for (i = 0; i < k; i++) { /* the rows of z of frames t, t - 1, ..., t - k + 1 */
        p->row_of[i].z = seq->rows + (size_t)row * seq->capacity;
        p->row_of[i].scored = seq->scored[row];
        row = row == 0 ? k - 1u : row - 1u;
    }
    diagonal_scores(seq, n, reach, slot_m, p->codelet);
}

#else
/* ISO C wants a declaration in every translation unit. */
typedef int hsart_seq_diag_left_out;
#endif
