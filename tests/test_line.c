/*
 * test_line.c - mr_line.c: the exact pixel rule, clip invariance (clip then
 * rasterize == rasterize then crop, 2D, with both clippers), the GL
 * half-open convention, band-height and pass invariance, depth tests,
 * points, and the 3D half through the public pipeline (mr_ortho scenes
 * rendered into a viewport and into a larger one, cropped and compared).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mr_internal.h"
#include "mr_test.h"
#include "mr_testutil.h"

static uint64_t rng_state = 0x1234567887654321ull;
static uint32_t rnd(void) { return mr_test_lcg31(&rng_state); }
static int32_t rnd_range(int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - lo) + 1u;
    uint64_t r = ((uint64_t)rnd() << 31) ^ rnd();
    return (int32_t)(lo + (int64_t)(r % span));
}

/* ------------------------------------------------------------------ */
/* A small frame and band loop over the bin                              */
/* ------------------------------------------------------------------ */
#define MAXW 1024
#define MAXH 768
typedef struct {
    int W, H;
    uint8_t rgb[MAXW * MAXH * 3];
    uint16_t z[MAXW * MAXH];
} image;

static mr_ctx g_ctx;
static uint32_t bin_store[1 << 16];
static image img_a, img_b;
static uint8_t band_rgb[MAXW * MAXH * 3];
static uint16_t band_z[MAXW * MAXH];

static void frame_setup(int W, int H)
{
    memset(&g_ctx, 0, sizeof g_ctx);
    g_ctx.tgt.width_px = (uint16_t)W;
    g_ctx.tgt.height_px = (uint16_t)H;
    g_ctx.tgt.band_rows = (uint16_t)H;
    g_ctx.tgt.format = MR_FMT_RGB888;
    g_ctx.tgt.bin = bin_store;
    g_ctx.tgt.bin_bytes = sizeof bin_store;
    mr_bin_reset(&g_ctx);
    g_ctx.pass_y0 = 0;
    g_ctx.pass_y1 = (int16_t)H;
}

static void image_clear(image *im, int W, int H, uint16_t z)
{
    im->W = W;
    im->H = H;
    memset(im->rgb, 0, (size_t)W * H * 3);
    for (int i = 0; i < W * H; i++)
        im->z[i] = z;
}

/* Rasterizes the bin into im, rows [y0, y1), in bands of band_rows. */
static void render_rows(image *im, int band_rows, int y0, int y1)
{
    int W = im->W;
    for (int b0 = y0; b0 < y1; b0 += band_rows) {
        int b1 = b0 + band_rows < y1 ? b0 + band_rows : y1;
        memcpy(band_rgb, im->rgb + (size_t)b0 * W * 3, (size_t)(b1 - b0) * W * 3);
        memcpy(band_z, im->z + (size_t)b0 * W, (size_t)(b1 - b0) * W * 2);
        mr_rband rb;
        rb.color = band_rgb;
        rb.depth = band_z;
        rb.pitch = (uint32_t)W * 3;
        rb.width = (uint16_t)W;
        rb.y0 = (int16_t)b0;
        rb.row_lo = (int16_t)b0;
        rb.row_hi = (int16_t)b1;
        rb.format = MR_FMT_RGB888;
        rb.flags = 0;
        for (uint16_t i = 0; i < g_ctx.bin_pn; i++) {
            const mr_bprim *p = mr_bin_prim(&g_ctx, i);
            unsigned kind = p->v[0] >> MR_BK_SHIFT;
            if (kind == MR_BK_STATE)
                rb.flags = (uint32_t)p->v[1] | ((uint32_t)p->v[2] << 16);
            else if (kind == MR_BK_LINE)
                mr_line_draw(&rb, &g_ctx, p);
            else if (kind == MR_BK_POINT)
                mr_line_point(&rb, mr_bin_vert(&g_ctx, p->v[0] & MR_BV_MASK));
        }
        memcpy(im->rgb + (size_t)b0 * W * 3, band_rgb, (size_t)(b1 - b0) * W * 3);
        memcpy(im->z + (size_t)b0 * W, band_z, (size_t)(b1 - b0) * W * 2);
    }
}

/* ------------------------------------------------------------------ */
/* The reference: the pixel rule written down directly                  */
/* ------------------------------------------------------------------ */
static int64_t fdiv(int64_t a, int64_t b)
{
    if (b < 0) {
        a = -a;
        b = -b;
    }
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

typedef struct {
    int32_t xa, ya, xb, yb; /* Q4 */
    uint16_t za, zb;
    uint8_t ca[3], cb[3];
} seg;

/* Calls put(x, y, z, rgb) for every pixel of the line (no window). */
typedef void (*put_fn)(void *u, int64_t x, int64_t y, uint32_t z, const uint8_t rgb[3]);
static void ref_line(const seg *s, int flat, const uint8_t cf[3], put_fn put, void *u)
{
    int64_t dx = (int64_t)s->xb - s->xa, dy = (int64_t)s->yb - s->ya;
    int ymaj = (dy < 0 ? -dy : dy) > (dx < 0 ? -dx : dx);
    int64_t pa = ymaj ? s->ya : s->xa, pb = ymaj ? s->yb : s->xb;
    int64_t qa = ymaj ? s->xa : s->ya, qb = ymaj ? s->xb : s->yb;
    if (pa == pb)
        return;
    int64_t D = pb > pa ? pb - pa : pa - pb;
    int64_t kmin = fdiv(pa < pb ? pa : pb, 16) - 1, kmax = fdiv(pa < pb ? pb : pa, 16) + 1;
    for (int64_t k = kmin; k <= kmax; k++) {
        int64_t c = 16 * k + 8;
        int in = pb > pa ? (c >= pa && c < pb) : (c > pb && c <= pa);
        if (!in)
            continue;
        /* q(c) = qa + (c - pa) (qb - qa) / (pb - pa) */
        int64_t m = fdiv(qa * (pb - pa) + (c - pa) * (qb - qa), 16 * (pb - pa));
        int64_t uu = c > pa ? c - pa : pa - c;
        uint32_t z = (uint32_t)((s->za * (D - uu) + s->zb * uu + D / 2) / D);
        uint8_t rgb[3];
        for (int i = 0; i < 3; i++)
            rgb[i] = flat ? cf[i]
                          : (uint8_t)((s->ca[i] * (D - uu) + s->cb[i] * uu + D / 2) / D);
        if (ymaj)
            put(u, m, k, z, rgb);
        else
            put(u, k, m, z, rgb);
    }
}

typedef struct {
    image *im;
    int ox, oy;      /* image pixel = line pixel - (ox, oy) */
    int ztest, zwrite;
    long count;
} ref_target;

static void ref_put(void *u, int64_t x, int64_t y, uint32_t z, const uint8_t rgb[3])
{
    ref_target *t = u;
    x -= t->ox;
    y -= t->oy;
    if (x < 0 || y < 0 || x >= t->im->W || y >= t->im->H)
        return;
    size_t i = (size_t)y * t->im->W + (size_t)x;
    if (t->ztest) {
        if (z >= t->im->z[i])
            return;
        if (t->zwrite)
            t->im->z[i] = (uint16_t)z;
    }
    memcpy(t->im->rgb + i * 3, rgb, 3);
    t->count++;
}

static int images_equal(const image *a, const image *b, int ox, int oy, int *bad_x, int *bad_y)
{
    /* a (W x H) against the window of b at (ox, oy) */
    for (int y = 0; y < a->H; y++)
        for (int x = 0; x < a->W; x++) {
            const uint8_t *pa = a->rgb + ((size_t)y * a->W + x) * 3;
            const uint8_t *pb = b->rgb + ((size_t)(y + oy) * b->W + (x + ox)) * 3;
            if (memcmp(pa, pb, 3) != 0 ||
                a->z[(size_t)y * a->W + x] != b->z[(size_t)(y + oy) * b->W + (x + ox)]) {
                *bad_x = x;
                *bad_y = y;
                return 0;
            }
        }
    return 1;
}

static void rand_colour(uint8_t c[3])
{
    c[0] = (uint8_t)rnd();
    c[1] = (uint8_t)rnd();
    c[2] = (uint8_t)rnd();
    if (c[0] == 0 && c[1] == 0 && c[2] == 0)
        c[0] = 1; /* never the background */
}

static int bin_seg(const seg *s, int clipper, int flat_second)
{
    int32_t a[2] = {s->xa, s->ya}, b[2] = {s->xb, s->yb};
    return mr_line_bin_q4(&g_ctx, a, b, s->za, s->zb, s->ca, s->cb,
                          flat_second ? s->cb : s->ca, clipper);
}

/* A random segment of one of the interesting kinds for a W x H window. */
static void rand_seg(seg *s, int W, int H, int kind)
{
    int32_t W16 = 16 * W, H16 = 16 * H;
    int sub = kind & 1; /* sub-pixel ends, else pixel centres */
    int k = kind >> 1;
    int32_t c[4];
    switch (k % 9) {
    case 0: /* near the window */
        c[0] = rnd_range(-W16, 2 * W16); c[1] = rnd_range(-H16, 2 * H16);
        c[2] = rnd_range(-W16, 2 * W16); c[3] = rnd_range(-H16, 2 * H16);
        break;
    case 1: /* huge */
        for (int i = 0; i < 4; i++)
            c[i] = rnd_range(-MR_LINE_Q4_MAX + 16, MR_LINE_Q4_MAX - 16);
        break;
    case 2: /* zero length */
        c[0] = c[2] = rnd_range(-W16, 2 * W16);
        c[1] = c[3] = rnd_range(-H16, 2 * H16);
        break;
    case 3: /* along a window edge */ {
        int e = rnd() % 4;
        int32_t v = e == 0 ? 0 : e == 1 ? W16 : e == 2 ? 8 : W16 - 8;
        if (rnd() & 1) {
            c[0] = c[2] = v;
            c[1] = rnd_range(-H16, 2 * H16);
            c[3] = rnd_range(-H16, 2 * H16);
        } else {
            v = e == 0 ? 0 : e == 1 ? H16 : e == 2 ? 8 : H16 - 8;
            c[1] = c[3] = v;
            c[0] = rnd_range(-W16, 2 * W16);
            c[2] = rnd_range(-W16, 2 * W16);
        }
        sub = 1; /* keep the exact edge coordinate */
        break;
    }
    case 4: /* through a window corner exactly */ {
        int32_t cx = (rnd() & 1) ? 0 : W16, cy = (rnd() & 1) ? 0 : H16;
        int32_t ddx = rnd_range(-64, 64), ddy = rnd_range(-64, 64);
        int32_t f0 = rnd_range(1, 40), f1 = rnd_range(1, 40);
        c[0] = cx - ddx * f0; c[1] = cy - ddy * f0;
        c[2] = cx + ddx * f1; c[3] = cy + ddy * f1;
        sub = 1;
        break;
    }
    case 5: /* vertical */
        c[0] = c[2] = rnd_range(-32, W16 + 32);
        c[1] = rnd_range(-H16, 2 * H16); c[3] = rnd_range(-H16, 2 * H16);
        break;
    case 6: /* horizontal */
        c[1] = c[3] = rnd_range(-32, H16 + 32);
        c[0] = rnd_range(-W16, 2 * W16); c[2] = rnd_range(-W16, 2 * W16);
        break;
    case 7: /* diagonal (|dx| == |dy|: the x-major tie) */ {
        int32_t d = rnd_range(-3 * W16, 3 * W16);
        c[0] = rnd_range(-W16, 2 * W16); c[1] = rnd_range(-H16, 2 * H16);
        c[2] = c[0] + d; c[3] = c[1] + ((rnd() & 1) ? d : -d);
        break;
    }
    default: /* long, from far outside on one side to far on the other */
        if (rnd() & 1) {
            c[0] = rnd_range(-200 * W16, -W16); c[1] = rnd_range(-H16, 2 * H16);
            c[2] = rnd_range(2 * W16, 200 * W16); c[3] = rnd_range(-H16, 2 * H16);
        } else {
            c[1] = rnd_range(-200 * H16, -H16); c[0] = rnd_range(-W16, 2 * W16);
            c[3] = rnd_range(2 * H16, 200 * H16); c[2] = rnd_range(-W16, 2 * W16);
        }
        break;
    }
    for (int i = 0; i < 4; i++) {
        if (c[i] > MR_LINE_Q4_MAX) c[i] = MR_LINE_Q4_MAX;
        if (c[i] < -MR_LINE_Q4_MAX) c[i] = -MR_LINE_Q4_MAX;
        if (!sub)
            c[i] = (c[i] & ~15) + 8 > MR_LINE_Q4_MAX ? c[i] & ~15 : (c[i] & ~15) + 8;
    }
    s->xa = c[0]; s->ya = c[1]; s->xb = c[2]; s->yb = c[3];
    s->za = (uint16_t)rnd(); s->zb = (uint16_t)rnd();
    rand_colour(s->ca);
    rand_colour(s->cb);
}

/* ------------------------------------------------------------------ */
/* Fixed cases of the rule                                              */
/* ------------------------------------------------------------------ */
static int count_px(const image *im)
{
    int n = 0;
    for (int i = 0; i < im->W * im->H; i++)
        n += im->rgb[i * 3] | im->rgb[i * 3 + 1] | im->rgb[i * 3 + 2] ? 1 : 0;
    return n;
}
static int px_set(const image *im, int x, int y)
{
    const uint8_t *p = im->rgb + ((size_t)y * im->W + x) * 3;
    return p[0] | p[1] | p[2];
}

static void draw_one(int W, int H, int32_t xa, int32_t ya, int32_t xb, int32_t yb)
{
    frame_setup(W, H);
    image_clear(&img_a, W, H, 65535);
    seg s = {xa, ya, xb, yb, 0, 0, {255, 255, 255}, {255, 255, 255}};
    bin_seg(&s, MR_LINE_CLIP_LB, 1);
    render_rows(&img_a, H, 0, H);
}

static void t_rule_basics(void)
{
    /* horizontal through pixel centres: first pixel in, last out */
    draw_one(16, 8, 16 * 2 + 8, 16 * 3 + 8, 16 * 9 + 8, 16 * 3 + 8);
    MR_CHECK(count_px(&img_a) == 7);
    MR_CHECK(px_set(&img_a, 2, 3) && px_set(&img_a, 8, 3) && !px_set(&img_a, 9, 3));
    /* the reverse covers 9..3 */
    draw_one(16, 8, 16 * 9 + 8, 16 * 3 + 8, 16 * 2 + 8, 16 * 3 + 8);
    MR_CHECK(count_px(&img_a) == 7);
    MR_CHECK(px_set(&img_a, 9, 3) && px_set(&img_a, 3, 3) && !px_set(&img_a, 2, 3));
    /* zero length: nothing */
    draw_one(16, 8, 40, 40, 40, 40);
    MR_CHECK(count_px(&img_a) == 0);
    /* a diagonal: one pixel per column */
    draw_one(16, 16, 8, 8, 16 * 10 + 8, 16 * 10 + 8);
    MR_CHECK(count_px(&img_a) == 10);
    for (int i = 0; i < 10; i++)
        MR_CHECK(px_set(&img_a, i, i));
    /* vertical on a pixel boundary (x = 3.0) draws column 3 */
    draw_one(8, 8, 48, 8, 48, 16 * 6 + 8);
    MR_CHECK(count_px(&img_a) == 6);
    MR_CHECK(px_set(&img_a, 3, 0) && px_set(&img_a, 3, 5));
    /* sub-pixel: from (1.0, 1.0) to (4.0, 1.0): centres 1.5, 2.5, 3.5 */
    draw_one(8, 8, 16, 16, 64, 16);
    MR_CHECK(count_px(&img_a) == 3 && px_set(&img_a, 1, 1) && px_set(&img_a, 3, 1));
    /* short line between centres: (1.4, 1.5) to (1.6, 1.5) covers 1 */
    draw_one(8, 8, 22, 24, 26, 24);
    MR_CHECK(count_px(&img_a) == 1 && px_set(&img_a, 1, 1));
    /* and (1.6, 1.5) to (2.4, 1.5) covers nothing (no centre crossed) */
    draw_one(8, 8, 26, 24, 38, 24);
    MR_CHECK(count_px(&img_a) == 0);
}

/* ------------------------------------------------------------------ */
/* Clip invariance, 2D                                                   */
/* ------------------------------------------------------------------ */
static void t_clip_invariance_reference(void)
{
    int bad = 0, n = 0, drawn = 0;
    for (int it = 0; it < 6000; it++) {
        int W = (it % 7 == 0) ? rnd_range(1, 4) : rnd_range(5, 97);
        int H = (it % 11 == 0) ? rnd_range(1, 4) : rnd_range(5, 83);
        seg s;
        rand_seg(&s, W, H, it % 18);
        int clipper = (it >> 1) & 1 ? MR_LINE_CLIP_CS : MR_LINE_CLIP_LB;
        int flat = (it % 5) == 0;
        frame_setup(W, H);
        image_clear(&img_a, W, H, 65535);
        mr_bin_state(&g_ctx, flat ? MR_RF_FLAT : 0);
        int r = bin_seg(&s, clipper, 1);
        MR_CHECK(r >= 0);
        render_rows(&img_a, H, 0, H);
        image_clear(&img_b, W, H, 65535);
        ref_target t = {&img_b, 0, 0, 0, 0, 0};
        ref_line(&s, flat, s.cb, ref_put, &t);
        int bx, by;
        n++;
        drawn += t.count > 0;
        if ((r == 1) != (t.count > 0) || !images_equal(&img_a, &img_b, 0, 0, &bx, &by)) {
            if (bad++ < 5)
                fprintf(stderr, "  %dx%d line (%d,%d)-(%d,%d) clipper %d: r %d, ref %ld px, "
                        "first difference at %d,%d\n", W, H, s.xa, s.ya, s.xb, s.yb,
                        clipper, r, t.count, bx, by);
        }
    }
    MR_CHECKF(bad == 0, "%d of %d lines differ from the reference", bad, n);
    MR_CHECK(drawn > n / 4);
}

/* Clip then rasterize (window W x H) against rasterize in a larger frame
 * (the window at (ox, oy)) then crop, both with mr_line.c. */
static void t_clip_invariance_crop(void)
{
    int bad = 0, n = 0;
    for (int it = 0; it < 1500; it++) {
        int W = rnd_range(1, 200), H = rnd_range(1, 160);
        int BW = MAXW, BH = MAXH;
        int ox = rnd_range(0, BW - W), oy = rnd_range(0, BH - H);
        seg s;
        rand_seg(&s, W, H, it % 18);
        /* keep it inside the big frame's coordinate range after the shift */
        seg big = s;
        big.xa += 16 * ox; big.xb += 16 * ox; big.ya += 16 * oy; big.yb += 16 * oy;
        if (big.xa > MR_LINE_Q4_MAX || big.xb > MR_LINE_Q4_MAX || big.ya > MR_LINE_Q4_MAX ||
            big.yb > MR_LINE_Q4_MAX)
            continue;
        int flat = it & 1;
        frame_setup(W, H);
        image_clear(&img_a, W, H, 65535);
        mr_bin_state(&g_ctx, flat ? MR_RF_FLAT : 0);
        bin_seg(&s, (it >> 1) & 1, 0);
        render_rows(&img_a, H, 0, H);
        frame_setup(BW, BH);
        image_clear(&img_b, BW, BH, 65535);
        mr_bin_state(&g_ctx, flat ? MR_RF_FLAT : 0);
        bin_seg(&big, (it >> 2) & 1, 0);
        render_rows(&img_b, 64, 0, BH);
        int bx, by;
        n++;
        if (!images_equal(&img_a, &img_b, ox, oy, &bx, &by)) {
            if (bad++ < 5)
                fprintf(stderr, "  %dx%d at %d,%d line (%d,%d)-(%d,%d): first difference at %d,%d\n",
                        W, H, ox, oy, s.xa, s.ya, s.xb, s.yb, bx, by);
        }
    }
    MR_CHECKF(bad == 0, "%d of %d cropped lines differ", bad, n);
}

/* The Q16 entry point snaps to Q4 and clips like the Q4 one. */
static void t_line_bin_q16(void)
{
    int bad = 0;
    for (int it = 0; it < 500; it++) {
        int W = rnd_range(8, 120), H = rnd_range(8, 90);
        mr_q16_t a[3] = {rnd_range(-MR_Q16_INT(3 * W), MR_Q16_INT(4 * W)),
                         rnd_range(-MR_Q16_INT(3 * H), MR_Q16_INT(4 * H)),
                         rnd_range(0, MR_Q16_ONE)};
        mr_q16_t b[3] = {rnd_range(-MR_Q16_INT(3 * W), MR_Q16_INT(4 * W)),
                         rnd_range(-MR_Q16_INT(3 * H), MR_Q16_INT(4 * H)),
                         rnd_range(0, MR_Q16_ONE)};
        uint8_t ca[3], cb[3];
        rand_colour(ca);
        rand_colour(cb);
        frame_setup(W, H);
        image_clear(&img_a, W, H, 65535);
        mr_line_bin(&g_ctx, a, b, ca, cb, 1);
        render_rows(&img_a, 5, 0, H);
        seg s = {(a[0] + 2048) >> 12, (a[1] + 2048) >> 12, (b[0] + 2048) >> 12,
                 (b[1] + 2048) >> 12,
                 (uint16_t)(((int64_t)a[2] * 65535 + 0x8000) >> 16),
                 (uint16_t)(((int64_t)b[2] * 65535 + 0x8000) >> 16),
                 {ca[0], ca[1], ca[2]}, {cb[0], cb[1], cb[2]}};
        image_clear(&img_b, W, H, 65535);
        ref_target t = {&img_b, 0, 0, 0, 0, 0};
        ref_line(&s, 0, cb, ref_put, &t);
        int bx, by;
        if (!images_equal(&img_a, &img_b, 0, 0, &bx, &by))
            bad++;
    }
    MR_CHECKF(bad == 0, "%d Q16 lines differ", bad);
    /* the flat colour is the provoking end's */
    frame_setup(8, 8);
    image_clear(&img_a, 8, 8, 65535);
    mr_bin_state(&g_ctx, MR_RF_FLAT);
    mr_q16_t a[3] = {MR_Q16(0.5), MR_Q16(0.5), 0}, b[3] = {MR_Q16(7.5), MR_Q16(0.5), 0};
    uint8_t c1[3] = {10, 20, 30}, c2[3] = {40, 50, 60};
    mr_line_bin(&g_ctx, a, b, c1, c2, 1);
    a[1] = b[1] = MR_Q16(2.5);
    mr_line_bin(&g_ctx, a, b, c1, c2, 0);
    render_rows(&img_a, 8, 0, 8);
    MR_CHECK(memcmp(img_a.rgb + (0 * 8 + 3) * 3, c2, 3) == 0);
    MR_CHECK(memcmp(img_a.rgb + (2 * 8 + 5) * 3, c1, 3) == 0);
}

/* ------------------------------------------------------------------ */
/* GL half-open convention                                              */
/* ------------------------------------------------------------------ */
typedef struct {
    uint8_t cnt[MAXW * MAXH];
    int W, H;
} counter;
static counter cov;

static void count_put(void *u, int64_t x, int64_t y, uint32_t z, const uint8_t rgb[3])
{
    counter *c = u;
    (void)z;
    (void)rgb;
    if (x >= 0 && y >= 0 && x < c->W && y < c->H)
        c->cnt[y * c->W + x]++;
}

/* Renders one segment alone with mr_line.c and adds its pixels to cov. */
static void cover_seg(const seg *s, int W, int H)
{
    frame_setup(W, H);
    image_clear(&img_a, W, H, 65535);
    bin_seg(s, MR_LINE_CLIP_LB, 1);
    render_rows(&img_a, H, 0, H);
    for (int i = 0; i < W * H; i++)
        cov.cnt[i] += px_set(&img_a, i % W, i / W) ? 1 : 0;
}

static void t_strip_shared_vertices(void)
{
    /* strips and loops through pixel centres: the pixel of every shared
     * vertex is drawn exactly once, each segment draws max(|dx|, |dy|) */
    int W = 64, H = 48, bad = 0;
    for (int it = 0; it < 300; it++) {
        int N = rnd_range(2, 12), loop = it & 1;
        int32_t vx[14], vy[14];
        for (int i = 0; i < N; i++) {
            vx[i] = rnd_range(-4, W + 3);
            vy[i] = rnd_range(-4, H + 3);
        }
        for (int i = loop ? 0 : 1; i < (loop ? N : N - 1); i++) {
            int x = vx[i], y = vy[i];
            int prev = (i + N - 1) % N, next = (i + 1) % N;
            if (x < 0 || y < 0 || x >= W || y >= H)
                continue;
            /* the two segments meeting at vertex i, alone: the vertex pixel
             * comes from the outgoing one only (whatever the turn) */
            memset(cov.cnt, 0, sizeof cov.cnt);
            cov.W = W;
            cov.H = H;
            seg in = {16 * vx[prev] + 8, 16 * vy[prev] + 8, 16 * x + 8, 16 * y + 8,
                      0, 0, {255, 255, 255}, {255, 255, 255}};
            seg out = {16 * x + 8, 16 * y + 8, 16 * vx[next] + 8, 16 * vy[next] + 8,
                       0, 0, {255, 255, 255}, {255, 255, 255}};
            cover_seg(&in, W, H);
            int from_in = cov.cnt[y * W + x];
            cover_seg(&out, W, H);
            int total = cov.cnt[y * W + x];
            int out_len = vx[next] != x || vy[next] != y;
            if (from_in != 0 || total != out_len)
                bad++;
        }
    }
    MR_CHECKF(bad == 0, "%d shared vertices not drawn exactly once", bad);

    /* a segment between pixel centres draws max(|dx|, |dy|) pixels */
    for (int it = 0; it < 300; it++) {
        int x0 = rnd_range(0, W - 1), y0 = rnd_range(0, H - 1);
        int x1 = rnd_range(0, W - 1), y1 = rnd_range(0, H - 1);
        draw_one(W, H, 16 * x0 + 8, 16 * y0 + 8, 16 * x1 + 8, 16 * y1 + 8);
        int adx = abs(x1 - x0), ady = abs(y1 - y0);
        MR_CHECK(count_px(&img_a) == (adx > ady ? adx : ady));
        if (adx || ady)
            MR_CHECK(px_set(&img_a, x0, y0) && !px_set(&img_a, x1, y1));
    }
}

static int64_t gcd64(int64_t a, int64_t b)
{
    a = a < 0 ? -a : a;
    b = b < 0 ? -b : b;
    while (b) {
        int64_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* A line cut at points exactly on it into a strip of N pieces covers the
 * same pixels as the whole line, each once (also with sub-pixel ends). */
static void t_strip_collinear(void)
{
    int W = 80, H = 60, bad = 0;
    for (int it = 0; it < 400; it++) {
        int32_t ax = rnd_range(-160, 16 * W + 160), ay = rnd_range(-160, 16 * H + 160);
        int32_t dx = rnd_range(-600, 600), dy = rnd_range(-600, 600);
        int64_t g = gcd64(dx, dy);
        if (g == 0)
            continue;
        int32_t sx = (int32_t)(dx / g), sy = (int32_t)(dy / g);
        int steps = (int)g;
        /* pieces at random lattice points along the line */
        int cuts[10], nc = rnd_range(1, 8 < steps ? 8 : steps);
        for (int i = 0; i < nc; i++)
            cuts[i] = rnd_range(1, steps);
        /* sort */
        for (int i = 0; i < nc; i++)
            for (int j = i + 1; j < nc; j++)
                if (cuts[j] < cuts[i]) { int t = cuts[i]; cuts[i] = cuts[j]; cuts[j] = t; }
        memset(cov.cnt, 0, sizeof cov.cnt);
        cov.W = W;
        cov.H = H;
        int prev = 0;
        for (int i = 0; i <= nc; i++) {
            int cur = i < nc ? cuts[i] : steps;
            seg s = {ax + sx * prev, ay + sy * prev, ax + sx * cur, ay + sy * cur,
                     0, 0, {255, 255, 255}, {255, 255, 255}};
            cover_seg(&s, W, H);
            prev = cur;
        }
        /* the whole line */
        static counter whole;
        memset(whole.cnt, 0, sizeof whole.cnt);
        whole.W = W;
        whole.H = H;
        seg s = {ax, ay, ax + dx, ay + dy, 0, 0, {255, 255, 255}, {255, 255, 255}};
        ref_line(&s, 1, s.ca, count_put, &whole);
        if (memcmp(whole.cnt, cov.cnt, (size_t)W * H) != 0)
            bad++;
    }
    MR_CHECKF(bad == 0, "%d split lines differ from the whole", bad);
}

/* ------------------------------------------------------------------ */
/* Band height and pass invariance                                      */
/* ------------------------------------------------------------------ */
static void t_band_invariance(void)
{
    static const int heights[] = {1, 2, 3, 5, 7, 16, 33, 64, 1000};
    int bad = 0;
    for (int it = 0; it < 60; it++) {
        int W = rnd_range(1, 160), H = rnd_range(1, 120);
        int nl = rnd_range(1, 60);
        seg lines[60];
        for (int i = 0; i < nl; i++)
            rand_seg(&lines[i], W, H, (int)(rnd() % 18));
        uint32_t flags = (it & 1) ? (MR_RF_DEPTH_TEST | MR_RF_DEPTH_WRITE) : 0;
        if (it & 2)
            flags |= MR_RF_FLAT;
        frame_setup(W, H);
        mr_bin_state(&g_ctx, flags);
        for (int i = 0; i < nl; i++)
            bin_seg(&lines[i], (int)(rnd() & 1), 1);
        image_clear(&img_b, W, H, 65535);
        render_rows(&img_b, H, 0, H);
        /* mr_line_rows: exactly the rows each record draws */
        for (uint16_t i = 0; i < g_ctx.bin_pn; i++) {
            const mr_bprim *p = mr_bin_prim(&g_ctx, i);
            if ((p->v[0] >> MR_BK_SHIFT) != MR_BK_LINE)
                continue;
            int r0, r1, lo = 1 << 30, hi = -1;
            mr_line_rows(&g_ctx, p, &r0, &r1);
            for (int y = 0; y < H; y++) {
                static uint8_t rowbuf[MAXW * 3];
                static uint16_t zbuf[MAXW];
                memset(rowbuf, 0, sizeof rowbuf);
                for (int x = 0; x < W; x++)
                    zbuf[x] = 65535;
                mr_rband rb = {rowbuf, zbuf, (uint32_t)W * 3, (uint16_t)W, (int16_t)y,
                               (int16_t)y, (int16_t)(y + 1), MR_FMT_RGB888, MR_RF_FLAT};
                mr_line_draw(&rb, &g_ctx, p);
                for (int x = 0; x < W; x++)
                    if (rowbuf[3 * x] | rowbuf[3 * x + 1] | rowbuf[3 * x + 2]) {
                        lo = y < lo ? y : lo;
                        hi = y;
                    }
            }
            if (hi >= 0 && (r0 != lo || r1 != hi))
                bad++;
        }
        for (unsigned h = 0; h < sizeof heights / sizeof heights[0]; h++) {
            image_clear(&img_a, W, H, 65535);
            render_rows(&img_a, heights[h], 0, H);
            int bx, by;
            if (!images_equal(&img_a, &img_b, 0, 0, &bx, &by))
                bad++;
        }
        /* passes: binning only rows [p0, p1) gives those rows exactly */
        for (int k = 0; k < 4; k++) {
            int p0 = rnd_range(0, H - 1), p1 = rnd_range(p0 + 1, H);
            frame_setup(W, H);
            g_ctx.pass_y0 = (int16_t)p0;
            g_ctx.pass_y1 = (int16_t)p1;
            mr_bin_state(&g_ctx, flags);
            for (int i = 0; i < nl; i++)
                bin_seg(&lines[i], (int)(rnd() & 1), 1);
            image_clear(&img_a, W, H, 65535);
            render_rows(&img_a, rnd_range(1, 9), p0, p1);
            for (int y = p0; y < p1; y++)
                if (memcmp(img_a.rgb + (size_t)y * W * 3, img_b.rgb + (size_t)y * W * 3,
                           (size_t)W * 3) != 0)
                    bad++;
            /* no record outside the pass: everything binned touches it */
            frame_setup(W, H);
            g_ctx.pass_y0 = (int16_t)p0;
            g_ctx.pass_y1 = (int16_t)p1;
            for (int i = 0; i < nl; i++)
                if (bin_seg(&lines[i], 0, 1) == 1) {
                    int touches = 0;
                    image_clear(&img_a, W, H, 65535);
                    frame_setup(W, H);
                    bin_seg(&lines[i], 0, 1);
                    render_rows(&img_a, H, 0, H);
                    for (int y = p0; y < p1 && !touches; y++)
                        for (int x = 0; x < W && !touches; x++)
                            touches = px_set(&img_a, x, y);
                    if (!touches)
                        bad++;
                    frame_setup(W, H);
                    g_ctx.pass_y0 = (int16_t)p0;
                    g_ctx.pass_y1 = (int16_t)p1;
                }
        }
    }
    MR_CHECKF(bad == 0, "%d band / pass renderings differ", bad);
}

/* ------------------------------------------------------------------ */
/* Depth                                                                */
/* ------------------------------------------------------------------ */
static void t_depth(void)
{
    int bad = 0;
    for (int it = 0; it < 400; it++) {
        int W = rnd_range(4, 90), H = rnd_range(4, 70);
        int write = it & 1;
        seg s;
        rand_seg(&s, W, H, (int)(rnd() % 18));
        frame_setup(W, H);
        mr_bin_state(&g_ctx, MR_RF_DEPTH_TEST | (write ? MR_RF_DEPTH_WRITE : 0));
        bin_seg(&s, (int)(rnd() & 1), 1);
        /* a depth pattern: vertical stripes of random depths */
        image_clear(&img_a, W, H, 65535);
        image_clear(&img_b, W, H, 65535);
        for (int x = 0; x < W; x++) {
            uint16_t d = (uint16_t)rnd();
            for (int y = 0; y < H; y++)
                img_a.z[y * W + x] = img_b.z[y * W + x] = d;
        }
        render_rows(&img_a, rnd_range(1, 8), 0, H);
        ref_target t = {&img_b, 0, 0, 1, write, 0};
        ref_line(&s, 0, s.cb, ref_put, &t);
        int bx, by;
        if (!images_equal(&img_a, &img_b, 0, 0, &bx, &by))
            bad++;
    }
    MR_CHECKF(bad == 0, "%d depth-tested lines differ", bad);
    /* the test is GL_LESS: an equal depth fails */
    frame_setup(8, 4);
    mr_bin_state(&g_ctx, MR_RF_DEPTH_TEST | MR_RF_DEPTH_WRITE);
    seg s = {8, 8, 16 * 8 - 8, 8, 1000, 1000, {255, 255, 255}, {255, 255, 255}};
    bin_seg(&s, 0, 1);
    image_clear(&img_a, 8, 4, 1000);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 0);
    image_clear(&img_a, 8, 4, 1001);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 7 && img_a.z[3] == 1000);
    /* without the depth test: drawn, depth untouched */
    frame_setup(8, 4);
    mr_bin_state(&g_ctx, MR_RF_DEPTH_WRITE);
    bin_seg(&s, 0, 1);
    image_clear(&img_a, 8, 4, 10);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 7 && img_a.z[3] == 10);
    /* 2D primitives ignore depth */
    frame_setup(8, 4);
    mr_bin_state(&g_ctx, MR_RF_DEPTH_TEST | MR_RF_DEPTH_WRITE | MR_RF_2D);
    bin_seg(&s, 0, 1);
    image_clear(&img_a, 8, 4, 10);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 7 && img_a.z[3] == 10);
}

/* ------------------------------------------------------------------ */
/* Points                                                               */
/* ------------------------------------------------------------------ */
static void t_points(void)
{
    frame_setup(10, 6);
    image_clear(&img_a, 10, 6, 65535);
    uint8_t c[3] = {9, 8, 7};
    mr_q16_t p1[3] = {MR_Q16(3.0), MR_Q16(2.0), 0};       /* pixel (3, 2) */
    mr_q16_t p2[3] = {MR_Q16(5.96), MR_Q16(4.9), 0};      /* (5, 4) after the Q4 snap */
    mr_q16_t p3[3] = {MR_Q16(-0.1), MR_Q16(1.0), 0};      /* outside */
    mr_q16_t p4[3] = {MR_Q16(10.0), MR_Q16(1.0), 0};      /* outside (x = W) */
    mr_q16_t p5[3] = {MR_Q16(9.99), MR_Q16(5.99), 0};     /* (9, 5) or outside after snap */
    MR_CHECK(mr_line_bin_point(&g_ctx, p1, c) == 1);
    MR_CHECK(mr_line_bin_point(&g_ctx, p2, c) == 1);
    MR_CHECK(mr_line_bin_point(&g_ctx, p3, c) == 0);
    MR_CHECK(mr_line_bin_point(&g_ctx, p4, c) == 0);
    int r5 = mr_line_bin_point(&g_ctx, p5, c);
    MR_CHECK(r5 == 0); /* 9.99 snaps to 10.0: outside */
    render_rows(&img_a, 1, 0, 6);
    MR_CHECK(count_px(&img_a) == 2);
    MR_CHECK(px_set(&img_a, 3, 2) && px_set(&img_a, 5, 4));
    /* depth test */
    frame_setup(4, 4);
    mr_bin_state(&g_ctx, MR_RF_DEPTH_TEST | MR_RF_DEPTH_WRITE);
    mr_q16_t q[3] = {MR_Q16(1.5), MR_Q16(1.5), MR_Q16(0.5)};
    mr_line_bin_point(&g_ctx, q, c);
    image_clear(&img_a, 4, 4, 20000);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 0);
    image_clear(&img_a, 4, 4, 40000);
    render_rows(&img_a, 4, 0, 4);
    MR_CHECK(count_px(&img_a) == 1 && img_a.z[1 * 4 + 1] == 32768);
}

/* Bin full: -1 and the flag, never a partial record. */
static void t_bin_full(void)
{
    frame_setup(32, 32);
    g_ctx.tgt.bin_bytes = MR_BIN_BYTES(7, 3);
    mr_bin_reset(&g_ctx);
    seg s = {8, 8, 400, 300, 0, 0, {1, 2, 3}, {4, 5, 6}};
    MR_CHECK(bin_seg(&s, 0, 1) == 1);
    MR_CHECK(bin_seg(&s, 0, 1) == 1);
    MR_CHECK(bin_seg(&s, 0, 1) == -1);
    MR_CHECK(g_ctx.bin_full);
    MR_CHECK(g_ctx.bin_pn == 2);
}

/* ------------------------------------------------------------------ */
/* The 3D half: the public pipeline, viewport edges                      */
/* ------------------------------------------------------------------ */
typedef struct {
    int mode, flat, first, depth, nv;
    mr_q16_t v[16][3];
    uint8_t c[16][3];
} batch3;
typedef struct {
    int nb;
    batch3 b[24];
    mr_q16_t l, r, bo, t; /* ortho volume */
} scene3;

static void draw3(mr_ctx *c, void *user)
{
    const scene3 *sc = user;
    mr_matrix_mode(c, MR_PROJECTION);
    mr_load_identity(c);
    mr_ortho(c, sc->l, sc->r, sc->bo, sc->t, MR_Q16(-1), MR_Q16(1));
    mr_matrix_mode(c, MR_MODELVIEW);
    mr_load_identity(c);
    for (int i = 0; i < sc->nb; i++) {
        const batch3 *b = &sc->b[i];
        mr_shade_model(c, b->flat ? MR_FLAT : MR_SMOOTH);
        mr_provoking_vertex(c, b->first ? MR_FIRST_VERTEX_CONVENTION : MR_LAST_VERTEX_CONVENTION);
        if (b->depth)
            mr_enable(c, MR_DEPTH_TEST);
        else
            mr_disable(c, MR_DEPTH_TEST);
        mr_begin(c, b->mode);
        for (int k = 0; k < b->nv; k++) {
            mr_color4(c, (mr_q16_t)(b->c[k][0] * 65536 / 255), (mr_q16_t)(b->c[k][1] * 65536 / 255),
                      (mr_q16_t)(b->c[k][2] * 65536 / 255), MR_Q16_ONE);
            mr_vertex3(c, b->v[k][0], b->v[k][1], b->v[k][2]);
        }
        mr_end(c);
    }
}

/* Object coordinates in px units, multiples of 1/256 px, so that both
 * ortho volumes (frames up to 512 px) map them to window coordinates
 * exactly: the comparison is then about clipping alone. */
static mr_q16_t obj_coord(int lo_px, int hi_px)
{
    return rnd_range(lo_px * 256, hi_px * 256) * 256;
}

static void rand_scene3(scene3 *sc, int W, int H)
{
    static const int modes[] = {MR_LINES, MR_LINE_STRIP, MR_LINE_LOOP, MR_POINTS};
    sc->nb = rnd_range(1, 24);
    for (int i = 0; i < sc->nb; i++) {
        batch3 *b = &sc->b[i];
        b->mode = modes[rnd() % 4];
        b->flat = rnd() & 1;
        b->first = rnd() & 1;
        b->depth = (rnd() % 3) != 0;
        b->nv = rnd_range(2, 16);
        int on_edges = rnd() % 3 == 0;
        for (int k = 0; k < b->nv; k++) {
            /* beyond the viewport on every side, within the line guard band */
            b->v[k][0] = obj_coord(-W - W / 2, 2 * W + W / 2);
            b->v[k][1] = obj_coord(-H - H / 2, 2 * H + H / 2);
            if (on_edges && (rnd() & 1)) {
                /* exactly on a viewport edge or a pixel centre next to it */
                int e = rnd() % 6;
                mr_q16_t ex[6] = {0, MR_Q16_INT(W), MR_Q16(0.5), MR_Q16_INT(W) - MR_Q16(0.5),
                                  MR_Q16_INT(-1), MR_Q16_INT(W + 1)};
                b->v[k][0] = ex[e];
            }
            b->v[k][2] = rnd_range(-1000, 1000) * 64; /* |z| < 1: no near/far clip */
            rand_colour(b->c[k]);
        }
    }
}

static void t_3d_viewport_invariance(void)
{
    static const int dims[][4] = {{64, 64, 32, 32}, {32, 64, 16, 32}, {128, 64, 64, 32},
                                  {64, 32, 96, 48}};
    int bad = 0, n = 0, drawn = 0, multi = 0;
    for (int it = 0; it < 120; it++) {
        const int *d = dims[it % 4];
        int W = d[0], H = d[1], mx = d[2], my = d[3];
        scene3 sc;
        rand_scene3(&sc, W, H);
        sc.l = 0; sc.r = MR_Q16_INT(W); sc.bo = 0; sc.t = MR_Q16_INT(H);
        mr_tu_img small = mr_tu_render(W, H, rnd_range(1, H), 0, MR_FMT_RGB888, 1, NULL, draw3, &sc);
        sc.l = MR_Q16_INT(-mx); sc.r = MR_Q16_INT(W + mx);
        sc.bo = MR_Q16_INT(-my); sc.t = MR_Q16_INT(H + my);
        int BW = W + 2 * mx, BH = H + 2 * my;
        mr_tu_img big = mr_tu_render(BW, BH, rnd_range(1, BH), 0, MR_FMT_RGB888, 1, NULL, draw3, &sc);
        n++;
        int ok = small.err == 0 && big.err == 0 && small.gl_err == 0 && small.canary_ok &&
                 big.canary_ok;
        int fx = -1, fy = -1, any = 0;
        for (int y = 0; y < H && ok; y++)
            for (int x = 0; x < W && ok; x++) {
                const uint8_t *a = small.rgb + ((size_t)y * W + x) * 3;
                const uint8_t *b = big.rgb + ((size_t)(y + my) * BW + (x + mx)) * 3;
                any |= a[0] | a[1] | a[2];
                if (memcmp(a, b, 3)) {
                    ok = 0;
                    fx = x;
                    fy = y;
                }
            }
        drawn += any;
        /* the same frame through several geometry passes (small bin) */
        if (ok) {
            uint32_t sm = (small.stats.bin_high_bytes * 3 / 4) & ~3u;
            if (sm < MR_BIN_MIN_BYTES)
                sm = MR_BIN_MIN_BYTES;
            sc.l = 0; sc.r = MR_Q16_INT(W); sc.bo = 0; sc.t = MR_Q16_INT(H);
            mr_tu_img mp = mr_tu_render(W, H, rnd_range(1, 8), sm, MR_FMT_RGB888, 1, NULL,
                                        draw3, &sc);
            if (mp.err != MR_E_BIN_TOO_SMALL) {
                multi += mp.stats.passes > 1;
                if (mp.err || !mr_tu_same(&mp, &small)) {
                    ok = 0;
                    fprintf(stderr, "  scene %d: %u passes differ (err %d)\n", it,
                            mp.stats.passes, mp.err);
                }
            }
            mr_tu_free(&mp);
        }
        if (!ok && bad++ < 3)
            fprintf(stderr, "  scene %d (%dx%d in %dx%d): err %d/%d, first difference at %d,%d\n",
                    it, W, H, BW, BH, small.err, big.err, fx, fy);
        mr_tu_free(&small);
        mr_tu_free(&big);
    }
    MR_CHECKF(bad == 0, "%d of %d 3D scenes differ at the viewport edges", bad, n);
    MR_CHECK(drawn > n / 2);
    MR_CHECKF(multi > n / 8, "only %d multi-pass frames", multi);
}

int main(void)
{
    MR_RUN(t_rule_basics);
    MR_RUN(t_clip_invariance_reference);
    MR_RUN(t_clip_invariance_crop);
    MR_RUN(t_line_bin_q16);
    MR_RUN(t_strip_shared_vertices);
    MR_RUN(t_strip_collinear);
    MR_RUN(t_band_invariance);
    MR_RUN(t_depth);
    MR_RUN(t_points);
    MR_RUN(t_bin_full);
    MR_RUN(t_3d_viewport_invariance);
    return mr_test_end("test_line");
}
