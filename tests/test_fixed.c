/*
 * test_fixed.c - the number routines of mr_fixed.c against a long double
 * reference over their whole input ranges (dense sweeps + random values).
 * Prints the measured maximum error of each routine.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "mr_fixed.h"
#include "mr_test.h"

/* xorshift64* - deterministic random numbers */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rnd64(void) { return mr_test_xorshift64s(&rng_state); }
static int32_t rnd32(void) { return (int32_t)(uint32_t)(rnd64() >> 32); }
/* random int32 with a random magnitude (log-uniform-ish) */
static int32_t rnd32_mag(void)
{
    int sh = (int)(rnd64() % 32);
    return rnd32() >> sh;
}

static const long double PI_L = 3.14159265358979323846264338327950288L;

/* ------------------------------------------------------------------ */
/* exact cases                                                          */
/* ------------------------------------------------------------------ */
typedef struct {
    const char *name;
    int32_t got, want;
} exact_case;

static void t_exact(void)
{
    const exact_case cases[] = {
        { "div 1/2", mr_div_q16(MR_Q16_ONE, 2 * MR_Q16_ONE), MR_Q16(0.5) },
        { "div -3/2", mr_div_q16(-3 * MR_Q16_ONE, 2 * MR_Q16_ONE), MR_Q16(-1.5) },
        { "div x/0 pos", mr_div_q16(5, 0), MR_Q16_MAX },
        { "div x/0 neg", mr_div_q16(-5, 0), -MR_Q16_MAX },
        { "div 0/0", mr_div_q16(0, 0), 0 },
        { "div saturate +", mr_div_q16(MR_Q16_INT(30000), 1), MR_Q16_MAX },
        { "div saturate -", mr_div_q16(MR_Q16_INT(30000), -1), MR_Q16_MIN },
        { "div 1 lsb /2 rounds away", mr_div_q16(1, 2 * MR_Q16_ONE), 1 },
        { "div -1 lsb /2 rounds away", mr_div_q16(-1, 2 * MR_Q16_ONE), -1 },
        { "recip 4", mr_recip_q16(MR_Q16_INT(4)), MR_Q16(0.25) },
        { "recip 0", mr_recip_q16(0), MR_Q16_MAX },
        { "sqrt 4", mr_sqrt_q16(MR_Q16_INT(4)), MR_Q16_INT(2) },
        { "sqrt 2", mr_sqrt_q16(MR_Q16_INT(2)), 92682 },
        { "sqrt neg", mr_sqrt_q16(-1), 0 },
        { "sqrt max", mr_sqrt_q16(MR_Q16_MAX), 11863283 },
        { "rsqrt 4", mr_rsqrt_q16(MR_Q16_INT(4)), MR_Q16(0.5) },
        { "rsqrt 1 lsb", mr_rsqrt_q16(1), 1 << 24 },
        { "rsqrt 0", mr_rsqrt_q16(0), MR_Q16_MAX },
        { "rsqrt neg", mr_rsqrt_q16(-7), MR_Q16_MAX },
        { "sin 0", mr_sin_deg_q30(0), 0 },
        { "sin 30", mr_sin_deg_q30(MR_Q16_INT(30)), MR_Q30(0.5) },
        { "sin 90", mr_sin_deg_q30(MR_Q16_INT(90)), MR_Q30_ONE },
        { "sin 180", mr_sin_deg_q30(MR_Q16_INT(180)), 0 },
        { "sin 270", mr_sin_deg_q30(MR_Q16_INT(270)), -MR_Q30_ONE },
        { "sin -90", mr_sin_deg_q30(MR_Q16_INT(-90)), -MR_Q30_ONE },
        { "sin 450", mr_sin_deg_q30(MR_Q16_INT(450)), MR_Q30_ONE },
        { "cos 0", mr_cos_deg_q30(0), MR_Q30_ONE },
        { "cos 60", mr_cos_deg_q30(MR_Q16_INT(60)), MR_Q30(0.5) },
        { "cos 90", mr_cos_deg_q30(MR_Q16_INT(90)), 0 },
        { "cos 180", mr_cos_deg_q30(MR_Q16_INT(180)), -MR_Q30_ONE },
        { "cos -360", mr_cos_deg_q30(MR_Q16_INT(-360)), MR_Q30_ONE },
        { "cos min int", mr_cos_deg_q30(MR_Q16_MIN),
          mr_cos_deg_q30((int32_t)(-(int64_t)2147483648LL % 23592960)) },
        { "pow 0^0", mr_pow_unit_q16(0, 0), MR_Q16_ONE },
        { "pow 0^1", mr_pow_unit_q16(0, MR_Q16_ONE), 0 },
        { "pow 1^128", mr_pow_unit_q16(MR_Q16_ONE, MR_Q16_INT(128)), MR_Q16_ONE },
        { "pow x^0", mr_pow_unit_q16(MR_Q16(0.3), 0), MR_Q16_ONE },
        { "pow x^1", mr_pow_unit_q16(MR_Q16(0.3), MR_Q16_ONE), MR_Q16(0.3) },
        { "pow 0.5^2", mr_pow_unit_q16(MR_Q16(0.5), MR_Q16_INT(2)), MR_Q16(0.25) },
        { "pow 0.25^0.5", mr_pow_unit_q16(MR_Q16(0.25), MR_Q16(0.5)), MR_Q16(0.5) },
        { "pow 0.5^16", mr_pow_unit_q16(MR_Q16(0.5), MR_Q16_INT(16)), 1 },
        { "pow 0.5^18", mr_pow_unit_q16(MR_Q16(0.5), MR_Q16_INT(18)), 0 },
    };
    unsigned i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (cases[i].got != cases[i].want)
            fprintf(stderr, "  %s: got %ld want %ld\n", cases[i].name,
                    (long)cases[i].got, (long)cases[i].want);
        mr_test_case(cases[i].name, cases[i].got == cases[i].want);
    }
}

/* ------------------------------------------------------------------ */
/* div / recip                                                          */
/* ------------------------------------------------------------------ */
static long double div_err(int32_t a, int32_t b, int32_t r, int *bad)
{
    long double q = (long double)a * 65536.0L / (long double)b;
    long double e;
    if (q >= 2147483647.5L) {
        *bad |= r != MR_Q16_MAX;
        return 0;
    }
    if (q <= -2147483648.5L) {
        *bad |= r != MR_Q16_MIN;
        return 0;
    }
    e = fabsl((long double)r - q);
    *bad |= e > 0.5L + 1e-9L;
    return e;
}

static void t_div(void)
{
    long double maxe = 0, e;
    int bad = 0;
    long i;
    int32_t a, b;
    for (a = -300; a <= 300; a++)
        for (b = -300; b <= 300; b++) {
            if (b == 0)
                continue;
            e = div_err(a, b, mr_div_q16(a, b), &bad);
            if (e > maxe) maxe = e;
        }
    for (i = 0; i < 4000000; i++) {
        a = (i & 1) ? rnd32() : rnd32_mag();
        b = (i & 2) ? rnd32() : rnd32_mag();
        if (b == 0)
            continue;
        e = div_err(a, b, mr_div_q16(a, b), &bad);
        if (e > maxe) maxe = e;
    }
    printf("  mr_div_q16: max error %.4Lf LSB (bound 0.5)\n", maxe);
    MR_CHECK(!bad);
}

static void t_recip(void)
{
    long double maxe = 0, e;
    int bad = 0;
    int64_t x;
    long i;
    for (x = -(1 << 21); x <= (1 << 21); x++) {
        if (x == 0)
            continue;
        e = div_err(MR_Q16_ONE, (int32_t)x, mr_recip_q16((int32_t)x), &bad);
        if (e > maxe) maxe = e;
    }
    for (x = INT32_MIN; x <= INT32_MAX; x += 997) {
        if (x == 0)
            continue;
        e = div_err(MR_Q16_ONE, (int32_t)x, mr_recip_q16((int32_t)x), &bad);
        if (e > maxe) maxe = e;
    }
    for (i = 0; i < 1000000; i++) {
        int32_t v = rnd32_mag();
        if (v == 0)
            continue;
        e = div_err(MR_Q16_ONE, v, mr_recip_q16(v), &bad);
        if (e > maxe) maxe = e;
    }
    printf("  mr_recip_q16: max error %.4Lf LSB (bound 0.5)\n", maxe);
    MR_CHECK(!bad);
}

/* ------------------------------------------------------------------ */
/* sqrt / rsqrt                                                         */
/* ------------------------------------------------------------------ */
static void t_sqrt(void)
{
    long double maxe = 0, e;
    int64_t x;
    long i;
    int bad = 0;
    for (x = 0; x <= INT32_MAX; x += (x < (1 << 22)) ? 1 : 331) {
        e = fabsl((long double)mr_sqrt_q16((int32_t)x) - sqrtl((long double)x * 65536.0L));
        if (e > maxe) maxe = e;
    }
    for (x = INT32_MAX - 100000; x <= INT32_MAX; x++) {
        e = fabsl((long double)mr_sqrt_q16((int32_t)x) - sqrtl((long double)x * 65536.0L));
        if (e > maxe) maxe = e;
    }
    for (i = 0; i < 2000000; i++) {
        int32_t v = rnd32_mag();
        if (v < 0) {
            bad |= mr_sqrt_q16(v) != 0;
            continue;
        }
        e = fabsl((long double)mr_sqrt_q16(v) - sqrtl((long double)v * 65536.0L));
        if (e > maxe) maxe = e;
    }
    printf("  mr_sqrt_q16: max error %.4Lf LSB (bound 0.5)\n", maxe);
    MR_CHECK(!bad);
    MR_CHECK(maxe <= 0.5L + 1e-9L);
}

static void t_rsqrt(void)
{
    long double maxe = 0, e;
    int64_t x;
    long i;
    for (x = 1; x <= INT32_MAX; x += (x < (1 << 22)) ? 1 : 331) {
        e = fabsl((long double)mr_rsqrt_q16((int32_t)x) - 16777216.0L / sqrtl((long double)x));
        if (e > maxe) maxe = e;
    }
    for (i = 0; i < 2000000; i++) {
        int32_t v = rnd32_mag() & INT32_MAX;
        if (v == 0)
            continue;
        e = fabsl((long double)mr_rsqrt_q16(v) - 16777216.0L / sqrtl((long double)v));
        if (e > maxe) maxe = e;
    }
    printf("  mr_rsqrt_q16: max error %.4Lf LSB (bound 0.5)\n", maxe);
    MR_CHECK(maxe <= 0.5L + 1e-9L);
}

static long double rsqrt64_err(uint64_t x, int *bad)
{
    int sh;
    mr_q30_t r = mr_rsqrt64(x, &sh);
    long double ref = 1.0L / sqrtl((long double)x) / ldexpl(1.0L, sh - 30);
    if (r < (1 << 29) || r > (1 << 30))
        *bad = 1; /* mantissa must be in [0.5, 1] */
    return fabsl((long double)r - ref);
}

static void t_rsqrt64(void)
{
    long double maxe = 0, e;
    uint64_t x;
    long i;
    int bad = 0, sh = 99;
    MR_CHECK(mr_rsqrt64(0, &sh) == 0 && sh == 0);
    for (x = 1; x <= (1u << 22); x++) {
        e = rsqrt64_err(x, &bad);
        if (e > maxe) maxe = e;
    }
    for (i = 0; i < 4000000; i++) {
        x = rnd64() >> (rnd64() % 64);
        if (x == 0)
            continue;
        e = rsqrt64_err(x, &bad);
        if (e > maxe) maxe = e;
    }
    e = rsqrt64_err(UINT64_MAX, &bad);
    if (e > maxe) maxe = e;
    printf("  mr_rsqrt64: max mantissa error %.4Lf LSB of Q30 (rel %.3Le, bound 1 LSB)\n",
           maxe, maxe / 536870912.0L);
    MR_CHECK(!bad);
    MR_CHECK(maxe <= 1.0L);
}

/* ------------------------------------------------------------------ */
/* sin / cos                                                            */
/* ------------------------------------------------------------------ */
static void trig_err(int32_t deg, long double *maxs, long double *maxc)
{
    /* double sin/cos (error ~1e-16) of the exactly reduced angle */
    int64_t red = (int64_t)deg % 23592960;
    double rad;
    long double es, ec;
    if (red < 0)
        red += 23592960;
    rad = (double)red / 65536.0 * (double)PI_L / 180.0;
    es = fabsl((long double)mr_sin_deg_q30(deg) / 1073741824.0L - (long double)sin(rad));
    ec = fabsl((long double)mr_cos_deg_q30(deg) / 1073741824.0L - (long double)cos(rad));
    if (es > *maxs) *maxs = es;
    if (ec > *maxc) *maxc = ec;
}

static void t_trig(void)
{
    long double ms = 0, mc = 0;
    int32_t d;
    long i;
    /* every representable angle of one period (the reduction is exact) */
    for (d = 0; d < 23592960; d++)
        trig_err(d, &ms, &mc);
    /* the reduction over the whole int32 range */
    for (i = 0; i < 2000000; i++)
        trig_err(rnd32(), &ms, &mc);
    for (d = -1000; d <= 1000; d++) {
        trig_err(INT32_MIN + 1000 + d, &ms, &mc);
        trig_err(INT32_MAX - 1000 + d, &ms, &mc);
        trig_err(d, &ms, &mc);
    }
    printf("  mr_sin_deg_q30: max error %.3Le (%.3Lf LSB), mr_cos_deg_q30: %.3Le (%.3Lf LSB); bound 2e-9\n",
           ms, ms * 1073741824.0L, mc, mc * 1073741824.0L);
    MR_CHECK(ms <= 2e-9L);
    MR_CHECK(mc <= 2e-9L);
}

/* ------------------------------------------------------------------ */
/* pow                                                                  */
/* ------------------------------------------------------------------ */
#define POW_BOUND 1.0L /* LSB of Q16 */
static long double pow_err(int32_t x, int32_t e)
{
    double ref = pow((double)x / 65536.0, (double)e / 65536.0);
    return fabsl((long double)mr_pow_unit_q16(x, e) - (long double)ref * 65536.0L);
}

static void t_pow(void)
{
    long double maxe = 0, e;
    int32_t x, ex;
    long i;
    int bad_range = 0;
    /* every x, exponents in steps of 1/4 */
    for (x = 0; x <= MR_Q16_ONE; x++)
        for (ex = 0; ex <= MR_Q16_INT(128); ex += 16384) {
            e = pow_err(x, ex);
            if (e > maxe) maxe = e;
        }
    /* every exponent for x near 1 (where e * log2(x) is most sensitive)
     * and a few others */
    {
        static const int32_t xs[] = { 65535, 65534, 65500, 65000, 60000,
                                      49152, 32768, 1000, 1 };
        unsigned k;
        for (k = 0; k < sizeof xs / sizeof xs[0]; k++)
            for (ex = 0; ex <= MR_Q16_INT(128); ex++) {
                e = pow_err(xs[k], ex);
                if (e > maxe) maxe = e;
            }
    }
    for (i = 0; i < 8000000; i++) {
        x = (int32_t)(rnd64() % 65537u);
        ex = (int32_t)(rnd64() % (uint64_t)(MR_Q16_INT(128) + 1));
        if (i & 1) /* bias towards x near 1 and small exponents */
            x = 65536 - (x >> (int)(rnd64() % 16));
        if (i & 2)
            ex >>= (int)(rnd64() % 16);
        e = pow_err(x, ex);
        if (e > maxe) maxe = e;
        {
            int32_t r = mr_pow_unit_q16(x, ex);
            bad_range |= r < 0 || r > MR_Q16_ONE;
        }
    }
    printf("  mr_pow_unit_q16: max error %.4Lf LSB of Q16 (%.3Le; colour %.5f/255), bound %.1Lf LSB\n",
           maxe, maxe / 65536.0L, (double)(maxe / 65536.0L * 255.0L), POW_BOUND);
    MR_CHECK(!bad_range);
    MR_CHECK(maxe <= POW_BOUND);
}

int main(void)
{
    MR_RUN(t_exact);
    MR_RUN(t_div);
    MR_RUN(t_recip);
    MR_RUN(t_sqrt);
    MR_RUN(t_rsqrt);
    MR_RUN(t_rsqrt64);
    MR_RUN(t_trig);
    MR_RUN(t_pow);
    return mr_test_end("test_fixed");
}
