/* Division of a 64-bit value when the quotient is known to be small (seq.c, art.c, hs_describe.c). */
#ifndef HSART_DIV_INTERNAL_H
#define HSART_DIV_INTERNAL_H

#include <stdint.h>

/*
 * floor(s / n) for n >= 1 when the quotient is below 2^bits (1 <= bits <=
 * 32): binary long division, `bits`
 * compare-and-subtract steps. Every per-frame division of a 64-bit value in
 * hsart has a quotient of 24 bits or fewer, and this keeps libgcc's 64-bit
 * division helpers (hundreds of cycles on Cortex-M0+, tools/footprint.py
 * checks that no per-frame function reaches them) out of the per-frame path.
 */
uint32_t hsart_div_small(uint64_t s, uint32_t n, unsigned bits);

#endif /* HSART_DIV_INTERNAL_H */
