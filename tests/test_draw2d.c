/*
 * test_draw2d.c - the 2D overlay layer through the public frame API:
 * exact pixels of lines (integer and Q4 ends, clipped), outlines, boxes and
 * points; submission order against 3D primitives; depth ignored; band
 * height and bin size (multi-pass) invariance; errors.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "microraster.h"
#include "mr_test.h"
#include "mr_testutil.h"

static uint64_t rng_state = 0xC0FFEE1234567ull;
static uint32_t rnd(void) { return mr_test_lcg31(&rng_state); }
static int32_t rnd_range(int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - lo) + 1u;
    return (int32_t)(lo + (int64_t)((((uint64_t)rnd() << 31) ^ rnd()) % span));
}

/* ------------------------------------------------------------------ */
/* Reference image                                                      */
/* ------------------------------------------------------------------ */
typedef struct {
    int w, h;
    uint8_t *rgb;
} ref_img;

static void ref_put(ref_img *im, int64_t x, int64_t y, const uint8_t c[3])
{
    if (x < 0 || y < 0 || x >= im->w || y >= im->h)
        return;
    memcpy(im->rgb + ((size_t)y * im->w + (size_t)x) * 3, c, 3);
}

static int64_t fdiv(int64_t a, int64_t b)
{
    if (b < 0) {
        a = -a;
        b = -b;
    }
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* The Lines rule of the CONVENTIONS block, Q4 ends. */
static void ref_line(ref_img *im, int64_t xa, int64_t ya, int64_t xb, int64_t yb,
                     const uint8_t c[3])
{
    int64_t dx = xb - xa, dy = yb - ya;
    int ymaj = (dy < 0 ? -dy : dy) > (dx < 0 ? -dx : dx);
    int64_t pa = ymaj ? ya : xa, pb = ymaj ? yb : xb, qa = ymaj ? xa : ya, qb = ymaj ? xb : yb;
    if (pa == pb)
        return;
    for (int64_t k = fdiv(pa < pb ? pa : pb, 16) - 1; k <= fdiv(pa < pb ? pb : pa, 16) + 1; k++) {
        int64_t cc = 16 * k + 8;
        if (!(pb > pa ? (cc >= pa && cc < pb) : (cc > pb && cc <= pa)))
            continue;
        int64_t m = fdiv(qa * (pb - pa) + (cc - pa) * (qb - qa), 16 * (pb - pa));
        if (ymaj)
            ref_put(im, m, k, c);
        else
            ref_put(im, k, m, c);
    }
}

static void ref_box(ref_img *im, int64_t x0, int64_t y0, int64_t x1, int64_t y1,
                    const uint8_t c[3])
{
    for (int64_t y = y0 < 0 ? 0 : y0; y < y1 && y < im->h; y++)
        for (int64_t x = x0 < 0 ? 0 : x0; x < x1 && x < im->w; x++)
            ref_put(im, x, y, c);
}

/* ------------------------------------------------------------------ */
/* A scene of 2D calls, replayed by the draw callback and the reference   */
/* ------------------------------------------------------------------ */
enum { OP_LINE_PX, OP_LINE_Q4, OP_RECT, OP_FILL, OP_POINT };
typedef struct {
    int op;
    int32_t a, b, c, d;
    uint8_t rgb[3];
} op2d;
typedef struct {
    int n;
    op2d op[200];
} scene2d;

static void replay(mr_ctx *ctx, void *user)
{
    const scene2d *s = user;
    for (int i = 0; i < s->n; i++) {
        const op2d *o = &s->op[i];
        switch (o->op) {
        case OP_LINE_PX:
            mr_draw2d_line_px(ctx, o->a, o->b, o->c, o->d, o->rgb[0], o->rgb[1], o->rgb[2]);
            break;
        case OP_LINE_Q4:
            mr_draw2d_line_q4(ctx, o->a, o->b, o->c, o->d, o->rgb[0], o->rgb[1], o->rgb[2]);
            break;
        case OP_RECT:
            mr_draw2d_rect(ctx, o->a, o->b, o->c, o->d, o->rgb[0], o->rgb[1], o->rgb[2]);
            break;
        case OP_FILL:
            mr_draw2d_fill_rect(ctx, o->a, o->b, o->c, o->d, o->rgb[0], o->rgb[1], o->rgb[2]);
            break;
        default:
            mr_draw2d_point(ctx, o->a, o->b, o->rgb[0], o->rgb[1], o->rgb[2]);
            break;
        }
    }
}

static void reference(const scene2d *s, ref_img *im)
{
    memset(im->rgb, 0, (size_t)im->w * im->h * 3);
    for (int i = 0; i < s->n; i++) {
        const op2d *o = &s->op[i];
        switch (o->op) {
        case OP_LINE_PX:
            ref_line(im, 16 * (int64_t)o->a + 8, 16 * (int64_t)o->b + 8,
                     16 * (int64_t)o->c + 8, 16 * (int64_t)o->d + 8, o->rgb);
            break;
        case OP_LINE_Q4:
            ref_line(im, o->a, o->b, o->c, o->d, o->rgb);
            break;
        case OP_RECT: {
            /* the closed loop through the corner pixel centres, as lines */
            if (o->c <= 0 || o->d <= 0)
                break;
            int64_t x0 = o->a, y0 = o->b, x1 = (int64_t)o->a + o->c - 1,
                    y1 = (int64_t)o->b + o->d - 1;
            int64_t vx[4] = {x0, x1, x1, x0}, vy[4] = {y0, y0, y1, y1};
            if (o->c == 1 || o->d == 1) {
                ref_box(im, x0, y0, x1 + 1, y1 + 1, o->rgb);
                break;
            }
            for (int k = 0; k < 4; k++)
                ref_line(im, 16 * vx[k] + 8, 16 * vy[k] + 8, 16 * vx[(k + 1) % 4] + 8,
                         16 * vy[(k + 1) % 4] + 8, o->rgb);
            break;
        }
        case OP_FILL:
            if (o->c > 0 && o->d > 0)
                ref_box(im, o->a, o->b, (int64_t)o->a + o->c, (int64_t)o->b + o->d, o->rgb);
            break;
        default:
            ref_put(im, o->a, o->b, o->rgb);
            break;
        }
    }
}

static void rand_rgb(uint8_t c[3])
{
    c[0] = (uint8_t)(1 + rnd() % 255);
    c[1] = (uint8_t)rnd();
    c[2] = (uint8_t)rnd();
}

static void rand_scene(scene2d *s, int W, int H, int n)
{
    s->n = n;
    for (int i = 0; i < n; i++) {
        op2d *o = &s->op[i];
        o->op = (int)(rnd() % 5);
        int big = (rnd() % 6) == 0;
        int32_t sx = big ? 30000 : 2 * W, sy = big ? 30000 : 2 * H;
        rand_rgb(o->rgb);
        switch (o->op) {
        case OP_LINE_PX:
            o->a = rnd_range(-sx, sx); o->b = rnd_range(-sy, sy);
            o->c = rnd_range(-sx, sx); o->d = rnd_range(-sy, sy);
            if (rnd() % 4 == 0) o->c = o->a;       /* vertical */
            if (rnd() % 4 == 0) o->d = o->b;       /* horizontal */
            break;
        case OP_LINE_Q4:
            o->a = rnd_range(-16 * sx, 16 * sx); o->b = rnd_range(-16 * sy, 16 * sy);
            o->c = rnd_range(-16 * sx, 16 * sx); o->d = rnd_range(-16 * sy, 16 * sy);
            break;
        case OP_RECT:
        case OP_FILL:
            o->a = rnd_range(-W / 2, W); o->b = rnd_range(-H / 2, H);
            o->c = rnd_range(0, W); o->d = rnd_range(0, H);
            if (rnd() % 8 == 0) o->c = 1;
            if (rnd() % 8 == 0) o->d = rnd_range(1, 2);
            break;
        default:
            o->a = rnd_range(-2, W + 1); o->b = rnd_range(-2, H + 1);
            break;
        }
    }
}

static int same_as_ref(const mr_tu_img *a, const ref_img *r, int *bx, int *by)
{
    for (int y = 0; y < r->h; y++)
        for (int x = 0; x < r->w; x++)
            if (memcmp(a->rgb + ((size_t)y * r->w + x) * 3, r->rgb + ((size_t)y * r->w + x) * 3, 3)) {
                *bx = x;
                *by = y;
                return 0;
            }
    return 1;
}

/* ------------------------------------------------------------------ */
/* Cases                                                                */
/* ------------------------------------------------------------------ */
static scene2d sc;

static void t_scenes_exact(void)
{
    int bad = 0, n = 0;
    for (int it = 0; it < 150; it++) {
        int W = rnd_range(1, 120), H = rnd_range(1, 90);
        rand_scene(&sc, W, H, rnd_range(1, 60));
        ref_img r = {W, H, calloc((size_t)W * H, 3)};
        reference(&sc, &r);
        int band = rnd_range(1, H);
        mr_tu_img im = mr_tu_render(W, H, band, 0, MR_FMT_RGB888, it & 1, NULL, replay, &sc);
        int bx = -1, by = -1;
        n++;
        if (im.err || im.gl_err || !im.canary_ok || !same_as_ref(&im, &r, &bx, &by)) {
            if (bad++ < 3)
                fprintf(stderr, "  scene %d (%dx%d band %d): err %d gl %d canary %d, "
                        "first difference at %d,%d\n", it, W, H, band, im.err, im.gl_err,
                        im.canary_ok, bx, by);
        }
        mr_tu_free(&im);
        free(r.rgb);
    }
    MR_CHECKF(bad == 0, "%d of %d 2D scenes differ from the reference", bad, n);
}

static void t_band_and_bin_invariance(void)
{
    int bad = 0, multi = 0;
    for (int it = 0; it < 30; it++) {
        int W = rnd_range(8, 100), H = rnd_range(8, 80);
        rand_scene(&sc, W, H, rnd_range(20, 80));
        mr_tu_img ref = mr_tu_render(W, H, H, 0, MR_FMT_RGB888, 1, NULL, replay, &sc);
        static const int bands[] = {1, 2, 5, 16};
        for (unsigned b = 0; b < 4; b++) {
            mr_tu_img im = mr_tu_render(W, H, bands[b], 0, MR_FMT_RGB888, 1, NULL, replay, &sc);
            if (!mr_tu_same(&im, &ref) || im.err) {
                bad++;
                fprintf(stderr, "  %dx%d band %d: err %d\n", W, H, bands[b], im.err);
            }
            mr_tu_free(&im);
        }
        /* a bin too small for the frame: several geometry passes */
        uint32_t small = (ref.stats.bin_high_bytes * 2 / 3) & ~3u;
        if (small < MR_BIN_MIN_BYTES)
            small = MR_BIN_MIN_BYTES;
        mr_tu_img sm = mr_tu_render(W, H, 4, small, MR_FMT_RGB888, 1, NULL, replay, &sc);
        int need_passes = ref.stats.bin_high_bytes > small;
        if (sm.err == MR_E_BIN_TOO_SMALL) { /* one row needs more: not this test */
            mr_tu_free(&sm);
            mr_tu_free(&ref);
            continue;
        }
        multi += sm.stats.passes > 1;
        if (!mr_tu_same(&sm, &ref) || sm.err || (need_passes && sm.stats.passes < 2)) {
            bad++;
            fprintf(stderr, "  %dx%d small bin: err %d passes %u same %d\n", W, H, sm.err,
                    sm.stats.passes, mr_tu_same(&sm, &ref));
        }
        mr_tu_free(&sm);
        mr_tu_free(&ref);
    }
    MR_CHECKF(bad == 0, "%d renderings depend on band height / bin size", bad);
    MR_CHECKF(multi > 15, "only %d multi-pass frames", multi);
}

static void t_known_pixels(void)
{
    /* an outline of 5 x 4 at (2, 1): 14 border pixels, interior empty */
    sc.n = 1;
    sc.op[0] = (op2d){OP_RECT, 2, 1, 5, 4, {255, 0, 0}};
    mr_tu_img im = mr_tu_render(10, 8, 3, 0, MR_FMT_RGB888, 0, NULL, replay, &sc);
    const uint8_t bg[3] = {0, 0, 0};
    int n = 0;
    for (int y = 0; y < 8; y++)
        for (int x = 0; x < 10; x++)
            n += mr_tu_covered(&im, x, y, bg);
    MR_CHECK(n == 14);
    MR_CHECK(mr_tu_covered(&im, 2, 1, bg) && mr_tu_covered(&im, 6, 4, bg));
    MR_CHECK(!mr_tu_covered(&im, 3, 2, bg) && !mr_tu_covered(&im, 7, 1, bg));
    mr_tu_free(&im);
    /* a line between pixel centres: first pixel in, last out */
    sc.op[0] = (op2d){OP_LINE_PX, 1, 1, 6, 3, {0, 255, 0}};
    im = mr_tu_render(10, 8, 8, 0, MR_FMT_RGB888, 0, NULL, replay, &sc);
    n = 0;
    for (int y = 0; y < 8; y++)
        for (int x = 0; x < 10; x++)
            n += mr_tu_covered(&im, x, y, bg);
    MR_CHECK(n == 5 && mr_tu_covered(&im, 1, 1, bg) && !mr_tu_covered(&im, 6, 3, bg));
    mr_tu_free(&im);
    /* a filled box clipped at every side */
    sc.op[0] = (op2d){OP_FILL, -3, -2, 100, 100, {1, 2, 3}};
    im = mr_tu_render(7, 5, 2, 0, MR_FMT_RGB888, 0, NULL, replay, &sc);
    n = 0;
    for (int y = 0; y < 5; y++)
        for (int x = 0; x < 7; x++)
            n += mr_tu_covered(&im, x, y, bg);
    MR_CHECK(n == 35 && im.rgb[0] == 1 && im.rgb[1] == 2 && im.rgb[2] == 3);
    mr_tu_free(&im);
}

/* 2D and 3D in submission order; 2D ignores depth. */
static void quad(mr_ctx *ctx, mr_q16_t x0, mr_q16_t x1, mr_q16_t z, mr_q16_t r, mr_q16_t g,
                 mr_q16_t b)
{
    mr_color4(ctx, r, g, b, MR_Q16_ONE);
    mr_begin(ctx, MR_TRIANGLES);
    mr_vertex3(ctx, x0, MR_Q16(-1), z);
    mr_vertex3(ctx, x1, MR_Q16(-1), z);
    mr_vertex3(ctx, x1, MR_Q16(1), z);
    mr_vertex3(ctx, x0, MR_Q16(-1), z);
    mr_vertex3(ctx, x1, MR_Q16(1), z);
    mr_vertex3(ctx, x0, MR_Q16(1), z);
    mr_end(ctx);
}

static void draw_mixed(mr_ctx *ctx, void *user)
{
    (void)user;
    mr_enable(ctx, MR_DEPTH_TEST);
    quad(ctx, MR_Q16(-1), MR_Q16(1), 0, MR_Q16_ONE, 0, 0);          /* red, depth 0.5 */
    mr_draw2d_fill_rect(ctx, 8, 8, 16, 16, 0, 255, 0);              /* green box */
    quad(ctx, MR_Q16(-1), MR_Q16(1), MR_Q16(0.4), 0, 0, MR_Q16_ONE); /* blue, behind */
    quad(ctx, MR_Q16(-1), 0, MR_Q16(-0.4), MR_Q16_ONE, MR_Q16_ONE, 0); /* yellow, left, in front */
    mr_draw2d_line_px(ctx, 0, 20, 31, 20, 255, 255, 255);          /* white line over all */
}

static void t_order_with_3d(void)
{
    for (int band = 1; band <= 32; band += 31) {
        mr_tu_img im = mr_tu_render(32, 32, band, 0, MR_FMT_RGB888, 1, NULL, draw_mixed, NULL);
        MR_CHECK(im.err == 0 && im.gl_err == 0);
        const uint8_t *p;
        p = im.rgb + (2 * 32 + 28) * 3; /* right, outside the box: red */
        MR_CHECK(p[0] == 255 && p[1] == 0 && p[2] == 0);
        p = im.rgb + (10 * 32 + 20) * 3; /* box, right half: green */
        MR_CHECK(p[0] == 0 && p[1] == 255 && p[2] == 0);
        p = im.rgb + (10 * 32 + 10) * 3; /* box, left half: yellow over it */
        MR_CHECK(p[0] == 255 && p[1] == 255 && p[2] == 0);
        p = im.rgb + (20 * 32 + 30) * 3; /* the line, last pixel excluded */
        MR_CHECK(p[0] == 255 && p[1] == 255 && p[2] == 255);
        p = im.rgb + (20 * 32 + 31) * 3;
        MR_CHECK(!(p[0] == 255 && p[1] == 255 && p[2] == 255));
        mr_tu_free(&im);
    }
}

static int err_outside;
static void draw_misuse(mr_ctx *ctx, void *user)
{
    (void)user;
    mr_begin(ctx, MR_LINES);
    mr_draw2d_line_px(ctx, 0, 0, 5, 5, 255, 255, 255); /* inside begin/end */
    mr_end(ctx);
    err_outside = mr_get_error(ctx);
    mr_draw2d_line_px(ctx, 0, 0, 40000, 5, 255, 255, 255); /* out of range */
    int e2 = mr_get_error(ctx);
    mr_draw2d_fill_rect(ctx, 0, 0, -1, 5, 255, 255, 255);
    int e3 = mr_get_error(ctx);
    mr_draw2d_line_q4(ctx, 0, 0, 1 << 19, 5, 255, 255, 255);
    int e4 = mr_get_error(ctx);
    if (e2 != MR_E_INVALID_VALUE || e3 != MR_E_INVALID_VALUE || e4 != MR_E_INVALID_VALUE)
        err_outside = 0;
}

static void t_errors(void)
{
    mr_tu_img im = mr_tu_render(8, 8, 8, 0, MR_FMT_RGB888, 0, NULL, draw_misuse, NULL);
    MR_CHECK(err_outside == MR_E_INVALID_OPERATION);
    const uint8_t bg[3] = {0, 0, 0};
    int n = 0;
    for (int i = 0; i < 64; i++)
        n += mr_tu_covered(&im, i % 8, i / 8, bg);
    MR_CHECK(n == 0);
    mr_tu_free(&im);
    /* outside a frame */
    static mr_ctx ctx;
    static uint32_t bin[1024];
    static uint8_t col[8 * 8 * 3];
    mr_target t;
    memset(&t, 0, sizeof t);
    t.width_px = 8;
    t.height_px = 8;
    t.band_rows = 8;
    t.format = MR_FMT_RGB888;
    t.color_count = 1;
    t.color[0] = col;
    t.color_bytes = sizeof col;
    t.bin = bin;
    t.bin_bytes = sizeof bin;
    MR_CHECK(mr_init(&ctx, &t) == 0);
    mr_draw2d_rect(&ctx, 0, 0, 3, 3, 1, 1, 1);
    MR_CHECK(mr_get_error(&ctx) == MR_E_INVALID_OPERATION);
}

/* Every pixel format stores the 2D colours (smoke). */
static void t_formats(void)
{
    sc.n = 2;
    sc.op[0] = (op2d){OP_FILL, 0, 0, 9, 6, {255, 255, 255}};
    sc.op[1] = (op2d){OP_LINE_PX, 0, 3, 9, 3, {0, 0, 0}};
    for (int f = 0; f < MR_FMT_COUNT; f++) {
        mr_tu_img im = mr_tu_render(9, 6, 2, 0, f, 0, NULL, replay, &sc);
        MR_CHECK(im.err == 0 && im.canary_ok);
        MR_CHECK(im.rgb[(0 * 9 + 4) * 3] > 200 && im.rgb[(3 * 9 + 4) * 3] < 50);
        mr_tu_free(&im);
    }
}

int main(void)
{
    MR_RUN(t_known_pixels);
    MR_RUN(t_scenes_exact);
    MR_RUN(t_band_and_bin_invariance);
    MR_RUN(t_order_with_3d);
    MR_RUN(t_errors);
    MR_RUN(t_formats);
    return mr_test_end("test_draw2d");
}
