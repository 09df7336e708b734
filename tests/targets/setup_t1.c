/*
 * setup_t1.c - checks the Thumb-1 triangle setup helpers of
 * core/mr_raster.c (MR_ASM_T1 on Armv6-M) against 64-bit C references
 * of what they compute, on the target:
 *   mr_edda_lo_t1 / mr_edda_hi_t1: an edge walk's bound and step (q, r,
 *   sq, sr, D of edda_init: N = -e0 or e0 - 1, S = -+16 dx, D = -+16 dy,
 *   sq = floor(S / D), a lower bound's q = ceil(N / D) with N = q D - r,
 *   an upper one's q = floor(N / D) with N = q D + r);
 *   mr_plane18_t1 / mr_plane20_t1 / mr_plane10_t1: a plane's x gradient,
 *   step and first value (plane_init: gx, gy = div_pos(n 2^k +- half,
 *   area) of n = db acy - dc aby, dc abx - db acx, the value v + ((gx ox
 *   + gy oy) mod 2^64 >> 4), the step gy + gx sq, all mod 2^32);
 *   mr_pflat_t1: persp_flat_enough_t's test.
 * Where a helper returns 0 (the C code then does the work) nothing is
 * compared, but it must return 1 wherever the C code's own 32-bit path
 * applies (the quotient below 2^32 with area < 2^31; the edge's factors
 * below 2^15 with |x| < 2^20 D). Random inputs over the ranges of the
 * callers (coordinates below 2^16, values below 2^vbits, edge vectors
 * below the 32-bit path's bound, areas up to 2^32, the boundaries).
 * Run by make t1-setup-check (prints the counts; exit status 0 = no
 * difference).
 */
#include "mr_internal.h"

void sh_puts(const char *s);

/* mr_raster.c's layouts (checked there by mr_edda_t1_layout and
 * mr_pgeo_t1_layout) */
typedef struct {
    int32_t q, r, sq, sr, D;
} edda;
typedef struct {
    int32_t abx, aby, acx, acy;
    int64_t area, half;
    uint32_t sq;
    mr_divisor av;
    uint32_t emax, ou, ov, ow, owy;
    uint32_t alim;
} pgeo;

int mr_edda_lo_t1(edda *e, const mr_bvert *p, const mr_bvert *q, int y);
int mr_edda_hi_t1(edda *e, const mr_bvert *p, const mr_bvert *q, int y);
int mr_plane18_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
int mr_plane20_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
int mr_plane10_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
int mr_pflat_t1(const mr_bvert *a, const mr_bvert *b, const mr_bvert *c);

#include "tt_check.h"

/* a value below 2^bits, often a small or an edge one */
static uint32_t rbits(unsigned bits)
{
    uint32_t m = bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u;
    switch (rnd() % 4u) {
    case 0: return rnd() & m;
    case 1: return (rnd() >> (rnd() % 32u)) & m;
    case 2: return m - (rnd() % 4u & m);
    default: return rnd() % 64u & m;
    }
}

static int32_t rsigned(unsigned bits) /* |v| < 2^bits */
{
    int32_t v = (int32_t)rbits(bits);
    return (rnd() & 1u) ? -v : v;
}

/* floor(a / b), b > 0, and the remainder in [0, b) */
static int64_t fdiv(int64_t a, int64_t b, int64_t *r)
{
    int64_t q = a / b, m = a % b;
    if (m < 0) {
        q--;
        m += b;
    }
    *r = m;
    return q;
}

static uint32_t n_edge, f_edge, n_plane, f_plane, n_flat, fails;

static void edge(uint32_t px, uint32_t py, uint32_t qx, uint32_t qy, int y)
{
    int64_t dx = (int64_t)qx - px, dy = (int64_t)qy - py;
    if (dy == 0)
        return;
    const int lower = dy < 0;
    mr_bvert p = {0}, q = {0};
    p.x_q4 = (uint16_t)px;
    p.y_q4 = (uint16_t)py;
    q.x_q4 = (uint16_t)qx;
    q.y_q4 = (uint16_t)qy;
    int64_t fy = 16 * (int64_t)y + 8 - py, fx = 8 - (int64_t)px;
    int64_t e0 = dx * fy - dy * fx;
    int64_t N = lower ? -e0 : e0 - 1, S = lower ? -16 * dx : 16 * dx, D = lower ? -16 * dy : 16 * dy;
    int64_t sr, r, sq = fdiv(S, D, &sr), qq;
    if (lower) {
        qq = -fdiv(-N, D, &r);
    } else {
        qq = fdiv(N, D, &r);
    }
    edda e = {0x5A5A5A5A, 0x5A5A5A5A, 0x5A5A5A5A, 0x5A5A5A5A, 0x5A5A5A5A};
    int ok = lower ? mr_edda_lo_t1(&e, &p, &q, y) : mr_edda_hi_t1(&e, &p, &q, y);
    n_edge++;
    /* the C code's 32-bit path: the four factors below 2^15, |x| < 2^20 D */
    int64_t x = lower ? e0 : e0 - 1;
    int c32 = (dx < 0 ? -dx : dx) < 0x8000 && (dy < 0 ? -dy : dy) < 0x8000 &&
              (fy < 0 ? -fy : fy) < 0x8000 && (fx < 0 ? -fx : fx) < 0x8000 &&
              ((x < 0 ? -x : x) >> 20) < D;
    if (!ok) {
        f_edge++;
        if (c32)
            fails++;
        return;
    }
    if (e.q != (int32_t)qq || e.r != (int32_t)r || e.sq != (int32_t)sq || e.sr != (int32_t)sr ||
        e.D != (int32_t)D)
        fails++;
}

/* div_pos: n +- half (+ for n >= 0) by area, C truncation */
static int64_t grad(int64_t n, int64_t half, int64_t area)
{
    return (n >= 0 ? n + half : n - half) / area;
}

static void plane(int which)
{
    /* which: 0 = k 18 (|db|, |dc| < 2^16, edge components < 2^14), 1 = k
     * 20 (values < 2^8, edges < 2^16), 2 = k 10 (values < 2^24, edges <
     * 2^16) */
    const unsigned vb = which == 0 ? 16 : which == 1 ? 8 : 24, eb = which == 0 ? 14 : 16;
    const int k = which == 0 ? 18 : which == 1 ? 20 : 10;
    pgeo g;
    g.abx = rsigned(eb);
    g.aby = rsigned(eb);
    g.acx = rsigned(eb);
    g.acy = rsigned(eb);
    uint32_t ua;
    switch (rnd() % 8u) {
    case 0: ua = rnd(); break;                            /* up to 2^32 */
    case 1: ua = 0x80000000u - 1u - rnd() % 16u; break; /* below 2^31 */
    case 2: ua = 1u + rnd() % 64u; break;
    default: ua = (rnd() >> (rnd() % 31u)) | 1u; break;
    }
    if (ua == 0)
        ua = 1;
    g.area = ua;
    g.half = (int64_t)(ua >> 1);
    g.av = mr_divisor_prep(g.area);
    g.alim = g.av.dn != 0 ? ua : 0u;
    g.sq = rnd();
    g.emax = 0;
    int32_t ox = (int32_t)rnd() >> (rnd() % 24u), oy = (int32_t)rnd() >> (rnd() % 24u);
    g.ou = (uint32_t)(ox >> 4);
    g.ov = (uint32_t)(oy >> 4);
    g.ow = (uint32_t)ox & 15u;
    g.owy = (uint32_t)oy & 15u;
    int32_t db = rsigned(vb), dc = rsigned(vb);
    int64_t nx = ((int64_t)db * g.acy - (int64_t)dc * g.aby) * ((int64_t)1 << k);
    int64_t ny = ((int64_t)dc * g.abx - (int64_t)db * g.acx) * ((int64_t)1 << k);
    int64_t gx = grad(nx, g.half, g.area), gy = grad(ny, g.half, g.area);
    uint64_t t = (uint64_t)gx * (uint64_t)(int64_t)ox + (uint64_t)gy * (uint64_t)(int64_t)oy;
    uint32_t base = rnd();
    uint32_t v[11];
    for (int i = 0; i < 11; i++)
        v[i] = 0xA5A5A5A5u;
    v[0] = base;
    int ok = which == 0 ? mr_plane18_t1(v, &g, db, dc)
                        : which == 1 ? mr_plane20_t1(v, &g, db, dc) : mr_plane10_t1(v, &g, db, dc);
    n_plane++;
    /* the C code's fast path: area < 2^31 and both magnitudes |n| + half
     * below area 2^32 (for k 10 also its numerators' 12-bit parts in
     * [-2^18, 2^18)) */
    uint64_t ux = (uint64_t)(nx < 0 ? -nx : nx) + (uint64_t)g.half,
             uy = (uint64_t)(ny < 0 ? -ny : ny) + (uint64_t)g.half;
    int c32 = g.alim != 0 && (ux >> 32) < g.alim && (uy >> 32) < g.alim;
    if (which == 2) {
        int32_t bh = db >> 12, bl = db & 4095, ch = dc >> 12, cl = dc & 4095;
        int32_t xh = bh * g.acy - ch * g.aby, yh = ch * g.abx - bh * g.acx;
        (void)bl;
        (void)cl;
        c32 = c32 && xh >= -(1 << 18) && xh < (1 << 18) && yh >= -(1 << 18) && yh < (1 << 18);
    }
    if (!ok) {
        f_plane++;
        if (c32)
            fails++;
        return;
    }
    if (v[10] != (uint32_t)gx || v[0] != base + (uint32_t)(t >> 4) ||
        v[5] != (uint32_t)gy + (uint32_t)gx * g.sq)
        fails++;
}

static int flat_ref(const mr_bvert *a, const mr_bvert *b, const mr_bvert *c)
{
    int emax = a->invw_e;
    if (b->invw_e > emax) emax = b->invw_e;
    if (c->invw_e > emax) emax = c->invw_e;
    int sa = emax - a->invw_e, sb = emax - b->invw_e, sc = emax - c->invw_e;
    if (sa > 1 || sb > 1 || sc > 1)
        return 0;
    uint32_t qa = (uint32_t)a->invw_m >> sa, qb = (uint32_t)b->invw_m >> sb,
             qc = (uint32_t)c->invw_m >> sc;
    uint32_t qmin = qa, qmax = qa;
    if (qb < qmin) qmin = qb;
    if (qc < qmin) qmin = qc;
    if (qb > qmax) qmax = qb;
    if (qc > qmax) qmax = qc;
    uint32_t dc = 0;
    const uint8_t *ca = &a->r, *cb = &b->r, *cc = &c->r;
    for (int k = 0; k < 3; k++) {
        uint32_t lo = ca[k], hi = ca[k];
        if (cb[k] < lo) lo = cb[k];
        if (cc[k] < lo) lo = cc[k];
        if (cb[k] > hi) hi = cb[k];
        if (cc[k] > hi) hi = cc[k];
        if (hi - lo > dc) dc = hi - lo;
    }
    return dc * (qmax - qmin) < 2u * MR_PERSP_FLAT_HALF_LSB * qmin;
}

static void flat(void)
{
    mr_bvert v[3];
    uint8_t e0 = (uint8_t)(rnd() % 40u + 100u);
    uint32_t c0 = rnd();
    for (int i = 0; i < 3; i++) {
        v[i].x_q4 = v[i].y_q4 = v[i].z16 = 0;
        v[i].invw_m = (uint16_t)(0x8000u | (rnd() % 4u ? rnd() % 512u : rnd()));
        v[i].invw_e = (uint8_t)(e0 + (rnd() % 4u == 0 ? rnd() % 4u : 0u));
        uint32_t sp = rnd() % 3u == 0 ? 255u : rnd() % 8u + 1u;
        v[i].r = (uint8_t)(c0 + rnd() % sp);
        v[i].g = (uint8_t)((c0 >> 8) + rnd() % sp);
        v[i].b = (uint8_t)((c0 >> 16) + rnd() % sp);
    }
    n_flat++;
    if ((mr_pflat_t1(&v[0], &v[1], &v[2]) != 0) != (flat_ref(&v[0], &v[1], &v[2]) != 0))
        fails++;
}

int main(void)
{
    for (uint32_t i = 0; i < 300000u; i++) {
        /* coordinates: a 320 x 240 viewport's, up to 2^15 and up to 2^16 */
        unsigned cb = i % 3u == 0 ? 13 : i % 3u == 1 ? 15 : 16;
        uint32_t px = rbits(cb), py = rbits(cb), qx = rbits(cb), qy = rbits(cb);
        int y = (int)(rbits(cb) >> 4);
        edge(px, py, qx, qy, y);
    }
    for (uint32_t i = 0; i < 300000u; i++)
        plane((int)(i % 3u));
    for (uint32_t i = 0; i < 200000u; i++)
        flat();
    char buf[160], *p = buf;
    p = put_s(p, "edges ");
    p = put_u(p, n_edge);
    p = put_s(p, " (C ");
    p = put_u(p, f_edge);
    p = put_s(p, "), planes ");
    p = put_u(p, n_plane);
    p = put_s(p, " (C ");
    p = put_u(p, f_plane);
    p = put_s(p, "), flat tests ");
    p = put_u(p, n_flat);
    p = put_s(p, ": ");
    p = put_u(p, fails);
    p = put_s(p, " fail\n");
    *p = 0;
    sh_puts(buf);
    return fails != 0;
}
