/*
 * test_softdiv.c - the divisions for targets without a hardware divide
 * (MR_SOFT_DIV, mr_internal.h / mr_fixed.c) against the C division, on the
 * host: the reciprocal of mr_divisor_of for every one of its 2^15 inputs
 * (the bound the digit proof rests on) and mr_divisor_of20 equal to it for
 * every d in [16, 2^20), the digit step at the edges of its
 * range and at random, mr_udiv64_32, project's 1/w (mr_invw_soft), the
 * soft mr_sdiv64 and mr_sdiv64_by (prepared divisors, mr_divisor_x2),
 * the 32-bit divisions of quotients below 2^20 (mr_udiv32_q20_by,
 * mr_floor_div32_by), mr_udiv64_q_by (with mr_udiv64_32's cases),
 * mr_geom.c's one-term clip row (mr_clip_row1), mr_rsqrt64's root and
 * quotient (mr_isqrt64_soft, mr_rsqrt_quot_soft).
 */
#define MR_SOFT_DIV 1 /* the soft routines, compiled here (the host core has none) */
#include <stdint.h>
#include <stdio.h>

#include "mr_internal.h"
#include "mr_softdiv.c"
#include "mr_test.h"
#include "mr_testref.h"

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static uint64_t rnd64(void) { return mr_test_xorshift64s(&rng_state); }
static uint32_t rnd32(void) { return (uint32_t)(rnd64() >> 32); }
/* below n (n >= 1), biased towards both ends */
static uint32_t rnd_below(uint32_t n)
{
    uint32_t x = rnd32() % n;
    switch (rnd32() & 3) {
    case 0: return x >> (rnd32() % 32);
    case 1: return n - 1 - (x >> (rnd32() % 32));
    default: return x;
    }
}

/* R = floor(2^31 / D) - e, 0 <= e <= 2, for every D; d at any shift */
static void t_reciprocal(void)
{
    int bad = 0, emax = 0;
    for (uint32_t qt = 1u << 15; qt < 1u << 16; qt++) {
        uint32_t D = qt + 1, R0 = (uint32_t)((1ull << 31) / D);
        mr_divisor v = mr_divisor_of(qt << 15);
        int e = (int)R0 - (int)v.R;
        if (e > emax) emax = e;
        if (e < 0 || e > 2 || v.dn != qt << 15 || v.s != 0) {
            if (bad++ < 5)
                fprintf(stderr, "qt %u: R %u, floor %u\n", qt, v.R, R0);
        }
    }
    for (int k = 0; k < 31; k++) { /* normalization: d = 2^k .. 2^(k+1) - 1 */
        for (int i = 0; i < 1000; i++) {
            uint32_t d = (1u << k) + rnd_below(1u << k);
            mr_divisor v = mr_divisor_of(d);
            bad += v.s != (uint32_t)(30 - k) || v.dn != d << v.s;
        }
    }
    for (uint32_t d = 16; d < 1u << 20; d++) { /* the edge walk's: every d */
        mr_divisor v = mr_divisor_of(d), w = mr_divisor_of20(d);
        bad += v.dn != w.dn || v.R != w.R || v.s != w.s;
    }
    printf("  mr_divisor_of: reciprocal at most %d below floor(2^31 / D), bound 2\n", emax);
    MR_CHECK(bad == 0);
}

/* every b, the extreme r and lo for each D, random ones */
static void t_digit(void)
{
    int bad = 0;
    for (uint32_t qt = 1u << 15; qt < 1u << 16; qt++) {
        uint32_t lows[4] = {0, 1, 0x4000u, 0x7FFFu};
        for (int j = 0; j < 4; j++) {
            mr_divisor v = mr_divisor_of((qt << 15) | lows[j]);
            for (unsigned b = 1; b <= 12; b++) {
                for (int i = 0; i < 6; i++) {
                    uint32_t r = i < 2 ? v.dn - 1 - (uint32_t)i : i == 2 ? 0 : rnd_below(v.dn);
                    uint32_t lo = i & 1 ? (1u << b) - 1 : rnd_below(1u << b);
                    uint64_t x = ((uint64_t)r << b) | lo;
                    uint32_t rr = r, q = mr_div_digit(&v, &rr, lo, b);
                    if (q != x / v.dn || rr != x % v.dn) {
                        if (bad++ < 5)
                            fprintf(stderr, "dn %u r %u lo %u b %u: %u\n", v.dn, r, lo, b, q);
                    }
                }
            }
        }
    }
    MR_CHECK(bad == 0);
}

/* mr_udiv64_32 and, for d < 2^31, mr_udiv64_q_by (the quotient alone) */
static int check_udiv(uint64_t n, uint32_t d)
{
    uint32_t r, q = mr_udiv64_32(n, d, &r), q2 = q;
    if (d < 0x80000000u) {
        mr_divisor v = mr_divisor_of(d);
        q2 = mr_udiv64_q_by(&v, n);
    }
    if (q == n / d && r == n % d && q2 == q)
        return 0;
    fprintf(stderr, "mr_udiv64_32(%llu, %u) = %u rem %u\n", (unsigned long long)n, d, q, r);
    return 1;
}

static void t_udiv64_32(void)
{
    int bad = 0;
    for (int k = 0; k < 32; k++) {
        for (int i = 0; i < 20000; i++) {
            uint32_t d = (1u << k) + (k ? rnd_below(1u << k) : 0);
            /* n < 2^32 d: the high word below d, and its extremes */
            uint32_t h = i == 0 ? d - 1 : i == 1 ? 0 : rnd_below(d);
            uint32_t l = i == 0 ? 0xFFFFFFFFu : i == 2 ? 0 : rnd32() >> (rnd32() % 32);
            bad += check_udiv(((uint64_t)h << 32) | l, d);
            /* small quotients */
            bad += check_udiv((uint64_t)d * (rnd32() >> (rnd32() % 32)) + rnd_below(d), d);
        }
    }
    bad += check_udiv(0xFFFFFFFEFFFFFFFFull, 0xFFFFFFFFu);
    bad += check_udiv(0x7FFFFFFEFFFFFFFFull, 0x7FFFFFFFu);
    bad += check_udiv(0xFFFFFFFFull, 1);
    MR_CHECK(bad == 0);
}

/* the 1/w mantissa and exponent of project against the 62-bit quotient */
static int check_invw(uint32_t w)
{
    uint64_t v = ((uint64_t)1 << 62) / w;
    int e = 48 - __builtin_clzll(v);
    uint16_t m;
    uint8_t e2;
    mr_divisor dv = mr_divisor_of(w);
    mr_invw_soft(&dv, &m, &e2);
    if (m == (uint16_t)(v >> e) && e2 == e)
        return 0;
    fprintf(stderr, "mr_invw_soft(%u) = %u, %u\n", w, m, e2);
    return 1;
}

static void t_invw(void)
{
    int bad = 0;
    for (uint32_t w = 1; w < 1u << 20; w++)
        bad += check_invw(w);
    for (int k = 20; k < 31; k++) {
        bad += check_invw(1u << k);
        for (int i = 0; i < 100000; i++)
            bad += check_invw((1u << k) + rnd_below(1u << k));
    }
    bad += check_invw(0x7FFFFFFFu);
    MR_CHECK(bad == 0);
}

static void t_sdiv64(void)
{
    int bad = 0;
    for (int i = 0; i < 400000; i++) {
        int64_t a = (int64_t)rnd64() >> (rnd32() % 64);
        int64_t d = (int64_t)(rnd64() >> 1 >> (rnd32() % 63));
        if (d == 0)
            d = 1;
        mr_divisor v;
        if (i & 1) { /* an even d through mr_divisor_x2 */
            d = d > 1 ? d / 2 * 2 : 2;
            v = mr_divisor_prep(d / 2);
            v = mr_divisor_x2(&v);
        } else {
            v = mr_divisor_prep(d);
        }
        int64_t r, q = mr_sdiv64(a, d, &r), r2, q2 = mr_sdiv64_by(&v, a, d, &r2);
        if (q != a / d || r != a % d || q2 != q || r2 != r) {
            if (bad++ < 5)
                fprintf(stderr, "mr_sdiv64(%lld, %lld) = %lld rem %lld, by %lld rem %lld\n",
                        (long long)a, (long long)d, (long long)q, (long long)r, (long long)q2,
                        (long long)r2);
        }
    }
    MR_CHECK(bad == 0);
}

/* mr_udiv32_q20_by and mr_floor_div32_by (the edge walk's 32-bit
 * divisions) against the C operators: n < 2^32, n < 2^20 d, at the ends
 * of that range, at multiples of d and their neighbours, and at random,
 * for d of every bit length below 2^31; the signed floor form for
 * |x| < 2^20 d, x in int32 (x = -2^31 included where allowed) */
static int check_q20(uint32_t n, uint32_t d)
{
    mr_divisor v = mr_divisor_of(d);
    uint32_t r, q = mr_udiv32_q20_by(&v, n, &r);
    if (q == n / d && r == n % d)
        return 0;
    fprintf(stderr, "mr_udiv32_q20_by(%u, %u) = %u rem %u\n", n, d, q, r);
    return 1;
}

static int check_floor32(int32_t x, uint32_t d)
{
    mr_divisor v = mr_divisor_of(d);
    uint32_t r;
    int32_t q = mr_floor_div32_by(&v, x, d, &r);
    int64_t qe = (int64_t)x / d, re = (int64_t)x % d;
    if (re < 0) {
        re += d;
        qe--;
    }
    if (q == qe && r == re)
        return 0;
    fprintf(stderr, "mr_floor_div32_by(%d, %u) = %d rem %u\n", x, d, q, r);
    return 1;
}

static void t_div32_q20(void)
{
    int bad = 0;
    for (uint32_t d = 1; d <= 4096; d++) {
        uint64_t lim = (uint64_t)d << 20; /* n < lim, n < 2^32 */
        uint32_t nmax = lim > 0xFFFFFFFFull ? 0xFFFFFFFFu : (uint32_t)(lim - 1);
        bad += check_q20(0, d) + check_q20(nmax, d) + check_q20(d - 1, d);
        for (int i = 0; i < 200; i++) {
            uint32_t k = rnd_below(1u << 20);
            uint64_t m = (uint64_t)k * d;
            if (m <= nmax) {
                bad += check_q20((uint32_t)m, d);
                if (m > 0)
                    bad += check_q20((uint32_t)m - 1, d);
            }
            uint32_t n = (uint32_t)(rnd64() % ((uint64_t)nmax + 1));
            bad += check_q20(n, d);
            int32_t x = (int32_t)(n >> 1);
            bad += check_floor32(x, d) + check_floor32(-x, d);
        }
    }
    for (int k = 12; k < 31; k++) {
        for (int i = 0; i < 100000; i++) {
            uint32_t d = (1u << k) + rnd_below(1u << k);
            uint64_t lim = (uint64_t)d << 20;
            uint32_t nmax = lim > 0xFFFFFFFFull ? 0xFFFFFFFFu : (uint32_t)(lim - 1);
            uint64_t w = rnd64() >> (rnd32() % 64);
            uint32_t n = i == 0 ? nmax : (uint32_t)(w % ((uint64_t)nmax + 1));
            bad += check_q20(n, d);
            bad += check_q20(n / d * d, d);
            int32_t x = (int32_t)(n >> 1);
            bad += check_floor32(x, d) + check_floor32(-x, d);
            if (i == 0 && d > 4096u)
                bad += check_floor32(INT32_MIN, d) + check_floor32(INT32_MAX, d);
        }
    }
    MR_CHECK(bad == 0);
}

/* mr_proj_num and mr_proj_numz against their 64-bit values */
static void t_proj_num(void)
{
    unsigned bad = 0;
    for (unsigned i = 0; i < 2000000u; i++) {
        uint32_t u = rnd_below(0xFFFFFFFFu) + (rnd32() & 1u), wd = rnd_below(0x10000u);
        uint32_t c = rnd_below(0xFFFFFFFFu) + (rnd32() & 1u), l;
        uint64_t n = 8u * (uint64_t)u * wd + c;
        uint32_t h = mr_proj_num(u, wd, c, &l);
        bad += h != (uint32_t)(n >> 20) || l != (uint32_t)n;
        uint32_t dn = (rnd_below(0x40000000u) | 1u) << 1; /* even, < 2^31 */
        uint32_t uz = i < 16u ? (i & 1u ? dn : 0u) : rnd_below(dn + 1u);
        uint64_t nz = ((uint64_t)uz << 16) - uz + (dn >> 1);
        h = mr_proj_numz(uz, dn, &l);
        bad += h != (uint32_t)(nz >> 20) || l != (uint32_t)nz;
    }
    MR_CHECK(bad == 0);
}

/* mr_clip_row1_t1's steps (core/mr_internal.h, Thumb-1 only) as 32-bit C:
 * the product's halves without the third multiply (lo from ll and mid2),
 * the sum with K, the shifts and the saturation (2^31 - 1) - (rh >> 31) */
static int32_t clip_row1_t1_model(int32_t m, int32_t o, uint32_t kl, uint32_t kh, unsigned t)
{
    uint32_t al = (uint32_t)m & 0xFFFFu, bl = (uint32_t)o & 0xFFFFu;
    uint32_t ah = (uint32_t)(m >> 16), bh = (uint32_t)(o >> 16);
    uint32_t ll = al * bl, c1 = al * bh, c2 = ah * bl, hh = ah * bh;
    uint32_t mid = c2 + (ll >> 16);
    uint32_t mid2 = c1 + (mid & 0xFFFFu);
    uint32_t hi = hh + (uint32_t)((int32_t)mid >> 16) + (uint32_t)((int32_t)mid2 >> 16);
    uint32_t lo = (ll & 0xFFFFu) | (mid2 << 16);
    uint32_t s = lo + kl;
    hi += kh + (s < lo);
    int32_t rh = (int32_t)hi >> t;
    uint32_t rl = (s >> t) | (hi << (32u - t));
    if ((int32_t)rl >> 31 == rh)
        return (int32_t)rl;
    return (int32_t)(0x7FFFFFFFu - (uint32_t)(rh >> 31));
}

/* that model against sat32((m o + K) >> t) in int64 over mr_clip_row1's
 * range (1 <= t <= 31, |K| < 2^62), the extremes of m and o included */
static void t_clip_row1_t1(void)
{
    static const int32_t ext[] = {0, 1, -1, INT32_MAX, INT32_MIN, 65536, -65536, 32767, -32768};
    unsigned bad = 0;
    for (unsigned i = 0; i < 4000000u; i++) {
        unsigned t = 1u + rnd32() % 31u;
        int32_t m = (int32_t)rnd32(), o = (int32_t)rnd32();
        if ((i & 7u) == 0)
            m = ext[rnd32() % 9u];
        if ((i & 7u) == 1)
            o = ext[rnd32() % 9u];
        if ((i & 7u) == 2)
            m >>= rnd32() % 31u;
        if ((i & 7u) == 3)
            o >>= rnd32() % 31u;
        uint64_t k = rnd64() >> (2u + ((i & 15u) ? rnd32() % 62u : 0u));
        if ((i & 31u) == 5)
            k = ((uint64_t)1 << 62) - 1u - (rnd32() & 3u);
        int64_t K = (rnd32() & 1u) ? -(int64_t)k : (int64_t)k;
        int64_t v = ((int64_t)m * o + K) >> t;
        int32_t want = v > INT32_MAX ? INT32_MAX : v < INT32_MIN ? INT32_MIN : (int32_t)v;
        bad += clip_row1_t1_model(m, o, (uint32_t)(uint64_t)K, (uint32_t)((uint64_t)K >> 32), t) !=
               want;
    }
    MR_CHECK(bad == 0);
}

/* mr_clip_row1 against the row of mr_matrix_clip_w1 it replaces,
 * sat32((floor(m o / 2^s) + k) >> f) in int64, over its whole range
 * (1 <= s, s + f <= 31, |k| < 2^(62 - s)), the extremes of m, o and k
 * included */
static void t_clip_row1(void)
{
    static const int32_t ext[] = {0, 1, -1, INT32_MAX, INT32_MIN, 65536, -65536};
    unsigned bad = 0;
    for (unsigned i = 0; i < 4000000u; i++) {
        unsigned s = 1u + rnd32() % 31u, f = rnd32() % (32u - s), t = s + f;
        int32_t m = (int32_t)rnd_below(0xFFFFFFFFu), o = (int32_t)rnd_below(0xFFFFFFFFu);
        if ((i & 7u) == 0)
            m = ext[rnd32() % 7u];
        if ((i & 7u) == 1)
            o = ext[rnd32() % 7u];
        int64_t lim = (int64_t)1 << (62 - s);
        int64_t k = (int64_t)(rnd64() % (uint64_t)lim);
        if ((i & 15u) == 2)
            k = lim - 1 - (int64_t)(rnd32() & 3u);
        else if ((i & 3u) == 3)
            k >>= rnd32() % 62u;
        if (rnd32() & 1u)
            k = -k;
        int64_t v = (mr_smul64(m, o) >> s) + k;
        int32_t want = mr_sat32(v >> f);
        uint64_t K = (uint64_t)k << s;
        int32_t got = mr_clip_row1(m, o, (uint32_t)K, (uint32_t)(K >> 32), t, 32u - t);
        bad += got != want;
    }
    MR_CHECK(bad == 0);
}

/* mr_isqrt64_soft against the 64-bit bit-by-bit root: the cases of
 * test_div.c's mr_isqrt64_norm test (ends of the range, remainders 0, 1,
 * 2 s - 1, 2 s around s^2, the squares of the high word's root) and
 * random y in [2^62, 2^64) */

static int check_isqrt(uint64_t y)
{
    uint64_t r, rr, s = mr_isqrt64_soft(y, &r), sr = mr_ref_isqrt64(y, &rr);
    if (s == sr && r == rr)
        return 0;
    fprintf(stderr, "mr_isqrt64_soft(%llu) = %llu rem %llu, not %llu rem %llu\n",
            (unsigned long long)y, (unsigned long long)s, (unsigned long long)r,
            (unsigned long long)sr, (unsigned long long)rr);
    return 1;
}

static void t_isqrt_soft(void)
{
    int bad = 0;
    bad += check_isqrt((uint64_t)1 << 62);
    bad += check_isqrt(UINT64_MAX);
    bad += check_isqrt(((uint64_t)1 << 63) - 1u);
    bad += check_isqrt((uint64_t)1 << 63);
    for (int i = 0; i < 400000; i++) {
        uint64_t sv = i < 1000 ? 0x80000000u + (uint32_t)i
                      : i < 2000 ? 0xFFFFFFFFu - (uint32_t)(i - 1000)
                                 : 0x80000000u | rnd32();
        uint64_t sq = sv * sv;
        uint64_t ks[4] = {0, 1, 2 * sv - 1u, 2 * sv};
        for (int j = 0; j < 4; j++)
            bad += check_isqrt(sq + ks[j]);
        if (sv > 0x80000000u) /* y >= 2^62 */
            bad += check_isqrt(sq - 1u);
    }
    for (uint32_t s1 = 0x8000u; s1 <= 0xFFFFu; s1++) {
        uint64_t h = (uint64_t)s1 * s1;
        for (int j = 0; j < 3; j++) {
            uint64_t hh = h + (j == 2 ? 2u * s1 : (uint32_t)j);
            bad += check_isqrt((hh << 32) | 0);
            bad += check_isqrt((hh << 32) | 0xFFFFFFFFu);
            bad += check_isqrt((hh << 32) | rnd32());
        }
    }
    for (int i = 0; i < 3000000; i++)
        bad += check_isqrt(rnd64() | ((uint64_t)1 << (62 + (rnd32() & 1u))));
    MR_CHECK(bad == 0);
}

/* mr_rsqrt_quot_soft against the 64-bit division: the ends, both
 * parities around powers of two, random sq in [2^31, 2^32) */
static void t_rsqrt_quot(void)
{
    unsigned bad = 0;
    for (uint64_t i = 0; i < 6000000u; i++) {
        uint32_t sq = i < 1000 ? 0x80000000u + (uint32_t)i
                      : i < 2000 ? 0xFFFFFFFFu - (uint32_t)(i - 1000)
                                 : 0x80000000u | rnd32();
        uint64_t n = ((uint64_t)1 << 61) + (sq >> 1);
        bad += mr_rsqrt_quot_soft(sq) != (uint32_t)(n / sq);
    }
    MR_CHECK(bad == 0);
}

int main(void)
{
    MR_RUN(t_reciprocal);
    MR_RUN(t_digit);
    MR_RUN(t_udiv64_32);
    MR_RUN(t_invw);
    MR_RUN(t_sdiv64);
    MR_RUN(t_div32_q20);
    MR_RUN(t_proj_num);
    MR_RUN(t_clip_row1);
    MR_RUN(t_clip_row1_t1);
    MR_RUN(t_isqrt_soft);
    MR_RUN(t_rsqrt_quot);
    return mr_test_end("test_softdiv");
}
