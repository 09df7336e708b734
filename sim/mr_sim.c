/*
 * mr_sim.c - host frame driver for the core (see mr_sim.h).
 */
#include "mr_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const fmt_names[MR_FMT_COUNT] = {
    [MR_FMT_RGB565] = "rgb565", [MR_FMT_RGB565_BE] = "rgb565be",
    [MR_FMT_RGB888] = "rgb888", [MR_FMT_RGB332] = "rgb332",
    [MR_FMT_GRAY4] = "gray4",   [MR_FMT_MONO1] = "mono1"};

int mr_sim_format_from_name(const char *name)
{
    for (int i = 0; i < MR_FMT_COUNT; i++)
        if (strcmp(name, fmt_names[i]) == 0)
            return i;
    return -1;
}

const char *mr_sim_format_name(int format)
{
    return format >= 0 && format < MR_FMT_COUNT ? fmt_names[format] : "?";
}

void mr_sim_opts_default(mr_sim_opts *o)
{
    memset(o, 0, sizeof *o);
    o->format = MR_FMT_RGB888;
    o->bin_prims = MR_SIM_BIN_DEFAULT;
    o->color_count = 1;
}

void mr_sim_close(mr_sim *s)
{
    free(s->ctx);
    free(s->color[0]);
    free(s->color[1]);
    free(s->depth);
    free(s->bin);
    free(s->aa_scratch);
    free(s->rgb);
    free(s->row_seen);
    memset(s, 0, sizeof *s);
}

int mr_sim_open(mr_sim *s, const mr_scene *sc, const mr_sim_opts *o, char *err,
                size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->sc = sc;
    s->opt = *o;
    if (s->opt.bin_prims == 0)
        s->opt.bin_prims = MR_SIM_BIN_DEFAULT;
    if (s->opt.color_count != 2)
        s->opt.color_count = 1;
    s->w = sc->width;
    s->h = sc->height;
    int rows = s->opt.band_rows;
    if (rows <= 0 || rows > s->h)
        rows = s->h;
    int f = s->opt.format;
    if (f < 0 || f >= MR_FMT_COUNT) {
        snprintf(err, errlen, "%s: bad pixel format %d", sc->path, f);
        return -1;
    }
    uint32_t cbytes = MR_BAND_COLOR_BYTES(f, s->w, rows);
    uint32_t dbytes = MR_BAND_DEPTH_BYTES(s->w, rows);
    uint32_t bbytes = s->opt.bin_bytes ? s->opt.bin_bytes : MR_SIM_BIN_BYTES(s->opt.bin_prims);
    s->ctx = calloc(1, sizeof *s->ctx);
    for (int i = 0; i < s->opt.color_count; i++)
        s->color[i] = calloc(1, cbytes);
    s->depth = calloc(1, dbytes);
    s->bin = calloc(1, bbytes); /* malloc alignment >= 4 */
    s->rgb = calloc((size_t)s->w * (size_t)s->h, 3);
    s->row_seen = calloc((size_t)s->h, 1);
    if (!s->ctx || !s->color[0] || (s->opt.color_count == 2 && !s->color[1]) ||
        !s->depth || !s->bin || !s->rgb || !s->row_seen) {
        snprintf(err, errlen, "%s: out of memory", sc->path);
        mr_sim_close(s);
        return -1;
    }
    mr_target *t = &s->tgt;
    t->width_px = (uint16_t)s->w;
    t->height_px = (uint16_t)s->h;
    t->band_rows = (uint16_t)rows;
    t->format = (uint8_t)f;
    t->color_count = (uint8_t)s->opt.color_count;
    t->color[0] = s->color[0];
    t->color[1] = s->color[1];
    t->color_bytes = cbytes;
    t->depth = s->depth;
    t->depth_bytes = dbytes;
    t->bin = s->bin;
    t->bin_bytes = bbytes;
    int r = mr_init(s->ctx, t);
    if (r != MR_OK) {
        snprintf(err, errlen, "%s: mr_init failed: %s", sc->path, mr_strerror(r));
        mr_sim_close(s);
        return -1;
    }
    if (s->opt.aa > 1) {
#if MR_CFG_AA
        int arows = s->opt.aa_rows > 0 && s->opt.aa_rows < rows ? s->opt.aa_rows : rows;
        uint32_t abytes = MR_AA_SCRATCH_BYTES(s->w, arows);
        s->aa_scratch = malloc(abytes); /* malloc alignment >= 4 */
        r = s->aa_scratch ? mr_set_aa(s->ctx, s->opt.aa, s->aa_scratch, abytes)
                          : MR_E_BUFFER_SMALL;
        if (r != MR_OK) {
            snprintf(err, errlen, "%s: mr_set_aa(%d) failed: %s", sc->path, s->opt.aa,
                     s->aa_scratch ? mr_strerror(r) : "out of memory");
            mr_sim_close(s);
            return -1;
        }
#else
        snprintf(err, errlen, "%s: antialiasing needs a core built with MR_CFG_AA=1",
                 sc->path);
        mr_sim_close(s);
        return -1;
#endif
    }
    return 0;
}

static int sim_flush(void *user, const mr_band *b)
{
    mr_sim *s = user;
    if (!b || !b->pixels || b->x + (uint32_t)b->width_px > (uint32_t)s->w ||
        b->y + (uint32_t)b->height_px > (uint32_t)s->h || b->format != s->tgt.format ||
        b->pitch_bytes < MR_FMT_ROW_BYTES(b->format, b->width_px)) {
        if (!s->band_error)
            snprintf(s->band_msg, sizeof s->band_msg,
                     "the core handed out a bad band (x %u y %u %ux%u pitch %u format %u)",
                     b ? b->x : 0, b ? b->y : 0, b ? b->width_px : 0, b ? b->height_px : 0,
                     b ? (unsigned)b->pitch_bytes : 0, b ? b->format : 0);
        s->band_error = 1;
        return -1;
    }
    for (uint32_t r = 0; r < b->height_px; r++) {
        const uint8_t *row = (const uint8_t *)b->pixels + (size_t)r * b->pitch_bytes;
        uint8_t *dst = s->rgb + (((size_t)(b->y + r) * (size_t)s->w) + b->x) * 3;
        for (int x = 0; x < b->width_px; x++)
            mr_format_unpack(b->format, row, x, dst + (size_t)x * 3);
        if (b->x == 0 && b->width_px == s->w)
            s->row_seen[b->y + r]++;
    }
    if (s->opt.band_hook)
        return s->opt.band_hook(s->opt.hook_user, b);
    return 0;
}

static void sim_wait(void *user, int buffer_index)
{
    mr_sim *s = user;
    if (s->opt.wait_hook)
        s->opt.wait_hook(s->opt.hook_user, buffer_index);
}

int mr_sim_frame(mr_sim *s, char *err, size_t errlen)
{
    memset(s->row_seen, 0, (size_t)s->h);
    memset(&s->run, 0, sizeof s->run);
    s->run.sc = s->sc;
    s->run.fast = s->opt.fast;
    s->band_error = 0;
    mr_scene_frame_setup(s->ctx, s->sc);
    int r = mr_render_frame(s->ctx, mr_scene_draw, &s->run, sim_flush, sim_wait, s);
    if (s->band_error) {
        snprintf(err, errlen, "%s: %s", s->sc->path, s->band_msg);
        return -1;
    }
    if (r != MR_OK) {
        snprintf(err, errlen, "%s: mr_render_frame failed: %s", s->sc->path, mr_strerror(r));
        return -1;
    }
    if (s->run.err != MR_OK) {
        if (s->run.err_line)
            snprintf(err, errlen, "%s:%lu: the core rejected this call: %s", s->sc->path,
                     (unsigned long)s->run.err_line, mr_strerror(s->run.err));
        else
            snprintf(err, errlen, "%s: the core rejected the state reset: %s", s->sc->path,
                     mr_strerror(s->run.err));
        return -1;
    }
    for (int y = 0; y < s->h; y++) {
        if (s->row_seen[y] != 1) {
            snprintf(err, errlen, "%s: frame row %d was delivered %d times (expected once)",
                     s->sc->path, y, s->row_seen[y]);
            return -1;
        }
    }
    return 0;
}
