/*
 * persp_t1.c - checks mr_persp_rgb_t1 (the Thumb-1 perspective colours,
 * core/mr_softdiv.c) on an Armv6-M target against the 64-bit C
 * expression of persp_col (mr_raster.c, the MR_SOFT_DIV-free branch):
 * clamp(floor-toward-zero(cq 2^24 / q) + 2^15) to [0, 2^24 - 1].
 * Inputs: every value of dn >> 15 (the reciprocal's whole input: R
 * depends on nothing else) at every normalization shift s = 0..30 with
 * random low bits, every q < 2^20, 2^20 random q; per q three cq from
 * rotating classes (random int32, random |cq| < q, |cq| near q, small
 * |cq| around the 2^15 rounding edge, the edges 0, +-1, +-(q - 1), +-q,
 * INT32_MIN, INT32_MAX, |cq| at the fast paths' bound T - 1, T, T + 1 for
 * T = q - floor(q / 2^9)), 2^20 more random q in [2^28, 2^30) (the fast
 * paths' shifts s = 2 and s = 1), q <= 0 (taken as 1). Run by make t1-persp-check (prints the counts;
 * exit status 0 = no difference).
 */
#include "mr_internal.h"

void sh_puts(const char *s);

#define TT_RND_SEED 0x12345678u
#include "tt_check.h"

static int32_t ref(int32_t cq, int32_t q)
{
    int64_t v = ((int64_t)cq * ((int64_t)1 << 24)) / q + 0x8000;
    return v < 0 ? 0 : v > 0xFFFFFF ? 0xFFFFFF : (int32_t)v;
}

static uint32_t pick(uint32_t cls, int32_t q)
{
    uint32_t r = rnd(), uq = (uint32_t)q;
    uint32_t sg = r & 1u;
    uint32_t m;
    switch (cls % 7u) {
    case 0: return rnd();
    case 1: m = rnd() % uq; break;
    case 2: m = uq - 1u - (rnd() % (uq / 256u + 1u)); break; /* near q */
    case 3: m = rnd() % (uq / 256u + 2u); break;             /* d near 2^15 */
    case 4: {
        static const uint32_t e[] = {0, 1, 0x80000000u, 0x7FFFFFFFu};
        uint32_t k = rnd() % 7u;
        if (k < 4) return e[k];
        m = k == 4 ? uq - 1u : k == 5 ? uq : uq + 1u;
        break;
    }
    case 5: m = uq - (uq >> 9) - 1u + rnd() % 3u; break; /* T - 1, T, T + 1 */
    default: m = rnd() % (uq < 0x7FFFFF00u ? uq + 256u : uq); break;
    }
    return sg ? 0u - m : m;
}

static uint32_t fails, calls, cls;

static void one(int32_t q)
{
    uint32_t a = pick(cls, q), b = pick(cls + 1u, q), c = pick(cls + 2u, q);
    cls++;
    int32_t o[3];
    mr_persp_rgb_t1(o, q, a, b, c);
    calls++;
    if (o[0] != ref((int32_t)a, q) || o[1] != ref((int32_t)b, q) ||
        o[2] != ref((int32_t)c, q))
        fails++;
}

int main(void)
{
    for (uint32_t k = 0x8000u; k < 0x10000u; k++)
        for (uint32_t s = 0; s <= 30; s++) {
            uint32_t dn = (k << 15) | (rnd() & 0x7FFFu);
            int32_t q = (int32_t)(dn >> s);
            if (q >= 1)
                one(q);
        }
    for (int32_t q = 1; q < (1 << 20); q++)
        one(q);
    for (uint32_t i = 0; i < (1u << 20); i++) {
        int32_t q = (int32_t)(rnd() >> (1u + rnd() % 31u));
        one(q < 1 ? 1 : q);
    }
    /* the fast paths' q: [2^29, 2^30) (s = 1) and [2^28, 2^29) (s = 2) */
    for (uint32_t i = 0; i < (1u << 20); i++)
        one((int32_t)(((rnd() >> 4) | 0x10000000u) << (i & 1u)));
    /* q < 1: mr_persp_rgb_t1 takes max(q, 1) */
    for (uint32_t i = 0; i < 4096u; i++) {
        int32_t q = i < 2048u ? -(int32_t)i : (int32_t)(rnd() | 0x80000000u);
        uint32_t a = pick(cls, 1), b = pick(cls + 1u, 1), c = pick(cls + 2u, 1);
        cls++;
        int32_t o[3];
        mr_persp_rgb_t1(o, q, a, b, c);
        calls++;
        if (o[0] != ref((int32_t)a, 1) || o[1] != ref((int32_t)b, 1) || o[2] != ref((int32_t)c, 1))
            fails++;
    }
    char buf[64], *p = buf;
    p = put_u(p, calls);
    p = put_s(p, " calls ");
    p = put_u(p, fails);
    p = put_s(p, " fail\n");
    *p = 0;
    sh_puts(buf);
    return fails != 0;
}
