/* Division of a 64-bit value by long division (div_internal.h): one copy for every caller. */
#include "div_internal.h"

uint32_t hsart_div_small(uint64_t s, uint32_t n, unsigned bits)
{
    uint64_t d = (uint64_t)n << (bits - 1u);
    uint32_t q = 0;
    unsigned i;
    for (i = 0; i < bits; i++) {
        q <<= 1;
        if (s >= d) {
            s -= d;
            q |= 1u;
        }
        d >>= 1;
    }
    return q;
}
