/**
 * @file
 * microraster.h - the public API of the microraster core.
 *
 * An allocation-free, float-free OpenGL 1.x fixed-function pipeline that
 * renders into caller-owned band buffers. Calls mirror GL 1.x one for one
 * (glEnable -> mr_enable, glRotatef -> mr_rotate, ...) with Q16.16 fixed-point
 * arguments made from constants by MR_Q16(); see mr_fixed.h.
 *
 * CONVENTIONS
 * -----------
 * Handedness   As GL: right-handed eye space, the eye looks down -Z, +Y up.
 *              Matrices are column-major (m[col * 4 + row]), column vectors,
 *              each transform call post-multiplies the current matrix.
 * Winding      Front faces are counter-clockwise in window space by default
 *              (mr_front_face). Window space has +Y *down* in the band
 *              buffers (row 0 is the top row); the viewport flips Y so that
 *              GL's NDC +Y is the top of the picture, as on a GL window.
 * Fill rule    Pixel centres at half-integers (x + 0.5, y + 0.5). A pixel is
 *              covered when its centre is strictly inside the triangle, or on
 *              a top or left edge (top-left rule, in the Y-down buffer
 *              orientation). Shared edges are covered exactly once.
 * Sub-pixels   Window x, y are snapped to 1/16 px (mr_q4_t) after the
 *              viewport transform.
 * Depth        Window depth 0 (near) .. 1 (far) as glDepthRange(0, 1),
 *              stored as 16-bit unsigned (mr_z16_t); the test is GL_LESS
 *              with writes; the band depth is cleared to 65535.
 * Lines        Half-open diamond-exit style: a segment covers its first
 *              pixel and not its last, so strips and loops draw each shared
 *              vertex once. One pixel wide. Exactly (Q4 ends): x-major when
 *              |dx| >= |dy|, else y-major; every pixel index k of the major
 *              axis whose centre k + 0.5 lies in [start, end) along the
 *              direction of travel covers the pixel at minor index
 *              floor(the exact line's minor coordinate at k + 0.5). Zero
 *              length draws nothing. Depth and colour: the ends' values
 *              interpolated at that centre (window space), rounded. The
 *              window, bands and passes never change a pixel (clipping is
 *              pixel-exact). A point covers the pixel containing it.
 * Bands        The frame is rendered top to bottom in bands of band_rows rows
 *              (the last may be shorter). Each band is handed out once, fully
 *              drawn, through a band descriptor. The image is bit-identical
 *              for every band height and every bin capacity.
 * Colours      Q16 in [0, 1]; vertex colours are quantized to 8 bits per
 *              channel after lighting; interpolation is perspective-correct
 *              (MR_NICEST) or affine (MR_FASTEST, mr_hint).
 * Errors       Calls made in GL style (void) record the first error, read
 *              with mr_get_error() as glGetError(). Boundary calls (init,
 *              frame) return 0 or a negative MR_E_* code; mr_strerror()
 *              gives a message a user can act on.
 */
#ifndef MICRORASTER_H
#define MICRORASTER_H

#include <stddef.h>
#include <stdint.h>

#include "mr_config.h"
#include "mr_fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The renderer context: GL state, bin bookkeeping and frame progress.
 * Full-sized in this header so that boards declare it static (mr_init fills
 * it); the layout is private to the core and may change between versions. */
typedef struct mr_ctx mr_ctx;

/* ------------------------------------------------------------------ */
/* Error codes                                                          */
/* ------------------------------------------------------------------ */
/** Error codes: 0 or negative, returned by the boundary calls and by
 * mr_get_error(). */
enum {
    MR_OK = 0,                   /**< no error */
    MR_E_INVALID_ENUM = -1,      /**< an enum argument is not one of the listed */
    MR_E_INVALID_VALUE = -2,     /**< a numeric argument is out of its range */
    MR_E_INVALID_OPERATION = -3, /**< call not allowed now (such as inside mr_begin) */
    MR_E_STACK_OVERFLOW = -4,    /**< push beyond MR_*_DEPTH */
    MR_E_STACK_UNDERFLOW = -5,   /**< pop of the last matrix */
    MR_E_BIN_TOO_SMALL = -6,     /**< one pixel row needs more than the bin */
    MR_E_FLUSH = -7,             /**< the flush callback reported a failure */
    MR_E_CONFIG = -8,            /**< target configuration invalid (see msg) */
    MR_E_BUFFER_SMALL = -9       /**< a caller buffer is smaller than needed */
};
/** A static message for an MR_E_* code, naming what to fix ("unknown
 * error" for another value); never NULL. */
const char *mr_strerror(int err);

/* ------------------------------------------------------------------ */
/* Enumerations (values are microraster's own, not GL's)                */
/* ------------------------------------------------------------------ */
/** Capabilities for mr_enable / mr_disable / mr_is_enabled (glEnable).
 * All are off after mr_init except MR_DITHER, as in GL. */
enum mr_cap {
    MR_DEPTH_TEST = 1, /**< GL_DEPTH_TEST: GL_LESS test and depth writes
                          (needs mr_target.depth) */
    MR_CULL_FACE = 2,  /**< GL_CULL_FACE: drop the faces named by mr_cull_face */
    MR_LIGHTING = 3,   /**< GL_LIGHTING: per-vertex GL 1.x lighting equation
                          instead of the current colour */
    MR_NORMALIZE = 4,  /**< GL_NORMALIZE: rescale eye-space normals to unit
                          length before lighting */
    MR_DITHER = 5,     /**< GL_DITHER: 4x4 ordered dither for the formats
                          below 16 bits (on by default; MR_CFG_DITHER) */
    MR_LIGHT0 = 16     /**< GL_LIGHT0; light i is MR_LIGHT0 + i, i < MR_MAX_LIGHTS */
};
/** Primitive modes for mr_begin, mr_draw_arrays and mr_draw_elements. */
enum mr_prim {
    MR_POINTS = 0,     /**< each vertex a point (one pixel) */
    MR_LINES,          /**< each pair of vertices a segment */
    MR_LINE_LOOP,      /**< a closed polyline: the last vertex joins the first */
    MR_LINE_STRIP,     /**< an open polyline */
    MR_TRIANGLES,      /**< each three vertices a triangle */
    MR_TRIANGLE_STRIP, /**< triangle n from vertices n, n+1, n+2 (GL winding) */
    MR_TRIANGLE_FAN    /**< triangle n from vertices 0, n+1, n+2 */
};
/** Matrix modes (mr_matrix_mode, mr_get_matrix). */
enum {
    MR_MODELVIEW = 0, /**< object to eye space (stack of MR_MODELVIEW_DEPTH); the default */
    MR_PROJECTION = 1 /**< eye to clip space (stack of MR_PROJECTION_DEPTH) */
};
/** Faces (mr_cull_face, mr_materialv). */
enum {
    MR_FRONT = 1,         /**< front faces (see mr_front_face) */
    MR_BACK = 2,          /**< back faces; the mr_cull_face default */
    MR_FRONT_AND_BACK = 3 /**< both */
};
/** Front-face winding in window space (mr_front_face). */
enum {
    MR_CCW = 0, /**< counter-clockwise triangles are front faces (default) */
    MR_CW = 1   /**< clockwise triangles are front faces */
};
/** Shading models (mr_shade_model). */
enum {
    MR_SMOOTH = 0, /**< Gouraud: vertex colours interpolated (default) */
    MR_FLAT = 1    /**< one colour per primitive, from its provoking vertex */
};
/** Provoking vertex conventions (mr_provoking_vertex): which vertex gives
 * a flat-shaded primitive its colour. */
enum {
    MR_LAST_VERTEX_CONVENTION = 0, /**< GL 1.x: the last vertex (table 2.2
                                      for strips and fans); default */
    MR_FIRST_VERTEX_CONVENTION = 1 /**< the first vertex (D3D style) */
};
/** Perspective correction hint (mr_hint_perspective, glHint with
 * GL_PERSPECTIVE_CORRECTION_HINT). */
enum {
    MR_NICEST = 0, /**< perspective-correct colours (default; MR_CFG_PERSPECTIVE) */
    MR_FASTEST = 1 /**< affine (screen-linear) colours: cheaper */
};
/** Parameter names for mr_lightv / mr_light, mr_light_modelv /
 * mr_light_model and mr_materialv / mr_material. */
enum mr_pname {
    MR_AMBIENT = 1,           /**< light / material: RGBA, 4 x Q16 */
    MR_DIFFUSE,               /**< light / material: RGBA, 4 x Q16 */
    MR_SPECULAR,              /**< light / material: RGBA, 4 x Q16 */
    MR_POSITION,              /**< light: x, y, z, w (4 x Q16; w = 0:
                                 directional), transformed by the modelview */
    MR_SPOT_DIRECTION,        /**< light: x, y, z (3 x Q16), transformed by
                                 the modelview's upper 3x3 */
    MR_SPOT_EXPONENT,         /**< light: 0..128 (Q16), else MR_E_INVALID_VALUE */
    MR_SPOT_CUTOFF,           /**< light: degrees, 0..90 or 180 (= no spot;
                                 the default), else MR_E_INVALID_VALUE */
    MR_CONSTANT_ATTENUATION,  /**< light: >= 0 (Q16; default 1) */
    MR_LINEAR_ATTENUATION,    /**< light: >= 0 (Q16; default 0) */
    MR_QUADRATIC_ATTENUATION, /**< light: >= 0 (Q16; default 0) */
    MR_EMISSION,              /**< material: RGBA, 4 x Q16 */
    MR_SHININESS,             /**< material: specular exponent 0..128 (Q16) */
    MR_AMBIENT_AND_DIFFUSE,   /**< material: sets both, RGBA, 4 x Q16 */
    MR_LIGHT_MODEL_AMBIENT,   /**< light model: scene ambient RGBA, 4 x Q16
                                 (default 0.2, 0.2, 0.2, 1) */
    MR_LIGHT_MODEL_LOCAL_VIEWER, /**< light model: non-zero = specular from
                                    the eye position, 0 = infinite viewer (default) */
    MR_LIGHT_MODEL_TWO_SIDE   /**< light model: non-zero = back faces lit
                                 with the back material and reversed normals */
};

/** Pixel formats of the band buffers. */
enum mr_format {
    MR_FMT_RGB565 = 0,    /**< uint16_t per pixel, native endian, R in bits 15..11 */
    MR_FMT_RGB565_BE = 1, /**< 2 bytes per pixel in SPI wire order: high byte first */
    MR_FMT_RGB888 = 2,    /**< 3 bytes per pixel: R, G, B */
    MR_FMT_RGB332 = 3,    /**< 1 byte: RRRGGGBB */
    MR_FMT_GRAY4 = 4,     /**< 2 pixels per byte, high nibble = left pixel; 15 = white */
    MR_FMT_MONO1 = 5,     /**< 8 pixels per byte, MSB = left pixel; 1 = white */
    MR_FMT_COUNT = 6      /**< number of formats (not a format) */
};
/** Bytes in one row of `w` pixels of format `f` (rows start on a byte). */
#define MR_FMT_ROW_BYTES(f, w)                                               \
    ((f) == MR_FMT_RGB888 ? (uint32_t)(w) * 3u                               \
     : (f) == MR_FMT_RGB332 ? (uint32_t)(w)                                  \
     : (f) == MR_FMT_GRAY4 ? ((uint32_t)(w) + 1u) / 2u                       \
     : (f) == MR_FMT_MONO1 ? ((uint32_t)(w) + 7u) / 8u                       \
                           : (uint32_t)(w) * 2u)
/** @{ */
/** Sizes of the caller's band buffers (colour, depth). */
#define MR_BAND_COLOR_BYTES(f, w, rows) (MR_FMT_ROW_BYTES(f, w) * (uint32_t)(rows))
#define MR_BAND_DEPTH_BYTES(w, rows) ((uint32_t)(w) * (uint32_t)(rows) * 2u)
/** @} */
/** @{ */
/** Bin (primitive store) bytes for a frame of `verts` binned vertices and
 * `prims` primitives (triangles + lines + points + state records):
 * MR_BIN_VERT_BYTES per vertex, MR_BIN_PRIM_BYTES per primitive. */
#define MR_BIN_VERT_BYTES 12u
#define MR_BIN_PRIM_BYTES 6u
#define MR_BIN_BYTES(verts, prims)                                           \
    ((uint32_t)(verts) * MR_BIN_VERT_BYTES + (uint32_t)(prims) * MR_BIN_PRIM_BYTES)
/** @} */
/** Smallest bin accepted by mr_init (a clipped triangle fan, 9 vertices). */
#define MR_BIN_MIN_BYTES MR_BIN_BYTES(16, 16)
#define MR_MAX_FRAME_PX 4096 /**< largest frame width and height, px */
/** Groups of binned primitives with a row range each (8 bytes of context
 * per group): bands skip the groups they do not touch. */
#define MR_BIN_GROUPS 32

/* ------------------------------------------------------------------ */
/** The band descriptor handed to the flush callback / band loop.       */
/* ------------------------------------------------------------------ */
typedef struct mr_band {
    /** @{ */
    uint16_t x, y;               /**< top-left corner in the frame, px */
    /** @} */
    /** @{ */
    uint16_t width_px, height_px; /**< size of the band, px */
    /** @} */
    uint32_t pitch_bytes;        /**< from one row to the next */
    uint8_t format;              /**< enum mr_format */
    uint8_t buffer_index;        /**< which ping-pong colour buffer (0/1) */
    uint8_t last;                /**< 1 on the frame's last band */
    uint8_t reserved;            /**< zero */
    void *pixels;                /**< row 0 of the band */
} mr_band;

/** The render target: frame size, band height, pixel format and every byte
 * of storage the frame needs. All of it belongs to the caller. */
typedef struct mr_target {
    /** @{ */
    uint16_t width_px, height_px; /**< frame size, 1..MR_MAX_FRAME_PX */
    /** @} */
    uint16_t band_rows;           /**< 1..height_px */
    uint8_t format;               /**< enum mr_format, one of MR_CFG_FORMATS */
    uint8_t color_count;          /**< 1, or 2 for ping-pong (DMA) */
    void *color[2];               /**< each >= MR_BAND_COLOR_BYTES(...) */
    uint32_t color_bytes;         /**< size of each colour buffer */
    mr_z16_t *depth;              /**< MR_BAND_DEPTH_BYTES, or NULL: no depth */
    uint32_t depth_bytes;         /**< size of the depth buffer */
    void *bin;                    /**< primitive store, 4-byte aligned */
    uint32_t bin_bytes;           /**< >= MR_BIN_MIN_BYTES */
} mr_target;

/* ------------------------------------------------------------------ */
/* Context. Full-sized so that boards declare it static; every field is   */
/* private to the core (layout may change between versions).            */
/* ------------------------------------------------------------------ */
/** @cond INTERNAL */
typedef struct mr_mat4 {
    mr_q16_t m[16]; /**< column-major */
} mr_mat4;

/** A 4x4 matrix of integer mantissa-exponent pairs, one per element (mr_matrix.c, no C float): element
 * i is m[i] * 2^-e[i] with |m[i]| in [2^30, 2^31) (or m[i] == 0, e[i] == 0),
 * so every element keeps 31 significant bits whatever its magnitude
 * (2 / 4000, -2001, -222.2, 1e-6 alike). The projection stack. */
typedef struct mr_xmat4 {
    int32_t m[16]; /**< column-major mantissas */
    int8_t e[16];  /**< exponents */
} mr_xmat4;

/** The object-to-clip matrix prepared for the per-vertex transform
 * (mr_matrix_clip): clip[r] = round(sum_j (m[j*4+r] * v[j] >> sh[j*4+r])
 * * 2^-f[r]), 64-bit accumulation. */
typedef struct mr_clipmat {
    int32_t m[16];
    uint8_t sh[16];
    int8_t f[4];
} mr_clipmat;

typedef struct mr_light_state {
    mr_q16_t ambient[4], diffuse[4], specular[4];
    mr_q16_t position[4];   /**< eye space, as transformed when set */
    mr_q16_t spot_dir[3];   /**< eye space */
    mr_q16_t spot_exponent; /**< 0..128 */
    mr_q16_t spot_cutoff;   /**< degrees, 0..90 or 180 */
    mr_q30_t spot_cos_cutoff;
    mr_q16_t atten[3];      /**< constant, linear, quadratic */
    /** Derived when set (mr_light.c), read per vertex: */
    int32_t vp[3];          /**< positional: eye position / w, Q16;
                               directional: unit vector to the light, Q30 */
    mr_q30_t half_inf[3];   /**< directional: unit half vector for the
                               infinite viewer, normalize(vp + (0,0,1)) */
    mr_q30_t spot_unit[3];  /**< normalized spot_dir */
    mr_q16_t att_const;     /**< 1 / atten[0] (saturated) */
    mr_q16_t prod[2][3][3]; /**< [face][ambient, diffuse, specular][rgb]:
                               light colour * material colour, Q16,
                               clamped to +-2048 */
    uint8_t flags;          /**< MR_LF_* in mr_light.c */
    uint8_t spec_on;        /**< bit f: prod[f][2] is not all zero */
} mr_light_state;

typedef struct mr_material_state {
    mr_q16_t ambient[4], diffuse[4], specular[4], emission[4];
    mr_q16_t shininess; /**< 0..128 */
    mr_q16_t scene[3];  /**< derived: emission + model ambient * ambient */
} mr_material_state;

typedef struct mr_state {
    mr_mat4 modelview[MR_MODELVIEW_DEPTH];
    mr_xmat4 projection[MR_PROJECTION_DEPTH]; /**< integer mantissa + exponent per element */
    uint8_t mv_top, proj_top, matrix_mode;
    uint8_t cull_face, front_face, shade_model, provoking, persp_hint;
    uint32_t enables;           /**< bit (1 << cap) for caps < 16, lights at 16+ */
    mr_q16_t clear_color[4];
    mr_q16_t color[4];          /**< current colour */
    mr_q16_t normal[3];         /**< current normal (object space) */
    mr_light_state light[MR_MAX_LIGHTS];
    mr_material_state material[2];    /**< [0] front, [1] back */
    mr_q16_t model_ambient[4];
    uint8_t local_viewer, two_side;
    /** vertex arrays (mr_vertex_pointer and friends) */
    const mr_q16_t *vertex_ptr;
    const mr_q16_t *normal_ptr;
    const mr_q16_t *color_ptr;
    uint16_t vertex_count;      /**< elements in the arrays */
    uint8_t vertex_size;        /**< 3 or 4 components */
    uint8_t vertex_stride, normal_stride, color_stride; /**< in mr_q16_t units */
    uint8_t color_size;
#if MR_CFG_PHONG
    uint8_t phong;              /**< mr_shade_phong: per-fragment lighting */
#endif
} mr_state;

/** A vertex after transform and projection (private). */
typedef struct mr_pproj {
    uint16_t x_q4, y_q4; /**< window position (valid when outcode == 0) */
    uint16_t z16, invw_m;
    uint8_t invw_e, outcode;
    uint16_t bin[2];     /**< bin vertex lit for front/back faces, or 0xFFFF */
} mr_pproj;

/** An immediate-mode vertex between glVertex and binning (private). */
typedef struct mr_pvert {
    mr_pproj p;
    mr_q16_t obj[4];     /**< object coordinates */
    mr_q16_t normal[3];  /**< object-space normal */
    mr_q16_t color[4];   /**< current colour */
    mr_q16_t clip[4];    /**< clip coordinates */
} mr_pvert;

/** Post-transform cache entry for indexed drawing (private). */
typedef struct mr_vcache_entry {
    uint16_t key;        /**< array index; 0xFFFF = empty (no index) */
    mr_pproj p;
} mr_vcache_entry;
/** @endcond */

/** Counters of the last frame (for tests and benchmarks). */
typedef struct mr_stats {
    uint32_t passes;         /**< geometry passes (1 unless the bin overflowed) */
    uint32_t vertices_transformed; /**< vertices transformed to clip space */
    uint32_t vertices_lit;   /**< vertices run through the lighting equation */
    uint32_t prims_in;       /**< primitives submitted */
    uint32_t prims_binned;   /**< primitives stored (after cull/clip) */
    uint32_t bin_high_bytes; /**< most bin bytes used in a pass */
    uint32_t bands;          /**< bands handed out */
} mr_stats;

/** The draw callback: issues the frame's GL calls (possibly once per
 * geometry pass, see mr_render_frame). */
typedef void (*mr_draw_fn)(mr_ctx *ctx, void *user);
/** Starts sending a finished band. Returns 0, or < 0 to abort the frame. */
typedef int (*mr_flush_fn)(void *user, const mr_band *band);
/** Blocks until colour buffer `buffer_index` is free again (DMA done). */
typedef void (*mr_wait_fn)(void *user, int buffer_index);

/** @cond INTERNAL */
#if MR_CFG_RAYCAST
/** Ray casting objects (mr_ray.c, private). Eye space, fixed when given. */
typedef struct mr_ray_obj {
    uint8_t kind;           /**< MR_RAY_SPHERE / MR_RAY_PLANE (mr_ray.c) */
    uint8_t lit, lights;    /**< MR_LIGHTING and the enabled lights when given */
    mr_q16_t c[3];          /**< sphere centre, eye space, Q16 */
    mr_q30_t n[3];          /**< plane unit normal, eye space, Q30 */
    mr_q16_t r;             /**< sphere radius / plane offset (n.x = r), Q16 */
    mr_q16_t refl;          /**< mirror reflectivity 0..1, Q16 */
    mr_material_state mat;  /**< the front material when given */
} mr_ray_obj;
typedef struct mr_ray_state {
    uint8_t on, shadows, depth, nobj;
    mr_ray_obj obj[MR_RAY_MAX_OBJECTS];
} mr_ray_state;
#endif

#if MR_CFG_STATE_SNAPSHOT && !defined(MR_SNAPSHOT_BYTES)
/* GL's initial state (mr_config.h): the scalars and materials, one level
 * of each matrix stack, two distinct lights (light 0 differs from the
 * others, equal to each other) */
#define MR_SNAPSHOT_BYTES                                                     \
    (offsetof(mr_state, light) - offsetof(mr_state, mv_top) + sizeof(mr_state) - \
     offsetof(mr_state, material) + sizeof(mr_mat4) + sizeof(mr_xmat4) +         \
     (MR_MAX_LIGHTS > 1 ? 2u : 1u) * sizeof(mr_light_state))
#endif

struct mr_ctx {
    mr_state st;
    mr_target tgt;
#if MR_CFG_STATE_SNAPSHOT
    /** The GL state of the frame start (mr_frame.c), restored before each
     * geometry pass, compact: only the live matrix stack levels, a light
     * equal to the one before it as a bit of snap_lights. Its first
     * MR_SNAPSHOT_BYTES are here, the rest (snap_spill bytes, a multiple
     * of 4) at the top of the bin for the frame. */
    uint32_t snap[MR_SNAPSHOT_BYTES / 4];
    uint16_t snap_spill;
    uint8_t snap_lights;         /**< bit i: light i stored, else = light i-1 */
    uint8_t snap_ok;             /**< the whole snapshot is stored */
#endif
    uint32_t bin_bytes;          /**< bin bytes of a pass: tgt.bin_bytes - snap_spill */
    mr_q16_t frame_clear[3];     /**< clear colour of the frame start */
    uint32_t frame_enables;      /**< enables of the frame start */
    /** derived from the state */
    mr_clipmat mvp;         /**< projection * modelview, for mr_matrix_clip */
    mr_q16_t nmat[9];       /**< inverse transpose of the modelview 3x3, Q16 */
    uint8_t derived_dirty;
    /** immediate mode */
    uint8_t in_begin, imm_mode, imm_parity;
    uint16_t imm_count;
    mr_pvert imm[MR_IMM_KEEP];
    mr_pvert imm_first;
    /** indexed drawing */
    mr_vcache_entry vcache[MR_VCACHE_SIZE];
    /** bin */
    uint16_t bin_vcap, bin_pcap; /**< capacities */
    uint16_t bin_vn, bin_pn;     /**< used */
    uint8_t bin_full;
    uint32_t raster_flags;       /**< flags of the last state record binned */
    /** frame */
    int16_t pass_y0, pass_y1;    /**< rows binned by this pass */
    int16_t band_y;              /**< next band's first row */
    uint8_t in_frame, cur_buf;
    mr_draw_fn draw;
    void *draw_user;
    mr_band band;
    int frame_status;
    int error;                   /**< first GL-style error since mr_get_error */
    mr_stats stats;
    /** Row ranges of groups of consecutive bin primitives, made after each
     * pass (mr_frame.c) so that a band skips the groups it does not touch;
     * flags = the raster flags in effect at the group's first primitive. */
    uint16_t grp_size, grp_count;
    struct {
        int16_t row0, row1;
        uint32_t flags;
    } grp[MR_BIN_GROUPS];
    /** The pass's groups by first row (grp_order) and, as the bands go
     * down, those started and not yet finished, in bin order (grp_live):
     * a band visits only groups that touch its rows. */
    uint8_t grp_order[MR_BIN_GROUPS], grp_live[MR_BIN_GROUPS];
    uint8_t grp_next, grp_nlive;
    int16_t grp_row;             /**< row_hi of the last band of the pass */
    uint8_t *prim_rows;          /**< the pass's per-primitive rows, or NULL */
    uint16_t *prim_order, *prim_live, *row_start; /**< mr_frame.c, or NULL */
    uint16_t live_n, live_v;     /**< prim_live entries; first row byte not started */
    void *tc_mem;                /**< the pass's triangle setup cache */
    uint32_t tc_n;               /**< its entries */
    uintptr_t clear_w565;        /**< clear_rgb's RGB565 word (mr_raster_clear_word) */
    uint8_t clear_rgb[3];        /**< frame_clear as 8-bit RGB */
    uint8_t walk;                /**< the pass's bands use mr_raster_walk (mr_frame.c) */
    uint8_t rows_sh;             /**< the pass's row byte shift (mr_frame.c rows_shift) */
#if MR_CFG_RAYCAST
    mr_ray_state ray;            /**< mr_ray.c; reset at each pass start */
#endif
#if MR_CFG_PHONG
    uint16_t phong_mat;          /**< mr_phong.c: last material block binned */
#endif
#if MR_CFG_AA
    /** mr_aa.c: 2x2 supersampling (mr_set_aa). While a frame runs with
     * active set, tgt describes the sample frame (2 w x 2 h, RGB888 in
     * the scratch) and out holds the caller's target. */
    struct {
        uint8_t on, active;
        uint16_t rows;           /**< pixel rows per resolved chunk */
        void *scratch;
        uint32_t bytes;
        mr_target out;
    } aa;
#endif
};
/** @endcond */

/* ------------------------------------------------------------------ */
/* Setup and frames                                                     */
/* ------------------------------------------------------------------ */
/** Initializes ctx with GL's default state for the given target (copied
 * into ctx; the buffers it names stay the caller's and must outlive ctx).
 * Calling it again resets ctx, state included, for a new target. Returns 0, MR_E_CONFIG (NULL
 * argument, size, band_rows, format or color_count out of range) or
 * MR_E_BUFFER_SMALL (a buffer NULL, misaligned or smaller than the
 * MR_BAND_COLOR_BYTES / MR_BAND_DEPTH_BYTES / MR_BIN_MIN_BYTES it needs);
 * docs/input-ranges.md lists every case. */
int mr_init(mr_ctx *ctx, const mr_target *target);
/** Renders a frame: runs draw() (again per group of bands if the bin is too
 * small), rasterizes band by band, hands each band to flush(). With two
 * colour buffers wait() is called before a buffer is reused (may be NULL
 * when flush completes synchronously; flush may be NULL too). Returns 0,
 * MR_E_INVALID_OPERATION (draw NULL, or called inside a frame or from the
 * draw callback), MR_E_FLUSH (flush returned < 0: the frame stops there,
 * ctx stays usable) or MR_E_BIN_TOO_SMALL (one pixel row needs more
 * primitives than the bin holds: drawn with what fitted). GL-style errors
 * of the draw callback are read with mr_get_error, not returned here. */
int mr_render_frame(mr_ctx *ctx, mr_draw_fn draw, void *draw_user,
                    mr_flush_fn flush, mr_wait_fn wait, void *io_user);
/** Band loop form (u8g2 style):
 *   mr_frame_begin(ctx, draw, user);
 *   for (const mr_band *b; (b = mr_next_band(ctx)) != NULL; ) send(b);
 *   err = mr_frame_end(ctx);
 * The descriptor and its pixels stay valid until the next mr_next_band
 * (with two colour buffers: until the one after). */
int mr_frame_begin(mr_ctx *ctx, mr_draw_fn draw, void *draw_user);
/** The next band, fully drawn (top to bottom), or NULL after the last band
 * and outside a frame. */
const mr_band *mr_next_band(mr_ctx *ctx);
/** Ends the band loop (also after an early stop). Returns 0,
 * MR_E_INVALID_OPERATION (no frame begun) or MR_E_BIN_TOO_SMALL, as
 * mr_render_frame. */
int mr_frame_end(mr_ctx *ctx);
/** The first error recorded since the last call, then clears it. */
int mr_get_error(mr_ctx *ctx);
/** Counters of the last frame (valid until the next frame begins). */
const mr_stats *mr_get_stats(const mr_ctx *ctx);

/* ------------------------------------------------------------------ */
/* State. Every call here (and in the Matrices, Lighting and Geometry     */
/* sections) records, for mr_get_error: MR_E_INVALID_ENUM for a value     */
/* not in its list, MR_E_INVALID_OPERATION between mr_begin and mr_end    */
/* (except where said), and then changes nothing.                        */
/* ------------------------------------------------------------------ */
/** glEnable: turns on capability `cap` (an enum mr_cap, or MR_LIGHT0 + i).
 * Records MR_E_INVALID_ENUM for another value. */
void mr_enable(mr_ctx *ctx, int cap);
void mr_disable(mr_ctx *ctx, int cap);             /**< glDisable: as mr_enable, turns off */
/** glIsEnabled: 1 if `cap` is on, 0 if off or not a capability (records
 * nothing). */
int mr_is_enabled(const mr_ctx *ctx, int cap);
/** glCullFace: which faces MR_CULL_FACE drops: MR_FRONT, MR_BACK (default)
 * or MR_FRONT_AND_BACK. */
void mr_cull_face(mr_ctx *ctx, int face);
/** glFrontFace: MR_CCW (default) or MR_CW triangles in window space are
 * front faces. */
void mr_front_face(mr_ctx *ctx, int dir);
/** glShadeModel: MR_SMOOTH (default) or MR_FLAT. */
void mr_shade_model(mr_ctx *ctx, int model);
/** glProvokingVertex: MR_LAST_VERTEX_CONVENTION (default, GL 1.x) or
 * MR_FIRST_VERTEX_CONVENTION. */
void mr_provoking_vertex(mr_ctx *ctx, int conv);
/** glHint(GL_PERSPECTIVE_CORRECTION_HINT): MR_NICEST (default) or
 * MR_FASTEST (affine colour interpolation). Built with
 * MR_CFG_PERSPECTIVE 0, both are affine. */
void mr_hint_perspective(mr_ctx *ctx, int mode);
/** glClearColor: the colour every band is cleared to before drawing
 * (Q16, 0..1 per channel; default 0, 0, 0, 0). Alpha is stored, unused. */
void mr_clear_color(mr_ctx *ctx, mr_q16_t r, mr_q16_t g, mr_q16_t b, mr_q16_t a);

/* ------------------------------------------------------------------ */
/* Matrices (mr_matrix.c). Angles in degrees; all Q16.                   */
/* ------------------------------------------------------------------ */
/** glMatrixMode: the stack the following matrix calls act on,
 * MR_MODELVIEW (default) or MR_PROJECTION. */
void mr_matrix_mode(mr_ctx *ctx, int mode);
void mr_load_identity(mr_ctx *ctx);         /**< glLoadIdentity: current = I */
/** glLoadMatrix: current = m (16 x Q16, column-major: m[col * 4 + row]). */
void mr_load_matrix(mr_ctx *ctx, const mr_q16_t m[16]);
/** glMultMatrix: current = current * m (m as for mr_load_matrix). */
void mr_mult_matrix(mr_ctx *ctx, const mr_q16_t m[16]);
/** glPushMatrix: duplicates the top of the current stack; records
 * MR_E_STACK_OVERFLOW when it is full (MR_MODELVIEW_DEPTH /
 * MR_PROJECTION_DEPTH matrices). */
void mr_push_matrix(mr_ctx *ctx);
/** glPopMatrix: drops the top; records MR_E_STACK_UNDERFLOW when only one
 * matrix is left. */
void mr_pop_matrix(mr_ctx *ctx);
/** glTranslate: current = current * T(x, y, z) (Q16 units of the current
 * space). */
void mr_translate(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z);
/** glRotate: current = current * R, a rotation by `deg` degrees (Q16, any
 * value; counter-clockwise looking down the axis towards the origin)
 * about the axis (x, y, z), which is normalized here; a zero axis
 * leaves the matrix unchanged. */
void mr_rotate(mr_ctx *ctx, mr_q16_t deg, mr_q16_t x, mr_q16_t y, mr_q16_t z);
/** glScale: current = current * S(x, y, z) (Q16 factors). */
void mr_scale(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z);
/** glFrustum: multiplies by the perspective matrix of the view volume
 * left, right, bottom, top at the near plane, near and far distances (Q16
 * eye units). Records MR_E_INVALID_VALUE when near <= 0, far <= 0,
 * left == right, bottom == top or near == far. */
void mr_frustum(mr_ctx *ctx, mr_q16_t l, mr_q16_t r, mr_q16_t b, mr_q16_t t,
                mr_q16_t n, mr_q16_t f);
/** glOrtho: multiplies by the parallel projection of the box left..right,
 * bottom..top, -near..-far (Q16 eye units). Records MR_E_INVALID_VALUE
 * when left == right, bottom == top or near == far. */
void mr_ortho(mr_ctx *ctx, mr_q16_t l, mr_q16_t r, mr_q16_t b, mr_q16_t t,
              mr_q16_t n, mr_q16_t f);
/** gluPerspective: multiplies by a symmetric perspective matrix with
 * vertical field of view `fovy_deg` degrees (0 < fovy < 180), `aspect` =
 * width / height (> 0) and near / far distances (> 0, different), all Q16.
 * Records MR_E_INVALID_VALUE otherwise. */
void mr_perspective(mr_ctx *ctx, mr_q16_t fovy_deg, mr_q16_t aspect,
                    mr_q16_t n, mr_q16_t f);
/** gluLookAt: multiplies by the viewing matrix of an eye at (ex, ey, ez)
 * looking at (cx, cy, cz) with up direction (ux, uy, uz), all Q16. */
void mr_look_at(mr_ctx *ctx, mr_q16_t ex, mr_q16_t ey, mr_q16_t ez,
                mr_q16_t cx, mr_q16_t cy, mr_q16_t cz,
                mr_q16_t ux, mr_q16_t uy, mr_q16_t uz);
/** Copies the current matrix of a mode (MR_MODELVIEW / MR_PROJECTION) to
 * out, column-major Q16 (like glGetFloatv). The projection matrix is held
 * at higher precision internally and is rounded to Q16 (half up,
 * saturated) here. Another mode leaves out untouched. */
void mr_get_matrix(const mr_ctx *ctx, int mode, mr_q16_t out[16]);

/* ------------------------------------------------------------------ */
/* Lighting (mr_light.c)                                                 */
/* ------------------------------------------------------------------ */
/** glLightv: sets parameter `pname` (MR_AMBIENT to MR_QUADRATIC_ATTENUATION,
 * see enum mr_pname for the components, formats and ranges) of light
 * `light` (MR_LIGHT0 + i or just i, i < MR_MAX_LIGHTS) from v. Positions
 * and spot directions are transformed by the current modelview, as in GL.
 * Defaults as GL: light 0 diffuse and specular white, the others black;
 * position (0, 0, 1, 0). Records MR_E_INVALID_ENUM (light or pname),
 * MR_E_INVALID_VALUE (out of range). */
void mr_lightv(mr_ctx *ctx, int light, int pname, const mr_q16_t *v);
/** glLight: the scalar parameters MR_SPOT_EXPONENT, MR_SPOT_CUTOFF and the
 * three attenuations, as mr_lightv with one value. */
void mr_light(mr_ctx *ctx, int light, int pname, mr_q16_t v);
/** glLightModelv: MR_LIGHT_MODEL_AMBIENT (4 x Q16), MR_LIGHT_MODEL_LOCAL_VIEWER
 * or MR_LIGHT_MODEL_TWO_SIDE (v[0] non-zero = on); another pname records
 * MR_E_INVALID_ENUM. */
void mr_light_modelv(mr_ctx *ctx, int pname, const mr_q16_t *v);
/** glLightModel: the scalar ones, MR_LIGHT_MODEL_LOCAL_VIEWER and
 * MR_LIGHT_MODEL_TWO_SIDE (non-zero = on). */
void mr_light_model(mr_ctx *ctx, int pname, mr_q16_t v);
/** glMaterialv: sets MR_AMBIENT, MR_DIFFUSE, MR_SPECULAR, MR_EMISSION,
 * MR_AMBIENT_AND_DIFFUSE (4 x Q16 RGBA) or MR_SHININESS (0..128) of face
 * MR_FRONT, MR_BACK or MR_FRONT_AND_BACK. Allowed between mr_begin and
 * mr_end, as in GL. Defaults as GL: ambient 0.2, diffuse 0.8, specular
 * and emission 0, shininess 0. Records MR_E_INVALID_ENUM (face, pname),
 * MR_E_INVALID_VALUE (shininess out of range). */
void mr_materialv(mr_ctx *ctx, int face, int pname, const mr_q16_t *v);
/** glMaterial: the scalar MR_SHININESS (0..128, Q16), as mr_materialv. */
void mr_material(mr_ctx *ctx, int face, int pname, mr_q16_t v);

/* ------------------------------------------------------------------ */
/* Geometry                                                              */
/* ------------------------------------------------------------------ */
/** glColor4: the current colour (Q16, 0..1 per channel; default white),
 * used for the following vertices when MR_LIGHTING is off. Allowed
 * between mr_begin and mr_end. */
void mr_color4(mr_ctx *ctx, mr_q16_t r, mr_q16_t g, mr_q16_t b, mr_q16_t a);
/** glNormal3: the current normal (object space, Q16; default (0, 0, 1)),
 * transformed by the inverse transpose of the modelview. Not normalized
 * unless MR_NORMALIZE is on. Allowed between mr_begin and mr_end. */
void mr_normal3(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z);
/** glBegin: starts a primitive of `mode` (an enum mr_prim). Only in the
 * draw callback and not already inside mr_begin (else
 * MR_E_INVALID_OPERATION); MR_E_INVALID_ENUM for another mode. */
void mr_begin(mr_ctx *ctx, int mode);
/** glVertex3: a vertex at object coordinates (x, y, z, 1), Q16, with the
 * current colour and normal. Only between mr_begin and mr_end (else
 * MR_E_INVALID_OPERATION). */
void mr_vertex3(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z);
/** glVertex4: a homogeneous vertex (x, y, z, w), Q16; otherwise as
 * mr_vertex3. */
void mr_vertex4(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z, mr_q16_t w);
/** glEnd: ends the primitive (closes a line loop); incomplete trailing
 * vertices are dropped. MR_E_INVALID_OPERATION without mr_begin. */
void mr_end(mr_ctx *ctx);
/** Arrays for mr_draw_elements / mr_draw_arrays. `count` elements of `size`
 * components, `stride` in mr_q16_t units (0 = tightly packed). Pass NULL
 * normals/colours to use the current normal/colour. Arrays may be const
 * data in flash; they must stay valid until the frame has rendered.
 * Vertex array: size 3 or 4, stride 0 or size..255, count 0..65535
 * elements; MR_E_INVALID_VALUE otherwise, MR_E_INVALID_OPERATION inside
 * mr_begin. */
void mr_vertex_pointer(mr_ctx *ctx, int size, int stride, const mr_q16_t *p,
                       int count);
/** Normal array: 3 components per element, stride 0 or 3..255 (see
 * mr_vertex_pointer); NULL = the current normal for every element. */
void mr_normal_pointer(mr_ctx *ctx, int stride, const mr_q16_t *p);
/** Colour array: `size` (3 or 4; alpha 1 for 3) components per element,
 * Q16 0..1 (see mr_vertex_pointer); NULL = the current colour. */
void mr_color_pointer(mr_ctx *ctx, int size, int stride, const mr_q16_t *p);
/** glDrawElements: a primitive of `mode` (an enum mr_prim) through
 * `count` indices into the arrays. Each shared vertex is transformed once
 * per frame while its index stays in the MR_VCACHE_SIZE cache. In the
 * draw callback only, with a vertex array set (else
 * MR_E_INVALID_OPERATION); an index >= the array's count or count < 0
 * records MR_E_INVALID_VALUE. */
void mr_draw_elements(mr_ctx *ctx, int mode, int count, const uint16_t *indices);
/** glDrawArrays: as mr_draw_elements with the indices first to first +
 * count - 1 (first, count >= 0, first + count <= 65536). */
void mr_draw_arrays(mr_ctx *ctx, int mode, int first, int count);

/* ------------------------------------------------------------------ */
/* 2D overlay layer (mr_draw2d.c, clippers in mr_clip.c)                 */
/* ------------------------------------------------------------------ */
/* Screen-space drawing for HUD boxes, gauges and wireframes, issued inside
 * the draw callback like the 3D calls. The primitives are binned in
 * submission order (drawn over what was submitted before, under what comes
 * after), ignore depth (neither tested nor written), are flat coloured
 * (8-bit R, G, B) and follow the Lines rule of the CONVENTIONS block, so a
 * clipped line covers exactly the pixels of the unclipped one. Y is down,
 * pixel (i, j) covers [i, i+1) x [j, j+1). Coordinates outside
 * [-32768, 32767] px (Q4: [-2^19, 2^19)) record MR_E_INVALID_VALUE and
 * draw nothing (x, y of the rectangle calls likewise; w, h any >= 0).
 * Calls outside the draw callback or inside mr_begin/mr_end record
 * MR_E_INVALID_OPERATION. Bin cost: a line 3 vertex slots + 1 primitive,
 * a point or filled box 1 slot + 1 primitive, an outline up to 4 boxes,
 * plus a state record when switching between 3D and 2D. */

/** Line between the centres of pixels (x0, y0) and (x1, y1); covers the
 * first pixel, not the last (see Lines). Clipped with Cohen-Sutherland. */
void mr_draw2d_line_px(mr_ctx *ctx, int x0, int y0, int x1, int y1,
                       uint8_t r, uint8_t g, uint8_t b);
/** The same with sub-pixel endpoints in 1/16 px (Q4 as int32): the centre
 * of pixel (i, j) is (16 i + 8, 16 j + 8). */
void mr_draw2d_line_q4(mr_ctx *ctx, int32_t x0, int32_t y0, int32_t x1,
                       int32_t y1, uint8_t r, uint8_t g, uint8_t b);
/** One pixel (x, y). */
void mr_draw2d_point(mr_ctx *ctx, int x, int y, uint8_t r, uint8_t g,
                     uint8_t b);
/** Outline of the pixels [x, x+w) x [y, y+h): the 1-pixel border, that is the
 * pixels of the closed line loop through the four corner pixel centres
 * (binned as up to four boxes). w or h == 0 draws nothing; < 0 records
 * MR_E_INVALID_VALUE. */
void mr_draw2d_rect(mr_ctx *ctx, int x, int y, int w, int h, uint8_t r,
                    uint8_t g, uint8_t b);
/** Every pixel of [x, x+w) x [y, y+h) (clipped to the frame); w or h as
 * for mr_draw2d_rect. */
void mr_draw2d_fill_rect(mr_ctx *ctx, int x, int y, int w, int h, uint8_t r,
                         uint8_t g, uint8_t b);

/** The 2D clippers. A window is a closed rectangle of whole pixels
 * (inclusive pixel indices); a segment's endpoints are in units of
 * 2^-frac_bits px (frac_bits 0 = integer px, 4 = Q4), so the window covers
 * [xmin << f, ((xmax + 1) << f) - 1] in those units. Every coordinate and
 * window bound (in those units) must lie in [-MR_CLIP2D_LIMIT,
 * MR_CLIP2D_LIMIT]. Both clip s in place and return 1 (s now lies in the
 * window: each new end is the exact intersection rounded to the nearest
 * unit, half up), 0 (no point of s is inside: s unchanged), or
 * MR_E_INVALID_VALUE. Accept / reject is exact (rational arithmetic). */
typedef struct mr_win2d {
    /** @{ */
    int32_t xmin, ymin, xmax, ymax; /**< inclusive pixel indices */
    /** @} */
} mr_win2d;
/** A segment for the 2D clippers, endpoints in 2^-frac_bits px. */
typedef struct mr_seg2d {
    /** @{ */
    int32_t x0, y0, x1, y1; /**< first end (x0, y0), second end (x1, y1) */
    /** @} */
} mr_seg2d;
#define MR_CLIP2D_MAX_FRAC 8 /**< largest frac_bits accepted */
#define MR_CLIP2D_LIMIT (1L << 29) /**< bound on coordinates, in frac_bits units */
/** Cohen-Sutherland: 4-bit outcodes, trivial accept / reject, shortens the
 * segment edge by edge (each intersection from the original line). */
int mr_clip2d_cs(const mr_win2d *win, int frac_bits, mr_seg2d *s);
/** Liang-Barsky: one parametric pass giving t0 <= t1, then both new ends
 * from the original segment (no re-execution). */
int mr_clip2d_lb(const mr_win2d *win, int frac_bits, mr_seg2d *s);

/* ------------------------------------------------------------------ */
/* Extensions (each compiled in by its MR_CFG_* option, mr_config.h)      */
/* ------------------------------------------------------------------ */
#if MR_CFG_RAYCAST
/** Ray casting (mr_ray.c), a frame-level mode set from the draw callback
 * (its state is reset at the start of every geometry pass, like the bin):
 * with mr_raycast(ctx, 1) every band is first drawn by casting one ray
 * per pixel centre from the eye (the projection at the end of the draw
 * callback, perspective or orthographic, inverted) against the objects
 * given during the draw, shaded by the GL lighting equation
 * (mr_light_vertex) at the nearest hit with the object's material and
 * the MR_LIGHTING / MR_LIGHTi enables of the time it was given (the light
 * parameters: as at the end of the draw callback); missed pixels keep the
 * clear colour. Hits write the depth buffer (when there is one), and the
 * frame's rasterized primitives are drawn over it as usual.
 * Objects are in object coordinates, transformed by the current modelview
 * (spheres: uniform scale assumed; radius scaled by the length of the
 * first column), and take the current front material and a mirror
 * reflectivity refl in [0, 1] (Q16). Up to MR_RAY_MAX_OBJECTS per frame;
 * more is MR_E_INVALID_VALUE. */
void mr_raycast(mr_ctx *ctx, int on);
/** Shadow rays: an enabled light blocked by an object between the hit
 * point and the light gives only its ambient term there. */
void mr_raycast_shadows(mr_ctx *ctx, int on);
/** Mirror reflection depth 0..MR_RAY_MAX_DEPTH (0: none). Colour at a hit
 * = (1 - refl) * local + refl * colour along the reflected ray (the clear
 * colour when it escapes; local colour only at the last level). */
void mr_raycast_reflect(mr_ctx *ctx, int depth);
/** Sphere of centre (x, y, z) and radius r > 0. */
void mr_ray_sphere(mr_ctx *ctx, mr_q16_t x, mr_q16_t y, mr_q16_t z, mr_q16_t r,
                   mr_q16_t refl);
/** Plane of the points with a x + b y + c z + d = 0 (as glClipPlane),
 * (a, b, c) not zero. Lit on the side facing the ray. */
void mr_ray_plane(mr_ctx *ctx, mr_q16_t a, mr_q16_t b, mr_q16_t c, mr_q16_t d,
                  mr_q16_t refl);
#endif
#if MR_CFG_PHONG
/** Per-fragment lighting for the triangles drawn from now on (state, like
 * mr_shade_model; on only has an effect with MR_LIGHTING): eye-space
 * normals (and positions) are interpolated across each triangle and the
 * GL lighting equation is evaluated at every pixel (this overrides
 * MR_FLAT). Light parameters are read when the bands are drawn (as at the
 * end of the draw callback); the material and light enables are the
 * draw's. Details: core/mr_phong.c, docs/scene-extensions.md. */
void mr_shade_phong(mr_ctx *ctx, int on);
#endif
/** @{ */
/** Antialiasing (MR_CFG_AA, mr_aa.c) scratch sizes: bytes of sample
 * buffer per `rows` pixel rows of a `w` px wide frame, with a depth
 * buffer (MR_AA_SCRATCH_BYTES: 2 x 2 samples of RGB888 + 16-bit depth,
 * 20 bytes per pixel) and without one (MR_AA_SCRATCH_BYTES_NODEPTH: 12). */
#define MR_AA_SCRATCH_BYTES(w, rows) ((uint32_t)(w) * (uint32_t)(rows) * 20u)
#define MR_AA_SCRATCH_BYTES_NODEPTH(w, rows) ((uint32_t)(w) * (uint32_t)(rows) * 12u)
/** @} */
/** Largest frame width and height with antialiasing on, px (the sample
 * frame is twice as large and must fit Q12.4). */
#define MR_AA_MAX_FRAME_PX 2048
#if MR_CFG_AA
/** Antialiasing by 2 x 2 ordered-grid supersampling, resolved per band
 * (call between frames, after mr_init; mr_init turns it off). samples 4
 * turns it on, 0 or 1 off (scratch then unused). With it on, every frame
 * is rasterized from the same bin at twice the width and height (the
 * viewport is scaled, so geometry is computed once; sample centres at
 * pixel offsets 1/4 and 3/4), into the caller's scratch: RGB888 colour
 * plus 16-bit depth per sample when the target has a depth buffer. Each
 * band is drawn in chunks of as many pixel rows as the scratch holds
 * (at least one: MR_AA_SCRATCH_BYTES(w, 1)), each chunk box-filtered
 * (the rounded mean of its 4 samples per channel) into the band in the
 * target format (ordered dither as MR_DITHER at the frame start). Lines
 * are drawn 2 samples (1 px) wide, points and 2D boxes as their 2 x 2
 * samples, so all primitives, the 2D overlay layer, Phong and ray casting
 * are antialiased. The picture is bit-identical for every band height,
 * bin and scratch size. Returns 0, MR_E_INVALID_VALUE (samples not 0, 1
 * or 4), MR_E_INVALID_OPERATION (inside a frame), MR_E_CONFIG (frame
 * larger than MR_AA_MAX_FRAME_PX) or MR_E_BUFFER_SMALL (scratch NULL, not
 * 4-byte aligned or smaller than one pixel row needs). */
int mr_set_aa(mr_ctx *ctx, int samples, void *scratch, uint32_t bytes);
#endif

/* ------------------------------------------------------------------ */
/* Pixel format helpers                                                  */
/* ------------------------------------------------------------------ */
/** Expands pixel x (0-based) of a band row `row` in format f (an enum
 * mr_format) to 8-bit R, G, B, as the host tools do for PPM output: each
 * channel scaled to 0..255 (RGB565 5/6 bits replicated, GRAY4 level i as
 * i * 0x11, MONO1 0 or 255). */
void mr_format_unpack(int f, const void *row, int x, uint8_t rgb[3]);

#ifdef __cplusplus
}
#endif
#endif /* MICRORASTER_H */
