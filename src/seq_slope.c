/* The best slope of one candidate, for the tracker's trajectory test (tracker.c, docs/contract.md 7.2). Its
 * own file: in seq.c it changed how GCC built the matcher's loop for the Cortex-M0+ (2 % more instructions a
 * candidate, examples/firmware/bench.py). */
#include <stdint.h>

#include "seq_internal.h"

uint32_t hsart_seq_best_slope(const hsart_seq_t *seq, uint32_t t, uint32_t m)
{
    const hsart_seq_config_t *c = &seq->config;
    const uint32_t lowest = t + 1u - hsart_seq_reach(seq);
    uint32_t v, i, best = 0;
    int32_t best_q = INT32_MIN;
    for (v = 0; v < c->slope_count; v++) {
        int32_t q = 0;
        for (i = 0; i < c->length && i <= t - seq->start; i++) {
            const uint32_t off = hsart_seq_off(c->slopes[v], i), slot = (t - i) % c->length;
            uint32_t cell;
            if (off > m - lowest) {
                break;
            }
            cell = hsart_seq_history_get(seq, (m - off) % seq->history_frames);
            if (cell < seq->scored[slot]) { /* the away mark is the capacity: never scored */
                q += seq->rows[(size_t)slot * seq->capacity + cell];
            }
        }
        if (q > best_q) { /* ties: the first slope */
            best_q = q;
            best = v;
        }
    }
    return best;
}
