/* Division of a 64-bit value by long division (div_internal.h): one copy for every caller. */
#include "div_internal.h"

uint32_t hsart_div_small(uint64_t s, uint32_t n, unsigned bits)
{
    /*
     * s shifted up by 32 - bits is below n * 2^32 (the quotient is below 2^bits), so its high word r, the first
     * partial remainder, is below n. Each step brings the next bit of the low word into r (a bit carried out
     * of r's top, when n > 2^31, makes it n or more) and sets that bit of the quotient when n fits: after
     * `bits` steps the low word holds the quotient, shifted up into it from the zeros below s's bits.
     */
    const uint32_t high = (uint32_t)(s >> 32), word = (uint32_t)s, up = 32u - bits; /* up: 0..31 */
    /* The shift in 32-bit words: a 64-bit shift by a variable count is a libgcc call on ARMv6-M. */
    uint32_t r = up == 0 ? high : high << up | word >> (32u - up), low = word << up;
    unsigned i;
    for (i = 0; i < bits; i++) {
        const uint32_t carry = r >> 31;
        r = r << 1 | low >> 31;
        low <<= 1;
        if (carry || r >= n) {
            r -= n;
            low |= 1u;
        }
    }
    return low;
}
