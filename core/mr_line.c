/*
 * mr_line.c - lines, points and 2D boxes: binning (window clipping) and
 * rasterization into band rows.
 *
 * Pixel rule (CONVENTIONS, Lines). Endpoints are snapped to Q4. With
 * dx = xb - xa, dy = yb - ya the line is x-major when |dx| >= |dy|, else
 * y-major; "major" p and "minor" q name the two axes. The line covers, for
 * every pixel index k whose centre c = 16 k + 8 (Q4) lies in [pa, pb)
 * (or (pb, pa] when pb < pa), the pixel with major index k and minor index
 * floor(q(c) / 16), q(c) = qa + (c - pa) (qb - qa) / (pb - pa) exactly
 * (rational). So the first end is covered and the last is not; a zero
 * length line covers nothing. Depth and smooth colour at such a pixel are
 * the ends' values interpolated at u = |c - pa| / |pb - pa| and rounded
 * to nearest: (fa (D - u') + fb u' + D/2) div D with u' = |c - pa| in Q4,
 * D = |pb - pa|. Window-space interpolation (no perspective correction).
 *
 * Exactness under clipping. Every pixel is a function of the unclipped
 * line alone: the binner clips the segment against the frame / pass rows
 * (3D lines with Liang-Barsky, 2D lines with Cohen-Sutherland, window
 * widened by one pixel), turns the clipped ends into a range of major
 * indices one pixel wider on each side, trims that range exactly with the
 * line's own integer error term and stores the error term of the first
 * pixel kept. The band rasterizer restricts the range to its rows with one
 * exact division and starts from the unclipped line's error term there, so
 * neither the window nor the band height changes a pixel.
 */
#include "mr_internal.h"

/* ------------------------------------------------------------------ */
/* Record packing (little-endian bytes; see mr_lrec in mr_internal.h)    */
/* ------------------------------------------------------------------ */
static void put16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static void put24(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
}
static uint32_t get16(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
}
static int32_t get16s(const uint8_t *p)
{
    return (int32_t)(int16_t)(uint16_t)get16(p);
}
static uint32_t get24(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
}
static int32_t get24s(const uint8_t *p)
{
    uint32_t v = get24(p);
    return (int32_t)(v ^ 0x800000u) - 0x800000;
}

/* floor(a / b); inline with MR_HW_DIV32 (see below) */
#if MR_HW_DIV32
static inline int64_t floor_div64(int64_t a, int64_t b) /* b > 0 */
#else
static int64_t floor_div64(int64_t a, int64_t b) /* b > 0 */
#endif
{
#if MR_HW_DIV32
    /* a variable b through mr_sdiv64 (no libgcc 64-bit division); a
     * constant one (16, visible once inlined) keeps the C division's
     * shifts */
    if (!__builtin_constant_p(b)) {
        int64_t r, q = mr_sdiv64(a, b, &r);
        return r < 0 ? q - 1 : q;
    }
#endif
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
static int64_t ceil_div64(int64_t a, int64_t b) /* b > 0 */
{
    return -floor_div64(-a, b);
}

/* Q16 px to Q4 (round half up), clamped to the documented range. */
static int32_t q16_to_q4(mr_q16_t v)
{
    int32_t r = (int32_t)(((int64_t)v + 2048) >> 12);
    return r > MR_LINE_Q4_MAX ? MR_LINE_Q4_MAX : r < -MR_LINE_Q4_MAX ? -MR_LINE_Q4_MAX : r;
}

static uint16_t q16_to_z16(mr_q16_t z)
{
    int64_t v = ((int64_t)z * 65535 + 0x8000) >> 16;
    return (uint16_t)(v < 0 ? 0 : v > 65535 ? 65535 : v);
}

/* Rows binned by this pass: [*y0, *y1). */
static void pass_rows(const mr_ctx *ctx, int *y0, int *y1)
{
    if (ctx->pass_y1 > ctx->pass_y0) {
        *y0 = ctx->pass_y0;
        *y1 = ctx->pass_y1 < ctx->tgt.height_px ? ctx->pass_y1 : ctx->tgt.height_px;
        if (*y0 < 0)
            *y0 = 0;
    } else {
        *y0 = 0;
        *y1 = ctx->tgt.height_px;
    }
}

/* ------------------------------------------------------------------ */
/* The line equation                                                    */
/* ------------------------------------------------------------------ */
typedef struct {
    int32_t pa, qa;  /* start, major / minor, Q4 */
    int32_t D;       /* |pb - pa| > 0 */
    int32_t dm;      /* qb - qa, |dm| <= D */
    int s;           /* +1 / -1: direction of the major axis */
    int ymajor;
    int32_t kf;      /* major index of the line's first pixel */
    int32_t count;   /* pixels of the unclipped line */
    int32_t uf;      /* |c(kf) - pa|, in [0, 16) */
} leq;

/* Sets up the line; returns the number of pixels of the unclipped line. */
static int32_t leq_init(leq *e, int32_t xa, int32_t ya, int32_t xb, int32_t yb)
{
    int32_t dx = xb - xa, dy = yb - ya;
    int32_t adx = dx < 0 ? -dx : dx, ady = dy < 0 ? -dy : dy;
    e->ymajor = ady > adx;
    int32_t pb;
    if (e->ymajor) {
        e->pa = ya; pb = yb; e->qa = xa; e->dm = dx; e->D = ady;
    } else {
        e->pa = xa; pb = xb; e->qa = ya; e->dm = dy; e->D = adx;
    }
    if (e->D == 0)
        return e->count = 0;
    e->s = pb > e->pa ? 1 : -1;
    if (e->s > 0) {
        /* centres 16k + 8 in [pa, pb) */
        e->kf = (int32_t)ceil_div64((int64_t)e->pa - 8, 16);
        int32_t kl = (int32_t)ceil_div64((int64_t)pb - 8, 16) - 1;
        e->count = kl - e->kf + 1;
        e->uf = 16 * e->kf + 8 - e->pa;
    } else {
        /* centres in (pb, pa] */
        e->kf = (int32_t)floor_div64((int64_t)e->pa - 8, 16);
        int32_t kl = (int32_t)floor_div64((int64_t)pb - 8, 16) + 1;
        e->count = e->kf - kl + 1;
        e->uf = e->pa - (16 * e->kf + 8);
    }
    if (e->count < 0)
        e->count = 0;
    return e->count;
}

/* Minor pixel index of step t (t-th pixel from the line's first). */
static int32_t leq_minor(const leq *e, int32_t t)
{
    int64_t u = (int64_t)e->uf + 16 * (int64_t)t;
    int64_t num = (int64_t)e->qa * e->D + u * e->dm;
    return (int32_t)floor_div64(num, 16 * (int64_t)e->D);
}

/* ------------------------------------------------------------------ */
/* Binning                                                              */
/* ------------------------------------------------------------------ */
/* Stores the pixels t in [t0, t1] of line e. */
static int store_line(mr_ctx *ctx, const leq *e, int32_t t0, int32_t t1,
                      uint16_t za, uint16_t zb, const uint8_t ca[3],
                      const uint8_t cb[3], const uint8_t cf[3])
{
    uint16_t k = mr_bin_alloc_verts(ctx, MR_LREC_SLOTS);
    if (k == MR_NO_VERT)
        return -1;
    uint8_t *r = (uint8_t *)mr_bin_vert(ctx, k);
    int64_t u = (int64_t)e->uf + 16 * (int64_t)t0;
    int64_t M = 16 * (int64_t)e->D;
    int64_t num = (int64_t)e->qa * e->D + u * e->dm;
    int64_t m0 = floor_div64(num, M);
    r[MR_LR_FLAGS] = (uint8_t)((e->ymajor ? MR_LR_YMAJOR : 0) | (e->s < 0 ? MR_LR_DEC : 0));
    put24(r + MR_LR_D, (uint32_t)e->D);
    put24(r + MR_LR_DM, (uint32_t)e->dm);
    put24(r + MR_LR_U0, (uint32_t)u);
    put24(r + MR_LR_R0, (uint32_t)(num - m0 * M));
    put16(r + MR_LR_K0, (uint32_t)(e->kf + e->s * t0));
    put16(r + MR_LR_N, (uint32_t)(t1 - t0 + 1));
    put16(r + MR_LR_M0, (uint32_t)m0);
    put16(r + MR_LR_M1, (uint32_t)leq_minor(e, t1));
    put16(r + MR_LR_ZA, za);
    put16(r + MR_LR_ZB, zb);
    for (int i = 0; i < 3; i++) {
        r[MR_LR_CA + i] = ca[i];
        r[MR_LR_CB + i] = cb[i];
        r[MR_LR_CF + i] = cf[i];
    }
    r[MR_LR_SPARE] = r[MR_LR_SPARE + 1] = 0;
    if (mr_bin_push(ctx, MR_BK_LINE, k, (uint16_t)(k + 1), (uint16_t)(k + 2)) != 0)
        return -1;
    return 1;
}

#if MR_CFG_AA /* the AA wrapper below is mr_line_bin_q4 */
static int line_bin_q4(mr_ctx *ctx, const int32_t a[2], const int32_t b[2],
                       uint16_t za, uint16_t zb, const uint8_t ca[3],
                       const uint8_t cb[3], const uint8_t cf[3], int clipper)
#else
int mr_line_bin_q4(mr_ctx *ctx, const int32_t a[2], const int32_t b[2],
                   uint16_t za, uint16_t zb, const uint8_t ca[3],
                   const uint8_t cb[3], const uint8_t cf[3], int clipper)
#endif
{
    leq e;
    int32_t xa = a[0], ya = a[1], xb = b[0], yb = b[1];
    if (xa < -MR_LINE_Q4_MAX || xa > MR_LINE_Q4_MAX || ya < -MR_LINE_Q4_MAX ||
        ya > MR_LINE_Q4_MAX || xb < -MR_LINE_Q4_MAX || xb > MR_LINE_Q4_MAX ||
        yb < -MR_LINE_Q4_MAX || yb > MR_LINE_Q4_MAX)
        return 0;
    if (leq_init(&e, xa, ya, xb, yb) <= 0)
        return 0;
    int y0, y1;
    pass_rows(ctx, &y0, &y1);
    int W = ctx->tgt.width_px;
    if (W <= 0 || y1 <= y0)
        return 0;
    /* 1. Clip against the window widened by one pixel: rejects lines that
     * miss it; the clipped ends bound the pixels inside it to within half
     * a Q4 unit along the major axis. */
    mr_win2d win = {-1, y0 - 1, W, y1};
    mr_seg2d sg = {xa, ya, xb, yb};
    int hit = clipper == MR_LINE_CLIP_CS ? mr_clip2d_cs(&win, 4, &sg)
                                         : mr_clip2d_lb(&win, 4, &sg);
    if (hit <= 0)
        return 0;
    int32_t p0 = e.ymajor ? sg.y0 : sg.x0, p1 = e.ymajor ? sg.y1 : sg.x1;
    int32_t plo = p0 < p1 ? p0 : p1, phi = p0 < p1 ? p1 : p0;
    /* 2. Candidate major indices: centres in [plo - 16, phi + 16], inside
     * the window's major range, as steps t of the unclipped line. */
    int32_t klo = (int32_t)ceil_div64((int64_t)plo - 16 - 8, 16);
    int32_t khi = (int32_t)floor_div64((int64_t)phi + 16 - 8, 16);
    int32_t mlo_w = e.ymajor ? y0 : 0, mhi_w = e.ymajor ? y1 : W; /* major window */
    int32_t nlo_w = e.ymajor ? 0 : y0, nhi_w = e.ymajor ? W : y1; /* minor window */
    if (klo < mlo_w)
        klo = mlo_w;
    if (khi > mhi_w - 1)
        khi = mhi_w - 1;
    if (klo > khi)
        return 0;
    int32_t ta, tb;
    if (e.s > 0) {
        ta = klo - e.kf;
        tb = khi - e.kf;
    } else {
        ta = e.kf - khi;
        tb = e.kf - klo;
    }
    if (ta < 0)
        ta = 0;
    if (tb > e.count - 1)
        tb = e.count - 1;
    /* 3. Exact trim with the unclipped line's error term (the minor index
     * is monotonic in t, so the pixels inside form one interval). */
    while (ta <= tb) {
        int32_t m = leq_minor(&e, ta);
        if (m >= nlo_w && m < nhi_w)
            break;
        ta++;
    }
    while (tb >= ta) {
        int32_t m = leq_minor(&e, tb);
        if (m >= nlo_w && m < nhi_w)
            break;
        tb--;
    }
    if (ta > tb)
        return 0;
    return store_line(ctx, &e, ta, tb, za, zb, ca, cb, cf);
}

#if MR_CFG_AA
int mr_line_bin_q4(mr_ctx *ctx, const int32_t a[2], const int32_t b[2],
                   uint16_t za, uint16_t zb, const uint8_t ca[3],
                   const uint8_t cb[3], const uint8_t cf[3], int clipper)
{
    if (MR_AA_ACTIVE(ctx)) {
        /* mr_aa.c: sample coordinates; two lines -1/2 and +1/2 sample off
         * along the minor axis cover floor(m - 1/2) and floor(m + 1/2),
         * two adjacent samples (1 px) around the exact minor coordinate m */
        int32_t dx = b[0] - a[0], dy = b[1] - a[1];
        int ymaj = (dy < 0 ? -dy : dy) > (dx < 0 ? -dx : dx);
        int got = 0;
        for (int32_t off = -8; off <= 8; off += 16) {
            int32_t a2[2] = {a[0], a[1]}, b2[2] = {b[0], b[1]};
            a2[ymaj ? 0 : 1] += off;
            b2[ymaj ? 0 : 1] += off;
            int v = line_bin_q4(ctx, a2, b2, za, zb, ca, cb, cf, clipper);
            if (v < 0)
                return -1;
            got |= v;
        }
        return got;
    }
    return line_bin_q4(ctx, a, b, za, zb, ca, cb, cf, clipper);
}
#endif

int mr_line_bin(mr_ctx *ctx, const mr_q16_t a_win[3], const mr_q16_t b_win[3],
                const uint8_t rgb_a[3], const uint8_t rgb_b[3], int flat_second)
{
    int32_t a[2] = {q16_to_q4(a_win[0]), q16_to_q4(a_win[1])};
    int32_t b[2] = {q16_to_q4(b_win[0]), q16_to_q4(b_win[1])};
    return mr_line_bin_q4(ctx, a, b, q16_to_z16(a_win[2]), q16_to_z16(b_win[2]),
                          rgb_a, rgb_b, flat_second ? rgb_b : rgb_a,
                          MR_LINE_CLIP_LB);
}

#if MR_CFG_AA /* the AA wrapper below is mr_line_bin_point_q4 */
static int point_bin_q4(mr_ctx *ctx, int32_t x, int32_t y, uint16_t z,
                        const uint8_t rgb[3])
#else
int mr_line_bin_point_q4(mr_ctx *ctx, int32_t x, int32_t y, uint16_t z,
                         const uint8_t rgb[3])
#endif
{
    int y0, y1;
    pass_rows(ctx, &y0, &y1);
    if (x < 0 || y < 0 || x >= 16 * (int32_t)ctx->tgt.width_px)
        return 0;
    if ((y >> 4) < y0 || (y >> 4) >= y1)
        return 0;
    uint16_t k = mr_bin_alloc_verts(ctx, 1);
    if (k == MR_NO_VERT)
        return -1;
    mr_bvert *v = mr_bin_vert(ctx, k);
    v->x_q4 = (uint16_t)x;
    v->y_q4 = (uint16_t)y;
    v->z16 = z;
    v->invw_m = 0x8000u; /* 1/w = 1 */
    v->invw_e = 31;
    v->r = rgb[0];
    v->g = rgb[1];
    v->b = rgb[2];
    if (mr_bin_push(ctx, MR_BK_POINT, k, k, k) != 0)
        return -1;
    return 1;
}

#if MR_CFG_AA
int mr_line_bin_point_q4(mr_ctx *ctx, int32_t x, int32_t y, uint16_t z,
                         const uint8_t rgb[3])
{
    if (MR_AA_ACTIVE(ctx)) {
        /* mr_aa.c: the 2 x 2 samples nearest the point (1 px square) */
        int got = 0;
        for (int k = 0; k < 4; k++) {
            int v = point_bin_q4(ctx, x + ((k & 1) ? 8 : -8), y + ((k & 2) ? 8 : -8), z, rgb);
            if (v < 0)
                return -1;
            got |= v;
        }
        return got;
    }
    return point_bin_q4(ctx, x, y, z, rgb);
}
#endif

int mr_line_bin_point(mr_ctx *ctx, const mr_q16_t win[3], const uint8_t rgb[3])
{
    int32_t x = (int32_t)(((int64_t)win[0] + 2048) >> 12);
    int32_t y = (int32_t)(((int64_t)win[1] + 2048) >> 12);
    return mr_line_bin_point_q4(ctx, x, y, q16_to_z16(win[2]), rgb);
}

int mr_line_bin_box(mr_ctx *ctx, int32_t x0, int32_t y0, int32_t x1,
                    int32_t y1, const uint8_t rgb[3])
{
    int r0, r1;
    pass_rows(ctx, &r0, &r1);
    if (x0 < 0)
        x0 = 0;
    if (x1 > ctx->tgt.width_px)
        x1 = ctx->tgt.width_px;
    if (y0 < r0)
        y0 = r0;
    if (y1 > r1)
        y1 = r1;
    if (x0 >= x1 || y0 >= y1)
        return 0;
    uint16_t k = mr_bin_alloc_verts(ctx, 1);
    if (k == MR_NO_VERT)
        return -1;
    uint8_t *r = (uint8_t *)mr_bin_vert(ctx, k);
    r[MR_LR_FLAGS] = MR_LR_BOX;
    r[1] = rgb[0];
    r[2] = rgb[1];
    r[3] = rgb[2];
    put16(r + 4, (uint32_t)x0);
    put16(r + 6, (uint32_t)x1);
    put16(r + 8, (uint32_t)y0);
    put16(r + 10, (uint32_t)y1);
    if (mr_bin_push(ctx, MR_BK_LINE, k, k, k) != 0)
        return -1;
    return 1;
}

/* ------------------------------------------------------------------ */
/* Rasterization                                                        */
/* ------------------------------------------------------------------ */
/* Exact DDA of an end-interpolated value f(u) = (fa (D-u) + fb u + D/2)
 * div D over u = u0, u0 + 16, ... */
typedef struct {
    int32_t v, r;   /* value, remainder in [0, D) */
    int32_t qs, rs; /* step: 16 (fb - fa) = qs D + rs, 0 <= rs < D */
} ldda;

static void ldda_init(ldda *d, int32_t fa, int32_t fb, int64_t u, int32_t D)
{
    int64_t num = (int64_t)fa * (D - u) + (int64_t)fb * u + (D >> 1);
    int64_t v = floor_div64(num, D);
    d->v = (int32_t)v;
    d->r = (int32_t)(num - v * D);
    int64_t st = 16 * ((int64_t)fb - fa);
    int64_t q = floor_div64(st, D);
    d->qs = (int32_t)q;
    d->rs = (int32_t)(st - q * D);
}

static inline void ldda_step(ldda *d, int32_t D)
{
    d->v += d->qs;
    d->r += d->rs;
    if (d->r >= D) {
        d->r -= D;
        d->v++;
    }
}

static inline int depth_pass(const mr_rband *rb, int x, int y, uint32_t z)
{
    if (!(rb->flags & MR_RF_DEPTH_TEST) || (rb->flags & MR_RF_2D) || rb->depth == NULL)
        return 1;
    mr_z16_t *d = rb->depth + (uint32_t)(y - rb->y0) * rb->width + (uint32_t)x;
    if (z >= *d)
        return 0;
    if (rb->flags & MR_RF_DEPTH_WRITE)
        *d = (mr_z16_t)z;
    return 1;
}

static void draw_box(const mr_rband *rb, const uint8_t *r)
{
    int x0 = (int)get16(r + 4), x1 = (int)get16(r + 6);
    int y0 = (int)get16(r + 8), y1 = (int)get16(r + 10);
    if (y0 < rb->row_lo)
        y0 = rb->row_lo;
    if (y1 > rb->row_hi)
        y1 = rb->row_hi;
    if (x1 > rb->width)
        x1 = rb->width;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            mr_raster_put(rb, x, y, r[1], r[2], r[3]);
}

/* First step t >= 0 at which m0 + floor((r0 + t S) / M) >= R (S > 0). */
static int64_t first_geq(int64_t m0, int64_t r0, int64_t S, int64_t M, int64_t R)
{
    int64_t g = (R - m0) * M - r0;
    return g <= 0 ? 0 : ceil_div64(g, S);
}
/* First step t >= 0 at which m0 + floor((r0 + t S) / M) <= R (S < 0). */
static int64_t first_leq(int64_t m0, int64_t r0, int64_t S, int64_t M, int64_t R)
{
    int64_t g = r0 - (R - m0 + 1) * M; /* need r0 + t S < (R - m0 + 1) M */
    return g < 0 ? 0 : floor_div64(g, -S) + 1;
}

/* GCC (-O3 on Armv6-M) reports z, cr, cg and cbl below as maybe used
 * uninitialized: each is read only under the flag that made it (ztest,
 * smooth), which it cannot see. Initializing them costs (zeroed up front:
 * wire 1-row +0.6 %), so the warning is off for this function alone. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
void mr_line_draw(const mr_rband *rb, mr_ctx *ctx, const mr_bprim *p)
{
    const uint8_t *r = (const uint8_t *)mr_bin_vert(ctx, (uint16_t)(p->v[0] & MR_BV_MASK));
    unsigned fl = r[MR_LR_FLAGS];
    if (fl & MR_LR_BOX) {
        draw_box(rb, r);
        return;
    }
    int ymaj = (fl & MR_LR_YMAJOR) != 0;
    int s = (fl & MR_LR_DEC) ? -1 : 1;
    int32_t D = (int32_t)get24(r + MR_LR_D);
    int32_t dm = get24s(r + MR_LR_DM);
    int64_t u0 = get24(r + MR_LR_U0);
    int64_t r0 = get24(r + MR_LR_R0);
    int32_t k0 = get16s(r + MR_LR_K0);
    int32_t n = (int32_t)get16(r + MR_LR_N);
    int32_t m0 = get16s(r + MR_LR_M0);
    int32_t m1 = get16s(r + MR_LR_M1);
    int64_t M = 16 * (int64_t)D, S = 16 * (int64_t)dm;
    int lo = rb->row_lo, hi = rb->row_hi;
    int64_t ta = 0, tb = n - 1;
    if (D <= 0 || n <= 0 || lo >= hi)
        return;
    if (ymaj) {
        /* rows are the major index k0 + s t */
        if (s > 0) {
            ta = lo - k0;
            tb = hi - 1 - k0;
        } else {
            ta = k0 - (hi - 1);
            tb = k0 - lo;
        }
    } else {
        int32_t mmin = m0 < m1 ? m0 : m1, mmax = m0 < m1 ? m1 : m0;
        if (mmax < lo || mmin >= hi)
            return;
        if (mmin < lo || mmax >= hi) {
            if (S > 0) {
                ta = first_geq(m0, r0, S, M, lo);
                tb = first_geq(m0, r0, S, M, hi) - 1;
            } else {
                /* S < 0 (S == 0 means a constant row, inside the band) */
                ta = first_leq(m0, r0, S, M, hi - 1);
                tb = first_leq(m0, r0, S, M, lo - 1) - 1;
            }
        }
    }
    if (ta < 0)
        ta = 0;
    if (tb > n - 1)
        tb = n - 1;
    if (ta > tb)
        return;
    /* Start state at step ta: the unclipped line's error term there. */
    int64_t num = r0 + ta * S;
    int64_t q = floor_div64(num, M);
    int32_t m = (int32_t)(m0 + q);
    int32_t rem = (int32_t)(num - q * M);
    int32_t k = (int32_t)(k0 + s * ta);
    int32_t S32 = (int32_t)S, M32 = (int32_t)M;
    int64_t u = u0 + 16 * ta;
    uint32_t f = rb->flags;
    int ztest = (f & MR_RF_DEPTH_TEST) && !(f & MR_RF_2D) && rb->depth != NULL;
    int smooth = !(f & MR_RF_FLAT);
    ldda z, cr, cg, cbl;
    if (ztest)
        ldda_init(&z, (int32_t)get16(r + MR_LR_ZA), (int32_t)get16(r + MR_LR_ZB), u, D);
    if (smooth) {
        ldda_init(&cr, r[MR_LR_CA], r[MR_LR_CB], u, D);
        ldda_init(&cg, r[MR_LR_CA + 1], r[MR_LR_CB + 1], u, D);
        ldda_init(&cbl, r[MR_LR_CA + 2], r[MR_LR_CB + 2], u, D);
    }
    const uint8_t *cf = r + MR_LR_CF;
    int W = rb->width;
    for (int64_t t = ta; t <= tb; t++) {
        int x = ymaj ? m : k, y = ymaj ? k : m;
        if (x >= 0 && x < W && y >= lo && y < hi && (!ztest || depth_pass(rb, x, y, (uint32_t)z.v))) {
            if (smooth)
                mr_raster_put(rb, x, y, (uint8_t)cr.v, (uint8_t)cg.v, (uint8_t)cbl.v);
            else
                mr_raster_put(rb, x, y, cf[0], cf[1], cf[2]);
        }
        k += s;
        rem += S32;
        if (rem >= M32) {
            rem -= M32;
            m++;
        } else if (rem < 0) {
            rem += M32;
            m--;
        }
        if (ztest)
            ldda_step(&z, D);
        if (smooth) {
            ldda_step(&cr, D);
            ldda_step(&cg, D);
            ldda_step(&cbl, D);
        }
    }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

void mr_line_point(const mr_rband *rb, const mr_bvert *v)
{
    int x = v->x_q4 >> 4, y = v->y_q4 >> 4;
    if (y < rb->row_lo || y >= rb->row_hi || x >= rb->width)
        return;
    if (!depth_pass(rb, x, y, v->z16))
        return;
    mr_raster_put(rb, x, y, v->r, v->g, v->b);
}

void mr_line_rows(mr_ctx *ctx, const mr_bprim *p, int *r0, int *r1)
{
    unsigned kind = (unsigned)(p->v[0] >> MR_BK_SHIFT);
    const mr_bvert *v = mr_bin_vert(ctx, (uint16_t)(p->v[0] & MR_BV_MASK));
    if (kind == MR_BK_POINT) {
        *r0 = *r1 = v->y_q4 >> 4;
        return;
    }
    const uint8_t *r = (const uint8_t *)v;
    unsigned fl = r[MR_LR_FLAGS];
    int32_t a, b;
    if (fl & MR_LR_BOX) {
        a = (int32_t)get16(r + 8);
        b = (int32_t)get16(r + 10) - 1;
    } else if (fl & MR_LR_YMAJOR) {
        int32_t k0 = get16s(r + MR_LR_K0), n = (int32_t)get16(r + MR_LR_N);
        a = k0;
        b = (fl & MR_LR_DEC) ? k0 - (n - 1) : k0 + (n - 1);
    } else {
        a = get16s(r + MR_LR_M0);
        b = get16s(r + MR_LR_M1);
    }
    *r0 = a < b ? a : b;
    *r1 = a < b ? b : a;
}
