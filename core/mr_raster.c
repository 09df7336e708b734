/*
 * mr_raster.c - triangles into band rows, pixel formats, clears.
 *
 * Coverage: for every row r of the band (centre y = r + 0.5, Q4 16 r + 8)
 * each edge bounds the span by one exact integer division of its edge
 * function (no incremental error), with the top-left rule as a threshold of
 * 0 (top or left edge) or 1 (others) on the Q8 edge value. The span of a
 * row depends only on the triangle and the row, never on the band.
 *
 * Attributes are plane equations anchored at vertex a: value(P) =
 * f_a + (Gx (Px - ax) + Gy (Py - ay)) / 16 in fixed point, Gx and Gy per
 * pixel. A span start is evaluated directly, then stepped by Gx; stepping
 * and direct evaluation give the same integers, so pixels do not depend on
 * where a band starts either.
 *   depth        Q16.14 of z16 (F = 14), +0.5 so the shift rounds
 *   colour       affine: Q8.16 per channel (F = 16), +0.5
 *   perspective  q = 1/w normalized per triangle (F = 14) and c*q (F = 6);
 *                c = cq / q exactly at the span start, every
 *                MR_PERSP_SEGMENT_PX pixels and at the span end, linear in
 *                between (error < 1 LSB of 8-bit colour for segments of 16).
 *   affine for nearly flat q: a perspective triangle whose vertex q and
 *                colour spreads satisfy dc (qmax - qmin) < 2 qmin (the
 *                default MR_PERSP_FLAT_HALF_LSB 1; 2 h qmin for h: below
 *                h/2 LSB, 0: never; mr_config.h) (dc the
 *                largest per-channel vertex spread in 8-bit LSB, q the
 *                normalized 1/w above) is drawn with affine colours.
 *                Bound: with screen barycentrics l_i (l_i >= 0 inside,
 *                sum 1) and Q = sum l_i q_i, the perspective colour is
 *                sum l_i q_i c_i / Q, so
 *                  perspective - affine = (sum l_i c_i q_i
 *                      - (sum l_i c_i)(sum l_i q_i)) / Q = Cov_l(c, q) / Q,
 *                a covariance under the distribution l over the vertices;
 *                |Cov| <= sd(c) sd(q) <= (dc / 2)(dq / 2) (a variance is at
 *                most a quarter of the squared range) and Q >= qmin, so
 *                  |perspective - affine| <= dc dq / (4 qmin) < 1/2 LSB.
 *                Both paths round the same way otherwise, so a pixel
 *                differs from the exact path by at most 1 LSB per channel
 *                (measured over tests/scenes and the bench scenes: max 1).
 *                Depth is not affected (it is affine in either case). The
 *                test is per triangle: pixels stay independent of bands.
 */
#include "mr_internal.h"

/* ------------------------------------------------------------------ */
/* Pixel stores                                                         */
/* ------------------------------------------------------------------ */
#if MR_CFG_DITHER
static const uint8_t mr_bayer4[4][4] = {
    {0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
#endif

/* c (0..255) to 0..L (L = 2^bits - 1), with ordered dither threshold d
 * (0..15) or rounding (d < 0). 255 is taken as 256 so the shift is exact
 * at both ends: 0 -> 0 and 255 -> L for every threshold. */
static inline uint32_t quant(uint32_t c, uint32_t L, int d)
{
    uint32_t c1 = c + (c >> 7);
    return (c1 * L + (d < 0 ? 128u : (uint32_t)d * 16u + 8u)) >> 8;
}

static inline uint32_t luma(uint32_t r, uint32_t g, uint32_t b)
{
    return (77u * r + 150u * g + 29u * b + 128u) >> 8; /* BT.601 */
}

static inline int dither_at(int on, int x, int y)
{
#if MR_CFG_DITHER
    return on ? mr_bayer4[y & 3][x & 3] : -1;
#else
    (void)on;
    (void)x;
    (void)y;
    return -1;
#endif
}

/* Store 8-bit r, g, b at pixel x of a row in format fmt. */
static inline __attribute__((always_inline)) void store_px(int fmt, uint8_t *row, int x,
                                                           uint32_t r, uint32_t g,
                                                           uint32_t b, int dith, int y)
{
    switch (fmt) {
    case MR_FMT_RGB565:
        ((uint16_t *)(void *)row)[x] =
            (uint16_t)(((r & 0xF8u) << 8) | ((g & 0xFCu) << 3) | (b >> 3));
        break;
    case MR_FMT_RGB565_BE: {
        uint32_t v = ((r & 0xF8u) << 8) | ((g & 0xFCu) << 3) | (b >> 3);
        row[2 * x] = (uint8_t)(v >> 8);
        row[2 * x + 1] = (uint8_t)v;
        break;
    }
    case MR_FMT_RGB888:
        row[3 * x] = (uint8_t)r;
        row[3 * x + 1] = (uint8_t)g;
        row[3 * x + 2] = (uint8_t)b;
        break;
    case MR_FMT_RGB332: {
        int d = dither_at(dith, x, y);
        row[x] = (uint8_t)((quant(r, 7, d) << 5) | (quant(g, 7, d) << 2) | quant(b, 3, d));
        break;
    }
    case MR_FMT_GRAY4: {
        uint32_t v = quant(luma(r, g, b), 15, dither_at(dith, x, y));
        uint8_t *p = &row[x >> 1];
        *p = (x & 1) ? (uint8_t)((*p & 0xF0u) | v) : (uint8_t)((*p & 0x0Fu) | (v << 4));
        break;
    }
    default: { /* MR_FMT_MONO1 */
        uint32_t v = quant(luma(r, g, b), 1, dither_at(dith, x, y));
        uint8_t m = (uint8_t)(0x80u >> (x & 7));
        uint8_t *p = &row[x >> 3];
        *p = v ? (uint8_t)(*p | m) : (uint8_t)(*p & ~m);
        break;
    }
    }
}

void mr_raster_put(const mr_rband *rb, int x, int y, uint8_t r, uint8_t g, uint8_t b)
{
    uint8_t *row = rb->color + (uint32_t)(y - rb->y0) * rb->pitch;
    int dith = (rb->flags & MR_RF_DITHER) != 0;
    switch (rb->format) {
#if MR_CFG_FORMATS & MR_FMTBIT_RGB565
    case MR_FMT_RGB565: store_px(MR_FMT_RGB565, row, x, r, g, b, dith, y); break;
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB565_BE
    case MR_FMT_RGB565_BE: store_px(MR_FMT_RGB565_BE, row, x, r, g, b, dith, y); break;
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB888
    case MR_FMT_RGB888: store_px(MR_FMT_RGB888, row, x, r, g, b, dith, y); break;
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB332
    case MR_FMT_RGB332: store_px(MR_FMT_RGB332, row, x, r, g, b, dith, y); break;
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_GRAY4
    case MR_FMT_GRAY4: store_px(MR_FMT_GRAY4, row, x, r, g, b, dith, y); break;
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_MONO1
    case MR_FMT_MONO1: store_px(MR_FMT_MONO1, row, x, r, g, b, dith, y); break;
#endif
    default: break;
    }
}

/* MR_LANES64, MR_ROWS_FULL: mr_config.h */

/* Machine words for the clears (byte-aliasing stores). */
typedef uintptr_t __attribute__((may_alias)) mr_word;
#if MR_LANES64
/* two words, stored by one unaligned 16-byte store of the host */
typedef mr_word __attribute__((vector_size(2 * sizeof(mr_word)), may_alias,
                               aligned(sizeof(mr_word)))) mr_word2;
#endif
#define MR_WORD_BYTES ((uint32_t)sizeof(mr_word))

/* MR_ASM_T1 and the syntax switches MR_T1_UNIFIED / MR_T1_DIVIDED:
 * mr_internal.h */

/* Stores w into the words d[0 .. words). */
#ifdef __OPTIMIZE_SIZE__
static void fill_words(mr_word *d, uint32_t words, mr_word w)
#else
static inline __attribute__((always_inline)) void fill_words(mr_word *d, uint32_t words,
                                                             mr_word w)
#endif
{
    uint32_t k = 0;
#if MR_ASM_T1
    if (words >= 20u) {
        /* 20 words per step: four stores of five registers (r2-r6; r7 is
         * left alone, GCC's Thumb frame pointer when there is one) */
        register mr_word *p __asm__("r0") = d;
        register uint32_t n __asm__("r1") = words;
        register mr_word v __asm__("r2") = w;
        __asm__ __volatile__(MR_T1_UNIFIED
                             "mov   r3, %[v]\n\t"
                             "mov   r4, %[v]\n\t"
                             "mov   r5, %[v]\n\t"
                             "mov   r6, %[v]\n\t"
                             "subs  %[n], %[n], #20\n"
                             "1:\n\t"
                             "stmia %[p]!, {r2, r3, r4, r5, r6}\n\t"
                             "stmia %[p]!, {r2, r3, r4, r5, r6}\n\t"
                             "stmia %[p]!, {r2, r3, r4, r5, r6}\n\t"
                             "stmia %[p]!, {r2, r3, r4, r5, r6}\n\t"
                             "subs  %[n], %[n], #20\n\t"
                             "bhs   1b\n\t"
                             "adds  %[n], %[n], #20" MR_T1_DIVIDED
                             : [p] "+l"(p), [n] "+l"(n)
                             : [v] "l"(v)
                             : "r3", "r4", "r5", "r6", "cc", "memory");
        d = p; /* n < 20 words left */
        words = n;
    }
#endif
#if MR_LANES64
    /* two words per store (mr_word2) */
    const mr_word2 w2 = {w, w};
    for (; k + 32u <= words; k += 32u) {
        mr_word2 *d2 = (mr_word2 *)(void *)(d + k);
        d2[0] = w2;
        d2[1] = w2;
        d2[2] = w2;
        d2[3] = w2;
        d2[4] = w2;
        d2[5] = w2;
        d2[6] = w2;
        d2[7] = w2;
        d2[8] = w2;
        d2[9] = w2;
        d2[10] = w2;
        d2[11] = w2;
        d2[12] = w2;
        d2[13] = w2;
        d2[14] = w2;
        d2[15] = w2;
    }
    if (k + 16u <= words) {
        mr_word2 *d2 = (mr_word2 *)(void *)(d + k);
        d2[0] = w2;
        d2[1] = w2;
        d2[2] = w2;
        d2[3] = w2;
        d2[4] = w2;
        d2[5] = w2;
        d2[6] = w2;
        d2[7] = w2;
        k += 16u;
    }
    for (; k + 2u <= words; k += 2u)
        *(mr_word2 *)(void *)(d + k) = w2;
#else
    for (; k + 8u <= words; k += 8u) {
        d[k] = w;
        d[k + 1u] = w;
        d[k + 2u] = w;
        d[k + 3u] = w;
        d[k + 4u] = w;
        d[k + 5u] = w;
        d[k + 6u] = w;
        d[k + 7u] = w;
    }
#endif
    for (; k < words; k++)
        d[k] = w;
}

#if MR_LANES64
/* Stores w into d[0 .. words) and v into e[0 .. words) in one loop (a
 * band's colour and depth words of the RGB565 clear). */
static MR_MAYBE_UNUSED inline __attribute__((always_inline)) void fill_words2(
    mr_word *d, mr_word *e, uint32_t words, mr_word w, mr_word v)
{
    /* pairs of words (mr_word2): 16 pairs per step, then 8, then single
     * pairs, then a last word */
    const mr_word2 w2 = {w, w}, v2 = {v, v};
    mr_word2 *d2 = (mr_word2 *)(void *)d, *e2 = (mr_word2 *)(void *)e;
    mr_word2 *const end = d2 + (words / 32u) * 16u;
#define MR_FW2(j) (d2[j] = w2, e2[j] = v2)
    for (; d2 != end; d2 += 16, e2 += 16) {
        MR_FW2(0), MR_FW2(1), MR_FW2(2), MR_FW2(3), MR_FW2(4), MR_FW2(5), MR_FW2(6);
        MR_FW2(7), MR_FW2(8), MR_FW2(9), MR_FW2(10), MR_FW2(11), MR_FW2(12);
        MR_FW2(13), MR_FW2(14), MR_FW2(15);
    }
    if (words & 16u) {
        MR_FW2(0), MR_FW2(1), MR_FW2(2), MR_FW2(3), MR_FW2(4), MR_FW2(5), MR_FW2(6);
        MR_FW2(7);
        d2 += 8;
        e2 += 8;
    }
#undef MR_FW2
    for (uint32_t j = 0; j < ((words & 15u) >> 1); j++) {
        d2[j] = w2;
        e2[j] = v2;
    }
    if (words & 1u) {
        d[words - 1u] = w;
        e[words - 1u] = v;
    }
}
#endif

/* Fills `bytes` bytes at p with the pattern pat[i % period] (period 1..3,
 * phase 0 at p): bytes to the first word boundary, then whole words
 * (three rotating words cover periods 1, 2 and 3), then the tail. */
static void fill_pattern(uint8_t *p, uint32_t bytes, const uint8_t *pat, uint32_t period)
{
    uint32_t i = 0, ph = 0;
    while (i < bytes && ((uintptr_t)(p + i) & (MR_WORD_BYTES - 1u))) {
        p[i++] = pat[ph];
        if (++ph == period)
            ph = 0;
    }
    uint32_t words = (bytes - i) / MR_WORD_BYTES;
    if (words > 0 && period != 3u) {
        /* a word of whole periods of 1 or 2 bytes: the period's bytes read
         * as one native value and replicated into every lane (the same
         * bytes in either byte order) */
        mr_word w;
        if (period == 1u) {
            w = (mr_word)pat[0] * (~(mr_word)0 / 0xFFu);
        } else {
            uint16_t __attribute__((may_alias)) v16;
            uint8_t *vb = (uint8_t *)&v16;
            vb[0] = pat[ph];
            vb[1] = pat[ph ^ 1u];
            w = (mr_word)v16 * (~(mr_word)0 / 0xFFFFu);
        }
        fill_words((mr_word *)(void *)(p + i), words, w);
        i += words * MR_WORD_BYTES; /* a whole number of periods */
    } else if (words > 0) {
        mr_word w[3];
        uint8_t *wb = (uint8_t *)w;
        uint32_t q = ph;
        /* period 3: three words of four periods */
        for (uint32_t k = 0; k < 3u * MR_WORD_BYTES; k++) {
            wb[k] = pat[q];
            if (++q == period)
                q = 0;
        }
        mr_word *d = (mr_word *)(void *)(p + i);
        mr_word w0 = w[0], w1 = w[1], w2 = w[2];
        uint32_t k = 0;
        /* twelve words (four periods of three) per step, then threes */
        for (; k + 12u <= words; k += 12u) {
            d[k] = w0;
            d[k + 1u] = w1;
            d[k + 2u] = w2;
            d[k + 3u] = w0;
            d[k + 4u] = w1;
            d[k + 5u] = w2;
            d[k + 6u] = w0;
            d[k + 7u] = w1;
            d[k + 8u] = w2;
            d[k + 9u] = w0;
            d[k + 10u] = w1;
            d[k + 11u] = w2;
        }
        for (; k + 3u <= words; k += 3u) {
            d[k] = w0;
            d[k + 1u] = w1;
            d[k + 2u] = w2;
        }
        for (uint32_t j = 0; k < words; k++, j++)
            d[k] = w[j];
        i += words * MR_WORD_BYTES;
        ph = (ph + (words * MR_WORD_BYTES) % period) % period;
    }
    while (i < bytes) {
        p[i++] = pat[ph];
        if (++ph == period)
            ph = 0;
    }
}

/* made once per frame (mr_frame_begin): not per band (1-row bands: ~18
 * x86 instructions per clear) */
uintptr_t mr_raster_clear_word(const uint8_t rgb[3])
{
    uint32_t v = ((rgb[0] & 0xF8u) << 8) | ((rgb[1] & 0xFCu) << 3) | (rgb[2] >> 3);
    return (mr_word)v * (~(mr_word)0 / 0xFFFFu);
}

/* MR_CLEAR_SPLIT (64-bit hosts): mr_raster_clear is the RGB565 word path
 * with a depth buffer alone, without a stack frame, and tail-calls
 * clear_other for every other case (a 1-row band's clear: ~195 -> ~163
 * x86 instructions, 80 of them its stores); elsewhere one function as
 * before. */
#if MR_LANES64 && (MR_CFG_FORMATS & MR_FMTBIT_RGB565) && !defined(__OPTIMIZE_SIZE__)
#define MR_CLEAR_SPLIT 1
static __attribute__((noinline)) void clear_other(const mr_rband *rb, const uint8_t rgb[3],
                                                  uintptr_t w565);

void mr_raster_clear(const mr_rband *rb, const uint8_t rgb[3], uintptr_t w565)
{
    /* clear_other's word path with a depth buffer, the same conditions
     * and stores: RGB565 over whole, aligned words of contiguous rows,
     * colour and depth in one loop */
    if (rb->row_hi > rb->row_lo && rb->format == MR_FMT_RGB565 && rb->depth != NULL) {
        const uint32_t w = rb->width, off = (uint32_t)(rb->row_lo - rb->y0);
        const uint32_t bytes = (uint32_t)(rb->row_hi - rb->row_lo) * rb->pitch;
        uint8_t *const row0 = rb->color + off * rb->pitch;
        mr_z16_t *const z0 = rb->depth + off * w;
        if (rb->pitch == 2u * w && bytes % MR_WORD_BYTES == 0 &&
            (((uintptr_t)row0 | (uintptr_t)z0) % MR_WORD_BYTES) == 0) {
            fill_words2((mr_word *)(void *)row0, (mr_word *)(void *)z0, bytes / MR_WORD_BYTES,
                        w565, ~(mr_word)0);
            return;
        }
    }
    clear_other(rb, rgb, w565);
}

static __attribute__((noinline)) void clear_other(const mr_rband *rb, const uint8_t rgb[3],
                                                  uintptr_t w565)
#else
#define MR_CLEAR_SPLIT 0
void mr_raster_clear(const mr_rband *rb, const uint8_t rgb[3], uintptr_t w565)
#endif
{
    (void)w565; /* unused without the RGB565 word path */
    int w = rb->width;
    if (rb->row_hi <= rb->row_lo)
        return;
    uint32_t rows = (uint32_t)(rb->row_hi - rb->row_lo);
    uint8_t *row0 = rb->color + (uint32_t)(rb->row_lo - rb->y0) * rb->pitch;
#if (MR_CFG_FORMATS & MR_FMTBIT_RGB565) && !defined(__OPTIMIZE_SIZE__)
    {
        /* RGB565 (never dithered) over whole words of contiguous rows:
         * the pixel as store_px packs it, in every 16-bit lane; depth all
         * ones (the same number of bytes: 16-bit depth per pixel) */
        uint32_t bytes = rows * rb->pitch;
        mr_z16_t *z0 = rb->depth != NULL
                           ? rb->depth + (uint32_t)(rb->row_lo - rb->y0) * (uint32_t)w
                           : NULL;
        if (rb->format == MR_FMT_RGB565 && rb->pitch == 2u * (uint32_t)w &&
            bytes % MR_WORD_BYTES == 0 && ((uintptr_t)row0 % MR_WORD_BYTES) == 0 &&
            (rb->depth == NULL || ((uintptr_t)z0 % MR_WORD_BYTES) == 0)) {
            const mr_word cw = w565;
#if MR_LANES64
            if (rb->depth != NULL) { /* both in one loop (fewer loop steps, measured) */
                fill_words2((mr_word *)(void *)row0, (mr_word *)(void *)z0,
                            bytes / MR_WORD_BYTES, cw, ~(mr_word)0);
                return;
            }
#endif
            fill_words((mr_word *)(void *)row0, bytes / MR_WORD_BYTES, cw);
            if (rb->depth != NULL)
                fill_words((mr_word *)(void *)z0, bytes / MR_WORD_BYTES, ~(mr_word)0);
            return;
        }
    }
#endif
    int n = rb->format == MR_FMT_GRAY4 ? 2 : rb->format == MR_FMT_MONO1 ? 8 : 1;
    if ((rb->format == MR_FMT_RGB565 || rb->format == MR_FMT_RGB565_BE ||
         rb->format == MR_FMT_RGB888 || !(rb->flags & MR_RF_DITHER)) &&
        w >= n && rb->pitch == MR_FMT_ROW_BYTES(rb->format, w)) {
        /* no dither: one packed pixel pattern over the whole band (rows
         * are contiguous, and every row starts at phase 0 of the pattern) */
        for (int x = 0; x < n; x++)
            mr_raster_put(rb, x, rb->row_lo, rgb[0], rgb[1], rgb[2]);
        uint32_t unit = MR_FMT_ROW_BYTES(rb->format, n);
        uint8_t pat[3];
        for (uint32_t k = 0; k < unit; k++)
            pat[k] = row0[k];
        fill_pattern(row0, rows * rb->pitch, pat, unit);
    } else {
        for (int y = rb->row_lo; y < rb->row_hi; y++)
            for (int x = 0; x < w; x++)
                mr_raster_put(rb, x, y, rgb[0], rgb[1], rgb[2]);
    }
    if (rb->depth != NULL) {
        static const uint8_t ff[1] = {0xFFu};
        fill_pattern((uint8_t *)(rb->depth + (uint32_t)(rb->row_lo - rb->y0) * (uint32_t)w),
                     rows * (uint32_t)w * 2u, ff, 1u);
    }
}

void mr_format_unpack(int f, const void *rowp, int x, uint8_t rgb[3])
{
    const uint8_t *row = (const uint8_t *)rowp;
    uint32_t v;
    switch (f) {
    case MR_FMT_RGB565:
    case MR_FMT_RGB565_BE:
        if (f == MR_FMT_RGB565)
            v = ((const uint16_t *)rowp)[x];
        else
            v = ((uint32_t)row[2 * x] << 8) | row[2 * x + 1];
        rgb[0] = (uint8_t)(((v >> 11) << 3) | (v >> 13));
        rgb[1] = (uint8_t)((((v >> 5) & 63u) << 2) | ((v >> 9) & 3u));
        rgb[2] = (uint8_t)(((v & 31u) << 3) | ((v >> 2) & 7u));
        break;
    case MR_FMT_RGB888:
        rgb[0] = row[3 * x];
        rgb[1] = row[3 * x + 1];
        rgb[2] = row[3 * x + 2];
        break;
    case MR_FMT_RGB332:
        v = row[x];
        rgb[0] = (uint8_t)(((v >> 5) * 255u + 3u) / 7u);
        rgb[1] = (uint8_t)((((v >> 2) & 7u) * 255u + 3u) / 7u);
        rgb[2] = (uint8_t)((v & 3u) * 85u);
        break;
    case MR_FMT_GRAY4:
        v = (x & 1) ? (row[x >> 1] & 15u) : (uint32_t)(row[x >> 1] >> 4);
        rgb[0] = rgb[1] = rgb[2] = (uint8_t)(v * 17u);
        break;
    default:
        v = (row[x >> 3] >> (7 - (x & 7))) & 1u;
        rgb[0] = rgb[1] = rgb[2] = (uint8_t)(v ? 255 : 0);
        break;
    }
}

/* ------------------------------------------------------------------ */
/* Spans                                                                */
/* ------------------------------------------------------------------ */

typedef struct span {
    uint8_t *row;
    mr_z16_t *zrow;
    int x0, x1, y;   /* inclusive pixel range, frame row */
    int32_t z, dz;   /* Q.14 */
    int32_t r, g, b; /* Q.16 */
    int32_t dr, dg, db;
    int dith;
} span;

#if MR_ASM_T1
/* span_px's depth-tested smooth RGB565 loop, the same stores: pixels
 * ce[k], ze[k] for k = n .. -1 (n < 0: at least one pixel), per pixel
 * zz = z >> 14 against ze[k] (unsigned, 32 bits); if below, ze[k] = zz and
 * ce[k] = ((r >> 8) & 0xF800) | ((g >> 13) & 0x7E0) | (b >> 19), low 16
 * bits; then z, r, g, b step by dz, dr, dg, db (mod 2^32). The green
 * field is taken as the top 6 bits of G = g 2^8 (stepped by dg 2^8: mod
 * 2^32 the same bits 18..23 of g), (r >> 19) << 11 has the red field's
 * bits in 11..15 (what strh drops lies above), the byte offset 2 k runs
 * from 2 n up to 0. Eight low registers (both rows' ends, the offset, z,
 * r, G, two temporaries), b and the steps in any (high) registers. */
static inline __attribute__((always_inline)) void span565_zs_t1(
    uint16_t *ce, mr_z16_t *ze, intptr_t n, uint32_t z, uint32_t dz, uint32_t r, uint32_t g,
    uint32_t b, uint32_t dr, uint32_t dg, uint32_t db)
{
    intptr_t off = n * 2;
    uint32_t gs = g << 8, dgs = dg << 8, t, u;
    __asm__ __volatile__(MR_T1_UNIFIED
                         "1:\n\t"
                         "ldrh  %[u], [%[ze], %[off]]\n\t"
                         "lsrs  %[t], %[z], #14\n\t"
                         "cmp   %[t], %[u]\n\t"
                         "bhs   2f\n\t"
                         "strh  %[t], [%[ze], %[off]]\n\t"
                         "lsrs  %[t], %[r], #19\n\t"
                         "lsls  %[t], %[t], #11\n\t"
                         "lsrs  %[u], %[g], #26\n\t"
                         "lsls  %[u], %[u], #5\n\t"
                         "orrs  %[t], %[t], %[u]\n\t"
                         "mov   %[u], %[b]\n\t"
                         "lsrs  %[u], %[u], #19\n\t"
                         "orrs  %[t], %[t], %[u]\n\t"
                         "strh  %[t], [%[ce], %[off]]\n"
                         "2:\n\t"
                         "add   %[z], %[dz]\n\t"
                         "add   %[r], %[dr]\n\t"
                         "add   %[g], %[dg]\n\t"
                         "add   %[b], %[db]\n\t"
                         "adds  %[off], %[off], #2\n\t"
                         "bne   1b" MR_T1_DIVIDED
                         : [off] "+l"(off), [z] "+l"(z), [r] "+l"(r), [g] "+l"(gs),
                           [b] "+h"(b), [t] "=&l"(t), [u] "=&l"(u)
                         : [ze] "l"(ze), [ce] "l"(ce), [dz] "h"(dz), [dr] "h"(dr),
                           [dg] "h"(dgs), [db] "h"(db)
                         : "cc", "memory");
}
#endif

#if MR_LANES64
/* The smooth RGB565 pixel loop of 64-bit hosts (span_px, row1_px): z, r,
 * g, b in two registers, "z lanes", each stepped per pixel by one add,
 * the second by add with carry:
 *   y = (z mod 2^14) 2^50 + r 2^24 + g,   x = b 2^21 + zz,  zz = z >> 14,
 * bits 48, 49 of y and 16..20 of x zero. Ranges: at every pixel drawn
 * z < 2^30 and the colours are below 2^24 (see plane; perspective colours
 * lie between their segment ends in [0, 2^24)), and the int32 step of
 * each value (sign-extended) is the true difference between two pixels
 * of a span, all of which are drawn (the one value congruent to it mod
 * 2^32 in [-2^31, 2^31): differences of values in [0, 2^30)).
 * Steps: dz = di 2^14 + df (di = dz >> 14 arithmetic, df = dz mod 2^14),
 *   dy = df 2^50 + dr 2^24 + dg (an integer in (-2^49, 2^64), kept mod
 *   2^64), dx = db 2^21 + di - f (mod 2^64), f = 1 when dy < 0, else 0.
 * One step: y + dy as integers is (frac + df) 2^50 + L with L = (r + dr)
 * 2^24 + (g + dg) in [0, 2^48) at the next pixel (both colours in
 * [0, 2^24)), so y becomes frac' 2^50 + L, frac' = (frac + df) mod 2^14,
 * the next pixel's y, and the add's carry is c, the carry of frac + df
 * (the sum reaches 2^64 exactly when frac + df >= 2^14), except when dy
 * < 0 (so df = 0 and c = 0): then the add of dy + 2^64 always carries, 1
 * = c + f. x + dx + carry is then b' 2^21 + zz + di + c as integers, zz +
 * di + c the next depth in [0, 2^16), b' = b + db in [0, 2^24): the next
 * pixel's x. (After the last pixel the lanes are not used.)
 * Pixel: m = y & my, my = r bits 19..23 (43..47) | g bits 18..23 (18..23),
 * times 2^27 + 2^14 + 2^8 (mod 2^64) has g's copies at 45..50, 32..37 and
 * 26..31 and r's at 57..61 and 51..55 (the third above 63): disjoint, no
 * carries, bits 40..44 zero. Or-ed with x (b bits 19..23 at 40..44, zero
 * above 44), bits 40..55 are r5 g6 b5, store_px's RGB565 value (the 16-bit
 * store drops the bits above). The depth is x's low 16 bits. (The 2^14
 * term has no use but to make the multiplier dear enough that the
 * compiler keeps the multiply.) */
static inline uint64_t zl_y(uint32_t z, uint32_t r, uint32_t g)
{
    return ((uint64_t)z << 50) | ((uint64_t)r << 24) | g;
}

static inline uint64_t zl_x(uint32_t z, uint32_t b)
{
    return ((uint64_t)b << 21) | (z >> 14);
}

static inline uint64_t zl_dy(uint32_t dz, uint32_t dr, uint32_t dg)
{
    return ((uint64_t)dz << 50) + ((uint64_t)(int64_t)(int32_t)dr << 24) +
           (uint64_t)(int64_t)(int32_t)dg;
}

/* dx from dz, db and dy = zl_dy(dz, dr, dg): |dr 2^24 + dg| < 2^49 and
 * df 2^50 <= 2^64 - 2^50, so the integer dy lies in (-2^49, 2^64 - 2^49)
 * and is negative exactly when dy mod 2^64 > 2^64 - 2^49 (f) */
static inline uint64_t zl_dx(uint32_t dz, uint32_t db, uint64_t dy)
{
    return ((uint64_t)(int64_t)(int32_t)db << 21) + (uint64_t)(int64_t)((int32_t)dz >> 14) -
           (dy > ~(uint64_t)0 - ((uint64_t)1 << 49));
}

/* Pixels ce[k] (and ze[k] with ztest), k = n .. -1 (n < 0), from the z
 * lanes y, x stepped by dy, dx; my the mask (opaque to the optimizer, so
 * that it stays in a register). Two pixels per step after an odd one. */
static inline __attribute__((always_inline)) void px565_zl(uint16_t *ce, mr_z16_t *ze,
                                                           intptr_t i, uint64_t y, uint64_t dy,
                                                           uint64_t x, uint64_t dx, uint64_t my,
                                                           const int ztest)
{
#define MR_PX565_ZL(I)                                                              \
    do {                                                                            \
        const uint16_t px_ = (uint16_t)((((y & my) * 0x8004100u) | x) >> 40);       \
        if (!ztest) {                                                               \
            ce[I] = px_;                                                            \
        } else if ((mr_z16_t)x < ze[I]) {                                           \
            ze[I] = (mr_z16_t)x;                                                    \
            ce[I] = px_;                                                            \
        }                                                                           \
    } while (0)
#if defined(__x86_64__)
    /* add, adc (GCC would otherwise rebuild the carry by a compare) */
#define MR_PX565_ZL_STEP()                                                          \
    __asm__("add %[dy], %[y]\n\tadc %[dx], %[x]"                                    \
            : [y] "+r"(y), [x] "+r"(x)                                              \
            : [dy] "rm"(dy), [dx] "rm"(dx)                                          \
            : "cc")
#else
#define MR_PX565_ZL_STEP()                                                          \
    do {                                                                            \
        const uint64_t s_ = y + dy;                                                 \
        x += dx + (s_ < dy);                                                        \
        y = s_;                                                                     \
    } while (0)
#endif
    if (i & 1) {
        /* opaque: the loop's first load is not hoisted above the test */
        __asm__("" : "+r"(i));
        MR_PX565_ZL(i);
        if (++i == 0)
            return;
        MR_PX565_ZL_STEP();
    }
    do {
        MR_PX565_ZL(i);
        MR_PX565_ZL_STEP();
        MR_PX565_ZL(i + 1);
        MR_PX565_ZL_STEP();
    } while ((i += 2) != 0);
#undef MR_PX565_ZL
#undef MR_PX565_ZL_STEP
}
#endif

/* One span: pixels x0..x1 of a row, z and colours from their values at x0
 * stepped by dz and dr, dg, db (in uint32, wrapping, as the int32 fields
 * of a span always did). Arguments, not a struct: the row loops inline it
 * with every value in a register (the pixel stores could alias a struct,
 * which would reload every step from memory). */
static inline __attribute__((always_inline)) void span_px(
    int fmt, int ztest, int smooth, uint8_t *row, mr_z16_t *zrow, int x0, int x1,
    uint32_t z, uint32_t dz, uint32_t r, uint32_t g, uint32_t b, uint32_t dr, uint32_t dg,
    uint32_t db, int dith, int y)
{
    if (fmt == MR_FMT_RGB565) {
        /* pointer walk; the packing is store_px's, regrouped:
         * ((r >> 16) & 0xF8) << 8 == (r >> 8) & 0xF800, and so on */
        if (x0 > x1)
            return;
        /* one negative index for both rows: i runs from x0 - x1 - 1 to -1 */
        uint16_t *const ce = (uint16_t *)(void *)row + x1 + 1;
        mr_z16_t *const ze = ztest ? zrow + x1 + 1 : zrow;
        intptr_t i = (intptr_t)x0 - x1 - 1;
        (void)dith;
        (void)y;
#if MR_LANES64
        if (smooth) {
            /* z lanes (px565_zl); without a depth test z is not used */
            if (!ztest)
                z = dz = 0;
            uint64_t my = ((uint64_t)0x1Fu << 43) | ((uint64_t)0x3Fu << 18);
            __asm__("" : "+r"(my));
            const uint64_t dy = zl_dy(dz, dr, dg);
            px565_zl(ce, ze, i, zl_y(z, r, g), dy, zl_x(z, b), zl_dx(dz, db, dy), my, ztest);
            return;
        }
#endif
#if MR_ASM_T1
        if (ztest && smooth) {
            span565_zs_t1(ce, ze, i, z, dz, r, g, b, dr, dg, db);
            return;
        }
#endif
        do {
            if (ztest) {
#if MR_LANES64
                const mr_z16_t zz = (mr_z16_t)(z >> 14); /* z < 2^30 (plane) */
#else
                uint32_t zz = z >> 14;
#endif
                if (zz < ze[i]) {
                    ze[i] = (mr_z16_t)zz;
                    ce[i] = (uint16_t)(((r >> 8) & 0xF800u) | ((g >> 13) & 0x7E0u) | (b >> 19));
                }
            } else {
                ce[i] = (uint16_t)(((r >> 8) & 0xF800u) | ((g >> 13) & 0x7E0u) | (b >> 19));
            }
            z += dz;
            if (smooth) {
                r += dr;
                g += dg;
                b += db;
            }
        } while (++i != 0);
        return;
    }
    for (int x = x0; x <= x1; x++) {
        if (ztest) {
            uint32_t zz = z >> 14;
            if (zz < zrow[x]) {
                zrow[x] = (mr_z16_t)zz;
                store_px(fmt, row, x, r >> 16, g >> 16, b >> 16, dith, y);
            }
        } else {
            store_px(fmt, row, x, r >> 16, g >> 16, b >> 16, dith, y);
        }
        z += dz;
        if (smooth) {
            r += dr;
            g += dg;
            b += db;
        }
    }
}

static inline __attribute__((always_inline)) void span_fill(int fmt, int ztest, int smooth,
                                                            span *s)
{
    span_px(fmt, ztest, smooth, s->row, s->zrow, s->x0, s->x1, (uint32_t)s->z,
            (uint32_t)s->dz, (uint32_t)s->r, (uint32_t)s->g, (uint32_t)s->b, (uint32_t)s->dr,
            (uint32_t)s->dg, (uint32_t)s->db, s->dith, s->y);
}

typedef void (*span_fn)(span *s);

#define MR_DEF_SPANS(F)                                                       \
    static void span_##F##_00(span *s) { span_fill(F, 0, 0, s); }             \
    static void span_##F##_01(span *s) { span_fill(F, 0, 1, s); }             \
    static void span_##F##_10(span *s) { span_fill(F, 1, 0, s); }             \
    static void span_##F##_11(span *s) { span_fill(F, 1, 1, s); }
#define MR_SPAN_ROW(F) {span_##F##_00, span_##F##_01, span_##F##_10, span_##F##_11}
#define MR_NO_SPANS {0, 0, 0, 0}

#if MR_CFG_FORMATS & MR_FMTBIT_RGB565
MR_DEF_SPANS(MR_FMT_RGB565)
#define MR_S0 MR_SPAN_ROW(MR_FMT_RGB565)
#else
#define MR_S0 MR_NO_SPANS
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB565_BE
MR_DEF_SPANS(MR_FMT_RGB565_BE)
#define MR_S1 MR_SPAN_ROW(MR_FMT_RGB565_BE)
#else
#define MR_S1 MR_NO_SPANS
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB888
MR_DEF_SPANS(MR_FMT_RGB888)
#define MR_S2 MR_SPAN_ROW(MR_FMT_RGB888)
#else
#define MR_S2 MR_NO_SPANS
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_RGB332
MR_DEF_SPANS(MR_FMT_RGB332)
#define MR_S3 MR_SPAN_ROW(MR_FMT_RGB332)
#else
#define MR_S3 MR_NO_SPANS
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_GRAY4
MR_DEF_SPANS(MR_FMT_GRAY4)
#define MR_S4 MR_SPAN_ROW(MR_FMT_GRAY4)
#else
#define MR_S4 MR_NO_SPANS
#endif
#if MR_CFG_FORMATS & MR_FMTBIT_MONO1
MR_DEF_SPANS(MR_FMT_MONO1)
#define MR_S5 MR_SPAN_ROW(MR_FMT_MONO1)
#else
#define MR_S5 MR_NO_SPANS
#endif

static const span_fn mr_spans[MR_FMT_COUNT][4] = {MR_S0, MR_S1, MR_S2, MR_S3, MR_S4, MR_S5};

/* ------------------------------------------------------------------ */
/* Triangle setup                                                       */
/* ------------------------------------------------------------------ */
/* Setup helpers inlined into the setup unless the build optimizes for
 * size. */
#ifdef __OPTIMIZE_SIZE__
#define MR_SETUP_INLINE
#else
#define MR_SETUP_INLINE inline __attribute__((always_inline))
#endif

/* MR_SETUP_UNROLL before a setup loop over the three colour channels:
 * unrolled on 64-bit hosts, where GCC keeps them rolled (counter, indexed
 * stores and spill reloads per channel; measured, x86-64 sphere1472
 * -5.8 k instructions per full frame, -6.5 k in 1-row bands); elsewhere
 * the compiler's choice (the Cortex-M code as tuned) */
#if UINTPTR_MAX > 0xFFFFFFFFu && defined(__GNUC__) && !defined(__clang__)
#define MR_SETUP_UNROLL _Pragma("GCC unroll 3")
#else
#define MR_SETUP_UNROLL
#endif

/* floor(a / b) with *rem = a - b floor(a / b) in [0, b), and a / b (C
 * truncation), for b > 0, through mr_sdiv64 (the C division, or an exact
 * 64/32 routine without a hardware divide) */
static MR_MAYBE_UNUSED inline int64_t floor_divmod(int64_t a, int64_t b, int64_t *rem)
{
    int64_t r, q = mr_sdiv64(a, b, &r);
    if (r < 0) { /* a < 0, inexact */
        r += b;
        q--;
    }
    *rem = r;
    return q;
}

static MR_MAYBE_UNUSED inline int64_t div_pos(int64_t a, int64_t b)
{
    int64_t r;
    return mr_sdiv64(a, b, &r);
}

#if MR_SOFT_DIV
/* floor_divmod with b prepared (mr_divisor_prep): the same quotient and
 * remainder (mr_sdiv64_by) */
static inline int64_t floor_divmod_by(const mr_divisor *v, int64_t a, int64_t b, int64_t *rem)
{
    int64_t r, q = mr_sdiv64_by(v, a, b, &r);
    if (r < 0) { /* a < 0, inexact */
        r += b;
        q--;
    }
    *rem = r;
    return q;
}
#endif

/* Exact edge walk. Per row y (centre py = 16 y + 8) an edge p -> q bounds
 * the span by E(x) = dx (py - y0) - dy (16 x + 8 - x0) >= thr (top-left
 * rule: thr 0 for dy < 0, 1 for dy > 0; horizontal edges only limit rows):
 *   dy < 0: x >= ceil(N / D),  N = thr - E(0), D = -16 dy
 *   dy > 0: x <= floor(N / D), N = E(0) - thr, D = 16 dy
 * N changes by the constant S = -+16 dx from row to row, so it is kept as
 * N = q D + r (0 <= r < D; a lower bound keeps its ceiling, N = q D - r)
 * and stepped with S = sq D + sr (r += sr, or r -= sr for a lower bound,
 * then one correction): the bound is the exact quotient of every row, the
 * same as dividing afresh, whatever row the walk starts at. With Q4
 * coordinates below 2^16, |N| < 2^34 and D >= 16, so q, r and the steps
 * fit in 32 bits. */
typedef struct edda {
    int32_t q, r, sq, sr, D;
} edda;

static MR_SETUP_INLINE void edda_init_c(edda *e, const mr_bvert *p, const mr_bvert *q, int y,
                                        const int lower)
{
    /* lower: a lower bound, dy < 0 (thr 0); else an upper one, dy > 0
     * (thr 1) */
#if MR_SOFT_DIV
    /* |dx|, |dy| < 2^16 and the row offsets < 2^20: int32 factors (and
     * int32 differences of the uint16 coordinates, no 64-bit ones) */
    const int32_t dx32 = (int32_t)q->x_q4 - (int32_t)p->x_q4;
    const int32_t dy32 = (int32_t)q->y_q4 - (int32_t)p->y_q4;
    const int32_t fy = 16 * (int32_t)y + 8 - (int32_t)p->y_q4;
    const int32_t fx = 8 - (int32_t)p->x_q4;
    /* without a hardware divide both divisions share D's normalization;
     * D = 16 |dy| is in [16, 2^20) (so mr_divisor_prep(D) is
     * mr_divisor_of(D), here mr_divisor_of20's) and |S| = 16 |dx| < 2^20
     * <= 2^20 D: the step is a 32-bit division with a quotient below 2^20
     * (mr_floor_div32_by, the same floor and remainder as floor_divmod_by) */
    const uint32_t ud = (uint32_t)(lower ? -16 * dy32 : 16 * dy32);
    const mr_divisor vd = mr_divisor_of20(ud);
    const int64_t D = ud;
    uint32_t usr;
    e->sq = mr_floor_div32_by(&vd, lower ? -16 * dx32 : 16 * dx32, ud, &usr);
    e->sr = (int32_t)usr;
    e->D = (int32_t)ud;
    /* the bound's numerator x = -N = e0 (lower: q = -floor(-N / D)) or
     * N = e0 - 1: when |dx|, |dy|, |fy| and |fx| (the factors of e0) are
     * all below 2^15, both products are below 2^30 in magnitude and e0
     * (and e0 - 1) fits int32; then with |x| < 2^20 D the 32-bit division */
    uint32_t fa = (uint32_t)(dx32 < 0 ? -dx32 : dx32) | (uint32_t)(dy32 < 0 ? -dy32 : dy32) |
                  (uint32_t)(fy < 0 ? -fy : fy) | (uint32_t)(fx < 0 ? -fx : fx);
    if (fa < 0x8000u) {
        int32_t x = (int32_t)((uint32_t)dx32 * (uint32_t)fy - (uint32_t)dy32 * (uint32_t)fx);
        if (!lower)
            x -= 1; /* e0 > -2^31 */
        uint32_t ux = x < 0 ? 0u - (uint32_t)x : (uint32_t)x, ur;
        if ((ux >> 20) < ud) {
            int32_t qx = mr_floor_div32_by(&vd, x, ud, &ur);
            e->q = lower ? -qx : qx;
            e->r = (int32_t)ur;
            return;
        }
    }
    int64_t e0 = mr_smul64(dx32, fy) - mr_smul64(dy32, fx);
    int64_t r, N = lower ? -e0 : e0 - 1;
    if (lower) { /* q = ceil(N / D) = -floor(-N / D), N = q D - r */
        e->q = (int32_t)-floor_divmod_by(&vd, -N, D, &r);
    } else {
        e->q = (int32_t)floor_divmod_by(&vd, N, D, &r);
    }
    e->r = (int32_t)r;
#else
    int64_t dx = (int64_t)q->x_q4 - p->x_q4;
    int64_t dy = (int64_t)q->y_q4 - p->y_q4;
    /* |dx|, |dy| < 2^16 and the row offsets < 2^20: int32 factors */
    int64_t e0 = mr_smul64((int32_t)dx, 16 * (int32_t)y + 8 - p->y_q4) -
                 mr_smul64((int32_t)dy, 8 - (int32_t)p->x_q4);
    int64_t N, S, D;
    if (lower) {
        N = -e0;
        S = -16 * dx;
        D = -16 * dy;
    } else {
        N = e0 - 1;
        S = 16 * dx;
        D = 16 * dy;
    }
    int64_t r, sr, sq = floor_divmod(S, D, &sr);
    /* the step's fields first: stored apart from q, r (GCC otherwise
     * packs the four into one vector store, eight instructions for four) */
    e->sq = (int32_t)sq;
    e->sr = (int32_t)sr;
    e->D = (int32_t)D;
    if (lower) { /* q = ceil(N / D) = -floor(-N / D), N = q D - r */
        e->q = (int32_t)-floor_divmod(-N, D, &r);
    } else {
        e->q = (int32_t)floor_divmod(N, D, &r);
    }
    e->r = (int32_t)r;
#endif
}

#if MR_ASM_T1 && MR_SOFT_DIV && MR_MUL32_ONLY
/* Armv6-M: edda_init in Thumb-1 assembly (mr_edda_lo_t1: a lower bound,
 * dy < 0; mr_edda_hi_t1: an upper one, dy > 0) with edda_init's integers
 * where its 32-bit path applies, else 0 returned (edda_init_c then does
 * the edge). With dx' = -+dx, dy' = -+dy (lower: -, so dy' > 0), fy =
 * 16 y + 8 - p.y and fx = 8 - p.x, the test
 *   (dx' + 2^15 - 1) | (dy' + 2^15 - 1) | (fy + 2^15 - 1) | (fx + 2^15 - 1) < 2^16
 * holds exactly when all four are in [-2^15 + 1, 2^15] (a negative sum
 * is a large unsigned one). Then each product of e' = dx' fy - dy' fx
 * (= -e0 for a lower bound, e0 for an upper one) is in [-2^15 (2^15 - 1),
 * 2^30], so |e'| <= 2^31 - 2^15 and x = -e' = e0 (lower) or e' - 1 =
 * e0 - 1 (upper) is exact in int32. The C test is tighter (each below
 * 2^15 in magnitude) and sends the few others to its 64-bit division:
 * the same exact floor either way. D = 16 dy', its divisor as
 * mr_divisor_of20's (steps of 8, 4, 2 and 1 from d 2^11, R as
 * mr_divisor_norm with mr_rcp_tab indexed by dn >> 22, in [256, 512),
 * from mr_rcp_tab - 512); the step S = 16 dx' and then x, when (|x| >>
 * 20) < D, by mr_floor_div32_by: mr_udiv32_q20_by's digits, h = N >> 20
 * of N = u 2^s (s in [11, 26]) as (u >> (32 - s)) 2^12 + ((u 2^s) mod
 * 2^32) >> 20, its zero digit skipped for h < dn >> 12 as there; a
 * negative quotient's floor one lower with the remainder D - r (a step
 * with -D <= S < D without the division: sq = 0, sr = S for S >= 0, else
 * sq = -1, sr = S + D); q negated for a lower bound. AAPCS: r0 = e, r1 = p, r2 = q (mr_bvert: x_q4 at 0,
 * y_q4 at 2), r3 = y; r4-r7 pushed; a 12-byte frame: e, x, S. */
int mr_edda_lo_t1(edda *e, const mr_bvert *p, const mr_bvert *q, int y);
int mr_edda_hi_t1(edda *e, const mr_bvert *p, const mr_bvert *q, int y);
typedef char mr_edda_t1_layout[(offsetof(edda, q) == 0 && offsetof(edda, r) == 4 &&
                                offsetof(edda, sq) == 8 && offsetof(edda, sr) == 12 &&
                                offsetof(edda, D) == 16 && offsetof(mr_bvert, x_q4) == 0 &&
                                offsetof(mr_bvert, y_q4) == 2)
                                   ? 1
                                   : -1];
/* floor(u / D) for u = r6 < 2^20 D: q in r1, the remainder in r6; r2 =
 * D, r3 = dn, r4 = s, r5 = R kept; r0, r7 clobbered. The first digit,
 * mostly 0 (skipped), computed out of line when not (MR_ED_T1_D1, after
 * the function's returns; ID names the instance) */
#define MR_ED_T1_DIV(ID)                                                       \
    "movs  r7, r6\n\t"                                                         \
    "lsls  r7, r4\n\t"                                                         \
    "movs  r1, #32\n\t"                                                        \
    "subs  r1, r1, r4\n\t"                                                     \
    "lsrs  r6, r1\n\t"                                                         \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r7, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "lsls  r7, r7, #12\n\t"                                                    \
    "lsrs  r0, r3, #12\n\t"                                                    \
    "cmp   r6, r0\n\t"                                                         \
    "blo   7f\n\t"                                                             \
    "b     .Led1_" ID "\n"                                                     \
    "7:\n\t"                                                                   \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r7, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "movs  r1, #0\n"                                                           \
    ".Led1r_" ID ":\n\t"                                                       \
    "lsrs  r0, r6, #15\n\t"                                                    \
    "muls  r0, r5\n\t"                                                         \
    "lsrs  r0, r0, #23\n\t"                                                    \
    "lsls  r6, r6, #8\n\t"                                                     \
    "lsls  r7, r7, #12\n\t"                                                    \
    "lsrs  r7, r7, #24\n\t"                                                    \
    "orrs  r6, r7\n\t"                                                         \
    "movs  r7, r0\n\t"                                                         \
    "muls  r7, r3\n\t"                                                         \
    "subs  r6, r6, r7\n\t"                                                     \
    "cmp   r6, r3\n\t"                                                         \
    "blo   3f\n\t"                                                             \
    "subs  r6, r6, r3\n\t"                                                     \
    "adds  r0, #1\n"                                                           \
    "3:\n\t"                                                                   \
    "orrs  r1, r0\n\t"                                                         \
    "lsrs  r6, r4\n\t"
/* the first digit when h >= dn >> 12: q's bits 19..8 into r1 */
#define MR_ED_T1_D1(ID)                                                        \
    ".Led1_" ID ":\n\t"                                                        \
    "lsrs  r1, r6, #15\n\t"                                                    \
    "muls  r1, r5\n\t"                                                         \
    "lsrs  r1, r1, #19\n\t"                                                    \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r7, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "movs  r0, r1\n\t"                                                         \
    "muls  r0, r3\n\t"                                                         \
    "subs  r6, r6, r0\n\t"                                                     \
    "cmp   r6, r3\n\t"                                                         \
    "blo   3f\n\t"                                                             \
    "subs  r6, r6, r3\n\t"                                                     \
    "adds  r1, #1\n"                                                           \
    "3:\n\t"                                                                   \
    "lsls  r1, r1, #8\n\t"                                                     \
    "b     .Led1r_" ID "\n\t"
/* the floor of the signed dividend at [sp, #off]: (q, r) = (r1, r6), for a
 * negative one r == 0 ? (-q, 0) : (-q - 1, D - r) */
#define MR_ED_T1_FLOOR(off)                                                    \
    "ldr   r0, [sp, #" off "]\n\t"                                             \
    "cmp   r0, #0\n\t"                                                         \
    "bge   5f\n\t"                                                             \
    "mvns  r1, r1\n\t"                                                         \
    "cmp   r6, #0\n\t"                                                         \
    "bne   6f\n\t"                                                             \
    "adds  r1, #1\n\t"                                                         \
    "b     5f\n"                                                               \
    "6:\n\t"                                                                   \
    "subs  r6, r2, r6\n"                                                       \
    "5:\n\t"
/* name; the differences (dx' in r6, dy' in r7 from p.x r4, p.y r5, q.x
 * r6, q.y r7); x from e' in r3; the quotient's sign */
#define MR_ED_T1_FN(name, DIFF, XOP, QNEG)                                     \
    ".pushsection .text." name ",\"ax\",%progbits\n\t"                         \
    ".balign 2\n\t"                                                            \
    ".global " name "\n\t"                                                     \
    ".hidden " name "\n\t"                                                     \
    ".type " name ", %function\n\t"                                            \
    ".thumb_func\n" name ":\n\t"                                               \
    "push  {r4, r5, r6, r7, lr}\n\t"                                           \
    "sub   sp, #12\n\t"                                                        \
    "str   r0, [sp, #0]\n\t"                                                   \
    "ldrh  r4, [r1, #0]\n\t"                                                   \
    "ldrh  r5, [r1, #2]\n\t"                                                   \
    "ldrh  r6, [r2, #0]\n\t"                                                   \
    "ldrh  r7, [r2, #2]\n\t" DIFF                                              \
    "lsls  r3, r3, #4\n\t"                                                     \
    "adds  r3, #8\n\t"                                                         \
    "subs  r3, r3, r5\n\t"                                                     \
    "movs  r5, #8\n\t"                                                         \
    "subs  r5, r5, r4\n\t"                                                     \
    "ldr   r4, =0x7FFF\n\t"                                                    \
    "adds  r0, r6, r4\n\t"                                                     \
    "adds  r1, r7, r4\n\t"                                                     \
    "orrs  r0, r1\n\t"                                                         \
    "adds  r1, r3, r4\n\t"                                                     \
    "orrs  r0, r1\n\t"                                                         \
    "adds  r1, r5, r4\n\t"                                                     \
    "orrs  r0, r1\n\t"                                                         \
    "lsrs  r0, r0, #16\n\t"                                                    \
    "beq   8f\n\t"                                                             \
    "b     9f\n"                                                               \
    "8:\n\t"                                                                   \
    "muls  r3, r6\n\t"                                                         \
    "muls  r5, r7\n\t"                                                         \
    "subs  r3, r3, r5\n\t" XOP                                                 \
    "str   r3, [sp, #4]\n\t"                                                   \
    "lsls  r2, r7, #4\n\t"                                                     \
    "lsls  r3, r7, #15\n\t"                                                    \
    "movs  r4, #11\n\t"                                                        \
    "lsrs  r0, r3, #23\n\t"                                                    \
    "bne   1f\n\t"                                                             \
    "lsls  r3, r3, #8\n\t"                                                     \
    "adds  r4, #8\n"                                                           \
    "1:\n\t"                                                                   \
    "lsrs  r0, r3, #27\n\t"                                                    \
    "bne   1f\n\t"                                                             \
    "lsls  r3, r3, #4\n\t"                                                     \
    "adds  r4, #4\n"                                                           \
    "1:\n\t"                                                                   \
    "lsrs  r0, r3, #29\n\t"                                                    \
    "bne   1f\n\t"                                                             \
    "lsls  r3, r3, #2\n\t"                                                     \
    "adds  r4, #2\n"                                                           \
    "1:\n\t"                                                                   \
    "lsrs  r0, r3, #30\n\t"                                                    \
    "bne   1f\n\t"                                                             \
    "lsls  r3, r3, #1\n\t"                                                     \
    "adds  r4, #1\n"                                                           \
    "1:\n\t"                                                                   \
    "lsrs  r0, r3, #22\n\t"                                                    \
    "lsls  r0, r0, #1\n\t"                                                     \
    "ldr   r1, =mr_rcp_tab - 512\n\t"                                          \
    "ldrh  r5, [r1, r0]\n\t"                                                   \
    "lsrs  r0, r3, #15\n\t"                                                    \
    "adds  r0, #1\n\t"                                                         \
    "muls  r0, r5\n\t"                                                         \
    "movs  r1, #128\n\t"                                                       \
    "lsls  r1, r1, #24\n\t"                                                    \
    "subs  r1, r1, r0\n\t"                                                     \
    "lsrs  r1, r1, #8\n\t"                                                     \
    "muls  r1, r5\n\t"                                                         \
    "lsrs  r1, r1, #23\n\t"                                                    \
    "adds  r5, r5, r1\n\t"                                                     \
    "lsls  r6, r6, #4\n\t"                                                     \
    "str   r6, [sp, #8]\n\t"                                                   \
    "cmp   r6, r2\n\t"                                                         \
    "bge   1f\n\t"                                                             \
    "adds  r0, r6, r2\n\t"                                                     \
    "bmi   1f\n\t"                                                             \
    "movs  r1, #0\n\t"                                                         \
    "cmp   r6, #0\n\t"                                                         \
    "bge   5f\n\t"                                                             \
    "subs  r1, #1\n\t"                                                         \
    "movs  r6, r0\n\t"                                                         \
    "b     5f\n"                                                               \
    "1:\n\t"                                                                   \
    "asrs  r0, r6, #31\n\t"                                                    \
    "eors  r6, r0\n\t"                                                         \
    "subs  r6, r6, r0\n\t" MR_ED_T1_DIV(name "s") MR_ED_T1_FLOOR("8")          \
    "ldr   r0, [sp, #0]\n\t"                                                   \
    "str   r1, [r0, #8]\n\t"                                                   \
    "str   r6, [r0, #12]\n\t"                                                  \
    "str   r2, [r0, #16]\n\t"                                                  \
    "ldr   r6, [sp, #4]\n\t"                                                   \
    "asrs  r0, r6, #31\n\t"                                                    \
    "eors  r6, r0\n\t"                                                         \
    "subs  r6, r6, r0\n\t"                                                     \
    "lsrs  r0, r6, #20\n\t"                                                    \
    "cmp   r0, r2\n\t"                                                         \
    "bhs   9f\n\t" MR_ED_T1_DIV(name "x") MR_ED_T1_FLOOR("4") QNEG             \
    "ldr   r0, [sp, #0]\n\t"                                                   \
    "str   r1, [r0, #0]\n\t"                                                   \
    "str   r6, [r0, #4]\n\t"                                                   \
    "movs  r0, #1\n\t"                                                         \
    "add   sp, #12\n\t"                                                        \
    "pop   {r4, r5, r6, r7, pc}\n"                                             \
    "9:\n\t"                                                                   \
    "movs  r0, #0\n\t"                                                         \
    "add   sp, #12\n\t"                                                        \
    "pop   {r4, r5, r6, r7, pc}\n\t"                                           \
    MR_ED_T1_D1(name "s") MR_ED_T1_D1(name "x")                                \
    ".ltorg\n\t"                                                               \
    ".size " name ", . - " name "\n\t"                                         \
    ".popsection\n\t"
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        MR_ED_T1_FN("mr_edda_lo_t1", "subs  r6, r4, r6\n\tsubs  r7, r5, r7\n\t",
                    "negs  r3, r3\n\t", "negs  r1, r1\n\t")
        MR_ED_T1_FN("mr_edda_hi_t1", "subs  r6, r6, r4\n\tsubs  r7, r7, r5\n\t",
                    "subs  r3, #1\n\t", "")
        MR_T1_DIVIDED);

/* the C edge when the assembly's 32-bit path does not apply */
static __attribute__((noinline)) void edda_init_ol(edda *e, const mr_bvert *p, const mr_bvert *q,
                                                   int y, int lower)
{
    edda_init_c(e, p, q, y, lower);
}

static MR_SETUP_INLINE void edda_init(edda *e, const mr_bvert *p, const mr_bvert *q, int y,
                                      const int lower)
{
    if (!(lower ? mr_edda_lo_t1(e, p, q, y) : mr_edda_hi_t1(e, p, q, y)))
        edda_init_ol(e, p, q, y, lower);
}
#else
static MR_SETUP_INLINE void edda_init(edda *e, const mr_bvert *p, const mr_bvert *q, int y,
                                      const int lower)
{
    edda_init_c(e, p, q, y, lower);
}
#endif

/* A plane: value at pixel centre P (Q4) = base + (gx (Px - ax) + gy (Py - ay)) >> 4
 * (gradients per pixel, fixed point). With Px = 16 x + 8, Py = 16 y + 8 the
 * value at (x + i, y + j) is exactly that at (x, y) + gx i + gy j (the
 * multiples of 16 pass through the floor shift unchanged), so the value at
 * a pixel is a sum of steps; it is kept modulo 2^32 (uint32), which gives
 * the same low 32 bits as the 64-bit evaluation.
 * Range at a pixel centre P in the closed triangle (every pixel drawn):
 * the unrounded plane interpolates the vertex values, 2^F f + bias with f
 * in [0, fmax]; gx and gy are the exact gradients rounded to nearest
 * (error <= 1/2 each), |Px - ax|, |Py - ay| < 2^16, so the value is off
 * by less than (2^16 + 2^16) / (2 * 16) + 1 = 2^12 + 1. Depth (F = 14,
 * bias 2^13, fmax = 65535) lies in (0, 2^30), an affine colour (F = 16,
 * bias 2^15, fmax = 255) in (0, 2^24): no wrap, and z >> 14 < 2^16. */

/* The triangle's geometry shared by its planes. */
typedef struct pgeo {
#if MR_MUL32_ONLY
    int32_t abx, aby, acx, acy; /* |.| < 2^16: no 64-bit copies */
    int64_t area, half;
#else
    int64_t abx, aby, acx, acy, area, half;
#endif
#if !MR_MUL32_ONLY
    uint64_t ox, oy; /* 16 xl + 8 - ax, 16 y0 + 8 - ay: P of the first value */
#endif
    uint32_t sq;     /* the lower bound's step per row */
#if MR_SOFT_DIV || MR_HW_DIV32
    mr_divisor av;   /* mr_divisor_prep(area), for plane_init's divisions */
#endif
#if MR_MUL32_ONLY
    /* emax: |abx| | |aby| | |acx| | |acy| (< 2^16, so each of the four is
     * <= emax); ou, ov: the low words of ox >> 4, oy >> 4 (arithmetic, of
     * the signed values); ow, owy: ox & 15, oy & 15 (plane_init's t) */
    uint32_t emax, ou, ov, ow, owy;
#endif
#if MR_MUL32_ONLY && MR_SOFT_DIV
    /* alim: area when av.dn != 0 (area < 2^31), else 0: U >> 32 < alim is
     * grad_div32's and grad_div64's test of both */
    uint32_t alim;
#endif
} pgeo;

/* The low 64 bits of a b: on targets with 32-bit products only one
 * 32x32->64 product and the cross terms' low words (no 64x64 library
 * call); elsewhere the plain product. */
static MR_MAYBE_UNUSED inline uint64_t mul64_lo(uint64_t a, uint64_t b)
{
#if MR_MUL32_ONLY
    uint32_t al = (uint32_t)a, ah = (uint32_t)(a >> 32), bl = (uint32_t)b,
             bh = (uint32_t)(b >> 32);
    return mr_umul64(al, bl) + ((uint64_t)(ah * bl + al * bh) << 32);
#else
    return a * b;
#endif
}

#if MR_MUL32_ONLY && MR_SOFT_DIV
/* The gradients as the two words plane_init's sums take (no 64-bit
 * values): a gradient gx's low word and ga = bits 4..35 of gx = floor(gx /
 * 16) mod 2^32. For gx = +-q, q < 2^32 (the prepared division's
 * quotient): q gives q and q >> 4; -q with q > 0 the low word 0 - q and
 * floor(-q / 16) = -ceil(q / 16) = -(((q - 1) >> 4) + 1) = ~((q - 1) >>
 * 4); -0 = 0 gives 0 and 0. */
static MR_SETUP_INLINE uint32_t grad_q_words(int neg, uint32_t q, uint32_t *ga)
{
    if (neg && q != 0) {
        *ga = ~((q - 1u) >> 4);
        return 0u - q;
    }
    *ga = q >> 4;
    return q;
}

/* div_pos(n 2^k +- half, area) (+ for n >= 0) for an int32 n, 0 < k < 32,
 * as grad_q_words' two words: the dividend's magnitude is U = |n| 2^k +
 * half (n < 0: -(n 2^k - half)), and C truncation gives sign(n)
 * floor(U / area); with area prepared (area < 2^31, so half < 2^30: its
 * low word) and U < 2^32 area that floor is mr_udiv64_by's (no 64-bit
 * negations), otherwise mr_sdiv64 of the same dividend (alim = 0 when
 * area >= 2^31: the test fails whatever the low word gives) */
static MR_SETUP_INLINE uint32_t grad_div32(const pgeo *g, int32_t n, const int k, uint32_t *ga)
{
    uint32_t u = n < 0 ? 0u - (uint32_t)n : (uint32_t)n;
    uint64_t U = ((uint64_t)u << k) + (uint32_t)g->half;
    if ((uint32_t)(U >> 32) < g->alim)
        return grad_q_words(n < 0, mr_udiv64_q_by(&g->av, U), ga);
    int64_t nk = (int64_t)n * ((int64_t)1 << k), rr;
    int64_t gx = mr_sdiv64(nk >= 0 ? nk + g->half : nk - g->half, g->area, &rr);
    *ga = (uint32_t)((uint64_t)gx >> 4);
    return (uint32_t)gx;
}

/* mr_sdiv64_by(&g->av, n +- half, area) (+ for n >= 0) for |n| < 2^62, as
 * grad_q_words' two words: the dividend's magnitude is |n| + half and its
 * sign n's, so the same test and quotient (mr_udiv64_q_by: without the
 * remainder), else the C quotient (mr_sdiv64) of the same dividend */
static MR_SETUP_INLINE uint32_t grad_div64(const pgeo *g, int64_t n, uint32_t *ga)
{
    uint64_t U = (n < 0 ? 0u - (uint64_t)n : (uint64_t)n) + (uint32_t)g->half;
    if ((U >> 32) < g->alim)
        return grad_q_words(n < 0, mr_udiv64_q_by(&g->av, U), ga);
    int64_t rr;
    int64_t gx = mr_sdiv64(n >= 0 ? n + g->half : n - g->half, g->area, &rr);
    *ga = (uint32_t)((uint64_t)gx >> 4);
    return (uint32_t)gx;
}
#endif

#if MR_ASM_T1 && MR_SOFT_DIV && MR_MUL32_ONLY
/* Armv6-M: plane_init's 32-bit path (32-bit numerators) in Thumb-1
 * assembly, for k = F + 4 = 18 (depth, q: mr_plane18_t1) and 20 (affine
 * colours: mr_plane20_t1), with plane_init's integers: v points at the
 * plane's value (zl, cl[k] or ql of tri_st; its step 20 bytes on, its x
 * gradient 40: mr_plane_t1_layout) holding (fa << F) + bias; db, dc the
 * value differences with the edge components below the 32-bit path's
 * bound (plane_init's test), so
 *   ax = db acy - dc aby, ay = dc abx - db acx
 * exactly in 32 bits; each gradient is grad_div32's: U = |n| 2^k + half
 * (half < 2^30: its low word) below alim 2^32 (else 0 is returned, the
 * C code then does the plane), q = floor(U / area) by mr_udiv64_by's
 * digits (N = U 2^s, partial remainder h, the digits 12, 12, 8 with the
 * same zero-digit skips; the low bits consumed from the top of l shifted
 * by 12 per digit), the words of +-q by grad_q_words; then v += t4, st =
 * gy + gx sq, gx stored, 1 returned. AAPCS: r0 = v, r1 = g (pgeo, kept in
 * r1; offsets mr_pgeo_t1_layout), r2 = db, r3 = dc; r4-r7 pushed; a
 * 24-byte frame: v, ay, the sign of n, gx ox's part, its low bits'
 * product, gx. */
int mr_plane18_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
int mr_plane20_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
/* the same for k = 10 (the perspective colours c q, F = 6, differences
 * below 2^24) with the numerators from plane_init's 12-bit parts of db,
 * dc, when they are int32 (else 0 returned) */
int mr_plane10_t1(uint32_t *v, const pgeo *g, int32_t db, int32_t dc);
typedef char mr_pgeo_t1_layout[(offsetof(pgeo, abx) == 0 && offsetof(pgeo, aby) == 4 &&
                                offsetof(pgeo, acx) == 8 && offsetof(pgeo, acy) == 12 &&
                                offsetof(pgeo, half) == 24 && offsetof(pgeo, sq) == 32 &&
                                offsetof(pgeo, av) == 36 && offsetof(mr_divisor, dn) == 0 &&
                                offsetof(mr_divisor, R) == 4 && offsetof(mr_divisor, s) == 8 &&
                                offsetof(pgeo, ou) == 52 && offsetof(pgeo, ov) == 56 &&
                                offsetof(pgeo, ow) == 60 && offsetof(pgeo, owy) == 64 &&
                                offsetof(pgeo, alim) == 68)
                                   ? 1
                                   : -1];
/* one 12-bit digit of mr_div_digit (r6 = h, r4 = l's next bits at its
 * top, r2 = dn, r5 = R) into r3, h the remainder, l shifted on; skipped
 * (h < dn >> 12: the digit 0, h shifted in) to 2f with r3 = 0 */
#define MR_PL_T1_DIGIT12                                                       \
    "lsrs  r0, r2, #12\n\t"                                                    \
    "movs  r3, #0\n\t"                                                         \
    "cmp   r6, r0\n\t"                                                         \
    "bhs   1f\n\t"                                                             \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r4, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "lsls  r4, r4, #12\n\t"                                                    \
    "b     2f\n"                                                               \
    "1:\n\t"                                                                   \
    "lsrs  r3, r6, #15\n\t"                                                    \
    "muls  r3, r5\n\t"                                                         \
    "lsrs  r3, r3, #19\n\t"                                                    \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r4, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "lsls  r4, r4, #12\n\t"                                                    \
    "movs  r0, r3\n\t"                                                         \
    "muls  r0, r2\n\t"                                                         \
    "subs  r6, r6, r0\n\t"                                                     \
    "cmp   r6, r2\n\t"                                                         \
    "blo   3f\n\t"                                                             \
    "subs  r6, r6, r2\n\t"                                                     \
    "adds  r3, #1\n"                                                           \
    "3:\n\t"
/* a gradient of n = r4 (r1 = g): its sign at [sp, #8], q in r7, then the
 * words: r7 = gx's low word, r3 = bits 4..35; U >= alim 2^32 to 9f. The
 * first digit, mostly 0 (skipped), computed out of line when not
 * (MR_PL_T1_D1, after the function's returns; ID names the instance) */
#define MR_PL_T1_GRAD(K, K32, ID)                                              \
    "asrs  r2, r4, #31\n\t"                                                    \
    "str   r2, [sp, #8]\n\t"                                                   \
    "eors  r4, r2\n\t"                                                         \
    "subs  r4, r4, r2\n\t"                                                     \
    "lsrs  r6, r4, #" K32 "\n\t"                                               \
    "lsls  r4, r4, #" K "\n\t"                                                 \
    "ldr   r3, [r1, #24]\n\t"                                                  \
    "movs  r0, #0\n\t"                                                         \
    "adds  r4, r4, r3\n\t"                                                     \
    "adcs  r6, r0\n\t"                                                         \
    "ldr   r3, [r1, #68]\n\t"                                                  \
    "cmp   r6, r3\n\t"                                                         \
    "blo   8f\n\t"                                                             \
    "b     9f\n"                                                               \
    "8:\n\t"                                                                   \
    "ldr   r3, [r1, #44]\n\t"                                                  \
    "movs  r0, r4\n\t"                                                         \
    "lsls  r4, r3\n\t"                                                         \
    "lsls  r6, r3\n\t"                                                         \
    "movs  r5, #32\n\t"                                                        \
    "subs  r5, r5, r3\n\t"                                                     \
    "lsrs  r0, r5\n\t"                                                         \
    "orrs  r6, r0\n\t"                                                         \
    "ldr   r2, [r1, #36]\n\t"                                                  \
    "ldr   r5, [r1, #40]\n\t"                                                  \
    "lsrs  r0, r2, #12\n\t"                                                    \
    "cmp   r6, r0\n\t"                                                         \
    "blo   7f\n\t"                                                             \
    "b     .Lpl1_" ID "\n"                                                     \
    "7:\n\t"                                                                   \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r4, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "lsls  r4, r4, #12\n\t"                                                    \
    "movs  r7, #0\n"                                                           \
    ".Lpl1r_" ID ":\n\t"                                                       \
    MR_PL_T1_DIGIT12                                                           \
    "2:\n\t"                                                                   \
    "lsls  r3, r3, #8\n\t"                                                     \
    "orrs  r7, r3\n\t"                                                         \
    "lsrs  r3, r6, #15\n\t"                                                    \
    "muls  r3, r5\n\t"                                                         \
    "lsrs  r3, r3, #23\n\t"                                                    \
    "lsls  r6, r6, #8\n\t"                                                     \
    "lsrs  r0, r4, #24\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "movs  r0, r3\n\t"                                                         \
    "muls  r0, r2\n\t"                                                         \
    "subs  r6, r6, r0\n\t"                                                     \
    "cmp   r6, r2\n\t"                                                         \
    "blo   3f\n\t"                                                             \
    "adds  r3, #1\n"                                                           \
    "3:\n\t"                                                                   \
    "orrs  r7, r3\n\t"                                                         \
    "ldr   r0, [sp, #8]\n\t"                                                   \
    "lsrs  r3, r7, #4\n\t"                                                     \
    "cmp   r0, #0\n\t"                                                         \
    "beq   4f\n\t"                                                             \
    "negs  r7, r7\n\t"                                                         \
    "bmi   7f\n\t"                                                             \
    "b     .Lplw_" ID "\n"                                                     \
    "7:\n\t"                                                                   \
    "asrs  r3, r7, #4\n"                                                       \
    "4:\n\t"                                                                   \
    ".Lplwr_" ID ":\n\t"                                                       \
/* ax, ay (r4, [sp, #4]) from db, dc (r2, r3) */
#define MR_PL_T1_AXY                                                           \
    "ldr   r4, [r1, #12]\n\t"                                                  \
    "muls  r4, r2\n\t"                                                         \
    "ldr   r5, [r1, #4]\n\t"                                                   \
    "muls  r5, r3\n\t"                                                         \
    "subs  r4, r4, r5\n\t"                                                     \
    "ldr   r5, [r1, #0]\n\t"                                                   \
    "muls  r5, r3\n\t"                                                         \
    "ldr   r6, [r1, #8]\n\t"                                                   \
    "muls  r6, r2\n\t"                                                         \
    "subs  r5, r5, r6\n\t"                                                     \
    "str   r5, [sp, #4]\n\t"
/* ax, ay as the 12-bit parts' products of db, dc (r2, r3, |.| < 2^24):
 * xh 2^12 + xl, yh 2^12 + yl (plane_init's parts, each below 2^29 in
 * magnitude), for xh and yh in [-2^18, 2^18) int32 (below 2^30 + 2^29 in
 * magnitude), else to 9f */
#define MR_PL_T1_AXY12                                                         \
    "asrs  r4, r2, #12\n\t"                                                    \
    "lsls  r2, r2, #20\n\t"                                                    \
    "lsrs  r2, r2, #20\n\t"                                                    \
    "asrs  r5, r3, #12\n\t"                                                    \
    "lsls  r3, r3, #20\n\t"                                                    \
    "lsrs  r3, r3, #20\n\t"                                                    \
    "ldr   r6, [r1, #12]\n\t"                                                  \
    "ldr   r7, [r1, #4]\n\t"                                                   \
    "movs  r0, r4\n\t"                                                         \
    "muls  r0, r6\n\t"                                                         \
    "muls  r6, r2\n\t"                                                         \
    "str   r6, [sp, #8]\n\t"                                                   \
    "movs  r6, r5\n\t"                                                         \
    "muls  r6, r7\n\t"                                                         \
    "subs  r0, r0, r6\n\t"                                                     \
    "muls  r7, r3\n\t"                                                         \
    "ldr   r6, [sp, #8]\n\t"                                                   \
    "subs  r6, r6, r7\n\t"                                                     \
    "movs  r7, #1\n\t"                                                         \
    "lsls  r7, r7, #18\n\t"                                                    \
    "adds  r7, r0, r7\n\t"                                                     \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "beq   8f\n\t"                                                             \
    "b     9f\n"                                                               \
    "8:\n\t"                                                                   \
    "lsls  r0, r0, #12\n\t"                                                    \
    "adds  r0, r0, r6\n\t"                                                     \
    "str   r0, [sp, #8]\n\t"                                                   \
    "ldr   r6, [r1, #0]\n\t"                                                   \
    "ldr   r7, [r1, #8]\n\t"                                                   \
    "muls  r5, r6\n\t"                                                         \
    "muls  r6, r3\n\t"                                                         \
    "muls  r4, r7\n\t"                                                         \
    "muls  r7, r2\n\t"                                                         \
    "subs  r5, r5, r4\n\t"                                                     \
    "subs  r6, r6, r7\n\t"                                                     \
    "movs  r7, #1\n\t"                                                         \
    "lsls  r7, r7, #18\n\t"                                                    \
    "adds  r7, r5, r7\n\t"                                                     \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "beq   8f\n\t"                                                             \
    "b     9f\n"                                                               \
    "8:\n\t"                                                                   \
    "lsls  r5, r5, #12\n\t"                                                    \
    "adds  r5, r5, r6\n\t"                                                     \
    "str   r5, [sp, #4]\n\t"                                                   \
    "ldr   r4, [sp, #8]\n\t"
/* out of line: the first digit when h >= dn >> 12 (q's bits 31..20 into
 * r7), and a negative gradient's words when -q mod 2^32 is not negative
 * as an int32 (q = 0: 0, 0; q > 2^31: ~((q - 1) >> 4)); for 0 < q <= 2^31
 * the words are -q and its arithmetic shift by 4 (-q as an int32) */
#define MR_PL_T1_D1(ID)                                                        \
    ".Lpl1_" ID ":\n\t"                                                        \
    "lsrs  r3, r6, #15\n\t"                                                    \
    "muls  r3, r5\n\t"                                                         \
    "lsrs  r3, r3, #19\n\t"                                                    \
    "lsls  r6, r6, #12\n\t"                                                    \
    "lsrs  r0, r4, #20\n\t"                                                    \
    "orrs  r6, r0\n\t"                                                         \
    "lsls  r4, r4, #12\n\t"                                                    \
    "movs  r0, r3\n\t"                                                         \
    "muls  r0, r2\n\t"                                                         \
    "subs  r6, r6, r0\n\t"                                                     \
    "cmp   r6, r2\n\t"                                                         \
    "blo   3f\n\t"                                                             \
    "subs  r6, r6, r2\n\t"                                                     \
    "adds  r3, #1\n"                                                           \
    "3:\n\t"                                                                   \
    "lsls  r7, r3, #20\n\t"                                                    \
    "b     .Lpl1r_" ID "\n"                                                    \
    ".Lplw_" ID ":\n\t"                                                        \
    "cmp   r7, #0\n\t"                                                         \
    "beq   1f\n\t"                                                             \
    "negs  r3, r7\n\t"                                                         \
    "subs  r3, #1\n\t"                                                         \
    "lsrs  r3, r3, #4\n\t"                                                     \
    "mvns  r3, r3\n"                                                           \
    "1:\n\t"                                                                   \
    "b     .Lplwr_" ID "\n\t"
#define MR_PL_T1_FN(name, K, K32, PRE)                                         \
    ".pushsection .text." name ",\"ax\",%progbits\n\t"                         \
    ".balign 2\n\t"                                                            \
    ".global " name "\n\t"                                                     \
    ".hidden " name "\n\t"                                                     \
    ".type " name ", %function\n\t"                                            \
    ".thumb_func\n" name ":\n\t"                                               \
    "push  {r4, r5, r6, r7, lr}\n\t"                                           \
    "sub   sp, #24\n\t"                                                        \
    "str   r0, [sp, #0]\n\t" PRE                                               \
    MR_PL_T1_GRAD(K, K32, name "x")                                            \
    "ldr   r2, [r1, #60]\n\t"                                                  \
    "muls  r3, r2\n\t"                                                         \
    "movs  r0, #15\n\t"                                                        \
    "ands  r0, r7\n\t"                                                         \
    "muls  r0, r2\n\t"                                                         \
    "str   r0, [sp, #16]\n\t"                                                  \
    "ldr   r2, [r1, #52]\n\t"                                                  \
    "muls  r2, r7\n\t"                                                         \
    "adds  r3, r3, r2\n\t"                                                     \
    "str   r3, [sp, #12]\n\t"                                                  \
    "str   r7, [sp, #20]\n\t"                                                  \
    "ldr   r4, [sp, #4]\n\t"                                                   \
    MR_PL_T1_GRAD(K, K32, name "y")                                            \
    "ldr   r2, [r1, #64]\n\t"                                                  \
    "muls  r3, r2\n\t"                                                         \
    "movs  r0, #15\n\t"                                                        \
    "ands  r0, r7\n\t"                                                         \
    "muls  r0, r2\n\t"                                                         \
    "ldr   r2, [sp, #16]\n\t"                                                  \
    "adds  r0, r0, r2\n\t"                                                     \
    "lsrs  r0, r0, #4\n\t"                                                     \
    "ldr   r2, [r1, #56]\n\t"                                                  \
    "muls  r2, r7\n\t"                                                         \
    "adds  r3, r3, r2\n\t"                                                     \
    "adds  r3, r3, r0\n\t"                                                     \
    "ldr   r2, [sp, #12]\n\t"                                                  \
    "adds  r3, r3, r2\n\t"                                                     \
    "ldr   r0, [sp, #0]\n\t"                                                   \
    "ldr   r2, [r0, #0]\n\t"                                                   \
    "adds  r2, r2, r3\n\t"                                                     \
    "str   r2, [r0, #0]\n\t"                                                   \
    "ldr   r4, [sp, #20]\n\t"                                                  \
    "str   r4, [r0, #40]\n\t"                                                  \
    "ldr   r2, [r1, #32]\n\t"                                                  \
    "muls  r2, r4\n\t"                                                         \
    "adds  r2, r2, r7\n\t"                                                     \
    "str   r2, [r0, #20]\n\t"                                                  \
    "movs  r0, #1\n\t"                                                         \
    "add   sp, #24\n\t"                                                        \
    "pop   {r4, r5, r6, r7, pc}\n"                                             \
    "9:\n\t"                                                                   \
    "movs  r0, #0\n\t"                                                         \
    "add   sp, #24\n\t"                                                        \
    "pop   {r4, r5, r6, r7, pc}\n\t"                                           \
    MR_PL_T1_D1(name "x") MR_PL_T1_D1(name "y")                                \
    ".size " name ", . - " name "\n\t"                                         \
    ".popsection\n\t"
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        MR_PL_T1_FN("mr_plane18_t1", "18", "14", MR_PL_T1_AXY)
        MR_PL_T1_FN("mr_plane20_t1", "20", "12", MR_PL_T1_AXY)
        MR_PL_T1_FN("mr_plane10_t1", "10", "22", MR_PL_T1_AXY12)
        MR_T1_DIVIDED);
#define MR_PLANE_T1 1
#else
#define MR_PLANE_T1 0
#endif

/* A plane's x gradient, its value at (xl, y0) (the first row's lower
 * bound) and its step to the next row's bound, gy + gx sq (mod 2^32). */
#if MR_MUL32_ONLY
/* plane_init's vertex values and bias: the values are below 2^24 (c q)
 * and fa 2^F + bias below 2^30 (depth: 65535 2^14 + 2^13), so int32 on
 * targets with 32-bit products (no 64-bit copies); int64 elsewhere */
typedef int32_t plane_val;
#else
typedef int64_t plane_val;
#endif

static MR_SETUP_INLINE void plane_init(uint32_t *gxo, uint32_t *vo, uint32_t *sto, plane_val fa,
                                       plane_val fb, plane_val fc, int F, const pgeo *g,
                                       plane_val bias, const int vbits)
{
    /* vbits: the values' differences are below 2^vbits in magnitude (the
     * caller's bound, a constant) */
    int64_t db = fb - fa, dc = fc - fa;
    /* |db|, |dc| < 2^24 (values below 255 2^16), edge vectors < 2^16:
     * int32 factors */
    int32_t db32 = (int32_t)db, dc32 = (int32_t)dc;
#if MR_PLANE_T1
    /* the 32-bit path below (F 14 and 16) and the 12-bit parts' one (F 6)
     * in Thumb-1; the C code when they return 0 (it stores every output,
     * *vo too) */
    if ((F == 14 || F == 16) && vbits <= 20 && (vbits <= 14 || g->emax < (1u << (30 - vbits)))) {
        *vo = (uint32_t)((fa << F) + bias);
        if (F == 14 ? mr_plane18_t1(vo, g, db32, dc32) : mr_plane20_t1(vo, g, db32, dc32))
            return;
    } else if (F == 6 && vbits == 24) {
        *vo = (uint32_t)((fa << F) + bias);
        if (mr_plane10_t1(vo, g, db32, dc32))
            return;
    }
#endif
    int64_t nx, ny;
#if MR_MUL32_ONLY && MR_SOFT_DIV
    uint32_t gxl, gyl, ga, gc; /* grad_div32's words of gx and gy */
#else
    int64_t gx, gy;
#endif
    /* round to nearest: gradients in 2^F units per pixel */
    int64_t half = g->half, area = g->area;
#if MR_MUL32_ONLY
    /* |db|, |dc| < 2^vbits and the edge components <= emax < 2^(30 -
     * vbits): each product is below 2^30 in magnitude and both
     * differences below 2^31, so 32-bit products give them exactly (no
     * 32x32->64 products). Affine colours (vbits 8) always qualify. */
    if (vbits <= 20 && (vbits <= 14 || g->emax < (1u << (30 - vbits)))) {
        int32_t ax32 = (int32_t)((uint32_t)db32 * (uint32_t)g->acy -
                                 (uint32_t)dc32 * (uint32_t)g->aby);
        int32_t ay32 = (int32_t)((uint32_t)dc32 * (uint32_t)g->abx -
                                 (uint32_t)db32 * (uint32_t)g->acx);
#if MR_SOFT_DIV
        gxl = grad_div32(g, ax32, F + 4, &ga);
        gyl = grad_div32(g, ay32, F + 4, &gc);
        goto grads;
#else
        nx = (int64_t)ax32 * ((int64_t)1 << (F + 4));
        ny = (int64_t)ay32 * ((int64_t)1 << (F + 4));
#endif
    } else
#else
    (void)vbits;
#endif
    {
#if MR_MUL32_ONLY
        /* db = bh 2^12 + bl with bl = db & 4095 in [0, 2^12) and bh = db >> 12
         * (arithmetic) in [-2^12, 2^12) for |db| < 2^24, dc likewise: with the
         * edge components below 2^16 in magnitude each product of a part is
         * below 2^28, so the numerator's parts xh 2^12 + xl are int32
         * (32-bit products, no 32x32->64 ones) */
        const int32_t acy = (int32_t)g->acy, aby = (int32_t)g->aby, abx = (int32_t)g->abx,
                      acx = (int32_t)g->acx;
        const int32_t bh = db32 >> 12, bl = db32 & 4095, ch = dc32 >> 12, cl = dc32 & 4095;
        const int32_t xh = bh * acy - ch * aby, xl = bl * acy - cl * aby;
        const int32_t yh = ch * abx - bh * acx, yl = cl * abx - bl * acx;
        nx = (int64_t)xh * ((int64_t)1 << (F + 16)) + (int64_t)xl * ((int64_t)1 << (F + 4));
        ny = (int64_t)yh * ((int64_t)1 << (F + 16)) + (int64_t)yl * ((int64_t)1 << (F + 4));
#else
        nx = (mr_smul64(db32, (int32_t)g->acy) - mr_smul64(dc32, (int32_t)g->aby)) * 16;
        ny = (mr_smul64(dc32, (int32_t)g->abx) - mr_smul64(db32, (int32_t)g->acx)) * 16;
        nx *= (int64_t)1 << F;
        ny *= (int64_t)1 << F;
#endif
    }
#if MR_SOFT_DIV || MR_HW_DIV32
    /* without a hardware divide, or without a 64-bit one, the planes share
     * the area's normalization (pgeo.av): mr_sdiv64_by gives div_pos's
     * quotients */
#if MR_MUL32_ONLY && MR_SOFT_DIV
    (void)half;
    (void)area;
    gxl = grad_div64(g, nx, &ga);
    gyl = grad_div64(g, ny, &gc);
#else
    int64_t r;
    gx = mr_sdiv64_by(&g->av, nx >= 0 ? nx + half : nx - half, area, &r);
    gy = mr_sdiv64_by(&g->av, ny >= 0 ? ny + half : ny - half, area, &r);
#endif
#else
    /* nx + half or nx - half as nx plus a selected offset (-half the
     * same for every plane of the triangle) */
    const int64_t nhalf = -half;
    gx = div_pos(nx + (nx >= 0 ? half : nhalf), area);
    gy = div_pos(ny + (ny >= 0 ? half : nhalf), area);
#endif
#if MR_MUL32_ONLY && MR_SOFT_DIV
grads:;
#elif MR_MUL32_ONLY
    uint32_t gxl = (uint32_t)gx, gyl = (uint32_t)gy;
    uint32_t ga = (gxl >> 4) | ((uint32_t)((uint64_t)gx >> 32) << 28);
    uint32_t gc = (gyl >> 4) | ((uint32_t)((uint64_t)gy >> 32) << 28);
#endif
#if MR_MUL32_ONLY
    /* floor((gx ox + gy oy) / 16) mod 2^32 with 32-bit products: with
     * gx = 16 a + b, ox = 16 u + w (b, w in [0, 16), a, u floors), gy =
     * 16 c + d, oy = 16 v + w',
     *   gx ox + gy oy = 16 (gx u + a w + gy v + c w') + (b w + d w'),
     * 0 <= b w + d w' <= 450, so the floor is gx u + a w + gy v + c w' +
     * ((b w + d w') >> 4), and mod 2^32 each product needs only its
     * factors' low words (a's: bits 4..35 of gx) */
    uint32_t t4 = gxl * g->ou + ga * g->ow + gyl * g->ov + gc * g->owy +
                  (((gxl & 15u) * g->ow + (gyl & 15u) * g->owy) >> 4);
#else
    uint64_t t = mul64_lo((uint64_t)gx, g->ox) + mul64_lo((uint64_t)gy, g->oy);
    /* the value is kept mod 2^32: of the floor shift t >> 4 (arithmetic)
     * only bits 4..35 of the wrapped sum matter, the logical shift's */
    uint32_t t4 = (uint32_t)(t >> 4);
#endif
#if MR_MUL32_ONLY
    *gxo = gxl;
    *vo = (uint32_t)((fa << F) + bias) + t4;
    *sto = gyl + gxl * g->sq;
#else
    *gxo = (uint32_t)gx;
    *vo = (uint32_t)((fa << F) + bias) + t4;
    *sto = (uint32_t)gy + (uint32_t)gx * g->sq;
#endif
}

static MR_MAYBE_UNUSED inline int32_t clamp_colour16(int64_t v)
{
    if ((uint64_t)v <= 0xFFFFFFu) /* in range: one unsigned compare */
        return (int32_t)v;
    return v < 0 ? 0 : 0xFFFFFF;
}

#if MR_SOFT_DIV
/* floor(m 2^24 / q) for m < q, dn = q 2^s: the same quotient of m 2^s by
 * dn in two 12-bit digits (mr_div_digit; the first partial remainder
 * m 2^s < dn). With MR_ASM_T1 mr_persp_rgb_t1 (mr_softdiv.c) does this in
 * assembly and this C form is unused. */
static inline uint32_t frac24(uint32_t m, const mr_divisor *v)
{
    uint32_t r = m << v->s;
    uint32_t d = mr_div_digit(v, &r, 0, 12) << 12;
    return d | mr_div_digit(v, &r, 0, 12);
}
#elif MR_HW_DIV32
/* floor(m 2^24 / q) for m < q: mr_frac24 with q's dn, s and R =
 * mr_recip56(dn) (persp_rgb) */
static inline uint32_t frac24(uint32_t m, uint32_t q, const mr_divisor *v)
{
    return mr_frac24(m, q, v->s, v->R);
}
#endif

/* Perspective colour of one channel from the c*q and q plane values
 * (q >= 1; v: q prepared by mr_divisor_of, used without a hardware
 * divide, or by mr_divisor_prep with MR_HW_DIV32). */
static inline int32_t persp_col(int32_t cq, int32_t q, const mr_divisor *v)
{
#if MR_SOFT_DIV || MR_HW_DIV32
    /* the same value as the 64-bit expression below: with m = |cq|, the
     * truncated quotient is +-floor(m 2^24 / q); m >= q makes it at least
     * 2^24 in magnitude, which clamps (2^24 + 2^15 > 2^24 - 1, and
     * -2^24 + 2^15 < 0); otherwise it is frac24(m, q) < 2^24 */
    uint32_t m = cq < 0 ? 0u - (uint32_t)cq : (uint32_t)cq;
    if (m >= (uint32_t)q)
        return cq < 0 ? 0 : 0xFFFFFF;
#if MR_SOFT_DIV
    uint32_t d = frac24(m, v);
#else
    uint32_t d = frac24(m, (uint32_t)q, v);
#endif
    if (cq < 0)
        return d > 0x8000u ? 0 : (int32_t)(0x8000u - d);
    /* d < 2^24: d + 2^15 < 2^25, above 2^24 - 1 exactly when bit 24 is
     * set (one shift, no second constant) */
    uint32_t x = d + 0x8000u;
    return (x >> 24) != 0 ? 0xFFFFFF : (int32_t)x;
#else
    (void)v;
    return clamp_colour16((((int64_t)cq * ((int64_t)1 << 24)) / q) + 0x8000); /* cq may be < 0 */
#endif
}

/* PERSP_RGB(c0, c1, c2, q, cq0, cq1, cq2): the three perspective colours
 * of a segment end, c_k = persp_col(cq_k, q), q >= 1, from the 32-bit
 * plane sums (the exact plane values, see tri_rows_t). Without a hardware
 * divide, or without a 64-bit one (MR_HW_DIV32), one out-of-line call
 * (persp_rgb) that prepares q once for the three quotients and keeps the
 * row loop's registers free; elsewhere three inlined divisions. */
#if MR_SOFT_DIV && MR_ASM_T1
/* Armv6-M: the same three colours by mr_persp_rgb_t1 (Thumb-1 assembly,
 * mr_softdiv.c: q's divisor in registers for the three channels, no high
 * register saves) */
#define persp_rgb mr_persp_rgb_t1
#elif MR_SOFT_DIV || MR_HW_DIV32
static __attribute__((noinline)) void persp_rgb(int32_t c[3], int32_t q, uint32_t cq0,
                                                uint32_t cq1, uint32_t cq2)
{
#if MR_SOFT_DIV
    /* the q plane is in 2^14 units of q < 2^16: most segment ends have q
     * in [2^29, 2^30), normalized by one shift: mr_divisor_of(2 q) (no
     * shift steps) with s one more is mr_divisor_of(q) (the same dn) */
    mr_divisor v;
    if (((uint32_t)q >> 29) == 1u) {
        v = mr_divisor_of((uint32_t)q << 1);
        v.s += 1u;
    } else {
        v = mr_divisor_of((uint32_t)q);
    }
#else
    /* q < 2^31: dn != 0; R for frac24 */
    mr_divisor v = mr_divisor_prep(q);
    v.R = mr_recip56(v.dn);
#endif
    c[0] = persp_col((int32_t)cq0, q, &v);
    c[1] = persp_col((int32_t)cq1, q, &v);
    c[2] = persp_col((int32_t)cq2, q, &v);
}
#endif
#if MR_SOFT_DIV || MR_HW_DIV32
#define PERSP_RGB(c0, c1, c2, q, cq0, cq1, cq2)                               \
    do {                                                                      \
        int32_t c_[3];                                                        \
        persp_rgb(c_, (q), (cq0), (cq1), (cq2));                              \
        (c0) = c_[0];                                                         \
        (c1) = c_[1];                                                         \
        (c2) = c_[2];                                                         \
    } while (0)
#else
#define PERSP_RGB(c0, c1, c2, q, cq0, cq1, cq2)                               \
    do {                                                                      \
        (c0) = persp_col((int32_t)(cq0), (q), 0);                             \
        (c1) = persp_col((int32_t)(cq1), (q), 0);                             \
        (c2) = persp_col((int32_t)(cq2), (q), 0);                             \
    } while (0)
#endif

#if MR_SOFT_DIV
/* ceil(2^20 / n), n = 2..15 */
static const uint32_t mr_rcp16[16] = {0,     0,     524288, 349526, 262144, 209716, 174763, 149797,
                                      131072, 116509, 104858, 95326,  87382,  80660,  74899,  69906};
/* v / n (C truncation) for |v| < 2^24, 1 <= n <= 15: long division of
 * |v| in two 12-bit digits, each floor(a / n) = (a M) >> 20 with M =
 * ceil(2^20 / n) = (2^20 + e) / n, 0 <= e < n: for the partial dividends
 * a < 2^12 n (remainder < n, times 2^12, plus 12 bits) the error term
 * a e / 2^20 < n (n - 1) 2^12 / 2^20 < 1 leaves the floor exact, and
 * a M <= (2^12 n - 1)(2^20 + n - 1) / n < 2^32 + 2^12 (n - 1) - 2^20 / n
 * + 1 < 2^32 (n (n - 1) <= 210). Checked exhaustively for |v| < 2^24
 * (equal to v / n for all 2^25 - 1 values and n = 1..15). */
static inline int32_t sdiv_small(int32_t v, int32_t n)
{
    if (n == 1)
        return v;
    uint32_t u = v < 0 ? 0u - (uint32_t)v : (uint32_t)v;
    uint32_t un = (uint32_t)n, M = mr_rcp16[un];
    uint32_t qh = ((u >> 12) * M) >> 20;
    /* the second partial dividend ((u >> 12) - qh n) 2^12 + (u & 0xFFF),
     * by one subtraction (u = (u >> 12) 2^12 + (u & 0xFFF)) */
    uint32_t a = u - ((qh * un) << 12);
    uint32_t q = (qh << 12) | ((a * M) >> 20);
    return v < 0 ? -(int32_t)q : (int32_t)q;
}
#endif

/* (e - c) / n of a perspective segment of n pixels, 1 <= n <=
 * MR_PERSP_SEGMENT_PX, |e - c| < 2^24 (colours in [0, 2^24)). Without a
 * hardware divide: a whole segment divides by the constant power of two
 * (shifts), one of fewer than 16 pixels by sdiv_small. */
static inline int32_t seg_div(int32_t v, int32_t n)
{
#if MR_SOFT_DIV
    if (n == MR_PERSP_SEGMENT_PX)
        return v / MR_PERSP_SEGMENT_PX;
    if (n < 16)
        return sdiv_small(v, n);
#endif
    return v / n;
}

/* MR_ROWS_ONE: a visit that draws a single RGB565 row (1-row bands, the
 * last row of a band) has instances of its own without the row loop, in
 * a function of their own (tri_rows_one): such a visit pays neither the
 * row loop's set-up nor the full instances' register saves. */
#if MR_ROWS_FULL && (MR_CFG_FORMATS & MR_FMTBIT_RGB565)
#define MR_ROWS_ONE 1
#else
#define MR_ROWS_ONE 0
#endif

/* The state of a triangle between rows: its edge walks, the plane values
 * at x = 0 of the next row to draw and the gradients. Made once per band
 * visit, or kept from the band above in the setup cache (see
 * mr_raster_tri_cached): the walk and the sums continue exactly as if
 * the triangle had been set up afresh at that row. */
/* no primitive id (ids are below 2^16): an empty cache entry, or none.
 * The tag is the id itself (not id + 1 with 0 empty): a hit's test is
 * one compare with the id (x86: one instruction less per entry). */
#define MR_TAG_NONE 0xFFFFFFFFu

typedef struct tri_st {
    uint32_t tag;     /* cache: the primitive id, MR_TAG_NONE = empty */
    uint32_t rflags;  /* raster flags it was set up with */
    int16_t next_row; /* first row not drawn yet */
    int16_t row1;     /* last row of the triangle */
    /* 4 persp + 2 ztest + smooth (persp implies smooth); mode & 3 is the
     * span function's index (mr_spans) */
    uint8_t mode;
    /* Each side (lower bounds L, upper bounds H) walks one edge, L[0] /
     * H[0]. A side of two edges switches at the row of their shared
     * (middle) vertex, lsw / hsw (-1: no switch left), to L[1] / H[1]
     * (set up at that row): above it the first edge's bound is the exact
     * bound of the side, below it the second's (side_init). */
    int16_t lsw, hsw;
    edda L[2], H[2];
    /* plane values at (L[0].q, next_row), the lower bound of the row, mod
     * 2^32, their x gradients and their steps to the next row's bound,
     * st = gy + gx L[0].sq (one gx more when the bound moves by sq + 1) */
    uint32_t zl, cl[3], ql;
    uint32_t stz, stc[3], stq;
    uint32_t gxz, gxc[3], gxq;
    int32_t pr, pg, pb;           /* provoking colour, Q.16 */
#if MR_ROWS_ONE && MR_LANES64
    /* the steps of the one-row pixel loop (row1_px) of an affine smooth
     * triangle, its z lanes' zl_dy and zl_dx of gxz, gxc as low and high
     * words (4-byte fields: the entry size stays one multiply): made for
     * mr_raster_walk's hits (walk_miss) */
    uint32_t zdy[2], zdx[2];
#endif
} tri_st;
#if MR_PLANE_T1
/* mr_plane18_t1 / mr_plane20_t1: a plane's step and x gradient 20 and 40
 * bytes after its value */
typedef char mr_plane_t1_layout[(offsetof(tri_st, stz) == offsetof(tri_st, zl) + 20 &&
                                 offsetof(tri_st, gxz) == offsetof(tri_st, zl) + 40 &&
                                 offsetof(tri_st, stc) == offsetof(tri_st, cl) + 20 &&
                                 offsetof(tri_st, gxc) == offsetof(tri_st, cl) + 40 &&
                                 offsetof(tri_st, stq) == offsetof(tri_st, ql) + 20 &&
                                 offsetof(tri_st, gxq) == offsetof(tri_st, ql) + 40)
                                    ? 1
                                    : -1];
#endif

/* MR_FLAT_SSE2: persp_flat_enough_t's colour spread by SSE2 byte min / max
 * (64-bit x86 hosts; SSE2 is part of x86-64) */
#if MR_LANES64 && defined(__SSE2__) && defined(__GNUC__)
#define MR_FLAT_SSE2 1
#include <emmintrin.h>
#else
#define MR_FLAT_SSE2 0
#endif

/* The triangle's q = 1/w values (the perspective path's, normalized to the
 * largest exponent) and colour spread are so small that affine colours
 * are within 1/2 LSB of the perspective-correct ones (see the header):
 * dc (qmax - qmin) < 2 qmin, dc the largest per-channel vertex spread.
 * An exponent step of 2 or more (qmin < qmax / 2) is left to the
 * perspective path without the test (conservative: that path is exact). */
static MR_SETUP_INLINE int persp_flat_enough_t(const mr_bvert *a, const mr_bvert *b,
                                               const mr_bvert *c)
{
    int emax = a->invw_e;
    if (b->invw_e > emax) emax = b->invw_e;
    if (c->invw_e > emax) emax = c->invw_e;
    int sa = emax - a->invw_e, sb = emax - b->invw_e, sc = emax - c->invw_e;
    if (sa > 1 || sb > 1 || sc > 1)
        return 0; /* qmin < qmax / 2: passes only for dc < 2 MR_PERSP_FLAT_HALF_LSB */
    uint32_t qa = (uint32_t)a->invw_m >> sa, qb = (uint32_t)b->invw_m >> sb,
             qc = (uint32_t)c->invw_m >> sc;
    uint32_t qmin = qa, qmax = qa;
    if (qb < qmin) qmin = qb;
    if (qc < qmin) qmin = qc;
    if (qb > qmax) qmax = qb;
    if (qc > qmax) qmax = qc;
#if MR_FLAT_SSE2
    /* the bytes r, g, b, invw_e of each vertex in one vector: per byte
     * max - min, then the largest of bytes 0..2 in byte 0 (the shifts by
     * 8 and 16 bring bytes 1 and 2 there, never byte 3) */
    uint32_t wa, wb, wc;
    __builtin_memcpy(&wa, &a->r, 4);
    __builtin_memcpy(&wb, &b->r, 4);
    __builtin_memcpy(&wc, &c->r, 4);
    const __m128i va = _mm_cvtsi32_si128((int)wa), vb = _mm_cvtsi32_si128((int)wb),
                  vc = _mm_cvtsi32_si128((int)wc);
    const __m128i sp = _mm_sub_epi8(_mm_max_epu8(_mm_max_epu8(va, vb), vc),
                                    _mm_min_epu8(_mm_min_epu8(va, vb), vc));
    const __m128i m = _mm_max_epu8(_mm_max_epu8(sp, _mm_srli_epi32(sp, 8)), _mm_srli_epi32(sp, 16));
    const uint32_t dc = (uint32_t)_mm_cvtsi128_si32(m) & 0xFFu;
#else
    uint32_t dc = 0;
    const uint8_t *ca = &a->r, *cb = &b->r, *cc = &c->r;
    MR_SETUP_UNROLL
    for (int k = 0; k < 3; k++) {
        uint32_t lo = ca[k], hi = ca[k];
        if (cb[k] < lo) lo = cb[k];
        if (cc[k] < lo) lo = cc[k];
        if (cb[k] > hi) hi = cb[k];
        if (cc[k] > hi) hi = cc[k];
        if (hi - lo > dc) dc = hi - lo;
    }
#endif
    /* dc <= 255, qmax - qmin < 2^16: the product fits 32 bits; the bound
     * dc dq / (4 qmin) < MR_PERSP_FLAT_HALF_LSB / 2 (mr_config.h) */
    return dc * (qmax - qmin) < 2u * MR_PERSP_FLAT_HALF_LSB * qmin;
}

#if MR_PLANE_T1 && (MR_PERSP_FLAT_HALF_LSB == 1 || MR_PERSP_FLAT_HALF_LSB == 2)
/* Armv6-M: persp_flat_enough_t in Thumb-1 assembly, the same test: dc
 * (the largest channel spread, by unsigned min / max of the bytes), the
 * exponent steps (0 if any is above 1: their OR), the shifted mantissas'
 * min and max, then dc (qmax - qmin) < 2 MR_PERSP_FLAT_HALF_LSB qmin
 * (qmin shifted by 1 or 2). AAPCS: r0 = a, r1 = b, r2 = c (mr_bvert:
 * invw_m at 6, r, g, b at 8..10, invw_e at 11), r4-r7 pushed. */
int mr_pflat_t1(const mr_bvert *a, const mr_bvert *b, const mr_bvert *c);
typedef char mr_pflat_t1_layout[(offsetof(mr_bvert, invw_m) == 6 && offsetof(mr_bvert, r) == 8 &&
                                 offsetof(mr_bvert, g) == 9 && offsetof(mr_bvert, b) == 10 &&
                                 offsetof(mr_bvert, invw_e) == 11)
                                    ? 1
                                    : -1];
#if MR_PERSP_FLAT_HALF_LSB == 1
#define MR_PF_T1_SH "1"
#else
#define MR_PF_T1_SH "2"
#endif
/* r3 = min(r3, r5), r4 = max(r4, r5) */
#define MR_PF_T1_MM(lo, hi, v)                                                 \
    "cmp   " v ", " lo "\n\t"                                                  \
    "bhs   1f\n\t"                                                             \
    "movs  " lo ", " v "\n"                                                    \
    "1:\n\t"                                                                   \
    "cmp   " v ", " hi "\n\t"                                                  \
    "bls   1f\n\t"                                                             \
    "movs  " hi ", " v "\n"                                                    \
    "1:\n\t"
/* one channel's spread into dc (r6) */
#define MR_PF_T1_CH(off)                                                       \
    "ldrb  r3, [r0, #" off "]\n\t"                                             \
    "movs  r4, r3\n\t"                                                         \
    "ldrb  r5, [r1, #" off "]\n\t" MR_PF_T1_MM("r3", "r4", "r5")               \
    "ldrb  r5, [r2, #" off "]\n\t" MR_PF_T1_MM("r3", "r4", "r5")               \
    "subs  r4, r4, r3\n\t"                                                     \
    "cmp   r4, r6\n\t"                                                         \
    "bls   1f\n\t"                                                             \
    "movs  r6, r4\n"                                                           \
    "1:\n\t"
__asm__(".pushsection .text.mr_pflat_t1,\"ax\",%progbits\n\t"
        ".syntax unified\n\t"
        ".thumb\n\t"
        ".balign 2\n\t"
        ".global mr_pflat_t1\n\t"
        ".hidden mr_pflat_t1\n\t"
        ".type mr_pflat_t1, %function\n\t"
        ".thumb_func\n"
        "mr_pflat_t1:\n\t"
        "push  {r4, r5, r6, r7, lr}\n\t"
        "movs  r6, #0\n\t"
        MR_PF_T1_CH("8") MR_PF_T1_CH("9") MR_PF_T1_CH("10")
        "ldrb  r3, [r0, #11]\n\t"
        "ldrb  r4, [r1, #11]\n\t"
        "ldrb  r5, [r2, #11]\n\t"
        "ldrh  r0, [r0, #6]\n\t"
        "ldrh  r1, [r1, #6]\n\t"
        "ldrh  r2, [r2, #6]\n\t"
        "movs  r7, r3\n\t"
        "cmp   r4, r7\n\t"
        "bls   1f\n\t"
        "movs  r7, r4\n"
        "1:\n\t"
        "cmp   r5, r7\n\t"
        "bls   1f\n\t"
        "movs  r7, r5\n"
        "1:\n\t"
        "subs  r3, r7, r3\n\t"
        "subs  r4, r7, r4\n\t"
        "subs  r5, r7, r5\n\t"
        "movs  r7, r3\n\t"
        "orrs  r7, r4\n\t"
        "orrs  r7, r5\n\t"
        "cmp   r7, #1\n\t"
        "bhi   9f\n\t"
        "lsrs  r0, r3\n\t"
        "lsrs  r1, r4\n\t"
        "lsrs  r2, r5\n\t"
        "movs  r3, r0\n\t"
        "movs  r4, r0\n\t"
        MR_PF_T1_MM("r3", "r4", "r1") MR_PF_T1_MM("r3", "r4", "r2")
        "subs  r4, r4, r3\n\t"
        "muls  r4, r6\n\t"
        "lsls  r3, r3, #" MR_PF_T1_SH "\n\t"
        "movs  r0, #0\n\t"
        "cmp   r4, r3\n\t"
        "bhs   2f\n\t"
        "movs  r0, #1\n"
        "2:\n\t"
        "pop   {r4, r5, r6, r7, pc}\n"
        "9:\n\t"
        "movs  r0, #0\n\t"
        "pop   {r4, r5, r6, r7, pc}\n\t"
        ".size mr_pflat_t1, . - mr_pflat_t1\n\t"
        ".popsection\n\t"
        MR_T1_DIVIDED);
#define MR_PFLAT_T1 1
#else
#define MR_PFLAT_T1 0
#endif

/* tri_setup_visit's (inlined there, its one caller, as before; on the
 * Cortex-M0 mr_pflat_t1) */
static int persp_flat_enough(const mr_bvert *a, const mr_bvert *b, const mr_bvert *c)
{
#if MR_PFLAT_T1
    return mr_pflat_t1(a, b, c);
#else
    return persp_flat_enough_t(a, b, c);
#endif
}

#if MR_LANES64
/* the walk's copy of the setup (walk_miss_one) calls it out of line
 * (measured: inline there, tri_setup_visit's code changes, +195 x86
 * instructions per full frame) */
static __attribute__((noinline)) int persp_flat_enough_ol(const mr_bvert *a, const mr_bvert *b,
                                                        const mr_bvert *c)
{
    return persp_flat_enough_t(a, b, c);
}
#endif

/* A side of two edges (its lower or its upper bounds: the top one
 * tp -> tq, the bottom one bp -> bq, of which a horizontal one is no
 * bound; M.y = my) from row row0; returns the switch row (-1: none).
 * The two edges chain through the middle vertex M (y strictly monotone
 * along them): the top one spans the rows above M, the bottom one those
 * below. For a row centre py < M.y the top edge's
 * crossing xt(py) is a point of the triangle, strictly inside the bottom
 * edge's half-plane (it lies on the bottom line only at M), so every
 * pixel x with E_top(x) >= thr_top >= 0 has the integer E_bot(x) > 0,
 * i.e. >= 1 >= thr_bot: the top edge's bound is the tighter one, the
 * max (min) of the two bounds the old walk took. Below M the same holds
 * with the edges exchanged. At py = M.y (M.y = 8 mod 16) both edges give
 * the same bound: M lies on each, so E(x) = -dy (16 x + 8 - M.x) for
 * both, and the two edges of a side have dy of one sign, hence one thr
 * (0 for dy < 0, 1 for dy > 0): one inequality in x. So the side walks
 * one edge per row, with the same bounds, the bottom one from row rm. */
static MR_SETUP_INLINE int16_t side_init(edda *e, const mr_bvert *tp, const mr_bvert *tq,
                                         const mr_bvert *bp, const mr_bvert *bq, int top_flat,
                                         int bot_flat, int my, int row0, const int lower)
{
    int rm = (my + 7) >> 4; /* first row with centre >= M.y */
    int16_t sw = -1;
    if (top_flat || (!bot_flat && row0 >= rm)) {
        tp = bp;
        tq = bq;
    } else if (!bot_flat) {
        edda_init(&e[1], bp, bq, rm, lower);
        sw = (int16_t)rm;
    }
    edda_init(&e[0], tp, tq, row0, lower);
    return sw;
}

/* A perspective triangle's q and c q planes (tri_setup_t). Out of line
 * on the Cortex-M0 (MR_PLANE_T1: its planes mostly in assembly; inline,
 * their C values raised the register pressure of the whole setup),
 * inline elsewhere. */
#if MR_PLANE_T1
#define MR_PERSP_PLANES_INLINE __attribute__((noinline))
#else
#define MR_PERSP_PLANES_INLINE MR_SETUP_INLINE
#endif
static MR_PERSP_PLANES_INLINE void planes_persp(tri_st *t, const pgeo *pg, const mr_bvert *a,
                                                const mr_bvert *b, const mr_bvert *c)
{
    const uint8_t *ca = &a->r, *cb = &b->r, *cc = &c->r;
    int emax = a->invw_e;
    if (b->invw_e > emax) emax = b->invw_e;
    if (c->invw_e > emax) emax = c->invw_e;
    int sa = emax - a->invw_e, sb = emax - b->invw_e, sc = emax - c->invw_e;
    int64_t qa = sa > 15 ? 0 : (int64_t)((uint32_t)a->invw_m >> sa);
    int64_t qb = sb > 15 ? 0 : (int64_t)((uint32_t)b->invw_m >> sb);
    int64_t qc = sc > 15 ? 0 : (int64_t)((uint32_t)c->invw_m >> sc);
    plane_init(&t->gxq, &t->ql, &t->stq, qa, qb, qc, 14, pg, 0, 16);
#if MR_MUL32_ONLY
    /* c q < 2^8 2^16: a 32-bit product (no 64-bit multiply call) */
    for (int k = 0; k < 3; k++)
        plane_init(&t->gxc[k], &t->cl[k], &t->stc[k], (int32_t)(ca[k] * (uint32_t)qa),
                   (int32_t)(cb[k] * (uint32_t)qb), (int32_t)(cc[k] * (uint32_t)qc), 6, pg,
                   0, 24);
#else
    MR_SETUP_UNROLL
    for (int k = 0; k < 3; k++)
        plane_init(&t->gxc[k], &t->cl[k], &t->stc[k], ca[k] * qa, cb[k] * qb, cc[k] * qc,
                   6, pg, 0, 24);
#endif
}

/* Sets t up at the first row >= rb->row_lo; 0 when nothing is drawn. */
/* ol: the walk's copy (walk_miss_one: persp_flat_enough_ol) */
static MR_SETUP_INLINE int tri_setup_t(tri_st *t, const mr_rband *rb, const mr_bvert *a,
                                       const mr_bvert *b, const mr_bvert *c, const int ol)
{
    const mr_bvert *prov = c;
    /* the vertices sorted by y: top T, middle M, bottom B; odd: (T, M, B)
     * is an odd permutation of (a, b, c) */
    const mr_bvert *T = a, *M = b, *B = c, *sw;
    int odd = 0;
    if (M->y_q4 < T->y_q4) { sw = T; T = M; M = sw; odd ^= 1; }
    if (B->y_q4 < M->y_q4) { sw = M; M = B; B = sw; odd ^= 1; }
    if (M->y_q4 < T->y_q4) { sw = T; T = M; M = sw; odd ^= 1; }
    int row0 = ((int)T->y_q4 - 8 + 15) >> 4; /* first row centre >= ymin */
    int row1 = ((int)B->y_q4 - 8) >> 4;      /* last row centre <= ymax */
    if (row0 < rb->row_lo) row0 = rb->row_lo;
    if (row0 > row1 || row0 >= rb->row_hi)
        return 0;
    int64_t ax = a->x_q4, ay = a->y_q4;
#if MR_MUL32_ONLY
    /* eor: the edge components' magnitudes OR-ed (each < 2^16 and <=
     * eor; the same for the swapped winding below, pgeo.emax): all below
     * 2^15 make both products below 2^30 in magnitude and the area fits
     * int32 (32-bit products, no 64-bit ones) */
    const int32_t e_bx = (int32_t)b->x_q4 - (int32_t)ax, e_by = (int32_t)b->y_q4 - (int32_t)ay;
    const int32_t e_cx = (int32_t)c->x_q4 - (int32_t)ax, e_cy = (int32_t)c->y_q4 - (int32_t)ay;
    const uint32_t eor =
        (uint32_t)(e_bx < 0 ? -e_bx : e_bx) | (uint32_t)(e_by < 0 ? -e_by : e_by) |
        (uint32_t)(e_cx < 0 ? -e_cx : e_cx) | (uint32_t)(e_cy < 0 ? -e_cy : e_cy);
    int64_t area = eor < 0x8000u
                       ? (int64_t)(int32_t)((uint32_t)e_bx * (uint32_t)e_cy -
                                            (uint32_t)e_cx * (uint32_t)e_by)
                       : mr_smul64(e_bx, e_cy) - mr_smul64(e_cx, e_by);
#else
    int64_t area = mr_smul64((int32_t)b->x_q4 - (int32_t)ax, (int32_t)c->y_q4 - (int32_t)ay) -
                   mr_smul64((int32_t)c->x_q4 - (int32_t)ax, (int32_t)b->y_q4 - (int32_t)ay);
#endif
    if (area == 0)
        return 0;
    if (area < 0) { /* wound a -> c -> b: (T, M, B) against it flips */
        const mr_bvert *tv = b;
        b = c;
        c = tv;
        area = -area;
        odd ^= 1;
    }

    /* Edges, in the winding a -> b -> c: lower bounds (going up, dy < 0)
     * and upper bounds (dy > 0). The winding runs T -> M -> B (!odd) or
     * T -> B -> M: the long edge B -> T is a lower bound and T -> M,
     * M -> B the upper ones, or T -> B the upper bound and B -> M, M -> T
     * the lower ones. An edge between vertices of equal y (at most one:
     * the area is not 0) is horizontal and only limits the rows:
     * E = dx (py - y0) >= thr. */
    const int top_flat = T->y_q4 == M->y_q4, bot_flat = M->y_q4 == B->y_q4;
    if (top_flat || bot_flat) {
        const mr_bvert *p = top_flat ? T : M, *q = top_flat ? M : B;
        if (odd) { sw = p; p = q; q = sw; } /* the winding's direction */
        if ((int)q->x_q4 > (int)p->x_q4) { /* thr 0: py >= y0 */
            int r = ((int)p->y_q4 + 7) >> 4;
            if (r > row0) row0 = r;
        } else { /* thr 1: py < y0 */
            int r = ((int)p->y_q4 - 9) >> 4;
            if (r < row1) row1 = r;
        }
        if (row0 > row1 || row0 >= rb->row_hi)
            return 0;
    }
    if (!odd) {
        edda_init(&t->L[0], B, T, row0, 1);
        t->lsw = -1;
        t->hsw = side_init(t->H, T, M, M, B, top_flat, bot_flat, M->y_q4, row0, 0);
    } else {
        edda_init(&t->H[0], T, B, row0, 0);
        t->hsw = -1;
        t->lsw = side_init(t->L, M, T, B, M, top_flat, bot_flat, M->y_q4, row0, 1);
    }

    pgeo pg;
#if MR_MUL32_ONLY
    pg.abx = (int32_t)b->x_q4 - (int32_t)ax;
    pg.aby = (int32_t)b->y_q4 - (int32_t)ay;
    pg.acx = (int32_t)c->x_q4 - (int32_t)ax;
    pg.acy = (int32_t)c->y_q4 - (int32_t)ay;
#else
    pg.abx = (int64_t)b->x_q4 - ax;
    pg.aby = (int64_t)b->y_q4 - ay;
    pg.acx = (int64_t)c->x_q4 - ax;
    pg.acy = (int64_t)c->y_q4 - ay;
#endif
    pg.area = area;
    pg.half = (int64_t)((uint64_t)area >> 1); /* area / 2: area > 0 */
#if MR_SOFT_DIV || MR_HW_DIV32
    pg.av = mr_divisor_prep(area);
#endif
#if MR_MUL32_ONLY && MR_SOFT_DIV
    pg.alim = pg.av.dn != 0 ? (uint32_t)area : 0u;
#endif
    pg.sq = (uint32_t)t->L[0].sq;
#if MR_MUL32_ONLY
    {
        /* ox = 16 q + 8 - ax: 16 q is a multiple of 16, so ox >> 4 = q +
         * ((8 - ax) >> 4) (floors) and ox & 15 = (8 - ax) & 15; the low
         * words of the sums mod 2^32 are those of the 64-bit values (oy
         * likewise with row0, ay); ox and oy themselves are unused here */
        const int32_t ux = 8 - (int32_t)ax, uy = 8 - (int32_t)ay;
        pg.emax = eor;
        pg.ou = (uint32_t)t->L[0].q + (uint32_t)(ux >> 4);
        pg.ov = (uint32_t)row0 + (uint32_t)(uy >> 4);
        pg.ow = (uint32_t)ux & 15u;
        pg.owy = (uint32_t)uy & 15u;
    }
#else
    pg.ox = (uint64_t)(16 * (int64_t)t->L[0].q + 8 - ax);
    pg.oy = (uint64_t)(16 * (int64_t)row0 + 8 - ay);
#endif
    uint32_t fl = rb->flags;
    int ztest = (fl & MR_RF_DEPTH_TEST) && rb->depth != NULL;
    int flat = (fl & MR_RF_FLAT) != 0;
    int smooth = !flat && !(a->r == b->r && a->r == c->r && a->g == b->g &&
                            a->g == c->g && a->b == b->b && a->b == c->b);
    int persp = smooth && (fl & MR_RF_PERSP) &&
                !(a->invw_m == b->invw_m && a->invw_m == c->invw_m &&
                  a->invw_e == b->invw_e && a->invw_e == c->invw_e);
#if MR_LANES64
    if (persp && (ol ? persp_flat_enough_ol(a, b, c) : persp_flat_enough(a, b, c)))
#else
    (void)ol;
    if (persp && persp_flat_enough(a, b, c))
#endif
        persp = 0; /* affine: |perspective - affine| < 1/2 LSB (header) */
    const int fidx = (ztest ? 2 : 0) + (smooth ? 1 : 0);
    if (mr_spans[rb->format][fidx] == 0)
        return 0;
    t->mode = (uint8_t)(4 * persp + fidx);
    t->rflags = fl;
    t->next_row = (int16_t)row0;
    t->row1 = (int16_t)row1;

    plane_init(&t->gxz, &t->zl, &t->stz, a->z16, b->z16, c->z16, 14, &pg, 1 << 13, 16);
    const uint8_t *ca = &a->r, *cb = &b->r, *cc = &c->r;
    if (persp) {
        planes_persp(t, &pg, a, b, c);
    } else if (smooth) {
        t->gxq = t->ql = t->stq = 0;
        MR_SETUP_UNROLL
        for (int k = 0; k < 3; k++)
            plane_init(&t->gxc[k], &t->cl[k], &t->stc[k], ca[k], cb[k], cc[k], 16, &pg,
                       1 << 15, 8);
    } else {
        t->gxq = t->ql = t->stq = 0;
        for (int k = 0; k < 3; k++)
            t->gxc[k] = t->cl[k] = t->stc[k] = 0;
    }
    t->pr = (int32_t)prov->r << 16;
    t->pg = (int32_t)prov->g << 16;
    t->pb = (int32_t)prov->b << 16;
    return 1;
}

/* PERSP_END(u, n, qs, cs0, cs1, cs2): in a row's perspective span, the
 * colours e0, e1, e2 at pixel lo + u (qs, cs0..cs2: the plane values at
 * lo, gxq, gxc0..gxc2 their x gradients; q clamped to >= 1) and, when
 * n > 0, the steps dr, dg, db from the colours c0..c2 of the pixel n
 * before it. Colours are in [0, 2^24): the differences and their
 * quotients are exact in 32 bits. (A macro on the caller's locals, like
 * PERSP_RGB.) */
#define PERSP_END(u, n, qs, cs0, cs1, cs2)                                    \
    do {                                                                      \
        const uint32_t u_ = (u);                                              \
        int32_t q_ = (int32_t)((qs) + gxq * u_);                              \
        if (q_ < 1) q_ = 1;                                                   \
        PERSP_RGB(e0, e1, e2, q_, (cs0) + gxc0 * u_, (cs1) + gxc1 * u_,       \
                  (cs2) + gxc2 * u_);                                         \
        if ((n) > 0) {                                                        \
            dr = seg_div(e0 - c0, (n));                                       \
            dg = seg_div(e1 - c1, (n));                                       \
            db = seg_div(e2 - c2, (n));                                       \
        }                                                                     \
    } while (0)

/* The earlier of two switch rows (-1: none). */
static inline int next_switch(int a, int b)
{
    if (a < 0)
        return b;
    if (b < 0)
        return a;
    return a < b ? a : b;
}

/* One span of a row loop: inline (fmt >= 0, the pixel loop instanced in
 * the row loop) or through the span function fn (fmt < 0). */
static inline __attribute__((always_inline)) void row_span(
    int fmt, int ztest, int smooth, span_fn fn, span *s, uint8_t *crow, mr_z16_t *zrow,
    int x0, int x1, int y, uint32_t z, uint32_t dz, uint32_t r, uint32_t g, uint32_t b,
    uint32_t dr, uint32_t dg, uint32_t db)
{
    if (fmt >= 0) {
        span_px(fmt, ztest, smooth, crow, zrow, x0, x1, z, dz, r, g, b, dr, dg, db, s->dith, y);
        return;
    }
    s->row = crow;
    s->zrow = zrow;
    s->x0 = x0;
    s->x1 = x1;
    s->y = y;
    s->z = (int32_t)z;
    s->dz = (int32_t)dz;
    s->r = (int32_t)r;
    s->g = (int32_t)g;
    s->b = (int32_t)b;
    s->dr = (int32_t)dr;
    s->dg = (int32_t)dg;
    s->db = (int32_t)db;
    fn(s);
}

/* The side switches of row y (y == t->lsw or t->hsw), applied to t as
 * tri_rows_t's row loop applies them to its locals: the plane values
 * move along the row to the new lower edge's bound, their steps to its
 * sq (st = gy + gx sq). A flat plane's gradients are 0 (tri_setup), so
 * every plane moves. */
static MR_MAYBE_UNUSED __attribute__((noinline)) void tri_switch(tri_st *t, int y)
{
    if (y == t->lsw) {
        const edda *e = &t->L[1];
        uint32_t dq = (uint32_t)e->q - (uint32_t)t->L[0].q;
        uint32_t dsq = (uint32_t)e->sq - (uint32_t)t->L[0].sq;
        t->zl += t->gxz * dq;
        t->stz += t->gxz * dsq;
        for (int k = 0; k < 3; k++) {
            t->cl[k] += t->gxc[k] * dq;
            t->stc[k] += t->gxc[k] * dsq;
        }
        t->ql += t->gxq * dq;
        t->stq += t->gxq * dsq;
        t->L[0] = *e;
        t->lsw = -1;
    }
    if (y == t->hsw) {
        t->H[0] = t->H[1];
        t->hsw = -1;
    }
}

/* Steps t to its next row (one-row visits): the row loop's step, on t.
 * Out of line: inlined, its loads of t would be merged with the row
 * loop's (dead) ones above the span and held across it. */
static MR_MAYBE_UNUSED __attribute__((noinline)) void tri_step_one(tri_st *t)
{
    int32_t q = t->L[0].q + t->L[0].sq, r = t->L[0].r - t->L[0].sr;
    uint32_t zl = t->zl + t->stz, ql = t->ql + t->stq;
    uint32_t c0 = t->cl[0] + t->stc[0], c1 = t->cl[1] + t->stc[1], c2 = t->cl[2] + t->stc[2];
    if (r < 0) {
        r += t->L[0].D;
        q++;
        zl += t->gxz;
        ql += t->gxq;
        c0 += t->gxc[0];
        c1 += t->gxc[1];
        c2 += t->gxc[2];
    }
    t->L[0].q = q;
    t->L[0].r = r;
    t->zl = zl;
    t->ql = ql;
    t->cl[0] = c0;
    t->cl[1] = c1;
    t->cl[2] = c2;
    int32_t hq = t->H[0].q + t->H[0].sq, hr = t->H[0].r + t->H[0].sr;
    if (hr >= t->H[0].D) {
        hr -= t->H[0].D;
        hq++;
    }
    t->H[0].q = hq;
    t->H[0].r = hr;
    t->next_row++;
}

#if MR_ASM_T1
/* The multi-row loop's row step on t itself (Armv6-M, MR_ASM_T1: the
 * tri_rows_t below): t moved from row y to y + 1 as by MR_ROW_STEP /
 * tri_step_one, the same integers:
 *   H[0]: q += sq, r += sr; when r >= D: r -= D, q++;
 *   L[0]: q += sq, r -= sr; when r < 0: r += D, q++, and the planes take
 *   one gx more;
 *   planes, mod 2^32: v += st (+ gx) for zl (_z, flat), zl and cl[0..2]
 *   (_zc, smooth affine), zl, cl[0..2] and ql (_zcq, perspective), the
 *   others untouched, as in MR_ROW_STEP.
 * The edge sums do not overflow (0 <= r, sr < D < 2^20, edda_init): the
 * sign of the 32-bit difference is r < 0 (bmi), the signed compare r >=
 * D is blt's complement. The C loop holds these 20-26 values in stack
 * slots (eight low registers): ~70 instructions a row of loads, moves
 * through ip, adds and stores; here one ldm per record and one stm or two
 * stores for its update, ~30 with the call.
 * AAPCS: r0 = t walks the fields (L[0] at t + 20, H[0] at t + 60: q, r,
 * sq, sr, D; zl at t + 100, cl 104..112, ql 116; stz 120, stc 124..132,
 * stq 136; gxz 140, gxc 144..152, gxq 156: mr_row_t1_layout), r1-r5 a
 * record (q r sq sr D) or the plane values, r5-r7 their steps; of r4-r7
 * those used pushed and popped; r1-r3 caller-saved; flags clobbered; no
 * other register or stack. */
void mr_row_step_z_t1(tri_st *t);
void mr_row_step_zc_t1(tri_st *t);
void mr_row_step_zcq_t1(tri_st *t);
typedef char mr_row_t1_layout[(offsetof(tri_st, L) == 20 && offsetof(tri_st, H) == 60 &&
                               sizeof(edda) == 20 && offsetof(edda, D) == 16 &&
                               offsetof(tri_st, zl) == 100 && offsetof(tri_st, ql) == 116 &&
                               offsetof(tri_st, stz) == 120 && offsetof(tri_st, stq) == 136 &&
                               offsetof(tri_st, gxz) == 140 && offsetof(tri_st, gxq) == 156)
                                  ? 1
                                  : -1];
/* the edges, r0 = t: H[0] stepped and stored, L[0] stepped and, without
 * its carry, stored (r0 = t + 28); with the carry (r2 < 0, r0 = t + 40)
 * to 2f */
#define MR_RS_T1_EDGES                                                         \
    "adds  r0, #60\n\t"                                                        \
    "ldm   r0!, {r1, r2, r3, r4, r5}\n\t" /* H[0]; r0 = t + 80 */              \
    "adds  r1, r1, r3\n\t"                                                     \
    "adds  r2, r2, r4\n\t"                                                     \
    "cmp   r2, r5\n\t"                                                         \
    "blt   1f\n\t"                                                             \
    "subs  r2, r2, r5\n\t"                                                     \
    "adds  r1, #1\n"                                                           \
    "1:\n\t"                                                                   \
    "subs  r0, #60\n\t" /* t + 20 */                                           \
    "str   r1, [r0, #40]\n\t"                                                  \
    "str   r2, [r0, #44]\n\t"                                                  \
    "ldm   r0!, {r1, r2, r3, r4, r5}\n\t" /* L[0]; r0 = t + 40 */              \
    "adds  r1, r1, r3\n\t"                                                     \
    "subs  r2, r2, r4\n\t"                                                     \
    "bmi   2f\n\t"                                                             \
    "subs  r0, #20\n\t"                                                        \
    "stm   r0!, {r1, r2}\n\t" /* r0 = t + 28 */
/* L[0]'s carry: r += D, q++, stored (r0 = t + 28) */
#define MR_RS_T1_CARRY                                                         \
    "2:\n\t"                                                                   \
    "adds  r2, r2, r5\n\t"                                                     \
    "adds  r1, #1\n\t"                                                         \
    "subs  r0, #20\n\t"                                                        \
    "stm   r0!, {r1, r2}\n\t"
/* _zcq: zl, cl[0..2], ql (r1-r5) from r0 = t + 28 plus st (r0 left at
 * t + 140 = &gxz) */
#define MR_RS_T1_ZCQ_ST                                                        \
    "adds  r0, #72\n\t"                                                        \
    "ldm   r0!, {r1, r2, r3, r4, r5}\n\t"                                      \
    "ldm   r0!, {r6, r7}\n\t"                                                  \
    "adds  r1, r1, r6\n\t"                                                     \
    "adds  r2, r2, r7\n\t"                                                     \
    "ldm   r0!, {r6, r7}\n\t"                                                  \
    "adds  r3, r3, r6\n\t"                                                     \
    "adds  r4, r4, r7\n\t"                                                     \
    "ldm   r0!, {r6}\n\t"                                                      \
    "adds  r5, r5, r6\n\t"
/* _zc: zl, cl[0..2] (r1-r4) from r0 = t + 28 plus st (r0 left at t + 136) */
#define MR_RS_T1_ZC_ST                                                         \
    "adds  r0, #72\n\t"                                                        \
    "ldm   r0!, {r1, r2, r3, r4}\n\t"                                          \
    "adds  r0, #4\n\t"                                                         \
    "ldm   r0!, {r5, r6}\n\t"                                                  \
    "adds  r1, r1, r5\n\t"                                                     \
    "adds  r2, r2, r6\n\t"                                                     \
    "ldm   r0!, {r5, r6}\n\t"                                                  \
    "adds  r3, r3, r5\n\t"                                                     \
    "adds  r4, r4, r6\n\t"
/* MR_RS_T1_ZC_ST with r7 too (the rows functions): ql read and dropped,
 * r0 left at t + 136 as there */
#define MR_RS_T1_ZC_ST7                                                        \
    "adds  r0, #72\n\t"                                                        \
    "ldm   r0!, {r1, r2, r3, r4, r5}\n\t"                                      \
    "ldm   r0!, {r5, r6, r7}\n\t"                                              \
    "adds  r1, r1, r5\n\t"                                                     \
    "adds  r2, r2, r6\n\t"                                                     \
    "adds  r3, r3, r7\n\t"                                                     \
    "ldm   r0!, {r5}\n\t"                                                      \
    "adds  r4, r4, r5\n\t"
/* one function: name, pushed registers, the code */
#define MR_RS_T1_FN(name, regs, code)                                          \
    ".pushsection .text." name ",\"ax\",%progbits\n\t"                         \
    ".balign 2\n\t"                                                            \
    ".global " name "\n\t"                                                     \
    ".hidden " name "\n\t"                                                     \
    ".type " name ", %function\n\t"                                            \
    ".thumb_func\n" name ":\n\t"                                               \
    "push  {" regs ", lr}\n\t" code                                            \
    ".size " name ", . - " name "\n\t"                                         \
    ".popsection\n\t"
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        MR_RS_T1_FN("mr_row_step_z_t1", "r4, r5",
                    MR_RS_T1_EDGES
                    "ldr   r1, [r0, #72]\n\t" /* zl */
                    "ldr   r2, [r0, #92]\n\t" /* stz */
                    "adds  r1, r1, r2\n\t"
                    "str   r1, [r0, #72]\n\t"
                    "pop   {r4, r5, pc}\n\t"
                    MR_RS_T1_CARRY
                    "ldr   r1, [r0, #72]\n\t"
                    "ldr   r2, [r0, #92]\n\t"
                    "ldr   r3, [r0, #112]\n\t" /* gxz */
                    "adds  r1, r1, r2\n\t"
                    "adds  r1, r1, r3\n\t"
                    "str   r1, [r0, #72]\n\t"
                    "pop   {r4, r5, pc}\n\t")
        MR_RS_T1_FN("mr_row_step_zc_t1", "r4, r5, r6",
                    MR_RS_T1_EDGES MR_RS_T1_ZC_ST
                    "subs  r0, #36\n\t"
                    "stm   r0!, {r1, r2, r3, r4}\n\t"
                    "pop   {r4, r5, r6, pc}\n\t"
                    MR_RS_T1_CARRY MR_RS_T1_ZC_ST
                    "adds  r0, #4\n\t" /* gxz */
                    "ldm   r0!, {r5, r6}\n\t"
                    "adds  r1, r1, r5\n\t"
                    "adds  r2, r2, r6\n\t"
                    "ldm   r0!, {r5, r6}\n\t"
                    "adds  r3, r3, r5\n\t"
                    "adds  r4, r4, r6\n\t"
                    "subs  r0, #56\n\t"
                    "stm   r0!, {r1, r2, r3, r4}\n\t"
                    "pop   {r4, r5, r6, pc}\n\t")
        MR_RS_T1_FN("mr_row_step_zcq_t1", "r4, r5, r6, r7",
                    MR_RS_T1_EDGES MR_RS_T1_ZCQ_ST
                    "subs  r0, #40\n\t"
                    "stm   r0!, {r1, r2, r3, r4, r5}\n\t"
                    "pop   {r4, r5, r6, r7, pc}\n\t"
                    MR_RS_T1_CARRY MR_RS_T1_ZCQ_ST
                    "ldm   r0!, {r6, r7}\n\t" /* gxz, gxc[0] */
                    "adds  r1, r1, r6\n\t"
                    "adds  r2, r2, r7\n\t"
                    "ldm   r0!, {r6, r7}\n\t"
                    "adds  r3, r3, r6\n\t"
                    "adds  r4, r4, r7\n\t"
                    "ldm   r0!, {r6}\n\t"
                    "adds  r5, r5, r6\n\t"
                    "subs  r0, #60\n\t"
                    "stm   r0!, {r1, r2, r3, r4, r5}\n\t"
                    "pop   {r4, r5, r6, r7, pc}\n\t")
#ifndef __ARM_ASM_SYNTAX_UNIFIED__
        ".syntax divided\n\t"
#endif
        );
/* mr_rows_zs565_t1's rows: the row count (>= 1), the colour and depth
 * row of the first (left at the row after the last), their pitches in
 * bytes and the last pixel of a row (the frames copy them after t: one
 * ldm takes t and the rows, one stm steps the rows and counts down,
 * MR_RS_T1_NEXT_T) */
typedef struct mr_rows_t1 {
    int32_t n;
    uint8_t *crow;
    mr_z16_t *zrow;
    uint32_t pitch, zpitch;
    int32_t W1;
} mr_rows_t1;
/* The rows of a depth-tested smooth affine RGB565 triangle (tri_rows_t,
 * mode 3) up to its next side switch: rp->n >= 1 rows from t's walk on,
 * each span the stores of MR_ROW_DRAW's span565_zs_t1 (pixels lo ..
 * min(hi, W1), lo >= 0 as there; none when lo > hi), then t stepped by
 * mr_row_step_zc_t1's code and crow, zrow by their pitches; rp->crow and
 * rp->zrow left at the row after the last.
 * AAPCS: r0 = t, r1 = rp; r4-r11 saved (pushed, r8-r11 through r4-r7),
 * a 32-byte frame: [sp] t, [sp, #4] rows left, #8 crow, #12 zrow, #16
 * pitch, #20 zpitch (bytes), #24 W1 (rp's fields in that order), #28 rp;
 * each row starts with r0 = t and r4, r5 = crow, zrow (MR_RS_T1_NEXT_T),
 * tests hi' + 1 = min(hi + 1, W1 + 1) against lo by one subtraction.
 * The pixel loop's registers as in span565_zs_t1: r1 z, r2 r, r3 G = g
 * 2^8, r4 ce, r5 ze, r6 the byte offset 2 k (2 (lo - hi' - 1) up to -2,
 * hi' = min(hi, W1)), r0 and r7 temporaries; b in ip, the steps gxz,
 * gxc[0], gxc[1] 2^8 and gxc[2] in r8-r11 for all the rows (constant),
 * W1 + 1 in lr. */
void mr_rows_zs565_t1(tri_st *t, mr_rows_t1 *rp);
typedef char mr_rows_t1_layout[(offsetof(mr_rows_t1, n) == 0 &&
                                offsetof(mr_rows_t1, crow) == 4 &&
                                offsetof(mr_rows_t1, zrow) == 8 &&
                                offsetof(mr_rows_t1, pitch) == 12 &&
                                offsetof(mr_rows_t1, zpitch) == 16 && offsetof(mr_rows_t1, W1) == 20 &&
                                sizeof(mr_rows_t1) == 24)
                                   ? 1
                                   : -1];
/* the rows functions' next row: from the frame words t, n, crow, zrow,
 * pitch, zpitch at sp + b (b = base, base4 = b + 4; rp at sp + rpo) t
 * into r0 (the rows start with r0 = t), crow and zrow stepped into r4 and
 * r5 (the next row's, or rp's at the end), the rows left counted down
 * (add rd, sp keeps the flags), back to row while some are left, else
 * crow and zrow stored to rp */
#define MR_RS_T1_NEXT_T(row, base, base4, rpo)                                 \
    "add   r1, sp, #" base "\n\t"                                              \
    "ldm   r1!, {r0, r3, r4, r5, r6, r7}\n\t" /* t n crow zrow pitch zpitch */ \
    "adds  r4, r4, r6\n\t"                                                     \
    "adds  r5, r5, r7\n\t"                                                     \
    "subs  r3, #1\n\t"                                                         \
    "add   r1, sp, #" base4 "\n\t"                                             \
    "stm   r1!, {r3, r4, r5}\n\t"                                              \
    "bne   " row "\n\t"                                                        \
    "ldr   r0, [sp, #" rpo "]\n\t"                                             \
    "adds  r0, #4\n\t"                                                         \
    "stm   r0!, {r4, r5}\n\t" /* rp->crow, rp->zrow */
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        ".pushsection .text.mr_rows_zs565_t1,\"ax\",%progbits\n\t"
        ".balign 2\n\t"
        ".global mr_rows_zs565_t1\n\t"
        ".hidden mr_rows_zs565_t1\n\t"
        ".type mr_rows_zs565_t1, %function\n\t"
        ".thumb_func\n"
        "mr_rows_zs565_t1:\n\t"
        "push  {r4, r5, r6, r7, lr}\n\t"
        "mov   r4, r8\n\t"
        "mov   r5, r9\n\t"
        "mov   r6, r10\n\t"
        "mov   r7, r11\n\t"
        "push  {r4, r5, r6, r7}\n\t"
        "sub   sp, #32\n\t"
        "str   r0, [sp]\n\t"
        "str   r1, [sp, #28]\n\t"
        "adds  r0, #140\n\t"
        "ldm   r0!, {r2, r3, r4, r5}\n\t" /* gxz gxc[0..2] */
        "lsls  r4, r4, #8\n\t"
        "mov   r8, r2\n\t"
        "mov   r9, r3\n\t"
        "mov   r10, r4\n\t"
        "mov   r11, r5\n\t"
        "ldm   r1!, {r2, r3, r4, r5, r6, r7}\n\t" /* n crow zrow pitch zpitch W1 */
        "add   r1, sp, #4\n\t"
        "stm   r1!, {r2, r3, r4, r5, r6, r7}\n\t"
        "adds  r7, #1\n\t"
        "mov   lr, r7\n\t" /* W1 + 1 */
        "movs  r5, r4\n\t"
        "movs  r4, r3\n\t" /* crow, zrow as MR_RS_T1_NEXT_T leaves them */
        "ldr   r0, [sp]\n"
        ".Lrzs_row:\n\t" /* r0 = t */
        "ldr   r1, [r0, #20]\n\t" /* lo = L[0].q */
        "ldr   r2, [r0, #60]\n\t" /* hi = H[0].q */
        "adds  r2, #1\n\t"
        "cmp   r2, lr\n\t"
        "ble   3f\n\t"
        "mov   r2, lr\n"
        "3:\n\t" /* hi' + 1 */
        "subs  r6, r1, r2\n\t" /* lo - hi' - 1 */
        "bge   .Lrzs_step0\n\t"
        "lsls  r6, r6, #1\n\t" /* 2 (lo - hi' - 1) < 0 */
        "lsls  r2, r2, #1\n\t" /* 2 (hi' + 1) */
        "adds  r4, r4, r2\n\t" /* ce */
        "adds  r5, r5, r2\n\t" /* ze */
        "adds  r0, #100\n\t"
        "ldm   r0!, {r1, r2, r3, r7}\n\t" /* zl cl[0..2]: z r g b */
        "mov   ip, r7\n\t"
        "lsls  r3, r3, #8\n"
        "4:\n\t"
        "ldrh  r7, [r5, r6]\n\t"
        "lsrs  r0, r1, #14\n\t"
        "cmp   r0, r7\n\t"
        "bhs   5f\n\t"
        "strh  r0, [r5, r6]\n\t"
        "lsrs  r0, r2, #19\n\t"
        "lsls  r0, r0, #11\n\t"
        "lsrs  r7, r3, #26\n\t"
        "lsls  r7, r7, #5\n\t"
        "orrs  r0, r0, r7\n\t"
        "mov   r7, ip\n\t"
        "lsrs  r7, r7, #19\n\t"
        "orrs  r0, r0, r7\n\t"
        "strh  r0, [r4, r6]\n"
        "5:\n\t"
        "add   r1, r8\n\t"
        "add   r2, r9\n\t"
        "add   r3, r10\n\t"
        "add   ip, r11\n\t"
        "adds  r6, r6, #2\n\t"
        "bne   4b\n"
        "ldr   r0, [sp]\n"
        ".Lrzs_step0:\n\t"
        MR_RS_T1_EDGES MR_RS_T1_ZC_ST7
        "subs  r0, #36\n\t"
        "stm   r0!, {r1, r2, r3, r4}\n\t"
        MR_RS_T1_NEXT_T(".Lrzs_row", "0", "4", "28")
        "b     .Lrzs_ret\n\t"
        MR_RS_T1_CARRY MR_RS_T1_ZC_ST7
        "adds  r0, #4\n\t"
        "ldm   r0!, {r5, r6}\n\t"
        "adds  r1, r1, r5\n\t"
        "adds  r2, r2, r6\n\t"
        "ldm   r0!, {r5, r6}\n\t"
        "adds  r3, r3, r5\n\t"
        "adds  r4, r4, r6\n\t"
        "subs  r0, #56\n\t"
        "stm   r0!, {r1, r2, r3, r4}\n\t"
        MR_RS_T1_NEXT_T(".Lrzs_row", "0", "4", "28")
        ".Lrzs_ret:\n\t"
        "add   sp, #32\n\t"
        "pop   {r4, r5, r6, r7}\n\t"
        "mov   r8, r4\n\t"
        "mov   r9, r5\n\t"
        "mov   r10, r6\n\t"
        "mov   r11, r7\n\t"
        "pop   {r4, r5, r6, r7, pc}\n\t"
        ".size mr_rows_zs565_t1, . - mr_rows_zs565_t1\n\t"
        ".popsection\n\t"
#ifndef __ARM_ASM_SYNTAX_UNIFIED__
        ".syntax divided\n\t"
#endif
        );
/* The rows of a depth-tested flat affine RGB565 triangle (tri_rows_t,
 * mode 2) up to its next side switch, as mr_rows_zs565_t1 (the same rp
 * and frame, W1 + 1 in the frame's W1 slot): each span the stores of
 * MR_ROW_DRAW's span_px (per pixel zz
 * = z >> 14 against ze[k], unsigned; if below, ze[k] = zz and ce[k] =
 * c565, the provoking colour's RGB565 value), t stepped by
 * mr_row_step_z_t1's code. AAPCS: r0 = t, r1 = rp, r2 = c565 (kept in
 * lr); r4-r7 pushed; the pixel loop in r0 (temporary), r1 z, r3 c565, r4
 * ce, r5 ze, r6 the byte offset (as there), r7 ze[k]; gxz in ip. */
void mr_rows_z565_t1(tri_st *t, mr_rows_t1 *rp, uint32_t c565);
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        ".pushsection .text.mr_rows_z565_t1,\"ax\",%progbits\n\t"
        ".balign 2\n\t"
        ".global mr_rows_z565_t1\n\t"
        ".hidden mr_rows_z565_t1\n\t"
        ".type mr_rows_z565_t1, %function\n\t"
        ".thumb_func\n"
        "mr_rows_z565_t1:\n\t"
        "push  {r4, r5, r6, r7, lr}\n\t"
        "sub   sp, #32\n\t"
        "str   r0, [sp]\n\t"
        "str   r1, [sp, #28]\n\t"
        "mov   lr, r2\n\t"
        "ldm   r1!, {r2, r3, r4, r5, r6, r7}\n\t" /* n crow zrow pitch zpitch W1 */
        "adds  r7, #1\n\t" /* W1 + 1 in the frame */
        "add   r1, sp, #4\n\t"
        "stm   r1!, {r2, r3, r4, r5, r6, r7}\n\t"
        "movs  r5, r4\n\t"
        "movs  r4, r3\n\t" /* crow, zrow as MR_RS_T1_NEXT_T leaves them */
        "movs  r1, #140\n\t"
        "ldr   r1, [r0, r1]\n\t" /* gxz */
        "mov   ip, r1\n"
        ".Lrz_row:\n\t" /* r0 = t */
        "ldr   r1, [r0, #20]\n\t" /* lo = L[0].q */
        "ldr   r2, [r0, #60]\n\t" /* hi = H[0].q */
        "ldr   r3, [sp, #24]\n\t" /* W1 + 1 */
        "adds  r2, #1\n\t"
        "cmp   r2, r3\n\t"
        "ble   3f\n\t"
        "movs  r2, r3\n"
        "3:\n\t" /* hi' + 1 */
        "subs  r6, r1, r2\n\t" /* lo - hi' - 1 */
        "bge   .Lrz_step0\n\t"
        "lsls  r6, r6, #1\n\t" /* 2 (lo - hi' - 1) < 0 */
        "lsls  r2, r2, #1\n\t" /* 2 (hi' + 1) */
        "adds  r4, r4, r2\n\t" /* ce */
        "adds  r5, r5, r2\n\t" /* ze */
        "ldr   r1, [r0, #100]\n\t" /* z = zl */
        "mov   r3, lr\n"
        "4:\n\t"
        "ldrh  r7, [r5, r6]\n\t"
        "lsrs  r0, r1, #14\n\t"
        "cmp   r0, r7\n\t"
        "bhs   5f\n\t"
        "strh  r0, [r5, r6]\n\t"
        "strh  r3, [r4, r6]\n"
        "5:\n\t"
        "add   r1, ip\n\t"
        "adds  r6, r6, #2\n\t"
        "bne   4b\n"
        "ldr   r0, [sp]\n"
        ".Lrz_step0:\n\t"
        MR_RS_T1_EDGES
        "ldr   r1, [r0, #72]\n\t" /* zl */
        "ldr   r2, [r0, #92]\n\t" /* stz */
        "adds  r1, r1, r2\n\t"
        "str   r1, [r0, #72]\n\t"
        MR_RS_T1_NEXT_T(".Lrz_row", "0", "4", "28")
        "b     .Lrz_ret\n\t"
        MR_RS_T1_CARRY
        "ldr   r1, [r0, #72]\n\t"
        "ldr   r2, [r0, #92]\n\t"
        "ldr   r3, [r0, #112]\n\t" /* gxz */
        "adds  r1, r1, r2\n\t"
        "adds  r1, r1, r3\n\t"
        "str   r1, [r0, #72]\n\t"
        MR_RS_T1_NEXT_T(".Lrz_row", "0", "4", "28")
        ".Lrz_ret:\n\t"
        "add   sp, #32\n\t"
        "pop   {r4, r5, r6, r7, pc}\n\t"
        ".size mr_rows_z565_t1, . - mr_rows_z565_t1\n\t"
        ".popsection\n\t"
#ifndef __ARM_ASM_SYNTAX_UNIFIED__
        ".syntax divided\n\t"
#endif
        );
/* MR_ROWS_ZSQ_T1: mode 7's runs of rows by mr_rows_zsq565_t1 (its steps
 * divide by the 16-pixel segments' n <= 16; other segment lengths and
 * hardware-divide builds take the row loop below) */
#if MR_SOFT_DIV && MR_PERSP_SEGMENT_PX == 16
#define MR_ROWS_ZSQ_T1 1
#else
#define MR_ROWS_ZSQ_T1 0
#endif
#if MR_ROWS_ZSQ_T1
/* The rows of a depth-tested smooth perspective RGB565 triangle
 * (tri_rows_t, mode 7) up to its next side switch, as mr_rows_zs565_t1
 * (the same rp): each span the stores of MR_ROW_DRAW's perspective
 * branch, t stepped by mr_row_step_zcq_t1's code. Per row with lo <= hi'
 * = min(hi, W1): c = the colours at lo (mr_persp_rgb_t1 of max(ql, 1)
 * and cl), then segments from x = lo: xe = min(x + 16, hi'), n = xe - x,
 * u = xe - lo; when n > 0, e = the colours at xe (mr_persp_rgb_t1 of
 * max(ql + gxq u, 1), cl + gxc u, mod 2^32) and the steps (e - c) / n
 * (C truncation); pixels x .. min(x + 15, hi') drawn by span565_zs_t1's
 * loop from zs (zl + 16 gxz per earlier segment, mod 2^32) and c with
 * those steps; the last segment is the one with x + 15 >= hi', else x +=
 * 16, c = e. The C loop's segments are these (its one-segment branch is
 * the first with xe = hi'); where its n is 0 (x = hi') it draws the one
 * pixel x with c and its steps do not matter, so neither its colours at
 * xe (they are c's) nor the steps are computed here. A span of one
 * segment (hi' - lo < 16: x = lo, xe = hi', u = n) has a path of its own
 * (.Lrq_span): the draw's ce, ze and byte offset computed first and kept
 * in the frame, mr_persp_rgb_t1's code for s = 1 inlined at both ends
 * (MR_RQ_T1_PERSP, the same integers; the other q by the call), the
 * plane values at lo by one ldm; longer spans take the segment loop
 * (.Lrq_long).
 * Steps: v = e - c, |v| < 2^24 (colours in [0, 2^24)), 1 <= n <= 16;
 * n = 2^k (1, 2, 4, 8, 16; k from .Lrq_rcp) by shifts (MR_RQ_T1_STEP2K,
 * C truncation as seg_div's v / 16 and sdiv_small's quotient), the other
 * n < 16 by sdiv_small's two 12-bit digits of |v| with M = ceil(2^20 /
 * n) from .Lrq_rcp (M > 4, so one compare tells the two kinds apart),
 * negated for v < 0: the quotient of seg_div.
 * AAPCS: r0 = t, r1 = rp; r4-r11 saved (pushed, r8-r11 through r4-r7),
 * a 100-byte frame (sp 8-byte aligned at the calls): [sp]
 * mr_persp_rgb_t1's fifth argument, #4 .. #32 as mr_rows_zs565_t1's
 * #0 .. #28 (t, rows left, crow zrow, pitch zpitch, W1, rp:
 * MR_RS_T1_NEXT_T, which leaves r0 = t and r4, r5 = crow, zrow for the
 * row and its one-segment path), #36 c[0..2], #48 e[0..2], #60 lo, #64 hi',
 * #68 x, #72 zs (the one-segment path: z), #76 n, #80 ce, #84 ze, #88
 * the byte offset (the one-segment path). gxz in r8 for all the rows;
 * the segment's steps dr, dg 2^8, db in r9-r11 (mr_persp_rgb_t1 uses
 * only r0-r7, ip and lr, and keeps r4-r7: n stays in r4 across its call
 * on the segment loop; the inlined code takes r9 for cq1 before the
 * steps). The pixel loop's registers as in mr_rows_zs565_t1; the step
 * divisions: r4 n, r5 M (or r4 32 - k, r5 k), r0-r2 temporaries.
 * Conditional branches reach 256 bytes: the row's empty-span path and
 * step lie before the span code, which returns to them by b. */
void mr_rows_zsq565_t1(tri_st *t, mr_rows_t1 *rp);
/* floor(r0 / n) for r0 < 2^24, n < 16 (sdiv_small's digits): r4 = n,
 * r5 = M; r1, r2 clobbered */
#define MR_RQ_T1_UDIV                                                          \
    "lsrs  r1, r0, #12\n\t"                                                    \
    "muls  r1, r5, r1\n\t"                                                     \
    "lsrs  r1, r1, #20\n\t"                                                    \
    "lsls  r1, r1, #12\n\t" /* the high digit 2^12 */                          \
    "movs  r2, r1\n\t"                                                         \
    "muls  r2, r4, r2\n\t"                                                     \
    "subs  r0, r0, r2\n\t" /* the second partial dividend */                   \
    "muls  r0, r5, r0\n\t"                                                     \
    "lsrs  r0, r0, #20\n\t"                                                    \
    "orrs  r0, r1\n\t"
/* one channel's step (k: its labels) from e (eoff) and c (coff) into
 * hreg, after the instruction sh (green: times 2^8); v < 0 divides -v
 * and negates; r4 = n < 16, r5 = M; r0-r2 clobbered */
#define MR_RQ_T1_STEP(k, eoff, coff, sh, hreg)                                 \
    "ldr   r0, [sp, #" eoff "]\n\t"                                            \
    "ldr   r1, [sp, #" coff "]\n\t"                                            \
    "subs  r0, r0, r1\n\t" /* v */                                             \
    "bmi   .Lrq_neg" k "\n\t" MR_RQ_T1_UDIV                                   \
    "b     .Lrq_st" k "\n"                                                     \
    ".Lrq_neg" k ":\n\t"                                                       \
    "negs  r0, r0\n\t" MR_RQ_T1_UDIV                                           \
    "negs  r0, r0\n"                                                           \
    ".Lrq_st" k ":\n\t" sh "mov   " hreg ", r0\n\t"
/* the same for n = 2^k (k = 0 .. 4 in r5, 32 - k in r4): v / 2^k (C
 * truncation) = (v + (v < 0 ? 2^k - 1 : 0)) >> k (arithmetic; |v| <
 * 2^24), 2^k - 1 = (2^32 - 1) >> (32 - k) (a register shift by 32 gives
 * 0); r0, r1 clobbered */
#define MR_RQ_T1_STEP2K(eoff, coff, sh, hreg)                                  \
    "ldr   r0, [sp, #" eoff "]\n\t"                                            \
    "ldr   r1, [sp, #" coff "]\n\t"                                            \
    "subs  r0, r0, r1\n\t"                                                     \
    "asrs  r1, r0, #31\n\t"                                                    \
    "lsrs  r1, r1, r4\n\t"                                                     \
    "adds  r0, r0, r1\n\t"                                                     \
    "asrs  r0, r0, r5\n\t" sh "mov   " hreg ", r0\n\t"
/* the steps (e - c) / n of the three channels into r9-r11 (dg 2^8), n
 * in r4 (labels k); r0-r2, r4, r5 clobbered */
#define MR_RQ_T1_DIV(k)                                                        \
    "ldr   r5, =.Lrq_rcp - 4\n\t"                                              \
    "lsls  r0, r4, #2\n\t"                                                     \
    "ldr   r5, [r5, r0]\n\t" /* M, or k for n = 2^k */                         \
    "cmp   r5, #4\n\t"                                                         \
    "bhi   9f\n\t"                                                             \
    "movs  r4, #32\n\t"                                                        \
    "subs  r4, r4, r5\n\t" /* 32 - k */                                        \
    MR_RQ_T1_STEP2K("48", "36", "", "r9")                                      \
    MR_RQ_T1_STEP2K("52", "40", "lsls  r0, r0, #8\n\t", "r10")                 \
    MR_RQ_T1_STEP2K("56", "44", "", "r11")                                     \
    "b     10f\n"                                                             \
    "9:\n\t"                                                                  \
    MR_RQ_T1_STEP("0" k, "48", "36", "", "r9")                                 \
    MR_RQ_T1_STEP("1" k, "52", "40", "lsls  r0, r0, #8\n\t", "r10")            \
    MR_RQ_T1_STEP("2" k, "56", "44", "", "r11")                                \
    "10:\n\t"
/* one channel of MR_RQ_T1_PERSP (cq in r2, the colour stored to [sp,
 * #off]): mr_persp_rgb_t1's fast channel for s = 1, its other cq by
 * mr_persp_slow1_t1 */
#define MR_RQ_T1_PCH(ks, off)                                                  \
    "cmp   r2, ip\n\t"                                                         \
    "blo   .Lrq_pf_" ks "\n\t"                                                 \
    "bl    mr_persp_slow1_t1\n\t"                                              \
    "b     .Lrq_ps_" ks "\n"                                                   \
    ".Lrq_pf_" ks ":\n\t" MR_PT1_FAST_DIGITS("rq" ks, "14", "13")              \
    ".Lrq_ps_" ks ":\n\t"                                                      \
    "str   r3, [sp, #" off "]\n\t"
/* mr_persp_rgb_t1 of r5 = q, r2 = cq0, r3 = cq1, [sp] = cq2 into [sp,
 * #off0 .. off2] (labels k): its code for q in [2^29, 2^30) (s = 1, the
 * most common) inlined, cq1 kept in r9; any other q by mr_persp_rgbn_t1. r0-r7,
 * r9, ip and lr clobbered */
#define MR_RQ_T1_PERSP(k, off0, off1, off2)                                    \
    "lsrs  r7, r5, #29\n\t"                                                    \
    "cmp   r7, #1\n\t"                                                         \
    "beq   .Lrq_p1_" k "\n\t"                                                  \
    "movs  r1, r5\n\t"                                                         \
    "add   r0, sp, #" off0 "\n\t"                                              \
    "bl    mr_persp_rgbn_t1\n\t"                                               \
    "b     .Lrq_pe_" k "\n"                                                    \
    ".Lrq_p1_" k ":\n\t"                                                       \
    "mov   r9, r3\n\t"                                                         \
    "lsrs  r7, r5, #9\n\t"                                                     \
    "subs  r7, r5, r7\n\t"                                                     \
    "mov   ip, r7\n\t" /* T */                                                 \
    "lsls  r4, r5, #1\n\t" /* dn */                                            \
    MR_PT1_RCP_FAST(".Lrq_k")                                                  \
    MR_RQ_T1_PCH(k "0", off0)                                                  \
    "mov   r2, r9\n\t"                                                         \
    MR_RQ_T1_PCH(k "1", off1)                                                  \
    "ldr   r2, [sp]\n\t"                                                       \
    MR_RQ_T1_PCH(k "2", off2)                                                  \
    ".Lrq_pe_" k ":\n\t"
/* the pixel loop of a segment: r1 z, r2-r3, ip the colours (r3 as G
 * before its shift), r4 ce, r5 ze, r6 the byte offset */
#define MR_RQ_T1_PIXELS                                                        \
    "mov   ip, r7\n\t"                                                         \
    "lsls  r3, r3, #8\n"                                                       \
    "6:\n\t"                                                                  \
    "ldrh  r7, [r5, r6]\n\t"                                                   \
    "lsrs  r0, r1, #14\n\t"                                                    \
    "cmp   r0, r7\n\t"                                                         \
    "bhs   7f\n\t"                                                             \
    "strh  r0, [r5, r6]\n\t"                                                   \
    "lsrs  r0, r2, #19\n\t"                                                    \
    "lsls  r0, r0, #11\n\t"                                                    \
    "lsrs  r7, r3, #26\n\t"                                                    \
    "lsls  r7, r7, #5\n\t"                                                     \
    "orrs  r0, r0, r7\n\t"                                                     \
    "mov   r7, ip\n\t"                                                         \
    "lsrs  r7, r7, #19\n\t"                                                    \
    "orrs  r0, r0, r7\n\t"                                                     \
    "strh  r0, [r4, r6]\n"                                                     \
    "7:\n\t"                                                                  \
    "add   r1, r8\n\t"                                                         \
    "add   r2, r9\n\t"                                                         \
    "add   r3, r10\n\t"                                                        \
    "add   ip, r11\n\t"                                                        \
    "adds  r6, r6, #2\n\t"                                                     \
    "bne   6b\n\t"
__asm__(".syntax unified\n\t"
        ".thumb\n\t"
        ".pushsection .text.mr_rows_zsq565_t1,\"ax\",%progbits\n\t"
        ".balign 4\n\t"
        ".global mr_rows_zsq565_t1\n\t"
        ".hidden mr_rows_zsq565_t1\n\t"
        ".type mr_rows_zsq565_t1, %function\n\t"
        ".thumb_func\n"
        "mr_rows_zsq565_t1:\n\t"
        "push  {r4, r5, r6, r7, lr}\n\t"
        "mov   r4, r8\n\t"
        "mov   r5, r9\n\t"
        "mov   r6, r10\n\t"
        "mov   r7, r11\n\t"
        "push  {r4, r5, r6, r7}\n\t"
        "sub   sp, #100\n\t" /* 36 + 100 bytes pushed: 8-byte aligned */
        "str   r0, [sp, #4]\n\t"
        "str   r1, [sp, #32]\n\t"
        "ldm   r1!, {r2, r3, r4, r5, r6, r7}\n\t" /* n crow zrow pitch zpitch W1 */
        "add   r1, sp, #8\n\t"
        "stm   r1!, {r2, r3, r4, r5, r6, r7}\n\t"
        "movs  r5, r4\n\t"
        "movs  r4, r3\n\t" /* crow, zrow as MR_RS_T1_NEXT_T leaves them */
        "movs  r1, #140\n\t"
        "ldr   r1, [r0, r1]\n\t" /* gxz */
        "mov   r8, r1\n"
        ".Lrq_row:\n\t" /* r0 = t */
        "ldr   r1, [r0, #20]\n\t" /* lo = L[0].q */
        "ldr   r2, [r0, #60]\n\t" /* hi = H[0].q */
        "ldr   r3, [sp, #28]\n\t" /* W1 */
        "cmp   r2, r3\n\t"
        "ble   1f\n\t"
        "movs  r2, r3\n"
        "1:\n\t"
        "subs  r3, r2, r1\n\t" /* n = hi' - lo */
        "bge   .Lrq_span\n"
        ".Lrq_step:\n\t"
        "ldr   r0, [sp, #4]\n\t"
        MR_RS_T1_EDGES MR_RS_T1_ZCQ_ST
        "subs  r0, #40\n\t"
        "stm   r0!, {r1, r2, r3, r4, r5}\n\t"
        MR_RS_T1_NEXT_T(".Lrq_row", "4", "8", "32")
        "b     .Lrq_ret\n\t"
        MR_RS_T1_CARRY MR_RS_T1_ZCQ_ST
        "ldm   r0!, {r6, r7}\n\t" /* gxz, gxc[0] */
        "adds  r1, r1, r6\n\t"
        "adds  r2, r2, r7\n\t"
        "ldm   r0!, {r6, r7}\n\t"
        "adds  r3, r3, r6\n\t"
        "adds  r4, r4, r7\n\t"
        "ldm   r0!, {r6}\n\t"
        "adds  r5, r5, r6\n\t"
        "subs  r0, #60\n\t"
        "stm   r0!, {r1, r2, r3, r4, r5}\n"
        MR_RS_T1_NEXT_T(".Lrq_row", "4", "8", "32")
        ".Lrq_ret:\n\t"
        "add   sp, #100\n\t"
        "pop   {r4, r5, r6, r7}\n\t"
        "mov   r8, r4\n\t"
        "mov   r9, r5\n\t"
        "mov   r10, r6\n\t"
        "mov   r11, r7\n\t"
        "pop   {r4, r5, r6, r7, pc}\n"
        ".Lrq_long_t:\n\t"
        "b     .Lrq_long\n"
        /* a span of one segment (n = hi' - lo < 16): the draw's ce, ze and
         * byte offset first (#80 .. #88, n at #76), u = n */
        ".Lrq_span:\n\t" /* r3 = n */
        "cmp   r3, #15\n\t"
        "bhi   .Lrq_long_t\n\t"
        "adds  r2, #1\n\t"
        "lsls  r2, r2, #1\n\t" /* 2 (hi' + 1) */
        "lsls  r6, r1, #1\n\t"
        "subs  r6, r6, r2\n\t" /* the byte offset, < 0 */
        "adds  r4, r4, r2\n\t" /* ce (r4, r5 crow, zrow: MR_RS_T1_NEXT_T) */
        "adds  r5, r5, r2\n\t" /* ze */
        "add   r7, sp, #76\n\t"
        "stm   r7!, {r3, r4, r5, r6}\n\t"
        "adds  r0, #100\n\t"
        "ldm   r0!, {r1, r2, r3, r4, r5}\n\t" /* zl cl[0..2] ql */
        "str   r1, [sp, #72]\n\t" /* z */
        "str   r4, [sp]\n\t"
        MR_RQ_T1_PERSP("c", "36", "40", "44") /* c */
        "ldr   r4, [sp, #76]\n\t" /* n */
        "cmp   r4, #0\n\t"
        "bne   3f\n\t"
        "b     .Lrq_1draw\n" /* one pixel: no steps */
        "3:\n\t"
        "ldr   r0, [sp, #4]\n\t"
        "adds  r0, #144\n\t"
        "ldm   r0!, {r2, r3, r5, r7}\n\t" /* gxc[0..2] gxq */
        "muls  r2, r4, r2\n\t"
        "muls  r3, r4, r3\n\t"
        "muls  r5, r4, r5\n\t"
        "muls  r7, r4, r7\n\t"
        "subs  r0, #56\n\t"
        "ldm   r0, {r0, r1, r4, r6}\n\t" /* cl[0..2] ql */
        "adds  r2, r2, r0\n\t" /* cq0 */
        "adds  r3, r3, r1\n\t" /* cq1 */
        "adds  r5, r5, r4\n\t"
        "str   r5, [sp]\n\t" /* cq2 */
        "adds  r5, r7, r6\n\t" /* q */
        MR_RQ_T1_PERSP("e", "48", "52", "56") /* e */
        "ldr   r4, [sp, #76]\n\t" /* n */
        MR_RQ_T1_DIV("s")
        ".Lrq_1draw:\n\t"
        "add   r0, sp, #80\n\t"
        "ldm   r0!, {r4, r5, r6}\n\t" /* ce ze offset */
        "ldr   r1, [sp, #72]\n\t" /* z */
        "add   r0, sp, #36\n\t"
        "ldm   r0!, {r2, r3, r7}\n\t" /* c: r g b */
        MR_RQ_T1_PIXELS
        "b     .Lrq_step\n\t"
        ".balign 4\n"
        ".Lrq_k:\n\t" /* MR_PT1_RCP_FAST's words */
        ".word 0x8000, 0x80000000, 0x1000, mr_rcp_tab - 512\n\t"
        ".ltorg\n"
        /* a longer span: segments of 16 pixels from x = lo */
        ".Lrq_long:\n\t"
        "str   r1, [sp, #60]\n\t"
        "str   r2, [sp, #64]\n\t"
        "str   r1, [sp, #68]\n\t" /* x = lo */
        "adds  r0, #100\n\t"
        "ldm   r0!, {r1, r2, r3, r4, r5}\n\t" /* zl cl[0..2] ql */
        "str   r1, [sp, #72]\n\t" /* zs = zl */
        "str   r4, [sp]\n\t"
        "movs  r1, r5\n\t"
        "add   r0, sp, #36\n\t"
        "bl    mr_persp_rgb_t1\n" /* c */
        ".Lrq_seg:\n\t"
        "ldr   r1, [sp, #68]\n\t" /* x */
        "ldr   r3, [sp, #64]\n\t" /* hi' */
        "movs  r2, #16\n\t"
        "adds  r2, r2, r1\n\t"
        "cmp   r2, r3\n\t"
        "ble   3f\n\t"
        "movs  r2, r3\n"
        "3:\n\t" /* xe */
        "subs  r4, r2, r1\n\t" /* n */
        "bne   4f\n\t"
        "b     .Lrq_draw\n"
        "4:\n\t"
        "ldr   r1, [sp, #60]\n\t"
        "subs  r6, r2, r1\n\t" /* u */
        "ldr   r0, [sp, #4]\n\t"
        "adds  r0, #144\n\t"
        "ldm   r0!, {r2, r3, r5, r7}\n\t" /* gxc[0..2] gxq */
        "muls  r2, r6, r2\n\t"
        "muls  r3, r6, r3\n\t"
        "muls  r5, r6, r5\n\t"
        "muls  r7, r6, r7\n\t"
        "subs  r0, #56\n\t" /* &cl[0]: cl[1] at #4, cl[2] #8, ql #12 */
        "ldr   r1, [r0, #12]\n\t"
        "adds  r1, r1, r7\n\t" /* q (mr_persp_rgb_t1 takes max(q, 1)) */
        "ldr   r7, [r0, #8]\n\t"
        "adds  r5, r5, r7\n\t"
        "str   r5, [sp]\n\t" /* cq2 */
        "ldr   r7, [r0]\n\t"
        "adds  r2, r2, r7\n\t" /* cq0 */
        "ldr   r7, [r0, #4]\n\t"
        "adds  r3, r3, r7\n\t" /* cq1 */
        "add   r0, sp, #48\n\t"
        "bl    mr_persp_rgb_t1\n\t" /* e; r4 = n kept */
        MR_RQ_T1_DIV("")
        "ldr   r1, [sp, #68]\n\t"
        "ldr   r2, [sp, #64]\n"
        ".Lrq_draw:\n\t" /* r1 = x, r2 = hi' */
        "movs  r3, #15\n\t"
        "adds  r3, r3, r1\n\t"
        "cmp   r3, r2\n\t"
        "ble   5f\n\t"
        "movs  r3, r2\n"
        "5:\n\t"
        "adds  r3, #1\n\t"
        "lsls  r3, r3, #1\n\t" /* 2 (min(x + 15, hi') + 1) */
        "lsls  r1, r1, #1\n\t"
        "subs  r6, r1, r3\n\t" /* the byte offset, < 0 */
        "ldr   r4, [sp, #12]\n\t"
        "adds  r4, r4, r3\n\t" /* ce */
        "ldr   r5, [sp, #16]\n\t"
        "adds  r5, r5, r3\n\t" /* ze */
        "ldr   r1, [sp, #72]\n\t" /* z */
        "add   r0, sp, #36\n\t"
        "ldm   r0!, {r2, r3, r7}\n\t" /* c: r g b */
        MR_RQ_T1_PIXELS
        /* the last segment: x + 15 >= hi' */
        "ldr   r1, [sp, #68]\n\t"
        "adds  r1, #15\n\t"
        "ldr   r2, [sp, #64]\n\t"
        "cmp   r1, r2\n\t"
        "blt   8f\n\t"
        "b     .Lrq_step\n"
        "8:\n\t"
        "adds  r1, #1\n\t"
        "str   r1, [sp, #68]\n\t" /* x += 16 */
        "ldr   r1, [sp, #72]\n\t"
        "mov   r2, r8\n\t"
        "lsls  r2, r2, #4\n\t"
        "adds  r1, r1, r2\n\t"
        "str   r1, [sp, #72]\n\t" /* zs += 16 gxz */
        "add   r0, sp, #48\n\t"
        "ldm   r0!, {r1, r2, r3}\n\t"
        "subs  r0, #24\n\t"
        "stm   r0!, {r1, r2, r3}\n\t" /* c = e */
        "b     .Lrq_seg\n\t"

        ".ltorg\n\t"
        ".balign 4\n"
        /* n = 1 .. 16: k for n = 2^k, else M = ceil(2^20 / n) */
        ".Lrq_rcp:\n\t"
        ".word 0, 1, 349526, 2, 209716, 174763, 149797, 3\n\t"
        ".word 116509, 104858, 95326, 87382, 80660, 74899, 69906, 4\n\t"
        ".size mr_rows_zsq565_t1, . - mr_rows_zsq565_t1\n\t"
        ".popsection\n\t"
#ifndef __ARM_ASM_SYNTAX_UNIFIED__
        ".syntax divided\n\t"
#endif
        );
#undef MR_RQ_T1_UDIV
#undef MR_RQ_T1_STEP
#undef MR_RQ_T1_STEP2K
#undef MR_RQ_T1_DIV
#undef MR_RQ_T1_PIXELS
#undef MR_RQ_T1_PCH
#undef MR_RQ_T1_PERSP
#endif
#undef MR_RS_T1_EDGES
#undef MR_RS_T1_CARRY
#undef MR_RS_T1_ZCQ_ST
#undef MR_RS_T1_ZC_ST
#undef MR_RS_T1_ZC_ST7
#undef MR_RS_T1_FN
#undef MR_RS_T1_NEXT_T
#endif

/* MR_ROW_LATE: the C row loop steps its edge walks and plane values
 * after the span, not before it, where the stepped values and the row's
 * would both be live across the pixel loop (64-bit hosts: -19 K
 * instructions on the sphere; on Armv6-M with the Thumb-1 pixel loop it
 * was -25 K, before that loop became the one on t, which steps after the
 * span too). MR_ROW_DEAD_SKIP: a triangle that ends in the visit skips
 * the write-back of its state (64-bit hosts, -6 K; with the C pixel loop
 * on Armv6-M it made fill 8 % slower). */
#ifndef MR_ROW_LATE
#define MR_ROW_LATE MR_LANES64
#endif
#ifndef MR_ROW_DEAD_SKIP
#define MR_ROW_DEAD_SKIP MR_LANES64
#endif

/* The row loop's step to row y + 1 (tri_rows_t's locals): x = lo moves
 * by sq, or sq + 1. */
#define MR_ROW_STEP()                                                         \
    do {                                                                      \
        l0q += l0sq; /* ceil form: N = q D - r, 0 <= r < D */                 \
        l0r -= l0sr;                                                          \
        zl += stz;                                                            \
        if (persp || smooth) {                                                \
            cl0 += stc0;                                                      \
            cl1 += stc1;                                                      \
            cl2 += stc2;                                                      \
        }                                                                     \
        if (persp)                                                            \
            ql += stq;                                                        \
        if (l0r < 0) {                                                        \
            l0r += l0D;                                                       \
            l0q++;                                                            \
            zl += gxz;                                                        \
            if (persp || smooth) {                                            \
                cl0 += gxc0;                                                  \
                cl1 += gxc1;                                                  \
                cl2 += gxc2;                                                  \
            }                                                                 \
            if (persp)                                                        \
                ql += gxq;                                                    \
        }                                                                     \
        h0q += h0sq;                                                          \
        h0r += h0sr;                                                          \
        if (h0r >= h0D) {                                                     \
            h0r -= h0D;                                                       \
            h0q++;                                                            \
        }                                                                     \
    } while (0)

/* t through a copy of the pointer the compiler cannot see through: what
 * is read through it is loaded again, not taken from a value read before
 * (kept in a register or a stack slot). The perspective loop assigns the
 * copy back to t (t = tri_opaque(t)): the asm is not volatile, so copies
 * of the same t are hoisted out of the loop, each in a register of its
 * own (three on x86-64); written back, t stays one register. */
static inline __attribute__((always_inline)) tri_st *tri_opaque(tri_st *t)
{
    __asm__("" : "+r"(t));
    return t;
}

/* MR_ROW_PERSP_END(rl, u, n): MR_ROW_DRAW's PERSP_END; with rl the plane
 * values at lo read from t again (tri_opaque), which costs a load where
 * holding them across the span start's divisions costs a stack store and
 * a load. */
#define MR_ROW_PERSP_END(rl, u, n)                                            \
    do {                                                                      \
        const tri_st *const tv_ = (rl) ? (t = tri_opaque(t)) : t;             \
        PERSP_END((u), (n), (rl) ? tv_->ql : q0, (rl) ? tv_->cl[0] : c0s,     \
                  (rl) ? tv_->cl[1] : c1s, (rl) ? tv_->cl[2] : c2s);          \
    } while (0)

/* MR_ROW_PERSP_X86: x86-64 with the C division (neither MR_SOFT_DIV nor
 * MR_HW_DIV32) and the z lanes: MR_ROW_DRAW(1)'s RGB565 depth-tested
 * spans of one segment of 2 .. MR_PERSP_SEGMENT_PX pixels (n = hi - lo in
 * [1, MR_PERSP_SEGMENT_PX)) by MR_ROW_PERSP_SEG1 (sphere: 1,336 of its
 * 1,885 perspective rows; -12 K instructions per full frame) */
#if defined(__x86_64__) && MR_LANES64 && !MR_SOFT_DIV && !MR_HW_DIV32 && MR_PERSP_SEGMENT_PX > 1
#define MR_ROW_PERSP_X86 1
#else
#define MR_ROW_PERSP_X86 0
#endif

#if MR_ROW_PERSP_X86
/* MR_PQ_CH(c, d, o): one channel of MR_ROW_PERSP_SEG1, with cq = the
 * int32 at t + o (cl[k]) and g the one at t + o + 40 (gxc[k]): c =
 * persp_col(cq, q), e = persp_col(cq + g n mod 2^32, qe), d = (e - c) /
 * n (C truncation, seg_div; |e - c| < 2^24), c and d in the low words of
 * their registers (a 32-bit move: zero above). persp_col's quotient plus
 * 2^15 (|cq| 2^24 / q < 2^55: no idiv overflow) is clamped as by
 * clamp_colour16 (MR_PQ_CLAMP): below 2^24 as unsigned it stays, else it
 * is 0 when negative and 2^24 - 1 otherwise, ~(v >> 63) & (2^24 - 1)
 * (checked against clamp_colour16 of the C quotient on 2 * 10^7 random
 * and edge (cq, q) pairs, q >= 1, cq = -2^31 included). */
#define MR_PQ_CLAMP                                                           \
    "cmp $0xffffff, %%rax\n\t"                                                \
    "jbe 1f\n\t"                                                              \
    "sar $63, %%rax\n\t"                                                      \
    "not %%eax\n\t"                                                           \
    "and $0xffffff, %%eax\n"                                                  \
    "1:\n\t"
#define MR_PQ_CH(c, d, o)                                                     \
    "movslq " o "(%[t]), %%rax\n\t"                                           \
    "shl $24, %%rax\n\t"                                                      \
    "cqto\n\t"                                                                \
    "idiv %[q]\n\t"                                                           \
    "add $0x8000, %%rax\n\t"                                                  \
    MR_PQ_CLAMP                                                               \
    "mov %%eax, %k[" c "]\n\t"                                                \
    "mov %k[n], %%eax\n\t"                                                    \
    "imul " o "+40(%[t]), %%eax\n\t"                                          \
    "add " o "(%[t]), %%eax\n\t"                                              \
    "cltq\n\t"                                                                \
    "shl $24, %%rax\n\t"                                                      \
    "cqto\n\t"                                                                \
    "idiv %[qe]\n\t"                                                          \
    "add $0x8000, %%rax\n\t"                                                  \
    MR_PQ_CLAMP                                                               \
    "sub %k[" c "], %%eax\n\t"                                                \
    "cltd\n\t"                                                                \
    "idiv %k[n]\n\t"                                                          \
    "mov %%eax, %k[" d "]\n\t"

/* the offsets MR_ROW_PERSP_SEG1's assembly uses */
typedef char mr_persp_x86_layout[(offsetof(tri_st, zl) == 100 && offsetof(tri_st, cl) == 104 &&
                                  offsetof(tri_st, ql) == 116 && offsetof(tri_st, gxc) == 144 &&
                                  offsetof(tri_st, gxq) == 156)
                                     ? 1
                                     : -1];

/* MR_ROW_PERSP_SEG1(): MR_ROW_DRAW(1)'s RGB565 depth-tested span of 2 ..
 * MR_PERSP_SEGMENT_PX pixels, n = hi - lo in [1, MR_PERSP_SEGMENT_PX),
 * from the plane values in t (read by the assembly: "m"(*t)): the colours
 * at lo and their steps to lo + n as MR_ROW_DRAW's PERSP_RGB and
 * PERSP_END (the same integers: q = ql and qe = ql + gxq n mod 2^32, each
 * clamped to >= 1, persp_col's 64-bit quotient and clamp per channel,
 * seg_div's quotient), one channel after the other, then span_px's z
 * lanes of them: y = zl_y(zl, c0, c1), x = zl_x(zl, c2), dy = zl_dy(gxz,
 * d0, d1), dx = zl_dx(gxz, d2, dy) (dz50 = zl_dy(gxz, 0, 0) and dz14 =
 * zl_dx(gxz, 0, 0) the step parts of gxz; zl_dx's f by one compare with
 * 2^64 - 2^49 - 1 and a subtract with borrow), and px565_zl. (GCC's code
 * for the C kept the start colours on the stack across the end's
 * divisions and rebuilt their zero extensions for the lanes.) */
#define MR_ROW_PERSP_SEG1()                                                   \
    do {                                                                      \
        uint64_t c0_, c1_, c2_, d0_, d1_, d2_, q_, qe_;                       \
        const uint64_t n_ = (uint32_t)(hi - lo);                              \
        __asm__("mov $1, %%eax\n\t"                                           \
                "movslq 116(%[t]), %[q]\n\t"                                  \
                "test %k[q], %k[q]\n\t"                                       \
                "cmovle %%rax, %[q]\n\t"                                      \
                "mov %k[n], %k[qe]\n\t"                                       \
                "imul 156(%[t]), %k[qe]\n\t"                                  \
                "add 116(%[t]), %k[qe]\n\t"                                   \
                "test %k[qe], %k[qe]\n\t"                                     \
                "cmovle %%eax, %k[qe]\n\t"                                    \
                "movslq %k[qe], %[qe]\n\t"                                    \
                MR_PQ_CH("c0", "d0", "104")                                   \
                MR_PQ_CH("c1", "d1", "108")                                   \
                MR_PQ_CH("c2", "d2", "112")                                   \
                /* y (in q) = zl_y(z, c0, c1), x (in qe) = zl_x(z, c2) */     \
                "mov 100(%[t]), %k[qe]\n\t"                                   \
                "mov %[qe], %[q]\n\t"                                         \
                "shl $50, %[q]\n\t"                                           \
                "shr $14, %k[qe]\n\t"                                         \
                "shl $24, %[c0]\n\t"                                          \
                "or %[c0], %[q]\n\t"                                          \
                "or %[c1], %[q]\n\t"                                          \
                "shl $21, %[c2]\n\t"                                          \
                "or %[c2], %[qe]\n\t"                                         \
                /* dy (in d0) = zl_dy(gxz, d0, d1) */                         \
                "movslq %k[d0], %[d0]\n\t"                                    \
                "shl $24, %[d0]\n\t"                                          \
                "add %[dz50], %[d0]\n\t"                                      \
                "movslq %k[d1], %[d1]\n\t"                                    \
                "add %[d1], %[d0]\n\t"                                        \
                /* dx (in d2) = zl_dx(gxz, d2, dy) */                         \
                "movslq %k[d2], %[d2]\n\t"                                    \
                "shl $21, %[d2]\n\t"                                          \
                "add %[dz14], %[d2]\n\t"                                      \
                "movabs $0xfffdffffffffffff, %%rax\n\t"                       \
                "cmp %[d0], %%rax\n\t"                                        \
                "sbb $0, %[d2]"                                               \
                : [c0] "=&r"(c0_), [c1] "=&r"(c1_), [c2] "=&r"(c2_),          \
                  [d0] "=&r"(d0_), [d1] "=&r"(d1_), [d2] "=&r"(d2_),          \
                  [q] "=&r"(q_), [qe] "=&r"(qe_)                              \
                : [t] "r"(t), [n] "r"(n_), [dz50] "rm"(dz50),                 \
                  [dz14] "rm"(dz14), "m"(*t)                                  \
                : "rax", "rdx", "cc");                                        \
        uint64_t my_ = ((uint64_t)0x1Fu << 43) | ((uint64_t)0x3Fu << 18);     \
        __asm__("" : "+r"(my_));                                              \
        px565_zl((uint16_t *)(void *)crow + hi + 1, zrow + hi + 1,            \
                 (intptr_t)lo - hi - 1, q_, d0_, qe_, d2_, my_, 1);           \
    } while (0)
#else
#define MR_ROW_PERSP_SEG1() ((void)0)
#endif

/* MR_ROW_DRAW(rl): row y's span(s), pixels lo .. min(hi, W1) with the
 * plane values z, q0, c0s..c2s at (lo, y) (a macro on the locals of
 * tri_rows_t's row loops, like MR_ROW_STEP). rl (a constant): they are
 * also t's zl, ql, cl[0..2], and a perspective span reads some of them
 * from t again after its start's divisions (tri_opaque; measured on the
 * sphere: the segment ends' values -10 K, the one-segment span's z
 * -0.9 K; not its lo, +8 K, nor the longer spans' z, +3 K). */
#define MR_ROW_DRAW(rl)                                                       \
    do {                                                                      \
        /* no lo < 0 clamp: a pixel x of a non-empty span has its centre      \
         * in the closed triangle, 16 x + 8 >= min x_q4 >= 0, so x >= 0;      \
         * an empty span (lo > hi) stays empty after the hi clamp */          \
        if (hi > W1) hi = W1;                                                 \
        if (lo <= hi) {                                                       \
            if (!persp) {                                                     \
                if (smooth)                                                   \
                    row_span(fmt, ztest, smooth, fn, &s, crow, zrow, lo, hi, y,\
                             z, gxz, c0s, c1s, c2s, gxc0, gxc1, gxc2);        \
                else                                                          \
                    row_span(fmt, ztest, smooth, fn, &s, crow, zrow, lo, hi, y,\
                             z, gxz, pr, pg, pb, 0, 0, 0);                    \
            } else if ((rl) && MR_ROW_PERSP_X86 && fmt == MR_FMT_RGB565 &&    \
                       ztest &&                                               \
                       (uint32_t)(hi - lo - 1) < MR_PERSP_SEGMENT_PX - 1u) {  \
                MR_ROW_PERSP_SEG1();                                          \
            } else {                                                          \
                /* Perspective: exact colour at segment ends, linear inside.  \
                 * The q and c*q values at covered pixels lie within 2^31     \
                 * (vertex values < 2^30 plus gradient rounding), so their    \
                 * 32-bit sums are the exact plane values. */                 \
                /* rl: the row's values read from t here, after the       \
                 * dispatch (not above it, where they were held across       \
                 * MR_ROW_PERSP_SEG1's branch) */                            \
                const tri_st *const tr_ = (rl) ? (t = tri_opaque(t)) : t;     \
                const uint32_t q0r = (rl) ? tr_->ql : q0;                     \
                const uint32_t c0r = (rl) ? tr_->cl[0] : c0s;                 \
                const uint32_t c1r = (rl) ? tr_->cl[1] : c1s;                 \
                const uint32_t c2r = (rl) ? tr_->cl[2] : c2s;                 \
                int32_t q = (int32_t)q0r;                                     \
                if (q < 1) q = 1;                                             \
                int32_t c0, c1, c2;                                           \
                PERSP_RGB(c0, c1, c2, q, c0r, c1r, c2r);                      \
                int32_t dr = 0, dg = 0, db = 0;                               \
                if (hi - lo < MR_PERSP_SEGMENT_PX) {                          \
                    /* one segment (the loop below, unrolled) */              \
                    int32_t n = hi - lo;                                      \
                    if (n > 0) { /* n < MR_PERSP_SEGMENT_PX */                \
                        int32_t e0, e1, e2;                                   \
                        MR_ROW_PERSP_END(rl, (uint32_t)n, n);                 \
                    }                                                         \
                    row_span(fmt, ztest, 1, fn, &s, crow, zrow, lo, hi, y,    \
                             (rl) ? (t = tri_opaque(t))->zl : z,              \
                             gxz, (uint32_t)c0, (uint32_t)c1, (uint32_t)c2,   \
                             (uint32_t)dr, (uint32_t)dg, (uint32_t)db);       \
                } else {                                                      \
                    uint32_t zs = (rl) ? tr_->zl : z;                         \
                    for (int32_t x = lo;;) {                                  \
                        int32_t xe = x + MR_PERSP_SEGMENT_PX;                 \
                        int last = xe > hi;                                   \
                        if (last)                                             \
                            xe = hi;                                          \
                        int32_t n = xe - x;                                   \
                        int32_t e0, e1, e2;                                   \
                        MR_ROW_PERSP_END(rl, (uint32_t)(xe - lo), n);         \
                        row_span(fmt, ztest, 1, fn, &s, crow, zrow, x,        \
                                 last ? xe : xe - 1, y, zs, gxz,              \
                                 (uint32_t)c0, (uint32_t)c1, (uint32_t)c2,    \
                                 (uint32_t)dr, (uint32_t)dg, (uint32_t)db);   \
                        if (last)                                             \
                            break;                                            \
                        zs += gxz * (uint32_t)n;                              \
                        c0 = e0;                                              \
                        c1 = e1;                                              \
                        c2 = e2;                                              \
                        x = xe;                                               \
                    }                                                         \
                }                                                             \
            }                                                                 \
        }                                                                     \
    } while (0)

/* MR_ROW_WB(used): whether tri_rows_t's loop writes back a plane's value
 * or step; an unused plane (the q of an affine triangle) is not stepped,
 * so its store is the value t already has, and 64-bit hosts skip it (-3 K
 * on the sphere's 10-row bands, -46 K on mesh10k; the store kept
 * elsewhere, where the code is left as it was) */
#define MR_ROW_WB(used) ((used) || !MR_LANES64)
#if !MR_ASM_T1
/* Draws rows t->next_row .. min(t->row1, rb->row_hi - 1) and leaves t at
 * the row after them. Instanced by pixel format (fmt >= 0: the span is
 * inlined; fmt < 0: through fn), depth test, smooth colour and
 * perspective; the edge walks and plane sums live in locals. */
static inline __attribute__((always_inline)) void tri_rows_t(tri_st *t, const mr_rband *rb,
                                                             const int fmt, const int ztest,
                                                             const int smooth,
                                                             const int persp, span_fn fn)
{
    int row0 = t->next_row, row1 = t->row1;
    if (row1 > rb->row_hi - 1)
        row1 = rb->row_hi - 1;
    int lsw = t->lsw, hsw = t->hsw;
    const int lsw0 = lsw, hsw0 = hsw;
    int nsw = next_switch(lsw, hsw); /* one compare per row for both */
    span s;
    s.dith = (t->rflags & MR_RF_DITHER) != 0;
    const uint32_t pr = (uint32_t)t->pr, pg = (uint32_t)t->pg, pb = (uint32_t)t->pb;
    const int32_t W1 = (int32_t)rb->width - 1;
    uint32_t zl = t->zl, ql = t->ql;
    uint32_t cl0 = t->cl[0], cl1 = t->cl[1], cl2 = t->cl[2];
    uint32_t stz = t->stz, stq = t->stq;
    uint32_t stc0 = t->stc[0], stc1 = t->stc[1], stc2 = t->stc[2];
    const uint32_t gxz = t->gxz, gxq = t->gxq;
    const uint32_t gxc0 = t->gxc[0], gxc1 = t->gxc[1], gxc2 = t->gxc[2];
#if MR_ROW_PERSP_X86
    const uint64_t dz50 = zl_dy(gxz, 0, 0), dz14 = zl_dx(gxz, 0, 0); /* MR_ROW_PERSP_SEG1's */
#endif
    /* one edge walked per side; the second one of a side from its row */
    int32_t l0q = t->L[0].q, l0r = t->L[0].r;
    int32_t l0sq = t->L[0].sq, l0sr = t->L[0].sr, l0D = t->L[0].D;
    int32_t h0q = t->H[0].q, h0r = t->H[0].r;
    int32_t h0sq = t->H[0].sq, h0sr = t->H[0].sr, h0D = t->H[0].D;
    const uint32_t pitch = rb->pitch, zpitch = rb->width;
    uint32_t band_row = (uint32_t)(row0 - rb->y0);
    uint8_t *crow = rb->color + band_row * pitch;
    mr_z16_t *zrow = 0;
    if (fmt < 0 ? rb->depth != 0 : ztest)
        zrow = rb->depth + band_row * zpitch;

#if MR_LANES64
    /* 64-bit hosts, perspective rows: the loop on t itself, as on Armv6-M
     * (the same rows and the same state left in t: tri_switch is the
     * switch of the loop below, the step after the span tri_step_one's,
     * inlined). The visit copies no walk or plane values into locals and
     * back, the span reads the row's values from t where it needs them
     * (MR_ROW_DRAW(1)), and its divisions and lanes get the registers.
     * Affine rows keep the locals (on t: +20 K on the sphere). The visit's
     * last row is stepped only when the triangle goes on (as
     * MR_ROW_DEAD_SKIP: else the state is dead). */
    if (persp) {
        for (int y = row0; y <= row1; y++) {
            if (y == nsw) { /* a side switches to its second edge here */
                tri_switch(t, y);
                nsw = next_switch(t->lsw, t->hsw);
            }
            const int32_t lo = t->L[0].q;
            int32_t hi = t->H[0].q;
            /* MR_ROW_DRAW(1) reads q (and, on its short-span path, the
             * colours) from t itself after its dispatch: q0 only names
             * the rl = 0 arm's value */
            const uint32_t z = t->zl, q0 = 0, c0s = t->cl[0], c1s = t->cl[1], c2s = t->cl[2];
            MR_ROW_DRAW(1);
            if (y == row1) {
                if (row1 < t->row1)
                    tri_step_one(t); /* the same step, out of line */
                break;
            }
            /* the step reads t again (tri_opaque), not holding the row's
             * values read above across the pixel loop (written out, not
             * shared with tri_step_one: one helper for both changed
             * tri_step_one's stores, +8 K on 1-row bands) */
            tri_st *tp = tri_opaque(t);
            {
                int32_t q = tp->L[0].q + tp->L[0].sq, r = tp->L[0].r - tp->L[0].sr;
                uint32_t zn = tp->zl + tp->stz, qn = tp->ql + tp->stq;
                uint32_t n0 = tp->cl[0] + tp->stc[0], n1 = tp->cl[1] + tp->stc[1],
                         n2 = tp->cl[2] + tp->stc[2];
                if (r < 0) {
                    r += tp->L[0].D;
                    q++;
                    zn += tp->gxz;
                    qn += tp->gxq;
                    n0 += tp->gxc[0];
                    n1 += tp->gxc[1];
                    n2 += tp->gxc[2];
                }
                tp->L[0].q = q;
                tp->zl = zn;
                tp->ql = qn;
                tp->cl[0] = n0;
                tp->cl[1] = n1;
                tp->cl[2] = n2;
                /* q and r stored through different pointers: paired, they
                 * are made as one vector (-4.4 K on the sphere) */
                tp = t = tri_opaque(tp);
                tp->L[0].r = r;
                int32_t hq = tp->H[0].q + tp->H[0].sq, hr = tp->H[0].r + tp->H[0].sr;
                if (hr >= tp->H[0].D) {
                    hr -= tp->H[0].D;
                    hq++;
                }
                tp->H[0].q = hq;
                tp->H[0].r = hr;
            }
            crow += pitch;
            if (fmt < 0 ? zrow != 0 : ztest)
                zrow += zpitch;
        }
        t->next_row = (int16_t)(row1 + 1);
        return;
    }
#endif
    for (int y = row0; y <= row1; y++) {
        if (y == nsw) { /* a side switches to its second edge here (side_init) */
            if (y == lsw) {
                /* the plane values move along the row to the new edge's
                 * bound, their steps to its sq (st = gy + gx sq) */
                const edda *e = &t->L[1];
                uint32_t dq = (uint32_t)e->q - (uint32_t)l0q;
                uint32_t dsq = (uint32_t)e->sq - (uint32_t)l0sq;
                zl += gxz * dq;
                stz += gxz * dsq;
                if (persp || smooth) {
                    cl0 += gxc0 * dq;
                    cl1 += gxc1 * dq;
                    cl2 += gxc2 * dq;
                    stc0 += gxc0 * dsq;
                    stc1 += gxc1 * dsq;
                    stc2 += gxc2 * dsq;
                }
                if (persp) {
                    ql += gxq * dq;
                    stq += gxq * dsq;
                }
                l0q = e->q;
                l0r = e->r;
                l0sq = e->sq;
                l0sr = e->sr;
                l0D = e->D;
                lsw = -1;
            }
            if (y == hsw) {
                const edda *e = &t->H[1];
                h0q = e->q;
                h0r = e->r;
                h0sq = e->sq;
                h0sr = e->sr;
                h0D = e->D;
                hsw = -1;
            }
            nsw = next_switch(lsw, hsw);
        }
        const int32_t lo = l0q;
        int32_t hi = h0q;
        /* the plane values at (lo, y) */
        const uint32_t z = zl, q0 = ql, c0s = cl0, c1s = cl1, c2s = cl2;
        /* to row y + 1 (MR_ROW_LATE: after the span, so that the row's
         * values and the next row's are not both live across it) */
        if (!MR_ROW_LATE)
            MR_ROW_STEP();
        MR_ROW_DRAW(0);
        if (MR_ROW_LATE)
            MR_ROW_STEP();
        crow += pitch;
        if (fmt < 0 ? zrow != 0 : ztest)
            zrow += zpitch;
    }
    if (MR_ROW_DEAD_SKIP && row1 >= t->row1)
        return; /* done: the state is dead (the visit freed its entry) */
    t->next_row = (int16_t)(row1 + 1);
    t->zl = zl;
    if (MR_ROW_WB(persp))
        t->ql = ql;
    t->cl[0] = cl0;
    t->cl[1] = cl1;
    t->cl[2] = cl2;
    t->L[0].q = l0q;
    t->L[0].r = l0r;
    t->H[0].q = h0q;
    t->H[0].r = h0r;
    if (lsw != lsw0) { /* switched: the second edge is the side's walk */
        t->L[0].sq = l0sq;
        t->L[0].sr = l0sr;
        t->L[0].D = l0D;
        t->lsw = -1;
        t->stz = stz;
        if (MR_ROW_WB(persp))
            t->stq = stq;
        t->stc[0] = stc0;
        t->stc[1] = stc1;
        t->stc[2] = stc2;
    }
    if (hsw != hsw0) {
        t->H[0].sq = h0sq;
        t->H[0].sr = h0sr;
        t->H[0].D = h0D;
        t->hsw = -1;
    }
}

#else
/* Armv6-M (MR_ASM_T1): tri_rows_t's loop on t itself. The walk and plane
 * values are read from t per row and stepped there by the Thumb-1 row
 * steps (mr_row_step_*_t1, the same integers as MR_ROW_STEP), the side
 * switches by tri_switch (the loop's switch on t): no copy into locals
 * and back, and the loop's other values get the registers. Drawn rows
 * and the state left in t as by the C loop (which also takes MR_ASM_T1 =
 * 0 builds: -Os, -O0, other compilers). */
static inline __attribute__((always_inline)) void tri_rows_t(tri_st *t, const mr_rband *rb,
                                                             const int fmt, const int ztest,
                                                             const int smooth,
                                                             const int persp, span_fn fn)
{
    const int row0 = t->next_row;
    int row1 = t->row1;
    if (row1 > rb->row_hi - 1)
        row1 = rb->row_hi - 1;
    int nsw = next_switch(t->lsw, t->hsw); /* one compare per row for both */
    span s;
    s.dith = (t->rflags & MR_RF_DITHER) != 0;
    const uint32_t pr = (uint32_t)t->pr, pg = (uint32_t)t->pg, pb = (uint32_t)t->pb;
    const int32_t W1 = (int32_t)rb->width - 1;
    const uint32_t gxz = t->gxz, gxq = t->gxq;
    const uint32_t gxc0 = t->gxc[0], gxc1 = t->gxc[1], gxc2 = t->gxc[2];
    const uint32_t pitch = rb->pitch, zpitch = rb->width;
    uint32_t band_row = (uint32_t)(row0 - rb->y0);
    uint8_t *crow = rb->color + band_row * pitch;
    mr_z16_t *zrow = 0;
    if (fmt < 0 ? rb->depth != 0 : ztest)
        zrow = rb->depth + band_row * zpitch;

    if (fmt == MR_FMT_RGB565 && ztest && (!persp || MR_ROWS_ZSQ_T1)) {
        /* one call per run of rows ys .. ye - 1 without a switch (ye: the
         * next switch row, or row1 + 1 when none is left in the visit) */
        mr_rows_t1 rp = {0, crow, zrow, pitch, zpitch * (uint32_t)sizeof(mr_z16_t), W1};
        for (int ys = row0; ys <= row1;) {
            if (ys == nsw) {
                tri_switch(t, ys);
                nsw = next_switch(t->lsw, t->hsw);
            }
            const int ye = nsw > ys && nsw <= row1 ? nsw : row1 + 1;
            rp.n = ye - ys;
            if (persp) {
#if MR_ROWS_ZSQ_T1
                mr_rows_zsq565_t1(t, &rp);
#endif
            } else if (smooth)
                mr_rows_zs565_t1(t, &rp);
            else
                mr_rows_z565_t1(t, &rp, ((pr >> 8) & 0xF800u) | ((pg >> 13) & 0x7E0u) | (pb >> 19));
            ys = ye;
        }
        t->next_row = (int16_t)(row1 + 1);
        return;
    }
    for (int y = row0; y <= row1; y++) {
        if (y == nsw) { /* a side switches to its second edge here */
            tri_switch(t, y);
            nsw = next_switch(t->lsw, t->hsw);
        }
        const int32_t lo = t->L[0].q;
        int32_t hi = t->H[0].q;
        /* the plane values at (lo, y) */
        const uint32_t z = t->zl, q0 = t->ql, c0s = t->cl[0], c1s = t->cl[1], c2s = t->cl[2];
        MR_ROW_DRAW(0);
        if (persp)
            mr_row_step_zcq_t1(t);
        else if (smooth)
            mr_row_step_zc_t1(t);
        else
            mr_row_step_z_t1(t);
        crow += pitch;
        if (fmt < 0 ? zrow != 0 : ztest)
            zrow += zpitch;
    }
    t->next_row = (int16_t)(row1 + 1);
}
#endif

#undef MR_ROW_STEP

/* Row loop instances: MR_ROWS_FULL (mr_config.h). */
#if !MR_ROWS_FULL
#define MR_ROWS_565(t, rb, zt, sm, pe) tri_rows_t(t, rb, MR_FMT_RGB565, zt, sm, pe, 0)
#endif
#if MR_ROWS_ONE
static inline int tri_one_row(const tri_st *t, const mr_rband *rb)
{
    /* the band's last row first: always so with 1-row bands */
    return rb->format == MR_FMT_RGB565 &&
           (t->next_row >= rb->row_hi - 1 || t->next_row >= t->row1);
}

/* The frame row a one-row visit draws into: its colour row, its depth
 * row and the last pixel (width - 1). Made once per band by the walk of
 * 1-row bands (walk_one), per visit elsewhere (row1_t). Without a depth
 * buffer zrow is the colour row: no instance reads it then (a depth test
 * needs the buffer, tri_setup), but it is a valid pointer all the same. */
typedef struct row1b {
    uint8_t *crow;
    mr_z16_t *zrow;
    int32_t W1;
} row1b;

static MR_MAYBE_UNUSED inline row1b row1_of(const mr_rband *rb, int y)
{
    row1b b;
    uint32_t band_row = (uint32_t)(y - rb->y0);
    b.crow = rb->color + band_row * rb->pitch;
    b.zrow = rb->depth != 0 ? rb->depth + band_row * (uint32_t)rb->width
                            : (mr_z16_t *)(void *)b.crow;
    b.W1 = (int32_t)rb->width - 1;
    return b;
}

#if MR_LANES64
/* a 64-bit value cached as low and high words (tri_st zdy, zdx) */
static inline uint64_t lanes_of(const uint32_t w[2])
{
    return ((uint64_t)w[1] << 32) | w[0];
}

/* The one-row smooth RGB565 pixel loop, pixels x0..x1 (x0 <= x1) of the
 * colour row crow and depth row zrow: px565_zl on the z lanes y, x and
 * their steps dy, dx (zl_y, zl_x, zl_dy, zl_dx of the plane values at x0
 * and their x steps; the depth plane is set up for every triangle, so
 * its range holds without a depth test too). */
static inline __attribute__((always_inline)) void row1_px(uint8_t *crow, mr_z16_t *zrow,
                                                         int32_t x0, int32_t x1, uint64_t y,
                                                         uint64_t dy, uint64_t x, uint64_t dx,
                                                         const int ztest)
{
    /* one negative index for both rows: i runs from x0 - x1 - 1 to -1 */
    uint16_t *ce = (uint16_t *)(void *)crow + x1 + 1;
    mr_z16_t *ze = ztest ? zrow + x1 + 1 : zrow;
    intptr_t i = (intptr_t)x0 - x1 - 1;
    uint64_t my = ((uint64_t)0x1Fu << 43) | ((uint64_t)0x3Fu << 18);
    /* opaque to the optimizer: it keeps the index i (one add and the
     * branch per pixel) instead of a pointer and an end compare, and the
     * mask in a register */
    __asm__("" : "+r"(ce), "+r"(ze), "+r"(my));
    px565_zl(ce, ze, i, y, dy, x, dx, my, ztest);
}
#endif

/* t stepped from row y to y + 1: tri_step_one for a row whose values
 * the caller has loaded (lo, hi: the edge bounds before the clamp; z,
 * c0..c2, q0: the plane values at (lo, y)). The planes a mode does not
 * use are constant 0 (tri_setup: flat colours and the q of affine ones
 * have value and gradients 0), so they are not stepped. (tri_step_one
 * is not written as this on t's own values: GCC vectorizes that form,
 * +13 K instructions on 1-row bands.) */
static inline __attribute__((always_inline)) void row1_step(tri_st *t, int y, int32_t lo,
                                                           int32_t hi, uint32_t z, uint32_t c0,
                                                           uint32_t c1, uint32_t c2,
                                                           uint32_t q0, const int smooth,
                                                           const int persp)
{
    int32_t q = lo + t->L[0].sq, r = t->L[0].r - t->L[0].sr;
    z += t->stz;
    if (smooth) {
        c0 += t->stc[0];
        c1 += t->stc[1];
        c2 += t->stc[2];
    }
    if (persp)
        q0 += t->stq;
    if (r < 0) { /* ceil form: N = q D - r, 0 <= r < D */
        r += t->L[0].D;
        q++;
        z += t->gxz;
        if (smooth) {
            c0 += t->gxc[0];
            c1 += t->gxc[1];
            c2 += t->gxc[2];
        }
        if (persp)
            q0 += t->gxq;
    }
    t->L[0].q = q;
    t->L[0].r = r;
    t->zl = z;
    if (smooth) {
        t->cl[0] = c0;
        t->cl[1] = c1;
        t->cl[2] = c2;
    }
    if (persp)
        t->ql = q0;
    int32_t hq = hi + t->H[0].sq, hr = t->H[0].r + t->H[0].sr;
    if (hr >= t->H[0].D) {
        hr -= t->H[0].D;
        hq++;
    }
    t->H[0].q = hq;
    t->H[0].r = hr;
    t->next_row = (int16_t)(y + 1);
}

/* Draws the row y = t->next_row of t (RGB565) into rb and steps t to the
 * next row (none after the last row: the state is dead). The row is bw's
 * (the walk of a 1-row band, walk_one; t's lane steps made by
 * walk_miss), or with bw = 0 rb's row y. The same integers as tri_rows_t's loop for that
 * row: the row's switches applied to t first (tri_switch), the span from
 * the row's values. An affine row steps before its span, from the values
 * loaded for it (nothing of t is held across the pixel loop). */
static inline __attribute__((always_inline)) void row1_t(tri_st *t, const mr_rband *rb,
                                                        const row1b *bw, const int ztest,
                                                        const int smooth, const int persp)
{
    const int y = t->next_row;
    /* y == lsw or y == hsw: at most one of them is not -1 (tri_setup sets
     * one, tri_switch and tri_rows_t only clear them), so lsw & hsw is
     * that one or -1, and y >= 0 */
    if (y == (t->lsw & t->hsw))
        tri_switch(t, y);
    const int32_t lo = t->L[0].q;
    int32_t hi = t->H[0].q;
    const uint32_t z = t->zl;
    uint32_t c0s = 0, c1s = 0, c2s = 0, q0 = 0;
    if (smooth) {
        c0s = t->cl[0];
        c1s = t->cl[1];
        c2s = t->cl[2];
    }
    if (persp)
        q0 = t->ql;
    /* late: a perspective row steps after its span, out of line
     * (tri_step_one): its divisions leave no registers for the step's
     * values (measured) */
    const int late = persp;
    if (!late && y < t->row1) /* else done: the state is dead */
        row1_step(t, y, lo, hi, z, c0s, c1s, c2s, q0, smooth, persp);
    /* the row: the walk's (bw), or made here from rb (after the switch
     * and the step: nothing of it is held across their code) */
    row1b bl;
    const row1b *b = bw;
    if (bw == 0) { /* a constant in every instance */
        const uint32_t band_row = (uint32_t)(y - rb->y0);
        bl.crow = rb->color + band_row * rb->pitch;
        /* ztest: a depth buffer (tri_setup) */
        bl.zrow = ztest ? rb->depth + band_row * (uint32_t)rb->width : 0;
        bl.W1 = (int32_t)rb->width - 1;
        b = &bl;
    }
    /* no lo < 0 clamp (tri_rows_t): a non-empty span has x >= 0 */
    if (hi > b->W1)
        hi = b->W1;
    if (lo > hi) {
        if (late && y < t->row1)
            tri_step_one(t);
        return;
    }
    uint8_t *const crow = b->crow;
    mr_z16_t *const zrow = ztest ? b->zrow : 0;
#if !MR_LANES64
    const uint32_t gxz = t->gxz; /* (Armv6-M: read here, measured) */
#endif
    if (!persp) {
#if MR_LANES64
        const uint32_t gxz = t->gxz;
#endif
        if (smooth) {
#if MR_LANES64
            const uint64_t dy = bw != 0 ? lanes_of(t->zdy) : zl_dy(gxz, t->gxc[0], t->gxc[1]);
            row1_px(crow, zrow, lo, hi, zl_y(z, c0s, c1s), dy, zl_x(z, c2s),
                    bw != 0 ? lanes_of(t->zdx) : zl_dx(gxz, t->gxc[2], dy), ztest);
#else
            span_px(MR_FMT_RGB565, ztest, 1, crow, zrow, lo, hi, z, gxz, c0s, c1s, c2s,
                    t->gxc[0], t->gxc[1], t->gxc[2], 0, y);
#endif
        } else {
            span_px(MR_FMT_RGB565, ztest, 0, crow, zrow, lo, hi, z, gxz, (uint32_t)t->pr,
                    (uint32_t)t->pg, (uint32_t)t->pb, 0, 0, 0, 0, y);
        }
        if (late && y < t->row1)
            tri_step_one(t);
        return;
    }
    /* tri_rows_t's perspective span, for this row */
#if MR_LANES64
    /* t's row values read where they are used (t is not changed before
     * the span: late), after an empty asm with a memory clobber (no
     * instruction; the compiler cannot reuse the loads above): read
     * above, they were kept in stack copies, a store each, across the
     * bound and the divisions (through tri_opaque instead: +11 K on 1-row
     * bands) */
#define MR_ROW1_RELOAD()                                                      \
    do {                                                                      \
        __asm__("" ::: "memory");                                             \
        c0s = t->cl[0];                                                       \
        c1s = t->cl[1];                                                       \
        c2s = t->cl[2];                                                       \
        q0 = t->ql;                                                           \
    } while (0)
    MR_ROW1_RELOAD();
#endif
    int32_t q = (int32_t)q0;
    if (q < 1) q = 1;
    int32_t c0, c1, c2;
    PERSP_RGB(c0, c1, c2, q, c0s, c1s, c2s);
    int32_t dr = 0, dg = 0, db = 0;
    if (hi - lo < MR_PERSP_SEGMENT_PX) {
        int32_t n = hi - lo;
        if (n > 0) {
#if MR_LANES64
            MR_ROW1_RELOAD(); /* again after the divisions */
#endif
            const uint32_t gxq = t->gxq;
            const uint32_t gxc0 = t->gxc[0], gxc1 = t->gxc[1], gxc2 = t->gxc[2];
            int32_t e0, e1, e2;
            PERSP_END((uint32_t)n, n, q0, c0s, c1s, c2s);
        }
#if MR_LANES64
        const uint32_t gxz = t->gxz; /* read here: not held across the divisions */
        const uint64_t dy = zl_dy(gxz, (uint32_t)dr, (uint32_t)dg);
        row1_px(crow, zrow, lo, hi, zl_y(z, (uint32_t)c0, (uint32_t)c1), dy,
                zl_x(z, (uint32_t)c2), zl_dx(gxz, (uint32_t)db, dy), ztest);
#else
        span_px(MR_FMT_RGB565, ztest, 1, crow, zrow, lo, hi, z, gxz, (uint32_t)c0,
                (uint32_t)c1, (uint32_t)c2, (uint32_t)dr, (uint32_t)dg, (uint32_t)db, 0, y);
#endif
        if (y < t->row1)
            tri_step_one(t);
        return;
    }
#if MR_LANES64
    MR_ROW1_RELOAD(); /* again for the segments */
    const uint32_t gxz = t->gxz;
#endif
    const uint32_t gxq = t->gxq;
    const uint32_t gxc0 = t->gxc[0], gxc1 = t->gxc[1], gxc2 = t->gxc[2];
    uint32_t zs = z;
    for (int32_t x = lo;;) {
        int32_t xe = x + MR_PERSP_SEGMENT_PX;
        int last = xe > hi;
        if (last)
            xe = hi;
        int32_t n = xe - x;
        int32_t e0, e1, e2;
        PERSP_END((uint32_t)(xe - lo), n, q0, c0s, c1s, c2s);
        span_px(MR_FMT_RGB565, ztest, 1, crow, zrow, x, last ? xe : xe - 1, zs, gxz,
                (uint32_t)c0, (uint32_t)c1, (uint32_t)c2, (uint32_t)dr, (uint32_t)dg,
                (uint32_t)db, 0, y);
        if (last)
            break;
        zs += gxz * (uint32_t)n;
        c0 = e0;
        c1 = e1;
        c2 = e2;
        x = xe;
    }
    if (y < t->row1)
        tri_step_one(t);
}

/* one function per mode (4 persp + 2 ztest + smooth; persp implies
 * smooth: modes 4 and 6 do not occur, they take mode 0's), each saving
 * only the registers its instance uses (walk_one inlines its own) */
typedef void (*row1_fn)(tri_st *t, const mr_rband *rb);
#define MR_ROW1(m, zt, sm, pe)                                                \
    static void tri_row1_##m(tri_st *t, const mr_rband *rb)                   \
    {                                                                         \
        row1_t(t, rb, 0, zt, sm, pe);                                         \
    }
MR_ROW1(0, 0, 0, 0)
MR_ROW1(1, 0, 1, 0)
MR_ROW1(2, 1, 0, 0)
MR_ROW1(3, 1, 1, 0)
MR_ROW1(5, 0, 1, 1)
MR_ROW1(7, 1, 1, 1)
#undef MR_ROW1
static const row1_fn mr_row1[8] = {tri_row1_0, tri_row1_1, tri_row1_2, tri_row1_3,
                                   tri_row1_0, tri_row1_5, tri_row1_0, tri_row1_7};

static inline __attribute__((always_inline)) void tri_rows_one(tri_st *t, const mr_rband *rb)
{
    mr_row1[t->mode & 7u](t, rb);
}
#endif

/* MR_ROWS_SPLIT (Armv6-M, MR_ASM_T1 with MR_ROWS_FULL): the visits of
 * depth-tested RGB565 triangles (modes 2, 3, 7: the Thumb-1 rows
 * functions) in tri_rows itself, the other instances in tri_rows_c out of
 * line: these visits do not pay the C loops' frame and register saves. */
#define MR_ROWS_SPLIT (MR_ASM_T1 && MR_ROWS_FULL && (MR_CFG_FORMATS & MR_FMTBIT_RGB565))

/* Rows of a visit (with MR_ROWS_ONE: one not drawing a single RGB565
 * row, tri_one_row; with MR_ROWS_SPLIT: one not of modes 2, 3, 7 in
 * RGB565). */
#if MR_ROWS_SPLIT
static __attribute__((noinline)) void tri_rows_c(tri_st *t, const mr_rband *rb)
#else
static void tri_rows(tri_st *t, const mr_rband *rb)
#endif
{
#if MR_CFG_FORMATS & MR_FMTBIT_RGB565
#if MR_ROWS_FULL
    if (rb->format == MR_FMT_RGB565) {
        switch (t->mode) {
#if !MR_ROWS_SPLIT
        case 7: tri_rows_t(t, rb, MR_FMT_RGB565, 1, 1, 1, 0); break;
#endif
        case 5: tri_rows_t(t, rb, MR_FMT_RGB565, 0, 1, 1, 0); break;
#if !MR_ROWS_SPLIT
        case 3: tri_rows_t(t, rb, MR_FMT_RGB565, 1, 1, 0, 0); break;
        case 2: tri_rows_t(t, rb, MR_FMT_RGB565, 1, 0, 0, 0); break;
#endif
        case 1: tri_rows_t(t, rb, MR_FMT_RGB565, 0, 1, 0, 0); break;
        default: tri_rows_t(t, rb, MR_FMT_RGB565, 0, 0, 0, 0); break;
        }
        return;
    }
#else
    if (rb->format == MR_FMT_RGB565 && (t->mode & 2)) {
        if (t->mode & 4u)
            MR_ROWS_565(t, rb, 1, 1, 1);
        else if (t->mode & 1u)
            MR_ROWS_565(t, rb, 1, 1, 0);
        else
            MR_ROWS_565(t, rb, 1, 0, 0);
        return;
    }
#endif
#endif
    span_fn fn = mr_spans[rb->format][t->mode & 3u];
    if (t->mode & 4u)
        tri_rows_t(t, rb, -1, 0, 1, 1, fn);
    else
        tri_rows_t(t, rb, -1, 0, t->mode & 1u, 0, fn);
}

#if MR_ROWS_SPLIT
static void tri_rows(tri_st *t, const mr_rband *rb)
{
    if (rb->format == MR_FMT_RGB565 && (t->mode & 2u)) {
        if (t->mode & 4u)
            tri_rows_t(t, rb, MR_FMT_RGB565, 1, 1, 1, 0);
        else if (t->mode & 1u)
            tri_rows_t(t, rb, MR_FMT_RGB565, 1, 1, 0, 0);
        else
            tri_rows_t(t, rb, MR_FMT_RGB565, 1, 0, 0, 0);
        return;
    }
    tri_rows_c(t, rb);
}
#endif

/* Rows of a visit. */
static inline __attribute__((always_inline)) void tri_visit_rows(tri_st *t,
                                                                 const mr_rband *rb)
{
#if MR_ROWS_ONE
    if (tri_one_row(t, rb)) {
        tri_rows_one(t, rb);
        return;
    }
#endif
    tri_rows(t, rb);
}

uint32_t mr_raster_tcache_entry_bytes(void)
{
    return (uint32_t)sizeof(tri_st);
}

void mr_raster_tcache_reset(mr_tcache *tc)
{
    tri_st *e = (tri_st *)tc->mem, *const end = e + tc->n;
    if (tc->n >= 4u) /* n: 0 or a power of two */
        for (; e != end; e += 4) {
            e[0].tag = MR_TAG_NONE;
            e[1].tag = MR_TAG_NONE;
            e[2].tag = MR_TAG_NONE;
            e[3].tag = MR_TAG_NONE;
        }
    for (; e != end; e++)
        e->tag = MR_TAG_NONE;
    tc->stored = 0;
}

/* A cached visit of t set up (or kept) for this band: draws its rows;
 * the entry is freed when the triangle ends here (the visit draws up to
 * row min(row1, row_hi - 1), tri_rows_t). */
static inline __attribute__((always_inline)) void tri_visit_cached(tri_st *t,
                                                                   const mr_rband *rb)
{
    if (t->row1 < rb->row_hi)
        t->tag = MR_TAG_NONE; /* done */
    tri_visit_rows(t, rb);
}

/* Sets t up for this band with cache tag `tag` (MR_TAG_NONE: none) and
 * visits it (evicting the slot's triangle, which is then set up afresh
 * when it comes back: the same pixels either way). The one copy of the
 * setup; it ends in its own tail-called visit. */
static __attribute__((noinline)) void tri_setup_visit(const mr_rband *rb, tri_st *t,
                                                      uint32_t tag, const mr_bvert *a,
                                                      const mr_bvert *b, const mr_bvert *c)
{
    t->tag = MR_TAG_NONE;
    if (!tri_setup_t(t, rb, a, b, c, 0))
        return;
    t->tag = tag;
    tri_visit_cached(t, rb);
}

void mr_raster_tri(const mr_rband *rb, const mr_bvert *a, const mr_bvert *b,
                   const mr_bvert *c)
{
    tri_st t;
    tri_setup_visit(rb, &t, MR_TAG_NONE, a, b, c);
}

/* Without a cache (out of line: its tri_st stays off the cached path's
 * stack frame). */
static __attribute__((noinline)) void tri_uncached(const mr_rband *rb, const mr_bvert *bv,
                                                   const mr_bprim *p)
{
    mr_raster_tri(rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2]);
}

void mr_raster_tri_cached(const mr_rband *rb, mr_tcache *tc, uint32_t id,
                          const mr_bvert *bv, const mr_bprim *p)
{
    if (tc->n == 0) {
        tri_uncached(rb, bv, p);
        return;
    }
    tri_st *t = (tri_st *)tc->mem + (id & (tc->n - 1u)); /* n: a power of two */
    if (t->tag != id || t->next_row != rb->row_lo || t->rflags != rb->flags) {
        tri_setup_visit(rb, t, id, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1],
                        bv + p->v[2]);
        return;
    }
    tri_visit_cached(t, rb);
}

/* The carry cache (mr_frame.c carry_tri): entry t of triangle id, its
 * tag id + (link << 16). mr_raster_tri_carry visits a hit (the tag's id;
 * set up in an earlier band of the pass, it continues at row_lo with the
 * band's flags: the checks of mr_raster_tri_cached, else it is set up
 * afresh), mr_raster_tri_into sets t up for the band (tag id +
 * (MR_CARRY_END << 16)) and visits it. Both return 1 when t continues
 * below the band (its tag kept), else 0 (freed). */
uint32_t mr_raster_tri_carry(const mr_rband *rb, void *slot, const mr_bvert *bv,
                             const mr_bprim *p)
{
    tri_st *t = (tri_st *)slot;
    if (t->next_row != rb->row_lo || t->rflags != rb->flags) {
        tri_setup_visit(rb, t, t->tag | (MR_CARRY_END << 16), bv + (p->v[0] & MR_BV_MASK),
                        bv + p->v[1], bv + p->v[2]);
        return t->tag != MR_TAG_NONE;
    }
    tri_visit_cached(t, rb);
    return t->tag != MR_TAG_NONE;
}

uint32_t mr_raster_tri_into(const mr_rband *rb, void *slot, uint32_t id, const mr_bvert *bv,
                            const mr_bprim *p)
{
    tri_st *t = (tri_st *)slot;
    tri_setup_visit(rb, t, id | (MR_CARRY_END << 16), bv + (p->v[0] & MR_BV_MASK),
                    bv + p->v[1], bv + p->v[2]);
    return t->tag != MR_TAG_NONE;
}

/* mr_frame.c reads and writes the tag as the entry's first word */
typedef char mr_carry_tag_first[offsetof(tri_st, tag) == 0 ? 1 : -1];

/* A carry cache entry: tri_st without the walk's lane steps at its end
 * (only mr_raster_walk's entries make or read them, walk_lanes and
 * row1_t with a walk row; the carry cache's passes have no walk, which
 * needs the primitive lists), whole words. */
#if MR_ROWS_ONE && MR_LANES64
typedef char mr_lanes_last[offsetof(tri_st, zdx) + sizeof(((tri_st *)0)->zdx) == sizeof(tri_st) &&
                                   offsetof(tri_st, zdx) ==
                                       offsetof(tri_st, zdy) + sizeof(((tri_st *)0)->zdy) &&
                                   offsetof(tri_st, zdy) % 4u == 0
                               ? 1
                               : -1];
#define MR_CARRY_ENTRY offsetof(tri_st, zdy)
#else
#define MR_CARRY_ENTRY sizeof(tri_st)
#endif

uint32_t mr_raster_carry_entry_bytes(void)
{
    return (uint32_t)MR_CARRY_ENTRY;
}

/* An entry of mr_raster_walk that is not a cache hit: 0 finished (its
 * row bytes miss the band and every later one: dropped), else 1 (kept):
 * a state record sets the flags, a triangle is set up and visited (as
 * mr_raster_tri_cached's miss), a line, a point or a Phong triangle
 * drawn (as mr_frame.c's draw_prim). Out of line: a few per band. */
#if MR_ROWS_ONE && MR_LANES64
/* the lane steps of the walk's hits (row1_t) of an entry set up by the
 * walk: every cached entry of a pass with the walk was set up there (the
 * walk draws all of its triangles) */
static inline void walk_lanes(tri_st *t)
{
    const uint64_t dy = zl_dy(t->gxz, t->gxc[0], t->gxc[1]);
    const uint64_t dx = zl_dx(t->gxz, t->gxc[2], dy);
    t->zdy[0] = (uint32_t)dy;
    t->zdy[1] = (uint32_t)(dy >> 32);
    t->zdx[0] = (uint32_t)dx;
    t->zdx[1] = (uint32_t)(dx >> 32);
}
#endif

/* walk_miss (one_row = 0) and walk_one's miss (one_row = 1; 64-bit
 * hosts): as walk_miss, but a triangle that tri_setup sets up is not
 * visited here: 2 is returned with t set up at the band's row (tri_setup
 * starts at row_lo, the band's only row), tagged and its lane steps
 * made, and walk_one draws the row as a hit's: the same integers as
 * tri_setup_visit's visit (tri_visit_cached there draws the one row by
 * the same row1_t; an entry that ends in the band is freed as a hit's
 * is, and leaves the list now instead of in the next band: no later
 * band touches it). */
static inline __attribute__((always_inline)) int walk_miss_t(mr_rband *rb, tri_st *t,
                                                            const mr_walk *w, uint32_t id,
                                                            const int one_row)
{
    if (w->rows[2u * id + 1u] < w->blo)
        return 0; /* finished: no later band of the pass touches it */
    /* the bin's layout (mr_bin.c): record id at bend - (id + 1) records */
    const mr_bprim *p =
        (const mr_bprim *)(const void *)(w->bend - (id + 1u) * MR_BIN_PRIM_BYTES);
    const unsigned kind = (unsigned)(p->v[0] >> MR_BK_SHIFT);
    const mr_bvert *bv = w->bv;
    if (kind == MR_BK_TRI) {
#if MR_CFG_PHONG
        if (rb->flags & MR_RF_PHONG) { /* mr_phong.c: per-fragment lighting */
            mr_phong_tri(w->ctx, rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2]);
            return 1;
        }
#endif
#if MR_ROWS_ONE && MR_LANES64
        if (one_row) { /* tri_setup_visit without its visit */
            t->tag = MR_TAG_NONE;
            if (!tri_setup_t(t, rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2],
                             1))
                return 1;
            t->tag = id;
            walk_lanes(t);
            return 2;
        }
#else
        (void)one_row;
#endif
        tri_setup_visit(rb, t, id, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1],
                        bv + p->v[2]);
#if MR_ROWS_ONE && MR_LANES64
        if (t->tag != MR_TAG_NONE)
            walk_lanes(t);
#endif
    } else if (kind == MR_BK_STATE) {
        rb->flags = (uint32_t)p->v[1] | ((uint32_t)p->v[2] << 16);
    } else if (kind == MR_BK_LINE) {
        mr_line_draw(rb, w->ctx, p);
    } else {
        mr_line_point(rb, bv + (p->v[0] & MR_BV_MASK));
    }
    return 1;
}

static __attribute__((noinline)) int walk_miss(mr_rband *rb, tri_st *t, const mr_walk *w,
                                               uint32_t id)
{
    return walk_miss_t(rb, t, w, id, 0);
}

#if MR_ROWS_ONE && MR_LANES64
static __attribute__((noinline)) int walk_miss_one(mr_rband *rb, tri_st *t, const mr_walk *w,
                                                   uint32_t id)
{
    return walk_miss_t(rb, t, w, id, 1);
}
#endif

/* A hit needs only the tag: in mr_raster_walk a tagged entry was set up
 * in this pass (mr_raster_tcache_reset per pass) with the flags of its
 * place in the bin, the ones the walk has in rb->flags there (the list
 * holds every state record of the pass, in bin order), and it was
 * visited in every band since (the list holds it while its rows meet the
 * band, the bands go down: mr_frame.c resets the cache when they do
 * not), so it continues at row_lo: the checks of mr_raster_tri_cached
 * hold. It has rows left (a done entry is freed); when it ends in this
 * band it leaves the list now (no later band of the pass touches it). */
#if MR_ROWS_ONE
/* mr_raster_walk in a 1-row RGB565 band: every hit draws one row
 * (tri_one_row), its instance inlined, with the row made once. */
static __attribute__((noinline)) void walk_one(mr_rband *rb, mr_tcache *tc, mr_walk *w)
{
    const uint16_t *pq = w->L, *const pe = w->L + w->ln;
    uint16_t *pk = w->L;
    tri_st *const mem = (tri_st *)tc->mem;
    const uint32_t mask = tc->n - 1u; /* n: a power of two */
    const int y = rb->row_lo;
#if MR_LANES64
    const row1b b = row1_of(rb, y);
#endif
    for (; pq != pe; pq++) {
        const uint32_t id = *pq;
        tri_st *const t = mem + (id & mask);
        /* the entry's place if it is kept (pk <= pq: L[pk] was read) */
        *pk = (uint16_t)id;
        if (t->tag != id) {
#if MR_LANES64
            /* a state record here (one per band and state change): as
             * walk_miss, which finds it never finished (row bytes 0 and
             * 255, index_groups) and sets the flags */
            const mr_bprim *const sp =
                (const mr_bprim *)(const void *)(w->bend - (id + 1u) * MR_BIN_PRIM_BYTES);
            if ((unsigned)(sp->v[0] >> MR_BK_SHIFT) == MR_BK_STATE) {
                rb->flags = (uint32_t)sp->v[1] | ((uint32_t)sp->v[2] << 16);
                pk++;
                continue;
            }
            const int m = walk_miss_one(rb, t, w, id);
            if (m != 2) { /* else set up at row y: drawn below */
                if (m)
                    pk++;
                continue;
            }
#else
            if (walk_miss(rb, t, w, id))
                pk++;
            continue;
#endif
        }
        MR_ASSERT(t->next_row == y && t->rflags == rb->flags);
        /* kept unless it ends here */
        if (t->row1 == y)
            t->tag = MR_TAG_NONE;
        else
            pk++;
#if MR_LANES64
        /* the usual modes first, a compare each: smooth depth-tested (3),
         * perspective (7), flat (2) (the table jump was 6 instructions
         * for every mode); 4 and 6 do not occur, mode 0's instance */
        const unsigned mode = t->mode;
        if (mode == 3)
            row1_t(t, rb, &b, 1, 1, 0);
        else if (mode == 7)
            row1_t(t, rb, &b, 1, 1, 1);
        else if (mode == 2)
            row1_t(t, rb, &b, 1, 0, 0);
        else if (mode == 5)
            row1_t(t, rb, &b, 0, 1, 1);
        else if (mode == 1)
            row1_t(t, rb, &b, 0, 1, 0);
        else
            row1_t(t, rb, &b, 0, 0, 0);
#else
        /* 32-bit registers: the instances' own functions (measured) */
        mr_row1[t->mode & 7u](t, rb);
#endif
    }
    w->kept = (unsigned)(pk - w->L);
}
#endif

/* mr_raster_walk of the other bands. On 64-bit hosts out of line:
 * mr_raster_walk is then only the dispatch, without a stack frame, and
 * tail-calls walk_one or this (1-row bands: ~29 -> ~12 instructions per
 * band, measured); elsewhere mr_raster_walk's own body as before. */
#if MR_LANES64
#define MR_WALK_SPLIT 1
static __attribute__((noinline)) void walk_rows(mr_rband *rb, mr_tcache *tc, mr_walk *w)
#else
#define MR_WALK_SPLIT 0
void mr_raster_walk(mr_rband *rb, mr_tcache *tc, mr_walk *w)
#endif
{
#if MR_ROWS_ONE && !MR_WALK_SPLIT
    if (rb->format == MR_FMT_RGB565 && rb->row_hi == rb->row_lo + 1) {
        walk_one(rb, tc, w);
        return;
    }
#endif
    uint16_t *const L = w->L;
    const unsigned ln = w->ln;
    unsigned k = 0;
    tri_st *const mem = (tri_st *)tc->mem;
    const uint32_t mask = tc->n - 1u; /* n: a power of two */
    for (unsigned q = 0; q < ln; q++) {
        const uint32_t id = L[q];
        tri_st *const t = mem + (id & mask);
        if (t->tag != id) {
            if (walk_miss(rb, t, w, id))
                L[k++] = (uint16_t)id;
            continue;
        }
        MR_ASSERT(t->next_row == rb->row_lo && t->rflags == rb->flags);
        if (t->row1 < rb->row_hi)
            t->tag = MR_TAG_NONE;
        else
            L[k++] = (uint16_t)id;
        tri_visit_rows(t, rb);
    }
    w->kept = k;
}

#if MR_WALK_SPLIT
void mr_raster_walk(mr_rband *rb, mr_tcache *tc, mr_walk *w)
{
#if MR_ROWS_ONE
    if (rb->format == MR_FMT_RGB565 && rb->row_hi == rb->row_lo + 1) {
        walk_one(rb, tc, w);
        return;
    }
#endif
    walk_rows(rb, tc, w);
}
#endif
