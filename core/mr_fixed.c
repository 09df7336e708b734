/*
 * mr_fixed.c - the number routines of mr_fixed.h. Integer only: 32- and
 * 64-bit multiplies, shifts and (a few) 64-bit divides. On Cortex-M0 the
 * 64-bit operations become libgcc integer helpers (__aeabi_lmul,
 * __aeabi_uldivmod, __clzdi2); no floating-point helper is referenced.
 *
 * Methods
 *   div/recip  64-bit numerator, round half away from zero, saturate.
 *   sqrt       bit-by-bit integer square root of x << 16, rounded.
 *   rsqrt      floor(sqrt(floor(2^50 / x))) = floor(2/sqrt(x/2^16)), then
 *              halved with rounding: exactly round(2^24 / sqrt(x)).
 *   rsqrt64    x normalized by an even shift into [2^62, 2^64), rounded
 *              integer square root (32 bits), one 64-bit divide.
 *   sin/cos    exact reduction of the Q16 degree angle modulo 360 (integer
 *              remainder), quadrant and octant folding, then the Taylor
 *              polynomials (to x^13 / x^14) evaluated by Horner in Q63
 *              unsigned with a 64x64->high-64 multiply. Truncation error
 *              < 1e-12 on [0, pi/4]; the result error is the final Q30
 *              rounding, <= 0.5 LSB (4.7e-10).
 *   pow        2^(e * log2 x). log2: 64-entry table of reciprocals r_i and
 *              of -log2(r_i) (Q32), x * r_i = 1 + t with |t| < 2^-7, then
 *              log2(1 + t) from t - t^2/2 + t^3/3 (error < 2e-9). exp2:
 *              64-entry table of 2^(-j/64) (Q31) times 1 - u + u^2/2 - u^3/6
 *              (u < ln2/64). Result rounded to Q16.
 */
#include "mr_fixed.h"
#include "mr_internal.h"

/* ---------------------------------------------------------------- */
/* helpers                                                            */
/* ---------------------------------------------------------------- */

/* round(num / den) for den != 0, half away from zero, saturated to int32. */
static int32_t mr_div_round64(int64_t num, int64_t den)
{
    int neg = (num < 0) != (den < 0);
    uint64_t un = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
    uint64_t ud = den < 0 ? 0u - (uint64_t)den : (uint64_t)den;
    uint64_t q = (un + (ud >> 1)) / ud;
    if (neg)
        return q >= 0x80000000u ? INT32_MIN : -(int32_t)q;
    return q > 0x7FFFFFFFu ? INT32_MAX : (int32_t)q;
}

/* floor(sqrt(n)); *rem = n - result^2. */
static uint64_t mr_isqrt64(uint64_t n, uint64_t *rem)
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
    if (rem)
        *rem = n;
    return res;
}

static int mr_clz64(uint64_t x)
{
    if (x == 0)
        return 64;
#if MR_HW_DIV32
    /* CLZ of a 32-bit half (mr_internal.h) */
    if ((x >> 32) != 0)
        return (int)mr_clz32((uint32_t)(x >> 32));
    return 32 + (int)mr_clz32((uint32_t)x);
#elif MR_LANES64 && defined(__GNUC__)
    /* 64-bit hosts: one instruction, the same count for x != 0 */
    return __builtin_clzll(x);
#else
    int n = 0;
    if ((x >> 32) == 0) { n += 32; x <<= 32; }
    if ((x >> 48) == 0) { n += 16; x <<= 16; }
    if ((x >> 56) == 0) { n += 8; x <<= 8; }
    if ((x >> 60) == 0) { n += 4; x <<= 4; }
    if ((x >> 62) == 0) { n += 2; x <<= 2; }
    if ((x >> 63) == 0) { n += 1; }
    return n;
#endif
}

/* ---------------------------------------------------------------- */
/* division, roots                                                    */
/* ---------------------------------------------------------------- */

mr_q16_t mr_div_q16(mr_q16_t a, mr_q16_t b)
{
    if (b == 0)
        return a > 0 ? MR_Q16_MAX : a < 0 ? -MR_Q16_MAX : 0;
    return mr_div_round64((int64_t)a * 65536, b);
}

mr_q16_t mr_recip_q16(mr_q16_t x)
{
    return mr_div_q16(MR_Q16_ONE, x);
}

mr_q16_t mr_sqrt_q16(mr_q16_t x)
{
    uint64_t rem, r;
    if (x <= 0)
        return 0;
    r = mr_isqrt64((uint64_t)x << 16, &rem);
    if (rem > r) /* n >= r^2 + r + 1 > (r + 1/2)^2 */
        r++;
    return (mr_q16_t)r;
}

mr_q16_t mr_rsqrt_q16(mr_q16_t x)
{
    uint64_t k;
    if (x <= 0)
        return MR_Q16_MAX;
    /* k = floor(2 * 2^24 / sqrt(x)); round(2^24 / sqrt(x)) = (k + 1) / 2 */
    k = mr_isqrt64(((uint64_t)1 << 50) / (uint32_t)x, 0);
    return (mr_q16_t)((k + 1) >> 1);
}

mr_q30_t mr_rsqrt64(uint64_t x, int *shift)
{
    uint64_t y, sq, rem;
    int s;
    if (x == 0) {
        *shift = 0;
        return 0;
    }
    s = mr_clz64(x) >> 1;
    y = x << (2 * s);              /* [2^62, 2^64) */
#if MR_HW_DIV32
    sq = mr_isqrt64_norm(y, &rem); /* the same root on the 32-bit divide */
#elif MR_LANES64 && !MR_SOFT_DIV
    /* 64-bit hosts (a 64-bit divide is one instruction): mr_isqrt64's
     * floor(sqrt(y)) = q by Newton's steps r' = floor((r + floor(y / r)) / 2)
     * from r0 >= q. r' = floor((r + y / r) / 2) >= floor(sqrt(y)) = q (r
     * integer; AM-GM), and r > q gives r > sqrt(y), y / r < r, r' < r:
     * the steps decrease while r > q and the first r' >= r leaves r = q.
     * r0 = floor((floor(y / c) + c) / 2) + 1 > (y / c - 1 + c - 1) / 2 + 1
     * = (y / c + c) / 2 >= sqrt(y) (AM-GM of y / c and c; c ~ 2^31.5
     * keeps r0 within 7 % of sqrt(y)). Bounds: 2^31 <= q <= r <= r0 < 2^33 and y / r <=
     * 2^33, no wrap; rem = y - q^2 in [0, 2q], exact in uint64, as
     * mr_isqrt64's. About 4 steps instead of 32 rounds. */
    {
        const uint64_t c = 3037000500u; /* ~2^31.5 */
        uint64_t r = ((y / c + c) >> 1) + 1u, r1;
        while ((r1 = (r + y / r) >> 1) < r)
            r = r1;
        sq = r;
        rem = y - r * r;
    }
#elif MR_SOFT_DIV
    sq = mr_isqrt64_soft(y, &rem); /* the same root, 32-bit steps */
#else
    sq = mr_isqrt64(y, &rem);      /* [2^31, 2^32) */
#endif
    if (rem > sq)
        sq++;
    /* 1/sqrt(x) = 2^s / sqrt(y) = (2^61 / sqrt(y)) * 2^(s - 61) */
    *shift = s - 31;
#if MR_HW_DIV32
    /* sq in [2^31, 2^32] (normalized); the quotient < 2^31: two digits
     * (mr_udiv64_norm), or the shift for sq = 2^32 */
    uint64_t n = ((uint64_t)1 << 61) + (sq >> 1);
    uint32_t r;
    if (sq > 0xFFFFFFFFu)
        return (mr_q30_t)(n >> 32);
    return (mr_q30_t)mr_udiv64_norm((uint32_t)sq, 0, n, &r);
#elif MR_SOFT_DIV
    /* the same quotient by mr_rsqrt_quot_soft (sq in [2^31, 2^32)), or
     * the shift for sq = 2^32, instead of libgcc's 64-bit division */
    if (sq > 0xFFFFFFFFu)
        return (mr_q30_t)((((uint64_t)1 << 61) + (sq >> 1)) >> 32);
    return (mr_q30_t)mr_rsqrt_quot_soft((uint32_t)sq);
#else
    return (mr_q30_t)((((uint64_t)1 << 61) + (sq >> 1)) / sq);
#endif
}

/* ---------------------------------------------------------------- */
/* sin / cos                                                          */
/* ---------------------------------------------------------------- */

/* floor(a * b / 2^63) for a, b <= 2^63 (the products of 32-bit halves
 * by mr_umul64 where products are 32-bit only: inline instead of
 * __aeabi_lmul calls) */
static uint64_t mr_mulq63(uint64_t a, uint64_t b)
{
    uint64_t al = (uint32_t)a, ah = a >> 32, bl = (uint32_t)b, bh = b >> 32;
#if MR_MUL32_ONLY
    uint64_t ll = mr_umul64((uint32_t)al, (uint32_t)bl);
    uint64_t m1 = mr_umul64((uint32_t)ah, (uint32_t)bl);
    uint64_t m2 = mr_umul64((uint32_t)al, (uint32_t)bh);
    uint64_t hh = mr_umul64((uint32_t)ah, (uint32_t)bh);
#else
    uint64_t ll = al * bl, m1 = ah * bl, m2 = al * bh, hh = ah * bh;
#endif
    uint64_t t = (ll >> 32) + (uint32_t)m1 + (uint32_t)m2;
    uint64_t lo = (t << 32) | (uint32_t)ll;
    uint64_t hi = hh + (m1 >> 32) + (m2 >> 32) + (t >> 32);
    return (hi << 1) | (lo >> 63);
}

#define MR_DEG90_Q17 (90u << 17)
#define MR_DEG45_Q17 (45u << 17)
#define MR_DEG360_Q16 23592960 /* 360 << 16 */
/* pi / 180 * 2^46: a Q17 degree angle times this is radians in Q63. */
#define MR_K17 1228166276394ull
#define MR_ONE63 ((uint64_t)1 << 63)

/* 2^63 / k! */
static const uint64_t mr_inv_fact[15] = {
    0, 0, 0x4000000000000000ull, 0x1555555555555555ull,
    0x0555555555555555ull, 0x0111111111111111ull, 0x002D82D82D82D82Eull,
    0x0006806806806807ull, 0x0000D00D00D00D01ull, 0x0000171DE3A556C7ull,
    0x0000024FC9F6EF14ull, 0x00000035CC8ACFEBull, 0x000000047BB63BFEull,
    0x000000005849184Full, 0x00000000064E5D2Aull,
};

/* sin and cos in Q63 of a Q17 degree angle in [0, 45]. */
static void mr_sincos_oct(uint32_t a, uint64_t *s63, uint64_t *c63)
{
    uint64_t x = (uint64_t)a * MR_K17; /* radians, Q63, < 0.786 */
    uint64_t x2 = mr_mulq63(x, x);
    uint64_t s = mr_inv_fact[13], c = mr_inv_fact[14];
    int k;
    for (k = 11; k >= 3; k -= 2)
        s = mr_inv_fact[k] - mr_mulq63(x2, s);
    s = MR_ONE63 - mr_mulq63(x2, s);
    *s63 = mr_mulq63(x, s);
    for (k = 12; k >= 2; k -= 2)
        c = mr_inv_fact[k] - mr_mulq63(x2, c);
    *c63 = MR_ONE63 - mr_mulq63(x2, c);
}

/* sin, cos in Q62 of a Q17 degree angle in [0, 360). */
static void mr_sincos_q17(uint32_t a, int64_t *s62, int64_t *c62)
{
    uint64_t so, co;
    int64_t s, c;
    unsigned q = 0;
    while (a >= MR_DEG90_Q17) {
        a -= MR_DEG90_Q17;
        q++;
    }
    if (a <= MR_DEG45_Q17)
        mr_sincos_oct(a, &so, &co);
    else
        mr_sincos_oct(MR_DEG90_Q17 - a, &co, &so);
    s = (int64_t)((so + 1) >> 1);
    c = (int64_t)((co + 1) >> 1);
    switch (q) {
    case 0: *s62 = s; *c62 = c; break;
    case 1: *s62 = c; *c62 = -s; break;
    case 2: *s62 = -s; *c62 = -c; break;
    default: *s62 = -c; *c62 = s; break;
    }
}

static uint32_t mr_deg_reduce_q17(mr_q16_t deg)
{
    int32_t a = deg % MR_DEG360_Q16;
    if (a < 0)
        a += MR_DEG360_Q16;
    return (uint32_t)a * 2u;
}

static mr_q30_t mr_q62_to_q30(int64_t v)
{
    return (mr_q30_t)((v + ((int64_t)1 << 31)) >> 32);
}

mr_q30_t mr_sin_deg_q30(mr_q16_t deg)
{
    int64_t s, c;
    mr_sincos_q17(mr_deg_reduce_q17(deg), &s, &c);
    return mr_q62_to_q30(s);
}

mr_q30_t mr_cos_deg_q30(mr_q16_t deg)
{
    int64_t s, c;
    mr_sincos_q17(mr_deg_reduce_q17(deg), &s, &c);
    return mr_q62_to_q30(c);
}

/* ---------------------------------------------------------------- */
/* pow                                                                */
/* ---------------------------------------------------------------- */

/* Reciprocals r_i = round(2^16 / (1 + (i + 1/2) / 64)) and -log2(r_i / 2^16)
 * in Q32; 2^(-j/64) in Q31. */
static const uint16_t mr_log_inv[64] = {
    65028u, 64035u, 63072u, 62138u, 61231u, 60350u, 59494u, 58662u,
    57852u, 57065u, 56299u, 55554u, 54828u, 54120u, 53431u, 52759u,
    52103u, 51464u, 50840u, 50231u, 49637u, 49056u, 48489u, 47935u,
    47393u, 46864u, 46346u, 45839u, 45344u, 44859u, 44384u, 43919u,
    43464u, 43019u, 42582u, 42154u, 41734u, 41323u, 40920u, 40525u,
    40137u, 39756u, 39383u, 39017u, 38657u, 38304u, 37958u, 37617u,
    37283u, 36954u, 36631u, 36314u, 36003u, 35696u, 35395u, 35099u,
    34808u, 34521u, 34239u, 33962u, 33689u, 33421u, 33157u, 32897u,
};
static const uint32_t mr_log_tab[64] = {
    48217740u, 143567688u, 237459890u, 329904227u, 421015783u, 510816994u,
    599334516u, 686599321u, 772753887u, 857625340u, 941363731u, 1023906580u,
    1105416229u, 1185951200u, 1265342900u, 1343768138u, 1421295636u, 1497758290u,
    1573347839u, 1648020286u, 1721730829u, 1794686523u, 1866722149u, 1937924412u,
    2008385262u, 2077937485u, 2146808442u, 2214966385u, 2282242358u, 2348875353u,
    2414836462u, 2480096287u, 2544624964u, 2608392186u, 2671658243u, 2734253856u,
    2796300383u, 2857624813u, 2918350715u, 2978454313u, 3038065872u, 3097165390u,
    3155575212u, 3213429103u, 3270866445u, 3327708720u, 3383934473u, 3439851435u,
    3495114112u, 3550035655u, 3604433339u, 3658288938u, 3711584011u, 3764647076u,
    3817118018u, 3869154329u, 3920741205u, 3972043151u, 4022868465u, 4073201812u,
    4123211619u, 4172701255u, 4221841787u, 4270621683u,
};
static const uint32_t mr_exp_tab[64] = {
    2147483648u, 2124350982u, 2101467502u, 2078830522u, 2056437387u, 2034285470u,
    2012372174u, 1990694927u, 1969251188u, 1948038440u, 1927054196u, 1906295993u,
    1885761398u, 1865448001u, 1845353420u, 1825475297u, 1805811301u, 1786359126u,
    1767116489u, 1748081133u, 1729250827u, 1710623359u, 1692196547u, 1673968228u,
    1655936265u, 1638098541u, 1620452965u, 1602997467u, 1585730000u, 1568648537u,
    1551751076u, 1535035634u, 1518500250u, 1502142985u, 1485961921u, 1469955159u,
    1454120821u, 1438457051u, 1422962010u, 1407633882u, 1392470869u, 1377471191u,
    1362633090u, 1347954824u, 1333434672u, 1319070932u, 1304861917u, 1290805962u,
    1276901417u, 1263146652u, 1249540052u, 1236080024u, 1222764986u, 1209593378u,
    1196563654u, 1183674286u, 1170923762u, 1158310587u, 1145833280u, 1133490379u,
    1121280436u, 1109202018u, 1097253708u, 1085434106u,
};

#define MR_INVLN2_Q30 1549082005   /* 1 / ln 2 */
#define MR_LN2_Q32 2977044472u     /* ln 2 */

/* log2(x / 2^16) in Q32 for x in [1, 65535] (negative).
 * Every product has factors within 32 bits (mr_umul64_fit / mr_smul64_fit:
 * no 64 x 64 library call on Armv6-M): m < 2^32 and mr_log_inv < 2^16;
 * m / 2^31 is in [1 + i/64, 1 + (i+1)/64) and r_i / 2^16 within 2^-17 of
 * 1 / (1 + (i + 1/2) / 64), so |t| <= 2^32 (1/129 + 2^-16) < 2^25; then
 * |t2| < 2^18, |t3| < 2^11 (t3 21845 < 2^26), |s| < 2^26; MR_INVLN2_Q30
 * < 2^31. */
static int64_t mr_log2_q16(uint32_t x)
{
    int k = 31 - mr_clz64(x) + 32; /* msb position, 0..15 */
    uint32_t m = x << (31 - k);     /* [2^31, 2^32) */
    unsigned i = (m >> 25) & 63u;
    uint64_t p = mr_umul64_fit(m, mr_log_inv[i]); /* (1 + t) * 2^47 */
    int64_t t = ((int64_t)p - ((int64_t)1 << 47) + (1 << 14)) >> 15; /* Q32 */
    int64_t t2 = (mr_smul64_fit(t, t) + ((int64_t)1 << 31)) >> 32;
    int64_t t3 = (mr_smul64_fit(t2, t) + ((int64_t)1 << 31)) >> 32;
    int64_t s = t - (t2 >> 1) + (mr_smul32_fit(t3, 21845) >> 16);
    int64_t l = (mr_smul64_fit(s, MR_INVLN2_Q30) + (1 << 29)) >> 30;
    return l + (int64_t)mr_log_tab[i] + (int64_t)(k - 16) * ((int64_t)1 << 32);
}

mr_q16_t mr_pow_unit_q16(mr_q16_t x, mr_q16_t e)
{
    int64_t n;
    uint64_t f, g, u, u2, u3, d, prod;
    unsigned i, j;
    if (e <= 0 || x >= MR_Q16_ONE)
        return MR_Q16_ONE;
    if (x <= 0)
        return 0;
    if (e > MR_Q16_INT(128))
        e = MR_Q16_INT(128);
    /* n = -e * log2(x) in Q48, >= 0 */
#if MR_MUL32_ONLY
    {
        /* e L with L = log2 in [-2^36, 0] as Lh 2^32 + Ll (Lh = floor(L /
         * 2^32) in [-16, 0], Ll in [0, 2^32)): e Lh fits int32 (e <= 2^23),
         * and the sum mod 2^64 is the exact product (|e L| <= 2^59) */
        int64_t L = mr_log2_q16((uint32_t)x);
        int32_t Lh = (int32_t)(L >> 32);
        uint64_t el = ((uint64_t)(int64_t)(e * Lh) << 32) + mr_umul64((uint32_t)e, (uint32_t)L);
        n = -(int64_t)el;
    }
#else
    n = -((int64_t)e * mr_log2_q16((uint32_t)x));
#endif
    if (n < 0)
        n = 0;
    if (n >= (int64_t)17 << 48) /* x^e <= 2^-17: rounds to 0 */
        return 0;
    i = (unsigned)(n >> 48);
    f = (uint64_t)n & (((uint64_t)1 << 48) - 1);
    j = (unsigned)(f >> 42);
    g = (f & (((uint64_t)1 << 42) - 1)) >> 16;   /* Q32, < 2^-6: g < 2^26 */
    /* factors within 32 bits from here on: u < 2^26, u2 < 2^20, u3 < 2^14 */
    u = (mr_umul64_fit(g, MR_LN2_Q32) + ((uint64_t)1 << 31)) >> 32; /* g ln2, Q32 */
    u2 = mr_umul64_fit(u, u) >> 32;
    u3 = mr_umul64_fit(u2, u) >> 32;
    /* e^-u = 1 - u + u^2/2 - u^3/6, Q32, as 2^32 - d with d in [0, 2^26)
     * (u2 / 2 <= u, u3 10923 < 2^28); d = 0 only for u = 0 */
    d = u - (u2 >> 1) + (mr_umul32_fit(u3, 10923u) >> 16);
    /* exp_tab[j] (2^32 - d), Q63, exact mod 2^64 (the value is positive) */
    prod = ((uint64_t)mr_exp_tab[j] << 32) - mr_umul64_fit(mr_exp_tab[j], d);
    return (mr_q16_t)((prod + ((uint64_t)1 << (46 + i))) >> (47 + i));
}
