/*
 * mr_testref.h - reference models of the arithmetic tests (test_div.c,
 * test_softdiv.c): written apart from the core's code, so that a test of
 * a core routine never compares it with itself.
 */
#ifndef MR_TESTREF_H
#define MR_TESTREF_H
#include <stdint.h>

/* floor(sqrt(n)) and n - root^2 by the bit-by-bit method (two bits of n
 * per step, no division, no multiply) */
static inline uint64_t mr_ref_isqrt64(uint64_t n, uint64_t *rem)
{
    uint64_t res = 0, bit = (uint64_t)1 << 62;
    while (bit > n)
        bit >>= 2;
    while (bit != 0) {
        if (n >= res + bit) {
            n -= res + bit;
            res = (res >> 1) + bit;
        } else {
            res >>= 1;
        }
        bit >>= 2;
    }
    *rem = n;
    return res;
}
#endif
