/*
 * mr_ray.c - the fixed-point ray caster (MR_CFG_RAYCAST): spheres and
 * planes in eye space, one primary ray per pixel centre, shadow rays to
 * each enabled light, mirror reflections to a set depth, shaded by the GL
 * lighting equation of mr_light.c (mr_light_vertex) at the hit point.
 *
 * Numbers: positions and distances Q16 (int32), directions unit Q30.
 * Everything that the ray meets must lie within +-8192 units of the ray
 * origin (squared distances are Q32 in int64); objects farther away than
 * that are never hit. Distances along a ray are limited to 16384 units.
 *
 * A pixel depends only on its own coordinates and the frame's objects,
 * lights and projection: bands, band heights and passes cannot change it.
 */
#include "mr_internal.h"

#if MR_CFG_RAYCAST

#define MR_RAY_SPHERE 1u
#define MR_RAY_PLANE 2u
#define RAY_TMAX ((int32_t)1 << 30)      /* 16384 units, Q16 */
#define RAY_EPS ((int32_t)64)            /* 1/1024 unit: self-hit guard */
#define RAY_FAR_Q16 ((int32_t)8192 << 16) /* reach of a ray, Q16 */
#define PROD_LIMIT ((int32_t)2048 << 16)  /* as mr_light.c */

/* ------------------------------------------------------------------ */
/* Small helpers                                                        */
/* ------------------------------------------------------------------ */
static int64_t dot3(const int32_t a[3], const int32_t b[3])
{
    return (int64_t)a[0] * b[0] + (int64_t)a[1] * b[1] + (int64_t)a[2] * b[2];
}

static int32_t rsh(int64_t v, int s)
{
    return mr_sat32((v + ((int64_t)1 << (s - 1))) >> s);
}

/* Integer square root of a 64-bit value (floor). */
static uint32_t isqrt64(uint64_t x)
{
    uint64_t r = 0, bit = (uint64_t)1 << 62;
    while (bit > x)
        bit >>= 2;
    while (bit != 0) {
        if (x >= r + bit) {
            x -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)r;
}

/* u = d / |d|, Q30, for d in any common scale (zero stays zero). */
static void unit3(const int32_t d[3], mr_q30_t u[3])
{
    uint64_t sq = (uint64_t)((int64_t)d[0] * d[0]) + (uint64_t)((int64_t)d[1] * d[1]) +
                  (uint64_t)((int64_t)d[2] * d[2]);
    if (sq == 0) {
        u[0] = u[1] = u[2] = 0;
        return;
    }
    int sh;
    mr_q30_t r = mr_rsqrt64(sq, &sh);
    for (int i = 0; i < 3; i++) {
        int64_t t = (int64_t)d[i] * r; /* * 2^sh */
        int32_t c;
        if (sh < 0)
            c = rsh(t, -sh);
        else
            c = mr_sat32(t * ((int64_t)1 << sh));
        u[i] = c > MR_Q30_ONE ? MR_Q30_ONE : c < -MR_Q30_ONE ? -MR_Q30_ONE : c;
    }
}

static mr_q16_t prod(mr_q16_t a, mr_q16_t b)
{
    mr_q16_t p = mr_mul_q16(a, b);
    return p > PROD_LIMIT ? PROD_LIMIT : p < -PROD_LIMIT ? -PROD_LIMIT : p;
}

/* Makes m the front material of the lighting equation: the material and
 * the light * material products of face 0, as mr_light.c derives them. */
static void install_material(mr_state *st, const mr_material_state *m)
{
    st->material[0] = *m;
    for (int i = 0; i < MR_MAX_LIGHTS; i++) {
        mr_light_state *l = &st->light[i];
        for (int c = 0; c < 3; c++) {
            l->prod[0][0][c] = prod(l->ambient[c], m->ambient[c]);
            l->prod[0][1][c] = prod(l->diffuse[c], m->diffuse[c]);
            l->prod[0][2][c] = prod(l->specular[c], m->specular[c]);
        }
        if (l->prod[0][2][0] | l->prod[0][2][1] | l->prod[0][2][2])
            l->spec_on = (uint8_t)(l->spec_on | 1u);
        else
            l->spec_on = (uint8_t)(l->spec_on & ~1u);
    }
}

/* ------------------------------------------------------------------ */
/* State calls                                                          */
/* ------------------------------------------------------------------ */
void mr_ray_begin_pass(mr_ctx *ctx)
{
    ctx->ray.on = 0;
    ctx->ray.shadows = 0;
    ctx->ray.depth = 0;
    ctx->ray.nobj = 0;
}

static int ray_call_ok(mr_ctx *ctx)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return 0;
    }
    return 1;
}

void mr_raycast(mr_ctx *ctx, int on)
{
    if (ray_call_ok(ctx))
        ctx->ray.on = on != 0;
}

void mr_raycast_shadows(mr_ctx *ctx, int on)
{
    if (ray_call_ok(ctx))
        ctx->ray.shadows = on != 0;
}

void mr_raycast_reflect(mr_ctx *ctx, int depth)
{
    if (!ray_call_ok(ctx))
        return;
    if (depth < 0 || depth > MR_RAY_MAX_DEPTH) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    ctx->ray.depth = (uint8_t)depth;
}

static mr_ray_obj *new_obj(mr_ctx *ctx, mr_q16_t refl)
{
    if (!ray_call_ok(ctx))
        return NULL;
    if (refl < 0 || refl > MR_Q16_ONE || ctx->ray.nobj >= MR_RAY_MAX_OBJECTS) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return NULL;
    }
    mr_ray_obj *o = &ctx->ray.obj[ctx->ray.nobj];
    o->refl = refl;
    o->mat = ctx->st.material[0];
    o->lit = MR_ENABLED(ctx, MR_LIGHTING);
    o->lights = (uint8_t)((ctx->st.enables >> MR_LIGHT0) & ((1u << MR_MAX_LIGHTS) - 1u));
    return o;
}

void mr_ray_sphere(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z, mr_q16_t r,
                   mr_q16_t refl)
{
    if (r <= 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    mr_ray_obj *o = new_obj(ctx, refl);
    if (o == NULL)
        return;
    const mr_mat4 *mv = &ctx->st.modelview[ctx->st.mv_top];
    mr_q16_t p[4] = {x, y, z, MR_Q16_ONE}, e[4];
    mr_mat4_transform(mv, p, e);
    /* uniform scale: the length of the first column */
    int64_t s2 = (int64_t)mv->m[0] * mv->m[0] + (int64_t)mv->m[1] * mv->m[1] +
                 (int64_t)mv->m[2] * mv->m[2]; /* Q32 */
    int64_t rs = ((int64_t)isqrt64((uint64_t)s2) * r + 0x8000) >> 16;
    if (rs <= 0)
        return;
    o->kind = MR_RAY_SPHERE;
    o->c[0] = e[0];
    o->c[1] = e[1];
    o->c[2] = e[2];
    o->r = mr_sat32(rs);
    ctx->ray.nobj++;
}

void mr_ray_plane(mr_ctx *ctx, mr_q16_t a, mr_q16_t b, mr_q16_t c, mr_q16_t d,
                  mr_q16_t refl)
{
    if ((a | b | c) == 0) {
        mr_set_error(ctx, MR_E_INVALID_VALUE);
        return;
    }
    mr_ray_obj *o = new_obj(ctx, refl);
    if (o == NULL)
        return;
    mr_matrix_update(ctx);
    /* a point of the plane: -d n / |n|^2 (object space), to eye space */
    int64_t n2 = (int64_t)a * a + (int64_t)b * b + (int64_t)c * c; /* Q32 */
    mr_q16_t p[4], e[4];
    int32_t nv[3] = {a, b, c};
    for (int k = 0; k < 3; k++)
        p[k] = mr_sat32(-((int64_t)d * nv[k]) / (n2 >> 16 > 0 ? n2 >> 16 : 1));
    p[3] = MR_Q16_ONE;
    mr_mat4_transform(&ctx->st.modelview[ctx->st.mv_top], p, e);
    mr_q16_t ne[3];
    mr_mat3_transform(ctx->nmat, nv, ne);
    unit3(ne, o->n);
    if ((o->n[0] | o->n[1] | o->n[2]) == 0)
        return;
    o->kind = MR_RAY_PLANE;
    o->r = mr_sat32(dot3(o->n, e) >> 30);
    ctx->ray.nobj++;
}

/* ------------------------------------------------------------------ */
/* Intersection                                                         */
/* ------------------------------------------------------------------ */
/* Distance t (Q16) of the nearest hit of ray o + t d with tmin < t < tmax,
 * or -1 (no hit). */
static int32_t hit(const mr_ray_obj *ob, const mr_q16_t o[3], const mr_q30_t d[3],
                   int32_t tmin, int32_t tmax)
{
    if (ob->kind == MR_RAY_SPHERE) {
        int32_t oc[3];
        for (int k = 0; k < 3; k++) {
            int64_t v = (int64_t)o[k] - ob->c[k];
            if (v > RAY_FAR_Q16 || v < -RAY_FAR_Q16)
                return -1;
            oc[k] = (int32_t)v;
        }
        int64_t b = (dot3(oc, d) + (1 << 29)) >> 30;          /* Q16 */
        int64_t cc = dot3(oc, oc) - (int64_t)ob->r * ob->r;   /* Q32 */
        int64_t disc = b * b - cc;                             /* Q32 */
        if (disc < 0)
            return -1;
        int64_t s = isqrt64((uint64_t)disc);                  /* Q16 */
        int64_t t0 = -b - s, t1 = -b + s;
        if (t0 > tmin && t0 < tmax)
            return (int32_t)t0;
        if (t1 > tmin && t1 < tmax)
            return (int32_t)t1;
        return -1;
    }
    /* plane n.x = r */
    int64_t den = (dot3(ob->n, d) + (1 << 29)) >> 30; /* Q30 */
    if (den > -64 && den < 64)
        return -1; /* (nearly) parallel */
    int64_t num = (int64_t)ob->r - ((dot3(ob->n, o) + (1 << 29)) >> 30); /* Q16 */
    if (num > RAY_FAR_Q16 || num < -RAY_FAR_Q16)
        return -1;
    int64_t t = (num * MR_Q30_ONE) / den;
    if (t > tmin && t < tmax)
        return (int32_t)t;
    return -1;
}

/* Nearest object along the ray, or -1; *t its distance. */
static int nearest(const mr_ctx *ctx, const mr_q16_t o[3], const mr_q30_t d[3],
                   int32_t tmin, int32_t tmax, int32_t *t)
{
    int best = -1;
    int32_t bt = tmax;
    for (int i = 0; i < ctx->ray.nobj; i++) {
        int32_t ti = hit(&ctx->ray.obj[i], o, d, tmin, bt);
        if (ti >= 0 && (best < 0 || ti < bt)) {
            best = i;
            bt = ti;
        }
    }
    *t = bt;
    return best;
}

static void point_at(const mr_q16_t o[3], const mr_q30_t d[3], int32_t t, mr_q16_t p[3])
{
    for (int k = 0; k < 3; k++)
        p[k] = mr_sat32((int64_t)o[k] + (((int64_t)t * d[k] + (1 << 29)) >> 30));
}

/* Unit normal (Q30) at p of object ob, facing against the ray d. */
static void normal_at(const mr_ray_obj *ob, const mr_q16_t p[3], const mr_q30_t d[3],
                      mr_q30_t n[3])
{
    if (ob->kind == MR_RAY_SPHERE) {
        int32_t v[3] = {p[0] - ob->c[0], p[1] - ob->c[1], p[2] - ob->c[2]};
        unit3(v, n);
    } else {
        n[0] = ob->n[0];
        n[1] = ob->n[1];
        n[2] = ob->n[2];
    }
    if (dot3(n, d) > 0) {
        n[0] = -n[0];
        n[1] = -n[1];
        n[2] = -n[2];
    }
}

/* ------------------------------------------------------------------ */
/* Shading                                                              */
/* ------------------------------------------------------------------ */
/* GL colour (Q16 RGB) of object ob at p with unit normal n, shadows
 * included. *cur is the object whose material is installed. */
static void shade(mr_ctx *ctx, int ob, const mr_q16_t p[3], const mr_q30_t n[3],
                  int *cur, mr_q16_t out[3])
{
    mr_state *st = &ctx->st;
    if (*cur != ob) {
        install_material(st, &ctx->ray.obj[ob].mat);
        *cur = ob;
    }
    mr_q16_t eye[4] = {p[0], p[1], p[2], MR_Q16_ONE};
    mr_q16_t nq[3] = {rsh(n[0], 14), rsh(n[1], 14), rsh(n[2], 14)};
    mr_q16_t c[4];
    if (!ctx->ray.obj[ob].lit) {
        /* unlit: the material's diffuse colour stands for the colour */
        const mr_q16_t *df = ctx->ray.obj[ob].mat.diffuse;
        for (int k = 0; k < 3; k++)
            out[k] = df[k] < 0 ? 0 : df[k] > MR_Q16_ONE ? MR_Q16_ONE : df[k];
        return;
    }
    const uint32_t keep = st->enables;
    const uint32_t lights = ctx->ray.obj[ob].lights;
    st->enables = (keep & ~(((1u << MR_MAX_LIGHTS) - 1u) << MR_LIGHT0)) |
                  (lights << MR_LIGHT0);
    uint32_t blocked = 0;
    if (ctx->ray.shadows && lights != 0) {
        mr_q16_t o[3];
        for (int k = 0; k < 3; k++)
            o[k] = mr_sat32((int64_t)p[k] + (n[k] >> 22));
        for (int i = 0; i < MR_MAX_LIGHTS; i++) {
            if (!(lights & (1u << i)))
                continue;
            const mr_light_state *L = &st->light[i];
            mr_q30_t l[3];
            int32_t tmax = RAY_TMAX;
            if (L->position[3] == 0) {
                l[0] = L->vp[0];
                l[1] = L->vp[1];
                l[2] = L->vp[2];
            } else {
                int32_t v[3];
                for (int k = 0; k < 3; k++)
                    v[k] = mr_sat32((int64_t)L->vp[k] - o[k]);
                unit3(v, l);
                int64_t dist = (dot3(v, l) + (1 << 29)) >> 30;
                tmax = dist < RAY_TMAX ? (int32_t)dist : RAY_TMAX;
            }
            if (dot3(l, n) <= 0)
                continue; /* faces away: no diffuse, no specular anyway */
            int32_t t;
            if (nearest(ctx, o, l, RAY_EPS, tmax, &t) >= 0)
                blocked |= 1u << i;
        }
    }
    if (blocked == 0) {
        mr_light_vertex(ctx, eye, nq, 0, c);
        st->enables = keep;
        out[0] = c[0];
        out[1] = c[1];
        out[2] = c[2];
        return;
    }
    /* unblocked lights in full; blocked ones with a zero normal (ambient
     * term only, attenuation and spot included); the scene term once */
    static const mr_q16_t zero[3] = {0, 0, 0};
    mr_q16_t a[4];
    const uint32_t all = st->enables;
    st->enables = all & ~(blocked << MR_LIGHT0);
    mr_light_vertex(ctx, eye, nq, 0, c);
    st->enables = (all & ~(lights << MR_LIGHT0)) | (blocked << MR_LIGHT0);
    mr_light_vertex(ctx, eye, zero, 0, a);
    st->enables = keep;
    for (int k = 0; k < 3; k++) {
        int32_t s = c[k] + a[k] - st->material[0].scene[k];
        if (s < c[k])
            s = c[k];
        out[k] = s > MR_Q16_ONE ? MR_Q16_ONE : s;
    }
}

/* The colour seen along a ray (reflections included). */
static void trace(mr_ctx *ctx, int ob, int32_t t, mr_q16_t o[3], mr_q30_t d[3],
                  int *cur, const mr_q16_t bg[3], mr_q16_t out[3])
{
    int64_t acc[3] = {0, 0, 0};
    int32_t w = MR_Q16_ONE; /* weight of the current ray */
    for (int level = 0;; level++) {
        if (ob < 0) {
            for (int k = 0; k < 3; k++)
                acc[k] += (int64_t)w * bg[k];
            break;
        }
        const mr_ray_obj *obj = &ctx->ray.obj[ob];
        mr_q16_t p[3], col[3];
        mr_q30_t n[3];
        point_at(o, d, t, p);
        normal_at(obj, p, d, n);
        shade(ctx, ob, p, n, cur, col);
        int32_t k = (level < ctx->ray.depth) ? obj->refl : 0;
        int32_t wl = mr_mul_q16(w, MR_Q16_ONE - k);
        for (int c = 0; c < 3; c++)
            acc[c] += (int64_t)wl * col[c];
        if (k == 0)
            break;
        w = mr_mul_q16(w, k);
        /* reflected ray from just off the surface */
        int64_t dn = (dot3(d, n) + (1 << 29)) >> 30; /* Q30 */
        int32_t rd[3];
        for (int c = 0; c < 3; c++) {
            rd[c] = mr_sat32((int64_t)d[c] - ((2 * dn * n[c] + (1 << 29)) >> 30));
            o[c] = mr_sat32((int64_t)p[c] + (n[c] >> 22));
        }
        unit3(rd, d);
        ob = nearest(ctx, o, d, RAY_EPS, RAY_TMAX, &t);
    }
    for (int c = 0; c < 3; c++) {
        int64_t v = (acc[c] + 0x8000) >> 16;
        out[c] = (mr_q16_t)(v < 0 ? 0 : v > MR_Q16_ONE ? MR_Q16_ONE : v);
    }
}

static uint8_t to_u8(mr_q16_t v)
{
    return (uint8_t)(((int64_t)v * 255 + 0x8000) >> 16);
}

void mr_ray_band(mr_ctx *ctx, const mr_rband *rb0)
{
    mr_rband rb = *rb0;
    mr_state *st = &ctx->st;
    rb.flags = 0;
#if MR_CFG_DITHER
    if (MR_ENABLED(ctx, MR_DITHER))
        rb.flags |= MR_RF_DITHER;
#endif
    const mr_q16_t *cc = ctx->frame_clear; /* state of the frame start */
    const mr_q16_t bg[3] = {cc[0], cc[1], cc[2]};
    mr_q16_t P[16];
    mr_get_matrix(ctx, MR_PROJECTION, P);
    const int persp = P[15] == 0;
    if (P[0] == 0 || P[5] == 0 || P[10] == 0)
        return;
    /* near and far distances (eye z = -n .. -f) */
    int64_t zn, zf;
    if (persp) {
        zn = ((int64_t)P[14] * 65536) / ((int64_t)P[10] - MR_Q16_ONE);
        zf = ((int64_t)P[14] * 65536) / ((int64_t)P[10] + MR_Q16_ONE);
    } else {
        zn = (((int64_t)MR_Q16_ONE + P[14]) * 65536) / P[10];
        zf = (((int64_t)P[14] - MR_Q16_ONE) * 65536) / P[10];
    }
    int32_t wcam = persp ? -P[11] : MR_Q16_ONE;
    mr_material_state keep_mat = st->material[0];
    int cur = -1;
    const int W = rb.width, H = ctx->tgt.height_px;
    for (int y = rb.row_lo; y < rb.row_hi; y++) {
        int64_t yn = -((((int64_t)2 * y + 1 - H) * 65536) / H); /* NDC, Q16 */
        for (int x = 0; x < W; x++) {
            int64_t xn = (((int64_t)2 * x + 1 - W) * 65536) / W;
            mr_q16_t o[3];
            mr_q30_t d[3];
            int32_t tmin, tmax;
            if (persp) {
                int32_t v[3];
                v[0] = mr_sat32(((((xn * wcam) >> 16) + P[8]) * 65536) / P[0]);
                v[1] = mr_sat32(((((yn * wcam) >> 16) + P[9]) * 65536) / P[5]);
                v[2] = -MR_Q16_ONE;
                o[0] = o[1] = o[2] = 0;
                unit3(v, d);
                int64_t dz = -(int64_t)d[2]; /* Q30, > 0 */
                int64_t a = (zn * MR_Q30_ONE) / dz, b = (zf * MR_Q30_ONE) / dz;
                tmin = (int32_t)(a > RAY_TMAX ? RAY_TMAX : a);
                tmax = (int32_t)(b > RAY_TMAX ? RAY_TMAX : b);
            } else {
                o[0] = mr_sat32(((xn - P[12]) * 65536) / P[0]);
                o[1] = mr_sat32(((yn - P[13]) * 65536) / P[5]);
                o[2] = 0;
                d[0] = d[1] = 0;
                d[2] = -MR_Q30_ONE;
                tmin = mr_sat32(zn);
                tmax = mr_sat32(zf);
            }
            int32_t t;
            int ob = nearest(ctx, o, d, tmin, tmax, &t);
            if (ob < 0)
                continue; /* the clear colour stays */
            if (rb.depth != NULL) {
                /* window depth of the hit, as mr_geom.c's projection */
                mr_q16_t p[3];
                point_at(o, d, t, p);
                int64_t zc = ((int64_t)P[2] * p[0] + (int64_t)P[6] * p[1] +
                              (int64_t)P[10] * p[2] + ((int64_t)P[14] * 65536)) >> 16;
                int64_t wc = ((int64_t)P[3] * p[0] + (int64_t)P[7] * p[1] +
                              (int64_t)P[11] * p[2] + ((int64_t)P[15] * 65536)) >> 16;
                if (wc < 1)
                    wc = 1;
                int64_t z = ((zc + wc) * 65535 + wc) / (2 * wc);
                rb.depth[(uint32_t)(y - rb.y0) * W + (uint32_t)x] =
                    (mr_z16_t)(z < 0 ? 0 : z > 65535 ? 65535 : z);
            }
            mr_q16_t col[3];
            trace(ctx, ob, t, o, d, &cur, bg, col);
            mr_raster_put(&rb, x, y, to_u8(col[0]), to_u8(col[1]), to_u8(col[2]));
        }
    }
    if (cur >= 0)
        install_material(st, &keep_mat);
}

#endif /* MR_CFG_RAYCAST */
