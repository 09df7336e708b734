/*
 * mr_matrix.c - 4x4 matrices, the GL matrix stacks and the derived
 * matrices (MVP, normal matrix). Column-major m[col * 4 + row].
 *
 * The modelview stack is Q16: every element of a product accumulates its
 * 64-bit partial products exactly (high and low halves summed separately,
 * so four products of full-range Q16 values cannot wrap) and rounds once,
 * half up, saturated to the Q16 range. Rotation and look-at bases are
 * built and applied in Q30.
 *
 * The projection stack is mr_xmat4: every element has its own integer
 * 31-bit mantissa and exponent (no C float), because Q16 (or any one fixed format)
 * cannot hold projection elements: 2/(r-l) = 1/2000 for ortho(0, 4000) is
 * 0.1% off in Q16 (4 px at x = 4000), while 2fn/(n-f) = -222 and
 * (r+l)/(r-l) = -2001 need the integer range. ortho / frustum /
 * perspective compute each element from the Q16 arguments as one correctly
 * rounded 64-bit quotient (2^-31 relative); products of xmat4 operands sum
 * their exact 62-bit partial products aligned to the largest (2^-60 of it)
 * and round once. The clip transform uses P * MV in the same format
 * (ctx->mvp, mr_clipmat), so no eye-space rounding enters clip coordinates.
 */
#include "mr_internal.h"

/* GCC 12 at -Os (arm-none-eabi, riscv64-unknown-elf) reports
 * -Wmaybe-uninitialized for matrices filled element by element by
 * xf_set_s() and then passed as const pointers; every element is written
 * (loops of 16), so the warning is a false positive. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/* ---------------------------------------------------------------- */
/* helpers                                                            */
/* ---------------------------------------------------------------- */

/* sum a[i * sa] * b[i * sb] over i < n (n <= 4), Q16, one rounding.
 * Where products are 32-bit only (each 64-bit one ~20 instructions) a
 * factor 0 skips its term (0 in both sums): the matrices are mostly
 * zeros. */
static int32_t mr_dot_q16(const int32_t *a, int sa, const int32_t *b, int sb, int n)
{
    int64_t hi = 0, lo = 0;
    int i;
    for (i = 0; i < n; i++) {
#if MR_MUL32_ONLY
        if (a[i * sa] == 0 || b[i * sb] == 0)
            continue;
#endif
        int64_t p = mr_smul64(a[i * sa], b[i * sb]);
        hi += p >> 16;      /* |p >> 16| < 2^46 */
        lo += p & 0xFFFF;
    }
    return mr_sat32(hi + ((lo + 0x8000) >> 16));
}

/* round(un / ud) with sign, half away from zero, saturated (ud != 0). */
static int32_t mr_ratio_u(uint64_t un, uint64_t ud, int neg)
{
    uint64_t q = un / ud, r = un % ud;
    if (r >= ud - r) /* r >= ud / 2, without overflow */
        q++;
    if (neg)
        return q >= 0x80000000u ? INT32_MIN : -(int32_t)q;
    return q > 0x7FFFFFFFu ? INT32_MAX : (int32_t)q;
}

/* round(num / den), half away from zero, saturated (den != 0). */
static int32_t mr_ratio(int64_t num, int64_t den)
{
    return mr_ratio_u(num < 0 ? 0u - (uint64_t)num : (uint64_t)num,
                      den < 0 ? 0u - (uint64_t)den : (uint64_t)den,
                      (num < 0) != (den < 0));
}

/* floor(n * 2^k / d) for d < 2^63, saturated at 2^63 - 1; rounded to
 * nearest (half up). Bit-serial long division. */
static uint64_t mr_udiv_shl(uint64_t n, uint64_t d, int k)
{
    uint64_t q = n / d, r = n % d;
    int i;
    for (i = 0; i < k; i++) {
        if (q >> 62)
            return INT64_MAX;
        q <<= 1;
        r <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1;
        }
    }
    if ((r << 1) >= d)
        q++;
    return q;
}

static int64_t mr_rshift_round(int64_t v, int s)
{
    return s <= 0 ? v : (v + ((int64_t)1 << (s - 1))) >> s;
}

/* Normalizes v (any int64 components) to a Q30 unit vector; a zero
 * vector gives zero. Returns 0 for a zero vector. */
static int mr_normalize3_q30(const int64_t v[3], int32_t out[3])
{
    int64_t w[3];
    uint64_t m = 0, len2 = 0;
    int i, sh, pre = 0;
    mr_q30_t r;
    for (i = 0; i < 3; i++) {
        uint64_t a = v[i] < 0 ? 0u - (uint64_t)v[i] : (uint64_t)v[i];
        if (a > m)
            m = a;
    }
    if (m == 0) {
        out[0] = out[1] = out[2] = 0;
        return 0;
    }
    while ((m >> pre) >= ((uint64_t)1 << 31))
        pre++;
    for (i = 0; i < 3; i++) {
        w[i] = mr_rshift_round(v[i], pre);
        len2 += (uint64_t)(w[i] * w[i]);
    }
    r = mr_rsqrt64(len2, &sh); /* 1/|w| = r * 2^(sh - 30) */
    for (i = 0; i < 3; i++) {
        int64_t p = w[i] * r;    /* |p| < 2^61 */
        int64_t q = sh < 0 ? mr_rshift_round(p, -sh) : p * ((int64_t)1 << sh);
        out[i] = mr_sat32(q);
    }
    return 1;
}

/* m = m * R for a 3x3 rotation/basis R[row][col] in Q30 (fourth row and
 * column of R are those of the identity). */
/* R as the const basis the two functions below take (C99 converts
 * int32_t (*)[3] to const int32_t (*)[3] only by a cast) */
#define MR_CONST_BASIS(R) ((const int32_t(*)[3])(R))

static void mr_mul_basis_q30(mr_mat4 *m, const int32_t R[3][3])
{
    int row, col, k;
    for (row = 0; row < 4; row++) {
        int64_t acc[3];
        for (col = 0; col < 3; col++) {
            int64_t hi = 0, lo = 0;
            for (k = 0; k < 3; k++) {
                int64_t p = mr_smul64(m->m[k * 4 + row], R[k][col]);
                hi += p >> 30;
                lo += p & 0x3FFFFFFF;
            }
            acc[col] = hi + ((lo + (1 << 29)) >> 30);
        }
        for (col = 0; col < 3; col++)
            m->m[col * 4 + row] = mr_sat32(acc[col]);
    }
}

/* ---------------------------------------------------------------- */
/* per-element integer mantissa and exponent (mr_xmat4): value = m * 2^-e, |m| in [2^30, 2^31) */
/* ---------------------------------------------------------------- */
#define MR_XF_EMIN (-128)
#define MR_XF_EMAX 127

static int mr_bitlen64(uint64_t v)
{
    int n = 0;
    if (v >> 32) { v >>= 32; n += 32; }
    if (v >> 16) { v >>= 16; n += 16; }
    if (v >> 8) { v >>= 8; n += 8; }
    while (v) { v >>= 1; n++; }
    return n;
}

/* element i = (neg ? -mag : mag) * 2^-e, rounded to 31 bits (half away
 * from zero). Below 2^-97: zero; beyond 2^158: saturated. */
static void xf_set(mr_xmat4 *x, int i, uint64_t mag, int neg, int e)
{
    int len, s;
    if (mag == 0) {
        x->m[i] = 0;
        x->e[i] = 0;
        return;
    }
    len = mr_bitlen64(mag);
    if (len > 31) {
        s = len - 31;
        mag = (mag >> s) + ((mag >> (s - 1)) & 1u);
        e -= s;
        if (mag >> 31) {
            mag >>= 1;
            e--;
        }
    } else {
        s = 31 - len;
        mag <<= s;
        e += s;
    }
    if (e > MR_XF_EMAX) {
        x->m[i] = 0;
        x->e[i] = 0;
        return;
    }
    if (e < MR_XF_EMIN) {
        mag = 0x7FFFFFFFu;
        e = MR_XF_EMIN;
    }
    x->m[i] = neg ? -(int32_t)mag : (int32_t)mag;
    x->e[i] = (int8_t)e;
}

static void xf_set_s(mr_xmat4 *x, int i, int64_t v, int e)
{
    xf_set(x, i, v < 0 ? 0u - (uint64_t)v : (uint64_t)v, v < 0, e);
}

/* element i = +-(n / d) * 2^-e, correctly rounded (d != 0): the quotient
 * is formed with 2 guard bits and a sticky bit, then rounded by xf_set. */
static void xf_ratio_u(mr_xmat4 *x, int i, uint64_t n, uint64_t d, int neg, int e)
{
    int k, j;
    uint64_t q, r;
    if (n == 0 || d == 0) {
        xf_set(x, i, 0, 0, 0);
        return;
    }
    k = 33 - (mr_bitlen64(n) - mr_bitlen64(d)); /* q in (2^32, 2^34) */
    q = n / d;
    r = n % d;
    if (k >= 0) {
        for (j = 0; j < k; j++) {
            if (r >= d - r) { /* 2r >= d, without overflow */
                q = (q << 1) | 1u;
                r -= d - r;
            } else {
                q <<= 1;
                r <<= 1;
            }
        }
        q |= r != 0;
    } else {
        uint64_t lost = q & (((uint64_t)1 << -k) - 1u);
        q = (q >> -k) | (r != 0 || lost != 0);
    }
    xf_set(x, i, q, neg, e + k);
}

/* element i = num / den * 2^-e, signed */
static void xf_ratio(mr_xmat4 *x, int i, int64_t num, int64_t den, int e)
{
    xf_ratio_u(x, i, num < 0 ? 0u - (uint64_t)num : (uint64_t)num,
               den < 0 ? 0u - (uint64_t)den : (uint64_t)den, (num < 0) != (den < 0), e);
}

static void xmat_zero(mr_xmat4 *x)
{
    int i;
    for (i = 0; i < 16; i++) {
        x->m[i] = 0;
        x->e[i] = 0;
    }
}

static void xmat_identity(mr_xmat4 *x)
{
    int i;
    xmat_zero(x);
    for (i = 0; i < 16; i += 5)
        xf_set(x, i, 1, 0, 0);
}

/* exact: |q| <= 2^31 has at most 31 significant bits */
static void xmat_from_q16(mr_xmat4 *x, const mr_q16_t q[16])
{
    int i;
    for (i = 0; i < 16; i++)
        xf_set_s(x, i, q[i], 16);
}

/* one element to Q16, rounded half up, saturated */
static mr_q16_t xf_to_q16(int32_t m, int e)
{
    int s = e - 16;
    if (m == 0 || s >= 32)
        return 0; /* |m| * 2^-32 < 1/2 */
    if (s > 0)
        return (mr_q16_t)(((int64_t)m + ((int64_t)1 << (s - 1))) >> s);
    if (s == 0)
        return m;
    return m > 0 ? MR_Q16_MAX : MR_Q16_MIN; /* |m| * 2 >= 2^31 */
}

static void xmat_to_q16(const mr_xmat4 *x, mr_q16_t q[16])
{
    int i;
    for (i = 0; i < 16; i++)
        q[i] = xf_to_q16(x->m[i], x->e[i]);
}

/* out = a * b (out may alias neither). Each element sums the exact
 * partial products (< 2^62) aligned to the largest one, with 2 bits of
 * headroom (error <= 2^-60 of the largest), then rounds once to 31 bits. */
static void xmat_mul(mr_xmat4 *out, const mr_xmat4 *a, const mr_xmat4 *b)
{
    int row, col, k;
    for (col = 0; col < 4; col++)
        for (row = 0; row < 4; row++) {
            int64_t p[4], sum = 0;
            int ex[4], emin = 1000;
            for (k = 0; k < 4; k++) {
                int32_t am = a->m[k * 4 + row], bm = b->m[col * 4 + k];
                p[k] = mr_smul64(am, bm);
                ex[k] = a->e[k * 4 + row] + b->e[col * 4 + k];
                if (p[k] != 0 && ex[k] < emin)
                    emin = ex[k];
            }
            if (emin == 1000) {
                out->m[col * 4 + row] = 0;
                out->e[col * 4 + row] = 0;
                continue;
            }
            for (k = 0; k < 4; k++) {
                int sh = ex[k] - emin + 2;
                if (p[k] != 0 && sh < 62)
                    sum += mr_rshift_round(p[k], sh);
            }
            xf_set_s(out, col * 4 + row, sum, emin - 2);
        }
}

/* The prepared clip matrix of x (see mr_clipmat). Row r accumulates at
 * 2^-(emin_r - 2) LSB of Q16, emin_r the smallest exponent of the row:
 * every term is shifted right by >= 2, so |term| < 2^60 and four cannot
 * wrap; terms shifted by 62 or more (< 2^-60 of the largest) are dropped.
 * A row whose elements are all below 2^-33 is zero (< 1/4 LSB for any
 * Q16 input). */
static void clipmat_from(mr_clipmat *c, const mr_xmat4 *x)
{
    int r, j;
    for (r = 0; r < 4; r++) {
        int emin = 1000, f;
        for (j = 0; j < 4; j++)
            if (x->m[j * 4 + r] != 0 && x->e[j * 4 + r] < emin)
                emin = x->e[j * 4 + r];
        f = emin - 2;
        if (emin == 1000 || f > 62)
            f = 0;
        c->f[r] = (int8_t)f;
        for (j = 0; j < 4; j++) {
            int i = j * 4 + r, sh = x->e[i] - emin + 2;
            if (x->m[i] == 0 || emin == 1000 || emin - 2 > 62 || sh >= 62) {
                c->m[i] = 0;
                c->sh[i] = 0;
            } else {
                c->m[i] = x->m[i];
                c->sh[i] = (uint8_t)sh;
            }
        }
    }
}

/* ---------------------------------------------------------------- */
/* mr_internal.h matrix routines                                      */
/* ---------------------------------------------------------------- */

void mr_mat4_identity(mr_mat4 *m)
{
    int i;
    for (i = 0; i < 16; i++)
        m->m[i] = 0;
    for (i = 0; i < 16; i += 5)
        m->m[i] = MR_Q16_ONE;
}

void mr_mat4_mul(mr_mat4 *out, const mr_mat4 *a, const mr_mat4 *b)
{
    int row, col;
    for (col = 0; col < 4; col++)
        for (row = 0; row < 4; row++)
            out->m[col * 4 + row] = mr_dot_q16(&a->m[row], 4, &b->m[col * 4], 1, 4);
}

void mr_mat4_transform(const mr_mat4 *m, const mr_q16_t v[4], mr_q16_t out[4])
{
    mr_q16_t t[4];
    int row;
    for (row = 0; row < 4; row++)
        t[row] = mr_dot_q16(&m->m[row], 4, v, 1, 4);
    for (row = 0; row < 4; row++)
        out[row] = t[row];
}

void mr_mat3_transform(const mr_q16_t m9[9], const mr_q16_t v[3], mr_q16_t out[3])
{
    mr_q16_t t[3];
    int row;
    for (row = 0; row < 3; row++)
        t[row] = mr_dot_q16(&m9[row * 3], 1, v, 1, 3);
    for (row = 0; row < 3; row++)
        out[row] = t[row];
}

/* Inverse transpose = cofactor matrix / determinant. The inputs are
 * pre-shifted below 2^30 (exact unless an element is >= 16384.0), the
 * cofactors (Q32) are exact in int64 and are then reduced below 2^30 for
 * the determinant and the final divisions. */
void mr_mat4_normal_matrix(const mr_mat4 *m, mr_q16_t m9[9])
{
    int64_t a[3][3], c[3][3], det;
    uint64_t amax = 0, cmax = 0;
    int r, k, s = 0, t = 0;
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++) {
            int32_t v = m->m[k * 4 + r];
            uint64_t av = v < 0 ? 0u - (uint64_t)(int64_t)v : (uint64_t)v;
            if (av > amax)
                amax = av;
        }
    while ((amax >> s) >= ((uint64_t)1 << 30))
        s++;
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++)
            a[r][k] = mr_rshift_round(m->m[k * 4 + r], s);
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++) {
            static const uint8_t nx[5] = { 1, 2, 0, 1, 2 }; /* (i + 1) % 3 */
            int r1 = nx[r], r2 = nx[r + 1], k1 = nx[k], k2 = nx[k + 1];
            /* cyclic indices give the signed cofactor directly */
            int64_t v = a[r1][k1] * a[r2][k2] - a[r1][k2] * a[r2][k1];
            uint64_t av = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
            c[r][k] = v;
            if (av > cmax)
                cmax = av;
        }
    while ((cmax >> t) >= ((uint64_t)1 << 30))
        t++;
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++)
            c[r][k] = mr_rshift_round(c[r][k], t);
    det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
    if (det == 0) {
        for (r = 0; r < 9; r++)
            m9[r] = 0;
        return;
    }
    /* N = C / det; in Q16: c * 2^(32 - s) / det (see the scales above) */
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++)
            m9[r * 3 + k] = mr_ratio(c[r][k] * ((int64_t)1 << (32 - s)), det);
}

void mr_matrix_update(mr_ctx *ctx)
{
    const mr_state *st = &ctx->st;
    if (ctx->derived_dirty & MR_DIRTY_MVP) {
        mr_xmat4 mv, mvp;
        xmat_from_q16(&mv, st->modelview[st->mv_top].m);
        xmat_mul(&mvp, &st->projection[st->proj_top], &mv);
        clipmat_from(&ctx->mvp, &mvp);
    }
    if (ctx->derived_dirty & MR_DIRTY_NMAT)
        mr_mat4_normal_matrix(&st->modelview[st->mv_top], ctx->nmat);
    ctx->derived_dirty &= (uint8_t)~(MR_DIRTY_MVP | MR_DIRTY_NMAT);
}

/* |m| < 2^31, |v| <= 2^31, shifts >= 2: each term < 2^60, the sum of four
 * < 2^62, plus half an output LSB (<= 2^61): no wrap. */
void mr_matrix_clip(const mr_ctx *ctx, const mr_q16_t obj[4], mr_q16_t clip[4])
{
    const mr_clipmat *c = &ctx->mvp;
    mr_q16_t t[4];
    int r;
    const int32_t o0 = obj[0], o1 = obj[1], o2 = obj[2], o3 = obj[3];
    for (r = 0; r < 4; r++) {
        /* a dropped element has m = 0 and sh = 0 (clipmat_from): its term
         * is 0 without a test (with one where products are calls of ~20
         * instructions: MR_MUL32_ONLY) */
#if MR_MUL32_ONLY
        int64_t acc = 0;
        if (c->m[r] != 0)
            acc += mr_smul64(c->m[r], o0) >> c->sh[r];
        if (c->m[4 + r] != 0)
            acc += mr_smul64(c->m[4 + r], o1) >> c->sh[4 + r];
        if (c->m[8 + r] != 0)
            acc += mr_smul64(c->m[8 + r], o2) >> c->sh[8 + r];
        if (c->m[12 + r] != 0)
            acc += mr_smul64(c->m[12 + r], o3) >> c->sh[12 + r];
#else
        int64_t acc = (mr_smul64(c->m[r], o0) >> c->sh[r]) +
                      (mr_smul64(c->m[4 + r], o1) >> c->sh[4 + r]) +
                      (mr_smul64(c->m[8 + r], o2) >> c->sh[8 + r]) +
                      (mr_smul64(c->m[12 + r], o3) >> c->sh[12 + r]);
#endif
        int f = c->f[r];
        if (f > 0)
            t[r] = mr_sat32((acc + ((int64_t)1 << (f - 1))) >> f);
        else if (f == 0)
            t[r] = mr_sat32(acc);
        else if (acc == 0)
            t[r] = 0;
        else if (f < -31 || acc >= ((int64_t)1 << (31 + f)) || acc < -((int64_t)1 << (31 + f)))
            t[r] = acc > 0 ? MR_Q16_MAX : MR_Q16_MIN;
        else
            t[r] = (mr_q16_t)(acc * ((int64_t)1 << -f));
    }
    for (r = 0; r < 4; r++)
        clip[r] = t[r];
}

int mr_matrix_clip_prep(const mr_ctx *ctx, mr_clipprep *xp)
{
    const mr_clipmat *c = &ctx->mvp;
    for (int r = 0; r < 4; r++) {
        int f = c->f[r];
        if (f < 0)
            return 0;
        for (int j = 0; j < 3; j++) {
            xp->m[r][j] = c->m[j * 4 + r];
            xp->sh[r][j] = c->sh[j * 4 + r];
        }
        xp->f[r] = (uint8_t)f;
        /* the w term of mr_matrix_clip with w = 2^16, and f > 0's
         * half-LSB bias (f <= 62) */
        xp->k[r] = (mr_smul64(c->m[12 + r], MR_Q16_ONE) >> c->sh[12 + r]) +
                   (f > 0 ? (int64_t)1 << (f - 1) : 0);
    }
    return 1;
}

void mr_matrix_init(mr_state *st)
{
    int i;
    for (i = 0; i < MR_MODELVIEW_DEPTH; i++)
        mr_mat4_identity(&st->modelview[i]);
    for (i = 0; i < MR_PROJECTION_DEPTH; i++)
        xmat_identity(&st->projection[i]);
    st->mv_top = 0;
    st->proj_top = 0;
    st->matrix_mode = MR_MODELVIEW;
}

/* ---------------------------------------------------------------- */
/* public API                                                         */
/* ---------------------------------------------------------------- */

/* 0 (error recorded) inside begin/end */
static int mr_ok(mr_ctx *ctx)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return 0;
    }
    return 1;
}

/* The current projection matrix, or NULL in modelview mode. */
static mr_xmat4 *mr_cur_proj(mr_ctx *ctx)
{
    if (ctx->st.matrix_mode == MR_PROJECTION)
        return &ctx->st.projection[ctx->st.proj_top];
    return 0;
}

static mr_mat4 *mr_cur_mv(mr_ctx *ctx)
{
    return &ctx->st.modelview[ctx->st.mv_top];
}

static void mr_changed(mr_ctx *ctx)
{
    if (ctx->st.matrix_mode == MR_PROJECTION)
        ctx->derived_dirty |= MR_DIRTY_MVP;
    else
        ctx->derived_dirty |= MR_DIRTY_MVP | MR_DIRTY_NMAT;
}

/* modelview = modelview * b */
static void mr_post_mul(mr_ctx *ctx, mr_mat4 *cur, const mr_mat4 *b)
{
    mr_mat4 t;
    mr_mat4_mul(&t, cur, b);
    *cur = t;
    mr_changed(ctx);
}

/* projection = projection * o */
static void mr_proj_mul(mr_ctx *ctx, mr_xmat4 *cur, const mr_xmat4 *o)
{
    mr_xmat4 t;
    xmat_mul(&t, cur, o);
    *cur = t;
    mr_changed(ctx);
}

/* current = current * o for an operand built as an mr_xmat4 (ortho,
 * frustum, perspective): the modelview gets o rounded to Q16. */
static void mr_apply_x(mr_ctx *ctx, const mr_xmat4 *o)
{
    mr_xmat4 *p = mr_cur_proj(ctx);
    if (p) {
        mr_proj_mul(ctx, p, o);
    } else {
        mr_mat4 q;
        xmat_to_q16(o, q.m);
        mr_post_mul(ctx, mr_cur_mv(ctx), &q);
    }
}

/* projection = projection * [R t; 0 1] with R[row][col] Q30 and the
 * translation t = tv * 2^-te (NULL: zero) */
static void mr_proj_basis(mr_ctx *ctx, mr_xmat4 *p, const int32_t R[3][3],
                          const int64_t *tv, int te)
{
    mr_xmat4 o;
    int r, k;
    xmat_identity(&o);
    for (r = 0; r < 3; r++) {
        for (k = 0; k < 3; k++)
            xf_set_s(&o, k * 4 + r, R[r][k], 30);
        if (tv)
            xf_set_s(&o, 12 + r, tv[r], te);
    }
    mr_proj_mul(ctx, p, &o);
}

void mr_matrix_mode(mr_ctx *ctx, int mode)
{
    if (!mr_ok(ctx))
        return;
    if (mode != MR_MODELVIEW && mode != MR_PROJECTION) {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    ctx->st.matrix_mode = (uint8_t)mode;
}

void mr_load_identity(mr_ctx *ctx)
{
    mr_xmat4 *p;
    if (!mr_ok(ctx))
        return;
    p = mr_cur_proj(ctx);
    if (p)
        xmat_identity(p);
    else
        mr_mat4_identity(mr_cur_mv(ctx));
    mr_changed(ctx);
}

void mr_load_matrix(mr_ctx *ctx, const mr_q16_t m[16])
{
    mr_xmat4 *p;
    int i;
    if (!mr_ok(ctx))
        return;
    p = mr_cur_proj(ctx);
    if (p) {
        xmat_from_q16(p, m);
    } else {
        mr_mat4 *cur = mr_cur_mv(ctx);
        for (i = 0; i < 16; i++)
            cur->m[i] = m[i];
    }
    mr_changed(ctx);
}

void mr_mult_matrix(mr_ctx *ctx, const mr_q16_t m[16])
{
    mr_xmat4 *p;
    int i;
    if (!mr_ok(ctx))
        return;
    p = mr_cur_proj(ctx);
    if (p) {
        mr_xmat4 o;
        xmat_from_q16(&o, m);
        mr_proj_mul(ctx, p, &o);
    } else {
        mr_mat4 b;
        for (i = 0; i < 16; i++)
            b.m[i] = m[i];
        mr_post_mul(ctx, mr_cur_mv(ctx), &b);
    }
}

void mr_push_matrix(mr_ctx *ctx)
{
    mr_state *st = &ctx->st;
    if (!mr_ok(ctx))
        return;
    if (st->matrix_mode == MR_PROJECTION) {
        if (st->proj_top + 1 >= MR_PROJECTION_DEPTH) {
            mr_set_error(ctx, MR_E_STACK_OVERFLOW);
            return;
        }
        st->projection[st->proj_top + 1] = st->projection[st->proj_top];
        st->proj_top++;
    } else {
        if (st->mv_top + 1 >= MR_MODELVIEW_DEPTH) {
            mr_set_error(ctx, MR_E_STACK_OVERFLOW);
            return;
        }
        st->modelview[st->mv_top + 1] = st->modelview[st->mv_top];
        st->mv_top++;
    }
}

void mr_pop_matrix(mr_ctx *ctx)
{
    mr_state *st = &ctx->st;
    if (!mr_ok(ctx))
        return;
    if (st->matrix_mode == MR_PROJECTION) {
        if (st->proj_top == 0) {
            mr_set_error(ctx, MR_E_STACK_UNDERFLOW);
            return;
        }
        st->proj_top--;
    } else {
        if (st->mv_top == 0) {
            mr_set_error(ctx, MR_E_STACK_UNDERFLOW);
            return;
        }
        st->mv_top--;
    }
    mr_changed(ctx);
}

void mr_translate(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z)
{
    const mr_q16_t v[4] = { x, y, z, MR_Q16_ONE };
    mr_xmat4 *p;
    mr_mat4 *cur;
    int row;
    if (!mr_ok(ctx))
        return;
    p = mr_cur_proj(ctx);
    if (p) {
        mr_xmat4 o;
        xmat_identity(&o);
        for (row = 0; row < 3; row++)
            xf_set_s(&o, 12 + row, v[row], 16);
        mr_proj_mul(ctx, p, &o);
        return;
    }
    cur = mr_cur_mv(ctx);
    /* column 3 = M * (x, y, z, 1) */
    for (row = 0; row < 4; row++)
        cur->m[12 + row] = mr_dot_q16(&cur->m[row], 4, v, 1, 4);
    mr_changed(ctx);
}

void mr_scale(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z)
{
    const mr_q16_t s[3] = { x, y, z };
    mr_xmat4 *p;
    mr_mat4 *cur;
    int col, row;
    if (!mr_ok(ctx))
        return;
    p = mr_cur_proj(ctx);
    if (p) {
        mr_xmat4 o;
        xmat_identity(&o);
        for (col = 0; col < 3; col++)
            xf_set_s(&o, col * 5, s[col], 16);
        mr_proj_mul(ctx, p, &o);
        return;
    }
    cur = mr_cur_mv(ctx);
    for (col = 0; col < 3; col++)
        for (row = 0; row < 4; row++)
            cur->m[col * 4 + row] = mr_mul_q16(cur->m[col * 4 + row], s[col]);
    mr_changed(ctx);
}

void mr_rotate(mr_ctx *ctx, mr_q16_t deg, mr_q16_t x, mr_q16_t y, mr_q16_t z)
{
    const int64_t axis[3] = { x, y, z };
    int32_t u[3], R[3][3];
    int64_t c, s, omc, xy, yz, zx, xs, ys, zs;
    mr_xmat4 *p;
    if (!mr_ok(ctx))
        return;
    if (!mr_normalize3_q30(axis, u))
        return; /* zero axis: no-op (as Mesa) */
    c = mr_cos_deg_q30(deg);
    s = mr_sin_deg_q30(deg);
    omc = MR_Q30_ONE - c; /* 0..2, kept in int64 */
#define MR_M30(a, b) (((int64_t)(a) * (b) + (1 << 29)) >> 30)
    xy = MR_M30(u[0], u[1]);
    yz = MR_M30(u[1], u[2]);
    zx = MR_M30(u[2], u[0]);
    xs = MR_M30(u[0], s);
    ys = MR_M30(u[1], s);
    zs = MR_M30(u[2], s);
    R[0][0] = mr_sat32(MR_M30(MR_M30(u[0], u[0]), omc) + c);
    R[0][1] = mr_sat32(MR_M30(xy, omc) - zs);
    R[0][2] = mr_sat32(MR_M30(zx, omc) + ys);
    R[1][0] = mr_sat32(MR_M30(xy, omc) + zs);
    R[1][1] = mr_sat32(MR_M30(MR_M30(u[1], u[1]), omc) + c);
    R[1][2] = mr_sat32(MR_M30(yz, omc) - xs);
    R[2][0] = mr_sat32(MR_M30(zx, omc) - ys);
    R[2][1] = mr_sat32(MR_M30(yz, omc) + xs);
    R[2][2] = mr_sat32(MR_M30(MR_M30(u[2], u[2]), omc) + c);
#undef MR_M30
    p = mr_cur_proj(ctx);
    if (p) {
        mr_proj_basis(ctx, p, MR_CONST_BASIS(R), 0, 0);
        return;
    }
    mr_mul_basis_q30(mr_cur_mv(ctx), MR_CONST_BASIS(R));
    mr_changed(ctx);
}

void mr_frustum(mr_ctx *ctx, mr_q16_t l, mr_q16_t r, mr_q16_t b, mr_q16_t t,
                mr_q16_t n, mr_q16_t f)
{
    int64_t rl = (int64_t)r - l, tb = (int64_t)t - b, nf = (int64_t)n - f;
    mr_xmat4 o;
    if (!mr_ok(ctx))
        return;
    if (n <= 0 || f <= 0 || rl == 0 || tb == 0 || nf == 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    /* the Q16 scale cancels in every ratio but 2fn / (n - f) */
    xmat_zero(&o);
    xf_ratio(&o, 0, (int64_t)n * 2, rl, 0);
    xf_ratio(&o, 5, (int64_t)n * 2, tb, 0);
    xf_ratio(&o, 8, (int64_t)r + l, rl, 0);
    xf_ratio(&o, 9, (int64_t)t + b, tb, 0);
    xf_ratio(&o, 10, (int64_t)f + n, nf, 0);
    xf_set_s(&o, 11, -1, 0);
    /* 2fn / (n - f) = 2 F N / (N - F) * 2^-16; 2FN < 2^63, unsigned */
    xf_ratio_u(&o, 14, 2u * (uint64_t)f * (uint64_t)n,
               (uint64_t)(nf < 0 ? -nf : nf), nf < 0, 16);
    mr_apply_x(ctx, &o);
}

void mr_ortho(mr_ctx *ctx, mr_q16_t l, mr_q16_t r, mr_q16_t b, mr_q16_t t,
              mr_q16_t n, mr_q16_t f)
{
    int64_t rl = (int64_t)r - l, tb = (int64_t)t - b, fn = (int64_t)f - n;
    mr_xmat4 o;
    if (!mr_ok(ctx))
        return;
    if (rl == 0 || tb == 0 || fn == 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    xmat_zero(&o);
    xf_ratio(&o, 0, (int64_t)1 << 17, rl, 0); /* 2 / (r - l) = 2^17 / (R - L) */
    xf_ratio(&o, 5, (int64_t)1 << 17, tb, 0);
    xf_ratio(&o, 10, -((int64_t)1 << 17), fn, 0);
    xf_ratio(&o, 12, -((int64_t)r + l), rl, 0);
    xf_ratio(&o, 13, -((int64_t)t + b), tb, 0);
    xf_ratio(&o, 14, -((int64_t)f + n), fn, 0);
    xf_set_s(&o, 15, 1, 0);
    mr_apply_x(ctx, &o);
}

/* gluPerspective. cot(fovy/2) is kept in Q40: below 8 degrees from its
 * series in h = fovy/2, else from the Q30 sin and cos of fovy (fovy/2 is not
 * always a Q16 angle) as (1 + cos) / sin up to 90 degrees and
 * sin / (1 - cos) above, so no quotient of two small values is formed.
 * Then divided by the aspect with one rounding. Invalid: fovy outside (0, 180),
 * aspect <= 0, n <= 0, f <= 0, n == f. */
void mr_perspective(mr_ctx *ctx, mr_q16_t fovy_deg, mr_q16_t aspect,
                    mr_q16_t n, mr_q16_t f)
{
    int64_t nf = (int64_t)n - f;
    uint64_t cot40, s, c;
    int32_t s30, c30;
    mr_xmat4 o;
    if (!mr_ok(ctx))
        return;
    if (fovy_deg <= 0 || fovy_deg >= MR_Q16_INT(180) || aspect <= 0 ||
        n <= 0 || f <= 0 || nf == 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    /* cot(fovy / 2) = (1 + cos fovy) / sin fovy = sin fovy / (1 - cos fovy) */
    s30 = mr_sin_deg_q30(fovy_deg);
    c30 = mr_cos_deg_q30(fovy_deg);
    if (s30 <= 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    if (fovy_deg < MR_Q16_INT(8)) {
        /* small angles: sin's Q30 resolution is too coarse. With
         * h = fovy/2 in radians = fovy_raw * pi / (360 * 2^16),
         * cot h = 1/h - h/3 - h^3/45 (next term 2h^5/945 < 4e-9) */
        const uint64_t inv_k = 8257192040480628450ull; /* 2^56 * 360 / pi */
        const uint64_t k3 = 3198349678u;  /* 2^56 * pi / (3 * 360 * 2^16) */
        const uint64_t k56 = 9595049034ull; /* 2^56 * pi / (360 * 2^16) */
        uint64_t h32 = ((uint64_t)fovy_deg * k56) >> 24;  /* h in Q32 */
        uint64_t h3 = (((h32 * h32) >> 32) * h32) >> 32;  /* h^3 in Q32 */
        cot40 = inv_k / (uint32_t)fovy_deg - (((uint64_t)fovy_deg * k3) >> 16) -
                ((h3 << 8) + 22) / 45;
    } else if (fovy_deg <= MR_Q16_INT(90)) {
        s = (uint64_t)s30;                                  /* >= sin 8 */
        c = (uint64_t)((int64_t)MR_Q30_ONE + c30);          /* 1 + cos */
        cot40 = mr_udiv_shl(c, s, 40);
    } else {
        s = (uint64_t)((int64_t)MR_Q30_ONE - c30);          /* 1 - cos >= 1 */
        c = (uint64_t)s30;                                  /* sin */
        cot40 = mr_udiv_shl(c, s, 40);                      /* sin/(1-cos) */
    }
    xmat_zero(&o);
    /* cot / aspect = cot40 * 2^-40 / (A * 2^-16) = cot40 / A * 2^-24 */
    xf_ratio_u(&o, 0, cot40, (uint64_t)aspect, 0, 24);
    xf_set(&o, 5, cot40, 0, 40);
    xf_ratio(&o, 10, (int64_t)f + n, nf, 0);
    xf_set_s(&o, 11, -1, 0);
    xf_ratio_u(&o, 14, 2u * (uint64_t)f * (uint64_t)n,
               (uint64_t)(nf < 0 ? -nf : nf), nf < 0, 16);
    mr_apply_x(ctx, &o);
}

void mr_look_at(mr_ctx *ctx, mr_q16_t ex, mr_q16_t ey, mr_q16_t ez,
                mr_q16_t cx, mr_q16_t cy, mr_q16_t cz,
                mr_q16_t ux, mr_q16_t uy, mr_q16_t uz)
{
    int64_t d[3], side[3], up3[3];
    int32_t fw[3], sd[3], up[3], R[3][3];
    mr_xmat4 *p;
    mr_mat4 *cur;
    int i, row;
    if (!mr_ok(ctx))
        return;
    d[0] = (int64_t)cx - ex;
    d[1] = (int64_t)cy - ey;
    d[2] = (int64_t)cz - ez;
    mr_normalize3_q30(d, fw);
    /* side = forward x up (Q30 * Q16 = Q46, < 2^62) */
    side[0] = (int64_t)fw[1] * uz - (int64_t)fw[2] * uy;
    side[1] = (int64_t)fw[2] * ux - (int64_t)fw[0] * uz;
    side[2] = (int64_t)fw[0] * uy - (int64_t)fw[1] * ux;
    mr_normalize3_q30(side, sd);
    /* up = side x forward (both unit, Q30) */
    up3[0] = (int64_t)sd[1] * fw[2] - (int64_t)sd[2] * fw[1];
    up3[1] = (int64_t)sd[2] * fw[0] - (int64_t)sd[0] * fw[2];
    up3[2] = (int64_t)sd[0] * fw[1] - (int64_t)sd[1] * fw[0];
    for (i = 0; i < 3; i++)
        up[i] = mr_sat32(mr_rshift_round(up3[i], 30));
    /* rows s, u, -f */
    for (i = 0; i < 3; i++) {
        R[0][i] = sd[i];
        R[1][i] = up[i];
        R[2][i] = -fw[i];
    }
    p = mr_cur_proj(ctx);
    if (p) {
        /* translation R * -e exactly in Q46 (three products < 2^61) */
        const int32_t e[3] = { ex, ey, ez };
        int64_t tv[3];
        int k;
        for (i = 0; i < 3; i++) {
            tv[i] = 0;
            for (k = 0; k < 3; k++)
                tv[i] -= (int64_t)R[i][k] * e[k];
        }
        mr_proj_basis(ctx, p, MR_CONST_BASIS(R), tv, 46);
        return;
    }
    cur = mr_cur_mv(ctx);
    {
        /* cur * [R, R * -e] : the translation R * -e is formed from the Q30
         * basis (one rounding) and applied with the original columns, so
         * the Q16 rounding of cur * R does not scale with |e|. */
        const int32_t e[3] = { ex, ey, ez };
        mr_mat4 orig = *cur;
        mr_q16_t v[4];
        for (i = 0; i < 3; i++) {
            int64_t hi = 0, lo = 0;
            int k;
            for (k = 0; k < 3; k++) {
                int64_t pr = -(int64_t)R[i][k] * e[k];
                hi += pr >> 30;
                lo += pr & 0x3FFFFFFF;
            }
            v[i] = mr_sat32(hi + ((lo + (1 << 29)) >> 30));
        }
        v[3] = MR_Q16_ONE;
        mr_mul_basis_q30(cur, MR_CONST_BASIS(R));
        for (row = 0; row < 4; row++)
            cur->m[12 + row] = mr_dot_q16(&orig.m[row], 4, v, 1, 4);
    }
    mr_changed(ctx);
}

void mr_get_matrix(const mr_ctx *ctx, int mode, mr_q16_t out[16])
{
    int i;
    if (mode == MR_MODELVIEW) {
        for (i = 0; i < 16; i++)
            out[i] = ctx->st.modelview[ctx->st.mv_top].m[i];
    } else if (mode == MR_PROJECTION) {
        xmat_to_q16(&ctx->st.projection[ctx->st.proj_top], out);
    }
}
