/**
 * @file
 * mr_config.h - build-time options of the microraster core.
 *
 * Every option is guarded by \#ifndef: a board overrides it by defining it
 * before this header is read, normally from its own config header named by
 * MR_CONFIG_HEADER (e.g. -DMR_CONFIG_HEADER='"board_config.h"').
 * Each option states what it costs. Bad combinations are \#error.
 */
#ifndef MR_CONFIG_H
#define MR_CONFIG_H

#ifdef MR_CONFIG_HEADER
#include MR_CONFIG_HEADER
#endif

/** Number of lights (GL_LIGHT0..). Cost: about 110 bytes of context each. */
#ifndef MR_MAX_LIGHTS
#define MR_MAX_LIGHTS 8
#endif

/** Matrix stack depths (GL minimum: 32 modelview, 2 projection; the scene
 * format needs 16). Cost: 64 bytes of context per level. */
#ifndef MR_MODELVIEW_DEPTH
#define MR_MODELVIEW_DEPTH 16
#endif
/** Projection matrix stack depth (see MR_MODELVIEW_DEPTH). */
#ifndef MR_PROJECTION_DEPTH
#define MR_PROJECTION_DEPTH 2
#endif

/** Post-transform vertex cache for indexed drawing (direct mapped by index).
 * A mesh whose index reuse distance fits in the cache transforms every
 * vertex once per frame. Must be a power of two. Cost: 16 bytes per entry. */
#ifndef MR_VCACHE_SIZE
#define MR_VCACHE_SIZE 64
#endif

/* Format bits for MR_CFG_FORMATS: bit n = enum mr_format value n. */
#define MR_FMTBIT_RGB565 0x01    /**< MR_FMT_RGB565 */
#define MR_FMTBIT_RGB565_BE 0x02 /**< MR_FMT_RGB565_BE */
#define MR_FMTBIT_RGB888 0x04    /**< MR_FMT_RGB888 */
#define MR_FMTBIT_RGB332 0x08    /**< MR_FMT_RGB332 */
#define MR_FMTBIT_GRAY4 0x10     /**< MR_FMT_GRAY4 */
#define MR_FMTBIT_MONO1 0x20     /**< MR_FMT_MONO1 */
/** Pixel formats compiled in: an OR of the MR_FMTBIT_* bits above
 * (default 0x3F, all six). Only the span writers of the formats named here
 * are linked; each costs about 1-2 KB of flash on Cortex-M0. mr_init
 * rejects a target of another format with MR_E_CONFIG. */
#ifndef MR_CFG_FORMATS
#define MR_CFG_FORMATS 0x3F
#endif

/** Ordered (4x4 Bayer) dither for the formats below 16 bits, switchable at
 * run time with mr_enable(MR_DITHER). 0 removes it. Cost: ~40 bytes table. */
#ifndef MR_CFG_DITHER
#define MR_CFG_DITHER 1
#endif

/** Perspective-correct colour interpolation (GL_NICEST). 0 links only the
 * affine span path (GL_FASTEST), saving flash and a division per segment. */
#ifndef MR_CFG_PERSPECTIVE
#define MR_CFG_PERSPECTIVE 1
#endif

/** Span segment length, in pixels, over which perspective-correct colour is
 * interpolated linearly between exact end points. Power of two. */
#ifndef MR_PERSP_SEGMENT_PX
#define MR_PERSP_SEGMENT_PX 16
#endif

/** Affine fallback of the perspective path: a perspective triangle whose
 * bound on |perspective - affine| colour (dc dq / (4 qmin), mr_raster.c's
 * header) is below MR_PERSP_FLAT_HALF_LSB / 2 LSB of 8-bit colour is drawn
 * with affine colours, the others with exact colours per segment.
 *   1 (default): below 1/2 LSB; the project's conformance figures.
 *   2: below 1 LSB, so a pixel rounds to within 1 level of the exactly
 *     rounded perspective colour (GL_NICEST's allowance); measured within 1
 *     level of the build with 0 and of the default in every test scene
 *     (make test-persp-tol). Conformance PSNR against OSMesa is 0.1-0.3 dB
 *     lower in 3 of 37 scenes (lit_spec10 56.6 -> 56.3 dB). sphere1472:
 *     x86 -12 %, Cortex-M0 -15 % (docs/performance.md).
 *   0: never (every perspective triangle takes the exact path).
 * No code or RAM cost: it is the constant of one compare in the setup. */
#ifndef MR_PERSP_FLAT_HALF_LSB
#define MR_PERSP_FLAT_HALF_LSB 1
#endif

/** Snapshot of the GL state taken at frame start and restored before every
 * geometry pass (a pass re-runs the draw callback when the bin is too small).
 * 0 saves MR_SNAPSHOT_BYTES (below) of context and the bin bytes it may
 * borrow; the draw callback must then set all the state it relies on
 * itself. */
#ifndef MR_CFG_STATE_SNAPSHOT
#define MR_CFG_STATE_SNAPSHOT 1
#endif

/** Context bytes for the snapshot (MR_CFG_STATE_SNAPSHOT, a multiple of
 * 4). The snapshot holds the state's scalars and materials (272 bytes
 * with the default options), the matrix stack levels in use at the frame
 * start (64 bytes per modelview level, 80 per projection level) and the
 * lights (216 bytes each, but a light equal to the one before it is one
 * bit). The default (microraster.h) is the size of GL's initial state,
 * 848 bytes: one level of each stack, two distinct lights. What does not
 * fit is kept at the top of the bin for the frame (the passes have that
 * much less bin); if the bin cannot spare it, leaving MR_BIN_MIN_BYTES, a
 * frame that needs a second geometry pass reports MR_E_BIN_TOO_SMALL. */
/* #define MR_SNAPSHOT_BYTES */

/** Fast path of indexed triangles from 3-component vertex arrays
 * (mr_geom.c tris_fast: state prepared once per draw, culled triangles in
 * a short loop; the same results). Costs about 3.5 KB of Armv6-M code and
 * about 370 bytes more stack below mr_draw_elements (the prepared state
 * and the loop's frame sit under the clipping path); default on, off when
 * the build optimizes for size (-Os). A 16 KiB part with a 2.5 KiB stack
 * turns it off. */
#ifndef MR_GEOM_FAST
#if defined(__OPTIMIZE_SIZE__)
#define MR_GEOM_FAST 0
#else
#define MR_GEOM_FAST 1
#endif
#endif

/** Row loop instances (mr_raster.c): 1 inlines the RGB565 pixel loop into
 * the row loop for every depth / smooth / perspective mode, and gives a
 * visit that draws one row (1-row bands, a band's last row) instances of
 * its own without the row loop; 0 inlines only the depth-tested RGB565
 * modes, once each, the rest going through the span functions. Same
 * pixels either way. 1 costs about 8 KB of Armv6-M code at -O2 (mr_raster.o
 * 31.3 KB instead of 23.2 KB) and pays off with short bands and without
 * depth test (sphere benchmark, x86-64: 1-row bands 3.07 M -> 2.57 M
 * instructions per frame; full frame within 0.3 %). Default: on, off when
 * the build optimizes for size (-Os). */
#ifndef MR_ROWS_FULL
#ifdef __OPTIMIZE_SIZE__
#define MR_ROWS_FULL 0
#else
#define MR_ROWS_FULL 1
#endif
#endif

/** 64-bit registers step two 32-bit pixel values in one add (the RGB565
 * smooth pixel loop: g with z, r with b) and the clears store two words
 * at a time. Same pixels; default on where pointers are 64-bit (hosts),
 * off on 32-bit targets, where it would cost instructions. */
#ifndef MR_LANES64
#if UINTPTR_MAX > 0xFFFFFFFFu
#define MR_LANES64 1
#else
#define MR_LANES64 0
#endif
#endif

/** 64-bit divisions on a 32-bit hardware divide (core/mr_div32.c and
 * mr_internal.h), for targets that divide 32 bits in hardware but not 64:
 * Cortex-M3/M4/M7/M23/M33 (UDIV), RV32 with M (DIVU). Without it GCC calls
 * libgcc's __aeabi_ldivmod / __udivmoddi4 (__divdi3 on RV32) for every
 * 64-bit division, about 70 instructions each on Cortex-M3. With it the
 * core's divisions (triangle setup, projection and 1/w, perspective
 * colour, lines, clipping) take an exact long division in base 2^16 on
 * the 32-bit divide (Knuth's algorithm D, the divisor normalized by a
 * leading-zero count: two digit steps, one for quotients below 2^16, a
 * single UDIV when the dividend fits 32 bits; a reciprocal shared by the
 * three colour channels), and mr_rsqrt64's root a Karatsuba step on one
 * 32-bit divide instead of 32 bit-by-bit steps. Quotients and remainders
 * are the C operators', the root the same integer: the same pixels.
 * Cost: on Cortex-M3 about 4.9 KB more code at -O2 (core 83.4 KB instead
 * of 78.5 KB: the digit steps inlined in the triangle setup and the
 * projection), 1.5 KB at -Os, up to 48 bytes more in a stack frame.
 * Gain (make bench-targets, m3): sphere 3.83 M -> 3.02 M instructions per
 * frame, lights 10.49 M -> 6.80 M, wire 18.34 M -> 14.47 M. Default: on
 * for 32-bit Arm with __ARM_FEATURE_IDIV and RV32 with __riscv_div, off
 * elsewhere (64-bit hosts divide 64 bits in hardware; Armv6-M takes
 * MR_SOFT_DIV, mr_internal.h, which has priority). 1 on a host compiles
 * it there (tests/test_div.c, tools/bench/cmp_builds.sh). */
#ifndef MR_HW_DIV32
#if (defined(__arm__) && defined(__ARM_FEATURE_IDIV)) ||                    \
    (defined(__riscv) && defined(__riscv_div) && defined(__riscv_xlen) && __riscv_xlen == 32)
#define MR_HW_DIV32 1
#else
#define MR_HW_DIV32 0
#endif
#endif

/** Largest number of triangle setup cache entries (mr_frame.c; the number
 * used is the largest power of two that fits). The cache lives in the bin
 * bytes a pass leaves free, one triangle's setup state per entry
 * (mr_raster_tcache_entry_bytes()); a triangle that continues below a band
 * keeps its setup for the next band instead of being set up again. Speed
 * only: the pixels are the same with any number, 0 included. 1024: a
 * scene of many small triangles keeps most of a band's live ones (1-row
 * bands, mesh10k 19.2 -> 10.9 M instructions against 64 entries; the
 * reset per pass is one store per entry). */
#ifndef MR_TCACHE_MAX
#define MR_TCACHE_MAX 1024u
#endif

/** Vertices kept for immediate mode assembly (begin/end). Fixed: fans and
 * loops keep their first vertex, strips the last two. */
#define MR_IMM_KEEP 3

/** Ray casting (mr_ray.c): a frame-level mode in which each band is drawn by
 * casting a ray per pixel against spheres and planes (mr_ray_sphere,
 * mr_ray_plane) shaded with the GL lights and materials, with optional
 * shadow rays and mirror reflections; rasterized primitives of the same
 * frame are drawn over it with the depth test. 0 compiles it out (no
 * code, no context bytes). Cost when on: 4 + MR_RAY_MAX_OBJECTS * 116
 * bytes of context (1.9 KB for 16), 5.5 KB of flash (Cortex-M0+, -Os). */
#ifndef MR_CFG_RAYCAST
#define MR_CFG_RAYCAST 0
#endif
/** Objects a frame can hold when ray casting (extra ones are an
 * MR_E_INVALID_VALUE error and are dropped). */
#ifndef MR_RAY_MAX_OBJECTS
#define MR_RAY_MAX_OBJECTS 16
#endif
/** Largest mirror reflection depth accepted by mr_raycast_reflect. */
#ifndef MR_RAY_MAX_DEPTH
#define MR_RAY_MAX_DEPTH 8
#endif

/** Per-fragment (Phong) shading of triangles, selected per draw with
 * mr_shade_phong (mr_phong.c): eye-space normals and positions are binned
 * with the vertices and the GL lighting equation runs at every pixel.
 * 0 compiles it out. Cost when on: 2 extra bin slots (24 bytes) per Phong
 * vertex and a 60-byte block per material change, 3.3 KB of flash
 * (Cortex-M0+, -Os), the lighting equation per pixel. */
#ifndef MR_CFG_PHONG
#define MR_CFG_PHONG 0
#endif

/** Antialiasing (mr_aa.c): 2 x 2 ordered-grid supersampling resolved per
 * band, switched at run time with mr_set_aa. Needs MR_FMTBIT_RGB888 in
 * MR_CFG_FORMATS (the sample format). 0 compiles it out (no code, no
 * context bytes). Cost when on: 48 bytes of context, 1.9 KB of flash
 * (Cortex-M0+, -Os); the caller's scratch, MR_AA_SCRATCH_BYTES(w, rows)
 * = 20 bytes per pixel of the rows resolved at a time (6.4 KB for one
 * 320 px row); about 3.2 times the instructions of a frame. */
#ifndef MR_CFG_AA
#define MR_CFG_AA 0
#endif

/** Debug contracts: MR_ASSERT traps on API misuse when MR_DEBUG is 1. */
#ifndef MR_DEBUG
#define MR_DEBUG 0
#endif

#if MR_MAX_LIGHTS < 1 || MR_MAX_LIGHTS > 8
#error "MR_MAX_LIGHTS must be 1..8"
#endif
#if MR_MODELVIEW_DEPTH < 2 || MR_PROJECTION_DEPTH < 2
#error "matrix stacks must be at least 2 deep"
#endif
#if (MR_VCACHE_SIZE & (MR_VCACHE_SIZE - 1)) != 0 || MR_VCACHE_SIZE < 4
#error "MR_VCACHE_SIZE must be a power of two >= 4"
#endif
#if (MR_PERSP_SEGMENT_PX & (MR_PERSP_SEGMENT_PX - 1)) != 0
#error "MR_PERSP_SEGMENT_PX must be a power of two"
#endif
#if MR_PERSP_FLAT_HALF_LSB < 0 || MR_PERSP_FLAT_HALF_LSB > 2
#error "MR_PERSP_FLAT_HALF_LSB must be 0, 1 or 2 (beyond 1 LSB of the exact colour)"
#endif
#if (MR_CFG_FORMATS & 0x3F) == 0
#error "MR_CFG_FORMATS must enable at least one pixel format"
#endif

#if MR_CFG_RAYCAST && (MR_RAY_MAX_OBJECTS < 1 || MR_RAY_MAX_OBJECTS > 255)
#error "MR_RAY_MAX_OBJECTS must be 1..255"
#endif
#if MR_CFG_RAYCAST && (MR_RAY_MAX_DEPTH < 0 || MR_RAY_MAX_DEPTH > 32)
#error "MR_RAY_MAX_DEPTH must be 0..32"
#endif
#if MR_CFG_AA && !(MR_CFG_FORMATS & MR_FMTBIT_RGB888)
#error "MR_CFG_AA needs MR_FMTBIT_RGB888 in MR_CFG_FORMATS (the sample format)"
#endif

#endif /* MR_CONFIG_H */
