/*
 * mr_geom.c - vertex fetch, primitive assembly, clipping, culling, lighting
 * and binning: everything that runs once per frame (per geometry pass).
 *
 * A vertex is transformed to clip space once when it arrives (immediate
 * mode) or when its index is first met (indexed mode, through the
 * post-transform cache). It is lit lazily, only when a primitive that uses
 * it survives culling, once per face it is seen with, and stored in the bin
 * then: culled and rejected geometry costs no bin space and no lighting.
 */
#include "mr_internal.h"

/* MR_GEOM_FAST: mr_config.h */
/* The hot paths of indexed triangles are inlined into their loop (-Os:
 * left to the compiler, one copy of each). */
#if defined(__OPTIMIZE_SIZE__)
#define MR_HOT static inline
#else
#define MR_HOT static inline __attribute__((always_inline))
#endif

/* A vertex reference during assembly. */
typedef struct vref {
    mr_pproj *p;          /* projected data, bin indices written back here */
    const mr_pvert *pv;   /* immediate mode source, or NULL */
    uint16_t index;       /* array index when pv == NULL */
} vref;

/* i % 3 (vertex number -> slot of the assembly ring). Without a hardware
 * divide (a call of ~50 instructions) i < 2^16 takes floor(i / 3) =
 * (i 43691) >> 17, exact for every i < 2^16 (i 43691 < 2^32). */
static inline unsigned mod3(unsigned i)
{
#if MR_SOFT_DIV
    if (i < 0x10000u)
        return i - 3u * ((i * 43691u) >> 17);
#endif
    return i % 3u;
}

void mr_geom_begin_pass(mr_ctx *ctx)
{
    ctx->in_begin = 0;
    ctx->imm_count = 0;
    /* the vertex cache is read inside draw_indexed only, which empties
     * it first */
}

/* ------------------------------------------------------------------ */
/* Projection                                                           */
/* ------------------------------------------------------------------ */
static uint16_t clamp_u16(int64_t v, int64_t hi)
{
    return (uint16_t)(v < 0 ? 0 : v > hi ? hi : v);
}

/* 1/w of project() for 1 <= w < 2^31 into p->invw_m, p->invw_e; dw is w
 * prepared by mr_divisor_prep (used only without a hardware divide or
 * with MR_HW_DIV32). */
static inline __attribute__((always_inline)) void mr_invw(int64_t w, const mr_divisor *dw,
                                                          mr_pproj *p)
{
#if MR_SOFT_DIV
    /* the same mantissa and exponent without the 62-bit quotient
     * (mr_invw_soft, checked against it for every w < 2^31) */
    (void)w;
    mr_invw_soft(dw, &p->invw_m, &p->invw_e);
#elif MR_HW_DIV32
    /* the same without the 64-bit divide: one digit step (mr_invw_hw,
     * checked against it for every w < 2^22 and at random) */
    (void)w;
    mr_invw_hw(dw, &p->invw_m, &p->invw_e);
#else
    (void)dw;
    uint64_t v = ((uint64_t)1 << 62) / (uint64_t)w; /* 2^31 .. 2^62 */
    /* smallest e with v >> e < 2^16: the bit length of v minus 16 */
    int e = 48 - __builtin_clzll(v);
    if (e < 0)
        e = 0;
    p->invw_m = (uint16_t)(v >> e);
    p->invw_e = (uint8_t)e;
#endif
}

/* Viewport transform of an inside clip-space point (w > 0):
 * x_q4 = (x/w + 1) * W/2 * 16, y_q4 = (1 - y/w) * H/2 * 16 (row 0 on top),
 * z16 = (z/w + 1) / 2 * 65535, each rounded to nearest. 1/w is kept as a
 * 16-bit mantissa and exponent (see mr_bvert). */
static void project(const mr_ctx *ctx, const mr_q16_t c[4], mr_pproj *p)
{
    int64_t w = c[3];
    if (w < 1)
        w = 1;
    int64_t W8 = (int64_t)ctx->tgt.width_px * 8;
    int64_t H8 = (int64_t)ctx->tgt.height_px * 8;
    int64_t half = w / 2;
    /* A 4096 px frame's far edge (65536) does not fit Q12.4: it becomes
     * 4095.9375, which leaves the coverage of every pixel centre unchanged. */
    /* mr_sdiv64_by: the C quotient (fast without a hardware divide, w
     * prepared once) */
    int64_t r;
    mr_divisor dw = mr_divisor_prep(w), d2w = mr_divisor_x2(&dw);
    int64_t px = (int64_t)c[0] + w, py = w - (int64_t)c[1];
#if MR_MUL32_ONLY
    /* W8, H8 < 2^19: a factor in [0, 2^32) takes the inline 32x32->64
     * product (the common inside point), else the generic one */
    px = (uint64_t)px <= 0xFFFFFFFFu ? (int64_t)mr_umul64((uint32_t)px, (uint32_t)W8)
                                     : px * W8;
    py = (uint64_t)py <= 0xFFFFFFFFu ? (int64_t)mr_umul64((uint32_t)py, (uint32_t)H8)
                                     : py * H8;
#else
    px *= W8;
    py *= H8;
#endif
    p->x_q4 = clamp_u16(mr_sdiv64_by(&dw, px + half, w, &r), W8 * 2 > 65535 ? 65535 : W8 * 2);
    p->y_q4 = clamp_u16(mr_sdiv64_by(&dw, py + half, w, &r), H8 * 2 > 65535 ? 65535 : H8 * 2);
    p->z16 = clamp_u16(mr_sdiv64_by(&d2w, (((int64_t)c[2] + w) * 65535 + w), 2 * w, &r), 65535);
    mr_invw(w, &dw, p);
}

#if MR_SOFT_DIV
/* mr_udiv64_by's last two digits (12 and 8 bits) from the partial
 * remainder h = N >> 20 < dn and l = N mod 2^32: floor(N / dn) for
 * N < 2^20 dn */
static inline uint32_t udiv_n20(const mr_divisor *v, uint32_t h, uint32_t l)
{
    uint32_t q = mr_div_digit(v, &h, (l >> 8) & 0xFFFu, 12) << 8;
    return q | mr_div_digit(v, &h, l & 0xFFu, 8);
}

#if !MR_MUL32_ONLY
/* mr_udiv64_by(v, n) for a quotient below 2^20: its first digit (bits
 * 31..20) is 0, so the partial remainder after it is h 2^12 + (l >> 20)
 * (< dn, hence no overflow), N = n 2^s; the last two digits as there. */
static inline uint32_t udiv_q20(const mr_divisor *v, uint64_t n)
{
    uint32_t h = (uint32_t)(n >> 32), l = (uint32_t)n;
    if (v->s != 0) {
        h = (h << v->s) | (l >> (32u - v->s));
        l <<= v->s;
    }
    return udiv_n20(v, (h << 12) | (l >> 20), l);
}
#endif
#elif MR_HW_DIV32
/* floor(n / d) for d < 2^32 prepared by mr_divisor_prep (v) and n < 2^32
 * d: one 32-bit divide for a 32-bit n, else mr_udiv64_norm (one digit
 * step for the quotients below about 2^16) */
static inline uint32_t udiv_q32(const mr_divisor *v, uint32_t d, uint64_t n)
{
    uint32_t r;
    if ((n >> 32) == 0)
        return (uint32_t)n / d;
    return mr_udiv64_norm(v->dn, v->s, n, &r);
}
#endif

#if MR_SOFT_DIV && MR_MUL32_ONLY
/* mr_divisor_of(w) for 1 <= w < 2^30 (s >= 1): its five shift steps (the
 * first test, d >> 30 == 0, holds), in Thumb-1 with d and s in registers
 * (GCC kept s in a stack slot: 9 instructions a step) */
static inline __attribute__((always_inline)) mr_divisor proj_divisor(uint32_t d)
{
#if defined(MR_SMUL64_T1) && MR_SMUL64_T1
    uint32_t s, t;
    __asm__(MR_SMUL64_UNIFIED
            "movs  %[s], #0\n\t"
            "lsrs  %[t], %[d], #15\n\t"
            "bne   1f\n\t"
            "lsls  %[d], %[d], #16\n\t"
            "movs  %[s], #16\n"
            "1:\n\t"
            "lsrs  %[t], %[d], #23\n\t"
            "bne   2f\n\t"
            "lsls  %[d], %[d], #8\n\t"
            "adds  %[s], %[s], #8\n"
            "2:\n\t"
            "lsrs  %[t], %[d], #27\n\t"
            "bne   3f\n\t"
            "lsls  %[d], %[d], #4\n\t"
            "adds  %[s], %[s], #4\n"
            "3:\n\t"
            "lsrs  %[t], %[d], #29\n\t"
            "bne   4f\n\t"
            "lsls  %[d], %[d], #2\n\t"
            "adds  %[s], %[s], #2\n"
            "4:\n\t"
            "lsrs  %[t], %[d], #30\n\t"
            "bne   5f\n\t"
            "lsls  %[d], %[d], #1\n\t"
            "adds  %[s], %[s], #1\n"
            "5:" MR_SMUL64_DIVIDED
            : [d] "+l"(d), [s] "=&l"(s), [t] "=&l"(t)
            :
            : "cc");
    return mr_divisor_norm(d, s);
#else
    return mr_divisor_of(d);
#endif
}
#endif

/* project() of an inside point (outcode 0; w: clip[3], or 1 where that
 * is 0, as project() takes it; W8, H8: the viewport * 8, xmax, ymax: its
 * clamps): 0 <= c + w <= 2w and 0 <= w - y <= 2w bound x_q4 to [0, 2 W8]
 * (floor(w/2) < w), y_q4 to [0, 2 H8] and z16 to [0, 65535], so only the
 * Q12.4 limit remains to clamp; the same integers as project(). */
static inline __attribute__((always_inline)) void project_in(const mr_q16_t clip[4], int64_t w,
                                                             int64_t W8, int64_t H8,
                                                             uint16_t xmax, uint16_t ymax,
                                                             mr_pproj *p)
{
#if MR_SOFT_DIV && MR_MUL32_ONLY
    /* udiv_q20's numerators N = n 2^s without a 64-bit shift, when both
     * divisors are prepared (s >= 1, 2 w < 2^31; dn = w 2^s):
     * x, y: n = u W8 + floor(w/2) with u = c + w or w - y in [0, 2 w],
     * so U = u 2^s <= 2 dn < 2^32 and N = U W8 + floor(w/2) 2^s exactly
     * (mr_proj_num; N < 2^20 dn < 2^51);
     * z: n = (c + w) 65535 + w by 2 w (shift s - 1), so Uz = (c + w)
     * 2^(s-1) <= dn < 2^31 and N = Uz 2^16 + t, t = dn/2 - Uz in
     * [-2^30, 2^30] (mr_proj_numz, dn even as s >= 1): udiv_n20 takes
     * the same N >> 20 and N mod 2^32 as udiv_q20, so the same quotients. */
    if (w < 0x40000000) { /* s >= 1 (w >= 1) */
        const mr_divisor dv = proj_divisor((uint32_t)w);
        const mr_divisor dv2 = {dv.dn, dv.R, dv.s - 1u}; /* mr_divisor_x2 */
        uint32_t uw = (uint32_t)w, s = dv.s, hs = (uw >> 1) << s;
        uint32_t nx, ny;
        uint32_t hx = mr_proj_num(((uint32_t)clip[0] + uw) << s, (uint32_t)W8 >> 3, hs, &nx);
        uint32_t hy = mr_proj_num((uw - (uint32_t)clip[1]) << s, (uint32_t)H8 >> 3, hs, &ny);
        uint32_t ux = udiv_n20(&dv, hx, nx), uy = udiv_n20(&dv, hy, ny);
        p->x_q4 = (uint16_t)(ux > xmax ? xmax : ux);
        p->y_q4 = (uint16_t)(uy > ymax ? ymax : uy);
        uint32_t nz, hz = mr_proj_numz(((uint32_t)clip[2] + uw) << (s - 1u), dv.dn, &nz);
        p->z16 = (uint16_t)udiv_n20(&dv2, hz, nz);
        mr_invw(w, &dv, p);
        return;
    }
    /* else w >= 2^30: mr_sdiv64_by below */
#endif
    int64_t r, half = w / 2;
#if MR_MUL32_ONLY || MR_HW_DIV32
    /* c + w and w - y in [0, 2^32 - 2] (w < 2^31), W8, H8 < 2^19: one
     * 32x32->64 product (inline without a 64-bit multiplier) */
    int64_t px = (int64_t)mr_umul64((uint32_t)(clip[0] + w), (uint32_t)W8);
    int64_t py = (int64_t)mr_umul64((uint32_t)(w - clip[1]), (uint32_t)H8);
#else
    int64_t px = ((int64_t)clip[0] + w) * W8, py = (w - (int64_t)clip[1]) * H8;
#endif
    /* one prepared divisor for the four quotients (project()) */
    mr_divisor dw = mr_divisor_prep(w), d2w = mr_divisor_x2(&dw);
#if MR_SOFT_DIV && !MR_MUL32_ONLY
    /* numerators >= 0 with quotients <= 2 W8, 2 H8 (< 2^20) and 65535:
     * udiv_q20, when both divisors are prepared (2 w < 2^31) */
    if (d2w.dn != 0) {
        uint32_t ux = udiv_q20(&dw, (uint64_t)(px + half));
        uint32_t uy = udiv_q20(&dw, (uint64_t)(py + half));
        p->x_q4 = (uint16_t)(ux > xmax ? xmax : ux);
        p->y_q4 = (uint16_t)(uy > ymax ? ymax : uy);
        p->z16 = (uint16_t)udiv_q20(&d2w, (uint64_t)(((int64_t)clip[2] + w) * 65535 + w));
        mr_invw(w, &dw, p);
        return;
    }
#elif MR_HW_DIV32
    /* numerators >= 0 below 2^32 times their divisor (quotients <= 2 W8,
     * 2 H8 (< 2^20) and 65535), both divisors prepared (2 w < 2^32):
     * udiv_q32 */
    (void)r;
    uint32_t ux = udiv_q32(&dw, (uint32_t)w, (uint64_t)(px + half));
    uint32_t uy = udiv_q32(&dw, (uint32_t)w, (uint64_t)(py + half));
    p->x_q4 = (uint16_t)(ux > xmax ? xmax : ux);
    p->y_q4 = (uint16_t)(uy > ymax ? ymax : uy);
    p->z16 = (uint16_t)udiv_q32(&d2w, 2u * (uint32_t)w,
                                mr_umul64((uint32_t)(clip[2] + w), 65535u) + (uint64_t)w);
    mr_invw(w, &dw, p);
    return;
#endif
    int64_t qx = mr_sdiv64_by(&dw, px + half, w, &r);
    int64_t qy = mr_sdiv64_by(&dw, py + half, w, &r);
    p->x_q4 = (uint16_t)(qx > xmax ? xmax : qx);
    p->y_q4 = (uint16_t)(qy > ymax ? ymax : qy);
    p->z16 = (uint16_t)mr_sdiv64_by(&d2w, ((int64_t)clip[2] + w) * 65535 + w, 2 * w, &r);
    mr_invw(w, &dw, p);
}

/* mr_mat4_transform with the strides fixed, inlined for the vertex paths:
 * the same arithmetic (64-bit products split at bit 16 so that the sum
 * cannot overflow, one rounding, saturation), so the same results. */
static inline __attribute__((always_inline)) void xform4(const mr_mat4 *m,
                                                         const mr_q16_t v[4],
                                                         mr_q16_t out[4])
{
    mr_q16_t t[4];
    for (int row = 0; row < 4; row++) {
        int64_t p0 = mr_smul64(m->m[row], v[0]), p1 = mr_smul64(m->m[4 + row], v[1]);
        int64_t p2 = mr_smul64(m->m[8 + row], v[2]), p3 = mr_smul64(m->m[12 + row], v[3]);
        int64_t hi = (p0 >> 16) + (p1 >> 16) + (p2 >> 16) + (p3 >> 16);
        int64_t lo = (p0 & 0xFFFF) + (p1 & 0xFFFF) + (p2 & 0xFFFF) + (p3 & 0xFFFF);
        t[row] = mr_sat32(hi + ((lo + 0x8000) >> 16));
    }
    for (int row = 0; row < 4; row++)
        out[row] = t[row];
}

/* mr_mat3_transform (row-major m9) inlined: the same split sums. */
static inline __attribute__((always_inline)) void xform3(const mr_q16_t m9[9],
                                                         const mr_q16_t v[3],
                                                         mr_q16_t out[3])
{
    const int32_t v0 = v[0], v1 = v[1], v2 = v[2];
    /* unrolled by hand: the three rows stay in registers */
#define MR_X3_ROW(r)                                                             \
    int64_t p0_##r = mr_smul64(m9[(r) * 3], v0), p1_##r = mr_smul64(m9[(r) * 3 + 1], v1); \
    int64_t p2_##r = mr_smul64(m9[(r) * 3 + 2], v2);                          \
    mr_q16_t t##r = mr_sat32((p0_##r >> 16) + (p1_##r >> 16) + (p2_##r >> 16) +  \
                             (((p0_##r & 0xFFFF) + (p1_##r & 0xFFFF) +            \
                               (p2_##r & 0xFFFF) + 0x8000) >> 16))
    MR_X3_ROW(0);
    MR_X3_ROW(1);
    MR_X3_ROW(2);
#undef MR_X3_ROW
    out[0] = t0;
    out[1] = t1;
    out[2] = t2;
}

#if MR_MUL32_ONLY
/* xform3 for a normal matrix with an element m = 0 (dp->nmat_zeros),
 * the same sums; an element 2^16 (1) adds v itself: */
static void xform3_skip0(const mr_q16_t m9[9], const mr_q16_t v[3], mr_q16_t out[3],
                         int ident)
{
    if (ident) { /* the identity: terms v 2^16 and 0, sums v and 0 */
        out[0] = v[0];
        out[1] = v[1];
        out[2] = v[2];
        return;
    }
    /* one row at a time, an m = 0 element's term (0 in both sums)
     * skipped: normal matrices of axis-aligned model-views are mostly
     * zeros, and each product is ~20 instructions here. The low sum is
     * < 3 2^16 + 2^15. */
    mr_q16_t t[3];
    for (int r = 0; r < 3; r++) {
        int64_t hi = 0;
        uint32_t lo = 0;
        for (int j = 0; j < 3; j++) {
            mr_q16_t m = m9[r * 3 + j];
            if (m == MR_Q16_ONE) {
                hi += v[j]; /* p = v 2^16: p >> 16 = v, low 16 bits 0 */
            } else if (m != 0) {
                int64_t p = mr_smul64(m, v[j]);
                hi += p >> 16;
                lo += (uint32_t)p & 0xFFFFu;
            }
        }
        t[r] = mr_sat32(hi + ((lo + 0x8000u) >> 16));
    }
    out[0] = t[0];
    out[1] = t[1];
    out[2] = t[2];
}
#endif

#if MR_MUL32_ONLY
/* xform4 of (v[0], v[1], v[2], 2^16) in the same way, for the eye
 * coordinates of 3-component vertices: the w term m 2^16 adds m to the
 * high sum and 0 to the low one; the other terms as in xform3_skip0
 * (the low sum < 3 2^16 + 2^15; an affine model-view's last row alone
 * has three zeros). */
static void xform4_w1_skip0(const mr_mat4 *mv, const mr_q16_t v[3], mr_q16_t out[4])
{
    mr_q16_t t[4];
    for (int r = 0; r < 4; r++) {
        int64_t hi = mv->m[12 + r];
        uint32_t lo = 0;
        for (int j = 0; j < 3; j++) {
            mr_q16_t m = mv->m[j * 4 + r];
            if (m == MR_Q16_ONE) {
                hi += v[j];
            } else if (m != 0) {
                int64_t p = mr_smul64(m, v[j]);
                hi += p >> 16;
                lo += (uint32_t)p & 0xFFFFu;
            }
        }
        t[r] = mr_sat32(hi + ((lo + 0x8000u) >> 16));
    }
    for (int r = 0; r < 4; r++)
        out[r] = t[r];
}
#endif

/* ------------------------------------------------------------------ */
/* Attributes and lighting                                              */
/* ------------------------------------------------------------------ */
static void fetch_array4(const mr_q16_t *base, int stride, int size, uint16_t i,
                         mr_q16_t out[4], mr_q16_t w_default)
{
    const mr_q16_t *s = base + (uint32_t)i * (uint32_t)stride;
    out[0] = s[0];
    out[1] = s[1];
    out[2] = size > 2 ? s[2] : 0;
    out[3] = size > 3 ? s[3] : w_default;
}

/* Object position, normal and colour of a vertex. */
static void load_attribs(const mr_ctx *ctx, const vref *v, mr_q16_t obj[4],
                         mr_q16_t nrm[3], mr_q16_t col[4])
{
    const mr_state *st = &ctx->st;
    if (v->pv != NULL) {
        for (int k = 0; k < 4; k++) {
            obj[k] = v->pv->obj[k];
            col[k] = v->pv->color[k];
        }
        for (int k = 0; k < 3; k++)
            nrm[k] = v->pv->normal[k];
        return;
    }
    fetch_array4(st->vertex_ptr, st->vertex_stride, st->vertex_size, v->index, obj,
                 MR_Q16_ONE);
    if (st->normal_ptr != NULL) {
        const mr_q16_t *n = st->normal_ptr + (uint32_t)v->index * st->normal_stride;
        nrm[0] = n[0];
        nrm[1] = n[1];
        nrm[2] = n[2];
    } else {
        nrm[0] = st->normal[0];
        nrm[1] = st->normal[1];
        nrm[2] = st->normal[2];
    }
    if (st->color_ptr != NULL)
        fetch_array4(st->color_ptr, st->color_stride, st->color_size, v->index, col,
                     MR_Q16_ONE);
    else
        for (int k = 0; k < 4; k++)
            col[k] = st->color[k];
}

static void clip_coords(mr_ctx *ctx, const vref *v, mr_q16_t clip[4])
{
    if (v->pv != NULL) {
        for (int k = 0; k < 4; k++)
            clip[k] = v->pv->clip[k];
        return;
    }
    mr_q16_t obj[4];
    fetch_array4(ctx->st.vertex_ptr, ctx->st.vertex_stride, ctx->st.vertex_size,
                 v->index, obj, MR_Q16_ONE);
    mr_matrix_clip(ctx, obj, clip);
    ctx->stats.vertices_transformed++;
}

/* MR_NORMALIZE: n / |n| in Q16 (a zero vector stays zero). */
static void normalize_q16(mr_q16_t n[3])
{
    uint64_t len2 = (uint64_t)((int64_t)n[0] * n[0]) + (uint64_t)((int64_t)n[1] * n[1]) + (uint64_t)((int64_t)n[2] * n[2]);
    if (len2 > 0) {
        int sh;
        mr_q30_t r = mr_rsqrt64((uint64_t)len2, &sh);
        /* n / |n| with |n|^2 in Q32: 1/|n| = r * 2^(sh-30) * 2^16 */
        for (int k = 0; k < 3; k++) {
            int64_t t = (int64_t)n[k] * r; /* Q16 * Q30 */
            int s = 14 - sh;                /* result in Q16 */
            n[k] = mr_sat32(s >= 0 ? (t + ((int64_t)1 << s >> 1)) >> s : t << -s);
        }
    }
}

/* The colour of a vertex for a face (0 front, 1 back), Q16 RGBA. */
static void vertex_color(mr_ctx *ctx, const vref *v, int back, mr_q16_t out[4])
{
    mr_q16_t obj[4], nrm[3], col[4];
    load_attribs(ctx, v, obj, nrm, col);
    if (!MR_ENABLED(ctx, MR_LIGHTING)) {
        for (int k = 0; k < 4; k++)
            out[k] = col[k] < 0 ? 0 : col[k] > MR_Q16_ONE ? MR_Q16_ONE : col[k];
        return;
    }
    mr_q16_t eye[4] = {0, 0, 0, MR_Q16_ONE}, n[3];
    if (mr_light_needs_eye(ctx))
        xform4(&ctx->st.modelview[ctx->st.mv_top], obj, eye);
    xform3(ctx->nmat, nrm, n);
    if (MR_ENABLED(ctx, MR_NORMALIZE))
        normalize_q16(n);
    ctx->stats.vertices_lit++;
    mr_light_vertex(ctx, eye, n, back, out);
}

static uint8_t q16_to_u8(mr_q16_t v)
{
    if (v <= 0)
        return 0;
    if (v >= MR_Q16_ONE)
        return 255;
    return (uint8_t)(((int64_t)v * 255 + 0x8000) >> 16);
}

static void store_vert(mr_bvert *bv, const mr_pproj *p, const mr_q16_t col[4])
{
    bv->x_q4 = p->x_q4;
    bv->y_q4 = p->y_q4;
    bv->z16 = p->z16;
    bv->invw_m = p->invw_m;
    bv->invw_e = p->invw_e;
    bv->r = q16_to_u8(col[0]);
    bv->g = q16_to_u8(col[1]);
    bv->b = q16_to_u8(col[2]);
}

/* Bin vertex of v for `face`, lighting it on first use. */
static uint16_t bin_vertex(mr_ctx *ctx, const vref *v, int face)
{
    if (!MR_ENABLED(ctx, MR_LIGHTING) || !ctx->st.two_side)
        face = 0;
    if (v->p->bin[face] != MR_NO_VERT)
        return v->p->bin[face];
#if MR_CFG_PHONG
    if (mr_phong_on(ctx)) { /* mr_phong.c: a run of MR_PHONG_SLOTS slots */
        uint16_t pi = mr_bin_alloc_verts(ctx, MR_PHONG_SLOTS);
        if (pi != MR_NO_VERT) {
            mr_q16_t obj[4], nrm[3], col[4];
            load_attribs(ctx, v, obj, nrm, col);
            mr_phong_vertex(ctx, obj, nrm, v->p, mr_bin_vert(ctx, pi));
            v->p->bin[face] = pi;
        }
        return pi;
    }
#endif
    uint16_t idx = mr_bin_alloc_verts(ctx, 1);
    if (idx == MR_NO_VERT)
        return idx;
    mr_q16_t col[4];
    vertex_color(ctx, v, face, col);
    store_vert(mr_bin_vert(ctx, idx), v->p, col);
    v->p->bin[face] = idx;
    return idx;
}

/* ------------------------------------------------------------------ */
/* Raster state records                                                 */
/* ------------------------------------------------------------------ */
static uint32_t raster_flags(const mr_ctx *ctx)
{
    uint32_t f = 0;
    if (MR_ENABLED(ctx, MR_DEPTH_TEST) && ctx->tgt.depth != NULL)
        f |= MR_RF_DEPTH_TEST | MR_RF_DEPTH_WRITE;
    if (ctx->st.shade_model == MR_FLAT)
        f |= MR_RF_FLAT;
#if MR_CFG_PERSPECTIVE
    if (ctx->st.persp_hint == MR_NICEST)
        f |= MR_RF_PERSP;
#endif
#if MR_CFG_DITHER
    if (MR_ENABLED(ctx, MR_DITHER))
        f |= MR_RF_DITHER;
#endif
    return f;
}

/* Does the row span [ymin_q4, ymax_q4] touch the pass rows? (conservative:
 * a row r is sampled at r + 0.5, i.e. q4 = 16 r + 8). */
static int in_pass(const mr_ctx *ctx, int ymin_q4, int ymax_q4)
{
    int r0 = (ymin_q4 - 8) >> 4;      /* last row centre at or above ymin */
    int r1 = (ymax_q4 + 8) >> 4;
    return r1 >= ctx->pass_y0 && r0 < ctx->pass_y1;
}

/* ------------------------------------------------------------------ */
/* Triangles                                                            */
/* ------------------------------------------------------------------ */
/* Face of a window-space triangle from its signed area (Y down): returns
 * 0 front, 1 back, -1 zero area. */
static int facing(const mr_ctx *ctx, int64_t area_ydown)
{
    if (area_ydown == 0)
        return -1;
    /* Y down flips the winding: GL's CCW (positive in Y up) is negative here. */
    int ccw = area_ydown < 0;
    return (ccw == (ctx->st.front_face == MR_CCW)) ? 0 : 1;
}

static int culled(const mr_ctx *ctx, int face)
{
    if (!MR_ENABLED(ctx, MR_CULL_FACE))
        return 0;
    return (ctx->st.cull_face & (face ? MR_BACK : MR_FRONT)) != 0;
}

static void push_tri(mr_ctx *ctx, uint16_t a, uint16_t b, uint16_t c, int face)
{
    if (a == MR_NO_VERT || b == MR_NO_VERT || c == MR_NO_VERT)
        return;
    uint32_t f = raster_flags(ctx);
#if MR_CFG_PHONG
    if (mr_phong_on(ctx))
        f = mr_phong_flags(ctx, f, face);
#else
    (void)face;
#endif
    if (mr_bin_state(ctx, f) == 0)
        (void)mr_bin_push(ctx, MR_BK_TRI, a, b, c);
}

/* Clipped path: the polygon of a, b, c inside the planes `planes`. */
static void tri_clipped(mr_ctx *ctx, const vref *v[3], uint8_t planes, int prov)
{
    mr_clipv poly[MR_CLIP_MAX_VERTS];
    for (int i = 0; i < 3; i++) {
        clip_coords(ctx, v[i], poly[i].c);
        for (int k = 0; k < 3; k++)
            poly[i].wt[k] = (i == k) ? MR_Q30_ONE : 0;
    }
    int n = mr_clip_polygon(poly, 3, planes);
    if (n < 3)
        return;
    mr_pproj pp[MR_CLIP_MAX_VERTS];
    for (int i = 0; i < n; i++) {
        if (poly[i].c[3] <= 0)
            return; /* only the eye point itself; nothing visible */
        project(ctx, poly[i].c, &pp[i]);
    }
    int64_t area = 0;
    for (int i = 1; i + 1 < n; i++) {
        int64_t ax = pp[0].x_q4, ay = pp[0].y_q4;
        area += ((int64_t)pp[i].x_q4 - ax) * ((int64_t)pp[i + 1].y_q4 - ay) -
                ((int64_t)pp[i + 1].x_q4 - ax) * ((int64_t)pp[i].y_q4 - ay);
    }
    int face = facing(ctx, area);
    if (face < 0 || culled(ctx, face))
        return;
    int ymin = 0xFFFF, ymax = 0;
    for (int i = 0; i < n; i++) {
        if (pp[i].y_q4 < ymin) ymin = pp[i].y_q4;
        if (pp[i].y_q4 > ymax) ymax = pp[i].y_q4;
    }
    if (!in_pass(ctx, ymin, ymax))
        return;
    int lface = (MR_ENABLED(ctx, MR_LIGHTING) && ctx->st.two_side) ? face : 0;
#if MR_CFG_PHONG
    if (mr_phong_on(ctx)) { /* mr_phong.c: eye-space runs, clip weights */
        int32_t e[3][6];
        for (int i = 0; i < 3; i++) {
            mr_q16_t obj[4], nrm[3], cl[4];
            load_attribs(ctx, v[i], obj, nrm, cl);
            mr_phong_eye(ctx, obj, nrm, e[i]);
        }
        uint16_t pb = mr_bin_alloc_verts(ctx, (unsigned)n * MR_PHONG_SLOTS);
        if (pb == MR_NO_VERT)
            return;
        for (int i = 0; i < n; i++)
            mr_phong_clipvert(mr_bin_vert(ctx, (uint16_t)(pb + i * MR_PHONG_SLOTS)), &pp[i],
                              poly[i].wt, (const int32_t(*)[6])e);
        for (int i = 1; i + 1 < n; i++)
            push_tri(ctx, pb, (uint16_t)(pb + i * MR_PHONG_SLOTS),
                     (uint16_t)(pb + (i + 1) * MR_PHONG_SLOTS), lface);
        return;
    }
#endif
    mr_q16_t col[3][4];
    for (int i = 0; i < 3; i++)
        vertex_color(ctx, v[i], lface, col[i]);
    int flat = ctx->st.shade_model == MR_FLAT;
    uint16_t base = mr_bin_alloc_verts(ctx, (unsigned)n);
    if (base == MR_NO_VERT)
        return;
    for (int i = 0; i < n; i++) {
        mr_q16_t c[4];
        for (int k = 0; k < 4; k++) {
            if (flat) {
                c[k] = col[prov][k];
            } else {
                int64_t s = (int64_t)poly[i].wt[0] * col[0][k] +
                            (int64_t)poly[i].wt[1] * col[1][k] +
                            (int64_t)poly[i].wt[2] * col[2][k];
                c[k] = mr_sat32((s + (1 << 29)) >> 30);
            }
        }
        store_vert(mr_bin_vert(ctx, (uint16_t)(base + i)), &pp[i], c);
    }
    for (int i = 1; i + 1 < n; i++)
        push_tri(ctx, base, (uint16_t)(base + i), (uint16_t)(base + i + 1), lface);
}

/* One triangle; c is the GL provoking vertex (last), a the first. */
static void tri(mr_ctx *ctx, const vref *a, const vref *b, const vref *c)
{
    ctx->stats.prims_in++;
    uint8_t oa = a->p->outcode, ob = b->p->outcode, oc = c->p->outcode;
    if (oa & ob & oc)
        return;
    int prov = ctx->st.provoking == MR_FIRST_VERTEX_CONVENTION ? 0 : 2;
    if (oa | ob | oc) {
        const vref *v[3] = {a, b, c};
        tri_clipped(ctx, v, (uint8_t)(oa | ob | oc), prov);
        return;
    }
    int64_t ax = a->p->x_q4, ay = a->p->y_q4;
    /* differences of 16-bit coordinates: int32 factors */
    int64_t area = mr_smul64_fit((int64_t)b->p->x_q4 - ax, (int64_t)c->p->y_q4 - ay) -
                   mr_smul64_fit((int64_t)c->p->x_q4 - ax, (int64_t)b->p->y_q4 - ay);
    int face = facing(ctx, area);
    if (face < 0 || culled(ctx, face))
        return;
    int ymin = a->p->y_q4, ymax = a->p->y_q4;
    if (b->p->y_q4 < ymin) ymin = b->p->y_q4;
    if (b->p->y_q4 > ymax) ymax = b->p->y_q4;
    if (c->p->y_q4 < ymin) ymin = c->p->y_q4;
    if (c->p->y_q4 > ymax) ymax = c->p->y_q4;
    if (!in_pass(ctx, ymin, ymax))
        return;
    uint16_t ia = bin_vertex(ctx, a, face);
    uint16_t ib = bin_vertex(ctx, b, face);
    uint16_t ic = bin_vertex(ctx, c, face);
    if (prov == 2)
        push_tri(ctx, ia, ib, ic, face);
    else /* rotate so that the provoking vertex is stored last */
        push_tri(ctx, ib, ic, ia, face);
}

/* ------------------------------------------------------------------ */
/* Lines and points                                                     */
/* ------------------------------------------------------------------ */
/* Window position in Q16 px (x, y) and depth 0..1 (Q16) of a clip-space
 * point with w > 0; same mapping as project(). */
static void window_q16(const mr_ctx *ctx, const mr_q16_t c[4], mr_q16_t out[3])
{
    int64_t w = c[3] < 1 ? 1 : c[3];
    int64_t W = ctx->tgt.width_px, H = ctx->tgt.height_px;
#if MR_HW_DIV32
    /* the same C quotients through mr_sdiv64 (no libgcc division) */
    int64_t r;
    out[0] = mr_sat32(mr_sdiv64((((int64_t)c[0] + w) * W) * 32768, w, &r));
    out[1] = mr_sat32(mr_sdiv64(((w - (int64_t)c[1]) * H) * 32768, w, &r));
    int64_t z = mr_sdiv64(((int64_t)c[2] + w) * 32768, w, &r);
#else
    out[0] = mr_sat32(((((int64_t)c[0] + w) * W) * 32768) / w);
    out[1] = mr_sat32((((w - (int64_t)c[1]) * H) * 32768) / w);
    int64_t z = (((int64_t)c[2] + w) * 32768) / w;
#endif
    out[2] = (mr_q16_t)(z < 0 ? 0 : z > MR_Q16_ONE ? MR_Q16_ONE : z);
}

static void rgb8(const mr_q16_t c[4], uint8_t out[3])
{
    out[0] = q16_to_u8(c[0]);
    out[1] = q16_to_u8(c[1]);
    out[2] = q16_to_u8(c[2]);
}

/* Guard band for lines: x and y are clipped at |x|, |y| <= 4 w so that
 * window coordinates stay far inside the Q16 range; near and far are
 * clipped exactly. The window edges themselves are clipped in 2D by the
 * line binner so that clipping never changes the pixels drawn. */
#define MR_LINE_GUARD_SHIFT 2

static void line(mr_ctx *ctx, const vref *a, const vref *b)
{
    ctx->stats.prims_in++;
    uint8_t oa = a->p->outcode, ob = b->p->outcode;
    if (oa & ob)
        return;
    mr_q16_t ca[4], cb[4];
    clip_coords(ctx, a, ca);
    clip_coords(ctx, b, cb);
    mr_q16_t ga[4] = {ca[0] >> MR_LINE_GUARD_SHIFT, ca[1] >> MR_LINE_GUARD_SHIFT, ca[2], ca[3]};
    mr_q16_t gb[4] = {cb[0] >> MR_LINE_GUARD_SHIFT, cb[1] >> MR_LINE_GUARD_SHIFT, cb[2], cb[3]};
    uint8_t planes = (uint8_t)(mr_clip_outcode(ga) | mr_clip_outcode(gb));
    mr_q30_t t0 = 0, t1 = MR_Q30_ONE;
    if (planes && !mr_clip_line(ga, gb, planes, &t0, &t1))
        return;
    mr_q16_t pa[4], pb[4];
    for (int k = 0; k < 4; k++) {
        int64_t d = (int64_t)cb[k] - ca[k];
        pa[k] = t0 == 0 ? ca[k] : mr_sat32(ca[k] + ((d * t0 + (1 << 29)) >> 30));
        pb[k] = t1 == MR_Q30_ONE ? cb[k] : mr_sat32(ca[k] + ((d * t1 + (1 << 29)) >> 30));
    }
    if (pa[3] <= 0 || pb[3] <= 0)
        return;
    mr_q16_t wa[3], wb[3];
    window_q16(ctx, pa, wa);
    window_q16(ctx, pb, wb);
    int ymin = (wa[1] < wb[1] ? wa[1] : wb[1]) >> 12;
    int ymax = (wa[1] > wb[1] ? wa[1] : wb[1]) >> 12;
    if (!in_pass(ctx, ymin < 0 ? 0 : ymin, ymax))
        return;
    mr_q16_t cola[4], colb[4], c0[4], c1[4];
    vertex_color(ctx, a, 0, cola);
    vertex_color(ctx, b, 0, colb);
    for (int k = 0; k < 4; k++) {
        int64_t d = (int64_t)colb[k] - cola[k];
        c0[k] = mr_sat32(cola[k] + ((d * t0 + (1 << 29)) >> 30));
        c1[k] = mr_sat32(cola[k] + ((d * t1 + (1 << 29)) >> 30));
    }
    int flat = ctx->st.shade_model == MR_FLAT;
    int prov_second = ctx->st.provoking != MR_FIRST_VERTEX_CONVENTION;
    uint8_t ra[3], rb[3];
    if (flat) {
        rgb8(prov_second ? colb : cola, ra);
        rb[0] = ra[0]; rb[1] = ra[1]; rb[2] = ra[2];
    } else {
        rgb8(c0, ra);
        rgb8(c1, rb);
    }
    if (mr_bin_state(ctx, raster_flags(ctx)) == 0)
        (void)mr_line_bin(ctx, wa, wb, ra, rb, prov_second);
}

/* out of line: assemble's frame sits on the deepest stack path (the
 * clipper's, under tri()) */
static __attribute__((noinline)) void point(mr_ctx *ctx, const vref *a)
{
    ctx->stats.prims_in++;
    if (a->p->outcode)
        return;
    int ymin = a->p->y_q4;
    if (!in_pass(ctx, ymin, ymin))
        return;
    uint16_t idx = bin_vertex(ctx, a, 0);
    if (idx == MR_NO_VERT)
        return;
#if MR_CFG_AA
    if (MR_AA_ACTIVE(ctx)) {
        /* mr_aa.c: the 2 x 2 samples nearest the point (in_pass above
         * covers +-1/2 sample), each a point of its own vertex */
        mr_bvert v = *mr_bin_vert(ctx, idx);
        if (mr_bin_state(ctx, raster_flags(ctx)) != 0)
            return;
        for (int k = 0; k < 4; k++) {
            int x = v.x_q4 + ((k & 1) ? 8 : -8), y = v.y_q4 + ((k & 2) ? 8 : -8);
            if (x < 0 || y < 0 || x > 0xFFFF || y > 0xFFFF)
                continue; /* outside the frame */
            uint16_t j = mr_bin_alloc_verts(ctx, 1);
            if (j == MR_NO_VERT)
                return;
            mr_bvert *o = mr_bin_vert(ctx, j);
            *o = v;
            o->x_q4 = (uint16_t)x;
            o->y_q4 = (uint16_t)y;
            if (mr_bin_push(ctx, MR_BK_POINT, j, 0, 0) != 0)
                return;
        }
        return;
    }
#endif
    if (mr_bin_state(ctx, raster_flags(ctx)) == 0)
        (void)mr_bin_push(ctx, MR_BK_POINT, idx, 0, 0);
}

/* ------------------------------------------------------------------ */
/* Assembly                                                             */
/* ------------------------------------------------------------------ */
/* Emits the primitive completed by vertex number i (0-based) of a
 * begin/end or array sequence; get(i) yields vertex i. */
typedef const vref *(*get_fn)(void *src, unsigned i);

static void assemble(mr_ctx *ctx, int mode, unsigned i, get_fn get, void *src)
{
    switch (mode) {
    case MR_POINTS:
        point(ctx, get(src, i));
        break;
    case MR_LINES:
        if (i & 1u)
            line(ctx, get(src, i - 1), get(src, i));
        break;
    case MR_LINE_STRIP:
    case MR_LINE_LOOP:
        if (i >= 1)
            line(ctx, get(src, i - 1), get(src, i));
        break;
    case MR_TRIANGLES:
        if (mod3(i) == 2u)
            tri(ctx, get(src, i - 2), get(src, i - 1), get(src, i));
        break;
    case MR_TRIANGLE_STRIP:
        if (i >= 2) {
            if (i & 1u) /* odd triangle: (i-1, i-2, i) keeps the winding */
                tri(ctx, get(src, i - 1), get(src, i - 2), get(src, i));
            else
                tri(ctx, get(src, i - 2), get(src, i - 1), get(src, i));
        }
        break;
    case MR_TRIANGLE_FAN:
        if (i >= 2)
            tri(ctx, get(src, 0), get(src, i - 1), get(src, i));
        break;
    default:
        break;
    }
}

/* ------------------------------------------------------------------ */
/* Immediate mode                                                       */
/* ------------------------------------------------------------------ */
typedef struct imm_src {
    mr_ctx *ctx;
    vref refs[4]; /* [0] = first vertex, [1..3] ring by i % 3 */
} imm_src;

static mr_pvert *imm_slot(mr_ctx *ctx, unsigned i)
{
    return i == 0 ? &ctx->imm_first : &ctx->imm[MR_IMM_KEEP == 3 ? mod3(i) : i % MR_IMM_KEEP];
}

static const vref *imm_get(void *src, unsigned i)
{
    imm_src *s = (imm_src *)src;
    vref *r = &s->refs[i == 0 ? 0 : 1 + (MR_IMM_KEEP == 3 ? mod3(i) : i % MR_IMM_KEEP)];
    mr_pvert *pv = imm_slot(s->ctx, i);
    r->p = &pv->p;
    r->pv = pv;
    r->index = 0;
    return r;
}

static int mode_valid(int mode)
{
    return mode >= MR_POINTS && mode <= MR_TRIANGLE_FAN;
}

void mr_begin(mr_ctx *ctx, int mode)
{
    if (ctx->in_begin || !ctx->in_frame) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (!mode_valid(mode)) {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    mr_matrix_update(ctx);
    ctx->in_begin = 1;
    ctx->imm_mode = (uint8_t)mode;
    ctx->imm_count = 0;
}

void mr_vertex4(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z, mr_q16_t w)
{
    if (!ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    unsigned i = ctx->imm_count;
    mr_pvert *pv = imm_slot(ctx, i);
    pv->obj[0] = x;
    pv->obj[1] = y;
    pv->obj[2] = z;
    pv->obj[3] = w;
    for (int k = 0; k < 3; k++)
        pv->normal[k] = ctx->st.normal[k];
    for (int k = 0; k < 4; k++)
        pv->color[k] = ctx->st.color[k];
    mr_matrix_clip(ctx, pv->obj, pv->clip);
    ctx->stats.vertices_transformed++;
    pv->p.outcode = mr_clip_outcode(pv->clip);
    if (pv->p.outcode == 0)
        project(ctx, pv->clip, &pv->p);
    pv->p.bin[0] = pv->p.bin[1] = MR_NO_VERT;
    imm_src src;
    src.ctx = ctx;
    assemble(ctx, ctx->imm_mode, i, imm_get, &src);
    /* Counts wrap harmlessly: only i == 0 and i % 3 matter after 3. */
    ctx->imm_count = (uint16_t)(i + 1u == 0xFFFFu ? 3u + (i + 1u) % 3u : i + 1u);
}

void mr_vertex3(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z)
{
    mr_vertex4(ctx, x, y, z, MR_Q16_ONE);
}

void mr_end(mr_ctx *ctx)
{
    if (!ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (ctx->imm_mode == MR_LINE_LOOP && ctx->imm_count >= 2) {
        imm_src src;
        src.ctx = ctx;
        const vref *last = imm_get(&src, ctx->imm_count - 1u);
        const vref *first = imm_get(&src, 0);
        line(ctx, last, first);
    }
    ctx->in_begin = 0;
}

void mr_color4(mr_ctx *ctx, mr_q16_t r, mr_q16_t g, mr_q16_t b, mr_q16_t a)
{
    ctx->st.color[0] = r;
    ctx->st.color[1] = g;
    ctx->st.color[2] = b;
    ctx->st.color[3] = a;
}

void mr_normal3(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z)
{
    ctx->st.normal[0] = x;
    ctx->st.normal[1] = y;
    ctx->st.normal[2] = z;
}

/* ------------------------------------------------------------------ */
/* Arrays                                                               */
/* ------------------------------------------------------------------ */
void mr_vertex_pointer(mr_ctx *ctx, int size, int stride, const mr_q16_t *p, int count)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if ((size != 3 && size != 4) || stride < 0 || stride > 255 || count < 0 ||
        count > 65535 || (p == NULL && count > 0) || (stride != 0 && stride < size)) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    ctx->st.vertex_ptr = p;
    ctx->st.vertex_size = (uint8_t)size;
    ctx->st.vertex_stride = (uint8_t)(stride ? stride : size);
    ctx->st.vertex_count = (uint16_t)count;
}

void mr_normal_pointer(mr_ctx *ctx, int stride, const mr_q16_t *p)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (stride < 0 || stride > 255 || (stride != 0 && stride < 3)) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    ctx->st.normal_ptr = p;
    ctx->st.normal_stride = (uint8_t)(stride ? stride : 3);
}

void mr_color_pointer(mr_ctx *ctx, int size, int stride, const mr_q16_t *p)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if ((size != 3 && size != 4) || stride < 0 || stride > 255 ||
        (stride != 0 && stride < size)) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    ctx->st.color_ptr = p;
    ctx->st.color_size = (uint8_t)size;
    ctx->st.color_stride = (uint8_t)(stride ? stride : size);
}

typedef struct arr_src {
    mr_ctx *ctx;
    const uint16_t *indices; /* NULL: first + i */
    unsigned first;
    vref refs[4];
    mr_pproj proj[4];
    uint16_t slot[4]; /* cache slot each ref came from */
} arr_src;

/* Cached projection of array vertex `index`, transforming it on a miss. */
static __attribute__((noinline)) mr_vcache_entry *cache_miss(mr_ctx *ctx, uint16_t index);

static inline mr_vcache_entry *cache_get(mr_ctx *ctx, uint16_t index)
{
    mr_vcache_entry *e = &ctx->vcache[index & (MR_VCACHE_SIZE - 1u)];
    if (e->key == index)
        return e;
    return cache_miss(ctx, index);
}

static __attribute__((noinline)) mr_vcache_entry *cache_miss(mr_ctx *ctx, uint16_t index)
{
    mr_vcache_entry *e = &ctx->vcache[index & (MR_VCACHE_SIZE - 1u)];
    mr_q16_t obj[4], clip[4];
    fetch_array4(ctx->st.vertex_ptr, ctx->st.vertex_stride, ctx->st.vertex_size, index,
                 obj, MR_Q16_ONE);
    mr_matrix_clip(ctx, obj, clip);
    ctx->stats.vertices_transformed++;
    e->key = index;
    e->p.outcode = mr_clip_outcode(clip);
    if (e->p.outcode == 0) {
        /* outcode 0 with w <= 0: w = 0 and x = y = z = 0, w = 1 in project() */
        int64_t W8 = (int64_t)ctx->tgt.width_px * 8, H8 = (int64_t)ctx->tgt.height_px * 8;
        project_in(clip, clip[3] < 1 ? 1 : clip[3], W8, H8,
                   (uint16_t)(W8 * 2 > 65535 ? 65535 : W8 * 2),
                   (uint16_t)(H8 * 2 > 65535 ? 65535 : H8 * 2), &e->p);
    }
    e->p.bin[0] = e->p.bin[1] = MR_NO_VERT;
    return e;
}

/* Array sources keep a private copy of each entry they hand out (two
 * indices of one triangle may share a direct-mapped slot) and write the
 * bin indices back after the primitive. */
static const vref *arr_get(void *src, unsigned i)
{
    arr_src *s = (arr_src *)src;
    unsigned r = (i == 0) ? 0 : 1 + mod3(i);
    if (r == 0 && s->refs[0].p != NULL)
        return &s->refs[0]; /* fans and loops keep their first vertex */
    uint16_t index = (uint16_t)(s->indices ? s->indices[i] : s->first + i);
    mr_vcache_entry *e = cache_get(s->ctx, index);
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)
    /* field by field: a 14-byte struct of 2-byte alignment is a memcpy
     * call where unaligned word access traps (Armv6-M) */
    mr_pproj *d = &s->proj[r];
    d->x_q4 = e->p.x_q4;
    d->y_q4 = e->p.y_q4;
    d->z16 = e->p.z16;
    d->invw_m = e->p.invw_m;
    d->invw_e = e->p.invw_e;
    d->outcode = e->p.outcode;
    d->bin[0] = e->p.bin[0];
    d->bin[1] = e->p.bin[1];
#else
    s->proj[r] = e->p;
#endif
    s->slot[r] = (uint16_t)(e - s->ctx->vcache);
    s->refs[r].p = &s->proj[r];
    s->refs[r].pv = NULL;
    s->refs[r].index = index;
    return &s->refs[r];
}

static void arr_writeback(arr_src *s)
{
    for (int r = 0; r < 4; r++) {
        if (s->refs[r].p == NULL)
            continue;
        mr_vcache_entry *e = &s->ctx->vcache[s->slot[r]];
        if (e->key == s->refs[r].index) {
            e->p.bin[0] = s->proj[r].bin[0];
            e->p.bin[1] = s->proj[r].bin[1];
        }
        s->refs[r].p = NULL;
    }
}

/* the one-term clip rows by mr_clip_row1_t1 (Thumb-1), in their own
 * copy of cache_miss_w1 (draw_prep.miss) */
#if MR_MUL32_ONLY && defined(MR_SMUL64_T1) && MR_SMUL64_T1
#define MR_ROW1_T1 1
#else
#define MR_ROW1_T1 0
#endif

#if MR_MUL32_ONLY
/* One term m obj[j] >> s of a prepared clip row (draw_prep), ns = 32 - s. */
typedef struct clip_term {
    int32_t m;
    uint8_t j, s, ns;
} clip_term;

/* A row of one term as one shift (draw_prep.one_term): clip =
 * mr_clip_row1(m, obj[j], kl, kh, t, nt), K = k 2^s = kh 2^32 + kl, t =
 * s + f, nt = 32 - t. */
typedef mr_clip_row1_t clip_row1;
#endif

/* What an indexed MR_TRIANGLES draw call reads per vertex and per
 * triangle, from state that no call inside the draw can change. */
typedef struct draw_prep {
    mr_clipprep xp;           /* valid when xp_ok */
    const mr_q16_t *vptr;     /* vertex array */
    uint32_t vstride;         /* in mr_q16_t, <= 255 */
    int64_t W8, H8;           /* viewport width, height * 8 (<= 2^19) */
    uint16_t xmax, ymax;      /* largest x_q4, y_q4 */
    uint8_t xp_ok;            /* 3-component vertices, mr_matrix_clip_prep */
    uint8_t keep_neg, keep_pos; /* lface + 1 of a triangle whose window area
                                   is negative / positive (lface: its face
                                   when lit faces are kept apart in bin[1],
                                   else 0); 0: culled */
    uint8_t prov_last;        /* provoking vertex is the last */
    uint32_t rflags;          /* raster_flags() */
    const mr_q16_t *nptr;     /* normal array, when lit_arr */
    uint32_t nstride;
    uint8_t lit_arr;          /* MR_LIGHTING with a normal array */
    uint8_t need_eye;         /* mr_light_needs_eye() */
    uint8_t normalize;        /* MR_NORMALIZE */
    uint8_t light_dir;        /* mr_light_all_directional() */
    uint8_t area32;           /* xmax, ymax <= 32767: 32-bit window areas */
    uint8_t pass_all;         /* in_pass holds for every row span in [0, ymax] */
#if MR_MUL32_ONLY
    /* xp's terms with m != 0 (row r: t[tn[r - 1]] .. t[tn[r] - 1], tn[-1]
     * = 0), when halves_ok: every term shift s and row shift f in
     * [1, 31] (ns, nf: 32 - s, 32 - f), so each shift is one of 32-bit
     * halves (clip_w1_halves) */
    clip_term t[12];
    uint8_t tn[4], f[4], nf[4];
    uint8_t halves_ok;
    uint8_t one_term;         /* halves_ok with one term per row (tn = 1, 2, 3,
                                 4), each of them a clip_row1 in row1 */
    clip_row1 row1[4];
#if MR_ROW1_T1
    /* cache_miss_w1_1t when one_term, else cache_miss_w1 */
    void (*miss)(mr_ctx *ctx, const struct draw_prep *dp, mr_vcache_entry *e,
                 uint16_t index);
#endif
    uint8_t nmat_zeros;       /* ctx->nmat has an element 0 (xform3_skip0) */
    uint8_t nmat_ident;       /* ctx->nmat is the identity */
#endif
    /* last: the fields above stay within the short load offsets of
     * Armv6-M */
    int64_t light_base[2][3]; /* mr_light_dir_base(), when light_dir (face 1
                                 with two-sided lighting only) */
} draw_prep;

#if MR_ROW1_T1
static void cache_miss_w1(mr_ctx *ctx, const draw_prep *dp, mr_vcache_entry *e,
                          uint16_t index);
static void cache_miss_w1_1t(mr_ctx *ctx, const draw_prep *dp, mr_vcache_entry *e,
                             uint16_t index);
#endif

static unsigned keep_code(const mr_ctx *ctx, int64_t area)
{
    int face = facing(ctx, area);
    return face < 0 || culled(ctx, face) ? 0u : (unsigned)face + 1u;
}

static MR_MAYBE_UNUSED void draw_prep_init(const mr_ctx *ctx, draw_prep *dp)
{
    dp->vptr = ctx->st.vertex_ptr;
    dp->vstride = ctx->st.vertex_stride;
    dp->xp_ok = (uint8_t)(ctx->st.vertex_size == 3 && mr_matrix_clip_prep(ctx, &dp->xp));
    dp->W8 = (int64_t)ctx->tgt.width_px * 8;
    dp->H8 = (int64_t)ctx->tgt.height_px * 8;
    dp->xmax = (uint16_t)(dp->W8 * 2 > 65535 ? 65535 : dp->W8 * 2);
    dp->ymax = (uint16_t)(dp->H8 * 2 > 65535 ? 65535 : dp->H8 * 2);
    /* keep_code is face + 1 or 0; without two-sided lighting both faces
     * bin lit face 0 */
    int two_side = MR_ENABLED(ctx, MR_LIGHTING) && ctx->st.two_side;
    unsigned kn = keep_code(ctx, -1), kp = keep_code(ctx, 1);
    dp->keep_neg = (uint8_t)(kn != 0 && !two_side ? 1u : kn);
    dp->keep_pos = (uint8_t)(kp != 0 && !two_side ? 1u : kp);
    dp->prov_last = ctx->st.provoking != MR_FIRST_VERTEX_CONVENTION;
    dp->rflags = raster_flags(ctx);
    dp->nptr = ctx->st.normal_ptr;
    dp->nstride = ctx->st.normal_stride;
    dp->lit_arr = (uint8_t)(MR_ENABLED(ctx, MR_LIGHTING) && ctx->st.normal_ptr != NULL);
    dp->need_eye = (uint8_t)(dp->lit_arr && mr_light_needs_eye(ctx));
    dp->normalize = (uint8_t)MR_ENABLED(ctx, MR_NORMALIZE);
    dp->light_dir = (uint8_t)(dp->lit_arr && mr_light_all_directional(ctx));
    if (dp->light_dir)
        mr_light_dir_base(ctx, two_side ? 2 : 1, dp->light_base);
    dp->area32 = (uint8_t)(dp->xmax <= 32767 && dp->ymax <= 32767);
    /* a span 0 <= ymin_q4 <= ymax_q4 <= ymax has r1 = (ymax_q4 + 8) >> 4
     * >= 0 and r0 = (ymin_q4 - 8) >> 4 <= (ymax - 8) >> 4 (the shift is
     * monotone): in_pass is true for it when pass_y0 <= 0 and
     * (ymax - 8) >> 4 < pass_y1 (a pass of every row the viewport's
     * vertices can reach). The pass stays the same for the whole draw. */
    dp->pass_all = (uint8_t)(ctx->pass_y0 <= 0 && ((dp->ymax - 8) >> 4) < ctx->pass_y1);
#if MR_MUL32_ONLY
    dp->halves_ok = dp->xp_ok;
    unsigned n = 0;
    dp->tn[3] = 0;
    for (int r = 0; dp->xp_ok && r < 4; r++) {
        for (int j = 0; j < 3; j++) {
            if (dp->xp.m[r][j] == 0)
                continue;
            unsigned sh = dp->xp.sh[r][j];
            if (sh < 1u || sh > 31u)
                dp->halves_ok = 0;
            dp->t[n].m = dp->xp.m[r][j];
            dp->t[n].j = (uint8_t)j;
            dp->t[n].s = (uint8_t)sh;
            dp->t[n].ns = (uint8_t)(32u - sh);
            n++;
        }
        dp->tn[r] = (uint8_t)n;
        unsigned f = dp->xp.f[r];
        if (f < 1u || f > 31u)
            dp->halves_ok = 0;
        dp->f[r] = (uint8_t)f;
        dp->nf[r] = (uint8_t)(32u - f);
    }
    if (n == 12u) /* nothing to skip: mr_matrix_clip_w1 (clip_w1_rows) */
        dp->halves_ok = 0;
    dp->one_term = (uint8_t)(dp->halves_ok && dp->tn[0] == 1u && dp->tn[1] == 2u &&
                             dp->tn[2] == 3u && dp->tn[3] == 4u);
    /* the rows of one term as mr_clip_row1 where its bounds hold (s >= 1
     * by halves_ok), else the general loop */
    for (int r = 0; dp->one_term && r < 4; r++) {
        const clip_term *tp = &dp->t[r];
        unsigned t = (unsigned)tp->s + dp->f[r];
        int64_t k = dp->xp.k[r], lim = (int64_t)1 << (62 - tp->s);
        if (t > 31u || k >= lim || k <= -lim) {
            dp->one_term = 0;
            break;
        }
        uint64_t K = (uint64_t)k << tp->s; /* k 2^s, |k 2^s| < 2^62 */
        dp->row1[r].m = tp->m;
        dp->row1[r].kl = (uint32_t)K;
        dp->row1[r].kh = (uint32_t)(K >> 32);
        dp->row1[r].j = tp->j;
        dp->row1[r].t = (uint8_t)t;
        dp->row1[r].nt = (uint8_t)(32u - t);
    }
#if MR_ROW1_T1
    dp->miss = dp->one_term ? cache_miss_w1_1t : cache_miss_w1;
#endif
    dp->nmat_zeros = 0;
    dp->nmat_ident = 1;
    for (int i = 0; i < 9; i++) {
        if (ctx->nmat[i] == 0)
            dp->nmat_zeros = 1;
        if (ctx->nmat[i] != (i % 4 == 0 ? MR_Q16_ONE : 0))
            dp->nmat_ident = 0;
    }
#endif
}

/* mr_clip_outcode of (x, y, z, w) passed by value (the values stay in
 * registers on the caller's common path). */
static __attribute__((noinline)) uint8_t outcode4(mr_q16_t x, mr_q16_t y, mr_q16_t z,
                                                  mr_q16_t w)
{
    const mr_q16_t c[4] = {x, y, z, w};
    return mr_clip_outcode(c);
}

#if MR_MUL32_ONLY
/* mr_matrix_clip_w1 for a 32-bit-product multiplier: the same integers,
 * one row at a time (the 64-bit products are ~20 instructions each and
 * do not all fit the eight low registers), a term with m = 0 (a dropped
 * element, sh = 0: the term is 0) skipped; matrices from perspective and
 * axis-aligned model-views drop about half of them. */
static __attribute__((noinline)) void clip_w1_rows(const draw_prep *dp, const mr_q16_t obj[3],
                                                   mr_q16_t clip[4])
{
    const mr_clipprep *xp = &dp->xp;
    if (dp->tn[3] == 12u) { /* no m = 0: the unrolled form is shorter */
        mr_matrix_clip_w1(xp, obj, clip);
        return;
    }
    for (int r = 0; r < 4; r++) {
        int64_t acc = xp->k[r];
        for (int j = 0; j < 3; j++) {
            if (xp->m[r][j] != 0)
                acc += mr_smul64(xp->m[r][j], obj[j]) >> xp->sh[r][j];
        }
        clip[r] = mr_sat32(acc >> xp->f[r]);
    }
}
#endif

#if MR_MUL32_ONLY
/* clip_w1_rows with dp->halves_ok: the same integers. A term's
 * floor(p / 2^s), 1 <= s <= 31, has the halves ph >> s and
 * (pl >> s) | (ph << (32 - s)); the row's sum v (|v| < 2^63, see
 * mr_matrix_clip_w1) is kept as uint64 (wraps back to v); v >> f likewise,
 * in int32 exactly when its high half is the low half's sign, else
 * saturated by the high half's sign (mr_sat32). */
static __attribute__((noinline)) void clip_w1_halves(const draw_prep *dp, const mr_q16_t obj[3],
                                                     mr_q16_t clip[4])
{
    if (dp->one_term) {
        const clip_row1 *rp = dp->row1;
#if MR_ROW1_T1
        clip[0] = mr_clip_row1_t1(&rp[0], obj);
        clip[1] = mr_clip_row1_t1(&rp[1], obj);
        clip[2] = mr_clip_row1_t1(&rp[2], obj);
        clip[3] = mr_clip_row1_t1(&rp[3], obj);
#else
        for (int r = 0; r < 4; r++, rp++)
            clip[r] = mr_clip_row1(rp->m, obj[rp->j], rp->kl, rp->kh, rp->t, rp->nt);
#endif
        return;
    }
    const clip_term *tp = dp->t;
    for (int r = 0; r < 4; r++) {
        /* acc = hi 2^32 + lo, the carry of the low halves' sum added */
        uint32_t lo = (uint32_t)dp->xp.k[r], hi = (uint32_t)((uint64_t)dp->xp.k[r] >> 32);
        for (const clip_term *te = dp->t + dp->tn[r]; tp != te; tp++) {
            int64_t p = mr_smul64(tp->m, obj[tp->j]);
            uint32_t pl = (uint32_t)p, ph = (uint32_t)(p >> 32);
            unsigned sh = tp->s;
            uint32_t ql = (pl >> sh) | (ph << tp->ns);
            uint32_t qh = (uint32_t)((int32_t)ph >> sh);
            lo += ql;
            hi += qh + (lo < ql);
        }
        unsigned f = dp->f[r];
        uint32_t rl = (lo >> f) | (hi << dp->nf[r]);
        int32_t rh = (int32_t)hi >> f;
        clip[r] = rh == ((int32_t)rl >> 31) ? (int32_t)rl : rh < 0 ? INT32_MIN : INT32_MAX;
    }
}
#endif

/* cache_miss for 3-component vertices through the prepared matrix: the
 * same clip coordinates, outcode and projection. */
static inline __attribute__((always_inline)) void cache_miss_w1_in(mr_ctx *ctx,
                                                                   const draw_prep *dp,
                                                                   mr_vcache_entry *e,
                                                                   uint16_t index, int one)
{
    /* e: the slot of index */
    mr_q16_t clip[4];
    (void)one;
#if MR_MUL32_ONLY
#if MR_ROW1_T1
    if (one) {
        /* clip_w1_halves' one-term rows, here: no call */
        const mr_q16_t *obj = dp->vptr + (uint32_t)index * dp->vstride;
        clip[0] = mr_clip_row1_t1(&dp->row1[0], obj);
        clip[1] = mr_clip_row1_t1(&dp->row1[1], obj);
        clip[2] = mr_clip_row1_t1(&dp->row1[2], obj);
        clip[3] = mr_clip_row1_t1(&dp->row1[3], obj);
    } else
#endif
    if (dp->halves_ok)
        clip_w1_halves(dp, dp->vptr + (uint32_t)index * dp->vstride, clip);
    else
        clip_w1_rows(dp, dp->vptr + (uint32_t)index * dp->vstride, clip);
#else
    mr_matrix_clip_w1(&dp->xp, dp->vptr + (uint32_t)index * dp->vstride, clip);
#endif
    ctx->stats.vertices_transformed++;
    e->key = index;
    e->p.bin[0] = e->p.bin[1] = MR_NO_VERT;
    /* -w <= c <= w as one unsigned compare of c + w against 2w (w > 0;
     * int64: no wrap); anything else takes the full outcode */
    int64_t w = clip[3];
#if MR_MUL32_ONLY
    /* the same tests in uint32: for 0 < w < 2^31 and int32 c, c + w in
     * [0, 2^32 - 2] stays itself, and a negative c + w wraps to at least
     * 2^31 + w > 2 w */
    uint32_t uw = (uint32_t)w, w2 = 2u * uw;
    if (clip[3] > 0 && (uint32_t)clip[0] + uw <= w2 && (uint32_t)clip[1] + uw <= w2 &&
        (uint32_t)clip[2] + uw <= w2) {
#else
    uint64_t w2 = (uint64_t)(2 * w);
    if (w > 0 && (uint64_t)(clip[0] + w) <= w2 && (uint64_t)(clip[1] + w) <= w2 &&
        (uint64_t)(clip[2] + w) <= w2) {
#endif
        e->p.outcode = 0;
    } else {
        e->p.outcode = outcode4(clip[0], clip[1], clip[2], clip[3]);
        if (e->p.outcode != 0)
            return;
        w = 1; /* outcode 0 with w <= 0: w = 0 and x = y = z = 0 (project) */
    }
    project_in(clip, w, dp->W8, dp->H8, dp->xmax, dp->ymax, &e->p);
}

static __attribute__((noinline)) void cache_miss_w1(mr_ctx *ctx, const draw_prep *dp,
                                                   mr_vcache_entry *e, uint16_t index)
{
    cache_miss_w1_in(ctx, dp, e, index, 0);
}

#if MR_ROW1_T1
/* cache_miss_w1 with dp->one_term: the rows inline in their own copy (in
 * the shared one its registers and frame cost the other draws more than
 * the call) */
static __attribute__((noinline)) void cache_miss_w1_1t(mr_ctx *ctx, const draw_prep *dp,
                                                      mr_vcache_entry *e, uint16_t index)
{
    cache_miss_w1_in(ctx, dp, e, index, 1);
}
#define CACHE_MISS_W1(ctx, dp, e, x) (dp)->miss(ctx, dp, e, x)
#else
#define CACHE_MISS_W1 cache_miss_w1
#endif

static __attribute__((noinline)) uint16_t bin_entry(mr_ctx *ctx, const draw_prep *dp,
                                                    mr_vcache_entry *e, unsigned index,
                                                    int lface)
{
    if (dp->lit_arr) {
        /* bin_vertex and vertex_color for an array vertex with a normal
         * array: the same calls on the same values */
        uint16_t bi = mr_bin_alloc_verts(ctx, 1);
        if (bi == MR_NO_VERT)
            return bi;
        mr_q16_t n[3], col[4];
        const mr_q16_t *nv = dp->nptr + index * dp->nstride;
#if MR_MUL32_ONLY
        if (dp->nmat_zeros)
            xform3_skip0(ctx->nmat, nv, n, dp->nmat_ident);
        else
#endif
            xform3(ctx->nmat, nv, n);
        if (dp->normalize)
            normalize_q16(n);
        ctx->stats.vertices_lit++;
        if (dp->light_dir) {
            mr_light_vertex_dir(ctx, n, lface, dp->light_base, col);
        } else {
            mr_q16_t eye[4] = {0, 0, 0, MR_Q16_ONE};
            if (dp->need_eye) {
                const mr_q16_t *o = dp->vptr + index * dp->vstride;
#if MR_MUL32_ONLY
                xform4_w1_skip0(&ctx->st.modelview[ctx->st.mv_top], o, eye);
#else
                const mr_q16_t obj[4] = {o[0], o[1], o[2], MR_Q16_ONE};
                xform4(&ctx->st.modelview[ctx->st.mv_top], obj, eye);
#endif
            }
            mr_light_vertex(ctx, eye, n, lface, col);
        }
        mr_bvert *bv = mr_bin_vert(ctx, bi);
        bv->x_q4 = e->p.x_q4;
        bv->y_q4 = e->p.y_q4;
        bv->z16 = e->p.z16;
        bv->invw_m = e->p.invw_m;
        bv->invw_e = e->p.invw_e;
        /* q16_to_u8 of a lit colour (clamped to [0, 1]): v 255 < 2^24 */
        bv->r = (uint8_t)(((uint32_t)col[0] * 255u + 0x8000u) >> 16);
        bv->g = (uint8_t)(((uint32_t)col[1] * 255u + 0x8000u) >> 16);
        bv->b = (uint8_t)(((uint32_t)col[2] * 255u + 0x8000u) >> 16);
        e->p.bin[lface] = bi;
        return bi;
    }
    vref v;
    v.p = &e->p;
    v.pv = NULL;
    v.index = (uint16_t)index;
    return bin_vertex(ctx, &v, lface);
}

MR_HOT uint16_t bin_vertex_fast(mr_ctx *ctx, const draw_prep *dp, mr_vcache_entry *e,
                                unsigned index, int lface)
{
    uint16_t b = e->p.bin[lface];
    return b != MR_NO_VERT ? b : bin_entry(ctx, dp, e, index, lface);
}

/* tri() on three cache entries in place. */
static __attribute__((noinline)) void tri_entries(mr_ctx *ctx, mr_vcache_entry *e0,
                                                  mr_vcache_entry *e1, mr_vcache_entry *e2,
                                                  unsigned x0, unsigned x1, unsigned x2)
{
    vref va, vb, vc;
    va.pv = vb.pv = vc.pv = NULL;
    va.index = (uint16_t)x0;
    vb.index = (uint16_t)x1;
    vc.index = (uint16_t)x2;
    va.p = &e0->p;
    vb.p = &e1->p;
    vc.p = &e2->p;
    ctx->stats.prims_in--; /* tri() counts it (tris_fast's count) */
    tri(ctx, &va, &vb, &vc);
}

/* tri() for three cached vertices in place (no MR_CFG_PHONG shading):
 * the same tests in the same order, the state read from dp. Returns 1
 * (nothing done) for a clipped triangle with two equal indices, which
 * takes the copies as before; else 0. */
MR_HOT int tri_fast(mr_ctx *ctx, const draw_prep *dp, mr_vcache_entry *e0,
                    mr_vcache_entry *e1, mr_vcache_entry *e2, unsigned x0, unsigned x1,
                    unsigned x2)
{
    const mr_pproj *pa = &e0->p, *pb = &e1->p, *pc = &e2->p;
    if (pa->outcode | pb->outcode | pc->outcode) {
        if (x0 == x1 || x1 == x2 || x0 == x2)
            return 1;
        tri_entries(ctx, e0, e1, e2, x0, x1, x2);
        return 0;
    }
    unsigned keep;
#if MR_MUL32_ONLY
    {
        /* dp->area32 (draw_indexed's condition for this path here):
         * coordinates in [0, 32767], |d| <= 32767, each product < 2^30,
         * their difference < 2^31; its sign tested in int32 */
        int32_t ax = pa->x_q4, ay = pa->y_q4;
        int32_t area = ((int32_t)pb->x_q4 - ax) * ((int32_t)pc->y_q4 - ay) -
                       ((int32_t)pc->x_q4 - ax) * ((int32_t)pb->y_q4 - ay);
        keep = area < 0 ? dp->keep_neg : area > 0 ? dp->keep_pos : 0u;
    }
#else
    {
        int64_t ax = pa->x_q4, ay = pa->y_q4;
        int64_t area = ((int64_t)pb->x_q4 - ax) * ((int64_t)pc->y_q4 - ay) -
                       ((int64_t)pc->x_q4 - ax) * ((int64_t)pb->y_q4 - ay);
        keep = area < 0 ? dp->keep_neg : area > 0 ? dp->keep_pos : 0u;
    }
#endif
    if (keep == 0)
        return 0;
    /* unclipped: y_q4 in [0, dp->ymax] (project_in, project), so a pass
     * of all rows takes every span (dp->pass_all) */
    if (!dp->pass_all) {
        int ymin = pa->y_q4, ymax = pa->y_q4;
        if (pb->y_q4 < ymin) ymin = pb->y_q4;
        if (pb->y_q4 > ymax) ymax = pb->y_q4;
        if (pc->y_q4 < ymin) ymin = pc->y_q4;
        if (pc->y_q4 > ymax) ymax = pc->y_q4;
        if (!in_pass(ctx, ymin, ymax))
            return 0;
    }
    int lface = (int)keep - 1;
    uint16_t ia = bin_vertex_fast(ctx, dp, e0, x0, lface);
    uint16_t ib = bin_vertex_fast(ctx, dp, e1, x1, lface);
    uint16_t ic = bin_vertex_fast(ctx, dp, e2, x2, lface);
    if (ia == MR_NO_VERT || ib == MR_NO_VERT || ic == MR_NO_VERT)
        return 0;
    /* mr_bin_state's own test first: no call while the flags stay */
    if (ctx->raster_flags != dp->rflags && mr_bin_state(ctx, dp->rflags) != 0)
        return 0;
    if (dp->prov_last)
        (void)mr_bin_push(ctx, MR_BK_TRI, ia, ib, ic);
    else /* rotate so that the provoking vertex is stored last */
        (void)mr_bin_push(ctx, MR_BK_TRI, ib, ic, ia);
    return 0;
}

/* Triangle i / 3 through the private copies (assemble, write-back).
 * i is a multiple of 3 and no copy is live on entry (every write-back
 * clears them all), so vertices i and i + 1 would assemble nothing and
 * write nothing back: only vertex i + 2 is assembled. */
static __attribute__((noinline)) void tri_copies(mr_ctx *ctx, arr_src *s, unsigned i)
{
    assemble(ctx, MR_TRIANGLES, i + 2u, arr_get, s);
    arr_writeback(s);
}

/* The MR_TRIANGLES loop of draw_indexed with dp (3-component vertices,
 * no Phong). Three indices in three different cache slots use the
 * entries in place (fetching one cannot evict another, and the bin
 * indices that tri() stores are the ones the write-back would have
 * stored); others take the private copies. Three hits name three
 * different slots unless two indices are equal: such a triangle has zero
 * window area when unclipped (the same x_q4, y_q4) and is rejected the
 * same way in place; tri_fast sends it to the copies when clipped.
 * Returns the number of indices used. */
/* Triangle i / 3 = (x0, x1, x2) of tris_fast; p: its indices in
 * s->indices (i = p - s->indices, computed on the copies' path only), or
 * NULL (array draws: i given). */
MR_HOT void tri_at(mr_ctx *ctx, const draw_prep *dp, arr_src *s, const uint16_t *p,
                   unsigned i, unsigned x0, unsigned x1, unsigned x2)
{
    const unsigned m = MR_VCACHE_SIZE - 1u;
    mr_vcache_entry *vc = ctx->vcache;
    mr_vcache_entry *e0 = &vc[x0 & m], *e1 = &vc[x1 & m], *e2 = &vc[x2 & m];
    /* x < vertex_count <= 65535 (draw_indexed's check): x is the key
     * without truncation; three hits exactly when the or of the xors is 0 */
    if (((e0->key ^ x0) | (e1->key ^ x1) | (e2->key ^ x2)) != 0) {
        int h0 = e0->key == x0, h1 = e1->key == x1, h2 = e2->key == x2;
        if (e0 == e1 || e1 == e2 || e0 == e2) {
            ctx->stats.prims_in--; /* tri() counts it */
            tri_copies(ctx, s, p ? (unsigned)(p - s->indices) : i);
            return;
        }
        /* in place: cache_miss_w1 fills the slot it is given */
        if (!h0)
            CACHE_MISS_W1(ctx, dp, e0, (uint16_t)x0);
        if (!h1)
            CACHE_MISS_W1(ctx, dp, e1, (uint16_t)x1);
        if (!h2)
            CACHE_MISS_W1(ctx, dp, e2, (uint16_t)x2);
    }
    if (tri_fast(ctx, dp, e0, e1, e2, x0, x1, x2) != 0) {
        ctx->stats.prims_in--; /* tri() counts it */
        tri_copies(ctx, s, p ? (unsigned)(p - s->indices) : i);
    }
}

static MR_MAYBE_UNUSED __attribute__((noinline)) unsigned tris_fast(
    mr_ctx *ctx, const draw_prep *dp, arr_src *s, unsigned count, const uint16_t *idx,
    unsigned first)
{
    const unsigned n = count - count % 3u;
    /* every triangle counted here, once: tri() counts again the ones
     * that take tri_entries or tri_copies, which take their count back
     * first */
    ctx->stats.prims_in += n / 3u;
#if defined(__OPTIMIZE_SIZE__)
    for (unsigned i = 0; i < n; i += 3u) {
        if (idx)
            tri_at(ctx, dp, s, NULL, i, idx[i], idx[i + 1u], idx[i + 2u]);
        else
            tri_at(ctx, dp, s, NULL, i, first + i, first + i + 1u, first + i + 2u);
    }
#else
    if (idx) {
        for (const uint16_t *p = idx, *end = idx + n; p != end; p += 3)
            tri_at(ctx, dp, s, p, 0u, p[0], p[1], p[2]);
    } else {
        for (unsigned i = 0; i < n; i += 3u)
            tri_at(ctx, dp, s, NULL, i, first + i, first + i + 1u, first + i + 2u);
    }
#endif
    return n;
}

static void draw_indexed(mr_ctx *ctx, int mode, unsigned count, const uint16_t *idx,
                         unsigned first)
{
    if (ctx->in_begin || !ctx->in_frame) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (!mode_valid(mode)) {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    if (ctx->st.vertex_ptr == NULL) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    /* Every index must name an array element: checked up front, so a bad
     * mesh draws nothing rather than reading outside the array. */
    {
        const unsigned n = ctx->st.vertex_count;
        int bad = 0;
        if (idx) {
            /* branch-free: idx + (2^16 - n) < 2^17 has bit 16 set exactly
             * when idx >= n (n <= 65535) */
            const uint32_t c = 0x10000u - n;
            uint32_t a0 = 0, a1 = 0;
            unsigned i = 0;
#if MR_LANES64
            /* four indices per 64-bit word (a may_alias load of
             * 2-byte alignment; the lane order does not matter): lanes
             * 0, 2 and lanes 1, 3 each in the low halves of the two
             * 32-bit slots, + c in each slot < 2^17 (no carry from one
             * slot into the other), so bit 16 or 48 of the or of the
             * sums is set exactly when some idx >= n */
            {
                typedef uint64_t __attribute__((may_alias, aligned(2))) mr_idx4;
                const uint64_t lo = 0x0000FFFF0000FFFFu, c2 = (uint64_t)c * 0x100000001u;
                uint64_t b0 = 0, b1 = 0, b2 = 0, b3 = 0;
                const uint16_t *p = idx, *end = idx + (count & ~7u);
                for (; p != end; p += 8) {
                    uint64_t w = *(const mr_idx4 *)(const void *)p;
                    uint64_t v = *(const mr_idx4 *)(const void *)(p + 4);
                    b0 |= (w & lo) + c2;
                    b1 |= ((w >> 16) & lo) + c2;
                    b2 |= (v & lo) + c2;
                    b3 |= ((v >> 16) & lo) + c2;
                }
                i = count & ~7u;
                b0 |= b1 | b2 | b3;
                a0 = (uint32_t)b0 | (uint32_t)(b0 >> 32);
            }
#endif
            for (; i + 2u <= count; i += 2u) {
                a0 |= idx[i] + c;
                a1 |= idx[i + 1u] + c;
            }
            if (i < count)
                a0 |= idx[i] + c;
            bad = ((a0 | a1) & 0x10000u) != 0;
        } else {
            bad = count > 0 && first + count - 1u >= n; /* the largest index */
        }
        if (bad) {
            mr_set_error(ctx, MR_E_INVALID_VALUE);
            return;
        }
    }
    mr_matrix_update(ctx);
    for (unsigned i = 0; i < MR_VCACHE_SIZE; i++)
        ctx->vcache[i].key = MR_VC_EMPTY;
    arr_src s;
    s.ctx = ctx;
    s.indices = idx;
    s.first = first;
    for (int r = 0; r < 4; r++)
        s.refs[r].p = NULL;
    unsigned i = 0;
    if (mode == MR_TRIANGLES) {
        /* Independent triangles whose three indices sit in three different
         * cache slots use the entries in place (no copies, no write-back):
         * fetching one cannot evict another, and the bin indices that
         * tri() stores are the ones the write-back would have stored
         * (tris_fast: the same with the prepared state). */
        const unsigned m = MR_VCACHE_SIZE - 1u;
        int fast = 0;
#if MR_GEOM_FAST
        draw_prep dp;
        draw_prep_init(ctx, &dp);
        fast = dp.xp_ok;
#if MR_MUL32_ONLY
        /* tri_fast's window areas in 32 bits (frames up to 2048 px) */
        fast = fast && dp.area32;
#endif
#if MR_CFG_PHONG
        if (mr_phong_on(ctx))
            fast = 0;
#endif
        if (fast)
            i = tris_fast(ctx, &dp, &s, count, idx, first);
#endif
        if (!fast) {
            for (; i + 3u <= count; i += 3u) {
                unsigned x0 = idx ? idx[i] : first + i;
                unsigned x1 = idx ? idx[i + 1u] : first + i + 1u;
                unsigned x2 = idx ? idx[i + 2u] : first + i + 2u;
                if ((x0 & m) == (x1 & m) || (x1 & m) == (x2 & m) || (x0 & m) == (x2 & m)) {
                    tri_copies(ctx, &s, i);
                    continue;
                }
                vref va, vb, vc;
                va.pv = vb.pv = vc.pv = NULL;
                va.index = (uint16_t)x0;
                vb.index = (uint16_t)x1;
                vc.index = (uint16_t)x2;
                va.p = &cache_get(ctx, (uint16_t)x0)->p;
                vb.p = &cache_get(ctx, (uint16_t)x1)->p;
                vc.p = &cache_get(ctx, (uint16_t)x2)->p;
                tri(ctx, &va, &vb, &vc);
            }
        }
    }
    /* The first vertex is kept for fans and loops; its private copy keeps
     * its bin indices for the whole draw call. */
    for (; i < count; i++) {
        assemble(ctx, mode, i, arr_get, &s);
        if (mode == MR_TRIANGLE_FAN || mode == MR_LINE_LOOP) {
            /* write back all but the first (kept live in refs[0]) */
            for (int r = 1; r < 4; r++) {
                if (s.refs[r].p == NULL)
                    continue;
                mr_vcache_entry *e = &ctx->vcache[s.slot[r]];
                if (e->key == (uint16_t)(s.refs[r].index + 1u)) {
                    e->p.bin[0] = s.proj[r].bin[0];
                    e->p.bin[1] = s.proj[r].bin[1];
                }
                s.refs[r].p = NULL;
            }
        } else {
            arr_writeback(&s);
        }
    }
    if (mode == MR_LINE_LOOP && count >= 2)
        line(ctx, arr_get(&s, count - 1u), arr_get(&s, 0));
}

void mr_draw_elements(mr_ctx *ctx, int mode, int count, const uint16_t *indices)
{
    if (count < 0 || (indices == NULL && count > 0)) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    draw_indexed(ctx, mode, (unsigned)count, indices, 0);
}

void mr_draw_arrays(mr_ctx *ctx, int mode, int first, int count)
{
    if (first < 0 || count < 0 || (uint32_t)first + (uint32_t)count > 65536u) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    draw_indexed(ctx, mode, (unsigned)count, NULL, (unsigned)first);
}
