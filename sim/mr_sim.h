/*
 * mr_sim.h - renders a parsed scene with the microraster core on the host:
 * allocates the target (band colour and depth buffers from the MR_BAND_*
 * macros, the bin from MR_BIN_BYTES), runs frames with the scene replay as
 * the draw callback and assembles the bands the flush callback receives into
 * one RGB888 frame (expanded with mr_format_unpack). Used by mr-render and
 * by the conformance test.
 */
#ifndef MR_SIM_H
#define MR_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "microraster.h"
#include "mr_scene.h"
#include "mr_scene_core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* --bin PRIMS: the bin holds PRIMS primitives averaging two new vertices
 * each, MR_BIN_BYTES(2 * PRIMS, PRIMS) bytes (vertices and primitives share
 * one pool, so more primitives fit when they share vertices). */
#define MR_SIM_BIN_DEFAULT 65536u
#define MR_SIM_BIN_MIN 16u
#define MR_SIM_BIN_MAX (1u << 24)
#define MR_SIM_BIN_BYTES(prims) MR_BIN_BYTES(2u * (prims), (prims))

typedef struct mr_sim_opts {
    int format;          /* enum mr_format (mr_sim_opts_default: RGB888) */
    int band_rows;       /* 0 or >= height: the whole frame in one band */
    uint32_t bin_prims;  /* 0: MR_SIM_BIN_DEFAULT */
    uint32_t bin_bytes;  /* --bin-bytes: the bin's size in bytes; 0: from bin_prims */
    int fast;            /* mr_hint_perspective(MR_FASTEST) */
    int color_count;     /* 1 or 2 colour buffers (ping-pong); 0 = 1 */
    int aa;              /* mr_set_aa samples: 0 off, 4 (needs MR_CFG_AA) */
    int aa_rows;         /* pixel rows of AA scratch; 0 = the band height */
    /* Board hook: when set, every band is also handed to this callback
     * after it has been copied into the frame (a board/panel model for
     * --board NAME); its return value is the flush result. */
    mr_flush_fn band_hook;
    mr_wait_fn wait_hook;
    void *hook_user;
} mr_sim_opts;

void mr_sim_opts_default(mr_sim_opts *o);

typedef struct mr_sim {
    const mr_scene *sc;
    mr_sim_opts opt;
    mr_ctx *ctx;
    mr_target tgt;
    void *color[2];
    mr_z16_t *depth;
    void *bin;
    void *aa_scratch;    /* opt.aa: MR_AA_SCRATCH_BYTES(w, aa_rows) */
    int w, h;
    uint8_t *rgb;        /* the last frame, w * h * 3, row 0 = top */
    uint8_t *row_seen;   /* per frame row: delivered by a band */
    mr_scene_run run;
    int band_error;      /* a band descriptor made no sense */
    char band_msg[160];
} mr_sim;

/* Allocates everything and calls mr_init. Returns 0, or -1 with a message. */
int mr_sim_open(mr_sim *s, const mr_scene *sc, const mr_sim_opts *o, char *err,
                size_t errlen);
/* Renders one frame into s->rgb. Returns 0, or -1 with a message
 * ("SCENE:LINE: ..." when the core flagged a scene call). */
int mr_sim_frame(mr_sim *s, char *err, size_t errlen);
void mr_sim_close(mr_sim *s);

/* Format names: "rgb888", "rgb565", "rgb565be", "rgb332", "gray4", "mono1".
 * Returns the enum mr_format, or -1. */
int mr_sim_format_from_name(const char *name);
const char *mr_sim_format_name(int format);

#ifdef __cplusplus
}
#endif
#endif /* MR_SIM_H */
