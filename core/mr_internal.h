/*
 * mr_internal.h - contracts between the core's modules. Not installed.
 *
 * Module map (prefix = file):
 *   mr_fixed.c   mr_div_q16 ... (number routines, see mr_fixed.h)
 *   mr_matrix.c  mr_mat4_*, matrix stack API, derived matrices
 *   mr_light.c   mr_light_* : light/material state, per-vertex GL lighting
 *   mr_clip.c    mr_clip_*  : outcodes, polygon and line clipping, 2D clippers
 *   mr_geom.c    mr_geom_*  : vertex fetch, assembly, culling, binning
 *   mr_bin.c     mr_bin_*   : the primitive store
 *   mr_raster.c  mr_raster_*: triangles into a band, span writers, formats
 *   mr_line.c    mr_line_*  : lines and points into a band
 *   mr_frame.c   mr_frame_*, mr_init, state calls: passes, band loop
 */
#ifndef MR_INTERNAL_H
#define MR_INTERNAL_H

#include "microraster.h"

#if MR_DEBUG
#define MR_ASSERT(c) ((c) ? (void)0 : __builtin_trap())
#else
#define MR_ASSERT(c) ((void)0)
#endif

/* A static function that some configurations (options, -Os) do not call:
 * no -Wunused-function there, the same code where it is called. */
#define MR_MAYBE_UNUSED __attribute__((unused))

/* Record a GL-style error (keeps the first one). */
static inline void mr_set_error(mr_ctx *ctx, int err)
{
    if (ctx->error == MR_OK)
        ctx->error = err;
}

/* The exact 64-bit product of two int32 values. Armv6-M (Cortex-M0/M0+)
 * has no 32x32->64 multiply: GCC calls the general 64x64 __aeabi_lmul
 * there (about 45 instructions with the call); four 16x16 products do it
 * inline (not under -Os: the call is smaller). Elsewhere the plain
 * widening multiply. */
#if (defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)) && !defined(__OPTIMIZE_SIZE__)
#ifndef MR_SMUL64_T1
/* GCC only: clang's integrated assembler has no divided syntax, and its
 * register allocation of these blocks is not what they were written and
 * measured for (clang builds take the C) */
#if defined(__thumb__) && !defined(__thumb2__) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__OPTIMIZE__)
#define MR_SMUL64_T1 1
#else
#define MR_SMUL64_T1 0
#endif
#endif
#if MR_SMUL64_T1 && !defined(__ARM_ASM_SYNTAX_UNIFIED__)
#define MR_SMUL64_UNIFIED ".syntax unified\n\t"
#define MR_SMUL64_DIVIDED "\n\t.syntax divided"
#else
#define MR_SMUL64_UNIFIED ""
#define MR_SMUL64_DIVIDED ""
#endif
static inline int64_t mr_smul64(int32_t a, int32_t b)
{
    /* a = ah 2^16 + al with ah = a >> 16 in [-2^15, 2^15) (GCC's >> of a
     * negative int is arithmetic) and al in [0, 2^16), b likewise. The
     * products fit int32: |ah bl|, |al bh| <= 2^15 (2^16 - 1) = 2^31 -
     * 2^15, and adding a 16-bit carry (< 2^16) to either stays inside
     * (-2^31, 2^31); |ah bh| <= 2^30. The low word is the 32-bit product. */
#if MR_SMUL64_T1
    /* the same steps in Thumb-1 (GCC moves the partial products through
     * high registers): al, ah, bl, bh; ll = al bl; al bh, ah bl, ah bh in
     * place; mid, mid2 and hi as below; lo = a b */
    uint32_t lo = (uint32_t)a, al, ah, bl, bh, ll;
    __asm__(MR_SMUL64_UNIFIED
            "uxth  %[al], %[lo]\n\t"
            "asrs  %[ah], %[lo], #16\n\t"
            "uxth  %[bl], %[b]\n\t"
            "asrs  %[bh], %[b], #16\n\t"
            "mov   %[ll], %[al]\n\t"
            "muls  %[ll], %[bl], %[ll]\n\t"
            "muls  %[al], %[bh], %[al]\n\t"
            "muls  %[bl], %[ah], %[bl]\n\t"
            "muls  %[ah], %[bh], %[ah]\n\t"
            "lsrs  %[bh], %[ll], #16\n\t"
            "adds  %[bl], %[bl], %[bh]\n\t"
            "uxth  %[bh], %[bl]\n\t"
            "adds  %[al], %[al], %[bh]\n\t"
            "asrs  %[bl], %[bl], #16\n\t"
            "adds  %[ah], %[ah], %[bl]\n\t"
            "asrs  %[bh], %[al], #16\n\t"
            "adds  %[ah], %[ah], %[bh]\n\t"
            "muls  %[lo], %[b], %[lo]" MR_SMUL64_DIVIDED
            : [lo] "+l"(lo), [al] "=&l"(al), [ah] "=&l"(ah), [bl] "=&l"(bl),
              [bh] "=&l"(bh), [ll] "=&l"(ll)
            : [b] "l"(b)
            : "cc");
    return (int64_t)(((uint64_t)ah << 32) | lo);
#else
    uint32_t al = (uint32_t)a & 0xFFFFu, bl = (uint32_t)b & 0xFFFFu;
    int32_t ah = a >> 16, bh = b >> 16;
    uint32_t ll = al * bl;
    int32_t mid = ah * (int32_t)bl + (int32_t)(ll >> 16);
    int32_t mid2 = (int32_t)al * bh + (int32_t)((uint32_t)mid & 0xFFFFu);
    uint32_t hi = (uint32_t)(ah * bh + (mid >> 16) + (mid2 >> 16));
    uint32_t lo = (uint32_t)a * (uint32_t)b;
    return (int64_t)(((uint64_t)hi << 32) | lo);
#endif
}
/* The exact 64-bit product of two uint32 values (the same four 16x16
 * products, no sign corrections). */
static inline uint64_t mr_umul64(uint32_t a, uint32_t b)
{
#if MR_SMUL64_T1
    /* the same steps in Thumb-1: ll, al bh, hh = ah bh, ah bl in place,
     * then mid (in al), mid2 (in ah), hi (in bh), lo (in ah) */
    uint32_t al, ah, bl, bh, ll;
    __asm__(MR_SMUL64_UNIFIED
            "uxth  %[al], %[a]\n\t"
            "lsrs  %[ah], %[a], #16\n\t"
            "uxth  %[bl], %[b]\n\t"
            "lsrs  %[bh], %[b], #16\n\t"
            "mov   %[ll], %[al]\n\t"
            "muls  %[ll], %[bl], %[ll]\n\t"
            "muls  %[al], %[bh], %[al]\n\t"
            "muls  %[bh], %[ah], %[bh]\n\t"
            "muls  %[ah], %[bl], %[ah]\n\t"
            "lsrs  %[bl], %[ll], #16\n\t"
            "adds  %[al], %[al], %[bl]\n\t"
            "uxth  %[bl], %[al]\n\t"
            "adds  %[ah], %[ah], %[bl]\n\t"
            "lsrs  %[al], %[al], #16\n\t"
            "adds  %[bh], %[bh], %[al]\n\t"
            "lsrs  %[al], %[ah], #16\n\t"
            "adds  %[bh], %[bh], %[al]\n\t"
            "lsls  %[ah], %[ah], #16\n\t"
            "uxth  %[ll], %[ll]\n\t"
            "orrs  %[ah], %[ah], %[ll]" MR_SMUL64_DIVIDED
            : [al] "=&l"(al), [ah] "=&l"(ah), [bl] "=&l"(bl), [bh] "=&l"(bh),
              [ll] "=&l"(ll)
            : [a] "l"(a), [b] "l"(b)
            : "cc");
    return ((uint64_t)bh << 32) | ah;
#else
    uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
    uint32_t ll = al * bl, hh = ah * bh;
    uint32_t mid = al * bh + (ll >> 16);
    uint32_t mid2 = ah * bl + (mid & 0xFFFFu);
    uint32_t lo = (mid2 << 16) | (ll & 0xFFFFu);
    uint32_t hi = hh + (mid >> 16) + (mid2 >> 16);
    return ((uint64_t)hi << 32) | lo;
#endif
}
#else
static inline int64_t mr_smul64(int32_t a, int32_t b)
{
    return (int64_t)a * b;
}
static inline uint64_t mr_umul64(uint32_t a, uint32_t b)
{
    return (uint64_t)a * b;
}
#endif

/* MR_MUL32_ONLY: the target's multiplier gives 32-bit products only
 * (Armv6-M, Armv8-M Baseline): code that can prove its products fit 32
 * bits picks a 32-bit path there. */
#ifndef MR_MUL32_ONLY
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)
#define MR_MUL32_ONLY 1
#else
#define MR_MUL32_ONLY 0
#endif
#endif

/* a * b for int64 values the caller bounds to int32: mr_smul64 of the low
 * words on Armv6-M, the plain product elsewhere (no sign extensions). */
static inline int64_t mr_smul64_fit(int64_t a, int64_t b)
{
#if (defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)) && !defined(__OPTIMIZE_SIZE__)
    return mr_smul64((int32_t)a, (int32_t)b);
#else
    return a * b;
#endif
}

/* a * b for int64 (uint64) values whose product the caller bounds to
 * int32 (uint32): one 32-bit multiply where the multiplier has no 64-bit
 * product (MR_MUL32_ONLY), the plain product elsewhere */
static inline int64_t mr_smul32_fit(int64_t a, int64_t b)
{
#if MR_MUL32_ONLY
    return (int32_t)a * (int32_t)b;
#else
    return a * b;
#endif
}

static inline uint64_t mr_umul32_fit(uint64_t a, uint64_t b)
{
#if MR_MUL32_ONLY
    return (uint32_t)a * (uint32_t)b;
#else
    return a * b;
#endif
}

/* the same as mr_smul64_fit for uint64 values the caller bounds to uint32
 * (mr_umul64) */
static inline uint64_t mr_umul64_fit(uint64_t a, uint64_t b)
{
#if (defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)) && !defined(__OPTIMIZE_SIZE__)
    return mr_umul64((uint32_t)a, (uint32_t)b);
#else
    return a * b;
#endif
}

/* MR_SOFT_DIV: the target has no hardware divide (Armv6-M: Cortex-M0/M0+),
 * where a libgcc 64-bit division (__aeabi_ldivmod) costs several hundred
 * instructions. The hot divisions then take the exact routines below
 * (same quotients: digits from a reciprocal, mr_divisor); elsewhere the
 * plain C divisions. */
#ifndef MR_SOFT_DIV
#if defined(__arm__) && !defined(__ARM_FEATURE_IDIV)
#define MR_SOFT_DIV 1
#else
#define MR_SOFT_DIV 0
#endif
#endif

/* MR_ASM_T1: a few hot loops in Thumb-1 assembly (Armv6-M: Cortex-M0/M0+,
 * where GCC's code for them keeps values on the stack or moves them
 * through high registers): the depth-tested smooth RGB565 pixel loop,
 * the two quotient digits of a perspective colour, the three colours of
 * a perspective segment end (mr_persp_rgb_t1, mr_softdiv.c) and the word
 * fill of the clear; the C code elsewhere (also under -O0 and -Os, where GCC
 * cannot always meet the register constraints), or with -DMR_ASM_T1=0.
 * Each makes the C code's stores / values exactly. The pixel loop needs
 * all eight low registers: a build that keeps the frame pointer
 * (-fno-omit-frame-pointer takes r7; GCC reports "inconsistent operand
 * constraints in an 'asm'") needs -DMR_ASM_T1=0 (make check-flags builds
 * that combination). GCC only, as MR_SMUL64_T1: clang (which crashed or
 * ran for minutes on mr_raster.c with them) takes the C code. */
#ifndef MR_ASM_T1
#if defined(__thumb__) && !defined(__thumb2__) && defined(__GNUC__) && !defined(__clang__) && \
    defined(__OPTIMIZE__) && !defined(__OPTIMIZE_SIZE__)
#define MR_ASM_T1 1
#else
#define MR_ASM_T1 0
#endif
#endif
#if MR_ASM_T1
/* GCC reads Thumb-1 inline assembly in divided syntax unless told
 * otherwise (-masm-syntax-unified); the loops are in unified syntax */
#ifdef __ARM_ASM_SYNTAX_UNIFIED__
#define MR_T1_UNIFIED ""
#define MR_T1_DIVIDED ""
#else
#define MR_T1_UNIFIED ".syntax unified\n\t"
#define MR_T1_DIVIDED "\n\t.syntax divided"
#endif
#endif

/* MR_HW_DIV32 (mr_config.h): 64-bit divisions on the 32-bit hardware
 * divide (mr_div32.c and the inline digit steps below, checked against
 * the C operators by tests/test_div.c on the host); MR_SOFT_DIV has
 * priority (its routines take the divisions then). */
#if MR_SOFT_DIV
#undef MR_HW_DIV32
#define MR_HW_DIV32 0
#endif

/* The routines for targets without a hardware divide (MR_SOFT_DIV; the
 * inline ones compile anywhere, tests/test_softdiv.c checks them on the
 * host). (mr_softdiv.c) floor(n / d) and *rem = n mod d for d != 0 and
 * n < 2^32 d (the quotient fits 32 bits). */
uint32_t mr_udiv64_32(uint64_t n, uint32_t d, uint32_t *rem);

/* Exact division by a prepared divisor, up to 12 quotient bits per step
 * from a 16-bit reciprocal and 32-bit multiplies (Armv6-M has a 32x32->32
 * MULS and nothing wider):
 *   dn = d 2^s in [2^30, 2^31) (1 <= d < 2^31), D = (dn >> 15) + 1 in
 *   [2^15 + 1, 2^16], R = floor(2^31 / D) - e with 0 <= e <= 2, so
 *   2^15 - 2 <= R < 2^16 (mr_divisor_of; e bound checked exhaustively over
 *   all 2^15 values of D, tests/test_fixed.c).
 * A digit step (mr_div_digit) takes a partial remainder r < dn and b <= 12
 * new bits lo < 2^b: x = r 2^b + lo (< dn 2^b), t = floor(x / dn) < 2^b.
 * Its estimate est = ((r >> 15) R) >> (31 - b) (the product < 2^32) is
 * t or t - 1: with rt = r >> 15 <= dn >> 15 < 2^16,
 *   est <= rt R / 2^(31-b) <= rt 2^b / D < r 2^b / dn <= x / dn
 * (2^15 D > dn), and
 *   x / dn - rt R / 2^(31-b) < 2^b (rt + D) / ((D - 1) D)  [16 bits of dn]
 *                             + rt (1 + e) / 2^(31-b)       [R rounding]
 *                             + 2^b / dn                    [lo]
 *                             < 2^(b-14) + 3 2^(b-15) + 2^-18 < 1
 * (dn >= (D - 1) 2^15, rt <= D - 1 < 2^16, b <= 12).
 * So x - est dn is in [0, 2 dn), below 2^32: computed modulo 2^32 it is
 * exact, and one compare-subtract corrects the digit. The remainder stays
 * below dn < 2^31 from step to step. */
typedef struct mr_divisor {
    uint32_t dn; /* d 2^s, in [2^30, 2^31) */
    uint32_t R;  /* floor(2^31 / ((dn >> 15) + 1)) - (0, 1 or 2) */
    uint32_t s;  /* 0..30 */
} mr_divisor;

/* floor(2^24 / (257 + i)), i = 0..255 (mr_softdiv.c): for D = (dn >> 15) + 1
 * with (dn >> 22) & 255 = i, D <= (257 + i) 2^7, a lower bound of 2^31 / D
 * within 2^-8 of it */
extern const uint16_t mr_rcp_tab[256];

/* the divisor of dn = d in [2^30, 2^31) shifted by s: one Newton step
 * from the table's x0 <= 2^31 / D: e = 2^31 - D x0 in [0, 2^24) and
 * x0 < 2^16, so x0 (e >> 8) < 2^32; the step stays at or below 2^31 / D
 * (Newton's reciprocal iteration approaches from below, the truncations
 * only lower it) and ends within 2 of it */
static inline __attribute__((always_inline)) mr_divisor mr_divisor_norm(uint32_t d, uint32_t s)
{
    mr_divisor v;
    uint32_t D = (d >> 15) + 1, x = mr_rcp_tab[(d >> 22) & 255u];
    uint32_t e = 0x80000000u - D * x;
    v.R = x + ((x * (e >> 8)) >> 23);
    v.dn = d;
    v.s = s;
    return v;
}

static inline mr_divisor mr_divisor_of(uint32_t d) /* 1 <= d < 2^31 */
{
    uint32_t s = 0;
    /* each step keeps d < 2^31 and raises its lower bound: 2^15, 2^23,
     * 2^27, 2^29, 2^30 (skipped for a d already in [2^30, 2^31), the
     * common perspective q) */
    if ((d >> 30) == 0) {
        if ((d >> 15) == 0) {
            d <<= 16;
            s = 16;
        }
        if ((d >> 23) == 0) {
            d <<= 8;
            s += 8;
        }
        if ((d >> 27) == 0) {
            d <<= 4;
            s += 4;
        }
        if ((d >> 29) == 0) {
            d <<= 2;
            s += 2;
        }
        if ((d >> 30) == 0) {
            d <<= 1;
            s += 1;
        }
    }
    return mr_divisor_norm(d, s);
}

/* mr_divisor_of(d) for 16 <= d < 2^20 (the edge walk's D = 16 |dy|): d
 * 2^11 is in [2^15, 2^31), so the remaining shift is below 16 and the
 * steps of 8, 4, 2 and 1 reach [2^30, 2^31); dn = d 2^s in that range
 * fixes s, and R follows from dn alone: the same divisor. */
static inline mr_divisor mr_divisor_of20(uint32_t d)
{
    uint32_t s = 11;
    d <<= 11;
    if ((d >> 23) == 0) {
        d <<= 8;
        s += 8;
    }
    if ((d >> 27) == 0) {
        d <<= 4;
        s += 4;
    }
    if ((d >> 29) == 0) {
        d <<= 2;
        s += 2;
    }
    if ((d >> 30) == 0) {
        d <<= 1;
        s += 1;
    }
    return mr_divisor_norm(d, s);
}

#if MR_SOFT_DIV && MR_ASM_T1
/* c[k] = the perspective colour of channel k of a segment end from its
 * c*q plane value cqk and max(q, 1) (q < 2^31): mr_raster.c's persp_col
 * of each with q prepared once by mr_divisor_of; Thumb-1 assembly
 * (mr_softdiv.c) with the divisor in registers for the three channels. */
void mr_persp_rgb_t1(int32_t c[3], int32_t q, uint32_t cq0, uint32_t cq1, uint32_t cq2);
/* the same for q outside [2^29, 2^30) (an entry that skips that range's
 * test; mr_rows_zsq565_t1 calls it when its own test failed) */
void mr_persp_rgbn_t1(int32_t c[3], int32_t q, uint32_t cq0, uint32_t cq1, uint32_t cq2);
/* Its fast channel's pieces, also inlined by mr_raster.c's
 * mr_rows_zsq565_t1 (the proofs at mr_persp_rgb_t1, mr_softdiv.c):
 * MR_PT1_RCP_FAST(k): R (r6) of dn (r4) with 2^15 in r1 and 4096 in r5,
 * from the words 2^15, 2^31, 4096, mr_rcp_tab - 512 at the word-aligned
 * local label k (adr: after the code, within 1020 bytes); r3, r7
 * clobbered. MR_PT1_FAST_DIGITS(ks, s15, s12): for 0 <= cq (r2) < T and
 * shift s (s15 = 15 - s, s12 = 12 + s) the colour d + 2^15 into r3 (the
 * first digit est 2^12, 2^12 more with its correction; the second added
 * by adds, its carry with 2^15 by adcs), r2 and r7 clobbered (labels
 * ks). mr_persp_slow1_t1: the colour of any other cq
 * (r2) for s = 1 into r3 (r1 = 2^15 and r5 = 4096 again; r2, r7, lr
 * clobbered). */
#define MR_PT1_RCP_FAST(k)                                                     \
    "adr   r7, " k "\n\t"                                                      \
    "ldm   r7!, {r1, r3, r5, r6}\n\t"                                          \
    "lsrs  r7, r4, #22\n\t"                                                    \
    "lsls  r7, r7, #1\n\t"                                                     \
    "ldrh  r6, [r6, r7]\n\t" /* x */                                           \
    "lsrs  r7, r4, #15\n\t"                                                    \
    "adds  r7, r7, #1\n\t" /* D */                                             \
    "muls  r7, r6, r7\n\t" /* D x <= 2^31 */                                   \
    "subs  r7, r3, r7\n\t" /* e = 2^31 - D x */                                \
    "lsrs  r7, r7, #8\n\t"                                                     \
    "muls  r7, r6, r7\n\t"                                                     \
    "lsrs  r7, r7, #23\n\t"                                                    \
    "adds  r6, r6, r7\n\t" /* R */
#define MR_PT1_FAST_DIGITS(ks, s15, s12)                                       \
    "lsrs  r7, r2, #" s15 "\n\t"                                               \
    "muls  r7, r6, r7\n\t"                                                     \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "lsls  r3, r7, #12\n\t"                                                    \
    "muls  r7, r4, r7\n\t"                                                     \
    "lsls  r2, r2, #" s12 "\n\t"                                               \
    "subs  r2, r2, r7\n\t"                                                     \
    "cmp   r2, r4\n\t"                                                         \
    "blo   .Lpt1_f1_" ks "\n\t"                                                \
    "subs  r2, r2, r4\n\t"                                                     \
    "adds  r3, r3, r5\n"                                                       \
    ".Lpt1_f1_" ks ":\n\t"                                                     \
    "lsrs  r7, r2, #15\n\t"                                                    \
    "muls  r7, r6, r7\n\t"                                                     \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "adds  r3, r3, r7\n\t"                                                     \
    "muls  r7, r4, r7\n\t"                                                     \
    "lsls  r2, r2, #12\n\t"                                                    \
    "subs  r2, r2, r7\n\t"                                                     \
    "cmp   r2, r4\n\t"                                                         \
    "adcs  r3, r3, r1\n\t"
void mr_persp_slow1_t1(void);
#endif

/* floor((r 2^b + lo) / dn), 1 <= b <= 12, lo < 2^b, r < dn; r becomes the
 * remainder (< dn). See mr_divisor. */
static inline uint32_t mr_div_digit(const mr_divisor *v, uint32_t *r, uint32_t lo,
                                    unsigned b)
{
    uint32_t est = ((*r >> 15) * v->R) >> (31u - b);
    uint32_t x = ((*r << b) | lo) - est * v->dn; /* in [0, 2 dn) */
    if (x >= v->dn) {
        x -= v->dn;
        est++;
    }
    *r = x;
    return est;
}

/* floor(n / d) and *rem = n mod d for d prepared by mr_divisor_of and
 * n < 2^32 d: N = n 2^s (< 2^32 dn < 2^63) by dn in three digits of 12,
 * 12 and 8 bits (the high word of N is the first partial remainder, below
 * dn), the remainder shifted back (N mod dn = (n mod d) 2^s). */
static inline uint32_t mr_udiv64_by(const mr_divisor *v, uint64_t n, uint32_t *rem)
{
    uint32_t h = (uint32_t)(n >> 32), l = (uint32_t)n;
    if (v->s != 0) {
        h = (h << v->s) | (l >> (32u - v->s));
        l <<= v->s;
    }
    /* a partial remainder h < dn >> 12 gives the digit 0 (h 2^12 + lo <
     * dn, and the estimate never exceeds the digit): it becomes the next
     * remainder without the digit's products (small quotients: edge
     * steps and bounds, most gradients) */
    const uint32_t dz = v->dn >> 12;
    uint32_t q = 0;
    if (h < dz)
        h = (h << 12) | (l >> 20);
    else
        q = mr_div_digit(v, &h, l >> 20, 12) << 20;
    if (h < dz)
        h = (h << 12) | ((l >> 8) & 0xFFFu);
    else
        q |= mr_div_digit(v, &h, (l >> 8) & 0xFFFu, 12) << 8;
    q |= mr_div_digit(v, &h, l & 0xFFu, 8);
    *rem = h >> v->s;
    return q;
}

/* mr_udiv64_by's quotient alone, out of line (a copy in each object that
 * calls it): no remainder store and, with n in r2:r3 on 32-bit Arm, no
 * pointer argument on the stack (the plane gradients, mr_raster.c) */
static MR_MAYBE_UNUSED __attribute__((noinline)) uint32_t mr_udiv64_q_by(const mr_divisor *v, uint64_t n)
{
    uint32_t r;
    return mr_udiv64_by(v, n, &r);
}

/* The number of leading zero bits of x != 0: CLZ where the target has
 * one (Armv7-M, Armv8-M Mainline, RISC-V Zbb, hosts), else five halving
 * steps (Armv6-M, Armv8-M Baseline, RV32IM: no libgcc __clzsi2 call). */
static inline unsigned mr_clz32(uint32_t x)
{
#if defined(__ARM_FEATURE_CLZ) || defined(__riscv_zbb) || !(defined(__arm__) || defined(__riscv))
    return (unsigned)__builtin_clz(x);
#else
    unsigned n = 0;
    if ((x >> 16) == 0) { n = 16; x <<= 16; }
    if ((x >> 24) == 0) { n += 8; x <<= 8; }
    if ((x >> 28) == 0) { n += 4; x <<= 4; }
    if ((x >> 30) == 0) { n += 2; x <<= 2; }
    if ((x >> 31) == 0) { n += 1; }
    return n;
#endif
}

#if MR_HW_DIV32
/* One digit of a long division in base b = 2^16 on the 32-bit divide
 * (Knuth 4.3.1 algorithm D, steps D3-D4, as Hacker's Delight divlu):
 * floor((r b + u) / vn) for a normalized divisor vn = vn1 b + vn0 >= 2^31
 * (vn1 >= b/2), a partial remainder r < vn and a digit u < b; r becomes
 * the remainder (< vn). The digit q is below b (r < vn). The estimate
 * qh = floor(r / vn1), rh = r - qh vn1, is at least q and at most b + 1
 * (r < (vn1 + 1) b). qh vn > r b + u, i.e. qh too large, is exactly
 * qh vn0 > rh b + u (the divisor has two digits): while that holds, qh - 1
 * and rh + vn1, stopping when rh >= b, where it can no longer hold
 * (after a decrement qh <= b: qh vn0 <= b (b - 1) < b^2 <= rh b; the exit
 * keeps rh b within 32 bits). That test alone also catches qh >= b (Hacker's
 * Delight tests it separately): then rh = r - qh vn1 < vn0 - (qh - b)
 * vn1 <= vn0 (r < vn1 b + vn0), so rh b + u < vn0 b <= qh vn0; after the one
 * decrement from b + 1 rh + vn1 < vn0 again (and < b, no exit). At most
 * two corrections; the products fit 32 bits (qh <= b + 1, vn0 < b, rh < b
 * in the test). r b + u - q vn lies in [0, vn): computed modulo 2^32 it
 * is exact. */
static inline uint32_t mr_div_digit16(uint32_t *r, uint32_t u, uint32_t vn)
{
    uint32_t vn1 = vn >> 16, vn0 = vn & 0xFFFFu;
    uint32_t qh = *r / vn1, rh = *r - qh * vn1;
    while (qh * vn0 > ((rh << 16) | u)) {
        qh--;
        rh += vn1;
        if (rh > 0xFFFFu)
            break;
    }
    *r = ((*r << 16) | u) - qh * vn;
    return qh;
}

/* floor(n / d) and *rem = n mod d for n < 2^32 d, from the normalized
 * divisor dn = d 2^s (s = mr_clz32(d)): N = n 2^s (< 2^32 dn: its high
 * word h, below dn, is the first partial remainder) by dn in two base
 * 2^16 digits (mr_div_digit16). When h < dn >> 16 the first digit is 0
 * (h 2^16 + the next 16 bits < (dn >> 16) 2^16 <= dn) and that value is
 * the partial remainder: one digit step, for the quotients below about
 * 2^16 (projection). The remainder is shifted back: N mod dn =
 * (n mod d) 2^s. */
static inline uint32_t mr_udiv64_norm(uint32_t dn, unsigned s, uint64_t n, uint32_t *rem)
{
    uint32_t h = (uint32_t)(n >> 32), l = (uint32_t)n, q;
    h = (h << s) | (l >> 1 >> (31u - s)); /* s = 0 safe: l >> 32 avoided */
    l <<= s;
    if (h < (dn >> 16)) {
        h = (h << 16) | (l >> 16);
        q = 0;
    } else {
        q = mr_div_digit16(&h, l >> 16, dn) << 16;
    }
    q |= mr_div_digit16(&h, l & 0xFFFFu, dn);
    *rem = h >> s;
    return q;
}

/* (mr_div32.c) n / d and *rem = n % d for any n and d != 0: a 32-bit
 * divide for the high word when it is not below d, then mr_udiv64_norm;
 * d >= 2^32 from a 64/32 estimate (Hacker's Delight divDU). */
uint64_t mr_udiv64(uint64_t n, uint64_t d, uint64_t *rem);
#endif

/* floor(n / d) and *rem = n mod d for d prepared by mr_divisor_of, n <
 * 2^32 and n < 2^20 d (the quotient below 2^20): N = n 2^s < 2^20 dn, so
 * N >> 20 < dn (< 2^31, no overflow in either shift) is the partial
 * remainder above the quotient's 20 bits, and the digits of 12 and 8 bits
 * take N's bits 19..8 and 7..0, which are those of n << s mod 2^32. A
 * partial remainder below dn >> 12 gives the digit 0 (as in
 * mr_udiv64_by). The remainder (n mod d) 2^s shifts back. Always inline
 * (the edge walk's two divisions; measured: GCC's own choice, some calls
 * inline and some out of line, varied with the setup's size and was more
 * instructions on every Cortex-M0 case). */
static inline __attribute__((always_inline)) uint32_t mr_udiv32_q20_by(const mr_divisor *v,
                                                                      uint32_t n, uint32_t *rem)
{
    const uint32_t s = v->s, l = n << s;
    uint32_t h = s >= 20u ? n << (s - 20u) : n >> (20u - s), q = 0;
    if (h < (v->dn >> 12))
        h = (h << 12) | ((l >> 8) & 0xFFFu);
    else
        q = mr_div_digit(v, &h, (l >> 8) & 0xFFFu, 12) << 8;
    q |= mr_div_digit(v, &h, l & 0xFFu, 8);
    *rem = h >> s;
    return q;
}

/* floor(x / d) and *rem = x - d floor(x / d) in [0, d), for d prepared by
 * mr_divisor_of and |x| < 2^20 d (mr_udiv32_q20_by of |x|, then the
 * floor of a negative inexact quotient one lower, the remainder d - r) */
static inline __attribute__((always_inline)) int32_t mr_floor_div32_by(const mr_divisor *v,
                                                                       int32_t x, uint32_t d,
                                                                       uint32_t *rem)
{
    uint32_t u = x < 0 ? 0u - (uint32_t)x : (uint32_t)x, r;
    uint32_t q = mr_udiv32_q20_by(v, u, &r); /* q < 2^20 */
    if (x >= 0) {
        *rem = r;
        return (int32_t)q;
    }
    if (r == 0) {
        *rem = 0;
        return -(int32_t)q;
    }
    *rem = d - r;
    return -(int32_t)q - 1;
}

/* A divisor d > 0 prepared for several mr_sdiv64_by (the same quotients as
 * mr_sdiv64, without a hardware divide one normalization for all):
 * mr_divisor_of(d) for d < 2^31, else dn = 0 (mr_sdiv64_by then falls
 * back to mr_sdiv64). With MR_HW_DIV32, d < 2^32: dn = d 2^s normalized
 * to [2^31, 2^32) (s = mr_clz32(d), R unused), else dn = 0. Elsewhere
 * nothing (dn = 0, unused). */
static inline mr_divisor mr_divisor_prep(int64_t d)
{
#if MR_SOFT_DIV
    if (d < 0x80000000)
        return mr_divisor_of((uint32_t)d);
#elif MR_HW_DIV32
    if ((uint64_t)d <= 0xFFFFFFFFu) {
        unsigned s = mr_clz32((uint32_t)d);
        mr_divisor v = {(uint32_t)d << s, 0, s};
        return v;
    }
#else
    (void)d;
#endif
    mr_divisor v = {0, 0, 0};
    return v;
}

/* The divisor 2 d from a prepared d (the same dn and R, one less shift;
 * dn = 0 when 2 d >= 2^31, with MR_HW_DIV32 2^32). */
static inline mr_divisor mr_divisor_x2(const mr_divisor *v)
{
    mr_divisor w;
    w.dn = v->s == 0 ? 0 : v->dn;
    w.R = v->R;
    w.s = v->s == 0 ? 0 : v->s - 1;
    return w;
}

/* Numerators of mr_geom.c's projection without a 64-bit multiplier:
 * each returns N >> 20 and sets *l = N mod 2^32.
 * mr_proj_num: N = 8 u wd + c for u, c < 2^32, wd < 2^16 (N < 2^52). u wd
 * = uh wd 2^16 + ul wd with 16-bit halves uh, ul: both products below
 * 2^32, their sum M < 2^48 in 32-bit halves with the low one's carry;
 * 8 M + c likewise.
 * mr_proj_numz: N = uz 2^16 + t, t = dn/2 - uz, for an even dn < 2^31 and
 * uz <= dn (t in [-2^30, 2^30], N >= 0): N >> 16 = uz + floor(t / 2^16)
 * (>= 0; the low 16 bits are t mod 2^16), so N >> 20 is it >> 4; N mod
 * 2^32 = uz 2^16 + t mod 2^32. (tests/test_softdiv.c: both against the
 * 64-bit values.) */
static inline uint32_t mr_proj_num(uint32_t u, uint32_t wd, uint32_t c, uint32_t *l)
{
    uint32_t lo = (u & 0xFFFFu) * wd, mid = (u >> 16) * wd;
    uint32_t ml = lo + (mid << 16), mh = (mid >> 16) + (ml < lo);
    uint32_t nl = (ml << 3) + c, nh = ((mh << 3) | (ml >> 29)) + (nl < c);
    *l = nl;
    return (nh << 12) | (nl >> 20);
}

static inline uint32_t mr_proj_numz(uint32_t uz, uint32_t dn, uint32_t *l)
{
    int32_t t = (int32_t)((dn >> 1) - uz);
    *l = (uz << 16) + (uint32_t)t;
    return (uz + (uint32_t)(t >> 16)) >> 4;
}

/* The 1/w mantissa and exponent of project (mr_geom.c), 1 <= w < 2^31:
 * m = v >> e < 2^16 with v = floor(2^62 / w), e the bit length of v minus
 * 16. With 2^k <= w < 2^(k+1) and dn = w 2^s (s = 30 - k), v has 62 - k
 * bits unless w = 2^k (63 - k), so e = 16 + s and m = floor(2^(16+k) / w)
 * = floor(2^46 / dn), in [2^15, 2^16) for dn > 2^30: two digits (12 + 4
 * bits) from the partial remainder 2^30 < dn. For dn = 2^30: m = 2^15,
 * e = 17 + s. */
static inline void mr_invw_soft(const mr_divisor *v, uint16_t *m, uint8_t *e) /* v: w's */
{
    if (v->dn == 0x40000000u) {
        *m = 0x8000u;
        *e = (uint8_t)(17u + v->s);
        return;
    }
    uint32_t r = 0x40000000u, d = mr_div_digit(v, &r, 0, 12) << 4;
    *m = (uint16_t)(d | mr_div_digit(v, &r, 0, 4));
    *e = (uint8_t)(16u + v->s);
}

#if MR_HW_DIV32
/* project's 1/w mantissa and exponent (see mr_invw_soft) from w's
 * mr_divisor_prep, 1 <= w < 2^31: for 2^k <= w < 2^(k+1) (k = 31 - s,
 * dn = w 2^s in [2^31, 2^32)) v = floor(2^62 / w) has 62 - k bits unless
 * w = 2^k (63 - k), so e = 15 + s and m = floor(2^(16+k) / w) =
 * floor(2^47 / dn), one base-2^16 digit from the partial remainder
 * 2^31 < dn, in [2^15, 2^16); for dn = 2^31, m = 2^15 and e = 16 + s. */
static inline void mr_invw_hw(const mr_divisor *v, uint16_t *m, uint8_t *e) /* v: w's */
{
    if (v->dn == 0x80000000u) {
        *m = 0x8000u;
        *e = (uint8_t)(16u + v->s);
        return;
    }
    uint32_t r = 0x80000000u;
    *m = (uint16_t)mr_div_digit16(&r, 0, v->dn);
    *e = (uint8_t)(15u + v->s);
}

/* R = floor(2^56 / dn) in (2^24, 2^25] for a normalized dn (dn >= 2^31),
 * two digits: the reciprocal of mr_frac24 */
static inline uint32_t mr_recip56(uint32_t dn)
{
    uint32_t r;
    return mr_udiv64_norm(dn, 0, (uint64_t)1 << 56, &r);
}

/* floor(m 2^24 / q) for 0 <= m < q < 2^31, from q's mr_divisor_prep (dn =
 * q 2^s) and R = mr_recip56(dn) (the perspective colours, mr_raster.c):
 * with x = m 2^s < 2^32 and E = 2^56 / dn - R in [0, 1), x R / 2^32 =
 * m 2^24 / q - x E / 2^32 lies less than 1 below the quotient, so
 * t = floor(x R / 2^32) is the quotient or one less; m 2^24 - t q is
 * then in [0, 2 q), below 2^32: exact modulo 2^32, and one compare
 * corrects t. */
static inline uint32_t mr_frac24(uint32_t m, uint32_t q, uint32_t s, uint32_t R)
{
    uint32_t t = (uint32_t)(mr_umul64(m << s, R) >> 32);
    if ((m << 24) - t * q >= q)
        t++;
    return t;
}

/* floor(sqrt(y)) and *rem = y - s^2 for y in [2^62, 2^64) (mr_rsqrt64,
 * mr_fixed.c; s in [2^31, 2^32)), on the 32-bit divide instead of 32
 * steps of 64-bit bit-by-bit root. One step of Zimmermann's Karatsuba
 * square root (1999) in base b = 2^16, y = hi b^2 + a1 b + a0 with
 * hi >= b^2 / 4: s1 = floor(sqrt(hi)) and r1 = hi - s1^2 (in [0, 2 s1]),
 * q = floor((r1 b + a1) / (2 s1)) (<= b), s = s1 b + q and r = (r1 b + a1
 * - 2 q s1) b + a0 - q^2; r < 0 (at most once) is corrected by s - 1,
 * r + 2 s - 1. s1 by integer Newton, x <- floor((x + floor(hi / x)) / 2),
 * from a tangent of sqrt (above it: sqrt is concave) at 2^30 or 2^32,
 * whose floor is at least s1: the iterates stay >= s1 and decrease
 * until the first that does not, s1. q = floor(floor((r1 b + a1) / 2) /
 * s1), a dividend below 2^32 (r1 < 2^17); r1 b + a1 - 2 q s1 in [0, 2 s1)
 * is exact modulo 2^32. */
static inline uint32_t mr_isqrt64_norm(uint64_t y, uint64_t *rem)
{
    uint32_t hi = (uint32_t)(y >> 32), lo = (uint32_t)y;
    uint32_t x = hi < 0x80000000u ? (hi >> 16) + 0x4000u : (hi >> 17) + 0x8000u;
    uint32_t t = (x + hi / x) >> 1;
    while (t < x) {
        x = t;
        t = (x + hi / x) >> 1;
    }
    uint32_t r1 = hi - x * x;
    uint32_t q = ((r1 << 15) | (lo >> 17)) / x;
    uint32_t u = ((r1 << 16) | (lo >> 16)) - 2u * q * x;
    uint64_t s = ((uint64_t)x << 16) + q;
    int64_t r = (int64_t)(((uint64_t)u << 16) | (lo & 0xFFFFu)) - (int64_t)mr_umul64(q, q);
    if (r < 0) {
        r += (int64_t)(2u * s - 1u);
        s--;
    }
    *rem = (uint64_t)r;
    return (uint32_t)s;
}

#endif

#if MR_SOFT_DIV
/* mr_isqrt64_norm without a hardware divide (mr_rsqrt64 on Armv6-M):
 * s1 and r1 of the high word (>= 2^30) by the 32-bit bit-by-bit root (16
 * steps; floor(sqrt(hi)) and hi - s1^2 as the 64-bit one of mr_fixed.c),
 * q by mr_udiv32_q20_by (s1 in [2^15, 2^16): dn = s1 2^15, the quotient
 * <= b = 2^16), then the same Karatsuba step: the same s and r.
 * (tests/test_softdiv.c: against the 64-bit bit-by-bit root.) */
static inline uint32_t mr_isqrt64_soft(uint64_t y, uint64_t *rem)
{
    uint32_t hi = (uint32_t)(y >> 32), lo = (uint32_t)y;
    uint32_t r1 = hi, x = 0;
    for (uint32_t bit = 1u << 30; bit != 0; bit >>= 2) {
        if (r1 >= x + bit) {
            r1 -= x + bit;
            x = (x >> 1) + bit;
        } else {
            x >>= 1;
        }
    }
    const mr_divisor vx = mr_divisor_norm(x << 15, 15);
    uint32_t qr, q = mr_udiv32_q20_by(&vx, (r1 << 15) | (lo >> 17), &qr);
    uint32_t u = ((r1 << 16) | (lo >> 16)) - 2u * q * x;
    uint64_t s = ((uint64_t)x << 16) + q;
    int64_t r = (int64_t)(((uint64_t)u << 16) | (lo & 0xFFFFu)) - (int64_t)mr_umul64(q, q);
    if (r < 0) {
        r += (int64_t)(2u * s - 1u);
        s--;
    }
    *rem = (uint64_t)r;
    return (uint32_t)s;
}

/* floor(n / sq), n = 2^61 + floor(sq / 2), for sq in [2^31, 2^32) (the
 * quotient of mr_rsqrt64): with h = floor(sq / 2) in [2^30, 2^31) (a
 * prepared divisor with s = 0), q0 = floor(floor(n / 2) / h) = floor(n /
 * (2 h)); sq = 2 h or 2 h + 1, and n / (2 h) - n / (2 h + 1) = n / (2 h (2 h
 * + 1)) < 1 (n < 2^62 < 2 h (2 h + 1)), so the quotient is q0 or q0 - 1,
 * q0 - 1 exactly when q0 sq > n (q0 sq < 2^30 2^32 in uint64).
 * (tests/test_softdiv.c: against the 64-bit division.) */
static inline uint32_t mr_rsqrt_quot_soft(uint32_t sq)
{
    const uint32_t h = sq >> 1;
    const mr_divisor v = mr_divisor_norm(h, 0);
    uint64_t n = ((uint64_t)1 << 61) + h;
    uint32_t r, q = mr_udiv64_by(&v, n >> 1, &r);
    if (mr_umul64(q, sq) > n)
        q--;
    return q;
}
#endif

/* a / d truncated toward zero (C), d > 0; *rem = a % d (the sign of a). */
static inline int64_t mr_sdiv64(int64_t a, int64_t d, int64_t *rem)
{
#if MR_SOFT_DIV
    uint64_t ua = a < 0 ? 0u - (uint64_t)a : (uint64_t)a;
    if ((uint64_t)d <= 0xFFFFFFFFu && (ua >> 32) < (uint64_t)d) {
        uint32_t r, q = mr_udiv64_32(ua, (uint32_t)d, &r);
        if (a < 0) {
            *rem = -(int64_t)r;
            return -(int64_t)q;
        }
        *rem = r;
        return q;
    }
#elif MR_HW_DIV32
    /* |a| by d; a dividend and divisor of 32 bits take one 32-bit divide
     * inline (the edge walks' quotients), the rest mr_udiv64. The
     * negations are modulo 2^64 (a = -2^63, d = 1: q = 2^63). */
    uint64_t ua = a < 0 ? 0u - (uint64_t)a : (uint64_t)a, q, r;
    if (((ua | (uint64_t)d) >> 32) == 0) {
        uint32_t n32 = (uint32_t)ua, d32 = (uint32_t)d, q32 = n32 / d32;
        q = q32;
        r = n32 - q32 * d32;
    } else {
        q = mr_udiv64(ua, (uint64_t)d, &r);
    }
    if (a < 0) {
        *rem = (int64_t)(0u - r);
        return (int64_t)(0u - q);
    }
    *rem = (int64_t)r;
    return (int64_t)q;
#endif
#if !MR_HW_DIV32
    *rem = a % d; /* NOLINT(clang-analyzer-core.DivideZero): d > 0 (contract) */
    return a / d;
#endif
}

/* mr_sdiv64(a, d, rem) with d prepared by mr_divisor_prep(d) (or
 * mr_divisor_x2 of the prep of d / 2). */
static inline __attribute__((always_inline)) int64_t mr_sdiv64_by(const mr_divisor *v, int64_t a,
                                                                  int64_t d, int64_t *rem)
{
#if MR_SOFT_DIV
    uint64_t ua = a < 0 ? 0u - (uint64_t)a : (uint64_t)a;
    if (v->dn != 0 && (ua >> 32) < (uint64_t)d) {
        uint32_t r, q = mr_udiv64_by(v, ua, &r);
        if (a < 0) {
            *rem = -(int64_t)r;
            return -(int64_t)q;
        }
        *rem = r;
        return q;
    }
#elif MR_HW_DIV32
    /* dn != 0: d < 2^32; a quotient of 32 bits from one 32-bit divide
     * (dividend of 32 bits) or mr_udiv64_norm with the prepared dn, s */
    uint64_t ua = a < 0 ? 0u - (uint64_t)a : (uint64_t)a;
    uint32_t h = (uint32_t)(ua >> 32);
    if (v->dn != 0 && h < (uint32_t)d) {
        uint32_t r, q;
        if (h == 0) {
            q = (uint32_t)ua / (uint32_t)d;
            r = (uint32_t)ua - q * (uint32_t)d;
        } else {
            q = mr_udiv64_norm(v->dn, v->s, ua, &r);
        }
        if (a < 0) {
            *rem = -(int64_t)r;
            return -(int64_t)q;
        }
        *rem = r;
        return q;
    }
#else
    (void)v;
#endif
    return mr_sdiv64(a, d, rem);
}

#define MR_CAP_BIT(cap) (1u << (cap))
#define MR_ENABLED(ctx, cap) (((ctx)->st.enables & MR_CAP_BIT(cap)) != 0)
#define MR_NO_VERT 0xFFFFu
/* mr_vcache_entry.key of an empty slot: no array index (indices are <
 * vertex_count <= 65535) */
#define MR_VC_EMPTY 0xFFFFu

/* ------------------------------------------------------------------ */
/* Matrices (mr_matrix.c)                                               */
/* ------------------------------------------------------------------ */
void mr_mat4_identity(mr_mat4 *m);
/* out = a * b (out may alias neither). Elements accumulate in 64 bits and
 * round once; saturate to the Q16 range. */
void mr_mat4_mul(mr_mat4 *out, const mr_mat4 *a, const mr_mat4 *b);
/* out = m * v for a 4-component Q16 vector (64-bit accumulation, one
 * rounding per component, saturated). */
void mr_mat4_transform(const mr_mat4 *m, const mr_q16_t v[4], mr_q16_t out[4]);
/* out = upper 3x3 of m times v (for normals and directions). */
void mr_mat3_transform(const mr_q16_t m9[9], const mr_q16_t v[3], mr_q16_t out[3]);
/* Inverse transpose of the upper 3x3 of m, row-major m9[row*3+col], Q16.
 * A singular matrix gives the zero matrix. */
void mr_mat4_normal_matrix(const mr_mat4 *m, mr_q16_t m9[9]);
/* Recompute ctx->mvp and ctx->nmat if ctx->derived_dirty. */
void mr_matrix_update(mr_ctx *ctx);
/* clip = projection * modelview * obj (obj and clip Q16; clip may alias
 * obj), from ctx->mvp: call after mr_matrix_update. The product matrix
 * keeps 31 significant bits per element and the four products accumulate
 * in 64 bits; each clip component is rounded once (half up, saturated).
 * Error: 0.5 LSB of rounding plus 2^-31 relative of each term
 * |(P * MV)[r][j] * obj[j]|. */
void mr_matrix_clip(const mr_ctx *ctx, const mr_q16_t obj[4], mr_q16_t clip[4]);
/* mr_matrix_clip prepared for vertices with w = 1 (3-component arrays),
 * once per draw call: the w column's term of each row, (m * 2^16) >> sh,
 * is the same for every vertex and is folded, with the row's rounding
 * bias 2^(f-1), into k[r]. Rows whose result exponent f is negative (a
 * product matrix element >= 2^31 of a clip unit) have no such form: then
 * mr_matrix_clip_prep returns 0 and the caller uses mr_matrix_clip. */
typedef struct mr_clipprep {
    int32_t m[4][3];   /* [row][x, y, z] mantissas, 0 for a dropped term */
    uint8_t sh[4][3];  /* their shifts, 2..61 (0 with m = 0) */
    uint8_t f[4];      /* result shifts, 0..62 */
    int64_t k[4];      /* |k| < 2^60 + 2^61 */
} mr_clipprep;
int mr_matrix_clip_prep(const mr_ctx *ctx, mr_clipprep *xp);
/* mr_matrix_clip(ctx, {obj[0], obj[1], obj[2], 2^16}, clip), the same
 * integers: three terms < 2^60 each plus |k| < 2^60 + 2^61 stay below
 * 2^63 (the bounds of mr_matrix_clip). */
static inline __attribute__((always_inline)) void
mr_matrix_clip_w1(const mr_clipprep *xp, const mr_q16_t obj[3], mr_q16_t clip[4])
{
    const int32_t o0 = obj[0], o1 = obj[1], o2 = obj[2];
    /* unrolled by hand: the four rows stay in registers */
#define MR_CW1_ROW(r)                                                        \
    mr_sat32(((mr_smul64(xp->m[r][0], o0) >> xp->sh[r][0]) +                 \
              (mr_smul64(xp->m[r][1], o1) >> xp->sh[r][1]) +                 \
              (mr_smul64(xp->m[r][2], o2) >> xp->sh[r][2]) + xp->k[r]) >>     \
             xp->f[r])
    mr_q16_t c0 = MR_CW1_ROW(0), c1 = MR_CW1_ROW(1), c2 = MR_CW1_ROW(2);
    mr_q16_t c3 = MR_CW1_ROW(3);
#undef MR_CW1_ROW
    clip[0] = c0;
    clip[1] = c1;
    clip[2] = c2;
    clip[3] = c3;
}
/* A row of mr_matrix_clip_w1 with one term, sat32((floor(m o / 2^s) +
 * k) >> f) for 1 <= s, 1 <= s + f = t <= 31 and |k| < 2^(62 - s), as
 * sat32((m o + K) >> t) with K = k 2^s = kh 2^32 + kl: floor((floor(p /
 * 2^s) + k) / 2^f) = floor((p + k 2^s) / 2^(s+f)) for integers p, k
 * (floor(x / 2^s) + k = floor((x + k 2^s) / 2^s), and two floored
 * divisions by powers of two are one), and |p + K| < 2^62 + 2^62 as |p| =
 * |m o| <= 2^31 2^31, so the sum is exact in 64 bits (here in 32-bit
 * halves with the low one's carry, nt = 32 - t); the shifted value is
 * an int32 exactly when its high half is the low half's sign, else it
 * saturates by the high half's sign. (tests/test_softdiv.c: against the
 * 64-bit form.) */
static inline int32_t mr_clip_row1(int32_t m, int32_t o, uint32_t kl, uint32_t kh,
                                   unsigned t, unsigned nt)
{
    int64_t p = mr_smul64(m, o);
    uint32_t lo = (uint32_t)p, hi = (uint32_t)((uint64_t)p >> 32), rl;
    int32_t rh;
#if defined(MR_SMUL64_T1) && MR_SMUL64_T1
    /* the same in Thumb-1 (GCC's carry is a compare and three more) */
    __asm__(MR_SMUL64_UNIFIED
            "adds  %[lo], %[lo], %[kl]\n\t"
            "adcs  %[hi], %[kh]\n\t"
            "movs  %[rh], %[hi]\n\t"
            "asrs  %[rh], %[t]\n\t"
            "lsrs  %[lo], %[t]\n\t"
            "lsls  %[hi], %[nt]\n\t"
            "orrs  %[hi], %[lo]" MR_SMUL64_DIVIDED
            : [lo] "+l"(lo), [hi] "+l"(hi), [rh] "=&l"(rh)
            : [kl] "l"(kl), [kh] "l"(kh), [t] "l"(t), [nt] "l"(nt)
            : "cc");
    rl = hi;
#else
    uint32_t pl = lo;
    lo += kl;
    hi += kh + (lo < pl);
    rl = (lo >> t) | (hi << nt);
    rh = (int32_t)hi >> t;
#endif
    /* -(rl >> 31): rl's sign as 0 or -1 (no signed shift) */
    return rh == -(int32_t)(rl >> 31) ? (int32_t)rl : rh < 0 ? INT32_MIN : INT32_MAX;
}
/* The arguments of mr_clip_row1 but o = obj[j] (mr_geom.c's one-term
 * rows; the offsets are mr_clip_row1_t1's) */
typedef struct mr_clip_row1_t {
    int32_t m;        /* offset 0 */
    uint32_t kl, kh;  /* 4, 8 */
    uint8_t j, t, nt; /* 12, 13, 14 */
} mr_clip_row1_t;
#if defined(MR_SMUL64_T1) && MR_SMUL64_T1
/* mr_clip_row1(r->m, obj[r->j], r->kl, r->kh, r->t, r->nt) in one block of
 * Thumb-1 on 5 scratch registers (GCC moved mr_smul64's 7 through high
 * registers and the stack, ~14 instructions a row; mr_geom.c's
 * clip_w1_halves). The product as mr_smul64's C steps: a = ah 2^16 + al,
 * o = bh 2^16 + bl, ll = al bl, mid = ah bl + (ll >> 16), mid2 = al bh +
 * (mid mod 2^16), hi = ah bh + (mid >> 16) + (mid2 >> 16) (each in int32
 * by mr_smul64's bounds), and the low word, instead of a third multiply,
 * lo = (ll mod 2^16) + mid2 2^16 mod 2^32: a o = ll + (ah bl + al bh) 2^16
 * = (ll mod 2^16) + (mid + al bh) 2^16 = (ll mod 2^16) + (mid2 + (mid -
 * mid mod 2^16)) 2^16, and the last term is 0 mod 2^32. Then
 * mr_clip_row1's sum and shifts; its saturation rh < 0 ? INT32_MIN :
 * INT32_MAX as (2^31 - 1) - (rh >> 31) mod 2^32. (make t1-clip-check: against
 * mr_clip_row1 on the Cortex-M0.) */
static inline int32_t mr_clip_row1_t1(const mr_clip_row1_t *r, const int32_t *obj)
{
    uint32_t a, b, al, bl, t;
    __asm__(MR_SMUL64_UNIFIED
            "ldrb  %[b], [%[r], #12]\n\t"
            "lsls  %[b], %[b], #2\n\t"
            "ldr   %[b], [%[o], %[b]]\n\t"
            "ldr   %[a], [%[r], #0]\n\t"
            "uxth  %[al], %[a]\n\t"
            "asrs  %[a], %[a], #16\n\t"
            "uxth  %[bl], %[b]\n\t"
            "asrs  %[b], %[b], #16\n\t"
            "movs  %[t], %[al]\n\t"
            "muls  %[t], %[bl], %[t]\n\t"   /* ll */
            "muls  %[al], %[b], %[al]\n\t"  /* al bh */
            "muls  %[bl], %[a], %[bl]\n\t"  /* ah bl */
            "muls  %[a], %[b], %[a]\n\t"    /* ah bh */
            "lsrs  %[b], %[t], #16\n\t"
            "adds  %[bl], %[bl], %[b]\n\t"  /* mid */
            "uxth  %[b], %[bl]\n\t"
            "adds  %[al], %[al], %[b]\n\t"  /* mid2 */
            "asrs  %[bl], %[bl], #16\n\t"
            "adds  %[a], %[a], %[bl]\n\t"
            "asrs  %[b], %[al], #16\n\t"
            "adds  %[a], %[a], %[b]\n\t"    /* hi */
            "uxth  %[t], %[t]\n\t"
            "lsls  %[al], %[al], #16\n\t"
            "orrs  %[al], %[al], %[t]\n\t"  /* lo */
            "ldr   %[b], [%[r], #4]\n\t"
            "ldr   %[bl], [%[r], #8]\n\t"
            "adds  %[al], %[al], %[b]\n\t"
            "adcs  %[a], %[a], %[bl]\n\t"   /* + K */
            "ldrb  %[b], [%[r], #13]\n\t"
            "movs  %[bl], %[a]\n\t"
            "asrs  %[bl], %[bl], %[b]\n\t"  /* rh */
            "lsrs  %[al], %[al], %[b]\n\t"
            "ldrb  %[b], [%[r], #14]\n\t"
            "lsls  %[a], %[a], %[b]\n\t"
            "orrs  %[a], %[a], %[al]\n\t"   /* rl */
            "asrs  %[b], %[a], #31\n\t"
            "cmp   %[b], %[bl]\n\t"
            "beq   1f\n\t"
            "asrs  %[bl], %[bl], #31\n\t"
            "movs  %[a], #1\n\t"
            "lsls  %[a], %[a], #31\n\t"
            "subs  %[a], %[a], #1\n\t"
            "subs  %[a], %[a], %[bl]\n"
            "1:" MR_SMUL64_DIVIDED
            : [a] "=&l"(a), [b] "=&l"(b), [al] "=&l"(al), [bl] "=&l"(bl), [t] "=&l"(t)
            : [r] "l"(r), [o] "l"(obj)
            : "cc", "memory");
    return (int32_t)a;
}
#endif
/* Reset stacks to identity (called by mr_init). */
void mr_matrix_init(mr_state *st);
#define MR_DIRTY_MVP 1u
#define MR_DIRTY_NMAT 2u

/* ------------------------------------------------------------------ */
/* Lighting (mr_light.c)                                                */
/* ------------------------------------------------------------------ */
/* GL defaults for lights, materials and the light model. */
void mr_light_init(mr_state *st);
/* The GL 1.x lit colour of one vertex (GL 1.5 section 2.14.1):
 * eye = eye-space position (w included), n = eye-space normal (already
 * normalized if MR_NORMALIZE is on; the caller negates nothing: `back`
 * selects the back material and negates n internally). out = RGBA in Q16,
 * each clamped to [0, 1]; alpha = material diffuse alpha. */
void mr_light_vertex(const mr_ctx *ctx, const mr_q16_t eye[4],
                     const mr_q16_t n[3], int back, mr_q16_t out[4]);
/* 0 when mr_light_vertex reads nothing of `eye` with the current state
 * (every enabled light directional, infinite viewer): the caller may then
 * pass any eye position. */
int mr_light_needs_eye(const mr_ctx *ctx);
/* 1 when every enabled light is directional without a spot cutoff and
 * the viewer is infinite: then mr_light_vertex_dir(ctx, n, back, base,
 * out) gives mr_light_vertex's colour (it needs no eye
 * position), base from mr_light_dir_base with the same state. */
int mr_light_all_directional(const mr_ctx *ctx);
/* base[face][c] for face < faces (1 or 2): 2^16 (scene[c] + the ambient
 * products prod[face][0][c] of the enabled lights) of material face, Q32
 * (the vertex-independent part of the colour sums) */
void mr_light_dir_base(const mr_ctx *ctx, int faces, int64_t base[2][3]);
void mr_light_vertex_dir(const mr_ctx *ctx, const mr_q16_t n[3], int back,
                         const int64_t base[2][3], mr_q16_t out[4]);

/* ------------------------------------------------------------------ */
/* Clipping (mr_clip.c)                                                 */
/* ------------------------------------------------------------------ */
/* Outcode bits, one per clip plane. */
#define MR_CLIP_XMIN 0x01 /* x < -w */
#define MR_CLIP_XMAX 0x02 /* x >  w */
#define MR_CLIP_YMIN 0x04 /* y < -w */
#define MR_CLIP_YMAX 0x08 /* y >  w */
#define MR_CLIP_ZMIN 0x10 /* z < -w (near) */
#define MR_CLIP_ZMAX 0x20 /* z >  w (far)  */
/* 6-bit outcode of a clip-space point, integer compares only. */
uint8_t mr_clip_outcode(const mr_q16_t c[4]);

/* A vertex of a clipped polygon: clip coordinates and the weights of the
 * original triangle's vertices (sum 1, Q30) used to interpolate colours. */
typedef struct mr_clipv {
    mr_q16_t c[4];
    mr_q30_t wt[3];
} mr_clipv;
#define MR_CLIP_MAX_VERTS 9
/* Clips the convex polygon v[0..n-1] (in place, room for
 * MR_CLIP_MAX_VERTS) against the planes named in `planes` by plane-line
 * intersection a = n.(p0 - p1) / n.(p2 - p1). The intersection of an edge is
 * computed from its inside end to its outside end, so two triangles sharing
 * an edge get bit-identical new vertices. Returns the new vertex count
 * (0 = fully outside, < 3 = degenerate). */
int mr_clip_polygon(mr_clipv *v, int n, uint8_t planes);
/* Homogeneous Liang-Barsky clip of the segment a..b against `planes`.
 * Returns 0 if rejected; otherwise 1 and the parameters t0 <= t1 in Q30
 * (point = a + t (b - a)). */
int mr_clip_line(const mr_q16_t a[4], const mr_q16_t b[4], uint8_t planes,
                 mr_q30_t *t0, mr_q30_t *t1);
/* Details (mr_clip.c): polygon planes are taken in the fixed order ZMIN,
 * ZMAX, XMIN, XMAX, YMIN, YMAX; t = d_in / (d_in - d_out) in Q30 (rounded)
 * from 64-bit plane distances; a new vertex is snapped exactly onto its
 * plane and clamped inside every other plane its two ends are inside of,
 * so it is never outside a plane it should not cross; weights that are 0
 * at both ends stay 0 and the weights keep their sum. mr_clip_line rounds
 * t0 up and t1 down (within 1 LSB of the exact values, never outside the
 * exact interval). For lines, clip only near/far (and a guard band) in
 * clip space: mr_line_bin clips the x/y window itself, pixel-exactly. */

/* ------------------------------------------------------------------ */
/* The bin (mr_bin.c): a caller-owned byte store holding, in submission   */
/* order, the primitives of one geometry pass.                            */
/* Vertex slots grow up from the start, primitive records grow down from  */
/* the end; the pass is full when they meet.                              */
/* ------------------------------------------------------------------ */
typedef struct mr_bvert {
    uint16_t x_q4, y_q4; /* window position, Q12.4, inside the viewport */
    uint16_t z16;        /* window depth */
    uint16_t invw_m;     /* 1/w = invw_m * 2^(invw_e - 46), invw_m in [2^15, 2^16) */
    uint8_t r, g, b;     /* lit / current colour, 0..255 */
    uint8_t invw_e;
} mr_bvert;

/* Primitive record: three 14-bit vertex indices; bits 15..14 of v[0] hold
 * the kind. Triangles store the provoking vertex last (v[2]); lines use
 * v[0], v[1] and keep the provoking one in v[2]; points use v[0].
 * State records carry raster flags in v[1] (low 16) and v[2] (high 16). */
typedef struct mr_bprim {
    uint16_t v[3];
} mr_bprim;
#define MR_BK_TRI 0u
#define MR_BK_LINE 1u
#define MR_BK_POINT 2u
#define MR_BK_STATE 3u
#define MR_BK_SHIFT 14
#define MR_BV_MASK 0x3FFFu
#define MR_BIN_MAX_VERTS 16383u

/* Raster flags (state records). */
#define MR_RF_DEPTH_TEST 0x0001u /* GL_LESS test */
#define MR_RF_DEPTH_WRITE 0x0002u
#define MR_RF_FLAT 0x0004u       /* flat: colour of the provoking vertex */
#define MR_RF_PERSP 0x0008u      /* perspective-correct colour */
#define MR_RF_DITHER 0x0010u
#define MR_RF_2D 0x0020u         /* screen-space overlay primitive (no depth) */
#define MR_RF_PHONG 0x0040u      /* MR_CFG_PHONG: per-fragment lighting (below) */
#define MR_RF_PHONG_BACK 0x0080u /* ... of the back face (two-sided lighting) */

/* Reserve n consecutive vertex slots; returns the first index, or
 * MR_NO_VERT (and sets ctx->bin_full) when the pass is full. */
static inline uint16_t mr_bin_alloc_verts(mr_ctx *ctx, unsigned n);
static inline mr_bvert *mr_bin_vert(mr_ctx *ctx, uint16_t i);
/* Append a primitive; returns 0, or -1 when full (sets ctx->bin_full). */
static inline int mr_bin_push(mr_ctx *ctx, unsigned kind, uint16_t v0, uint16_t v1,
                              uint16_t v2);
/* Append a state record if `flags` differs from the last one binned. */
static inline int mr_bin_state(mr_ctx *ctx, uint32_t flags);

/* The four above, inline (20-40 instructions per binned triangle and per
 * lit vertex as calls). Vertex slots (MR_BIN_VERT_BYTES each) from the
 * start of the pass's bytes upwards, primitive records
 * (MR_BIN_PRIM_BYTES) from its end downwards, record i at end - (i + 1)
 * MR_BIN_PRIM_BYTES; the pass is full when a request would make them
 * overlap (vn <= bin_vcap, pn <= bin_pcap: the products stay below
 * 2^32). */
static inline int mr__bin_fits(const mr_ctx *ctx, uint32_t vn, uint32_t pn)
{
    return vn <= ctx->bin_vcap && pn <= ctx->bin_pcap &&
           vn * MR_BIN_VERT_BYTES + pn * MR_BIN_PRIM_BYTES <= ctx->bin_bytes;
}

static inline uint16_t mr_bin_alloc_verts(mr_ctx *ctx, unsigned n)
{
    uint32_t vn = (uint32_t)ctx->bin_vn + n;
    if (ctx->bin_full || !mr__bin_fits(ctx, vn, ctx->bin_pn)) {
        ctx->bin_full = 1;
        return MR_NO_VERT;
    }
    uint16_t first = ctx->bin_vn;
    ctx->bin_vn = (uint16_t)vn;
    return first;
}

static inline mr_bvert *mr_bin_vert(mr_ctx *ctx, uint16_t i)
{
    MR_ASSERT(i < ctx->bin_vn);
    return (mr_bvert *)ctx->tgt.bin + i;
}

static inline int mr_bin_push(mr_ctx *ctx, unsigned kind, uint16_t v0, uint16_t v1,
                              uint16_t v2)
{
    uint32_t pn = (uint32_t)ctx->bin_pn + 1u;
    /* mr__bin_fits(ctx, bin_vn, pn) without its vn <= bin_vcap: bin_vn
     * is set only by mr_bin_reset (0) and by mr_bin_alloc_verts after
     * that test, and bin_vcap only by mr_bin_reset, so it always holds */
    if (ctx->bin_full || pn > ctx->bin_pcap ||
        (uint32_t)ctx->bin_vn * MR_BIN_VERT_BYTES + pn * MR_BIN_PRIM_BYTES > ctx->bin_bytes) {
        ctx->bin_full = 1;
        return -1;
    }
    uint8_t *end = (uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    mr_bprim *p = (mr_bprim *)(void *)(end - pn * MR_BIN_PRIM_BYTES);
    p->v[0] = (uint16_t)((kind << MR_BK_SHIFT) | (v0 & MR_BV_MASK));
    p->v[1] = v1;
    p->v[2] = v2;
    ctx->bin_pn = (uint16_t)pn;
    if (kind != MR_BK_STATE)
        ctx->stats.prims_binned++;
    return 0;
}

static inline int mr_bin_state(mr_ctx *ctx, uint32_t flags)
{
    if (flags == ctx->raster_flags)
        return 0;
    if (mr_bin_push(ctx, MR_BK_STATE, 0, (uint16_t)(flags & 0xFFFFu),
                    (uint16_t)(flags >> 16)) != 0)
        return -1;
    ctx->raster_flags = flags;
    return 0;
}
/* Primitive i of this pass, in submission order. */
const mr_bprim *mr_bin_prim(const mr_ctx *ctx, uint16_t i);
void mr_bin_reset(mr_ctx *ctx);

/* ------------------------------------------------------------------ */
/* Band rasterization (mr_raster.c, mr_line.c)                           */
/* ------------------------------------------------------------------ */
typedef struct mr_rband {
    uint8_t *color;      /* row 0 of the band */
    mr_z16_t *depth;     /* row 0 of the band depth, or NULL */
    uint32_t pitch;      /* colour bytes per row */
    uint16_t width;      /* frame width, px */
    int16_t y0;          /* frame row of band row 0 */
    int16_t row_lo, row_hi; /* frame rows to draw: [row_lo, row_hi) */
    uint8_t format;
    uint32_t flags;      /* current MR_RF_* */
} mr_rband;

/* Draw one binned triangle / line / point into the band's rows. */
void mr_raster_tri(const mr_rband *rb, const mr_bvert *a, const mr_bvert *b,
                   const mr_bvert *c);
void mr_line_draw(const mr_rband *rb, mr_ctx *ctx, const mr_bprim *p);
/* Triangle setup cache (mr_raster.c; memory: the bin's free middle, set
 * up by mr_frame.c per pass): a triangle that continues below a band keeps
 * its exact edge walks and plane sums for the next band, in entry
 * id & (n - 1) (n a power of two). Pixels are those of mr_raster_tri. */
typedef struct mr_tcache {
    void *mem;       /* n entries of mr_raster_tcache_entry_bytes() */
    uint32_t n;      /* 0 or a power of two */
    uint32_t stored; /* set when an entry was written */
} mr_tcache;
uint32_t mr_raster_tcache_entry_bytes(void);
void mr_raster_tcache_reset(mr_tcache *tc);
/* Triangle record p (MR_BK_TRI) of vertex slots bv, primitive id. */
void mr_raster_tri_cached(const mr_rband *rb, mr_tcache *tc, uint32_t id,
                          const mr_bvert *bv, const mr_bprim *p);
/* The carry cache of a pass without a setup cache (mr_frame.c): entries
 * of mr_raster_carry_entry_bytes() in bin bytes no later band reads,
 * linked in bin order by their tags (the entry's first uint32_t: id +
 * (next entry << 16), MR_CARRY_END: none; MR_TAG_NONE: free). */
#define MR_CARRY_END 0xFFFFu
uint32_t mr_raster_tri_carry(const mr_rband *rb, void *slot, const mr_bvert *bv,
                             const mr_bprim *p);
uint32_t mr_raster_carry_entry_bytes(void);
uint32_t mr_raster_tri_into(const mr_rband *rb, void *slot, uint32_t id, const mr_bvert *bv,
                            const mr_bprim *p);
/* The live-list walk of a band (mr_frame.c's primitive lists; tc->n >
 * 0): draws the entries L[0 .. ln) in bin order and keeps the live ones,
 * compacted, in L[0 .. kept). A finished entry (row bytes rows[2 id + 1]
 * < blo) is dropped, a state record sets rb->flags, a triangle is drawn
 * as by mr_raster_tri_cached and leaves the list in the band where it
 * ends, lines, points and Phong triangles as mr_frame.c's draw_prim
 * draws them. */
typedef struct mr_walk {
    mr_ctx *ctx;
    uint16_t *L;         /* the live list (primitive ids) */
    unsigned ln, kept;
    const uint8_t *rows; /* per-primitive row bytes (mr_frame.c) */
    unsigned blo;        /* the band's first row byte */
    const mr_bvert *bv;  /* the pass's vertex slots */
    const uint8_t *bend; /* end of the bin: record i at bend - (i + 1) records */
} mr_walk;
void mr_raster_walk(mr_rband *rb, mr_tcache *tc, mr_walk *w);

void mr_line_point(const mr_rband *rb, const mr_bvert *v);
/* Lines (mr_line.c). Pixel rule: CONVENTIONS, Lines; details at the top
 * of mr_line.c. Window x/y clipping happens at bin time, pixel-exactly;
 * the caller clips only near/far (and a guard band) in clip space.
 *
 * Bins the window-space line a..b: x, y in px Q16 (snapped to Q4 here,
 * clamped to +-MR_LINE_Q4_MAX), z in [0, 1] Q16; colours of the two ends
 * (for flat shading the caller passes the provoking colour in both);
 * flat_second: the provoking end is b (GL's last-vertex convention), else
 * a; its colour is the one drawn under MR_RF_FLAT. The frame width and the
 * pass rows [pass_y0, pass_y1) (or the whole frame when pass_y1 <=
 * pass_y0) are the window; clipped with mr_clip2d_lb. Returns 1 binned, 0
 * nothing to draw, -1 bin full (ctx->bin_full set). */
int mr_line_bin(mr_ctx *ctx, const mr_q16_t a_win[3], const mr_q16_t b_win[3],
                const uint8_t rgb_a[3], const uint8_t rgb_b[3], int flat_second);
/* Bins a GL point (1 px, the pixel containing the point) at win (as above):
 * one ordinary mr_bvert and an MR_BK_POINT record (v[0] = v[1] = v[2]).
 * Returns 1, 0 (outside the frame / pass rows), -1 full. */
int mr_line_bin_point(mr_ctx *ctx, const mr_q16_t win[3], const uint8_t rgb[3]);
/* The same with Q4 ends (a[0] = x, a[1] = y, |.| <= MR_LINE_Q4_MAX),
 * 16-bit depths, end colours, the flat colour cf and the 2D clipper used
 * for the window (MR_LINE_CLIP_CS / _LB; the pixels are the same). */
int mr_line_bin_q4(mr_ctx *ctx, const int32_t a[2], const int32_t b[2],
                   uint16_t za, uint16_t zb, const uint8_t ca[3],
                   const uint8_t cb[3], const uint8_t cf[3], int clipper);
int mr_line_bin_point_q4(mr_ctx *ctx, int32_t x, int32_t y, uint16_t z,
                         const uint8_t rgb[3]);
/* Bins a flat box of the pixels [x0, x1) x [y0, y1) (frame coordinates,
 * clipped here to the frame and the pass rows) as an MR_BK_LINE record
 * with MR_LR_BOX (1 slot). */
int mr_line_bin_box(mr_ctx *ctx, int32_t x0, int32_t y0, int32_t x1,
                    int32_t y1, const uint8_t rgb[3]);
/* The frame rows [*r0, *r1] (inclusive, exact) that an MR_BK_LINE or
 * MR_BK_POINT record draws into (for grouping primitives by band). */
void mr_line_rows(mr_ctx *ctx, const mr_bprim *p, int *r0, int *r1);
#define MR_LINE_CLIP_LB 0
#define MR_LINE_CLIP_CS 1
#define MR_LINE_Q4_MAX 524288 /* 2^19: +-32768 px */

/* Line bin record (mr_lrec). An MR_BK_LINE primitive's v[0] names the
 * first of MR_LREC_SLOTS consecutive vertex slots (v[1] = v[0] + 1,
 * v[2] = v[0] + 2) used as 36 raw bytes, not as mr_bvert: only mr_line.c
 * reads them. Multi-byte fields are little-endian; u24/s24 are 3 bytes.
 * They hold the unclipped line's equation and the range of its pixels
 * that lie in the frame (pass rows), so every band restarts the line with
 * its exact error term:
 *   0  flags  MR_LR_YMAJOR | MR_LR_DEC | MR_LR_BOX
 *   1  D      u24  |major delta|, Q4 (1 .. 2^20)
 *   4  DM     s24  minor delta, Q4 (|DM| <= D)
 *   7  U0     u24  |centre of the first stored pixel - start|, major, Q4
 *  10  R0     u24  minor error term there: minor numerator
 *                  qa D + U0 DM = M0 * 16 D + R0, 0 <= R0 < 16 D
 *  13  K0     s16  major index of the first stored pixel
 *  15  N      u16  stored pixels (step t = 0 .. N-1: major K0 +- t,
 *                  numerator += 16 DM per step)
 *  17  M0     s16  minor index of the first stored pixel
 *  19  M1     s16  minor index of the last (band rejection)
 *  21  ZA, 23 ZB   u16 depths of the unclipped ends
 *  25  CA, 28 CB   r, g, b of the ends; 31 CF r, g, b flat colour
 *  34  two spare bytes
 * With MR_LR_BOX (1 slot): 1 r, g, b; 4 x0, 6 x1, 8 y0, 10 y1 (u16,
 * frame pixels [x0, x1) x [y0, y1)). */
#define MR_LREC_SLOTS 3u
#define MR_LR_YMAJOR 0x01u /* major axis is y */
#define MR_LR_DEC 0x02u    /* the major index decreases along the line */
#define MR_LR_BOX 0x04u    /* a filled box, not a line */
#define MR_LR_FLAGS 0
#define MR_LR_D 1
#define MR_LR_DM 4
#define MR_LR_U0 7
#define MR_LR_R0 10
#define MR_LR_K0 13
#define MR_LR_N 15
#define MR_LR_M0 17
#define MR_LR_M1 19
#define MR_LR_ZA 21
#define MR_LR_ZB 23
#define MR_LR_CA 25
#define MR_LR_CB 28
#define MR_LR_CF 31
#define MR_LR_SPARE 34
/* Store one pixel (format packing and dither included), no depth test. */
void mr_raster_put(const mr_rband *rb, int x, int y, uint8_t r, uint8_t g,
                   uint8_t b);
/* Fill rows [row_lo,row_hi) with the clear colour rgb and depth 65535;
 * w565 = mr_raster_clear_word(rgb), made once per frame. */
void mr_raster_clear(const mr_rband *rb, const uint8_t rgb[3], uintptr_t w565);
/* The RGB565 pixel of rgb (as store_px packs it, never dithered) in
 * every 16-bit lane of a word: the RGB565 clear's word pattern. */
uintptr_t mr_raster_clear_word(const uint8_t rgb[3]);

#if MR_CFG_PHONG
/* Phong triangles (mr_phong.c). Bin layout: under a state record with
 * MR_RF_PHONG, an MR_BK_TRI's three vertex indices each name the first of
 * MR_PHONG_SLOTS consecutive slots:
 *   slot +0  an ordinary mr_bvert (x_q4, y_q4, z16, 1/w; r, g, b unused)
 *   slot +1  int32 Q16 eye-space normal nx, ny, nz (as the vertex path:
 *            normal matrix, normalized under MR_NORMALIZE)
 *   slot +2  int32 Q16 eye-space position x/w, y/w, z/w
 * (clipped vertices: the three interpolated with the clip weights). The
 * state record's high 16 bits (v[2]) are the first slot of a material
 * block of MR_PHONG_MAT_SLOTS slots used as 15 int32: ambient rgb,
 * diffuse rgb, specular rgb, scene colour rgb (emission + model ambient *
 * ambient), shininess, diffuse alpha, the MR_LIGHTi enable mask (all Q16
 * but the mask) of the face drawn (MR_RF_PHONG_BACK: the back material).
 * Light parameters are read at raster time (as at the end of the draw
 * callback). */
#define MR_PHONG_SLOTS 3u
#define MR_PHONG_MAT_SLOTS 5u
/* mr_shade_phong is on and so is MR_LIGHTING. */
int mr_phong_on(const mr_ctx *ctx);
/* Eye-space normal and position (e[0..2], e[3..5], Q16) of a vertex. */
void mr_phong_eye(mr_ctx *ctx, const mr_q16_t obj[4], const mr_q16_t nrm[3],
                  int32_t e[6]);
/* Fills the MR_PHONG_SLOTS slots at run for a vertex / a clipped vertex. */
void mr_phong_vertex(mr_ctx *ctx, const mr_q16_t obj[4], const mr_q16_t nrm[3],
                     const mr_pproj *p, mr_bvert *run);
void mr_phong_clipvert(mr_bvert *run, const mr_pproj *p, const mr_q30_t wt[3],
                       const int32_t e[3][6]);
/* The raster flags of a Phong triangle of `face`: flags | MR_RF_PHONG
 * (| _BACK) with the material block's slot in the high 16 bits (binned
 * here unless the last block of the pass holds the same values). */
uint32_t mr_phong_flags(mr_ctx *ctx, uint32_t flags, int face);
/* Draws a Phong triangle (a, b, c: first slots of the runs) into the
 * band's rows [row_lo, row_hi) under rb->flags. */
void mr_phong_tri(mr_ctx *ctx, const mr_rband *rb, const mr_bvert *a,
                  const mr_bvert *b, const mr_bvert *c);
#endif

#if MR_CFG_RAYCAST
/* Ray casting (mr_ray.c): forget the objects and modes (each pass start);
 * draw the rows [row_lo, row_hi) of a band (called before the band's
 * rasterized primitives when ctx->ray.on). */
void mr_ray_begin_pass(mr_ctx *ctx);
void mr_ray_band(mr_ctx *ctx, const mr_rband *rb);
#endif

/* Antialiasing (mr_aa.c, MR_CFG_AA). While a frame runs with
 * ctx->aa.active, ctx->tgt is the sample frame: width, height and band
 * rows doubled, format RGB888, colour and depth in the caller's scratch
 * (mr_frame.c swaps it in at mr_frame_begin and back at mr_frame_end), so
 * the viewport, the clippers and the rasterizers work on samples. The
 * binners keep primitives that cover whole pixels without AA just as
 * wide: lines are binned twice, half a sample either side along their
 * minor axis (2 samples = 1 px wide), points as the 4 sample points
 * +-1/2 sample around them, and the 2D layer's pixel coordinates are
 * doubled (mr_draw2d.c). */
#if MR_CFG_AA
#define MR_AA_ACTIVE(ctx) ((ctx)->aa.active != 0)
/* Swaps the sample frame in (frame begin) / the caller's target back. */
void mr_aa_frame_begin(mr_ctx *ctx);
void mr_aa_frame_end(mr_ctx *ctx);
/* Box-filters the sample rows of pixel rows [py0, py1) in the sample band
 * s (its y0 is 2 * py0) into the caller's band out (format, dither). */
void mr_aa_resolve(const mr_rband *s, const mr_rband *out, int py0, int py1);
#else
#define MR_AA_ACTIVE(ctx) 0
#endif

/* Geometry (mr_geom.c) */
void mr_geom_begin_pass(mr_ctx *ctx);

#endif /* MR_INTERNAL_H */
