/*
 * mr_light.c - GL 1.x lighting state and the per-vertex lighting equation
 * (OpenGL 1.5 specification, section 2.14.1), in fixed point.
 *
 * Formats
 *   colours, scalars     Q16 (the API format)
 *   unit vectors         Q30 (l = vertex->light, h, spot direction, eye)
 *   dot products         64-bit sums of Q16 * Q30 products (Q46), rounded
 *                        once to Q16 for the scalar factors
 *   colour accumulation  64-bit, Q32: sum of (Q16 factor) * (Q16 product),
 *                        rounded once to Q16 at the end, then clamped
 *
 * Work done when state is set, so that the vertex loop does not:
 *   - light position / spot direction transformed by the current modelview
 *     (the upper 3x3 for the spot direction, as GL), positional positions
 *     divided by w, directions normalized to Q30, the infinite-viewer half
 *     vector of directional lights normalized;
 *   - light colour * material colour for each light, face and term
 *     (mr_light.prod), emission + model ambient * material ambient
 *     (mr_material.scene), 1 / constant attenuation, cos(cutoff);
 *   - flags: positional, spot, attenuated, distance-attenuated, and which
 *     faces have a non-zero specular product.
 *
 * Per vertex only enabled lights are visited (the bits MR_LIGHT0 + i of
 * st.enables). A directional light costs two Q30 dot products and nine
 * multiply-adds; a positional light adds one normalization; attenuation,
 * spot, specular and the local viewer each add their own terms only when
 * present.
 *
 * Spot cones apply to directional lights too: in the GL equation only att_i
 * depends on w (spot_i uses the unit vector P_pli -> V, which is the light's
 * negated direction when w = 0), and Mesa does the same. Attenuation applies
 * to positional lights only.
 *
 * Light numbers: the `light` argument of mr_lightv / mr_light is
 * MR_LIGHT0 + i, as GL's GL_LIGHT0 + i; the plain index i (0 .. MR_MAX_LIGHTS
 * - 1) is accepted as well. Anything else is MR_E_INVALID_ENUM.
 */
#include "mr_internal.h"

#define MR_LF_POS 0x01u    /* positional (eye w != 0) */
#define MR_LF_SPOT 0x02u   /* spot cutoff != 180 */
#define MR_LF_ATT 0x04u    /* attenuation != (1, 0, 0) */
#define MR_LF_ATT_D 0x08u  /* linear or quadratic attenuation != 0 */

#define MR_PROD_LIMIT ((int32_t)2048 << 16) /* |light * material| clamp */
#define MR_Q16_DEG180 ((mr_q16_t)(180 << 16))
#define MR_Q16_DEG90 ((mr_q16_t)(90 << 16))
#define MR_Q16_128 ((mr_q16_t)(128 << 16))

/* ------------------------------------------------------------------ */
/* Small fixed-point helpers                                            */
/* ------------------------------------------------------------------ */

/* Round-half-up arithmetic shift right of a 64-bit value, s in 1..62,
 * saturated to int32. */
static inline int32_t mr__rsh_sat(int64_t v, int s)
{
    return mr_sat32((v + ((int64_t)1 << (s - 1))) >> s);
}

/* Out of line where products are 32-bit only (Armv6-M): inlined, the
 * 16x16 partial products of three mr_smul64 add 144 bytes to the frame of
 * mr_light_vertex (arm-none-eabi-gcc 12 -O2 -fstack-usage: 496 -> 352),
 * which a 16 KiB part's 2.5 KiB stack cannot spare; the call costs about
 * 10 instructions per dot product. */
#if MR_MUL32_ONLY
#define MR__DOT3_INLINE __attribute__((noinline))
#else
#define MR__DOT3_INLINE inline
#endif
static MR__DOT3_INLINE int64_t mr__dot3(const int32_t a[3], const int32_t b[3])
{
    return mr_smul64(a[0], b[0]) + mr_smul64(a[1], b[1]) + mr_smul64(a[2], b[2]);
}

/* a * 2^sh for a 64-bit a, rounded, saturated to int32. */
static inline int32_t mr__scale_pow2(int64_t a, int sh)
{
    if (sh < 0) {
        if (sh < -62)
            return 0;
        return mr__rsh_sat(a, -sh);
    }
    if (sh > 31)
        return a > 0 ? INT32_MAX : a < 0 ? INT32_MIN : 0;
    if (a > ((int64_t)INT32_MAX >> sh))
        return INT32_MAX;
    if (a < ((int64_t)INT32_MIN >> sh))
        return INT32_MIN;
    return (int32_t)(a * ((int64_t)1 << sh));
}

/* u = d / |d| in Q30 for a vector d in any common scale. A zero d gives
 * u = 0. */
static void mr__unit3(const int32_t d[3], mr_q30_t u[3])
{
    uint64_t sq = (uint64_t)mr_smul64(d[0], d[0]) + (uint64_t)mr_smul64(d[1], d[1]) +
                  (uint64_t)mr_smul64(d[2], d[2]);
    int sh, i;
    mr_q30_t r;
    if (sq == 0) {
        u[0] = u[1] = u[2] = 0;
        return;
    }
    /* 1/|d| = r * 2^(sh - 30), so d/|d| in Q30 = d * r * 2^sh. */
    r = mr_rsqrt64(sq, &sh);
    if (sh < 0 && sh >= -62) {
        /* the usual case: mr__scale_pow2 is mr_sat32 of the rounded
         * shift v, and clamping mr_sat32(v) to [-2^30, 2^30] gives the
         * clamp of v (mr_sat32 is monotone and leaves that range, inside
         * int32, as it is): the clamp alone, in int64 */
        const int s = -sh;
        const int64_t half = (int64_t)1 << (s - 1);
        for (i = 0; i < 3; i++) {
            int64_t v = (mr_smul64(d[i], r) + half) >> s;
            u[i] = (mr_q30_t)(v > MR_Q30_ONE ? MR_Q30_ONE : v < -MR_Q30_ONE ? -MR_Q30_ONE : v);
        }
        return;
    }
    for (i = 0; i < 3; i++) {
        int32_t c = mr__scale_pow2(mr_smul64(d[i], r), sh);
        u[i] = c > MR_Q30_ONE ? MR_Q30_ONE : c < -MR_Q30_ONE ? -MR_Q30_ONE : c;
    }
}

/* Q16 1 / x for x given in Q32 (x > 0), from the reciprocal square root
 * (no division): 1/x = (r * 2^(sh-30))^2, so Q16 = r^2 * 2^(2 sh - 12). */
static mr_q16_t mr__recip_q32(uint64_t x)
{
    int sh;
    mr_q30_t r;
    uint64_t r2;
    int s;
    if (x == 0)
        return MR_Q16_MAX;
    r = mr_rsqrt64(x, &sh);
    r2 = (uint64_t)mr_smul64(r, r);
    s = 12 - 2 * sh;
    if (s <= 0)
        return MR_Q16_MAX; /* x <= 2^16 * 2^-2sh..., i.e. 1/x huge */
    if (s > 63)
        return 0;
    r2 = (r2 + ((uint64_t)1 << (s - 1))) >> s;
    return r2 > (uint64_t)MR_Q16_MAX ? MR_Q16_MAX : (mr_q16_t)r2;
}

/* Extended-range power for x in [0, 1] (Q16), e in [0, 128]: returns a
 * mantissa m (Q30, in [2^29, 2^30], or 0 for 0) and *b so that
 * x^e = m * 2^(*b - 30). x^e = (x^(e / 2^j))^(2^j) * x^(e mod 2^j), with j
 * chosen so that x^(e / 2^j) >= 1/2: values far below the Q16 step keep
 * their relative precision (~2^-16 * 2^j). */
static int32_t mr__pow_xr(mr_q16_t x, mr_q16_t e, int *b)
{
    mr_q16_t ej = e, y, rem;
    uint32_t m;
    int j = 0, i, bb = 0;
    *b = 0;
    if (x <= 0)
        return e == 0 ? MR_Q30_ONE : 0;
    for (;;) {
        y = mr_pow_unit_q16(x, ej);
        if (y >= 0x8000 || j == 12 || ej == 0)
            break;
        ej >>= 1;
        j++;
    }
    if (y <= 0)
        return 0;
    m = (uint32_t)y << 14;
    while (m < (1u << 29)) {
        m <<= 1;
        bb--;
    }
    for (i = 0; i < j; i++) {
        m = (uint32_t)(((uint64_t)m * m + (1u << 29)) >> 30);
        bb *= 2;
        while (m < (1u << 29)) {
            m <<= 1;
            bb--;
        }
    }
    rem = e - ej * (1 << j);
    if (rem > 0) {
        y = mr_pow_unit_q16(x, rem);
        m = (uint32_t)(((uint64_t)m * (uint32_t)y + 0x8000) >> 16);
        while (m != 0 && m < (1u << 29)) {
            m <<= 1;
            bb--;
        }
    }
    *b = bb;
    return (int32_t)m;
}

/* att * sd^se * x^e for x > 1 (a non-unit normal: n.h > 1), e in [0, 128],
 * Q16 saturated: x^e = 1 / (1/x)^e, with both powers in extended range so
 * that a spot factor below the Q16 step still meets a huge power. Rare:
 * only without MR_NORMALIZE and with a normal longer than 1. */
static mr_q16_t mr__spec_big(mr_q16_t x, mr_q16_t e, mr_q16_t att,
                             mr_q16_t sd, mr_q16_t se)
{
    int ba = 0, bb;
    int32_t A = MR_Q30_ONE, B;
    uint64_t q;
    if (se != 0) {
        A = mr__pow_xr(sd, se, &ba);
        if (A == 0)
            return 0;
    }
    B = mr__pow_xr(mr_recip_q16(x), e, &bb);
    if (B == 0)
        return att > 0 ? MR_Q16_MAX : 0;
    q = ((uint64_t)(uint32_t)A << 30) / (uint32_t)B; /* Q30, <= 2^31 */
    /* att (Q16) * q (Q30) * 2^(ba - bb - 30) -> Q16 */
    return mr__scale_pow2((int64_t)((uint64_t)(uint32_t)att * q), ba - bb - 30);
}

static inline int32_t mr__neg_sat(int32_t v)
{
    return v == INT32_MIN ? INT32_MAX : -v;
}

static inline mr_q16_t mr__clamp01(int32_t v)
{
    return v < 0 ? 0 : v > MR_Q16_ONE ? MR_Q16_ONE : v;
}

/* ------------------------------------------------------------------ */
/* Derived state                                                        */
/* ------------------------------------------------------------------ */

static mr_q16_t mr__prod(mr_q16_t a, mr_q16_t b)
{
    mr_q16_t p = mr_mul_q16(a, b);
    return p > MR_PROD_LIMIT ? MR_PROD_LIMIT : p < -MR_PROD_LIMIT ? -MR_PROD_LIMIT : p;
}

static const mr_q16_t *mr__mat_term(const mr_material_state *m, int term)
{
    return term == 0 ? m->ambient : term == 1 ? m->diffuse : m->specular;
}

static const mr_q16_t *mr__light_term(const mr_light_state *l, int term)
{
    return term == 0 ? l->ambient : term == 1 ? l->diffuse : l->specular;
}

/* Recompute prod[face][term] of light li. */
static void mr__update_prod(mr_state *st, int li, int face, int term)
{
    mr_light_state *l = &st->light[li];
    const mr_q16_t *a = mr__light_term(l, term);
    const mr_q16_t *b = mr__mat_term(&st->material[face], term);
    int c;
    for (c = 0; c < 3; c++)
        l->prod[face][term][c] = mr__prod(a[c], b[c]);
    if (term == 2) {
        if (l->prod[face][2][0] | l->prod[face][2][1] | l->prod[face][2][2])
            l->spec_on = (uint8_t)(l->spec_on | (1u << face));
        else
            l->spec_on = (uint8_t)(l->spec_on & ~(1u << face));
    }
}

static void mr__update_scene(mr_state *st, int face)
{
    mr_material_state *m = &st->material[face];
    int c;
    for (c = 0; c < 3; c++)
        m->scene[c] = mr_sat32((int64_t)m->emission[c] +
                               mr_mul_q16(st->model_ambient[c], m->ambient[c]));
}

/* Position (eye space, as transformed) -> flags and vp / half_inf. */
static void mr__update_position(mr_light_state *l)
{
    int i;
    if (l->position[3] != 0) {
        l->flags |= MR_LF_POS;
        for (i = 0; i < 3; i++)
            l->vp[i] = l->position[3] == MR_Q16_ONE
                           ? l->position[i]
                           : mr_div_q16(l->position[i], l->position[3]);
        l->half_inf[0] = l->half_inf[1] = l->half_inf[2] = 0;
    } else {
        int32_t h[3];
        l->flags &= (uint8_t)~MR_LF_POS;
        mr__unit3(l->position, l->vp);
        /* (vp + (0,0,1)) / 2 in Q30, normalized. */
        h[0] = l->vp[0] >> 1;
        h[1] = l->vp[1] >> 1;
        h[2] = (l->vp[2] >> 1) + (MR_Q30_ONE >> 1);
        mr__unit3(h, l->half_inf);
    }
}

static void mr__update_atten(mr_light_state *l)
{
    const mr_q16_t *k = l->atten;
    l->flags &= (uint8_t)~(MR_LF_ATT | MR_LF_ATT_D);
    if (k[0] != MR_Q16_ONE || k[1] != 0 || k[2] != 0)
        l->flags |= MR_LF_ATT;
    if (k[1] != 0 || k[2] != 0)
        l->flags |= MR_LF_ATT_D;
    l->att_const = k[0] == 0 ? MR_Q16_MAX : mr_recip_q16(k[0]);
}

static void mr__update_cutoff(mr_light_state *l)
{
    if (l->spot_cutoff == MR_Q16_DEG180)
        l->flags &= (uint8_t)~MR_LF_SPOT;
    else
        l->flags |= MR_LF_SPOT;
    l->spot_cos_cutoff = mr_cos_deg_q30(l->spot_cutoff);
}

void mr_light_init(mr_state *st)
{
    int i, f, t;
    for (i = 0; i < MR_MAX_LIGHTS; i++) {
        mr_light_state *l = &st->light[i];
        mr_q16_t one0 = i == 0 ? MR_Q16_ONE : 0;
        int c;
        for (c = 0; c < 3; c++) {
            l->ambient[c] = 0;
            l->diffuse[c] = one0;
            l->specular[c] = one0;
        }
        l->ambient[3] = l->diffuse[3] = l->specular[3] = MR_Q16_ONE;
        l->position[0] = l->position[1] = 0;
        l->position[2] = MR_Q16_ONE;
        l->position[3] = 0;
        l->spot_dir[0] = l->spot_dir[1] = 0;
        l->spot_dir[2] = -MR_Q16_ONE;
        l->spot_unit[0] = l->spot_unit[1] = 0;
        l->spot_unit[2] = -MR_Q30_ONE;
        l->spot_exponent = 0;
        l->spot_cutoff = MR_Q16_DEG180;
        l->atten[0] = MR_Q16_ONE;
        l->atten[1] = l->atten[2] = 0;
        l->flags = 0;
        l->spec_on = 0;
        mr__update_position(l);
        mr__update_atten(l);
        mr__update_cutoff(l);
    }
    for (f = 0; f < 2; f++) {
        mr_material_state *m = &st->material[f];
        int c;
        for (c = 0; c < 3; c++) {
            m->ambient[c] = MR_Q16(0.2);
            m->diffuse[c] = MR_Q16(0.8);
            m->specular[c] = 0;
            m->emission[c] = 0;
        }
        m->ambient[3] = m->diffuse[3] = m->specular[3] = m->emission[3] = MR_Q16_ONE;
        m->shininess = 0;
    }
    for (i = 0; i < 3; i++)
        st->model_ambient[i] = MR_Q16(0.2);
    st->model_ambient[3] = MR_Q16_ONE;
    st->local_viewer = 0;
    st->two_side = 0;
    for (f = 0; f < 2; f++) {
        mr__update_scene(st, f);
        for (i = 0; i < MR_MAX_LIGHTS; i++)
            for (t = 0; t < 3; t++)
                mr__update_prod(st, i, f, t);
    }
}

/* ------------------------------------------------------------------ */
/* Setters                                                              */
/* ------------------------------------------------------------------ */

static int mr__light_index(int light)
{
    if (light >= MR_LIGHT0 && light < MR_LIGHT0 + MR_MAX_LIGHTS)
        return light - MR_LIGHT0;
    if (light >= 0 && light < MR_MAX_LIGHTS)
        return light;
    return -1;
}

/* Derived state (prod, scene, vp, half_inf, spot_unit, flags, att_const,
 * spot_cos_cutoff) is a function of the stored inputs alone, so a setter
 * given the value already stored leaves everything as it is. */
static int mr__same4(const mr_q16_t a[4], const mr_q16_t b[4])
{
    return ((a[0] ^ b[0]) | (a[1] ^ b[1]) | (a[2] ^ b[2]) | (a[3] ^ b[3])) == 0;
}

static void mr__copy4(mr_q16_t d[4], const mr_q16_t s[4])
{
    d[0] = s[0];
    d[1] = s[1];
    d[2] = s[2];
    d[3] = s[3];
}

void mr_lightv(mr_ctx *ctx, int light, int pname, const mr_q16_t *v)
{
    mr_state *st = &ctx->st;
    const mr_mat4 *mv = &st->modelview[st->mv_top];
    int li = mr__light_index(light);
    mr_light_state *l;
    int f;
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (li < 0) {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    MR_ASSERT(v != NULL);
    l = &st->light[li];
    switch (pname) {
    case MR_AMBIENT:
    case MR_DIFFUSE:
    case MR_SPECULAR: {
        int term = pname - MR_AMBIENT;
        mr_q16_t *dst = term == 0 ? l->ambient : term == 1 ? l->diffuse : l->specular;
        if (mr__same4(dst, v))
            return;
        mr__copy4(dst, v);
        for (f = 0; f < 2; f++)
            mr__update_prod(st, li, f, term);
        return;
    }
    case MR_POSITION: {
        mr_q16_t p4[4];
        mr_mat4_transform(mv, v, p4);
        if (mr__same4(p4, l->position))
            return;
        mr__copy4(l->position, p4);
        mr__update_position(l);
        return;
    }
    case MR_SPOT_DIRECTION: {
        /* The upper 3x3 of the modelview, as GL: transform (d, 0). */
        mr_q16_t d4[4], e4[4];
        d4[0] = v[0];
        d4[1] = v[1];
        d4[2] = v[2];
        d4[3] = 0;
        mr_mat4_transform(mv, d4, e4);
        if (((e4[0] ^ l->spot_dir[0]) | (e4[1] ^ l->spot_dir[1]) | (e4[2] ^ l->spot_dir[2])) == 0)
            return;
        l->spot_dir[0] = e4[0];
        l->spot_dir[1] = e4[1];
        l->spot_dir[2] = e4[2];
        mr__unit3(l->spot_dir, l->spot_unit);
        return;
    }
    case MR_SPOT_EXPONENT:
        if (v[0] < 0 || v[0] > MR_Q16_128) {
            mr_set_error(ctx, MR_E_INVALID_VALUE);
            return;
        }
        l->spot_exponent = v[0];
        return;
    case MR_SPOT_CUTOFF:
        if ((v[0] < 0 || v[0] > MR_Q16_DEG90) && v[0] != MR_Q16_DEG180) {
            mr_set_error(ctx, MR_E_INVALID_VALUE);
            return;
        }
        if (l->spot_cutoff == v[0])
            return;
        l->spot_cutoff = v[0];
        mr__update_cutoff(l);
        return;
    case MR_CONSTANT_ATTENUATION:
    case MR_LINEAR_ATTENUATION:
    case MR_QUADRATIC_ATTENUATION:
        if (v[0] < 0) {
            mr_set_error(ctx, MR_E_INVALID_VALUE);
            return;
        }
        if (l->atten[pname - MR_CONSTANT_ATTENUATION] == v[0])
            return;
        l->atten[pname - MR_CONSTANT_ATTENUATION] = v[0];
        mr__update_atten(l);
        return;
    default:
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
}

void mr_light(mr_ctx *ctx, int light, int pname, mr_q16_t v)
{
    switch (pname) {
    case MR_SPOT_EXPONENT:
    case MR_SPOT_CUTOFF:
    case MR_CONSTANT_ATTENUATION:
    case MR_LINEAR_ATTENUATION:
    case MR_QUADRATIC_ATTENUATION:
        mr_lightv(ctx, light, pname, &v);
        return;
    default:
        if (ctx->in_begin)
            mr_set_error(ctx, MR_E_INVALID_OPERATION);
        else
            mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
}

void mr_light_modelv(mr_ctx *ctx, int pname, const mr_q16_t *v)
{
    mr_state *st = &ctx->st;
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    MR_ASSERT(v != NULL);
    switch (pname) {
    case MR_LIGHT_MODEL_AMBIENT:
        if (mr__same4(st->model_ambient, v))
            return;
        mr__copy4(st->model_ambient, v);
        mr__update_scene(st, 0);
        mr__update_scene(st, 1);
        return;
    case MR_LIGHT_MODEL_LOCAL_VIEWER:
        st->local_viewer = v[0] != 0;
        return;
    case MR_LIGHT_MODEL_TWO_SIDE:
        st->two_side = v[0] != 0;
        return;
    default:
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
}

void mr_light_model(mr_ctx *ctx, int pname, mr_q16_t v)
{
    if (pname == MR_LIGHT_MODEL_LOCAL_VIEWER || pname == MR_LIGHT_MODEL_TWO_SIDE)
        mr_light_modelv(ctx, pname, &v);
    else if (ctx->in_begin)
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
    else
        mr_set_error(ctx, MR_E_INVALID_ENUM);
}

/* glMaterial is allowed between begin and end (GL). */
void mr_materialv(mr_ctx *ctx, int face, int pname, const mr_q16_t *v)
{
    mr_state *st = &ctx->st;
    int f0, f1, f, i;
    if (face == MR_FRONT) {
        f0 = 0;
        f1 = 0;
    } else if (face == MR_BACK) {
        f0 = 1;
        f1 = 1;
    } else if (face == MR_FRONT_AND_BACK) {
        f0 = 0;
        f1 = 1;
    } else {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    MR_ASSERT(v != NULL);
    switch (pname) {
    case MR_AMBIENT:
    case MR_DIFFUSE:
    case MR_SPECULAR:
    case MR_EMISSION:
    case MR_AMBIENT_AND_DIFFUSE:
        break;
    case MR_SHININESS:
        if (v[0] < 0 || v[0] > MR_Q16_128) {
            mr_set_error(ctx, MR_E_INVALID_VALUE);
            return;
        }
        for (f = f0; f <= f1; f++)
            st->material[f].shininess = v[0];
        return;
    default:
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    for (f = f0; f <= f1; f++) {
        mr_material_state *m = &st->material[f];
        const mr_q16_t *cur = pname == MR_AMBIENT ? m->ambient
                              : pname == MR_SPECULAR ? m->specular
                              : pname == MR_EMISSION ? m->emission : m->diffuse;
        if (mr__same4(cur, v) && (pname != MR_AMBIENT_AND_DIFFUSE || mr__same4(m->ambient, v)))
            continue;
        if (pname == MR_AMBIENT || pname == MR_AMBIENT_AND_DIFFUSE)
            mr__copy4(m->ambient, v);
        if (pname == MR_DIFFUSE || pname == MR_AMBIENT_AND_DIFFUSE)
            mr__copy4(m->diffuse, v);
        if (pname == MR_SPECULAR)
            mr__copy4(m->specular, v);
        if (pname == MR_EMISSION)
            mr__copy4(m->emission, v);
        if (pname != MR_SPECULAR)
            mr__update_scene(st, f);
        for (i = 0; i < MR_MAX_LIGHTS; i++) {
            if (pname == MR_AMBIENT || pname == MR_AMBIENT_AND_DIFFUSE)
                mr__update_prod(st, i, f, 0);
            if (pname == MR_DIFFUSE || pname == MR_AMBIENT_AND_DIFFUSE)
                mr__update_prod(st, i, f, 1);
            if (pname == MR_SPECULAR)
                mr__update_prod(st, i, f, 2);
        }
    }
}

void mr_material(mr_ctx *ctx, int face, int pname, mr_q16_t v)
{
    if (pname == MR_SHININESS)
        mr_materialv(ctx, face, pname, &v);
    else
        mr_set_error(ctx, MR_E_INVALID_ENUM);
}

/* ------------------------------------------------------------------ */
/* The lighting equation                                                */
/* ------------------------------------------------------------------ */

/* The eye-space point of a vertex with w not 0 or 1: xyz / w. */
static void mr__dehomog(const mr_q16_t eye[4], int32_t V[3])
{
    V[0] = mr_div_q16(eye[0], eye[3]);
    V[1] = mr_div_q16(eye[1], eye[3]);
    V[2] = mr_div_q16(eye[2], eye[3]);
}

/* eye is read for positional lights (vertex to light vector, attenuation)
 * and for the local viewer (vertex to eye vector) only. */
int mr_light_needs_eye(const mr_ctx *ctx)
{
    const mr_state *st = &ctx->st;
    unsigned mask = (unsigned)(st->enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u);
    if (st->local_viewer)
        return 1;
    for (int i = 0; mask != 0; i++, mask >>= 1)
        if ((mask & 1u) && (st->light[i].flags & MR_LF_POS))
            return 1;
    return 0;
}

int mr_light_all_directional(const mr_ctx *ctx)
{
    const mr_state *st = &ctx->st;
    unsigned mask = (unsigned)(st->enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u);
    if (st->local_viewer)
        return 0;
    for (int i = 0; mask != 0; i++, mask >>= 1)
        if ((mask & 1u) && (st->light[i].flags & (MR_LF_POS | MR_LF_SPOT)))
            return 0;
    return 1;
}

/* k b exactly for a light factor k (Q16, usually in [0, 1)): with a
 * 32-bit-product multiplier, 0 <= k < 2^16 takes two products of the
 * halves of b = bh 2^16 + bl (k bl < 2^32, |k bh| < 2^31) instead of
 * mr_smul64's four. */
static inline int64_t mr__mul_k(int32_t k, int32_t b)
{
#if MR_MUL32_ONLY
    if ((uint32_t)k < 0x10000u) {
        int32_t bh = b >> 16;
        uint32_t bl = (uint32_t)b & 0xFFFFu;
        return (int64_t)(k * bh) * 65536 + (int64_t)((uint32_t)k * bl);
    }
#endif
    return mr_smul64(k, b);
}

/* mr__mul_k out of line for the two lighting loops: mr_light_vertex's
 * frame sits on the deepest stack path (under the clipper), and nine
 * inline copies would add ~220 bytes to it on Armv6-M (~100 to
 * mr_light_vertex_dir's); the call is still far below __aeabi_lmul's. */
#if MR_MUL32_ONLY
static __attribute__((noinline)) int64_t mr__mul_k_call(int32_t k, int32_t b)
{
    return mr__mul_k(k, b);
}
#else
#define mr__mul_k_call mr__mul_k
#endif

/* The normal of the lit face: n, or -n for the back face (saturated). */
static inline void mr__face_normal(const mr_q16_t n_in[3], int back, int32_t n[3])
{
    if (back) {
        n[0] = mr__neg_sat(n_in[0]);
        n[1] = mr__neg_sat(n_in[1]);
        n[2] = mr__neg_sat(n_in[2]);
    } else {
        n[0] = n_in[0];
        n[1] = n_in[1];
        n[2] = n_in[2];
    }
}

/* The vertex colour from the Q32 sums: clamped to [0, 1], alpha the
 * material's diffuse alpha (GL). */
static inline void mr__light_result(int64_t acc0, int64_t acc1, int64_t acc2,
                                    const mr_material_state *mat, mr_q16_t out[4])
{
    out[0] = mr__clamp01(mr__rsh_sat(acc0, 16));
    out[1] = mr__clamp01(mr__rsh_sat(acc1, 16));
    out[2] = mr__clamp01(mr__rsh_sat(acc2, 16));
    out[3] = mr__clamp01(mat->diffuse[3]);
}

void mr_light_dir_base(const mr_ctx *ctx, int faces, int64_t base[2][3])
{
    const mr_state *st = &ctx->st;
    for (int face = 0; face < faces; face++) {
        const mr_material_state *mat = &st->material[face];
        unsigned mask = (unsigned)(st->enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u);
        int64_t a0 = (int64_t)mat->scene[0] * 65536, a1 = (int64_t)mat->scene[1] * 65536;
        int64_t a2 = (int64_t)mat->scene[2] * 65536;
        for (const mr_light_state *L = st->light; mask != 0; L++, mask >>= 1) {
            if ((mask & 1u) == 0)
                continue;
            const mr_q16_t *pr = &L->prod[face][0][0];
            a0 += (int64_t)pr[0] * 65536;
            a1 += (int64_t)pr[1] * 65536;
            a2 += (int64_t)pr[2] * 65536;
        }
        base[face][0] = a0;
        base[face][1] = a1;
        base[face][2] = a2;
    }
}

/* mr_light_vertex with every enabled light directional without a spot
 * and the infinite viewer: its loop with l = vp, h = half_inf and the
 * weight w = 1 (attenuation applies to positional lights only). The
 * scene and ambient terms, the same for every vertex, come summed in
 * base (mr_light_dir_base): the same int64 terms as the loop that added
 * them per light, in another order, so the same sums (every partial sum
 * of either order is at most the sum of the terms' magnitudes). */
void mr_light_vertex_dir(const mr_ctx *ctx, const mr_q16_t n_in[3], int back,
                         const int64_t base[2][3], mr_q16_t out[4])
{
    const mr_state *st = &ctx->st;
    const int face = back ? 1 : 0;
    const mr_material_state *mat = &st->material[face];
    const mr_q16_t shin = mat->shininess;
    unsigned mask = (unsigned)(st->enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u);
    int32_t n[3];
    int64_t acc0 = base[face][0], acc1 = base[face][1], acc2 = base[face][2]; /* Q32 */

    mr__face_normal(n_in, back, n);
    for (const mr_light_state *L = st->light; mask != 0; L++, mask >>= 1) {
        const mr_q16_t *pr;
        int64_t nl, nh;
        mr_q16_t k;
        if ((mask & 1u) == 0)
            continue;
        pr = &L->prod[face][0][0];
        nl = mr__dot3(n, L->vp);
        if (nl <= 0)
            continue;
        k = mr__rsh_sat(nl, 30);
        acc0 += mr__mul_k_call(k, pr[3]);
        acc1 += mr__mul_k_call(k, pr[4]);
        acc2 += mr__mul_k_call(k, pr[5]);
        if ((L->spec_on & (1u << face)) == 0)
            continue;
        if (shin == 0) {
            k = MR_Q16_ONE; /* 0^0 = 1, as GL */
        } else {
            nh = mr__dot3(n, L->half_inf);
            if (nh <= 0)
                continue;
            k = mr__rsh_sat(nh, 30);
            if (k <= MR_Q16_ONE)
                k = mr_pow_unit_q16(k, shin);
            else
                k = mr__spec_big(k, shin, MR_Q16_ONE, 0, 0);
        }
        acc0 += mr__mul_k_call(k, pr[6]);
        acc1 += mr__mul_k_call(k, pr[7]);
        acc2 += mr__mul_k_call(k, pr[8]);
    }
    mr__light_result(acc0, acc1, acc2, mat, out);
}

void mr_light_vertex(const mr_ctx *ctx, const mr_q16_t eye[4],
                     const mr_q16_t n_in[3], int back, mr_q16_t out[4])
{
    const mr_state *st = &ctx->st;
    const int face = back ? 1 : 0;
    const mr_material_state *mat = &st->material[face];
    const mr_q16_t shin = mat->shininess;
    const int local = st->local_viewer;
    unsigned mask = (unsigned)(st->enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u);
    int32_t n[3];
    int64_t acc0, acc1, acc2;           /* Q32 */
    int32_t V[3];                       /* eye position / w, Q16 */
    mr_q30_t E[3];                      /* unit vector vertex -> eye */
    const int v_inf = eye[3] == 0;      /* vertex at infinity: l = -V */
    int have_v, have_e = 0;
    int i;

    mr__face_normal(n_in, back, n);
    /* V = eye / w, divided on first use when w is not 1 (or 0) */
    V[0] = eye[0];
    V[1] = eye[1];
    V[2] = eye[2];
    have_v = eye[3] == MR_Q16_ONE || v_inf;
    acc0 = (int64_t)mat->scene[0] * 65536;
    acc1 = (int64_t)mat->scene[1] * 65536;
    acc2 = (int64_t)mat->scene[2] * 65536;

    for (i = 0; mask != 0; i++, mask >>= 1) {
        const mr_light_state *L;
        const mr_q16_t *pr;
        mr_q30_t lbuf[3];
        const mr_q30_t *l;
        mr_q16_t w = MR_Q16_ONE; /* attenuation * spot */
        mr_q16_t att = MR_Q16_ONE;
        mr_q16_t sdq = 0;        /* spot: -l.s in Q16 when its power is used */
        int wone = 1;            /* w is exactly 1 */
        int64_t nl;
        mr_q16_t k;
        if ((mask & 1u) == 0)
            continue;
        L = &st->light[i];
        pr = &L->prod[face][0][0];

        if ((L->flags & MR_LF_POS) == 0) {
            l = L->vp;
        } else {
            int32_t d[3];
            if (!have_v) {
                have_v = 1;
                mr__dehomog(eye, V);
            }
            if (!v_inf) {
                d[0] = mr_sat32((int64_t)L->vp[0] - V[0]);
                d[1] = mr_sat32((int64_t)L->vp[1] - V[1]);
                d[2] = mr_sat32((int64_t)L->vp[2] - V[2]);
            } else {
                d[0] = mr__neg_sat(V[0]);
                d[1] = mr__neg_sat(V[1]);
                d[2] = mr__neg_sat(V[2]);
            }
            mr__unit3(d, lbuf);
            l = lbuf;
            if (L->flags & MR_LF_ATT) {
                wone = 0;
                if (L->flags & MR_LF_ATT_D) {
                    /* 1 / (k0 + k1 d + k2 d^2) with the sum in Q32. */
                    uint64_t den, dist, d2;
                    int64_t ds;
                    if (v_inf)
                        continue; /* infinitely far: no light */
                    ds = mr__dot3(d, l) >> 30; /* |d|, Q16 */
                    dist = ds > 0 ? (uint64_t)ds : 0u;
                    den = (uint64_t)(uint32_t)L->atten[0] << 16;
                    den += (uint64_t)(uint32_t)L->atten[1] * dist;
                    if (L->atten[2] != 0) {
                        d2 = (dist * dist) >> 16;
                        if ((d2 >> 31) != 0)
                            continue; /* attenuation < 2^-31 */
                        den += (uint64_t)(uint32_t)L->atten[2] * d2;
                    }
                    att = w = mr__recip_q32(den);
                } else {
                    att = w = L->att_const;
                }
            }
        }
        if (L->flags & MR_LF_SPOT) {
            /* -l . spot direction, Q30. As the GL equation (and Mesa),
             * directional lights have a spot too (l = their direction). */
            int32_t sd = mr_sat32(-((mr__dot3(l, L->spot_unit) + (1 << 29)) >> 30));
            if (sd < L->spot_cos_cutoff)
                continue; /* outside the cone: spot = 0 */
            if (L->spot_exponent != 0) {
                mr_q16_t s;
                if (sd <= 0)
                    continue; /* 0^e = 0 */
                sdq = mr__clamp01(mr__rsh_sat(sd, 14));
                if (sdq == 0)
                    sdq = 1; /* keep sd > 0 apart from 0 (e near 0) */
                s = mr_pow_unit_q16(sdq, L->spot_exponent);
                w = wone ? s : mr_mul_q16(w, s);
                wone = 0;
            }
        }
        /* w may round to 0 while a specular power above 1 (non-unit
         * normal) makes the product large: only skip a true 0. */
        if (!wone && att == 0)
            continue;

        /* ambient: w * light ambient * material ambient */
        if (wone) {
            acc0 += (int64_t)pr[0] * 65536;
            acc1 += (int64_t)pr[1] * 65536;
            acc2 += (int64_t)pr[2] * 65536;
        } else {
            acc0 += mr__mul_k_call(w, pr[0]);
            acc1 += mr__mul_k_call(w, pr[1]);
            acc2 += mr__mul_k_call(w, pr[2]);
        }

        /* diffuse: w * max(n.l, 0) * light diffuse * material diffuse */
        nl = mr__dot3(n, l);
        if (nl <= 0)
            continue; /* no diffuse, and f = 0: no specular */
        k = mr__rsh_sat(nl, 30);
        if (!wone)
            k = mr_mul_q16(w, k);
        acc0 += mr__mul_k_call(k, pr[3]);
        acc1 += mr__mul_k_call(k, pr[4]);
        acc2 += mr__mul_k_call(k, pr[5]);

        /* specular: w * max(n.h, 0)^shininess * specular products */
        if ((L->spec_on & (1u << face)) == 0)
            continue;
        if (shin == 0) {
            k = w; /* 0^0 = 1, as GL */
        } else {
            mr_q30_t hbuf[3];
            const mr_q30_t *h;
            int64_t nh;
            if (!local && (L->flags & MR_LF_POS) == 0) {
                h = L->half_inf;
            } else {
                int32_t hs[3];
                if (!local) {
                    hs[0] = l[0] >> 1;
                    hs[1] = l[1] >> 1;
                    hs[2] = (l[2] >> 1) + (MR_Q30_ONE >> 1);
                } else {
                    if (!have_e) {
                        int32_t mv[3];
                        have_e = 1;
                        if (!have_v) {
                            have_v = 1;
                            mr__dehomog(eye, V);
                        }
                        mv[0] = mr__neg_sat(V[0]);
                        mv[1] = mr__neg_sat(V[1]);
                        mv[2] = mr__neg_sat(V[2]);
                        mr__unit3(mv, E);
                    }
                    hs[0] = (l[0] >> 1) + (E[0] >> 1);
                    hs[1] = (l[1] >> 1) + (E[1] >> 1);
                    hs[2] = (l[2] >> 1) + (E[2] >> 1);
                }
                mr__unit3(hs, hbuf);
                h = hbuf;
            }
            nh = mr__dot3(n, h);
            if (nh <= 0)
                continue;
            k = mr__rsh_sat(nh, 30);
            if (k <= MR_Q16_ONE) {
                k = mr_pow_unit_q16(k, shin);
                if (!wone)
                    k = mr_mul_q16(w, k);
            } else {
                k = mr__spec_big(k, shin, att, sdq,
                                 sdq != 0 ? L->spot_exponent : 0);
            }
        }
        acc0 += mr__mul_k_call(k, pr[6]);
        acc1 += mr__mul_k_call(k, pr[7]);
        acc2 += mr__mul_k_call(k, pr[8]);
    }

    mr__light_result(acc0, acc1, acc2, mat, out);
}
