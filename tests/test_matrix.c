/*
 * test_matrix.c - mr_matrix.c against double-precision references of the
 * GL / GLU formulas: every matrix call with random parameters, the stacks
 * and their errors, the derived matrices, saturation and the accumulated
 * error of composed transforms. Prints the measured errors.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mr_internal.h"
#include "mr_test.h"
#include "mr_testutil.h"

static mr_ctx ctx;
static const double PI = 3.14159265358979323846;

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static uint64_t rnd64(void) { return mr_test_xorshift64s(&rng_state); }
/* uniform double in [lo, hi) */
static double urand(double lo, double hi)
{
    return lo + (hi - lo) * (double)(rnd64() >> 11) / 9007199254740992.0;
}
static mr_q16_t q16(double v) { return (mr_q16_t)llround(v * 65536.0); }
static double dq(mr_q16_t v) { return (double)v / 65536.0; }

/* glGetError on the context (mr_get_error lives in mr_frame.c, which this
 * test does not need): the first error since the last call, cleared. */
static int get_error(mr_ctx *c)
{
    int e = c->error;
    c->error = MR_OK;
    return e;
}

static void reset(void)
{
    memset(&ctx, 0, sizeof ctx);
    mr_matrix_init(&ctx.st);
}

/* double matrices, column-major like GL */
typedef struct { double m[16]; } dmat;
static void dident(dmat *d)
{
    int i;
    for (i = 0; i < 16; i++) d->m[i] = (i % 5 == 0) ? 1.0 : 0.0;
}
static void dmul(dmat *out, const dmat *a, const dmat *b)
{
    dmat t;
    int r, c, k;
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++) {
            double s = 0;
            for (k = 0; k < 4; k++) s += a->m[k * 4 + r] * b->m[c * 4 + k];
            t.m[c * 4 + r] = s;
        }
    *out = t;
}
static void dfrom(dmat *d, const mr_mat4 *m)
{
    int i;
    for (i = 0; i < 16; i++) d->m[i] = dq(m->m[i]);
}
/* max |fixed - ref| in LSB of Q16 */
static double derr(const mr_mat4 *m, const dmat *d)
{
    double e = 0;
    int i;
    for (i = 0; i < 16; i++) {
        double x = fabs((double)m->m[i] - d->m[i] * 65536.0);
        if (x > e) e = x;
    }
    return e;
}
static void drotate(dmat *d, double deg, double x, double y, double z)
{
    double len = sqrt(x * x + y * y + z * z), c, s, t;
    dmat r;
    if (len == 0) return;
    x /= len; y /= len; z /= len;
    c = cos(deg * PI / 180); s = sin(deg * PI / 180); t = 1 - c;
    dident(&r);
    r.m[0] = x * x * t + c;     r.m[4] = x * y * t - z * s; r.m[8] = x * z * t + y * s;
    r.m[1] = y * x * t + z * s; r.m[5] = y * y * t + c;     r.m[9] = y * z * t - x * s;
    r.m[2] = x * z * t - y * s; r.m[6] = y * z * t + x * s; r.m[10] = z * z * t + c;
    dmul(d, d, &r);
}
static void dtranslate(dmat *d, double x, double y, double z)
{
    dmat t;
    dident(&t);
    t.m[12] = x; t.m[13] = y; t.m[14] = z;
    dmul(d, d, &t);
}
static void dscale(dmat *d, double x, double y, double z)
{
    dmat t;
    dident(&t);
    t.m[0] = x; t.m[5] = y; t.m[10] = z;
    dmul(d, d, &t);
}
static void dfrustum(dmat *p, double l, double r, double b, double t, double n, double f)
{
    memset(p, 0, sizeof *p);
    p->m[0] = 2 * n / (r - l);
    p->m[5] = 2 * n / (t - b);
    p->m[8] = (r + l) / (r - l);
    p->m[9] = (t + b) / (t - b);
    p->m[10] = -(f + n) / (f - n);
    p->m[11] = -1;
    p->m[14] = -2 * f * n / (f - n);
}
static void dortho(dmat *p, double l, double r, double b, double t, double n, double f)
{
    memset(p, 0, sizeof *p);
    p->m[0] = 2 / (r - l);
    p->m[5] = 2 / (t - b);
    p->m[10] = -2 / (f - n);
    p->m[12] = -(r + l) / (r - l);
    p->m[13] = -(t + b) / (t - b);
    p->m[14] = -(f + n) / (f - n);
    p->m[15] = 1;
}
static void dperspective(dmat *p, double fovy, double aspect, double n, double f)
{
    double ct = 1.0 / tan(fovy * PI / 360.0);
    memset(p, 0, sizeof *p);
    p->m[0] = ct / aspect;
    p->m[5] = ct;
    p->m[10] = (f + n) / (n - f);
    p->m[11] = -1;
    p->m[14] = 2 * f * n / (n - f);
}
static void dnorm(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l == 0) return;
    v[0] /= l; v[1] /= l; v[2] /= l;
}
static void dcross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static void dlookat(dmat *d, const double e[3], const double c[3], const double u[3])
{
    double f[3] = { c[0] - e[0], c[1] - e[1], c[2] - e[2] }, s[3], up[3];
    dmat m;
    int i;
    dnorm(f);
    dcross(f, u, s);
    dnorm(s);
    dcross(s, f, up);
    dident(&m);
    for (i = 0; i < 3; i++) {
        m.m[i * 4 + 0] = s[i];
        m.m[i * 4 + 1] = up[i];
        m.m[i * 4 + 2] = -f[i];
    }
    dmul(d, d, &m);
    dtranslate(d, -e[0], -e[1], -e[2]);
}
/* inverse transpose of the upper 3x3, row-major; returns det */
static double dnormal(const dmat *d, double n9[9])
{
    double a[3][3], det;
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) a[r][c] = d->m[c * 4 + r];
    det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
          a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
          a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            n9[r * 3 + c] = (a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1]) / det;
        }
    return det;
}

/* a random Q16 matrix with elements in [-lim, lim] */
static void rand_mat(mr_mat4 *m, double lim)
{
    int i;
    for (i = 0; i < 16; i++) m->m[i] = q16(urand(-lim, lim));
}
static mr_mat4 *cur_mv(void) { return &ctx.st.modelview[ctx.st.mv_top]; }
/* mr_get_matrix into a mr_mat4 */
static mr_mat4 getm(int mode)
{
    mr_mat4 m;
    memset(&m, 0, sizeof m);
    mr_get_matrix(&ctx, mode, m.m);
    return m;
}

/* ------------------------------------------------------------------ */
static void t_init(void)
{
    mr_mat4 id;
    reset();
    mr_mat4_identity(&id);
    MR_CHECK(ctx.st.mv_top == 0 && ctx.st.proj_top == 0);
    MR_CHECK(ctx.st.matrix_mode == MR_MODELVIEW);
    {
        mr_mat4 g = getm(MR_MODELVIEW), h = getm(MR_PROJECTION), u;
        int i;
        MR_CHECK(memcmp(&g, &id, sizeof id) == 0);
        MR_CHECK(memcmp(&h, &id, sizeof id) == 0);
        for (i = 0; i < 16; i++) u.m[i] = 0x5A5A5A5A;
        mr_get_matrix(&ctx, 7, u.m); /* invalid mode: out untouched */
        for (i = 0; i < 16; i++) MR_CHECK(u.m[i] == 0x5A5A5A5A);
    }
    MR_CHECK(memcmp(&ctx.st.modelview[MR_MODELVIEW_DEPTH - 1], &id, sizeof id) == 0);
}

/* mul / transform / load / mult against double with identical inputs */
static void t_mul_transform(void)
{
    double maxe = 0, mt = 0, m3 = 0;
    int it, i, r;
    for (it = 0; it < 20000; it++) {
        mr_mat4 a, b, o;
        dmat da, db, dout;
        mr_q16_t v[4], out[4], n9[9], v3[3], o3[3];
        rand_mat(&a, it & 1 ? 100 : 4);
        rand_mat(&b, it & 2 ? 100 : 4);
        mr_mat4_mul(&o, &a, &b);
        dfrom(&da, &a); dfrom(&db, &b);
        dmul(&dout, &da, &db);
        /* saturated where the exact value is out of range */
        for (i = 0; i < 16; i++) {
            double ref = dout.m[i] * 65536.0, e;
            if (ref >= 2147483647.5) ref = 2147483647.0;
            if (ref <= -2147483648.5) ref = -2147483648.0;
            e = fabs((double)o.m[i] - ref);
            if (e > maxe) maxe = e;
        }
        for (i = 0; i < 4; i++) v[i] = q16(urand(-50, 50));
        mr_mat4_transform(&a, v, out);
        for (r = 0; r < 4; r++) {
            double s = 0, e;
            for (i = 0; i < 4; i++) s += da.m[i * 4 + r] * dq(v[i]);
            s *= 65536.0;
            if (s >= 2147483647.5) s = 2147483647.0;
            if (s <= -2147483648.5) s = -2147483648.0;
            e = fabs((double)out[r] - s);
            if (e > mt) mt = e;
        }
        for (i = 0; i < 9; i++) n9[i] = q16(urand(-4, 4));
        for (i = 0; i < 3; i++) v3[i] = q16(urand(-4, 4));
        mr_mat3_transform(n9, v3, o3);
        for (r = 0; r < 3; r++) {
            double s = 0, e;
            for (i = 0; i < 3; i++) s += dq(n9[r * 3 + i]) * dq(v3[i]);
            e = fabs((double)o3[r] - s * 65536.0);
            if (e > m3) m3 = e;
        }
    }
    {   /* in place: out == v is allowed for the transforms */
        mr_mat4 a;
        mr_q16_t v[4] = { MR_Q16_ONE, 2 * MR_Q16_ONE, 0, MR_Q16_ONE }, w[4];
        rand_mat(&a, 3);
        mr_mat4_transform(&a, v, w);
        mr_mat4_transform(&a, v, v);
        MR_CHECK(memcmp(v, w, sizeof v) == 0);
    }
    {   /* full-range elements: no wrap in the 4-term accumulation */
        mr_mat4 a, b, o;
        for (i = 0; i < 16; i++) { a.m[i] = INT32_MAX; b.m[i] = INT32_MAX; }
        mr_mat4_mul(&o, &a, &b);
        MR_CHECK(o.m[0] == INT32_MAX);
        for (i = 0; i < 16; i++) b.m[i] = INT32_MIN;
        mr_mat4_mul(&o, &a, &b);
        MR_CHECK(o.m[5] == INT32_MIN);
    }
    printf("  mr_mat4_mul %.3f LSB, mr_mat4_transform %.3f LSB, mr_mat3_transform %.3f LSB (bound 0.5)\n",
           maxe, mt, m3);
    MR_CHECK(maxe <= 0.5 + 1e-6);
    MR_CHECK(mt <= 0.5 + 1e-6);
    MR_CHECK(m3 <= 0.5 + 1e-6);
}

/* one API call applied to a random current matrix, vs double */
enum { OP_LOAD, OP_MULT, OP_TRANSLATE, OP_SCALE, OP_ROTATE, OP_FRUSTUM,
       OP_ORTHO, OP_PERSPECTIVE, OP_LOOKAT, OP_COUNT };
static const char *const op_names[OP_COUNT] = {
    "mr_load_matrix", "mr_mult_matrix", "mr_translate", "mr_scale", "mr_rotate",
    "mr_frustum", "mr_ortho", "mr_perspective", "mr_look_at"
};
/* bound in LSB of Q16 for one call on a current matrix with |elements| <= 4
 * (projections: applied to the identity). The projection matrix is read
 * back through mr_get_matrix, a rounding of its 31-bit elements: 0.5 LSB
 * plus half an element ulp, <= 1/4 LSB below 2^14 (and 0 above, where the
 * ulp is the Q16 LSB), so 0.75. */
static const double op_bound[OP_COUNT] = { 0, 0.5, 0.5, 0.5, 1.0, 0.75, 0.75, 0.75, 2.0 };

static double apply_op(int op, int on_identity)
{
    mr_mat4 start;
    dmat d, p;
    int i;
    reset();
    if (on_identity) mr_mat4_identity(&start);
    else rand_mat(&start, 4);
    mr_load_matrix(&ctx, start.m);
    dfrom(&d, &start);
    switch (op) {
    case OP_LOAD:
        break;
    case OP_MULT: {
        mr_mat4 b;
        dmat db;
        rand_mat(&b, 4);
        mr_mult_matrix(&ctx, b.m);
        dfrom(&db, &b);
        dmul(&d, &d, &db);
        break;
    }
    case OP_TRANSLATE: {
        mr_q16_t x = q16(urand(-1000, 1000)), y = q16(urand(-1000, 1000)), z = q16(urand(-1, 1));
        mr_translate(&ctx, x, y, z);
        dtranslate(&d, dq(x), dq(y), dq(z));
        break;
    }
    case OP_SCALE: {
        mr_q16_t x = q16(urand(-100, 100)), y = q16(urand(-0.01, 0.01)), z = q16(urand(-4, 4));
        mr_scale(&ctx, x, y, z);
        dscale(&d, dq(x), dq(y), dq(z));
        break;
    }
    case OP_ROTATE: {
        double mag = pow(10.0, urand(-3, 3.5));
        mr_q16_t a = q16(urand(-1000, 1000));
        mr_q16_t x = q16(urand(-mag, mag)), y = q16(urand(-mag, mag)), z = q16(urand(-mag, mag));
        mr_rotate(&ctx, a, x, y, z);
        drotate(&d, dq(a), dq(x), dq(y), dq(z));
        break;
    }
    case OP_FRUSTUM: {
        mr_q16_t l = q16(urand(-100, 100)), r = q16(urand(-100, 100));
        mr_q16_t b = q16(urand(-100, 100)), t = q16(urand(-100, 100));
        mr_q16_t n = q16(urand(0.01, 10)), f = q16(urand(1, 10000));
        if (l == r || b == t || n == f) return 0;
        mr_matrix_mode(&ctx, MR_PROJECTION);
        mr_load_matrix(&ctx, start.m);
        mr_frustum(&ctx, l, r, b, t, n, f);
        dfrustum(&p, dq(l), dq(r), dq(b), dq(t), dq(n), dq(f));
        dmul(&d, &d, &p);
        break;
    }
    case OP_ORTHO: {
        mr_q16_t l = q16(urand(-1000, 1000)), r = q16(urand(-1000, 1000));
        mr_q16_t b = q16(urand(-1000, 1000)), t = q16(urand(-1000, 1000));
        mr_q16_t n = q16(urand(-1000, 1000)), f = q16(urand(-1000, 1000));
        if (l == r || b == t || n == f) return 0;
        mr_matrix_mode(&ctx, MR_PROJECTION);
        mr_load_matrix(&ctx, start.m);
        mr_ortho(&ctx, l, r, b, t, n, f);
        dortho(&p, dq(l), dq(r), dq(b), dq(t), dq(n), dq(f));
        dmul(&d, &d, &p);
        break;
    }
    case OP_PERSPECTIVE: {
        mr_q16_t fov = q16(urand(0.01, 179.99)), asp = q16(urand(0.1, 10));
        mr_q16_t n = q16(urand(0.01, 10)), f = q16(urand(1, 10000));
        if (n == f) return 0;
        mr_matrix_mode(&ctx, MR_PROJECTION);
        mr_load_matrix(&ctx, start.m);
        mr_perspective(&ctx, fov, asp, n, f);
        dperspective(&p, dq(fov), dq(asp), dq(n), dq(f));
        dmul(&d, &d, &p);
        break;
    }
    case OP_LOOKAT: {
        mr_q16_t q[9];
        double e[3], c[3], u[3];
        for (i = 0; i < 9; i++) q[i] = q16(urand(-100, 100));
        for (i = 0; i < 3; i++) {
            e[i] = dq(q[i]); c[i] = dq(q[3 + i]); u[i] = dq(q[6 + i]);
        }
        mr_look_at(&ctx, q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8]);
        dlookat(&d, e, c, u);
        /* the identity start keeps translations below 2^15 */
        break;
    }
    }
    MR_CHECK(get_error(&ctx) == MR_OK);
    for (i = 0; i < 16; i++) /* saturated: checked elsewhere */
        if (fabs(d.m[i]) > 30000.0 || (op >= OP_FRUSTUM && op <= OP_PERSPECTIVE && fabs(p.m[i]) > 30000.0))
            return 0;
    {
        mr_mat4 g = getm(ctx.st.matrix_mode);
        return derr(&g, &d);
    }
}

static void t_calls(void)
{
    int op, it;
    for (op = 0; op < OP_COUNT; op++) {
        double maxe = 0;
        int proj = op >= OP_FRUSTUM && op <= OP_PERSPECTIVE;
        int on_id = proj || op == OP_LOOKAT;
        for (it = 0; it < 20000; it++) {
            double e = apply_op(op, on_id);
            if (e > maxe) maxe = e;
        }
        if (proj) { /* also composed with a random current matrix */
            double maxe2 = 0;
            for (it = 0; it < 5000; it++) {
                double e = apply_op(op, 0);
                if (e > maxe2) maxe2 = e;
            }
            /* P's elements are rounded once (0.5 LSB); times a current
             * matrix with |elements| <= 4 in 4-term sums: 0.5 + 16 * 0.5 */
            printf("  %s: max error %.3f LSB on identity (bound %.1f), %.3f on a random matrix (bound 8.5)\n",
                   op_names[op], maxe, op_bound[op], maxe2);
            MR_CHECK(maxe2 <= 8.5);
        } else {
            printf("  %s: max error %.3f LSB (bound %.1f)\n", op_names[op], maxe, op_bound[op]);
        }
        mr_test_case(op_names[op], maxe <= op_bound[op] + 1e-6);
    }
}

/* the perspective error over the fovy range edges, reported */
static void t_perspective_edges(void)
{
    static const double fovs[] = { 0.001, 0.01, 0.1, 0.5, 0.99, 1, 10, 45, 60, 90, 120, 170, 179, 179.99 };
    unsigned k;
    for (k = 0; k < sizeof fovs / sizeof fovs[0]; k++) {
        dmat p;
        double e;
        reset();
        mr_perspective(&ctx, q16(fovs[k]), MR_Q16_ONE, MR_Q16(0.5), MR_Q16_INT(100));
        dperspective(&p, dq(q16(fovs[k])), 1, 0.5, 100);
        {
            mr_mat4 g = getm(MR_MODELVIEW);
            e = derr(&g, &p);
        }
        printf("  mr_perspective fovy %g: error %.3f LSB%s\n", fovs[k], e, p.m[0] > 32767.0 ? " (saturated, ok)" : "");
        MR_CHECK(e <= 0.75 || p.m[0] > 32767.0); /* or saturated */
    }
}

/* ------------------------------------------------------------------ */
static void t_stacks(void)
{
    mr_mat4 a;
    int i;
    reset();
    rand_mat(&a, 2);
    mr_load_matrix(&ctx, a.m);
    for (i = 1; i < MR_MODELVIEW_DEPTH; i++) {
        mr_push_matrix(&ctx);
        MR_CHECK(get_error(&ctx) == MR_OK);
        MR_CHECK(memcmp(cur_mv(), cur_mv() - 1, sizeof a) == 0);
        mr_translate(&ctx, MR_Q16_ONE, 0, 0);
    }
    MR_CHECK(ctx.st.mv_top == MR_MODELVIEW_DEPTH - 1);
    {
        mr_mat4 before = *cur_mv();
        mr_push_matrix(&ctx);
        MR_CHECK(get_error(&ctx) == MR_E_STACK_OVERFLOW);
        MR_CHECK(ctx.st.mv_top == MR_MODELVIEW_DEPTH - 1);
        MR_CHECK(memcmp(cur_mv(), &before, sizeof before) == 0);
    }
    for (i = 1; i < MR_MODELVIEW_DEPTH; i++) {
        ctx.derived_dirty = 0;
        mr_pop_matrix(&ctx);
        MR_CHECK(ctx.derived_dirty == (MR_DIRTY_MVP | MR_DIRTY_NMAT));
    }
    MR_CHECK(get_error(&ctx) == MR_OK);
    MR_CHECK(memcmp(cur_mv(), &a, sizeof a) == 0);
    mr_pop_matrix(&ctx);
    MR_CHECK(get_error(&ctx) == MR_E_STACK_UNDERFLOW);
    MR_CHECK(ctx.st.mv_top == 0);
    MR_CHECK(memcmp(cur_mv(), &a, sizeof a) == 0);
    /* projection stack */
    mr_matrix_mode(&ctx, MR_PROJECTION);
    for (i = 1; i < MR_PROJECTION_DEPTH; i++) mr_push_matrix(&ctx);
    MR_CHECK(get_error(&ctx) == MR_OK);
    mr_push_matrix(&ctx);
    MR_CHECK(get_error(&ctx) == MR_E_STACK_OVERFLOW);
    MR_CHECK(ctx.st.proj_top == MR_PROJECTION_DEPTH - 1);
    for (i = 1; i < MR_PROJECTION_DEPTH; i++) mr_pop_matrix(&ctx);
    MR_CHECK(get_error(&ctx) == MR_OK);
    mr_pop_matrix(&ctx);
    MR_CHECK(get_error(&ctx) == MR_E_STACK_UNDERFLOW);
    MR_CHECK(ctx.st.proj_top == 0 && ctx.st.mv_top == 0);
    /* first error is kept */
    mr_pop_matrix(&ctx);
    mr_matrix_mode(&ctx, 99);
    MR_CHECK(get_error(&ctx) == MR_E_STACK_UNDERFLOW);
}

typedef struct {
    const char *name;
    void (*call)(void);
    int err;
} err_case;

static void c_mode_bad(void) { mr_matrix_mode(&ctx, 2); }
static void c_mode_neg(void) { mr_matrix_mode(&ctx, -1); }
static void c_fr_lr(void) { mr_frustum(&ctx, MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, 10 * MR_Q16_ONE); }
static void c_fr_bt(void) { mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, 5, 5, MR_Q16_ONE, 10 * MR_Q16_ONE); }
static void c_fr_nf(void) { mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE); }
static void c_fr_n0(void) { mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, 0, MR_Q16_ONE); }
static void c_fr_nneg(void) { mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE); }
static void c_fr_fneg(void) { mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE); }
static void c_or_lr(void) { mr_ortho(&ctx, 3, 3, 0, MR_Q16_ONE, 0, MR_Q16_ONE); }
static void c_or_bt(void) { mr_ortho(&ctx, 0, MR_Q16_ONE, 7, 7, 0, MR_Q16_ONE); }
static void c_or_nf(void) { mr_ortho(&ctx, 0, MR_Q16_ONE, 0, MR_Q16_ONE, -4, -4); }
static void c_or_negok(void) { mr_ortho(&ctx, 0, MR_Q16_ONE, 0, MR_Q16_ONE, -MR_Q16_ONE, -2 * MR_Q16_ONE); }
static void c_pe_fov0(void) { mr_perspective(&ctx, 0, MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); }
static void c_pe_fov180(void) { mr_perspective(&ctx, MR_Q16_INT(180), MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); }
static void c_pe_fovneg(void) { mr_perspective(&ctx, -MR_Q16_INT(60), MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); }
static void c_pe_asp0(void) { mr_perspective(&ctx, MR_Q16_INT(60), 0, MR_Q16_ONE, 9 * MR_Q16_ONE); }
static void c_pe_n0(void) { mr_perspective(&ctx, MR_Q16_INT(60), MR_Q16_ONE, 0, 9 * MR_Q16_ONE); }
static void c_pe_nf(void) { mr_perspective(&ctx, MR_Q16_INT(60), MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE); }
static void c_pe_fneg(void) { mr_perspective(&ctx, MR_Q16_INT(60), MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE); }
static void c_rot_zero(void) { mr_rotate(&ctx, MR_Q16_INT(30), 0, 0, 0); }

static void t_errors(void)
{
    const err_case cases[] = {
        { "matrix_mode 2", c_mode_bad, MR_E_INVALID_ENUM },
        { "matrix_mode -1", c_mode_neg, MR_E_INVALID_ENUM },
        { "frustum l==r", c_fr_lr, MR_E_INVALID_VALUE },
        { "frustum b==t", c_fr_bt, MR_E_INVALID_VALUE },
        { "frustum n==f", c_fr_nf, MR_E_INVALID_VALUE },
        { "frustum n==0", c_fr_n0, MR_E_INVALID_VALUE },
        { "frustum n<0", c_fr_nneg, MR_E_INVALID_VALUE },
        { "frustum f<0", c_fr_fneg, MR_E_INVALID_VALUE },
        { "ortho l==r", c_or_lr, MR_E_INVALID_VALUE },
        { "ortho b==t", c_or_bt, MR_E_INVALID_VALUE },
        { "ortho n==f", c_or_nf, MR_E_INVALID_VALUE },
        { "ortho negative n,f ok", c_or_negok, MR_OK },
        { "perspective fovy 0", c_pe_fov0, MR_E_INVALID_VALUE },
        { "perspective fovy 180", c_pe_fov180, MR_E_INVALID_VALUE },
        { "perspective fovy < 0", c_pe_fovneg, MR_E_INVALID_VALUE },
        { "perspective aspect 0", c_pe_asp0, MR_E_INVALID_VALUE },
        { "perspective n 0", c_pe_n0, MR_E_INVALID_VALUE },
        { "perspective n==f", c_pe_nf, MR_E_INVALID_VALUE },
        { "perspective f<0", c_pe_fneg, MR_E_INVALID_VALUE },
        { "rotate zero axis no-op", c_rot_zero, MR_OK },
    };
    unsigned i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mr_mat4 a, before;
        int err, same;
        reset();
        rand_mat(&a, 2);
        mr_load_matrix(&ctx, a.m);
        before = *cur_mv();
        ctx.derived_dirty = 0;
        cases[i].call();
        err = get_error(&ctx);
        same = memcmp(cur_mv(), &before, sizeof before) == 0;
        if (err != cases[i].err)
            fprintf(stderr, "  %s: error %d, want %d\n", cases[i].name, err, cases[i].err);
        mr_test_case(cases[i].name, err == cases[i].err &&
                     (cases[i].err == MR_OK && cases[i].call != c_rot_zero ? 1 : same));
    }
}

/* every matrix call inside begin/end: INVALID_OPERATION, no change */
static void t_in_begin(void)
{
    const mr_q16_t m[16] = { MR_Q16_ONE, 0, 0, 0, 0, MR_Q16_ONE, 0, 0,
                             0, 0, MR_Q16_ONE, 0, 5, 6, 7, MR_Q16_ONE };
    int k;
    for (k = 0; k < 15; k++) {
        mr_mat4 a;
        mr_state before;
        reset();
        rand_mat(&a, 2);
        mr_load_matrix(&ctx, a.m);
        before = ctx.st;
        ctx.in_begin = 1;
        switch (k) {
        case 0: mr_matrix_mode(&ctx, MR_PROJECTION); break;
        case 1: mr_load_identity(&ctx); break;
        case 2: mr_load_matrix(&ctx, m); break;
        case 3: mr_mult_matrix(&ctx, m); break;
        case 4: mr_push_matrix(&ctx); break;
        case 5: mr_pop_matrix(&ctx); break;
        case 6: mr_translate(&ctx, 1, 2, 3); break;
        case 7: mr_rotate(&ctx, MR_Q16_INT(10), 0, 0, MR_Q16_ONE); break;
        case 8: mr_scale(&ctx, 2, 2, 2); break;
        case 9: mr_frustum(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); break;
        case 10: mr_ortho(&ctx, -MR_Q16_ONE, MR_Q16_ONE, -MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); break;
        case 11: mr_perspective(&ctx, MR_Q16_INT(60), MR_Q16_ONE, MR_Q16_ONE, 9 * MR_Q16_ONE); break;
        case 12: mr_look_at(&ctx, 0, 0, 5 * MR_Q16_ONE, 0, 0, 0, 0, MR_Q16_ONE, 0); break;
        case 13: mr_matrix_mode(&ctx, 77); break;
        default: mr_frustum(&ctx, 0, 0, 0, 0, 0, 0); break;
        }
        MR_CHECKF(get_error(&ctx) == MR_E_INVALID_OPERATION, "call %d", k);
        MR_CHECKF(memcmp(&ctx.st, &before, sizeof before) == 0, "call %d", k);
    }
}

/* dirty bits and mr_matrix_update */
static void t_update(void)
{
    mr_mat4 p, mv;
    mr_q16_t n9[9];
    reset();
    ctx.derived_dirty = 0;
    mr_translate(&ctx, MR_Q16_ONE, 0, 0);
    MR_CHECK(ctx.derived_dirty == (MR_DIRTY_MVP | MR_DIRTY_NMAT));
    mr_matrix_mode(&ctx, MR_PROJECTION);
    ctx.derived_dirty = 0;
    mr_perspective(&ctx, MR_Q16_INT(60), MR_Q16(1.333), MR_Q16_ONE, MR_Q16_INT(100));
    MR_CHECK(ctx.derived_dirty == MR_DIRTY_MVP);
    ctx.derived_dirty = 0;
    mr_push_matrix(&ctx);
    MR_CHECK(ctx.derived_dirty == 0);
    mr_pop_matrix(&ctx);
    MR_CHECK(ctx.derived_dirty == MR_DIRTY_MVP);
    mr_matrix_mode(&ctx, MR_MODELVIEW);
    mr_rotate(&ctx, MR_Q16_INT(33), MR_Q16_ONE, MR_Q16_ONE, 0);
    mr_scale(&ctx, MR_Q16_INT(2), MR_Q16_ONE, MR_Q16(0.5));
    MR_CHECK(ctx.derived_dirty == (MR_DIRTY_MVP | MR_DIRTY_NMAT));
    mr_matrix_update(&ctx);
    MR_CHECK(ctx.derived_dirty == 0);
    p = getm(MR_PROJECTION);
    mv = getm(MR_MODELVIEW);
    {   /* the clip transform is P * MV (P at full precision: compare with
         * the double product of the rounded P within 2 LSB) */
        dmat dp, dmv, d;
        mr_q16_t v[4] = { MR_Q16(1.5), MR_Q16(-2.25), MR_Q16(-7), MR_Q16_ONE }, c[4];
        int r, i;
        dfrom(&dp, &p);
        dfrom(&dmv, &mv);
        dmul(&d, &dp, &dmv);
        mr_matrix_clip(&ctx, v, c);
        for (r = 0; r < 4; r++) {
            double s = 0;
            for (i = 0; i < 4; i++) s += d.m[i * 4 + r] * dq(v[i]);
            MR_CHECKF(fabs(c[r] - s * 65536.0) <= 2.0, "row %d: %d vs %.2f", r, c[r], s * 65536.0);
        }
    }
    mr_mat4_normal_matrix(&mv, n9);
    MR_CHECK(memcmp(ctx.nmat, n9, sizeof n9) == 0);
    /* only the MVP bit: nmat untouched */
    ctx.nmat[0] = 12345;
    ctx.derived_dirty = MR_DIRTY_MVP;
    mr_matrix_update(&ctx);
    MR_CHECK(ctx.nmat[0] == 12345 && ctx.derived_dirty == 0);
    ctx.derived_dirty = 0;
    mr_load_identity(&ctx);
    MR_CHECK(ctx.derived_dirty == (MR_DIRTY_MVP | MR_DIRTY_NMAT));
}

/* normal matrix vs double inverse transpose */
static double nm_err(const mr_mat4 *m, double *ref_max)
{
    dmat d;
    double ref[9], e = 0;
    mr_q16_t n9[9];
    int i;
    dfrom(&d, m);
    dnormal(&d, ref);
    mr_mat4_normal_matrix(m, n9);
    *ref_max = 0;
    for (i = 0; i < 9; i++) {
        double x = fabs((double)n9[i] - ref[i] * 65536.0);
        if (x > e) e = x;
        if (fabs(ref[i]) > *ref_max) *ref_max = fabs(ref[i]);
    }
    return e;
}

static void t_normal_matrix(void)
{
    double e_rot = 0, e_us = 0, e_nus = 0, e_rand = 0, rm;
    int it, i;
    for (it = 0; it < 20000; it++) {
        double e;
        /* rotations */
        reset();
        mr_rotate(&ctx, q16(urand(-360, 360)), q16(urand(-1, 1)), q16(urand(-1, 1)), q16(urand(-1, 1)));
        mr_translate(&ctx, q16(urand(-100, 100)), 0, 0);
        e = nm_err(cur_mv(), &rm);
        if (e > e_rot) e_rot = e;
        /* uniform scale x rotation */
        {
            double s = pow(10.0, urand(-2, 2));
            mr_scale(&ctx, q16(s), q16(s), q16(s));
            e = nm_err(cur_mv(), &rm);
            if (e > e_us) e_us = e;
        }
        /* non-uniform scale */
        reset();
        mr_rotate(&ctx, q16(urand(-360, 360)), q16(urand(-1, 1)), q16(urand(-1, 1)), q16(urand(-1, 1)));
        mr_scale(&ctx, q16(pow(10.0, urand(-1, 1))), q16(pow(10.0, urand(-1, 1))), q16(pow(10.0, urand(-1, 1))));
        mr_rotate(&ctx, q16(urand(-360, 360)), q16(urand(-1, 1)), q16(urand(-1, 1)), q16(urand(-1, 1)));
        e = nm_err(cur_mv(), &rm);
        if (e > e_nus) e_nus = e;
        /* random well-conditioned matrices: error relative to max |N| */
        {
            mr_mat4 a;
            dmat d;
            double ref[9], det;
            rand_mat(&a, 4);
            for (i = 0; i < 3; i++) a.m[i * 5] += q16(8);
            dfrom(&d, &a);
            det = dnormal(&d, ref);
            if (fabs(det) > 1.0) {
                e = nm_err(&a, &rm);
                if (e > e_rand) e_rand = e;
            }
        }
    }
    printf("  normal matrix: rotations %.3f LSB, x uniform scale 0.01..100 %.3f LSB, "
           "non-uniform 0.1..10 %.3f LSB, random %.3f LSB\n", e_rot, e_us, e_nus, e_rand);
    MR_CHECK(e_rot <= 1.0);
    MR_CHECK(e_us <= 1.0);
    MR_CHECK(e_nus <= 1.0);
    MR_CHECK(e_rand <= 1.0);
    {   /* exact cases */
        mr_mat4 m;
        mr_q16_t n9[9];
        mr_mat4_identity(&m);
        m.m[0] = MR_Q16_INT(2);
        m.m[5] = MR_Q16_INT(4);
        m.m[10] = MR_Q16(0.5);
        m.m[12] = MR_Q16_INT(1000);
        mr_mat4_normal_matrix(&m, n9);
        MR_CHECK(n9[0] == MR_Q16(0.5) && n9[4] == MR_Q16(0.25) && n9[8] == MR_Q16_INT(2));
        MR_CHECK(n9[1] == 0 && n9[2] == 0 && n9[3] == 0 && n9[5] == 0 && n9[6] == 0 && n9[7] == 0);
        /* singular: zero matrix */
        m.m[5] = 0;
        mr_mat4_normal_matrix(&m, n9);
        for (i = 0; i < 9; i++) MR_CHECK(n9[i] == 0);
        mr_mat4_identity(&m);
        m.m[4] = m.m[0]; m.m[5] = m.m[1]; m.m[6] = m.m[2]; /* equal columns */
        mr_mat4_normal_matrix(&m, n9);
        for (i = 0; i < 9; i++) MR_CHECK(n9[i] == 0);
        /* huge elements: no wrap */
        mr_mat4_identity(&m);
        m.m[0] = m.m[5] = m.m[10] = MR_Q16_INT(20000);
        m.m[4] = MR_Q16_INT(-20000);
        mr_mat4_normal_matrix(&m, n9);
        MR_CHECK(abs(n9[0] - 3) <= 1 && abs(n9[3] - 3) <= 1 && abs(n9[4] - 3) <= 1 && n9[1] == 0);
    }
}

/* saturation of scales and translations */
static void t_saturation(void)
{
    const mr_mat4 *m;
    reset();
    mr_scale(&ctx, MR_Q16_INT(10000), MR_Q16(0.0001), MR_Q16_INT(-10000));
    m = cur_mv();
    MR_CHECK(m->m[0] == MR_Q16_INT(10000) && m->m[5] == MR_Q16(0.0001) && m->m[10] == MR_Q16_INT(-10000));
    mr_scale(&ctx, MR_Q16_INT(10000), MR_Q16(0.0001), MR_Q16_INT(10000));
    MR_CHECK(m->m[0] == MR_Q16_MAX);
    MR_CHECK(m->m[5] == 0);           /* 1e-8 rounds to 0 */
    MR_CHECK(m->m[10] == MR_Q16_MIN); /* sign kept, no wrap */
    reset();
    mr_translate(&ctx, MR_Q16_INT(30000), MR_Q16_INT(-30000), 0);
    MR_CHECK(m->m[12] == MR_Q16_INT(30000) && m->m[13] == MR_Q16_INT(-30000));
    mr_translate(&ctx, MR_Q16_INT(30000), MR_Q16_INT(-30000), MR_Q16_INT(30000));
    MR_CHECK(m->m[12] == MR_Q16_MAX && m->m[13] == MR_Q16_MIN && m->m[14] == MR_Q16_INT(30000));
    reset();
    mr_scale(&ctx, MR_Q16_INT(10000), MR_Q16_INT(10000), MR_Q16_INT(10000));
    mr_translate(&ctx, MR_Q16_INT(30000), MR_Q16_INT(-30000), 5);
    MR_CHECK(m->m[12] == MR_Q16_MAX && m->m[13] == MR_Q16_MIN && m->m[14] == 50000);
    /* rotate a saturated matrix: stays finite and signed */
    mr_rotate(&ctx, MR_Q16_INT(45), 0, 0, MR_Q16_ONE);
    MR_CHECK(m->m[0] > 0 && m->m[1] > 0 && m->m[4] < 0);
    /* look_at with far-apart points: no wrap */
    reset();
    mr_look_at(&ctx, MR_Q16_INT(-30000), 0, 0, MR_Q16_INT(30000), 0, 0, 0, MR_Q16_ONE, 0);
    /* the Q30 unit forward vector (2^-30 relative) times 30000: <= 2 LSB */
    MR_CHECK(m->m[2] == -MR_Q16_ONE && abs(m->m[14] - MR_Q16_INT(-30000)) <= 2);
    reset();
    mr_look_at(&ctx, MR_Q16_INT(-30000), MR_Q16_INT(-30000), MR_Q16_INT(-30000),
               MR_Q16_INT(30000), MR_Q16_INT(30000), MR_Q16_INT(30000), 0, MR_Q16_ONE, 0);
    MR_CHECK(m->m[14] == MR_Q16_MIN); /* |eye| = 51962 saturates */
    MR_CHECK(get_error(&ctx) == MR_OK);
    /* extreme frustum values saturate */
    reset();
    mr_frustum(&ctx, 0, 1, 0, 1, MR_Q16_INT(30000), MR_Q16_INT(30001));
    MR_CHECK(m->m[0] == MR_Q16_MAX && m->m[14] == MR_Q16_MIN);
}

/* 10 random transforms composed (any rotation, translations +-10, scales
 * 0.7..1.4), vs the double composition. Each step rounds once per element
 * (0.5 LSB), and a later translation multiplies the accumulated error of
 * the 3x3 part by |t| (up to 17), so the stated tolerance is 128 LSB
 * (2e-3) absolute; the relative figure is printed as well. */
static void t_compose(void)
{
    double maxe = 0, maxrel = 0;
    int it, k, i;
    for (it = 0; it < 50000; it++) {
        dmat d;
        double big = 1.0, e;
        reset();
        dident(&d);
        for (k = 0; k < 10; k++) {
            int op = (int)(rnd64() % 3);
            if (op == 0) {
                mr_q16_t a = q16(urand(-180, 180));
                mr_q16_t x = q16(urand(-1, 1)), y = q16(urand(-1, 1)), z = q16(urand(-1, 1));
                mr_rotate(&ctx, a, x, y, z);
                drotate(&d, dq(a), dq(x), dq(y), dq(z));
            } else if (op == 1) {
                mr_q16_t x = q16(urand(-10, 10)), y = q16(urand(-10, 10)), z = q16(urand(-10, 10));
                mr_translate(&ctx, x, y, z);
                dtranslate(&d, dq(x), dq(y), dq(z));
            } else {
                mr_q16_t x = q16(urand(0.7, 1.4)), y = q16(urand(0.7, 1.4)), z = q16(urand(0.7, 1.4));
                mr_scale(&ctx, x, y, z);
                dscale(&d, dq(x), dq(y), dq(z));
            }
        }
        for (i = 0; i < 16; i++)
            if (fabs(d.m[i]) > big) big = fabs(d.m[i]);
        e = derr(cur_mv(), &d);
        if (e > maxe) maxe = e;
        if (e / big > maxrel) maxrel = e / big;
    }
    printf("  10 composed random transforms: max error %.2f LSB (%.2e; bound 128 LSB), "
           "%.2f LSB per unit of the largest element\n", maxe, maxe / 65536.0, maxrel);
    MR_CHECK(maxe <= 128.0);
}

/* ------------------------------------------------------------------ */
/* Clip coordinates: random points inside the view volume under random
 * projections and modelviews, vs double (the same Q16 arguments, the
 * modelview as stored, the Q16 object point).
 *
 * Error model (mr_internal.h): |clip - exact| <= 0.5 LSB + K * 2^-31 * T,
 * T = sum_jk |P[r][k]| |MV[k][j]| |obj[j]| (in LSB): P's elements and the
 * P * MV elements each keep 31 bits. Checked for every sample with K = 4.
 *
 * Window error in px for a 4096 x 4096 viewport (|ndc| * 2048). A Q16
 * clip coordinate at w = 1 (every ortho) carries up to 2^-17 of rounding,
 * which alone is 1/64 px at 4096, so the bound is that floor plus 1/128
 * px (in all below 1/32 px, half the 1/16 px sub-pixel step), asserted for the well-conditioned cases (|w| >= 1, modelview
 * translations up to +-1000); the others (huge translations against a
 * small view volume, a near plane at 0.01) are reported together with an
 * ideal two-step transform (eye = MV * obj rounded to Q16, clip = the exact
 * P * eye rounded to Q16), which they match: their error is the 32-bit
 * resolution of the eye position, not the matrix format. (The old Q16
 * projection misplaced x = 4000 under ortho(0, 4000) by 4 px.) */
typedef struct {
    int kind; /* 0 ortho, 1 frustum, 2 perspective */
    double a[6];
} proj_case;

static void set_proj(const proj_case *pc, dmat *dp, mr_q16_t q[6])
{
    int i;
    for (i = 0; i < 6; i++) q[i] = q16(pc->a[i]);
    mr_matrix_mode(&ctx, MR_PROJECTION);
    mr_load_identity(&ctx);
    if (pc->kind == 0) {
        mr_ortho(&ctx, q[0], q[1], q[2], q[3], q[4], q[5]);
        dortho(dp, dq(q[0]), dq(q[1]), dq(q[2]), dq(q[3]), dq(q[4]), dq(q[5]));
    } else if (pc->kind == 1) {
        mr_frustum(&ctx, q[0], q[1], q[2], q[3], q[4], q[5]);
        dfrustum(dp, dq(q[0]), dq(q[1]), dq(q[2]), dq(q[3]), dq(q[4]), dq(q[5]));
    } else {
        mr_perspective(&ctx, q[0], q[1], q[2], q[3]);
        dperspective(dp, dq(q[0]), dq(q[1]), dq(q[2]), dq(q[3]));
    }
    mr_matrix_mode(&ctx, MR_MODELVIEW);
}

/* a random eye-space point inside the volume of pc (q: its Q16 args) */
static void eye_inside(const proj_case *pc, const mr_q16_t q[6], double e[3])
{
    double x = urand(-1, 1), y = urand(-1, 1), z = urand(0, 1);
    if (pc->kind == 0) {
        e[0] = dq(q[0]) + (x + 1) / 2 * (dq(q[1]) - dq(q[0]));
        e[1] = dq(q[2]) + (y + 1) / 2 * (dq(q[3]) - dq(q[2]));
        e[2] = -(dq(q[4]) + z * (dq(q[5]) - dq(q[4])));
    } else {
        double n = pc->kind == 1 ? dq(q[4]) : dq(q[2]), f = pc->kind == 1 ? dq(q[5]) : dq(q[3]);
        double d = n + z * (f - n), l, r, b, t;
        if (pc->kind == 1) {
            l = dq(q[0]); r = dq(q[1]); b = dq(q[2]); t = dq(q[3]);
        } else {
            t = n * tan(dq(q[0]) * PI / 360.0); b = -t;
            r = t * dq(q[1]); l = -r;
        }
        e[0] = (l + (x + 1) / 2 * (r - l)) * d / n;
        e[1] = (b + (y + 1) / 2 * (t - b)) * d / n;
        e[2] = -d;
    }
}

static double g_model_max[3], g_z_max;
static int g_track_z; /* depth error tracked for the well-conditioned cases */
/* K of the error model per kind: P's elements keep 31 bits, but
 * perspective's cot(fovy/2) comes from the Q30 sine (2e-9 absolute, up to
 * 2^-26 relative at 8 degrees) */
static const double model_k[3] = { 4.0, 4.0, 64.0 };

/* n samples of pc with modelview kind mvk (0 identity, 1 random rotation
 * and translation up to +-tmax, 2 also a scale 0.5..2). Returns the max
 * window error in px; *two: that of the ideal two-step transform. */
static double clip_case(const proj_case *pc, int mvk, double tmax, int n, double *two)
{
    dmat dp, dmv;
    mr_q16_t q[6];
    mr_mat4 mv;
    double worst = 0, worst2 = 0;
    int it, i, r, k;
    reset();
    set_proj(pc, &dp, q);
    MR_CHECK(get_error(&ctx) == MR_OK);
    for (it = 0; it < n; it++) {
        double e[3], ob[4], ev[4], cr[4], c2[4];
        mr_q16_t obj[4], c[4], eq[4];
        if (it % 64 == 0) {
            mr_load_identity(&ctx);
            if (mvk >= 1) {
                mr_translate(&ctx, q16(urand(-tmax, tmax)), q16(urand(-tmax, tmax)), q16(urand(-tmax, tmax)));
                mr_rotate(&ctx, q16(urand(-180, 180)), q16(urand(-1, 1)), q16(urand(-1, 1)), q16(urand(-1, 1)));
            }
            if (mvk >= 2)
                mr_scale(&ctx, q16(urand(0.5, 2)), q16(urand(0.5, 2)), q16(urand(0.5, 2)));
            mr_matrix_update(&ctx);
            mv = getm(MR_MODELVIEW);
            dfrom(&dmv, &mv);
        }
        eye_inside(pc, q, e);
        {   /* obj = MV^-1 (e - t): the inverse is the transposed normal matrix */
            double inv[9], d3[3];
            int rr, cc;
            if (fabs(dnormal(&dmv, inv)) < 1e-9) continue;
            for (rr = 0; rr < 3; rr++) d3[rr] = e[rr] - dmv.m[12 + rr];
            for (rr = 0; rr < 3; rr++) {
                ob[rr] = 0;
                for (cc = 0; cc < 3; cc++) ob[rr] += inv[cc * 3 + rr] * d3[cc];
            }
        }
        if (fabs(ob[0]) > 32000 || fabs(ob[1]) > 32000 || fabs(ob[2]) > 32000) continue;
        for (i = 0; i < 3; i++) obj[i] = q16(ob[i]);
        obj[3] = MR_Q16_ONE;
        for (i = 0; i < 4; i++) ob[i] = dq(obj[i]);
        for (r = 0; r < 4; r++) {
            ev[r] = 0;
            for (i = 0; i < 4; i++) ev[r] += dmv.m[i * 4 + r] * ob[i];
        }
        for (r = 0; r < 4; r++) {
            cr[r] = 0;
            for (i = 0; i < 4; i++) cr[r] += dp.m[i * 4 + r] * ev[i];
        }
        if (cr[3] <= 0 || fabs(cr[0]) > 1.01 * cr[3] || fabs(cr[1]) > 1.01 * cr[3] ||
            fabs(cr[0]) > 32000 || fabs(cr[1]) > 32000 || fabs(cr[2]) > 32000 || cr[3] > 32000)
            continue; /* rounding of e / obj moved it out: skip */
        mr_matrix_clip(&ctx, obj, c);
        for (r = 0; r < 4; r++) {
            double t = 0, x;
            for (k = 0; k < 4; k++)
                for (i = 0; i < 4; i++) t += fabs(dp.m[k * 4 + r] * dmv.m[i * 4 + k] * ob[i]);
            x = (fabs((double)c[r] - cr[r] * 65536.0) - 0.5) / (t * 65536.0 / 2147483648.0 + 1e-300);
            if (x > g_model_max[pc->kind]) g_model_max[pc->kind] = x;
            MR_CHECKF(x <= model_k[pc->kind], "kind %d row %d: %d vs %.3f, T %.3g", pc->kind, r,
                      c[r], cr[r] * 65536.0, t);
        }
        /* the ideal two-step transform */
        mr_mat4_transform(&mv, obj, eq);
        for (r = 0; r < 4; r++) {
            c2[r] = 0;
            for (i = 0; i < 4; i++) c2[r] += dp.m[i * 4 + r] * dq(eq[i]);
            c2[r] = floor(c2[r] * 65536.0 + 0.5);
        }
        for (r = 0; r < 2; r++) {
            double px = fabs((double)c[r] / c[3] - cr[r] / cr[3]) * 2048.0;
            double px2 = c2[3] > 0 ? fabs(c2[r] / c2[3] - cr[r] / cr[3]) * 2048.0 : 1e9;
            if (px > worst) worst = px;
            if (px2 > worst2) worst2 = px2;
        }
        if (g_track_z && cr[3] >= 1.0) {
            double z = fabs((double)c[2] / c[3] - cr[2] / cr[3]) * 32767.5; /* z16 LSB */
            if (z > g_z_max) g_z_max = z;
        }
    }
    if (two) *two = worst2;
    return worst;
}

static void t_clip_precision(void)
{
    static const struct { const char *name; proj_case pc; int check; } fixed[] = {
        { "ortho(0,320,0,240)", { 0, { 0, 320, 0, 240, -1, 1 } }, 1 },
        { "ortho(0,320,240,0)", { 0, { 0, 320, 240, 0, -1, 1 } }, 1 },
        { "ortho(0,4000,0,3000)", { 0, { 0, 4000, 0, 3000, -1, 1 } }, 1 },
        { "ortho(0,4096,0,4096)", { 0, { 0, 4096, 0, 4096, -1, 1 } }, 1 },
        { "ortho(1000,1001,500,501)", { 0, { 1000, 1001, 500, 501, -1, 1 } }, 1 },
        { "ortho(1000,1003,-2000,-1997,10,1000)", { 0, { 1000, 1003, -2000, -1997, 10, 1000 } }, 1 },
        { "ortho(+-30000,+-0.01,+-30000)", { 0, { -30000, 30000, -0.01, 0.01, -30000, 30000 } }, 0 },
        { "frustum(+-1,+-0.75,1,100)", { 1, { -1, 1, -0.75, 0.75, 1, 100 } }, 1 },
        { "frustum(1000,1001,1000,1001,0.5,2)", { 1, { 1000, 1001, 1000, 1001, 0.5, 2 } }, 0 },
        { "perspective(60,4/3,100,1000)", { 2, { 60, 4.0 / 3.0, 100, 1000 } }, 1 },
        { "perspective(1,1,100,1000)", { 2, { 1, 1, 100, 1000 } }, 1 },
        { "perspective(45,1.6,1,10000)", { 2, { 45, 1.6, 1, 10000 } }, 1 },
        { "perspective(1,1.6,0.1,10000)", { 2, { 1, 1.6, 0.1, 10000 } }, 0 },
        { "perspective(170,1,0.01,100)", { 2, { 170, 1, 0.01, 100 } }, 0 },
    };
    const double bound = 1.0 / 64 + 1.0 / 128;
    double wmax = 0, wmax2 = 0;
    unsigned k;
    int it, mvk;
    g_model_max[0] = g_model_max[1] = g_model_max[2] = g_z_max = 0;
    for (k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
        double w[3], w2[3], big, big2;
        g_track_z = fixed[k].check;
        for (mvk = 0; mvk < 3; mvk++)
            w[mvk] = clip_case(&fixed[k].pc, mvk, mvk ? 1000 : 0, 4000, &w2[mvk]);
        g_track_z = 0;
        big = clip_case(&fixed[k].pc, 2, 32000, 4000, &big2);
        printf("  clip %-37s %.5f / %.5f / %.5f px (two-step %.5f); MV translations "
               "+-32000: %.5f px (two-step %.5f)%s\n", fixed[k].name, w[0], w[1], w[2],
               w2[1] > w2[2] ? w2[1] : w2[2], big, big2, fixed[k].check ? "" : " [reported]");
        if (fixed[k].check) {
            MR_CHECKF(w[0] < bound && w[1] < bound && w[2] < bound, "%s", fixed[k].name);
            for (mvk = 0; mvk < 3; mvk++) if (w[mvk] > wmax) wmax = w[mvk];
            for (mvk = 1; mvk < 3; mvk++) if (w2[mvk] > wmax2) wmax2 = w2[mvk];
        }
    }
    for (it = 0; it < 3000; it++) { /* random projections: the error model */
        proj_case pc;
        pc.kind = (int)(rnd64() % 3);
        if (pc.kind == 0) {
            double l = urand(-5000, 5000), b = urand(-5000, 5000), n = urand(-1000, 1000);
            pc.a[0] = l; pc.a[1] = l + pow(10.0, urand(-1, 3.7));
            pc.a[2] = b; pc.a[3] = b + pow(10.0, urand(-1, 3.7));
            pc.a[4] = n; pc.a[5] = n + pow(10.0, urand(-1, 3));
        } else if (pc.kind == 1) {
            double n = pow(10.0, urand(-2, 2)), l = urand(-2, 1) * n, b = urand(-2, 1) * n;
            pc.a[0] = l; pc.a[1] = l + urand(0.1, 2) * n;
            pc.a[2] = b; pc.a[3] = b + urand(0.1, 2) * n;
            pc.a[4] = n; pc.a[5] = n * pow(10.0, urand(0.3, 3));
            if (pc.a[5] > 30000) pc.a[5] = 30000;
        } else {
            double n = pow(10.0, urand(-2, 2));
            pc.a[0] = urand(1, 170); pc.a[1] = urand(0.25, 4);
            pc.a[2] = n; pc.a[3] = n * pow(10.0, urand(0.3, 3));
            if (pc.a[3] > 30000) pc.a[3] = 30000;
        }
        clip_case(&pc, (int)(rnd64() % 3), pow(10.0, urand(0, 4.5)), 64, NULL);
    }
    printf("  clip coordinates: max window error %.5f px at 4096 px over the checked cases (bound "
           "%.5f; the Q16 clip rounding floor at w = 1 is 1/64 = 0.01563; ideal two-step %.5f); "
           "error model K: ortho %.2f, frustum %.2f (bound 4), perspective %.2f (bound 64); "
           "depth error %.3f z16 LSB (checked cases, w >= 1)\n",
           wmax, bound, wmax2, g_model_max[0], g_model_max[1], g_model_max[2], g_z_max);
    MR_CHECK(g_z_max < 1.0);
}

/* Exact values: ortho(0, W, 0, H) maps pixel edges to exact window
 * coordinates; the old Q16 2/(r-l) put x = 320 at 320.3 px. */
static void t_clip_exact(void)
{
    static const int sizes[][2] = { { 320, 240 }, { 640, 480 }, { 4000, 3000 }, { 1000, 3 } };
    unsigned k;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int W = sizes[k][0], H = sizes[k][1], x, bad = 0;
        reset();
        mr_matrix_mode(&ctx, MR_PROJECTION);
        mr_ortho(&ctx, 0, MR_Q16_INT(W), 0, MR_Q16_INT(H), -MR_Q16_ONE, MR_Q16_ONE);
        mr_matrix_mode(&ctx, MR_MODELVIEW);
        mr_matrix_update(&ctx);
        for (x = 0; x <= W; x++) {
            mr_q16_t v[4] = { MR_Q16_INT(x), MR_Q16_INT(x % (H + 1)), 0, MR_Q16_ONE }, c[4];
            /* window x = (c0 + 1) * W / 2 in 1/16 px: must be x * 16 */
            int64_t wx, wy;
            mr_matrix_clip(&ctx, v, c);
            wx = (((int64_t)c[0] + c[3]) * W * 8 + c[3] / 2) / c[3];
            wy = (((int64_t)c[1] + c[3]) * H * 8 + c[3] / 2) / c[3];
            if (wx != (int64_t)x * 16 || wy != (int64_t)(x % (H + 1)) * 16 || c[3] != MR_Q16_ONE)
                bad++;
        }
        MR_CHECKF(bad == 0, "%dx%d: %d edges off the 1/16 px grid point", W, H, bad);
    }
}

/* ------------------------------------------------------------------ */
/* Through the pipeline: a pixel-aligned rectangle covers exactly its
 * pixels, at 320x240 and at 640x480 with doubled coordinates. */
typedef struct { int w, h; double x0, y0, x1, y1; } rect_job;

static void draw_rect(mr_ctx *c, void *user)
{
    const rect_job *j = (const rect_job *)user;
    mr_matrix_mode(c, MR_PROJECTION);
    mr_load_identity(c);
    mr_ortho(c, 0, MR_Q16_INT(j->w), 0, MR_Q16_INT(j->h), -MR_Q16_ONE, MR_Q16_ONE);
    mr_matrix_mode(c, MR_MODELVIEW);
    mr_load_identity(c);
    mr_color4(c, MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE, MR_Q16_ONE);
    mr_begin(c, MR_TRIANGLES);
    mr_vertex3(c, q16(j->x0), q16(j->y0), 0);
    mr_vertex3(c, q16(j->x1), q16(j->y0), 0);
    mr_vertex3(c, q16(j->x1), q16(j->y1), 0);
    mr_vertex3(c, q16(j->x0), q16(j->y0), 0);
    mr_vertex3(c, q16(j->x1), q16(j->y1), 0);
    mr_vertex3(c, q16(j->x0), q16(j->y1), 0);
    mr_end(c);
}

/* covered pixels must be exactly [x0, x1) x rows [h - y1, h - y0) (GL y up) */
static int rect_exact(const rect_job *j, mr_tu_img *out)
{
    static const uint8_t bg[3] = { 0, 0, 0 };
    mr_tu_img im = mr_tu_render(j->w, j->h, 16, 0, MR_FMT_RGB888, 0, NULL, draw_rect, (void *)j);
    int x, y, bad = 0, n = 0;
    if (im.err != 0 || im.gl_err != 0 || !im.canary_ok)
        bad = -1;
    for (y = 0; y < j->h && bad >= 0; y++)
        for (x = 0; x < j->w; x++) {
            int want = x >= (int)j->x0 && x < (int)j->x1 && y >= j->h - (int)j->y1 && y < j->h - (int)j->y0;
            int got = mr_tu_covered(&im, x, y, bg);
            n += got;
            if (got != want) bad++;
        }
    if (bad)
        fprintf(stderr, "  rect %dx%d [%g,%g)x[%g,%g): %d pixels wrong, %d covered\n",
                j->w, j->h, j->x0, j->x1, j->y0, j->y1, bad, n);
    if (out) *out = im;
    else mr_tu_free(&im);
    return bad == 0;
}

static void t_render_rect(void)
{
    const rect_job a = { 320, 240, 10, 20, 50, 40 };
    const rect_job b = { 640, 480, 20, 40, 100, 80 };
    const rect_job c = { 4000, 24, 2500, 3, 3990, 21 };   /* near x = 4000 */
    const rect_job d = { 320, 240, 0, 0, 320, 240 };      /* the whole frame */
    const rect_job e = { 320, 240, 319, 239, 320, 240 };  /* the last pixel */
    mr_tu_img ia, ib;
    int x, y, same = 1;
    MR_CHECK(rect_exact(&a, &ia));
    MR_CHECK(rect_exact(&b, &ib));
    for (y = 0; y < 480; y++) /* 640x480 = 320x240 scaled by 2 */
        for (x = 0; x < 640; x++)
            if (memcmp(&ib.rgb[((size_t)y * 640 + x) * 3], &ia.rgb[((size_t)(y / 2) * 320 + x / 2) * 3], 3) != 0)
                same = 0;
    MR_CHECK(same);
    mr_tu_free(&ia);
    mr_tu_free(&ib);
    MR_CHECK(rect_exact(&c, NULL));
    MR_CHECK(rect_exact(&d, NULL));
    MR_CHECK(rect_exact(&e, NULL));
}

int main(void)
{
    MR_RUN(t_init);
    MR_RUN(t_mul_transform);
    MR_RUN(t_calls);
    MR_RUN(t_perspective_edges);
    MR_RUN(t_stacks);
    MR_RUN(t_errors);
    MR_RUN(t_in_begin);
    MR_RUN(t_update);
    MR_RUN(t_normal_matrix);
    MR_RUN(t_saturation);
    MR_RUN(t_compose);
    MR_RUN(t_clip_precision);
    MR_RUN(t_clip_exact);
    MR_RUN(t_render_rect);
    return mr_test_end("test_matrix");
}
