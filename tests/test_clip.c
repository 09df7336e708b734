/*
 * test_clip.c - mr_clip.c: outcodes, polygon clipping against a
 * double-precision reference, shared-edge bit identity, homogeneous line
 * clipping, and the 2D Cohen-Sutherland / Liang-Barsky clippers against an
 * exact rational reference over all 81 pairs of the nine 2D regions.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mr_internal.h"
#include "mr_test.h"

/* deterministic random numbers */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint32_t rnd(void) { return mr_test_lcg31(&rng_state); }
/* uniform in [lo, hi] */
static int32_t rnd_range(int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - lo) + 1u;
    uint64_t r = ((uint64_t)rnd() << 31) ^ rnd();
    return (int32_t)(lo + (int64_t)(r % span));
}

static const char *case_name(const char *fmt, int a, int b)
{
    static char buf[96];
    snprintf(buf, sizeof buf, fmt, a, b);
    return buf;
}

/* ------------------------------------------------------------------ */
/* Outcodes                                                             */
/* ------------------------------------------------------------------ */
static void t_outcode_27(void)
{
    const mr_q16_t w = MR_Q16(1.5);
    for (int i = -1; i <= 1; i++)
        for (int j = -1; j <= 1; j++)
            for (int k = -1; k <= 1; k++) {
                mr_q16_t c[4] = {i * 2 * w, j * 2 * w, k * 2 * w, w};
                uint8_t want = 0;
                if (i < 0) want |= MR_CLIP_XMIN;
                if (i > 0) want |= MR_CLIP_XMAX;
                if (j < 0) want |= MR_CLIP_YMIN;
                if (j > 0) want |= MR_CLIP_YMAX;
                if (k < 0) want |= MR_CLIP_ZMIN;
                if (k > 0) want |= MR_CLIP_ZMAX;
                uint8_t got = mr_clip_outcode(c);
                mr_test_case(case_name("outcode region %d", (i + 1) * 9 + (j + 1) * 3 + k + 1, 0),
                             got == want);
                /* the region boundaries: exactly on a plane is inside,
                 * one LSB beyond is outside */
                mr_q16_t e[4] = {i * w, j * w, k * w, w};
                MR_CHECK(mr_clip_outcode(e) == 0);
                mr_q16_t f[4] = {i * w + i, j * w + j, k * w + k, w};
                MR_CHECK(mr_clip_outcode(f) == want);
            }
}

static void t_outcode_w_nonpositive(void)
{
    mr_q16_t a[4] = {0, 0, 0, -MR_Q16_ONE};
    MR_CHECK(mr_clip_outcode(a) == 0x3F); /* w < 0: outside every pair */
    mr_q16_t b[4] = {0, 0, 0, 0};
    MR_CHECK(mr_clip_outcode(b) == 0);     /* the eye point itself */
    mr_q16_t c[4] = {1, 0, -1, 0};
    MR_CHECK(mr_clip_outcode(c) == (MR_CLIP_XMAX | MR_CLIP_ZMIN));
    mr_q16_t d[4] = {MR_Q16_MIN, MR_Q16_MAX, MR_Q16_MIN, MR_Q16_MAX};
    MR_CHECK(mr_clip_outcode(d) == (MR_CLIP_XMIN | MR_CLIP_ZMIN));
    mr_q16_t e[4] = {MR_Q16_MIN, MR_Q16_MAX, 0, MR_Q16_MIN};
    MR_CHECK(mr_clip_outcode(e) == (MR_CLIP_XMIN | MR_CLIP_YMIN | MR_CLIP_YMAX |
                                    MR_CLIP_ZMIN | MR_CLIP_ZMAX));
}

/* ------------------------------------------------------------------ */
/* Double reference polygon clipper                                     */
/* ------------------------------------------------------------------ */
typedef struct {
    double c[4];
} dv;

static const uint8_t order[6] = {MR_CLIP_ZMIN, MR_CLIP_ZMAX, MR_CLIP_XMIN,
                                 MR_CLIP_XMAX, MR_CLIP_YMIN, MR_CLIP_YMAX};

static double ddist(const double c[4], unsigned bit)
{
    switch (bit) {
    case MR_CLIP_XMIN: return c[0] + c[3];
    case MR_CLIP_XMAX: return c[3] - c[0];
    case MR_CLIP_YMIN: return c[1] + c[3];
    case MR_CLIP_YMAX: return c[3] - c[1];
    case MR_CLIP_ZMIN: return c[2] + c[3];
    default: return c[3] - c[2];
    }
}

static int ref_clip(dv *v, int n, uint8_t planes)
{
    dv src[32];
    for (int p = 0; p < 6; p++) {
        unsigned bit = order[p];
        if (!(planes & bit))
            continue;
        memcpy(src, v, sizeof(dv) * (size_t)n);
        int m = 0;
        for (int i = 0; i < n; i++) {
            const dv *a = &src[i], *b = &src[(i + 1) % n];
            double da = ddist(a->c, bit), db = ddist(b->c, bit);
            if (da >= 0)
                v[m++] = *a;
            if ((da >= 0) != (db >= 0)) {
                double t = da / (da - db);
                for (int k = 0; k < 4; k++)
                    v[m].c[k] = a->c[k] + t * (b->c[k] - a->c[k]);
                m++;
            }
        }
        n = m;
        if (n == 0)
            return 0;
    }
    return n;
}

/* Area of the polygon projected to NDC x/w, y/w (all w > 0). */
static double ndc_area(const double (*c)[4], int n)
{
    double a = 0;
    for (int i = 0; i < n; i++) {
        const double *p = c[i], *q = c[(i + 1) % n];
        a += (p[0] / p[3]) * (q[1] / q[3]) - (q[0] / q[3]) * (p[1] / p[3]);
    }
    return fabs(a) * 0.5;
}

static double q16d(mr_q16_t v) { return (double)v / 65536.0; }
static double max_err_lsb;

/* Max-norm distance from p to the closed polygon outline q[0..n-1] (4D). */
static double seg_dist(const double p[4], const double a[4], const double b[4])
{
    double ab[4], ap[4], l2 = 0, t = 0;
    for (int k = 0; k < 4; k++) {
        ab[k] = b[k] - a[k];
        ap[k] = p[k] - a[k];
        l2 += ab[k] * ab[k];
        t += ab[k] * ap[k];
    }
    t = l2 > 0 ? t / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    double d = 0;
    for (int k = 0; k < 4; k++)
        d = fmax(d, fabs(ap[k] - t * ab[k]));
    return d;
}
static double poly_dist(const double p[4], const dv *q, int n)
{
    double best = 1e30;
    for (int j = 0; j < n; j++)
        best = fmin(best, seg_dist(p, q[j].c, q[(j + 1) % n].c));
    return best;
}

/* Clips tri with the fixed and the reference clipper; checks the result.
 * Returns 1 if the comparison was made. */
static int check_tri(const mr_q16_t tri[3][4], uint8_t planes, double tol_lsb)
{
    mr_clipv v[MR_CLIP_MAX_VERTS];
    dv r[32];
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 4; k++) {
            v[i].c[k] = tri[i][k];
            r[i].c[k] = q16d(tri[i][k]);
        }
        for (int k = 0; k < 3; k++)
            v[i].wt[k] = i == k ? MR_Q30_ONE : 0;
    }
    int n = mr_clip_polygon(v, 3, planes);
    int m = ref_clip(r, 3, planes);
    int ok = 1;
    double mag = 0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 4; k++)
            if (fabs(q16d(tri[i][k])) > mag)
                mag = fabs(q16d(tri[i][k]));
    double tol = (tol_lsb + mag * (1.0 / 256)) / 65536.0;
    /* Conditioning: how far the reference moves when the inputs move by
     * 1 LSB (ill-conditioned plane-edge intersections amplify the
     * unavoidable rounding of the intermediate vertices). */
    double spread = 0;
    for (int run = 0; run < 6; run++) {
        dv jr[32];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 4; k++)
                jr[i].c[k] = q16d(tri[i][k] + (int32_t)(rnd() % 3u) - 1);
        int jm = ref_clip(jr, 3, planes);
        if (jm == 0 || m == 0) {
            spread = fmax(spread, (jm || m) ? 1e30 : 0);
            continue;
        }
        for (int j = 0; j < jm; j++)
            spread = fmax(spread, poly_dist(jr[j].c, r, m));
        for (int j = 0; j < m; j++)
            spread = fmax(spread, poly_dist(r[j].c, jr, jm));
    }
    if (spread >= 1e30)
        spread = 0; /* a sliver at the edge of existence: compared below */
    tol += 3 * spread;
    /* Hausdorff: every fixed vertex is near the reference polygon (its
     * vertices and edges) and vice versa; a vertex sliding along an edge
     * (ill-conditioned plane-edge intersections) is not an error. */
    for (int i = 0; i < n; i++) {
        double pt[4];
        for (int k = 0; k < 4; k++)
            pt[k] = q16d(v[i].c[k]);
        double best = m ? poly_dist(pt, r, m) : 1e30;
        if (best * 65536.0 > max_err_lsb)
            max_err_lsb = best * 65536.0;
        if (best > tol) {
            ok = 0;
            fprintf(stderr, "  fixed vertex %d off by %g (tol %g)\n", i, best, tol);
        }
        /* inside or on every plane clipped against */
        for (int p = 0; p < 6; p++)
            if (planes & order[p]) {
                int64_t x = v[i].c[0], y = v[i].c[1], z = v[i].c[2], w = v[i].c[3];
                int64_t d = order[p] == MR_CLIP_XMIN ? x + w : order[p] == MR_CLIP_XMAX ? w - x
                          : order[p] == MR_CLIP_YMIN ? y + w : order[p] == MR_CLIP_YMAX ? w - y
                          : order[p] == MR_CLIP_ZMIN ? z + w : w - z;
                if (d < 0) {
                    ok = 0;
                    fprintf(stderr, "  vertex %d outside plane %x by %lld\n", i,
                            order[p], (long long)d);
                }
            }
        /* weights sum to one and reproduce the position */
        int64_t s = (int64_t)v[i].wt[0] + v[i].wt[1] + v[i].wt[2];
        if (s != MR_Q30_ONE) {
            ok = 0;
            fprintf(stderr, "  weights of %d sum to %lld\n", i, (long long)s);
        }
        for (int k = 0; k < 4; k++) {
            double p = 0;
            for (int j = 0; j < 3; j++)
                p += (double)v[i].wt[j] / 1073741824.0 * q16d(tri[j][k]);
            if (fabs(p - q16d(v[i].c[k])) > tol * 2 + 1e-6) {
                ok = 0;
                fprintf(stderr, "  weights of %d give %g, vertex %g\n", i, p,
                        q16d(v[i].c[k]));
            }
        }
    }
    if (n > 0) {
        dv fv[MR_CLIP_MAX_VERTS];
        for (int i = 0; i < n; i++)
            for (int k = 0; k < 4; k++)
                fv[i].c[k] = q16d(v[i].c[k]);
        for (int j = 0; j < m; j++) {
            double best = poly_dist(r[j].c, fv, n);
            if (best > tol) {
                ok = 0;
                fprintf(stderr, "  reference vertex %d missing (%g)\n", j, best);
            }
        }
    } else if (m > 0) {
        /* the reference keeps something: only a sliver may vanish */
        double ext = 0;
        for (int j = 0; j < m; j++)
            ext = fmax(ext, poly_dist(r[j].c, r, 1));
        if (ext > tol) {
            ok = 0;
            fprintf(stderr, "  fixed clipper lost a polygon of extent %g\n", ext);
        }
    }
    /* NDC area, when the polygon is safely in front of the eye */
    int front = n >= 3 && m >= 3;
    for (int i = 0; i < n && front; i++)
        front = v[i].c[3] > MR_Q16(0.05);
    for (int j = 0; j < m && front; j++)
        front = r[j].c[3] > 0.05;
    if (front) {
        double fc[MR_CLIP_MAX_VERTS][4];
        double rc[32][4];
        for (int i = 0; i < n; i++)
            for (int k = 0; k < 4; k++)
                fc[i][k] = q16d(v[i].c[k]);
        for (int j = 0; j < m; j++)
            for (int k = 0; k < 4; k++)
                rc[j][k] = r[j].c[k];
        double af = ndc_area((const double(*)[4])fc, n), ar = ndc_area((const double(*)[4])rc, m);
        double wmin = 1e30;
        for (int i = 0; i < n; i++)
            wmin = fmin(wmin, fc[i][3]);
        /* NDC error of a vertex <= 2 tol / w; area error <= perimeter (8)
         * times that */
        if (fabs(af - ar) > 16.0 * tol / wmin + 1e-9) {
            ok = 0;
            fprintf(stderr, "  area %g, reference %g\n", af, ar);
        }
    }
    if (!ok) {
        fprintf(stderr, "  planes %02x tri", planes);
        for (int i = 0; i < 3; i++)
            fprintf(stderr, " (%d %d %d %d)", tri[i][0], tri[i][1], tri[i][2], tri[i][3]);
        fprintf(stderr, " -> %d / ref %d\n", n, m);
    }
    return ok;
}

static uint8_t tri_mask(const mr_q16_t tri[3][4])
{
    return (uint8_t)(mr_clip_outcode(tri[0]) | mr_clip_outcode(tri[1]) |
                     mr_clip_outcode(tri[2]));
}

static void t_poly_each_plane(void)
{
    /* a triangle poking through each plane */
    for (int p = 0; p < 6; p++) {
        int axis = p / 2, sign = (p & 1) ? 1 : -1;
        mr_q16_t tri[3][4] = {{0}};
        for (int i = 0; i < 3; i++)
            tri[i][3] = MR_Q16_ONE;
        tri[0][axis] = sign * MR_Q16(1.7);
        tri[1][axis] = sign * MR_Q16(-0.3);
        tri[1][(axis + 1) % 3] = MR_Q16(0.6);
        tri[2][axis] = sign * MR_Q16(0.2);
        tri[2][(axis + 2) % 3] = MR_Q16(-0.7);
        uint8_t m = tri_mask(tri);
        MR_CHECK(m == order[(axis == 2 ? 0 : axis == 0 ? 2 : 4) + (p & 1)]);
        mr_test_case(case_name("plane %d", p, 0), check_tri(tri, m, 4));
        /* the clipped triangle really was cut: 4 vertices */
        mr_clipv v[MR_CLIP_MAX_VERTS];
        for (int i = 0; i < 3; i++) {
            memcpy(v[i].c, tri[i], sizeof v[i].c);
            v[i].wt[0] = v[i].wt[1] = v[i].wt[2] = 0;
            v[i].wt[i] = MR_Q30_ONE;
        }
        MR_CHECK(mr_clip_polygon(v, 3, m) == 4);
    }
}

static void t_poly_corners(void)
{
    /* a triangle around each of the 8 corners of the view volume (three
     * planes at once), and around each of the 12 edges */
    for (int c = 0; c < 8; c++) {
        int sx = (c & 1) ? 1 : -1, sy = (c & 2) ? 1 : -1, sz = (c & 4) ? 1 : -1;
        mr_q16_t tri[3][4] = {
            {sx * MR_Q16(1.6), sy * MR_Q16(0.4), sz * MR_Q16(0.5), MR_Q16_ONE},
            {sx * MR_Q16(0.3), sy * MR_Q16(1.8), sz * MR_Q16(0.6), MR_Q16_ONE},
            {sx * MR_Q16(0.5), sy * MR_Q16(0.2), sz * MR_Q16(1.9), MR_Q16_ONE}};
        uint8_t m = tri_mask(tri);
        mr_test_case(case_name("corner %d", c, 0), check_tri(tri, m, 4));
        mr_test_case(case_name("corner %d all planes", c, 0), check_tri(tri, 0x3F, 4));
        /* large triangle containing the corner itself */
        mr_q16_t big[3][4] = {
            {sx * MR_Q16(3.0), sy * MR_Q16(0.9), sz * MR_Q16(0.8), MR_Q16_ONE},
            {sx * MR_Q16(0.7), sy * MR_Q16(3.0), sz * MR_Q16(0.9), MR_Q16_ONE},
            {sx * MR_Q16(0.9), sy * MR_Q16(0.8), sz * MR_Q16(3.0), MR_Q16_ONE}};
        mr_test_case(case_name("corner %d big", c, 0), check_tri(big, tri_mask(big), 4));
    }
    for (int e = 0; e < 12; e++) {
        int fixed = e / 4, s1 = (e & 1) ? 1 : -1, s2 = (e & 2) ? 1 : -1;
        int a1 = (fixed + 1) % 3, a2 = (fixed + 2) % 3;
        mr_q16_t tri[3][4] = {{0}};
        for (int i = 0; i < 3; i++)
            tri[i][3] = MR_Q16_ONE;
        tri[0][a1] = s1 * MR_Q16(2.0); tri[0][a2] = s2 * MR_Q16(0.5); tri[0][fixed] = MR_Q16(-0.5);
        tri[1][a1] = s1 * MR_Q16(0.5); tri[1][a2] = s2 * MR_Q16(2.0); tri[1][fixed] = MR_Q16(0.2);
        tri[2][a1] = s1 * MR_Q16(1.5); tri[2][a2] = s2 * MR_Q16(1.5); tri[2][fixed] = MR_Q16(0.6);
        mr_test_case(case_name("edge %d", e, 0), check_tri(tri, tri_mask(tri), 4));
    }
}

/* clip coordinates of an eye-space point under a GL perspective
 * (fovy 90, aspect 1, near 1, far 100), quantized to Q16 */
static void persp(double x, double y, double z, mr_q16_t out[4])
{
    double n = 1, f = 100;
    double c[4] = {x, y, (f + n) / (n - f) * z + 2 * f * n / (n - f), -z};
    for (int k = 0; k < 4; k++)
        out[k] = (mr_q16_t)llround(c[k] * 65536.0);
}

static void t_poly_near_w_nonpositive(void)
{
    /* one vertex behind the eye (w < 0), one in the eye plane (w == 0),
     * the others in front */
    static const double eye[][3][3] = {
        {{0, 0, 2}, {-1, 0.2, -5}, {1, -0.3, -4}},      /* behind */
        {{0.3, 0.1, 0}, {-1, 0.2, -5}, {1, -0.3, -4}},  /* w == 0 */
        {{0, 0, 3}, {-1, 0.2, 4}, {1, -0.3, -4}},       /* two behind */
        {{0.2, 0.2, -0.5}, {-0.1, 0.1, 5}, {3, 0, -2}}, /* between eye and near */
        {{0, 0, 0.5}, {0, 1, -50}, {1, 0, -150}},       /* near and far */
    };
    for (unsigned i = 0; i < sizeof eye / sizeof eye[0]; i++) {
        mr_q16_t tri[3][4];
        for (int j = 0; j < 3; j++)
            persp(eye[i][j][0], eye[i][j][1], eye[i][j][2], tri[j]);
        uint8_t m = tri_mask(tri);
        MR_CHECK(m & MR_CLIP_ZMIN);
        mr_test_case(case_name("near w<=0 %d", (int)i, 0), check_tri(tri, m, 4));
        mr_test_case(case_name("near w<=0 %d all", (int)i, 0), check_tri(tri, 0x3F, 4));
        /* every output vertex has w > 0 (the near plane is at w = 1) */
        mr_clipv v[MR_CLIP_MAX_VERTS];
        for (int j = 0; j < 3; j++) {
            memcpy(v[j].c, tri[j], sizeof v[j].c);
            v[j].wt[0] = v[j].wt[1] = v[j].wt[2] = 0;
            v[j].wt[j] = MR_Q30_ONE;
        }
        int n = mr_clip_polygon(v, 3, m);
        for (int j = 0; j < n; j++)
            MR_CHECK(v[j].c[3] > MR_Q16(0.99));
    }
}

static void t_poly_fully_out_in(void)
{
    mr_q16_t out[3][4] = {{MR_Q16(2), 0, 0, MR_Q16_ONE},
                          {MR_Q16(3), MR_Q16(1), 0, MR_Q16_ONE},
                          {MR_Q16(2.5), MR_Q16(-1), 0, MR_Q16_ONE}};
    mr_clipv v[MR_CLIP_MAX_VERTS];
    for (int j = 0; j < 3; j++) {
        memcpy(v[j].c, out[j], sizeof v[j].c);
        v[j].wt[0] = v[j].wt[1] = v[j].wt[2] = 0;
        v[j].wt[j] = MR_Q30_ONE;
    }
    MR_CHECK(mr_clip_polygon(v, 3, tri_mask(out)) == 0);
    /* fully inside, mask 0x3F: unchanged */
    mr_q16_t in[3][4] = {{MR_Q16(0.5), 0, 0, MR_Q16_ONE},
                         {MR_Q16(-0.5), MR_Q16(0.5), 0, MR_Q16_ONE},
                         {0, MR_Q16(-1), MR_Q16(1), MR_Q16_ONE}};
    for (int j = 0; j < 3; j++)
        memcpy(v[j].c, in[j], sizeof v[j].c);
    MR_CHECK(mr_clip_polygon(v, 3, 0x3F) == 3);
    for (int j = 0; j < 3; j++)
        MR_CHECK(memcmp(v[j].c, in[j], sizeof v[j].c) == 0);
    /* a vertex exactly on the plane adds no duplicate */
    mr_q16_t on[3][4] = {{MR_Q16_ONE, 0, 0, MR_Q16_ONE},
                         {MR_Q16(2), MR_Q16(0.5), 0, MR_Q16_ONE},
                         {0, MR_Q16(-0.5), 0, MR_Q16_ONE}};
    for (int j = 0; j < 3; j++)
        memcpy(v[j].c, on[j], sizeof v[j].c);
    MR_CHECK(mr_clip_polygon(v, 3, MR_CLIP_XMAX) == 3);
}

static void rand_vertex(mr_q16_t c[4], int wmode)
{
    mr_q16_t w = wmode == 0 ? rnd_range(MR_Q16(0.1), MR_Q16(8))
                            : rnd_range(MR_Q16(-6), MR_Q16(8));
    if (wmode == 2 && (rnd() & 7) == 0)
        w = 0;
    int32_t span = w < 0 ? -w : w;
    if (span < MR_Q16(1))
        span = MR_Q16(1);
    for (int k = 0; k < 3; k++)
        c[k] = rnd_range(-3 * span, 3 * span);
    c[3] = w;
}

static void t_poly_random(void)
{
    int bad = 0, cases = 0;
    for (int it = 0; it < 20000; it++) {
        mr_q16_t tri[3][4];
        int wmode = it % 3;
        for (int i = 0; i < 3; i++)
            rand_vertex(tri[i], wmode);
        uint8_t m = tri_mask(tri);
        if (!check_tri(tri, m, 8))
            bad++;
        cases++;
        /* huge coordinates: well inside the documented int32 range */
        if ((it & 15) == 0) {
            mr_q16_t h[3][4];
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 4; k++)
                    h[i][k] = tri[i][k] * 64;
            if (!check_tri(h, tri_mask(h), 64))
                bad++;
            cases++;
        }
    }
    MR_CHECKF(bad == 0, "%d of %d random triangles differ", bad, cases);
    printf("  random triangles: largest vertex error %.2f LSB\n", max_err_lsb);
}

/* Shared edges: the new vertices that two triangles a,b,c and b,a,d
 * create on their common edge are bit-identical. */
static int shared_edge_once(const mr_q16_t A[4], const mr_q16_t B[4],
                            const mr_q16_t C[4], const mr_q16_t D[4])
{
    const mr_q16_t *t1[3] = {A, B, C}, *t2[3] = {B, A, D};
    mr_clipv v1[MR_CLIP_MAX_VERTS], v2[MR_CLIP_MAX_VERTS];
    uint8_t m1 = 0, m2 = 0;
    for (int i = 0; i < 3; i++) {
        memcpy(v1[i].c, t1[i], sizeof v1[i].c);
        memcpy(v2[i].c, t2[i], sizeof v2[i].c);
        for (int k = 0; k < 3; k++)
            v1[i].wt[k] = v2[i].wt[k] = i == k ? MR_Q30_ONE : 0;
        m1 |= mr_clip_outcode(t1[i]);
        m2 |= mr_clip_outcode(t2[i]);
    }
    int n1 = mr_clip_polygon(v1, 3, m1), n2 = mr_clip_polygon(v2, 3, m2);
    int ok = 1;
    for (int pass = 0; pass < 2; pass++) {
        const mr_clipv *p = pass ? v2 : v1, *q = pass ? v1 : v2;
        int np = pass ? n2 : n1, nq = pass ? n1 : n2;
        for (int i = 0; i < np; i++) {
            if (p[i].wt[2] != 0)
                continue; /* not on the shared edge */
            if (!memcmp(p[i].c, A, 16) || !memcmp(p[i].c, B, 16))
                continue;
            int found = 0;
            for (int j = 0; j < nq; j++)
                found |= !memcmp(p[i].c, q[j].c, sizeof p[i].c);
            if (!found)
                ok = 0;
        }
    }
    return ok;
}

static void t_poly_shared_edges(void)
{
    int bad = 0, n = 0;
    for (int it = 0; it < 20000; it++) {
        mr_q16_t A[4], B[4], C[4], D[4];
        int wmode = it % 3;
        rand_vertex(A, wmode);
        rand_vertex(B, wmode);
        rand_vertex(C, wmode);
        rand_vertex(D, wmode);
        if (!shared_edge_once(A, B, C, D))
            bad++;
        n++;
    }
    /* a fan around an edge crossing every plane */
    mr_q16_t A[4] = {MR_Q16(-5), MR_Q16(-4), MR_Q16(-3), MR_Q16(1)};
    mr_q16_t B[4] = {MR_Q16(6), MR_Q16(3.3), MR_Q16(2.7), MR_Q16(1.2)};
    for (int it = 0; it < 200; it++) {
        mr_q16_t C[4], D[4];
        rand_vertex(C, 0);
        rand_vertex(D, 1);
        if (!shared_edge_once(A, B, C, D))
            bad++;
        n++;
    }
    MR_CHECKF(bad == 0, "%d of %d shared edges differ", bad, n);
}

/* ------------------------------------------------------------------ */
/* Homogeneous line clipping                                            */
/* ------------------------------------------------------------------ */
/* Exact-in-double reference: the t interval of a + t (b - a) inside all
 * planes of the mask. Returns 0 if empty. */
static int ref_line3(const mr_q16_t a[4], const mr_q16_t b[4], uint8_t planes,
                     double *t0, double *t1)
{
    double lo = 0, hi = 1;
    double ca[4], cb[4];
    for (int k = 0; k < 4; k++) {
        ca[k] = a[k];
        cb[k] = b[k];
    }
    for (int p = 0; p < 6; p++) {
        if (!(planes & order[p]))
            continue;
        double da = ddist(ca, order[p]), db = ddist(cb, order[p]);
        if (da < 0 && db < 0)
            return 0;
        if (da < 0)
            lo = fmax(lo, da / (da - db));
        else if (db < 0)
            hi = fmin(hi, da / (da - db));
    }
    *t0 = lo;
    *t1 = hi;
    return lo <= hi;
}

/* A point in region (i, j, k) (each -1, 0, 1) of the view volume. */
static void region_point(int i, int j, int k, int wneg, mr_q16_t c[4])
{
    mr_q16_t w = wneg ? rnd_range(MR_Q16(-3), MR_Q16(-0.2)) : rnd_range(MR_Q16(0.2), MR_Q16(6));
    int32_t aw = w < 0 ? -w : w;
    const int r[3] = {i, j, k};
    for (int a = 0; a < 3; a++) {
        if (r[a] == 0)
            c[a] = rnd_range(-aw, aw);
        else
            c[a] = r[a] * rnd_range(aw + 1, 4 * aw);
    }
    c[3] = w;
}

static int check_line3(const mr_q16_t a[4], const mr_q16_t b[4], uint8_t planes)
{
    mr_q30_t t0 = -1, t1 = -1;
    double r0, r1;
    int got = mr_clip_line(a, b, planes, &t0, &t1);
    int want = ref_line3(a, b, planes, &r0, &r1);
    const double lsb = 1.0 / 1073741824.0;
    if (!want)
        return got == 0;
    if (!got) /* only a sliver shorter than the rounding may vanish */
        return r1 - r0 <= 2 * lsb;
    double g0 = t0 * lsb, g1 = t1 * lsb;
    /* conservative (inside the exact interval) and within 1 LSB of it */
    return t0 <= t1 && g0 >= r0 - 1e-12 && g0 <= r0 + lsb + 1e-12 &&
           g1 <= r1 + 1e-12 && g1 >= r1 - lsb - 1e-12;
}

static void t_line3_regions(void)
{
    for (int ra = 0; ra < 27; ra++) {
        int ok = 1;
        for (int rb = 0; rb < 27; rb++)
            for (int it = 0; it < 40; it++) {
                mr_q16_t a[4], b[4];
                int wneg = it % 10 == 9;
                region_point(ra / 9 - 1, ra / 3 % 3 - 1, ra % 3 - 1, wneg && (it & 1), a);
                region_point(rb / 9 - 1, rb / 3 % 3 - 1, rb % 3 - 1, wneg && !(it & 1), b);
                uint8_t m = (uint8_t)(mr_clip_outcode(a) | mr_clip_outcode(b));
                if (!check_line3(a, b, m) || !check_line3(a, b, 0x3F)) {
                    if (ok)
                        fprintf(stderr, "  line (%d %d %d %d)-(%d %d %d %d)\n", a[0], a[1],
                                a[2], a[3], b[0], b[1], b[2], b[3]);
                    ok = 0;
                }
                /* both inside: the whole segment */
                if (ra == 13 && rb == 13 && !wneg) {
                    mr_q30_t t0, t1;
                    if (!(mr_clip_line(a, b, 0x3F, &t0, &t1) && t0 == 0 && t1 == MR_Q30_ONE))
                        ok = 0;
                }
            }
        mr_test_case(case_name("line 3D region %d", ra, 0), ok);
    }
    /* trivial rejection on a common outside plane, and near-plane clipping
     * of a line from behind the eye */
    mr_q16_t a[4] = {MR_Q16(2), 0, 0, MR_Q16(1)}, b[4] = {MR_Q16(3), MR_Q16(0.5), 0, MR_Q16(1)};
    mr_q30_t t0, t1;
    MR_CHECK(mr_clip_line(a, b, MR_CLIP_XMAX, &t0, &t1) == 0);
    mr_q16_t e[4], f[4];
    persp(0, 0, 1, e);   /* behind the eye (w = -1) */
    persp(0, 0, -3, f);  /* in front */
    uint8_t m = (uint8_t)(mr_clip_outcode(e) | mr_clip_outcode(f));
    MR_CHECK(mr_clip_line(e, f, m, &t0, &t1) == 1);
    /* the clipped start lies on the near plane: w = 1 */
    double w0 = q16d(e[3]) + (double)t0 / 1073741824.0 * (q16d(f[3]) - q16d(e[3]));
    MR_CHECK(fabs(w0 - 1.0) < 1e-4 && t1 == MR_Q30_ONE);
}

/* ------------------------------------------------------------------ */
/* 2D clippers                                                           */
/* ------------------------------------------------------------------ */
typedef __int128 i128;

/* round(n / d) half up, d > 0 */
static int64_t rhalf(i128 n, i128 d)
{
    i128 a = 2 * n + d, b = 2 * d;
    i128 q = a / b;
    if (a % b != 0 && a < 0)
        q--;
    return (int64_t)q;
}

/* Reference for both clippers: the inside parameter interval from every
 * candidate t (the ends and each edge crossing) tested exactly for
 * membership, its ends rounded. Returns 0 if nothing is inside. */
static int ref_clip2d(const mr_win2d *w, int fb, const mr_seg2d *s, mr_seg2d *out)
{
    int64_t one = (int64_t)1 << fb;
    int64_t lo[2] = {w->xmin * one, w->ymin * one};
    int64_t hi[2] = {w->xmax * one + one - 1, w->ymax * one + one - 1};
    int64_t p0[2] = {s->x0, s->y0}, d[2] = {(int64_t)s->x1 - s->x0, (int64_t)s->y1 - s->y0};
    /* candidates n / dd */
    i128 cn[6], cd[6];
    int nc = 0;
    cn[nc] = 0; cd[nc++] = 1;
    cn[nc] = 1; cd[nc++] = 1;
    for (int a = 0; a < 2; a++) {
        if (d[a] == 0)
            continue;
        int64_t e[2] = {lo[a], hi[a]};
        for (int k = 0; k < 2; k++) {
            i128 n = e[k] - p0[a], dd = d[a];
            if (dd < 0) {
                n = -n;
                dd = -dd;
            }
            if (n >= 0 && n <= dd) {
                cn[nc] = n;
                cd[nc++] = dd;
            }
        }
    }
    int have = 0;
    i128 bn0 = 0, bd0 = 1, bn1 = 0, bd1 = 1;
    for (int i = 0; i < nc; i++) {
        int in = 1;
        for (int a = 0; a < 2; a++) {
            i128 v = (i128)p0[a] * cd[i] + (i128)d[a] * cn[i]; /* coordinate * cd */
            if (v < (i128)lo[a] * cd[i] || v > (i128)hi[a] * cd[i])
                in = 0;
        }
        if (!in)
            continue;
        if (!have || cn[i] * bd0 < bn0 * cd[i]) {
            bn0 = cn[i];
            bd0 = cd[i];
        }
        if (!have || cn[i] * bd1 > bn1 * cd[i]) {
            bn1 = cn[i];
            bd1 = cd[i];
        }
        have = 1;
    }
    if (!have)
        return 0;
    out->x0 = (int32_t)(p0[0] + rhalf((i128)d[0] * bn0, bd0));
    out->y0 = (int32_t)(p0[1] + rhalf((i128)d[1] * bn0, bd0));
    out->x1 = (int32_t)(p0[0] + rhalf((i128)d[0] * bn1, bd1));
    out->y1 = (int32_t)(p0[1] + rhalf((i128)d[1] * bn1, bd1));
    return 1;
}

/* Dense sampling: is any of 4097 evenly spaced points of s inside? */
static int sampled_hit(const mr_win2d *w, int fb, const mr_seg2d *s)
{
    double one = (double)(1 << fb);
    for (int i = 0; i <= 4096; i++) {
        double t = i / 4096.0;
        double x = s->x0 + t * ((double)s->x1 - s->x0), y = s->y0 + t * ((double)s->y1 - s->y0);
        if (x >= w->xmin * one && x <= w->xmax * one + one - 1 && y >= w->ymin * one &&
            y <= w->ymax * one + one - 1)
            return 1;
    }
    return 0;
}

static int clip2d_both(const mr_win2d *w, int fb, const mr_seg2d *s, int *sample_mismatch)
{
    mr_seg2d ref, cs = *s, lb = *s;
    int want = ref_clip2d(w, fb, s, &ref);
    int gcs = mr_clip2d_cs(w, fb, &cs), glb = mr_clip2d_lb(w, fb, &lb);
    int ok = gcs == want && glb == want;
    if (ok && want)
        ok = !memcmp(&cs, &ref, sizeof ref) && !memcmp(&lb, &ref, sizeof ref);
    if (ok && !want)
        ok = !memcmp(&cs, s, sizeof *s) && !memcmp(&lb, s, sizeof *s);
    if (sampled_hit(w, fb, s) && !want)
        (*sample_mismatch)++;
    if (!ok)
        fprintf(stderr, "  win [%d..%d]x[%d..%d] fb %d seg (%d,%d)-(%d,%d): ref %d (%d,%d)-(%d,%d) "
                "cs %d (%d,%d)-(%d,%d) lb %d (%d,%d)-(%d,%d)\n", w->xmin, w->xmax, w->ymin,
                w->ymax, fb, s->x0, s->y0, s->x1, s->y1, want, ref.x0, ref.y0, ref.x1, ref.y1,
                gcs, cs.x0, cs.y0, cs.x1, cs.y1, glb, lb.x0, lb.y0, lb.x1, lb.y1);
    return ok;
}

/* A coordinate in region r (0 before, 1 inside, 2 after) of [lo, hi]. */
static int32_t region_coord(int r, int32_t lo, int32_t hi, int32_t span)
{
    return r == 0 ? rnd_range(lo - span, lo - 1) : r == 1 ? rnd_range(lo, hi)
                  : rnd_range(hi + 1, hi + span);
}

static void t_clip2d_81(void)
{
    int mism = 0;
    for (int ra = 0; ra < 9; ra++)
        for (int rb = 0; rb < 9; rb++) {
            int ok = 1;
            for (int it = 0; it < 400; it++) {
                int fb = (it & 1) ? 4 : 0;
                mr_win2d w;
                w.xmin = rnd_range(-50, 50);
                w.xmax = w.xmin + rnd_range(0, 80);
                w.ymin = rnd_range(-50, 50);
                w.ymax = w.ymin + rnd_range(0, 60);
                int32_t one = 1 << fb;
                int32_t lx = w.xmin * one, hx = w.xmax * one + one - 1;
                int32_t ly = w.ymin * one, hy = w.ymax * one + one - 1;
                int32_t span = (it % 3 == 0) ? 3 * one : (it % 3 == 1) ? 200 * one : 100000 * one;
                mr_seg2d s;
                s.x0 = region_coord(ra % 3, lx, hx, span);
                s.y0 = region_coord(ra / 3, ly, hy, span);
                s.x1 = region_coord(rb % 3, lx, hx, span);
                s.y1 = region_coord(rb / 3, ly, hy, span);
                if (!clip2d_both(&w, fb, &s, &mism))
                    ok = 0;
            }
            mr_test_case(case_name("2D regions %d-%d", ra, rb), ok);
        }
    MR_CHECKF(mism == 0, "%d segments seen inside by sampling but rejected", mism);
}

static void t_clip2d_classic(void)
{
    /* the seed's situations against the window [10..50] x [10..40] px */
    mr_win2d w = {10, 10, 50, 40};
    int mism = 0;
    struct {
        const char *name;
        mr_seg2d s;
        int hit;
    } c[] = {
        {"AB inside", {20, 20, 40, 30}, 1},
        {"CD outside above", {5, 2, 60, 8}, 0},
        {"CD outside left", {0, 0, 9, 45}, 0},
        {"EF one edge", {30, 20, 70, 35}, 1},
        {"GH two edges", {0, 15, 60, 35}, 1},
        {"GH two edges, corner to corner", {0, 0, 60, 50}, 1},
        {"IJ corner region, not entering", {0, 15, 15, 0}, 0},
        {"IJ just misses the corner", {2, 11, 11, 2}, 0},
        {"touches the corner exactly", {5, 15, 15, 5}, 1},
        {"on an edge", {0, 10, 70, 10}, 1},
        {"a point inside", {25, 25, 25, 25}, 1},
        {"a point outside", {5, 25, 5, 25}, 0},
    };
    for (unsigned i = 0; i < sizeof c / sizeof c[0]; i++) {
        for (int fb = 0; fb <= 4; fb += 4) {
            mr_seg2d s = c[i].s;
            if (fb) {
                s.x0 = s.x0 * 16 + 8; s.y0 = s.y0 * 16 + 8;
                s.x1 = s.x1 * 16 + 8; s.y1 = s.y1 * 16 + 8;
            }
            mr_seg2d a = s, b = s;
            int ok = clip2d_both(&w, fb, &s, &mism) &&
                     mr_clip2d_cs(&w, fb, &a) == c[i].hit && mr_clip2d_lb(&w, fb, &b) == c[i].hit;
            mr_test_case(c[i].name, ok);
        }
    }
    /* known answers */
    mr_seg2d s = {0, 15, 60, 35};
    MR_CHECK(mr_clip2d_cs(&w, 0, &s) == 1 && s.x0 == 10 && s.y0 == 18 && s.x1 == 50 && s.y1 == 32);
    /* (y at x = 10: 15 + 20 * 10 / 60 = 18.33 -> 18; at x = 50: 31.67 -> 32) */
    mr_seg2d t = {0, 15, 60, 35};
    MR_CHECK(mr_clip2d_lb(&w, 0, &t) == 1 && !memcmp(&s, &t, sizeof s));
    /* invalid input */
    mr_win2d bad = {5, 5, 4, 9};
    MR_CHECK(mr_clip2d_cs(&bad, 0, &s) == MR_E_INVALID_VALUE);
    MR_CHECK(mr_clip2d_lb(&w, 9, &s) == MR_E_INVALID_VALUE);
    mr_seg2d far = {0, 0, (int32_t)MR_CLIP2D_LIMIT + 1, 0};
    MR_CHECK(mr_clip2d_lb(&w, 0, &far) == MR_E_INVALID_VALUE);
    MR_CHECK(mr_clip2d_cs(&w, 0, &far) == MR_E_INVALID_VALUE);
}

/* Extreme coordinates at the documented limit. */
static void t_clip2d_extremes(void)
{
    int mism = 0, ok = 1;
    const int32_t L = (int32_t)MR_CLIP2D_LIMIT;
    for (int it = 0; it < 20000; it++) {
        int fb = it % 3 == 0 ? 0 : it % 3 == 1 ? 4 : 8;
        mr_win2d w;
        int32_t wl = (L >> fb) - 2;
        w.xmin = rnd_range(-wl, wl - 1);
        w.xmax = rnd_range(w.xmin, w.xmin + (it & 1 ? 3 : 5000) < wl ? w.xmin + (it & 1 ? 3 : 5000) : wl);
        w.ymin = rnd_range(-wl, wl - 1);
        w.ymax = rnd_range(w.ymin, w.ymin + 4000 < wl ? w.ymin + 4000 : wl);
        mr_seg2d s = {rnd_range(-L, L), rnd_range(-L, L), rnd_range(-L, L), rnd_range(-L, L)};
        if (it & 2) { /* aim through the window */
            int64_t one = (int64_t)1 << fb;
            int32_t px = (int32_t)(((int64_t)w.xmin + w.xmax) / 2 * one);
            int32_t py = (int32_t)(((int64_t)w.ymin + w.ymax) / 2 * one);
            s.x1 = (int32_t)((int64_t)px + (px - (int64_t)s.x0) / 2);
            s.y1 = (int32_t)((int64_t)py + (py - (int64_t)s.y0) / 2);
            if (s.x1 > L || s.x1 < -L || s.y1 > L || s.y1 < -L)
                continue;
        }
        if (!clip2d_both(&w, fb, &s, &mism))
            ok = 0;
    }
    MR_CHECK(ok);
    MR_CHECKF(mism == 0, "%d sampled hits rejected", mism);
}

int main(void)
{
    MR_RUN(t_outcode_27);
    MR_RUN(t_outcode_w_nonpositive);
    MR_RUN(t_poly_each_plane);
    MR_RUN(t_poly_corners);
    MR_RUN(t_poly_near_w_nonpositive);
    MR_RUN(t_poly_fully_out_in);
    MR_RUN(t_poly_random);
    MR_RUN(t_poly_shared_edges);
    MR_RUN(t_line3_regions);
    MR_RUN(t_clip2d_81);
    MR_RUN(t_clip2d_classic);
    MR_RUN(t_clip2d_extremes);
    return mr_test_end("test_clip");
}
