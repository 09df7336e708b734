/*
 * mr-compare - compares two PPM frames of one scene (see mr_compare.h).
 *
 *   mr-compare A.ppm B.ppm [--scene S.scn | --clear R G B] [--diff D.ppm]
 *              [--triptych T.ppm] [--max-coverage PCT] [--min-psnr DB]
 *              [--max-diff N]
 *
 * The background of each image is its most frequent colour within 2 levels
 * of the scene's clear colour (renderers round it differently; --scene
 * reads it from the scene file; default black). Prints the
 * figures; exits 1 when a given limit is not met, 2 on bad usage or input.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mr_compare.h"
#include "mr_ppm.h"
#include "mr_scene.h"

static const char usage_text[] =
    "usage: mr-compare A.ppm B.ppm [options]\n"
    "Compares two frames of the same size: prints the coverage mismatch (pixels\n"
    "that are background in one and not the other), PSNR and worst interior error.\n"
    "  --scene S.scn         take the background (clear colour) from a scene file\n"
    "  --clear R G B         background colour, 0..1 each (default 0 0 0)\n"
    "  --diff D.ppm          write the diff image (red: A only, green: B only,\n"
    "                        grey/yellow: colour difference)\n"
    "  --triptych T.ppm      write A | B | diff side by side\n"
    "  --max-coverage PCT    fail (exit 1) when the coverage mismatch is larger\n"
    "  --min-psnr DB         fail (exit 1) when the PSNR is lower\n"
    "  --max-diff N          fail (exit 1) when a channel of a pixel differs by more\n"
    "                        than N levels (0..255)\n"
    "  -h, --help            this text\n";

static double num(const char *s)
{
    char *e;
    double v = strtod(s, &e);
    if (e == s || *e || !isfinite(v)) {
        fprintf(stderr, "mr-compare: bad number '%s'\n%s", s, usage_text);
        exit(2);
    }
    return v;
}

static void find_bg(const uint8_t *img, int w, int h, const uint8_t bg[3], uint8_t out[3])
{
    static uint32_t count[5][5][5];
    memset(count, 0, sizeof count);
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        int d[3], ok = 1;
        for (int k = 0; k < 3; k++) {
            d[k] = (int)img[i * 3 + k] - (int)bg[k] + 2;
            ok &= d[k] >= 0 && d[k] <= 4;
        }
        if (ok)
            count[d[0]][d[1]][d[2]]++;
    }
    uint32_t best = 0;
    memcpy(out, bg, 3);
    for (int r = 0; r < 5; r++)
        for (int g = 0; g < 5; g++)
            for (int b = 0; b < 5; b++)
                if (count[r][g][b] > best) {
                    best = count[r][g][b];
                    out[0] = (uint8_t)(bg[0] + r - 2);
                    out[1] = (uint8_t)(bg[1] + g - 2);
                    out[2] = (uint8_t)(bg[2] + b - 2);
                }
}

int main(int argc, char **argv)
{
    const char *in[2] = {NULL, NULL}, *diff = NULL, *trip = NULL, *scene = NULL;
    double clear[3] = {0, 0, 0}, max_cov = -1, min_psnr = -1, max_diff = -1;
    int nin = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int left = argc - 1 - i;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            fputs(usage_text, stdout);
            return 0;
        } else if (!strcmp(a, "--scene") && left >= 1) {
            scene = argv[++i];
        } else if (!strcmp(a, "--clear") && left >= 3) {
            for (int k = 0; k < 3; k++)
                clear[k] = num(argv[++i]);
        } else if (!strcmp(a, "--diff") && left >= 1) {
            diff = argv[++i];
        } else if (!strcmp(a, "--triptych") && left >= 1) {
            trip = argv[++i];
        } else if (!strcmp(a, "--max-coverage") && left >= 1) {
            max_cov = num(argv[++i]);
        } else if (!strcmp(a, "--min-psnr") && left >= 1) {
            min_psnr = num(argv[++i]);
        } else if (!strcmp(a, "--max-diff") && left >= 1) {
            max_diff = num(argv[++i]);
            if (max_diff < 0 || max_diff > 255 || max_diff != floor(max_diff)) {
                fprintf(stderr, "mr-compare: --max-diff takes a level 0..255, not '%s'\n%s",
                        argv[i], usage_text);
                return 2;
            }
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "mr-compare: unknown option or missing value '%s'\n%s", a,
                    usage_text);
            return 2;
        } else if (nin < 2) {
            in[nin++] = a;
        } else {
            fprintf(stderr, "mr-compare: too many files\n%s", usage_text);
            return 2;
        }
    }
    if (nin != 2) {
        fprintf(stderr, "mr-compare: two PPM files are needed\n%s", usage_text);
        return 2;
    }
    char err[1024];
    if (scene) {
        mr_scene *sc;
        if (mr_scene_load(scene, &sc, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
        memcpy(clear, sc->clear, sizeof clear);
        mr_scene_free(sc);
    }
    uint8_t bg[3];
    for (int k = 0; k < 3; k++)
        bg[k] = (uint8_t)lround(clear[k] < 0 ? 0 : clear[k] > 1 ? 255 : clear[k] * 255.0);
    uint8_t *img[2];
    int w[2], h[2];
    for (int k = 0; k < 2; k++) {
        if (mr_ppm_read(in[k], &img[k], &w[k], &h[k], err, sizeof err) != 0) {
            fprintf(stderr, "mr-compare: %s\n", err);
            return 2;
        }
    }
    if (w[0] != w[1] || h[0] != h[1]) {
        fprintf(stderr, "mr-compare: sizes differ (%dx%d and %dx%d)\n", w[0], h[0], w[1], h[1]);
        return 2;
    }
    /* Renderers round the clear colour differently: each image's background
     * is its most frequent colour within 2 levels of the nominal one. */
    uint8_t bgi[2][3];
    for (int k = 0; k < 2; k++)
        find_bg(img[k], w[k], h[k], bg, bgi[k]);
    mr_cmp c;
    mr_compare(img[0], bgi[0], img[1], bgi[1], w[0], h[0], &c);
    printf("coverage mismatch %u px (%.3f%%: %u in A only, %u in B only)\n"
           "PSNR %.2f dB (MSE %.4f), largest difference %d\n"
           "worst interior difference %d at (%d, %d) over %u interior pixels\n",
           c.coverage_mismatch, c.coverage_pct, c.only_a, c.only_b, c.psnr_db, c.mse,
           c.max_diff, c.worst_interior, c.worst_x, c.worst_y, c.interior_pixels);
    int rc = 0;
    if (diff && mr_compare_write_diff(diff, img[0], bgi[0], img[1], bgi[1], w[0], h[0], 0, err,
                                      sizeof err) != 0) {
        fprintf(stderr, "mr-compare: %s\n", err);
        rc = 2;
    }
    if (trip && mr_compare_write_diff(trip, img[0], bgi[0], img[1], bgi[1], w[0], h[0], 1, err,
                                      sizeof err) != 0) {
        fprintf(stderr, "mr-compare: %s\n", err);
        rc = 2;
    }
    if (!rc && max_cov >= 0 && c.coverage_pct > max_cov)
        rc = 1;
    if (!rc && min_psnr >= 0 && c.psnr_db < min_psnr)
        rc = 1;
    if (!rc && max_diff >= 0 && c.max_diff > (int)max_diff)
        rc = 1;
    free(img[0]);
    free(img[1]);
    return rc;
}
