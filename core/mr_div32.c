/*
 * mr_div32.c - the 64-bit division of targets with a 32-bit hardware
 * divide but no 64-bit one (MR_HW_DIV32, mr_config.h: Cortex-M3/M4/M33,
 * RV32IM), in place of libgcc's __udivmoddi4: mr_udiv64, the general case
 * behind mr_sdiv64 (mr_internal.h; the digit steps are inline there).
 * Empty elsewhere; tests/test_div.c includes it with MR_HW_DIV32 forced
 * on to check it on the host.
 */
#include "mr_internal.h"

#if MR_HW_DIV32
uint64_t mr_udiv64(uint64_t n, uint64_t d, uint64_t *rem)
{
    if ((d >> 32) == 0) {
        /* 64 / 32: the high word's quotient first when it is not below d
         * (one 32-bit divide), then the 64 / 32 division of (h mod d : l),
         * whose quotient fits 32 bits */
        uint32_t d32 = (uint32_t)d, h = (uint32_t)(n >> 32), l = (uint32_t)n, r;
        uint32_t qh = 0, ql;
        if (h >= d32) {
            qh = h / d32;
            h -= qh * d32;
        }
        if (h == 0) {
            ql = l / d32;
            r = l - ql * d32;
        } else {
            unsigned s = mr_clz32(d32);
            ql = mr_udiv64_norm(d32 << s, s, ((uint64_t)h << 32) | l, &r);
        }
        *rem = r;
        return ((uint64_t)qh << 32) | ql;
    }
    /* d >= 2^32, so the quotient is below 2^32 (Hacker's Delight divDU):
     * with s = the leading zeros of d (0..31) and v1 = the top 32 bits of
     * d 2^s (>= 2^31), q1 = floor((n / 2) / v1) fits 32 bits ((n / 2) >> 32
     * < 2^31 <= v1) and q0 = floor(q1 2^s / 2^31) is the quotient or one
     * more; less 1 (when not 0) it is the quotient or one less, which
     * n - q0 d >= d corrects. q0 d <= n: exact modulo 2^64. */
    unsigned s = mr_clz32((uint32_t)(d >> 32));
    uint32_t v1 = (uint32_t)((d << s) >> 32), r1;
    uint32_t q1 = mr_udiv64_norm(v1, 0, n >> 1, &r1);
    uint64_t q0 = ((uint64_t)q1 << s) >> 31;
    if (q0 != 0)
        q0--;
    uint64_t r = n - q0 * d;
    if (r >= d) {
        q0++;
        r -= d;
    }
    *rem = r;
    return q0;
}
#endif
