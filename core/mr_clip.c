/*
 * mr_clip.c - clip-space outcodes, polygon clipping (Sutherland-Hodgman),
 * homogeneous line clipping (Liang-Barsky) and the public 2D clippers
 * (Cohen-Sutherland, Liang-Barsky) of the 2D overlay layer.
 *
 * Everything is integer: plane distances of Q16 clip coordinates are formed
 * in 64 bits (|x| + |w| < 2^32, differences < 2^33), intersection
 * parameters are Q30 fractions computed by one unsigned 64-bit division
 * (num < 2^34, so num << 30 < 2^64), interpolation products stay below
 * 2^63.
 */
#include "mr_internal.h"

/* ------------------------------------------------------------------ */
/* Outcodes and plane distances                                         */
/* ------------------------------------------------------------------ */
uint8_t mr_clip_outcode(const mr_q16_t c[4])
{
    int64_t x = c[0], y = c[1], z = c[2], w = c[3];
    uint8_t o = 0;
    if (x < -w)
        o |= MR_CLIP_XMIN;
    if (x > w)
        o |= MR_CLIP_XMAX;
    if (y < -w)
        o |= MR_CLIP_YMIN;
    if (y > w)
        o |= MR_CLIP_YMAX;
    if (z < -w)
        o |= MR_CLIP_ZMIN;
    if (z > w)
        o |= MR_CLIP_ZMAX;
    return o;
}

/* Signed distance (unnormalized) of c to plane `bit`: >= 0 inside. */
static int64_t plane_dist(const mr_q16_t c[4], unsigned bit)
{
    int64_t w = c[3];
    switch (bit) {
    case MR_CLIP_XMIN: return (int64_t)c[0] + w;
    case MR_CLIP_XMAX: return w - (int64_t)c[0];
    case MR_CLIP_YMIN: return (int64_t)c[1] + w;
    case MR_CLIP_YMAX: return w - (int64_t)c[1];
    case MR_CLIP_ZMIN: return (int64_t)c[2] + w;
    default:           return w - (int64_t)c[2]; /* MR_CLIP_ZMAX */
    }
}

/* Moves c onto plane `bit` (distance 0) by changing the plane's axis
 * coordinate: x = -w for XMIN, x = w for XMAX, ... */
static void plane_snap(mr_q16_t c[4], unsigned bit)
{
    mr_q16_t w = c[3];
    mr_q16_t nw = w == MR_Q16_MIN ? MR_Q16_MAX : -w;
    switch (bit) {
    case MR_CLIP_XMIN: c[0] = nw; break;
    case MR_CLIP_XMAX: c[0] = w; break;
    case MR_CLIP_YMIN: c[1] = nw; break;
    case MR_CLIP_YMAX: c[1] = w; break;
    case MR_CLIP_ZMIN: c[2] = nw; break;
    default:           c[2] = w; break;
    }
}

/* num / den in Q30 for 0 <= num <= den, den > 0, den < 2^34.
 * up = 0: floor, 1: round to nearest (half up), 2: ceil. */
static mr_q30_t frac_q30(int64_t num, int64_t den, int up)
{
    uint64_t n = (uint64_t)num << 30, d = (uint64_t)den;
    if (up == 1)
        n += d >> 1;
    else if (up == 2)
        n += d - 1u;
#if MR_HW_DIV32
    uint64_t r, q = mr_udiv64(n, d, &r); /* no libgcc division */
#else
    uint64_t q = n / d;
#endif
    return (mr_q30_t)(q > (uint64_t)MR_Q30_ONE ? (uint64_t)MR_Q30_ONE : q);
}

/* a + (b - a) * t, t in Q30 [0, 1], rounded half up, saturated. */
static int32_t lerp_q30(int32_t a, int32_t b, mr_q30_t t)
{
    int64_t d = (int64_t)b - a;
    return mr_sat32((int64_t)a + ((d * t + (1 << 29)) >> 30));
}

/* ------------------------------------------------------------------ */
/* Polygon clipping                                                     */
/* ------------------------------------------------------------------ */
/* Plane order of the passes (fixed: part of the shared-edge guarantee). */
static const uint8_t plane_order[6] = {
    MR_CLIP_ZMIN, MR_CLIP_ZMAX, MR_CLIP_XMIN, MR_CLIP_XMAX,
    MR_CLIP_YMIN, MR_CLIP_YMAX
};

/* The intersection of edge in..out with plane `bit`, from the inside end
 * `in` (distance din > 0) toward the outside end `out` (dout < 0). The new
 * vertex is snapped onto the plane, and for every other plane on whose
 * inner side both ends lie it is clamped inside, so rounding never puts it
 * outside a plane its edge does not cross. Depends only on the two ends
 * (not on the edge direction), hence shared edges agree bit for bit. */
static void intersect(const mr_clipv *in, const mr_clipv *out, unsigned bit,
                      int64_t din, int64_t dout, mr_clipv *nv)
{
    mr_q30_t t = frac_q30(din, din - dout, 1);
    for (int k = 0; k < 4; k++)
        nv->c[k] = lerp_q30(in->c[k], out->c[k], t);
    /* Weights: interpolated each (a weight 0 at both ends stays 0), then
     * the rounding error of the sum goes to the largest one, so the sum
     * stays exactly that of the inside end. */
    {
        int64_t s = 0, e;
        int big = 0;
        for (int k = 0; k < 3; k++) {
            nv->wt[k] = lerp_q30(in->wt[k], out->wt[k], t);
            s += (int64_t)in->wt[k] - nv->wt[k];
            if ((nv->wt[k] < 0 ? -(int64_t)nv->wt[k] : nv->wt[k]) >
                (nv->wt[big] < 0 ? -(int64_t)nv->wt[big] : nv->wt[big]))
                big = k;
        }
        e = s;
        nv->wt[big] = mr_sat32((int64_t)nv->wt[big] + e);
    }
    plane_snap(nv->c, bit);
    for (int i = 0; i < 6; i++) {
        unsigned b = plane_order[i];
        if (b == bit)
            continue;
        if (plane_dist(in->c, b) >= 0 && plane_dist(out->c, b) >= 0 &&
            plane_dist(nv->c, b) < 0)
            plane_snap(nv->c, b);
    }
}

int mr_clip_polygon(mr_clipv *v, int n, uint8_t planes)
{
    mr_clipv src[MR_CLIP_MAX_VERTS];
    int64_t d[MR_CLIP_MAX_VERTS];
    if (n <= 0)
        return 0;
    if (n > MR_CLIP_MAX_VERTS)
        n = MR_CLIP_MAX_VERTS;
    for (int p = 0; p < 6 && n > 0; p++) {
        unsigned bit = plane_order[p];
        if (!(planes & bit))
            continue;
        int inside = 0;
        for (int i = 0; i < n; i++) {
            src[i] = v[i];
            d[i] = plane_dist(v[i].c, bit);
            inside += d[i] >= 0;
        }
        if (inside == n)
            continue;
        if (inside == 0)
            return 0;
        int m = 0;
        for (int i = 0; i < n; i++) {
            int j = i + 1 == n ? 0 : i + 1;
            /* edge src[i] -> src[j] */
            if (d[i] >= 0) {
                if (m < MR_CLIP_MAX_VERTS)
                    v[m++] = src[i];
                if (d[j] < 0 && d[i] > 0 && m < MR_CLIP_MAX_VERTS)
                    intersect(&src[i], &src[j], bit, d[i], d[j], &v[m++]);
            } else if (d[j] > 0 && m < MR_CLIP_MAX_VERTS) {
                intersect(&src[j], &src[i], bit, d[j], d[i], &v[m++]);
            }
        }
        n = m;
    }
    return n;
}

/* ------------------------------------------------------------------ */
/* Homogeneous line clipping                                            */
/* ------------------------------------------------------------------ */
int mr_clip_line(const mr_q16_t a[4], const mr_q16_t b[4], uint8_t planes,
                 mr_q30_t *t0, mr_q30_t *t1)
{
    mr_q30_t lo = 0, hi = MR_Q30_ONE;
    for (int p = 0; p < 6; p++) {
        unsigned bit = plane_order[p];
        if (!(planes & bit))
            continue;
        int64_t da = plane_dist(a, bit), db = plane_dist(b, bit);
        if (da < 0 && db < 0)
            return 0;
        if (da < 0) {
            /* entering at t = -da / (db - da), rounded toward the inside */
            mr_q30_t t = frac_q30(-da, db - da, 2);
            if (t > lo)
                lo = t;
        } else if (db < 0) {
            /* leaving at t = da / (da - db), rounded toward the inside */
            mr_q30_t t = frac_q30(da, da - db, 0);
            if (t < hi)
                hi = t;
        }
        if (lo > hi)
            return 0;
    }
    *t0 = lo;
    *t1 = hi;
    return 1;
}

/* ------------------------------------------------------------------ */
/* 2D clippers (public, microraster.h "2D overlay layer")               */
/* ------------------------------------------------------------------ */
#define CS_LEFT 1u
#define CS_RIGHT 2u
#define CS_TOP 4u    /* y < ymin (Y down: the top edge) */
#define CS_BOTTOM 8u /* y > ymax */

/* floor(n / d) and ceil(n / d), d > 0 */
static int64_t fdiv(int64_t n, int64_t d)
{
#if MR_HW_DIV32
    int64_t r, q = mr_sdiv64(n, d, &r); /* no libgcc division */
    return r < 0 ? q - 1 : q;
#else
    int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
#endif
}

/* round(n / d), half up, d > 0 */
static int64_t rdiv(int64_t n, int64_t d)
{
    return fdiv(2 * n + d, 2 * d);
}

/* The closed window in the units of the endpoints. Returns 0 if invalid. */
static int win_units(const mr_win2d *win, int frac_bits, int64_t lo[2],
                     int64_t hi[2])
{
    if (win == NULL || frac_bits < 0 || frac_bits > MR_CLIP2D_MAX_FRAC)
        return 0;
    if (win->xmin > win->xmax || win->ymin > win->ymax)
        return 0;
    int64_t one = (int64_t)1 << frac_bits;
    lo[0] = (int64_t)win->xmin * one;
    lo[1] = (int64_t)win->ymin * one;
    hi[0] = (int64_t)win->xmax * one + one - 1;
    hi[1] = (int64_t)win->ymax * one + one - 1;
    for (int k = 0; k < 2; k++)
        if (lo[k] < -MR_CLIP2D_LIMIT || hi[k] > MR_CLIP2D_LIMIT)
            return 0;
    return 1;
}

static int seg_ok(const mr_seg2d *s)
{
    const int32_t c[4] = {s->x0, s->y0, s->x1, s->y1};
    for (int k = 0; k < 4; k++)
        if (c[k] < -MR_CLIP2D_LIMIT || c[k] > MR_CLIP2D_LIMIT)
            return 0;
    return 1;
}

static unsigned cs_code(int64_t x, int64_t y, const int64_t lo[2],
                        const int64_t hi[2])
{
    unsigned c = 0;
    if (x < lo[0])
        c |= CS_LEFT;
    else if (x > hi[0])
        c |= CS_RIGHT;
    if (y < lo[1])
        c |= CS_TOP;
    else if (y > hi[1])
        c |= CS_BOTTOM;
    return c;
}

/* Outcode bits of the exact rational n / d (d > 0) against [lo, hi]. */
static unsigned cs_code_frac(int64_t n, int64_t d, int64_t lo, int64_t hi,
                             unsigned below, unsigned above)
{
    /* n / d < lo  <=>  n < lo * d ; n / d > hi  <=>  n > hi * d */
    if (n < lo * d)
        return below;
    if (n > hi * d)
        return above;
    return 0;
}

int mr_clip2d_cs(const mr_win2d *win, int frac_bits, mr_seg2d *s)
{
    int64_t lo[2], hi[2];
    if (!win_units(win, frac_bits, lo, hi) || s == NULL || !seg_ok(s))
        return MR_E_INVALID_VALUE;
    /* The original line, from which every intersection is computed (so
     * shortening edge by edge accumulates no error). */
    const int64_t x0 = s->x0, y0 = s->y0, dx = (int64_t)s->x1 - s->x0,
                  dy = (int64_t)s->y1 - s->y0;
    int64_t p[2][2] = {{s->x0, s->y0}, {s->x1, s->y1}};
    unsigned code[2] = {cs_code(p[0][0], p[0][1], lo, hi),
                        cs_code(p[1][0], p[1][1], lo, hi)};
    for (;;) {
        if ((code[0] | code[1]) == 0)
            break; /* trivial accept */
        if (code[0] & code[1])
            return 0; /* trivial reject */
        int e = code[0] ? 0 : 1;
        unsigned c = code[e];
        int64_t nx, ny;
        unsigned ncode;
        if (c & (CS_LEFT | CS_RIGHT)) {
            /* x = edge; y = y0 + dy (edge - x0) / dx (dx != 0 here, since
             * the ends lie on different sides of the edge) */
            int64_t ex = (c & CS_LEFT) ? lo[0] : hi[0];
            int64_t dd = dx < 0 ? -dx : dx;
            int64_t num = (dy * (ex - x0)) * (dx < 0 ? -1 : 1) + y0 * dd;
            nx = ex;
            ny = rdiv(num, dd);
            ncode = cs_code_frac(num, dd, lo[1], hi[1], CS_TOP, CS_BOTTOM);
        } else {
            int64_t ey = (c & CS_TOP) ? lo[1] : hi[1];
            int64_t dd = dy < 0 ? -dy : dy;
            int64_t num = (dx * (ey - y0)) * (dy < 0 ? -1 : 1) + x0 * dd;
            ny = ey;
            nx = rdiv(num, dd);
            ncode = cs_code_frac(num, dd, lo[0], hi[0], CS_LEFT, CS_RIGHT);
        }
        /* The rounded point keeps the exact point's side of every edge:
         * the window edges are integers, so rounding never crosses one
         * inward; an exact point outside by less than half a unit is
         * pushed out by one. */
        if (ncode & CS_LEFT)
            nx = nx < lo[0] ? nx : lo[0] - 1;
        if (ncode & CS_RIGHT)
            nx = nx > hi[0] ? nx : hi[0] + 1;
        if (ncode & CS_TOP)
            ny = ny < lo[1] ? ny : lo[1] - 1;
        if (ncode & CS_BOTTOM)
            ny = ny > hi[1] ? ny : hi[1] + 1;
        p[e][0] = nx;
        p[e][1] = ny;
        code[e] = ncode;
    }
    s->x0 = (int32_t)p[0][0];
    s->y0 = (int32_t)p[0][1];
    s->x1 = (int32_t)p[1][0];
    s->y1 = (int32_t)p[1][1];
    return 1;
}

/* Exact fractions t = n / d with d > 0. */
typedef struct {
    int64_t n, d;
} frac64;

static int frac_lt(frac64 a, frac64 b)
{
    return a.n * b.d < b.n * a.d;
}

static int lb_params(const mr_win2d *win, int frac_bits, const mr_seg2d *s,
                     int64_t t[4])
{
    int64_t lo[2], hi[2];
    if (!win_units(win, frac_bits, lo, hi) || s == NULL || !seg_ok(s))
        return MR_E_INVALID_VALUE;
    const int64_t dx = (int64_t)s->x1 - s->x0, dy = (int64_t)s->y1 - s->y0;
    /* p_k t <= q_k for the four edges */
    const int64_t pk[4] = {-dx, dx, -dy, dy};
    const int64_t qk[4] = {s->x0 - lo[0], hi[0] - s->x0, s->y0 - lo[1],
                           hi[1] - s->y0};
    frac64 t0 = {0, 1}, t1 = {1, 1};
    for (int k = 0; k < 4; k++) {
        if (pk[k] == 0) {
            if (qk[k] < 0)
                return 0; /* parallel to the edge and outside it */
            continue;
        }
        frac64 r;
        if (pk[k] < 0) { /* entering: t >= q / p */
            r.n = -qk[k];
            r.d = -pk[k];
            if (frac_lt(t0, r))
                t0 = r;
        } else {         /* leaving: t <= q / p */
            r.n = qk[k];
            r.d = pk[k];
            if (frac_lt(r, t1))
                t1 = r;
        }
    }
    if (frac_lt(t1, t0))
        return 0;
    t[0] = t0.n;
    t[1] = t0.d;
    t[2] = t1.n;
    t[3] = t1.d;
    return 1;
}

int mr_clip2d_lb(const mr_win2d *win, int frac_bits, mr_seg2d *s)
{
    int64_t t[4];
    int r = lb_params(win, frac_bits, s, t);
    if (r <= 0)
        return r;
    /* No re-execution: both ends from the original segment and the two
     * parameters. The exact points lie in the closed window, whose edges are
     * integers, so rounding to the nearest unit keeps them inside. */
    const int64_t x0 = s->x0, y0 = s->y0, dx = (int64_t)s->x1 - s->x0,
                  dy = (int64_t)s->y1 - s->y0;
    if (t[0] != 0) {
        s->x0 = (int32_t)(x0 + rdiv(dx * t[0], t[1]));
        s->y0 = (int32_t)(y0 + rdiv(dy * t[0], t[1]));
    }
    if (t[2] != t[3]) {
        s->x1 = (int32_t)(x0 + rdiv(dx * t[2], t[3]));
        s->y1 = (int32_t)(y0 + rdiv(dy * t[2], t[3]));
    }
    return 1;
}
