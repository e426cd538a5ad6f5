/* hsart_div_small (src/div.c), the long division behind every per-frame 64-bit quotient: against C's
 * 64-bit division, for every quotient width, on divisors small and large (above 2^31 a remainder's top bit
 * is carried out of its word) and on the edges of each width. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "../src/div_internal.h" /* private: the library's one long division */

static uint32_t next_random(uint64_t *state)
{
    *state = *state * 6364136223846793005u + 1442695040888963407u;
    return (uint32_t)(*state >> 32);
}

/* floor(s / n) where s = q * n + rem, q < 2^bits and rem < n: the quotient C computes, and the function's. */
static void check(uint32_t q, uint32_t n, uint32_t rem, unsigned bits)
{
    const uint64_t s = (uint64_t)q * n + rem;
    assert_true(s / n == q); /* the case is what it claims */
    assert_int_equal(hsart_div_small(s, n, bits), q);
}

static void every_width_against_c(void **state)
{
    uint64_t seed = 12345;
    unsigned bits;
    (void)state;
    for (bits = 1; bits <= 32; bits++) {
        const uint32_t q_max = bits == 32 ? UINT32_MAX : (1u << bits) - 1u;
        uint32_t i;
        /* the edges: the largest and smallest quotient and remainder, the smallest and largest divisor */
        check(0, 1, 0, bits);
        check(q_max, 1, 0, bits);
        check(q_max, UINT32_MAX, UINT32_MAX - 1u, bits);
        check(0, UINT32_MAX, UINT32_MAX - 1u, bits);
        check(q_max, 0x80000000u, 0x7FFFFFFFu, bits);
        check(q_max, 0x80000001u, 0x80000000u, bits);
        for (i = 0; i < 20000u; i++) {
            /* divisors of every magnitude: a random word shifted down by 0..31 bits, never 0 */
            const uint32_t n = (next_random(&seed) >> (next_random(&seed) % 32u)) | 1u << (i % 2u);
            const uint32_t q = next_random(&seed) & q_max, rem = next_random(&seed) % n;
            check(q, n, rem, bits);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_width_against_c),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
