/*
 * mr_softdiv.c - the division routines of targets without a hardware
 * divide (MR_SOFT_DIV, mr_internal.h: Armv6-M): the reciprocal table of
 * mr_divisor_of, mr_udiv64_32 and, in Thumb-1 assembly (MR_ASM_T1), the
 * perspective colours mr_persp_rgb_t1. Empty elsewhere; tests/test_softdiv.c
 * includes it with MR_SOFT_DIV forced on to check it on the host.
 */
#include "mr_internal.h"

#if MR_SOFT_DIV
/* The divisor reciprocals of mr_divisor_of (mr_internal.h):
 * mr_rcp_tab[i] = floor(2^24 / (257 + i)). */
const uint16_t mr_rcp_tab[256] = {
    65280, 65027, 64776, 64527, 64280, 64035, 63791, 63550, 63310, 63072, 62836, 62601,
    62368, 62137, 61908, 61680, 61455, 61230, 61008, 60787, 60567, 60349, 60133, 59918,
    59705, 59493, 59283, 59074, 58867, 58661, 58457, 58254, 58052, 57852, 57653, 57456,
    57260, 57065, 56871, 56679, 56488, 56299, 56111, 55924, 55738, 55553, 55370, 55188,
    55007, 54827, 54648, 54471, 54295, 54120, 53946, 53773, 53601, 53430, 53261, 53092,
    52924, 52758, 52593, 52428, 52265, 52103, 51941, 51781, 51622, 51463, 51306, 51150,
    50994, 50840, 50686, 50533, 50382, 50231, 50081, 49932, 49784, 49636, 49490, 49344,
    49200, 49056, 48913, 48770, 48629, 48489, 48349, 48210, 48072, 47934, 47798, 47662,
    47527, 47393, 47259, 47127, 46995, 46863, 46733, 46603, 46474, 46345, 46218, 46091,
    45964, 45839, 45714, 45590, 45466, 45343, 45221, 45100, 44979, 44858, 44739, 44620,
    44501, 44384, 44267, 44150, 44034, 43919, 43804, 43690, 43577, 43464, 43351, 43240,
    43129, 43018, 42908, 42799, 42690, 42581, 42473, 42366, 42259, 42153, 42048, 41943,
    41838, 41734, 41630, 41527, 41425, 41323, 41221, 41120, 41020, 40920, 40820, 40721,
    40622, 40524, 40427, 40329, 40233, 40136, 40041, 39945, 39850, 39756, 39662, 39568,
    39475, 39383, 39290, 39199, 39107, 39016, 38926, 38836, 38746, 38657, 38568, 38479,
    38391, 38304, 38216, 38130, 38043, 37957, 37871, 37786, 37701, 37617, 37532, 37449,
    37365, 37282, 37200, 37117, 37035, 36954, 36873, 36792, 36711, 36631, 36551, 36472,
    36393, 36314, 36235, 36157, 36080, 36002, 35925, 35848, 35772, 35696, 35620, 35544,
    35469, 35394, 35320, 35246, 35172, 35098, 35025, 34952, 34879, 34807, 34735, 34663,
    34592, 34521, 34450, 34379, 34309, 34239, 34169, 34100, 34030, 33961, 33893, 33825,
    33756, 33689, 33621, 33554, 33487, 33420, 33354, 33288, 33222, 33156, 33091, 33026,
    32961, 32896, 32832, 32768};

/* d < 2^31: mr_udiv64_by. d >= 2^31: restoring division, one quotient bit
 * per step: (h:l) shifts left as one 64-bit value and the quotient bits
 * enter l from the bottom; the remainder h stays below d, so (carry:h) <
 * 2 d and h - d is exact modulo 2^32. */
uint32_t mr_udiv64_32(uint64_t n, uint32_t d, uint32_t *rem)
{
    if (d < 0x80000000u) {
        mr_divisor v = mr_divisor_of(d);
        return mr_udiv64_by(&v, n, rem);
    }
    uint32_t h = (uint32_t)(n >> 32), l = (uint32_t)n;
    for (int i = 0; i < 32; i++) {
        uint32_t c = h >> 31;
        h = (h << 1) | (l >> 31);
        l <<= 1;
        if (c || h >= d) {
            h -= d;
            l |= 1u;
        }
    }
    *rem = h;
    return l;
}
#endif

#if MR_SOFT_DIV && MR_ASM_T1
/* mr_persp_rgb_t1 (mr_internal.h), AAPCS: r0 = c, r1 = q, r2 = cq0,
 * r3 = cq1, [sp] = cq2. The same integers as persp_rgb's C code
 * (mr_raster.c) of max(q, 1) (q < 1 only reaches the other q's path,
 * which clamps it), step by step:
 *   q prepared as mr_divisor_of(q): dn = q 2^s in [2^30, 2^31) (r4), R
 *   (r6); the common q in [2^29, 2^30) by one shift (s = 1, as the C
 *   code), q in [2^28, 2^29) by a shift by 2 (mr_divisor_of's steps end
 *   there with s = 2), the others by mr_divisor_of's five steps; R = x +
 *   ((x (e >> 8)) >> 23) with x = mr_rcp_tab[(dn >> 22) & 255] (dn >> 22
 *   is in [256, 512): the table address less 512 bytes, indexed by
 *   2 (dn >> 22)), D = (dn >> 15) + 1, e = 2^31 - D x in [0, 2^24):
 *   -(D x) mod 2^32 = 2^31 + e, so e >> 8 = ((-(D x)) << 1) >> 9;
 *   per channel (persp_col): m = |cq|, m >= q clamps (0 for cq < 0, else
 *   2^24 - 1), otherwise d = frac24's two 12-bit digits of m 2^s by dn
 *   (mr_div_digit: est = ((r >> 15) R) >> 19, r = (r << 12) - est dn in
 *   [0, 2 dn), one compare-subtract; the second digit's correction is
 *   the carry of r >= dn added with the digit to the first digit's
 *   d1 2^12: est + carry is the exact digit, below 2^12, so the sum is
 *   d1 2^12 | digit), then cq >= 0: d + 2^15, 2^24 - 1 when bit 24 is
 *   set; cq < 0: 2^15 - d, 0 when that borrows (d > 2^15).
 * The fast channels (s = 1 and s = 2, the constant s in the shifts):
 *   0 <= cq < T = q - floor(q / 2^9) by one unsigned compare (q < 2^31: a
 *   negative cq is at least 2^31 as unsigned). T = ceil(q (1 - 2^-9)) is
 *   the least integer with 2^9 T >= (2^9 - 1) q, so m < T gives 2^9 m <
 *   (2^9 - 1) q, d <= m 2^24 / q < 2^24 - 2^15: m < q and d + 2^15 <
 *   2^24, neither clamp applies and the colour is d + 2^15. The first
 *   digit's estimate from m directly: (m 2^s) >> 15 = m >> (15 - s) and
 *   (m 2^s) 2^12 = m 2^(12 + s) mod 2^32 (m 2^s < dn < 2^31); d1 2^12
 *   taken before the product (est 2^12, plus 2^12 = r5 with the
 *   correction). Any other cq (and every cq of another s) by .Lpt1_gen:
 *   the general channel with s in r5 and q = dn >> s.
 * T in ip, on the fast paths 4096 in r5 and 2^15 in r1, cq1 in the
 * pushed r3 slot; r0-r7, ip and lr are the only registers used (r1-r3
 * and ip are caller-saved, r4-r7 restored, lr popped into pc).
 * Checked against the 64-bit C expression on the Cortex-M0 (every
 * dn >> 15 at every shift, every q < 2^20, random q, in particular in
 * [2^28, 2^30), edge and random cq, cq at T - 1, T, T + 1) by make
 * t1-persp-check (tests/targets/persp_t1.c). */
/* one 12-bit digit of the partial remainder r2 (r5 = s): est = ((r2 >>
 * 15) R) >> 19 in r7, r2 = (r2 << 12) - est dn, compared with dn */
#define MR_PT1_DIGIT_EST                                                       \
    "lsrs  r7, r2, #15\n\t"                                                    \
    "muls  r7, r6, r7\n\t"                                                     \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "mov   r1, r7\n\t"                                                         \
    "muls  r1, r4, r1\n\t"                                                     \
    "lsls  r2, r2, #12\n\t"                                                    \
    "subs  r2, r2, r1\n\t"                                                     \
    "cmp   r2, r4\n\t"
#define MR_PT1_DIGITS(k)                                                       \
    "lsls  r2, r2, r5\n\t" MR_PT1_DIGIT_EST                                    \
    "blo   .Lpt1_d1_" k "\n\t"                                                 \
    "subs  r2, r2, r4\n\t"                                                     \
    "adds  r7, r7, #1\n"                                                       \
    ".Lpt1_d1_" k ":\n\t"                                                      \
    "lsls  r3, r7, #12\n\t" MR_PT1_DIGIT_EST                                   \
    "adcs  r3, r3, r7\n\t"
/* fast channel k of shift s (labels ks), cq in r2, the colour stored to
 * c[k] (offset off); ip = T, r5 = 4096, r1 = 2^15 (MR_PT1_FAST_DIGITS) */
#define MR_PT1_FAST(ks, s, s15, s12, off)                                      \
    "cmp   r2, ip\n\t"                                                         \
    "bhs   .Lpt1_slow_" ks "\n\t" MR_PT1_FAST_DIGITS(ks, s15, s12)             \
    ".Lpt1_st_" ks ":\n\t"                                                     \
    "str   r3, [r0, #" off "]\n\t"
/* the slow way of a fast channel: .Lpt1_gen with r5 = s, then r5 and r1
 * as before */
#define MR_PT1_SLOW(ks, s)                                                     \
    ".Lpt1_slow_" ks ":\n\t"                                                   \
    "movs  r5, #" s "\n\t"                                                     \
    "bl    .Lpt1_gen\n\t"                                                      \
    "movs  r5, #1\n\t"                                                         \
    "lsls  r5, r5, #12\n\t"                                                    \
    "lsls  r1, r5, #3\n\t"                                                     \
    "b     .Lpt1_st_" ks "\n\t"
/* the three channels of shift s */
#define MR_PT1_FAST3(s, s15, s12)                                              \
    MR_PT1_FAST("0_" s, s, s15, s12, "0")                                      \
    "ldr   r2, [sp]\n\t"                                                       \
    MR_PT1_FAST("1_" s, s, s15, s12, "4")                                      \
    "ldr   r2, [sp, #24]\n\t"                                                  \
    MR_PT1_FAST("2_" s, s, s15, s12, "8")                                      \
    "pop   {r3, r4, r5, r6, r7, pc}\n\t"                                       \
    MR_PT1_SLOW("0_" s, s) MR_PT1_SLOW("1_" s, s) MR_PT1_SLOW("2_" s, s)
/* R from dn (r4) into r6; r1, r7 clobbered */
#define MR_PT1_RCP                                                             \
    "lsrs  r7, r4, #22\n\t"                                                    \
    "lsls  r7, r7, #1\n\t"                                                     \
    "ldr   r6, =mr_rcp_tab - 512\n\t"                                          \
    "ldrh  r6, [r6, r7]\n\t" /* x */                                           \
    "lsrs  r7, r4, #15\n\t"                                                    \
    "adds  r7, r7, #1\n\t" /* D */                                             \
    "muls  r7, r6, r7\n\t" /* D x <= 2^31 */                                   \
    "negs  r1, r7\n\t"                                                         \
    "lsls  r1, r1, #1\n\t"                                                     \
    "lsrs  r1, r1, #9\n\t" /* e >> 8 */                                        \
    "muls  r1, r6, r1\n\t"                                                     \
    "lsrs  r1, r1, #23\n\t"                                                    \
    "adds  r6, r6, r1\n\t" /* R */
__asm__(".pushsection .text.mr_persp_rgb_t1,\"ax\",%progbits\n\t"
        ".syntax unified\n\t"
        ".thumb\n\t"
        ".balign 4\n\t"
        ".global mr_persp_rgb_t1\n\t"
        ".hidden mr_persp_rgb_t1\n\t"
        ".type mr_persp_rgb_t1, %function\n\t"
        ".thumb_func\n"
        "mr_persp_rgb_t1:\n\t"
        "push  {r3, r4, r5, r6, r7, lr}\n\t" /* cq1 at [sp], cq2 at [sp, #24] */
        "lsrs  r7, r1, #9\n\t"
        "subs  r7, r1, r7\n\t"
        "mov   ip, r7\n\t" /* T */
        /* q in [2^29, 2^30): dn = 2 q, s = 1 */
        "lsls  r4, r1, #1\n\t"
        "lsrs  r7, r1, #29\n\t"
        "cmp   r7, #1\n\t"
        "bne   .Lpt1_q2\n\t"
        MR_PT1_RCP_FAST(".Lpt1_k")
        MR_PT1_FAST3("1", "14", "13")
        /* mr_persp_rgbn_t1 (mr_internal.h): the same for q outside
         * [2^29, 2^30), without that test */
        ".global mr_persp_rgbn_t1\n\t"
        ".hidden mr_persp_rgbn_t1\n\t"
        ".type mr_persp_rgbn_t1, %function\n\t"
        ".thumb_func\n"
        "mr_persp_rgbn_t1:\n\t"
        "push  {r3, r4, r5, r6, r7, lr}\n\t"
        "lsrs  r7, r1, #9\n\t"
        "subs  r7, r1, r7\n\t"
        "mov   ip, r7\n" /* T */
        /* q in [2^28, 2^29) (the next most common): dn = 4 q, s = 2 */
        ".Lpt1_q2:\n\t"
        "lsls  r4, r1, #2\n\t"
        "lsrs  r7, r1, #28\n\t"
        "cmp   r7, #1\n\t"
        "bne   .Lpt1_qn\n\t"
        MR_PT1_RCP_FAST(".Lpt1_k")
        MR_PT1_FAST3("2", "13", "14")
        /* the other q: mr_divisor_of's steps (q >= 2^30: none), then every
         * channel by .Lpt1_gen */
        ".Lpt1_qn:\n\t"
        "cmp   r1, #1\n\t"
        "bge   .Lpt1_q1\n\t"
        "movs  r1, #1\n" /* q < 1 as 1 (the callers' max(q, 1)) */
        ".Lpt1_q1:\n\t"
        "movs  r4, r1\n\t"
        "movs  r5, #0\n\t"
        "lsrs  r7, r4, #30\n\t"
        "bne   .Lpt1_rcp\n\t"
        "lsrs  r7, r4, #15\n\t"
        "bne   .Lpt1_n8\n\t"
        "lsls  r4, r4, #16\n\t"
        "adds  r5, r5, #16\n"
        ".Lpt1_n8:\n\t"
        "lsrs  r7, r4, #23\n\t"
        "bne   .Lpt1_n4\n\t"
        "lsls  r4, r4, #8\n\t"
        "adds  r5, r5, #8\n"
        ".Lpt1_n4:\n\t"
        "lsrs  r7, r4, #27\n\t"
        "bne   .Lpt1_n2\n\t"
        "lsls  r4, r4, #4\n\t"
        "adds  r5, r5, #4\n"
        ".Lpt1_n2:\n\t"
        "lsrs  r7, r4, #29\n\t"
        "bne   .Lpt1_n1\n\t"
        "lsls  r4, r4, #2\n\t"
        "adds  r5, r5, #2\n"
        ".Lpt1_n1:\n\t"
        "lsrs  r7, r4, #30\n\t"
        "bne   .Lpt1_rcp\n\t"
        "lsls  r4, r4, #1\n\t"
        "adds  r5, r5, #1\n"
        ".Lpt1_rcp:\n\t"
        MR_PT1_RCP
        "bl    .Lpt1_gen\n\t"
        "str   r3, [r0]\n\t"
        "ldr   r2, [sp]\n\t"
        "bl    .Lpt1_gen\n\t"
        "str   r3, [r0, #4]\n\t"
        "ldr   r2, [sp, #24]\n\t"
        "bl    .Lpt1_gen\n\t"
        "str   r3, [r0, #8]\n\t"
        "pop   {r3, r4, r5, r6, r7, pc}\n"
        /* mr_persp_slow1_t1 (mr_internal.h): .Lpt1_gen with s = 1, then
         * r5 = 4096 and r1 = 2^15 */
        ".balign 2\n\t"
        ".global mr_persp_slow1_t1\n\t"
        ".hidden mr_persp_slow1_t1\n\t"
        ".type mr_persp_slow1_t1, %function\n\t"
        ".thumb_func\n"
        "mr_persp_slow1_t1:\n\t"
        "push  {lr}\n\t"
        "movs  r5, #1\n\t"
        "bl    .Lpt1_gen\n\t"
        "movs  r5, #1\n\t"
        "lsls  r5, r5, #12\n\t"
        "lsls  r1, r5, #3\n\t"
        "pop   {pc}\n"
        /* .Lpt1_gen: the colour of cq (r2) into r3 for dn (r4), R (r6),
         * s (r5): q = dn >> s; 0 <= cq < q by digits, cq >= q clamps to
         * 2^24 - 1, cq < 0 takes m = -cq (cq = -2^31: m = 2^31 >= q,
         * unsigned) and clamps to 0 for m >= q; r1, r2, r7 and lr
         * clobbered, the others kept */
        ".Lpt1_gen:\n\t"
        "push  {lr}\n\t"
        "movs  r1, r4\n\t"
        "lsrs  r1, r1, r5\n\t" /* q */
        "cmp   r2, #0\n\t"
        "blt   .Lpt1_gneg\n\t"
        "cmp   r2, r1\n\t"
        "bhs   .Lpt1_gsat\n\t"
        MR_PT1_DIGITS("gp")
        "ldr   r1, =0x8000\n\t"
        "adds  r3, r3, r1\n\t"
        "lsrs  r1, r3, #24\n\t"
        "beq   .Lpt1_gret\n"
        ".Lpt1_gsat:\n\t"
        "ldr   r3, =0xFFFFFF\n\t"
        "pop   {pc}\n"
        ".Lpt1_gneg:\n\t"
        "negs  r2, r2\n\t"
        "cmp   r2, r1\n\t"
        "bhs   .Lpt1_gzero\n\t"
        MR_PT1_DIGITS("gn")
        "ldr   r1, =0x8000\n\t"
        "subs  r3, r1, r3\n\t"
        "bhs   .Lpt1_gret\n"
        ".Lpt1_gzero:\n\t"
        "movs  r3, #0\n"
        ".Lpt1_gret:\n\t"
        "pop   {pc}\n\t"
        ".balign 4\n"
        ".Lpt1_k:\n\t"
        ".word 0x8000, 0x80000000, 0x1000, mr_rcp_tab - 512\n\t"
        ".ltorg\n\t"
        ".size mr_persp_rgb_t1, . - mr_persp_rgb_t1\n\t"
#ifndef __ARM_ASM_SYNTAX_UNIFIED__
        ".syntax divided\n\t"
#endif
        ".popsection");
#endif
