/*
 * clip_t1.c - checks mr_clip_row1_t1 (core/mr_internal.h: a one-term
 * clip row of mr_geom.c in Thumb-1 assembly, MR_SMUL64_T1 on Armv6-M)
 * against the 64-bit value it stands for, sat32((m o + K) >> t) with K =
 * k 2^s (mr_clip_row1's contract: 1 <= t <= 31, |K| < 2^62), on the
 * target: random m, o and K over the whole range, the extremes of m and
 * o, K near its bounds and 0, results near and beyond the saturation.
 * Run by make t1-clip-check (prints the count; exit status 0 = no
 * difference).
 */
#include "mr_internal.h"

void sh_puts(const char *s);

#include "tt_check.h"

int main(void)
{
    static const int32_t ext[] = {0, 1, -1, INT32_MAX, INT32_MIN, 65536, -65536, 32767, -32768};
    uint32_t n = 0, fails = 0;
#if defined(MR_SMUL64_T1) && MR_SMUL64_T1
    for (uint32_t i = 0; i < 600000u; i++) {
        mr_clip_row1_t r;
        int32_t o[3];
        unsigned t = 1u + rnd() % 31u, j = rnd() % 3u;
        int32_t m = (int32_t)rnd(), ov = (int32_t)rnd();
        if ((i & 7u) == 0)
            m = ext[rnd() % 9u];
        if ((i & 7u) == 1)
            ov = ext[rnd() % 9u];
        if ((i & 7u) == 2)
            m >>= rnd() % 31u;
        if ((i & 7u) == 3)
            ov >>= rnd() % 31u;
        /* |K| < 2^62 */
        uint64_t k = ((uint64_t)rnd() << 32 | rnd()) >> (2u + (i & 15u ? rnd() % 62u : 0u));
        if ((i & 31u) == 5)
            k = ((uint64_t)1 << 62) - 1u - (rnd() & 3u);
        int64_t K = (rnd() & 1u) ? -(int64_t)k : (int64_t)k;
        if ((i & 31u) == 6)
            K = 0;
        o[0] = o[1] = o[2] = (int32_t)rnd();
        o[j] = ov;
        r.m = m;
        r.kl = (uint32_t)(uint64_t)K;
        r.kh = (uint32_t)((uint64_t)K >> 32);
        r.j = (uint8_t)j;
        r.t = (uint8_t)t;
        r.nt = (uint8_t)(32u - t);
        int64_t v = ((int64_t)m * ov + K) >> t;
        int32_t want = v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
        n++;
        fails += mr_clip_row1_t1(&r, o) != want;
    }
#endif
    char buf[80], *p = buf;
    p = put_s(p, "clip rows ");
    p = put_u(p, n);
    p = put_s(p, ": ");
    p = put_u(p, fails);
    p = put_s(p, " fail\n");
    *p = 0;
    sh_puts(buf);
    return fails != 0 || n == 0;
}
