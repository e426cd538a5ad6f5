/* The best slope of one candidate, for the tracker's trajectory test (tracker.c, docs/contract.md 7.2): the
 * plain matcher's scoring (hsart_seq_plain_scores) of that candidate, a slope at a time. Its own file: in
 * seq.c it changed how GCC built the matcher's loop for the Cortex-M0+ (2 % more instructions a candidate,
 * examples/firmware/bench.py). */
#include <stdint.h>

#include "seq_internal.h"

uint32_t hsart_seq_best_slope(const hsart_seq_t *seq, uint32_t m)
{
    uint32_t v, best = 0;
    int32_t q, best_q = INT32_MIN;
    for (v = 1; v <= seq->config.slope_count; v++) { /* slope v - 1: one value fewer kept than v, v + 1 */
        hsart_seq_plain_scores(seq, m, 1, v - 1u, v, &q);
        if (q > best_q) { /* Q_{v-1}(t, m); ties: the first slope */
            best_q = q;
            best = v - 1u;
        }
    }
    return best;
}
