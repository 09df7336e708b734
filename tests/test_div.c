/*
 * test_div.c - the 64-bit divisions of targets with a 32-bit hardware
 * divide only (MR_HW_DIV32: mr_div32.c and the inline steps of
 * mr_internal.h) against the C operators, on the host: the base-2^16
 * digit step at the edges of its range, mr_udiv64_norm, mr_udiv64,
 * mr_sdiv64 and mr_sdiv64_by (prepared divisors, mr_divisor_x2) on named
 * edge cases (divisors 1, 2^31, 2^32 - 1, 2^32, 2^63 - 1; dividends near
 * +-2^63; quotients 2^32 - 1 and 2^32; remainders 0 and d - 1) and a
 * pseudo-random sweep, project's 1/w (mr_invw_hw), the perspective
 * colour's reciprocal quotient (mr_frac24) and mr_rsqrt64's root
 * (mr_isqrt64_norm).
 */
#define MR_HW_DIV32 1 /* the routines, compiled here (the host core has none) */
#include <stdint.h>
#include <stdio.h>

#include "mr_internal.h"
#include "mr_div32.c"
#include "mr_test.h"
#include "mr_testref.h"

#if MR_SOFT_DIV || !MR_HW_DIV32
#error "test_div: MR_HW_DIV32 must be on and MR_SOFT_DIV off"
#endif

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rnd64(void) { return mr_test_xorshift64s(&rng_state); }
static uint32_t rnd32(void) { return (uint32_t)(rnd64() >> 32); }
/* a random value of a random bit length 0..64 (every length as likely),
 * sometimes all ones or a power of two of that length */
static uint64_t rnd_bits(void)
{
    unsigned k = rnd32() % 65u;
    if (k == 0)
        return 0;
    uint64_t top = (uint64_t)1 << (k - 1), x = top | (rnd64() & (top - 1u));
    switch (rnd32() & 7u) {
    case 0: return top;
    case 1: return top | (top - 1u);
    default: return x;
    }
}

#define I64_MIN (-INT64_MAX - 1)

/* ---------------- the reference (the C operators) and checks -------- */
static int check_udiv64(uint64_t n, uint64_t d)
{
    uint64_t r, q = mr_udiv64(n, d, &r);
    if (q == n / d && r == n % d)
        return 0;
    fprintf(stderr, "mr_udiv64(%llu, %llu) = %llu rem %llu\n", (unsigned long long)n,
            (unsigned long long)d, (unsigned long long)q, (unsigned long long)r);
    return 1;
}

/* mr_udiv64_norm (n < 2^32 d) */
static int check_norm(uint64_t n, uint32_t d)
{
    unsigned s = mr_clz32(d);
    uint32_t r, q = mr_udiv64_norm(d << s, s, n, &r);
    if (q == n / d && r == n % d)
        return 0;
    fprintf(stderr, "mr_udiv64_norm(%llu, %u) = %u rem %u\n", (unsigned long long)n, d, q, r);
    return 1;
}

/* mr_sdiv64, and mr_sdiv64_by with d prepared directly and (even d) as
 * 2 (d / 2) through mr_divisor_x2: the C quotient and remainder */
static int check_sdiv(int64_t a, int64_t d)
{
    int64_t r, q = mr_sdiv64(a, d, &r), r2, q2, r3 = 0, q3 = 0;
    mr_divisor v = mr_divisor_prep(d), w = v;
    q2 = mr_sdiv64_by(&v, a, d, &r2);
    if (d % 2 == 0) {
        w = mr_divisor_prep(d / 2);
        w = mr_divisor_x2(&w);
        q3 = mr_sdiv64_by(&w, a, d, &r3);
    }
    /* a / d overflows only for d = -1, and d > 0 */
    int64_t qc = a / d, rc = a % d;
    if (q == qc && r == rc && q2 == qc && r2 == rc && (d % 2 != 0 || (q3 == qc && r3 == rc)))
        return 0;
    fprintf(stderr, "mr_sdiv64(%lld, %lld) = %lld rem %lld, by %lld rem %lld, x2 %lld rem %lld\n",
            (long long)a, (long long)d, (long long)q, (long long)r, (long long)q2, (long long)r2,
            (long long)q3, (long long)r3);
    return 1;
}

/* every entry point that takes (n, d): mr_udiv64, mr_udiv64_norm where
 * n < 2^32 d, mr_sdiv64 / mr_sdiv64_by of +-n where those are defined */
static int check_all(uint64_t n, uint64_t d)
{
    int bad = check_udiv64(n, d);
    if (d <= 0xFFFFFFFFu && (n >> 32) < d)
        bad += check_norm(n, (uint32_t)d);
    if (d <= (uint64_t)INT64_MAX) {
        if (n <= (uint64_t)INT64_MAX) {
            bad += check_sdiv((int64_t)n, (int64_t)d);
            bad += check_sdiv(-(int64_t)n, (int64_t)d);
        } else if (n == (uint64_t)1 << 63) {
            bad += check_sdiv(I64_MIN, (int64_t)d);
        }
    }
    return bad;
}

/* ---------------- named edge cases ---------------------------------- */
typedef struct {
    const char *name;
    uint64_t n, d;
} div_case;

static const div_case cases[] = {
    {"0 / 1", 0, 1},
    {"1 / 1", 1, 1},
    {"2^64-1 / 1", UINT64_MAX, 1},
    {"2^63 / 1 (|-2^63|)", (uint64_t)1 << 63, 1},
    {"2^63-1 / 1", (uint64_t)INT64_MAX, 1},
    {"2^32-1 / 1 (32-bit path)", 0xFFFFFFFFu, 1},
    {"2^32 / 1 (high word = d)", (uint64_t)1 << 32, 1},
    {"2^64-1 / 2", UINT64_MAX, 2},
    {"2^64-1 / 3", UINT64_MAX, 3},
    {"2^63-1 / 7", (uint64_t)INT64_MAX, 7},
    {"2^63 / 2^31", (uint64_t)1 << 63, 0x80000000u},
    {"2^63-1 / 2^31", (uint64_t)INT64_MAX, 0x80000000u},
    {"2^63+2^31-1 / 2^31", ((uint64_t)1 << 63) + 0x7FFFFFFFu, 0x80000000u},
    {"2^31 / 2^31 (q 1, rem 0)", 0x80000000u, 0x80000000u},
    {"2^31-1 / 2^31 (q 0)", 0x7FFFFFFFu, 0x80000000u},
    {"2^64-1 / 2^32-1", UINT64_MAX, 0xFFFFFFFFu},
    {"q 2^32-1 rem 0, d 2^32-1", (uint64_t)0xFFFFFFFFu * 0xFFFFFFFFu, 0xFFFFFFFFu},
    {"q 2^32-1 rem d-1, d 2^32-1", (uint64_t)0xFFFFFFFFu * 0xFFFFFFFFu + 0xFFFFFFFEu, 0xFFFFFFFFu},
    {"q 2^32 rem 0, d 2^32-1", (uint64_t)0xFFFFFFFFu << 32, 0xFFFFFFFFu},
    {"q 2^32-1 rem 0, d 2^31", (uint64_t)0xFFFFFFFFu << 31, 0x80000000u},
    {"q 2^32-1 rem d-1, d 2^31", ((uint64_t)0xFFFFFFFFu << 31) + 0x7FFFFFFFu, 0x80000000u},
    {"q 2^32 rem 0, d 2^31", (uint64_t)1 << 63, 0x80000000u},
    {"q 2^32-1 rem 0, d 2^31+1", (uint64_t)0xFFFFFFFFu * 0x80000001u, 0x80000001u},
    {"q 2^32-1 rem 0, d 3", (uint64_t)0xFFFFFFFFu * 3u, 3},
    {"q 2^32-1 rem 2, d 3", (uint64_t)0xFFFFFFFFu * 3u + 2u, 3},
    {"q 2^32 rem 0, d 3", (uint64_t)3 << 32, 3},
    {"q 2^16-1 (one digit) d 2^32-1", (uint64_t)0xFFFFu * 0xFFFFFFFFu + 5u, 0xFFFFFFFFu},
    {"q 2^16 (two digits) d 2^32-1", (uint64_t)0x10000u * 0xFFFFFFFFu, 0xFFFFFFFFu},
    {"q 2^16 d 2^31+1", (uint64_t)0x10000u * 0x80000001u, 0x80000001u},
    {"first digit's estimate b+1 (vn0 > vn1)", ((uint64_t)0x80008000u << 32) | 0x12345678u,
     0x80009C40u},
    {"first digit's estimate b+1, remainder d-1", ((uint64_t)0x80008000u << 32) | 0xFFFFFFFFu,
     0x80009C40u},
    {"d 2^32 (64/64 path)", UINT64_MAX, (uint64_t)1 << 32},
    {"d 2^32+1", UINT64_MAX, ((uint64_t)1 << 32) + 1u},
    {"d 2^32, q 2^31 rem 0", (uint64_t)1 << 63, (uint64_t)1 << 32},
    {"d 2^33-1, n 2^63", (uint64_t)1 << 63, ((uint64_t)1 << 33) - 1u},
    {"d 2^63-1, n 2^63-1 (q 1)", (uint64_t)INT64_MAX, (uint64_t)INT64_MAX},
    {"d 2^63-1, n 2^63-2 (q 0)", (uint64_t)INT64_MAX - 1u, (uint64_t)INT64_MAX},
    {"d 2^63-1, n 2^63 (q 1 rem 1)", (uint64_t)1 << 63, (uint64_t)INT64_MAX},
    {"d 2^63-1, n 2^64-1 (q 2)", UINT64_MAX, (uint64_t)INT64_MAX},
    {"d 2^63, n 2^64-1", UINT64_MAX, (uint64_t)1 << 63},
    {"d 2^64-1, n 2^64-1", UINT64_MAX, UINT64_MAX},
    {"d 2^64-1, n 2^64-2", UINT64_MAX - 1u, UINT64_MAX},
    {"d > n, both > 2^32", ((uint64_t)1 << 40) + 5u, ((uint64_t)1 << 41) + 7u},
    {"q 2^32-1, d 2^32+1", (uint64_t)0xFFFFFFFFu * (((uint64_t)1 << 32) + 1u), ((uint64_t)1 << 32) + 1u},
    {"projection: (2w) 2560 + w/2 by w", (uint64_t)0x7FFFFFFEu * 2560u + 0x3FFFFFFFu, 0x7FFFFFFFu},
    {"z: 2w 65535 + w by 2w", (uint64_t)0xFFFFFFFEu * 65535u + 0x7FFFFFFFu, 0xFFFFFFFEu},
};

static void t_cases(void)
{
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        mr_test_case(cases[i].name, check_all(cases[i].n, cases[i].d) == 0);
}

/* mr_sdiv64's signed edges by name: the sign of the remainder is the
 * dividend's, the quotient truncates toward 0, -2^63 has no negation */
typedef struct {
    const char *name;
    int64_t a, d;
} sdiv_case;

static const sdiv_case scases[] = {
    {"-2^63 / 1", I64_MIN, 1},
    {"-2^63 / 2", I64_MIN, 2},
    {"-2^63 / 3", I64_MIN, 3},
    {"-2^63 / 2^31", I64_MIN, 0x80000000},
    {"-2^63 / 2^32-1", I64_MIN, 0xFFFFFFFF},
    {"-2^63 / 2^32", I64_MIN, (int64_t)1 << 32},
    {"-2^63 / 2^63-1", I64_MIN, INT64_MAX},
    {"-2^63+1 / 2^63-1 (q -1, rem 0)", I64_MIN + 1, INT64_MAX},
    {"2^63-1 / 2^63-1", INT64_MAX, INT64_MAX},
    {"-1 / 1", -1, 1},
    {"-1 / 2 (q 0, rem -1)", -1, 2},
    {"-1 / 2^63-1", -1, INT64_MAX},
    {"-7 / 2 (q -3, rem -1)", -7, 2},
    {"-6 / 3 (rem 0)", -6, 3},
    {"-(2^32) / 2^32-1", -((int64_t)1 << 32), 0xFFFFFFFF},
    {"-(2^32-1) / 2^32-1 (32-bit path)", -(int64_t)0xFFFFFFFF, 0xFFFFFFFF},
    {"-(2^32-1)^2 / 2^32-1 (q -(2^32-1), rem 0)", -(int64_t)((uint64_t)0xFFFFFFFFu * 0xFFFFFFFFu),
     0xFFFFFFFF},
    {"-(2^63-1) / 2^31", -INT64_MAX, 0x80000000},
    {"edge walk: -(2^34-1) / 16", -(((int64_t)1 << 34) - 1), 16},
    {"gradient: -2^56 / 1", -((int64_t)1 << 56), 1},
    {"gradient: -(2^56-1) / 2^33-1", -(((int64_t)1 << 56) - 1), ((int64_t)1 << 33) - 1},
};

static void t_sdiv_cases(void)
{
    for (size_t i = 0; i < sizeof scases / sizeof scases[0]; i++)
        mr_test_case(scases[i].name, check_sdiv(scases[i].a, scases[i].d) == 0);
}

/* ---------------- the digit step ------------------------------------ */
static int check_digit(uint32_t r, uint32_t u, uint32_t vn)
{
    uint64_t x = ((uint64_t)r << 16) | u;
    uint32_t rr = r, q = mr_div_digit16(&rr, u, vn);
    if (q == x / vn && rr == x % vn)
        return 0;
    fprintf(stderr, "mr_div_digit16(%u, %u, %u) = %u rem %u\n", r, u, vn, q, rr);
    return 1;
}

/* the extreme r and u for divisors with every top digit vn1 and the
 * extreme low digits (the estimate b + 1 needs vn0 > vn1), random ones */
static void t_digit(void)
{
    int bad = 0;
    for (uint32_t vn1 = 0x8000u; vn1 <= 0xFFFFu; vn1++) {
        uint32_t lows[5] = {0, 1, vn1 + 1u > 0xFFFFu ? 0xFFFFu : vn1 + 1u, 0xFFFEu, 0xFFFFu};
        for (int j = 0; j < 5; j++) {
            uint32_t vn = (vn1 << 16) | lows[j];
            for (int i = 0; i < 8; i++) {
                /* i = 3: the smallest r with the estimate b + 1, (b + 1)
                 * vn1, when it is below vn */
                uint32_t big = 0x10001u * vn1;
                uint32_t r = i < 2    ? vn - 1u - (uint32_t)i
                             : i == 2 ? 0
                             : i == 3 ? (big < vn ? big : vn - 1u)
                                      : (uint32_t)(rnd64() % vn);
                uint32_t u = i & 1 ? 0xFFFFu : i == 4 ? 0 : rnd32() & 0xFFFFu;
                bad += check_digit(r, u, vn);
            }
        }
    }
    for (int i = 0; i < 2000000; i++) {
        uint32_t vn = rnd32() | 0x80000000u;
        bad += check_digit((uint32_t)(rnd64() % vn), rnd32() & 0xFFFFu, vn);
    }
    MR_CHECK(bad == 0);
}

/* ---------------- the sweep ------------------------------------------ */
static void t_sweep(void)
{
    int bad = 0;
    /* any n, d: every bit length of each, both signs */
    for (int i = 0; i < 3000000; i++) {
        uint64_t d = rnd_bits(), n = rnd_bits();
        if (d == 0)
            d = 1;
        bad += check_all(n, d);
    }
    /* 64 / 32 with a 32-bit quotient, the high word at its extremes:
     * every divisor length, n < 2^32 d */
    for (int k = 0; k < 32; k++) {
        for (int i = 0; i < 30000; i++) {
            uint32_t d = (1u << k) | (uint32_t)(rnd32() & ((1u << k) - 1u));
            if (i & 1) /* near the top of the length */
                d = ((1u << k) | ((1u << k) - 1u)) - (rnd32() & 3u & ((1u << k) - 1u));
            uint32_t h = i % 5 == 0 ? d - 1u : i % 5 == 1 ? 0 : (uint32_t)(rnd64() % d);
            uint32_t l = i % 7 == 0 ? 0xFFFFFFFFu : i % 7 == 1 ? 0 : rnd32();
            bad += check_all(((uint64_t)h << 32) | l, d);
            /* an exact multiple and its neighbours: remainder 0 and d - 1 */
            uint64_t m = (uint64_t)d * rnd32();
            bad += check_all(m, d);
            bad += check_all(m + d - 1u, d);
            if (m != 0)
                bad += check_all(m - 1u, d);
        }
    }
    /* the callers' ranges: edge walks (|N| < 2^34 by 16 dy < 2^20),
     * gradients (|n| < 2^56 by area < 2^33), projection (< 2^51 by
     * w < 2^31 and 2 w) */
    for (int i = 0; i < 1000000; i++) {
        int64_t N = (int64_t)(rnd64() >> 30) - ((int64_t)1 << 33), D = 16 * (int64_t)(1 + rnd32() % 0xFFFFu);
        bad += check_sdiv(N, D);
        int64_t g = (int64_t)(rnd64() >> (8 + rnd32() % 40)) * (rnd32() & 1 ? 1 : -1);
        int64_t area = (int64_t)(rnd64() >> (31 + rnd32() % 33)) + 1;
        bad += check_sdiv(g, area);
        int64_t w = 1 + (int64_t)(rnd32() >> (1 + rnd32() % 31));
        int64_t px = (int64_t)(rnd64() % (uint64_t)(2 * w + 1)) * 2560 + w / 2;
        bad += check_sdiv(px, w);
        bad += check_sdiv(((int64_t)(rnd64() % (uint64_t)(2 * w + 1))) * 65535 + w, 2 * w);
    }
    MR_CHECK(bad == 0);
}

/* ---------------- project's 1/w -------------------------------------- */
static int check_invw(uint32_t w)
{
    uint64_t v = ((uint64_t)1 << 62) / w;
    int e = 48 - __builtin_clzll(v);
    if (e < 0)
        e = 0;
    uint16_t m;
    uint8_t e2;
    mr_divisor dv = mr_divisor_prep(w);
    mr_invw_hw(&dv, &m, &e2);
    if (m == (uint16_t)(v >> e) && e2 == e)
        return 0;
    fprintf(stderr, "mr_invw_hw(%u) = %u, %u\n", w, m, e2);
    return 1;
}

static void t_invw(void)
{
    int bad = 0;
    for (uint32_t w = 1; w < 1u << 22; w++)
        bad += check_invw(w);
    for (int k = 22; k < 31; k++) {
        bad += check_invw(1u << k);
        bad += check_invw((1u << k) + 1u);
        bad += check_invw((2u << k) - 1u);
        for (int i = 0; i < 200000; i++)
            bad += check_invw((1u << k) | (rnd32() & ((1u << k) - 1u)));
    }
    MR_CHECK(bad == 0);
}

/* ---------------- the perspective colour's quotient ------------------ */
static int check_frac24(uint32_t m, uint32_t q)
{
    mr_divisor v = mr_divisor_prep(q);
    uint32_t R = mr_recip56(v.dn), t = mr_frac24(m, q, v.s, R);
    uint64_t ref = ((uint64_t)m << 24) / q;
    if (t == ref && R == ((uint64_t)1 << 56) / v.dn)
        return 0;
    fprintf(stderr, "mr_frac24(%u, %u) = %u (R %u), not %llu\n", m, q, t, R,
            (unsigned long long)ref);
    return 1;
}

/* every m < q for q < 2^12, the ends of m's range for every q < 2^20 and
 * near the powers of two, random m < q of every length */
static void t_frac24(void)
{
    int bad = 0;
    for (uint32_t q = 1; q < 1u << 12; q++)
        for (uint32_t m = 0; m < q; m++)
            bad += check_frac24(m, q);
    for (uint32_t q = 1u << 12; q < 1u << 20; q++) {
        bad += check_frac24(0, q);
        bad += check_frac24(q - 1u, q);
        bad += check_frac24(q / 2u, q);
        bad += check_frac24((uint32_t)(rnd64() % q), q);
    }
    for (int k = 12; k < 31; k++) {
        uint32_t qs[3] = {1u << k, (1u << k) + 1u, (2u << k) - 1u};
        for (int j = 0; j < 3; j++) {
            bad += check_frac24(qs[j] - 1u, qs[j]);
            bad += check_frac24(qs[j] - 2u, qs[j]);
            bad += check_frac24(1, qs[j]);
        }
        for (int i = 0; i < 300000; i++) {
            uint32_t q = (1u << k) | (rnd32() & ((1u << k) - 1u));
            uint32_t m = i & 1 ? q - 1u - (rnd32() & 15u) % q : (uint32_t)(rnd64() % q);
            bad += check_frac24(m, q);
        }
    }
    MR_CHECK(bad == 0);
}

/* ---------------- mr_rsqrt64's root ---------------------------------- */
/* the reference: mr_ref_isqrt64 (mr_testref.h), the bit-by-bit root */
static int check_isqrt(uint64_t y)
{
    uint64_t r, rr, s = mr_isqrt64_norm(y, &r), sr = mr_ref_isqrt64(y, &rr);
    if (s == sr && r == rr)
        return 0;
    fprintf(stderr, "mr_isqrt64_norm(%llu) = %llu rem %llu, not %llu rem %llu\n",
            (unsigned long long)y, (unsigned long long)s, (unsigned long long)r,
            (unsigned long long)sr, (unsigned long long)rr);
    return 1;
}

/* the ends of the range, every remainder's extremes around s^2 (r = 0,
 * 1, 2 s - 1, 2 s) for s at the ends and at random, the high word at the
 * switch of Newton's tangent (2^31) and the squares of the high word's
 * root (the Karatsuba step's q = 0 and q = b cases), random y */
static void t_isqrt(void)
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
    for (uint32_t h = 0x7FFF0000u; h != 0x80010000u; h++)
        bad += check_isqrt(((uint64_t)h << 32) | rnd32());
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

/* mr_clz32 against the shifts, every bit length */
static void t_clz(void)
{
    int bad = 0;
    for (int k = 0; k < 32; k++)
        for (int i = 0; i < 1000; i++) {
            uint32_t x = (1u << k) | (rnd32() & ((1u << k) - 1u));
            bad += mr_clz32(x) != (unsigned)(31 - k);
        }
    MR_CHECK(bad == 0);
}

int main(void)
{
    MR_RUN(t_cases);
    MR_RUN(t_sdiv_cases);
    MR_RUN(t_clz);
    MR_RUN(t_digit);
    MR_RUN(t_sweep);
    MR_RUN(t_invw);
    MR_RUN(t_frac24);
    MR_RUN(t_isqrt);
    return mr_test_end("test_div");
}
