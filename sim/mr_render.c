/*
 * mr-render - renders a scene file with the microraster core into a PPM.
 *
 *   mr-render SCENE -o OUT.ppm|OUT.png [--format F] [--band ROWS] [--bin PRIMS | --bin-bytes N]
 *             [--repeat N] [--fast] [--aa] [--stats] [--frames N --spin DEG]
 *             [--progress | -q] [--help]
 *
 * Exit status: 0 on success; 2 for a bad command line or a bad scene file
 * (the message is "FILE:LINE: message"); 1 when rendering or writing fails.
 * The output file is written (atomically) only on success.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "microraster.h"
#include "mr_board.h"
#include "mr_png.h"
#include "mr_ppm.h"
#include "mr_scene.h"
#include "mr_sim.h"

static const char usage_text[] =
    "usage: mr-render SCENE -o OUT.ppm [options]\n"
    "Renders a scene file (../shared/spec/scene-format.md) with the microraster\n"
    "core and writes an 8-bit RGB PPM (P6), or a PNG when OUT ends in .png.\n"
    "\n"
    "options:\n"
    "  -o, --output OUT.ppm  output file (required; written only on success);\n"
    "                        OUT.png writes PNG (libpng); with --frames N > 1 it\n"
    "                        is a pattern with one %d / %03d for the frame number\n"
    "  --frames N            render an animation of N frames (frame 0 .. N-1),\n"
    "                        one file each (progress: --progress)\n"
    "  --spin DEG            per frame, turn the model DEG degrees about the\n"
    "                        vertical (y) axis: frame n gets rotate n*DEG 0 1 0\n"
    "                        on the modelview after the scene's camera commands\n"
    "                        (translate/lookat following identity), before its\n"
    "                        model commands; frame 0 is the scene as written\n"
    "  --progress            progress on stderr for --frames: on by default when\n"
    "                        stderr is a terminal (one line, rewritten); with\n"
    "                        this option also into a pipe or log (a line per\n"
    "                        10 % of the frames)\n"
    "  -q, --quiet           no progress output\n"
    "  --format F            band pixel format: rgb888 (default), rgb565, rgb565be,\n"
    "                        rgb332, gray4, mono1; expanded to 8-bit RGB for the PPM\n"
    "  --band ROWS           band height in rows (default: the whole frame)\n"
    "  --bin PRIMS           bin sized for PRIMS primitives averaging two new\n"
    "                        vertices each: MR_BIN_BYTES(2*PRIMS, PRIMS) bytes\n"
    "                        (default 65536, 16..16777216); a smaller bin makes the\n"
    "                        core run the scene in several geometry passes\n"
    "  --bin-bytes N         the bin's size in bytes instead (MR_BIN_MIN_BYTES..)\n"
    "  --repeat N            render N frames and print the time per frame\n"
    "  --fast                mr_hint_perspective(MR_FASTEST): affine colours\n"
    "  --aa                  antialiasing: 2x2 supersampling resolved per band\n"
    "                        (mr_set_aa(ctx, 4, ...); a core built with\n"
    "                        MR_CFG_AA=1; frames up to 2048 x 2048)\n"
    "  --aa-rows N           with --aa: scratch for N pixel rows, 20*width*N bytes\n"
    "                        (default: the band height); same picture, less RAM\n"
    "  --stats               print the core's counters for the last frame\n"
    "  --board NAME          render at a board's size, format and band height\n"
    "                        (the boards of mr-run --list), without the port\n"
    "  -h, --help            this text\n";

static void usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, "mr-render: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n%s", usage_text);
    exit(2);
}

static long parse_count(const char *opt, const char *v, long lo, long hi)
{
    char *end;
    errno = 0;
    long n = strtol(v, &end, 10);
    if (errno || end == v || *end != '\0' || n < lo || n > hi) {
        fprintf(stderr, "mr-render: %s: '%s' is not an integer in %ld..%ld\n%s", opt, v, lo,
                hi, usage_text);
        exit(2);
    }
    return n;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void print_stats(const mr_sim *sim, const char *scene_path, const mr_sim_opts *opt)
{
    const mr_stats *st = mr_get_stats(sim->ctx);
    printf("mr-render: %s: %dx%d %s band %u bin %u bytes: passes %lu, draw calls %lu, "
           "vertices transformed %lu, lit %lu, prims in %lu, binned %lu, "
           "bin high %lu bytes, bands %lu\n",
           scene_path, sim->w, sim->h, mr_sim_format_name(opt->format),
           (unsigned)sim->tgt.band_rows, (unsigned)sim->tgt.bin_bytes,
           (unsigned long)st->passes, (unsigned long)sim->run.calls,
           (unsigned long)st->vertices_transformed, (unsigned long)st->vertices_lit,
           (unsigned long)st->prims_in, (unsigned long)st->prims_binned,
           (unsigned long)st->bin_high_bytes, (unsigned long)st->bands);
}

/* --frames N / --spin DEG: frame n is the scene with the modelview turned
 * n * DEG degrees about +y (mr_spin_scene), written to the pattern's name
 * for n. Progress on stderr: a self-overwriting line on a terminal, a line
 * per 10 % otherwise (only with --progress: main sets quiet). Closes the
 * simulator and frees the scene. */
static int render_frames(mr_sim *sim, mr_scene *sc, const char *scene_path,
                         const char *pattern, long frames, double spin, int quiet,
                         int stats, const mr_sim_opts *opt)
{
    char err[1024], path[4096];
    int rc = 0, tty = isatty(2);
    long step = frames >= 10 ? frames / 10 : 1;
    double t0 = now_s();
    for (long n = 0; n < frames && rc == 0; n++) {
        mr_scene spun;
        if (mr_spin_scene(sc, spin * (double)n, &spun) != 0) {
            fprintf(stderr, "mr-render: out of memory\n");
            rc = 1;
            break;
        }
        sim->sc = &spun;
        if (mr_sim_frame(sim, err, sizeof err) != 0) {
            fprintf(stderr, "%smr-render: %s\n", tty && !quiet ? "\n" : "", err);
            rc = 1;
        } else if (mr_frame_path(path, sizeof path, pattern, n) != 0) {
            fprintf(stderr, "mr-render: '%s': output name too long\n", pattern);
            rc = 1;
        } else if (mr_image_write(path, sim->rgb, sim->w, sim->h, err, sizeof err) != 0) {
            fprintf(stderr, "%smr-render: %s\n", tty && !quiet ? "\n" : "", err);
            rc = 1;
        }
        sim->sc = sc;
        mr_spin_free(&spun, sc);
        if (rc == 0 && !quiet && frames > 1) {
            double dt = now_s() - t0;
            double eta = dt / (double)(n + 1) * (double)(frames - n - 1);
            if (tty)
                fprintf(stderr, "\rmr-render: frame %ld/%ld  %.1f ms/frame  %.0f s left  %s",
                        n + 1, frames, dt * 1e3 / (double)(n + 1), eta, path);
            else if ((n + 1) % step == 0 || n + 1 == frames)
                fprintf(stderr, "mr-render: frame %ld/%ld (%.1f ms/frame) %s\n", n + 1,
                        frames, dt * 1e3 / (double)(n + 1), path);
        }
    }
    if (rc == 0 && !quiet && frames > 1 && tty)
        fputc('\n', stderr);
    if (rc == 0 && stats)
        print_stats(sim, scene_path, opt);
    mr_sim_close(sim);
    mr_scene_free(sc);
    return rc;
}

int main(int argc, char **argv)
{
    const char *scene_path = NULL, *out_path = NULL;
    long repeat = 1;
    int stats = 0;
    mr_sim_opts opt;
    mr_sim_opts_default(&opt);
    const char *board = NULL;
    long frames = 1;
    double spin = 0.0;
    int quiet = 0, progress = 0;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = NULL;
        char name[32];
        /* "--opt=VALUE" or "--opt VALUE" */
        if (strncmp(a, "--", 2) == 0 && strchr(a, '=')) {
            size_t n = (size_t)(strchr(a, '=') - a);
            if (n >= sizeof name)
                usage_error("unknown option '%s'", a);
            memcpy(name, a, n);
            name[n] = '\0';
            val = a + n + 1;
            a = name;
        }
#define NEEDS_VALUE()                                                        \
    do {                                                                     \
        if (!val) {                                                          \
            if (i + 1 >= argc)                                               \
                usage_error("option '%s' needs a value", a);                 \
            val = argv[++i];                                                 \
        }                                                                    \
    } while (0)
#define NO_VALUE()                                                           \
    do {                                                                     \
        if (val)                                                             \
            usage_error("option '%s' takes no value", a);                    \
    } while (0)
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            NO_VALUE();
            fputs(usage_text, stdout);
            return 0;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            NEEDS_VALUE();
            out_path = val;
        } else if (strcmp(a, "--format") == 0) {
            NEEDS_VALUE();
            opt.format = mr_sim_format_from_name(val);
            if (opt.format < 0)
                usage_error("unknown format '%s' (rgb888, rgb565, rgb565be, rgb332, gray4, mono1)", val);
        } else if (strcmp(a, "--band") == 0) {
            NEEDS_VALUE();
            opt.band_rows = (int)parse_count("--band", val, 1, MR_MAX_FRAME_PX);
        } else if (strcmp(a, "--bin") == 0) {
            NEEDS_VALUE();
            opt.bin_prims = (uint32_t)parse_count("--bin", val, MR_SIM_BIN_MIN, MR_SIM_BIN_MAX);
        } else if (strcmp(a, "--bin-bytes") == 0) {
            NEEDS_VALUE();
            opt.bin_bytes = (uint32_t)parse_count("--bin-bytes", val, MR_BIN_MIN_BYTES,
                                                  MR_SIM_BIN_BYTES(MR_SIM_BIN_MAX));
        } else if (strcmp(a, "--repeat") == 0) {
            NEEDS_VALUE();
            repeat = parse_count("--repeat", val, 1, 100000000L);
        } else if (strcmp(a, "--fast") == 0) {
            NO_VALUE();
            opt.fast = 1;
        } else if (strcmp(a, "--aa") == 0) {
            NO_VALUE();
            opt.aa = 4;
        } else if (strcmp(a, "--aa-rows") == 0) {
            NEEDS_VALUE();
            opt.aa_rows = (int)parse_count("--aa-rows", val, 1, MR_MAX_FRAME_PX);
        } else if (strcmp(a, "--stats") == 0) {
            NO_VALUE();
            stats = 1;
        } else if (strcmp(a, "--frames") == 0) {
            NEEDS_VALUE();
            frames = parse_count("--frames", val, 1, 1000000L);
        } else if (strcmp(a, "--spin") == 0) {
            char *end;
            NEEDS_VALUE();
            errno = 0;
            spin = strtod(val, &end);
            if (errno || end == val || *end != '\0' || !(spin > -1e6 && spin < 1e6))
                usage_error("--spin: '%s' is not a number of degrees", val);
        } else if (strcmp(a, "-q") == 0 || strcmp(a, "--quiet") == 0) {
            NO_VALUE();
            quiet = 1;
            progress = 0;
        } else if (strcmp(a, "--progress") == 0) {
            NO_VALUE();
            progress = 1;
            quiet = 0;
        } else if (strcmp(a, "--board") == 0) {
            NEEDS_VALUE();
            board = val;
        } else if (a[0] == '-' && a[1] != '\0') {
            usage_error("unknown option '%s'", a);
        } else if (!scene_path) {
            scene_path = a;
        } else {
            usage_error("more than one scene file given ('%s')", a);
        }
    }
    if (!progress && !isatty(2))
        quiet = 1; /* progress into a pipe or log only with --progress */
    if (!scene_path)
        usage_error("%s", "no scene file given");
    if (!out_path)
        usage_error("%s", "no output file given (-o OUT.ppm)");
    char perr[256];
    int has_conv = mr_frame_pattern_check(out_path, perr, sizeof perr);
    if (has_conv < 0 && frames > 1)
        usage_error("%s", perr);
    if (frames > 1 && has_conv == 0)
        usage_error("--frames N > 1 needs a file name pattern such as out-%%03d.png, "
                    "not '%s'", out_path);
    if (frames > 1 && repeat > 1)
        usage_error("%s", "--repeat and --frames cannot be combined");
    if (mr_path_is_png(out_path) && !mr_png_available())
        usage_error("'%s': this mr-render was built without libpng (install libpng-dev "
                    "and rebuild), write .ppm instead", out_path);

    char err[1024];
    mr_scene *sc;
    if (mr_scene_load(scene_path, &sc, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (board) {
        const mr_board *b = mr_board_find(board);
        if (!b) {
            mr_scene_free(sc);
            usage_error("unknown board '%s' (mr-run --list names them)", board);
        }
        sc->width = b->width;
        sc->height = b->height;
        opt.format = b->format;
        opt.band_rows = b->band_rows;
    }
    mr_sim sim;
    if (mr_sim_open(&sim, sc, &opt, err, sizeof err) != 0) {
        fprintf(stderr, "mr-render: %s\n", err);
        mr_scene_free(sc);
        return 1;
    }
    if (frames > 1 || spin != 0.0 || has_conv > 0)
        return render_frames(&sim, sc, scene_path, out_path, frames, spin, quiet, stats,
                             &opt);
    double t0 = now_s();
    for (long n = 0; n < repeat; n++) {
        if (mr_sim_frame(&sim, err, sizeof err) != 0) {
            fprintf(stderr, "mr-render: %s\n", err);
            mr_sim_close(&sim);
            mr_scene_free(sc);
            return 1;
        }
    }
    double dt = now_s() - t0;
    if (repeat > 1)
        printf("mr-render: %s: %ld frames in %.3f s: %.3f ms/frame, %.1f frames/s\n",
               scene_path, repeat, dt, dt * 1e3 / (double)repeat,
               dt > 0 ? (double)repeat / dt : 0.0);
    if (stats) {
        const mr_stats *st = mr_get_stats(sim.ctx);
        printf("mr-render: %s: %dx%d %s band %u bin %u bytes: passes %lu, draw calls %lu, "
               "vertices transformed %lu, lit %lu, prims in %lu, binned %lu, "
               "bin high %lu bytes, bands %lu\n",
               scene_path, sim.w, sim.h, mr_sim_format_name(opt.format),
               (unsigned)sim.tgt.band_rows, (unsigned)sim.tgt.bin_bytes,
               (unsigned long)st->passes, (unsigned long)sim.run.calls,
               (unsigned long)st->vertices_transformed, (unsigned long)st->vertices_lit,
               (unsigned long)st->prims_in, (unsigned long)st->prims_binned,
               (unsigned long)st->bin_high_bytes, (unsigned long)st->bands);
    }
    int rc = 0;
    if (mr_image_write(out_path, sim.rgb, sim.w, sim.h, err, sizeof err) != 0) {
        fprintf(stderr, "mr-render: %s\n", err);
        rc = 1;
    }
    mr_sim_close(&sim);
    mr_scene_free(sc);
    return rc;
}
