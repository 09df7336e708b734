/*
 * mr_frame.c - context setup, GL-style state calls, and the frame loop:
 * geometry passes into the bin, then band by band rasterization.
 *
 * Pass invariant: a pass binning rows [pass_y0, pass_y1) holds, in
 * submission order, every primitive that touches any of those rows. When the
 * bin fills up, the pass is re-run over half as many rows (down to one row),
 * so every pixel row always sees all of its primitives: the image does not
 * depend on the bin capacity or on the band height.
 */
#include <stddef.h>
#include "mr_internal.h"

const char *mr_strerror(int err)
{
    switch (err) {
    case MR_OK: return "no error";
    case MR_E_INVALID_ENUM: return "invalid enum argument";
    case MR_E_INVALID_VALUE: return "argument out of range";
    case MR_E_INVALID_OPERATION: return "call not allowed in this state (inside begin/end, or outside a frame)";
    case MR_E_STACK_OVERFLOW: return "matrix stack overflow (raise MR_MODELVIEW_DEPTH / MR_PROJECTION_DEPTH)";
    case MR_E_STACK_UNDERFLOW: return "matrix stack underflow (pop without push)";
    case MR_E_BIN_TOO_SMALL: return "bin too small: one pixel row needs more primitives than the bin holds (raise target.bin_bytes)";
    case MR_E_FLUSH: return "the flush callback failed (display did not accept the band)";
    case MR_E_CONFIG: return "invalid target: check width/height 1..4096, band_rows 1..height, format compiled into MR_CFG_FORMATS, colour_count 1 or 2";
    case MR_E_BUFFER_SMALL: return "a target buffer is smaller than MR_BAND_COLOR_BYTES / MR_BAND_DEPTH_BYTES / MR_BIN_MIN_BYTES";
    default: return "unknown error";
    }
}

static void state_defaults(mr_state *st)
{
    mr_state z = {0};
    *st = z;
    mr_matrix_init(st);
    st->enables = MR_CAP_BIT(MR_DITHER); /* GL: dither is on by default */
    st->cull_face = MR_BACK;
    st->front_face = MR_CCW;
    st->shade_model = MR_SMOOTH;
    st->provoking = MR_LAST_VERTEX_CONVENTION;
    st->persp_hint = MR_NICEST;
    st->color[0] = st->color[1] = st->color[2] = st->color[3] = MR_Q16_ONE;
    st->normal[2] = MR_Q16_ONE;
    mr_light_init(st);
}

int mr_init(mr_ctx *ctx, const mr_target *t)
{
    static const mr_ctx zero;
    if (ctx == NULL || t == NULL)
        return MR_E_CONFIG;
    *ctx = zero;
    if (t->width_px < 1 || t->width_px > MR_MAX_FRAME_PX || t->height_px < 1 ||
        t->height_px > MR_MAX_FRAME_PX || t->band_rows < 1 ||
        t->band_rows > t->height_px || t->format >= MR_FMT_COUNT ||
        !(MR_CFG_FORMATS & (1u << t->format)) || t->color_count < 1 ||
        t->color_count > 2)
        return MR_E_CONFIG;
    uint32_t need = MR_BAND_COLOR_BYTES(t->format, t->width_px, t->band_rows);
    if (t->color[0] == NULL || (t->color_count == 2 && t->color[1] == NULL) ||
        t->color_bytes < need)
        return MR_E_BUFFER_SMALL;
    if (t->depth != NULL && t->depth_bytes < MR_BAND_DEPTH_BYTES(t->width_px, t->band_rows))
        return MR_E_BUFFER_SMALL;
    if (t->bin == NULL || t->bin_bytes < MR_BIN_MIN_BYTES || ((uintptr_t)t->bin & 3u))
        return MR_E_BUFFER_SMALL;
    ctx->tgt = *t;
    state_defaults(&ctx->st);
    ctx->derived_dirty = MR_DIRTY_MVP | MR_DIRTY_NMAT;
    mr_bin_reset(ctx);
    return MR_OK;
}

int mr_get_error(mr_ctx *ctx)
{
    int e = ctx->error;
    ctx->error = MR_OK;
    return e;
}

const mr_stats *mr_get_stats(const mr_ctx *ctx)
{
    return &ctx->stats;
}

/* ------------------------------------------------------------------ */
/* State calls                                                          */
/* ------------------------------------------------------------------ */
static int cap_valid(int cap)
{
    return (cap >= MR_DEPTH_TEST && cap <= MR_DITHER) ||
           (cap >= MR_LIGHT0 && cap < MR_LIGHT0 + MR_MAX_LIGHTS);
}

static void set_cap(mr_ctx *ctx, int cap, int on)
{
    if (ctx->in_begin) {
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        return;
    }
    if (!cap_valid(cap)) {
        mr_set_error(ctx, MR_E_INVALID_ENUM);
        return;
    }
    if (on)
        ctx->st.enables |= MR_CAP_BIT(cap);
    else
        ctx->st.enables &= ~MR_CAP_BIT(cap);
}

void mr_enable(mr_ctx *ctx, int cap) { set_cap(ctx, cap, 1); }
void mr_disable(mr_ctx *ctx, int cap) { set_cap(ctx, cap, 0); }

int mr_is_enabled(const mr_ctx *ctx, int cap)
{
    return cap_valid(cap) && MR_ENABLED(ctx, cap);
}

/* Stores v into *field when it is one of the allowed values. */
static void set_enum(mr_ctx *ctx, uint8_t *field, int v, int lo, int hi)
{
    if (ctx->in_begin)
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
    else if (v < lo || v > hi)
        mr_set_error(ctx, MR_E_INVALID_ENUM);
    else
        *field = (uint8_t)v;
}

void mr_cull_face(mr_ctx *ctx, int face) { set_enum(ctx, &ctx->st.cull_face, face, MR_FRONT, MR_FRONT_AND_BACK); }
void mr_front_face(mr_ctx *ctx, int dir) { set_enum(ctx, &ctx->st.front_face, dir, MR_CCW, MR_CW); }
void mr_shade_model(mr_ctx *ctx, int m) { set_enum(ctx, &ctx->st.shade_model, m, MR_SMOOTH, MR_FLAT); }
void mr_provoking_vertex(mr_ctx *ctx, int c) { set_enum(ctx, &ctx->st.provoking, c, MR_LAST_VERTEX_CONVENTION, MR_FIRST_VERTEX_CONVENTION); }
void mr_hint_perspective(mr_ctx *ctx, int m) { set_enum(ctx, &ctx->st.persp_hint, m, MR_NICEST, MR_FASTEST); }

static mr_q16_t clamp01(mr_q16_t v)
{
    return v < 0 ? 0 : v > MR_Q16_ONE ? MR_Q16_ONE : v;
}

void mr_clear_color(mr_ctx *ctx, mr_q16_t r, mr_q16_t g, mr_q16_t b, mr_q16_t a)
{
    ctx->st.clear_color[0] = clamp01(r);
    ctx->st.clear_color[1] = clamp01(g);
    ctx->st.clear_color[2] = clamp01(b);
    ctx->st.clear_color[3] = clamp01(a);
}

/* ------------------------------------------------------------------ */
/* Frame loop                                                           */
/* ------------------------------------------------------------------ */
static uint8_t q16_to_u8(mr_q16_t v)
{
    return (uint8_t)(((int64_t)clamp01(v) * 255 + 0x8000) >> 16);
}

/* Rows a binned primitive can touch (triangles: conservative, as
 * mr_raster_tri; lines, points and boxes: the rows their records draw,
 * mr_line_rows). */
static void prim_rows(mr_ctx *ctx, const mr_bprim *p, int *r0, int *r1, uint32_t *others)
{
    unsigned kind = (unsigned)(p->v[0] >> MR_BK_SHIFT);
    if (kind != MR_BK_TRI) { /* the rows the record draws (mr_line.c) */
        mr_line_rows(ctx, p, r0, r1);
        ++*others;
        return;
    }
    const mr_bvert *bv = (const mr_bvert *)ctx->tgt.bin; /* mr_bin.c layout */
    int y0 = bv[p->v[0] & MR_BV_MASK].y_q4;
    int y1 = bv[p->v[1]].y_q4;
    int y2 = bv[p->v[2]].y_q4;
    int lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
    if (y2 < lo) lo = y2;
    if (y2 > hi) hi = y2;
    *r0 = (lo - 8 + 15) >> 4; /* as mr_raster_tri */
    *r1 = (hi - 8) >> 4;
}

/* The per-primitive rows (tcache_of) are bytes: rows relative to the
 * pass start, shifted right by rows_shift() so that the pass's last row
 * is <= 255. A primitive's pair [lo, hi] holds (r - pass_y0) >> shift of
 * every pass row r it touches (floors and clamps to 0..255 keep that), so
 * a band whose rows give [blo, bhi] the same way and hi < blo or lo > bhi
 * has none of them. With passes of up to 256 rows (shift 0) the pairs are
 * the exact rows clamped to the pass. */
static int rows_shift(const mr_ctx *ctx)
{
    int s = 0;
    while (((ctx->pass_y1 - ctx->pass_y0 - 1) >> s) > 255)
        s++;
    return s;
}

static uint8_t row_byte(int r, int y0, int sh)
{
    int d = r - y0;
    if (d < 0)
        return 0;
    d >>= sh;
    return (uint8_t)(d > 255 ? 255 : d);
}

/* Splits the pass's primitives into at most MR_BIN_GROUPS runs and
 * records the rows each run touches and the flags it starts with (and
 * each primitive's rows in `rows`, when not NULL). */
static void index_groups(mr_ctx *ctx, uint8_t *rows)
{
    uint16_t n = ctx->bin_pn;
    uint16_t g = (uint16_t)((n + MR_BIN_GROUPS - 1u) / MR_BIN_GROUPS);
    if (g == 0)
        g = 1;
    ctx->grp_size = g;
    ctx->grp_count = (uint16_t)((n + g - 1u) / g);
    int y0 = ctx->pass_y0, sh = rows_shift(ctx);
    uint32_t flags = 0;
    uint32_t states = 0, others = 0; /* records of state, of lines, points and boxes */
    for (uint16_t k = 0; k < ctx->grp_count; k++) {
        int lo = 32767, hi = -32768;
        uint16_t i0 = (uint16_t)(k * g), i1 = (uint16_t)(i0 + g > n ? n : i0 + g);
        ctx->grp[k].flags = flags;
        for (uint16_t i = i0; i < i1; i++) {
            const mr_bprim *p = mr_bin_prim(ctx, i);
            if ((unsigned)(p->v[0] >> MR_BK_SHIFT) == MR_BK_STATE) {
                states++;
                flags = (uint32_t)p->v[1] | ((uint32_t)p->v[2] << 16);
                if (rows) { /* never skipped */
                    rows[2u * i] = 0;
                    rows[2u * i + 1u] = 255;
                }
                continue;
            }
            int r0, r1;
            prim_rows(ctx, p, &r0, &r1, &others);
            if (rows) {
                rows[2u * i] = row_byte(r0, y0, sh);
                rows[2u * i + 1u] = row_byte(r1, y0, sh);
            }
            if (r0 < lo) lo = r0;
            if (r1 > hi) hi = r1;
        }
        ctx->grp[k].row0 = (int16_t)lo;
        ctx->grp[k].row1 = (int16_t)hi;
    }
    /* the walk (mr_raster_walk) saves about 45 instructions on a cached
     * triangle's visit and costs about 22 more on another primitive's
     * (x86-64, measured): it is used when the triangles are at least half
     * as many as the others (their visits are about as many per record) */
    ctx->walk = (uint8_t)(2u * (n - states - others) >= others);
}

/* The free bytes between the vertex slots and the primitive records of a
 * pass hold, when there is room, the rows of every primitive (so that a
 * band skips a primitive without reading its vertices), then the
 * primitive lists when the pass's bands use them (lists_pay) and the
 * triangle setup cache keeps at least min(n, MR_TCACHE_KEEP) of the n
 * entries it has without them, then the cache, up to MR_TCACHE_MAX
 * entries (mr_config.h). All are only speed: with a full bin they are
 * absent and the pixels are the same. The layout is the same every time
 * it is asked for in a pass. */
typedef char mr_grp_ids_fit[MR_BIN_GROUPS <= 255 ? 1 : -1]; /* grp_order, grp_live: uint8_t */
#define MR_TCACHE_KEEP 64u
/* The lists pay when the pass has many bands that each start at most
 * one row byte (1-row bands, measured): a band that starts several
 * scans all the primitives, more than the groups cost. */
static int lists_pay(const mr_ctx *ctx)
{
    int band = (int)ctx->tgt.band_rows;
    return band <= (1 << rows_shift(ctx)) && band * 4 <= ctx->pass_y1 - ctx->pass_y0;
}

/* Cache entries in the bytes [lo, hi): a power of two (entry id & (n -
 * 1), no division), at most MR_TCACHE_MAX. */
static uint32_t tcache_fit(uintptr_t lo, uintptr_t hi)
{
    uint32_t n = hi > lo ? (uint32_t)((hi - lo) / mr_raster_tcache_entry_bytes()) : 0u;
    if (n > MR_TCACHE_MAX)
        n = MR_TCACHE_MAX;
    while (n & (n - 1u))
        n &= n - 1u;
    return n;
}

static void tcache_of(mr_ctx *ctx, mr_tcache *tc, uint8_t **rows)
{
    uintptr_t lo = (uintptr_t)ctx->tgt.bin + (uint32_t)ctx->bin_vn * MR_BIN_VERT_BYTES;
    uintptr_t hi = (uintptr_t)ctx->tgt.bin + ctx->bin_bytes -
                   (uint32_t)ctx->bin_pn * MR_BIN_PRIM_BYTES;
    lo = (lo + 7u) & ~(uintptr_t)7u;
    /* first the rows of each primitive (2 bytes, index_groups), when they fit */
    uint32_t rb = ((uint32_t)ctx->bin_pn * 2u + 7u) & ~7u;
    *rows = NULL;
    if (hi > lo && hi - lo >= rb) {
        *rows = (uint8_t *)lo;
        lo += rb;
    }
    uint32_t n = tcache_fit(lo, hi);
    /* then, with the rows, the primitive lists (sort_by_rows) */
    uint32_t pb = ((uint32_t)ctx->bin_pn * 2u + 7u) & ~7u;
    uint32_t lb = (2u * pb + 257u * 2u + 7u) & ~7u;
    ctx->prim_order = NULL;
    if (*rows && ctx->bin_pn > 0 && hi > lo && hi - lo >= lb && lists_pay(ctx)) {
        uint32_t keep = n < MR_TCACHE_KEEP ? n : MR_TCACHE_KEEP;
        uint32_t m = tcache_fit(lo + lb, hi);
        if (m >= keep) {
            ctx->prim_order = (uint16_t *)(void *)lo;
            ctx->prim_live = (uint16_t *)(void *)(lo + pb);
            ctx->row_start = (uint16_t *)(void *)(lo + 2u * pb);
            lo += lb;
            n = m;
        }
    }
    /* then the cache in the rest */
    tc->mem = (void *)lo;
    tc->n = n;
    tc->stored = 0;
}

/* The primitive lists of a pass (when tcache_of found room): prim_order
 * holds the primitive indices sorted by first row byte (stable: in bin
 * order within a row byte), primitive i of first row byte v at
 * prim_order[row_start[v] .. row_start[v + 1]). As the bands go down,
 * prim_live holds, in bin order, the primitives started (first row byte
 * <= the band's last) and not finished (last row byte >= a band's first):
 * exactly those whose row bytes meet the band. State records (row bytes
 * 0 and 255) start with the first band and never finish, so walking
 * prim_live meets them in bin order and sets the flags of the
 * primitives after them as the bin does. */
static void sort_by_rows(mr_ctx *ctx, const uint8_t *rows)
{
    uint16_t *st = ctx->row_start, *o = ctx->prim_order;
    uint16_t n = ctx->bin_pn;
    for (int v = 0; v <= 256; v++)
        st[v] = 0;
    for (uint16_t i = 0; i < n; i++)
        st[rows[2u * i] + 1u]++;
    for (int v = 0; v < 256; v++)
        st[v + 1] = (uint16_t)(st[v + 1] + st[v]); /* <= n <= 0xFFFE */
    /* fill: st[v] is the next free slot of row byte v, and ends as the
     * start of v + 1; shift back after */
    for (uint16_t i = 0; i < n; i++)
        o[st[rows[2u * i]]++] = i;
    for (int v = 256; v > 0; v--)
        st[v] = st[v - 1];
    st[0] = 0;
    ctx->live_n = 0;
    ctx->live_v = 0; /* row bytes < live_v are started */
}

#if MR_CFG_STATE_SNAPSHOT
/* The snapshot (microraster.h, mr_ctx.snap) is a byte stream: position
 * pos < MR_SNAPSHOT_BYTES is ctx->snap, the rest the snap_spill bytes at
 * bin + ctx->bin_bytes. Pieces, in order: the scalars of mr_state from
 * mv_top up to the lights, everything from the materials to the end,
 * modelview levels 0..mv_top, projection levels 0..proj_top, then each
 * light whose bit in snap_lights is set. Levels above the tops are not
 * kept: a push writes a level before it is read, so they are dead. */
/* the two scalar pieces always fit in the context part, which is whole
 * words (mr_ctx.snap) */
typedef char mr_snap_head_fits[(offsetof(mr_state, light) - offsetof(mr_state, mv_top) +
                                sizeof(mr_state) - offsetof(mr_state, material)) <=
                                       MR_SNAPSHOT_BYTES && MR_SNAPSHOT_BYTES % 4u == 0 ? 1 : -1];
typedef char mr_snap_words[(offsetof(mr_state, mv_top) % 4u == 0 &&
                            offsetof(mr_state, light) % 4u == 0 &&
                            offsetof(mr_state, material) % 4u == 0 &&
                            sizeof(mr_state) % 4u == 0 && sizeof(mr_mat4) % 4u == 0 &&
                            sizeof(mr_xmat4) % 4u == 0 &&
                            sizeof(mr_light_state) % 4u == 0) ? 1 : -1];
/* a word that may alias the state's fields (as mr_raster.c's mr_word) */
typedef uint32_t __attribute__((may_alias)) mr_snapw;
#define SNAP_SIZE 0
#define SNAP_STORE 1
#define SNAP_LOAD 2

/* Stores (SNAP_STORE) or loads (SNAP_LOAD) the n bytes at p at stream
 * position pos; returns pos + n. A piece that is not entirely in the
 * stored part is not loaded (nor stored). */
static uint32_t snap_piece(mr_ctx *ctx, uint32_t pos, void *p, uint32_t n, int mode)
{
    uint32_t cap = MR_SNAPSHOT_BYTES + ctx->snap_spill;
    if (mode == SNAP_SIZE || pos + n > cap)
        return pos + n;
    uint8_t *b = (uint8_t *)p;
    uint8_t *spill = (uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    for (uint32_t q = pos; q < pos + n;) {
        uint8_t *s;
        uint32_t k;
        if (q < MR_SNAPSHOT_BYTES) {
            s = (uint8_t *)ctx->snap + q;
            k = MR_SNAPSHOT_BYTES - q;
        } else {
            s = spill + (q - MR_SNAPSHOT_BYTES);
            k = cap - q;
        }
        if (k > pos + n - q)
            k = pos + n - q;
        /* word copies (no libc in the core): positions, lengths and
         * both sides are whole, aligned words (mr_snap_words) */
        mr_snapw *sw = (mr_snapw *)(void *)s, *bw = (mr_snapw *)(void *)b;
        if (mode == SNAP_STORE)
            for (uint32_t j = 0; j < k / 4u; j++)
                sw[j] = bw[j];
        else
            for (uint32_t j = 0; j < k / 4u; j++)
                bw[j] = sw[j];
        b += k;
        q += k;
    }
    return pos + n;
}

/* a and b (4-byte aligned, n a multiple of 4) hold the same bytes */
static int same_words(const void *a, const void *b, uint32_t n)
{
    const uint32_t *x = (const uint32_t *)a, *y = (const uint32_t *)b;
    for (uint32_t i = 0; i < n / 4u; i++)
        if (x[i] != y[i])
            return 0;
    return 1;
}

/* Walks the snapshot's pieces (above); returns the stream length. */
static uint32_t snap_walk(mr_ctx *ctx, int mode)
{
    mr_state *st = &ctx->st;
    uint8_t *base = (uint8_t *)st;
    uint32_t pos = 0;
    pos = snap_piece(ctx, pos, base + offsetof(mr_state, mv_top),
                     (uint32_t)(offsetof(mr_state, light) - offsetof(mr_state, mv_top)), mode);
    pos = snap_piece(ctx, pos, base + offsetof(mr_state, material),
                     (uint32_t)(sizeof(mr_state) - offsetof(mr_state, material)), mode);
    /* the tops were loaded by the first piece */
    pos = snap_piece(ctx, pos, st->modelview,
                     (uint32_t)(st->mv_top + 1u) * (uint32_t)sizeof(mr_mat4), mode);
    pos = snap_piece(ctx, pos, st->projection,
                     (uint32_t)(st->proj_top + 1u) * (uint32_t)sizeof(mr_xmat4), mode);
    if (mode != SNAP_LOAD) {
        uint8_t mask = 1;
        for (int i = 1; i < MR_MAX_LIGHTS; i++)
            if (!same_words(&st->light[i], &st->light[i - 1], sizeof(mr_light_state)))
                mask = (uint8_t)(mask | (1u << i));
        ctx->snap_lights = mask;
    }
    /* light 0 always (bit 0 of snap_lights is always set), a later one
     * when it differs from the one before it */
    pos = snap_piece(ctx, pos, &st->light[0], (uint32_t)sizeof(mr_light_state), mode);
    for (int i = 1; i < MR_MAX_LIGHTS; i++) {
        if (ctx->snap_lights & (1u << i))
            pos = snap_piece(ctx, pos, &st->light[i], (uint32_t)sizeof(mr_light_state), mode);
        else if (mode == SNAP_LOAD)
            st->light[i] = st->light[i - 1];
    }
    return pos;
}

/* Takes the snapshot of ctx->st at the frame start: its first
 * MR_SNAPSHOT_BYTES in the context, the rest at the top of the bin when
 * the bin keeps MR_BIN_MIN_BYTES for the passes (else that part is lost:
 * a second pass then reports MR_E_BIN_TOO_SMALL). */
static void snap_take(mr_ctx *ctx)
{
    ctx->snap_spill = 0;
    uint32_t len = snap_walk(ctx, SNAP_SIZE);
    ctx->snap_ok = 1;
    if (len > MR_SNAPSHOT_BYTES) {
        uint32_t spill = (len - MR_SNAPSHOT_BYTES + 3u) & ~3u; /* whole words */
        if ((ctx->tgt.bin_bytes & ~3u) >= spill + MR_BIN_MIN_BYTES)
            ctx->snap_spill = (uint16_t)spill; /* < sizeof(mr_state) */
        else
            ctx->snap_ok = 0;
    }
    mr_bin_reset(ctx); /* ctx->bin_bytes: the spill starts there */
    snap_walk(ctx, SNAP_STORE);
}
#endif

/* Sorts the pass's groups by first row (stable: insertion) into
 * grp_order and forgets the live groups. */
static void order_groups(mr_ctx *ctx)
{
    uint8_t *o = ctx->grp_order;
    for (uint16_t k = 0; k < ctx->grp_count; k++) {
        int r = ctx->grp[k].row0;
        uint16_t j = k;
        for (; j > 0 && ctx->grp[o[j - 1u]].row0 > r; j--)
            o[j] = o[j - 1u];
        o[j] = (uint8_t)k;
    }
    ctx->grp_next = 0;
    ctx->grp_nlive = 0;
    ctx->grp_row = ctx->pass_y0; /* no band yet (ensure_pass) */
}

/* The carry cache's vertex table (carry_of), in the free bytes after the
 * rows (ctx->tc_mem, there is no setup cache; NULL: no table): byte 0
 * tsh, byte 1 vsh, then entry e for the row bytes [e 2^tsh, (e + 1)
 * 2^tsh): every primitive whose last row byte is >= e 2^tsh uses only
 * vertex slots >= entry e 2^vsh. A band of first row byte blo then reads
 * no vertex slot below entry (blo >> tsh) 2^vsh (it reads only
 * primitives whose last row byte is >= blo). Only for passes of
 * triangles without per-fragment lighting: lines, points and material
 * blocks keep other data in vertex slots. */
static __attribute__((noinline)) void carry_verts(mr_ctx *ctx, const uint8_t *rows)
{
    uint8_t *t = (uint8_t *)ctx->tc_mem;
    const uint8_t *hi = (const uint8_t *)ctx->tgt.bin + ctx->bin_bytes -
                        (uint32_t)ctx->bin_pn * MR_BIN_PRIM_BYTES;
    ctx->tc_mem = NULL;
    if (t >= hi || hi - t < 3)
        return;
    uint32_t L = (uint32_t)(hi - t) - 2u, tsh = 0, vsh = 0;
    while ((255u >> tsh) + 1u > L)
        tsh++;
    while ((uint32_t)(ctx->bin_vn >> vsh) > 255u)
        vsh++;
    uint8_t *T = t + 2;
    const uint32_t ne = (255u >> tsh) + 1u;
    for (uint32_t e = 0; e < ne; e++)
        T[e] = 255;
    const mr_bprim *p = (const mr_bprim *)(const void *)((const uint8_t *)ctx->tgt.bin +
                                                         ctx->bin_bytes);
    const uint8_t *r = rows + 1, *const re = rows + 2u * ctx->bin_pn;
    for (; r < re; r += 2) {
        p--; /* record i at the end - (i + 1) records (mr_bin.c) */
        const uint32_t v0 = p->v[0];
        if (v0 >> MR_BK_SHIFT) { /* not a triangle */
            if ((v0 >> MR_BK_SHIFT) != MR_BK_STATE)
                return;
#if MR_CFG_PHONG
            if (p->v[1] & MR_RF_PHONG)
                return;
#endif
            continue;
        }
        uint32_t m = v0, m1 = p->v[1], m2 = p->v[2];
        if (m1 < m) m = m1;
        if (m2 < m) m = m2;
        m >>= vsh;
        uint8_t *q = T + (*r >> tsh);
        if (m < *q)
            *q = (uint8_t)m;
    }
    for (uint32_t e = ne - 1u; e-- > 0;)
        if (T[e + 1u] < T[e])
            T[e] = T[e + 1u];
    t[0] = (uint8_t)tsh;
    t[1] = (uint8_t)vsh;
    ctx->tc_mem = t;
}

/* Bins the rows [y0, y1) by running the draw callback once. Returns 1 when
 * everything fitted. */
static int run_pass(mr_ctx *ctx, int y0, int y1)
{
#if MR_CFG_STATE_SNAPSHOT
    if (ctx->stats.passes > 0 && !ctx->snap_ok && ctx->frame_status == MR_OK)
        ctx->frame_status = MR_E_BIN_TOO_SMALL; /* part of the state is lost */
    snap_walk(ctx, SNAP_LOAD);
    ctx->derived_dirty = MR_DIRTY_MVP | MR_DIRTY_NMAT;
#endif
    ctx->pass_y0 = (int16_t)y0;
    ctx->pass_y1 = (int16_t)y1;
    ctx->rows_sh = (uint8_t)rows_shift(ctx);
    mr_bin_reset(ctx);
    mr_geom_begin_pass(ctx);
#if MR_CFG_RAYCAST
    mr_ray_begin_pass(ctx); /* mr_ray.c: objects are re-given each pass */
#endif
    ctx->stats.passes++;
    ctx->draw(ctx, ctx->draw_user);
    if (ctx->in_begin) { /* draw callback forgot mr_end */
        mr_set_error(ctx, MR_E_INVALID_OPERATION);
        ctx->in_begin = 0;
    }
    mr_tcache tc;
    uint8_t *rows;
    tcache_of(ctx, &tc, &rows);
    index_groups(ctx, rows);
    mr_raster_tcache_reset(&tc);
    ctx->prim_rows = rows;
    ctx->tc_mem = tc.mem;
    ctx->tc_n = tc.n;
    order_groups(ctx);
    if (ctx->prim_order) /* tcache_of: when they pay (lists_pay) */
        sort_by_rows(ctx, rows);
    if (rows && tc.n == 0 && !ctx->prim_order) { /* the carry cache (carry_of): empty */
        ctx->live_n = MR_CARRY_END;
        ctx->live_v = 0;
        carry_verts(ctx, rows);
    }
    uint32_t used = (uint32_t)ctx->bin_vn * MR_BIN_VERT_BYTES +
                    (uint32_t)ctx->bin_pn * MR_BIN_PRIM_BYTES;
    if (used > ctx->stats.bin_high_bytes)
        ctx->stats.bin_high_bytes = used;
    return !ctx->bin_full;
}

/* Makes the current pass cover row y, shrinking the pass until it fits. */
static void ensure_pass(mr_ctx *ctx, int y)
{
    /* grp_row >= pass_y0 (order_groups, raster_rows): a band above the
     * last one of the pass (not met: mr_next_band draws them down) bins
     * the pass again; the carry cache (carry_of) may have overwritten
     * records and vertices that it needs */
    if (y >= ctx->grp_row && y < ctx->pass_y1)
        return;
    int span = ctx->tgt.height_px - y;
    for (;;) {
        if (run_pass(ctx, y, y + span))
            return;
        if (span == 1) {
            /* Even one row does not fit: draw what fitted, report it. */
            if (ctx->frame_status == MR_OK)
                ctx->frame_status = MR_E_BIN_TOO_SMALL;
            return;
        }
        span = (span + 1) / 2;
    }
}

/* Draws primitive i of the pass into rb's rows (state records set
 * rb->flags). has_rows: the caller checked the primitive's row bytes. */
static inline void draw_prim(mr_ctx *ctx, mr_rband *rb, mr_tcache *tc, uint16_t i,
                             mr_bvert *bv, const uint8_t *bend, int has_rows)
{
    /* the bin's layout (mr_bin.c), read directly: vertex i at bin + i,
     * primitive record i at end - (i + 1) * MR_BIN_PRIM_BYTES */
    const mr_bprim *p =
        (const mr_bprim *)(const void *)(bend - ((uint32_t)i + 1u) * MR_BIN_PRIM_BYTES);
    unsigned kind = (unsigned)(p->v[0] >> MR_BK_SHIFT);
    if (kind == MR_BK_TRI) {
#if MR_CFG_PHONG
        if (rb->flags & MR_RF_PHONG) { /* mr_phong.c: per-fragment lighting */
            mr_phong_tri(ctx, rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2]);
            return;
        }
#endif
        if (!has_rows) {
            const mr_bvert *va = bv + (p->v[0] & MR_BV_MASK), *vb = bv + p->v[1],
                           *vc = bv + p->v[2];
            int lo = va->y_q4, hi = va->y_q4;
            if (vb->y_q4 < lo) lo = vb->y_q4;
            if (vc->y_q4 < lo) lo = vc->y_q4;
            if (vb->y_q4 > hi) hi = vb->y_q4;
            if (vc->y_q4 > hi) hi = vc->y_q4;
            /* rows as mr_raster_tri: none of them in the band, nothing to do */
            if (((hi - 8) >> 4) < rb->row_lo || ((lo - 8 + 15) >> 4) >= rb->row_hi)
                return;
        }
        /* with rows: checked by the caller; vertices read on a cache miss */
        mr_raster_tri_cached(rb, tc, i, bv, p);
    } else if (kind == MR_BK_STATE) {
        rb->flags = (uint32_t)p->v[1] | ((uint32_t)p->v[2] << 16);
    } else if (kind == MR_BK_LINE) {
        mr_line_draw(rb, ctx, p);
    } else {
        mr_line_point(rb, bv + (p->v[0] & MR_BV_MASK));
    }
}

/* Merges the (ascending) indices b[0..bn) into the ascending live list
 * L[0..ln) (room for ln + bn), from the back. */
static void live_merge(uint16_t *L, unsigned ln, const uint16_t *b, unsigned bn)
{
    if (ln == 0 || L[ln - 1u] < b[0]) { /* the usual case: all after */
        for (unsigned j = 0; j < bn; j++)
            L[ln + j] = b[j];
        return;
    }
    /* b[j] from the last: with L[0 .. i) not moved yet, the entries
     * above b[j] move up by j + 1 (past the places of b[0 .. j]) and
     * b[j] goes to i + j (i entries of L and j of b below it; ids are
     * distinct). When L[0] < b[j] (the usual case) the walk down needs no
     * bound check: it stops at L[0] at the latest. */
    unsigned i = ln;
    for (unsigned j = bn; j-- > 0;) {
        const uint16_t x = b[j];
        if (i > 0 && L[0] < x) {
            while (L[i - 1u] > x) {
                L[i + j] = L[i - 1u];
                i--;
            }
        } else {
            while (i > 0 && L[i - 1u] > x) {
                L[i + j] = L[i - 1u];
                i--;
            }
        }
        L[i + j] = x;
    }
}

/* The band's live list L[0 .. ln) drawn by mr_raster_walk. Inline on
 * 64-bit hosts (measured); elsewhere out of line, so that its mr_walk is
 * not in the band loop's frame, which is under the deepest stack (the
 * group path through tri_rows; the microbit's 2.5 KiB), and with the
 * arguments in registers. */
#if UINTPTR_MAX > 0xFFFFFFFFu
#define MR_WALK_INLINE 1
static inline __attribute__((always_inline)) void walk_band(mr_ctx *ctx, mr_rband *rb,
                                                            mr_tcache *tc, unsigned ln,
                                                            unsigned blo, uint16_t *L,
                                                            const uint8_t *rows,
                                                            const mr_bvert *bv,
                                                            const uint8_t *bend)
#else
#define MR_WALK_INLINE 0
static __attribute__((noinline)) void walk_band(mr_ctx *ctx, mr_rband *rb, mr_tcache *tc,
                                                unsigned ln, unsigned blo)
#endif
{
#if !MR_WALK_INLINE
    uint16_t *const L = ctx->prim_live;
    const uint8_t *const rows = ctx->prim_rows;
    const mr_bvert *const bv = (const mr_bvert *)ctx->tgt.bin;
    const uint8_t *const bend = (const uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
#endif
    mr_walk w;
    w.ctx = ctx;
    w.L = L;
    w.ln = ln;
    w.kept = 0;
    w.rows = rows;
    w.blo = blo;
    w.bv = bv;
    w.bend = bend;
    mr_raster_walk(rb, tc, &w);
    ctx->live_n = (uint16_t)w.kept;
}

/* The live groups (ctx->grp_live, in bin order) with the groups whose
 * first row is above row_hi added; returns their number (the groups
 * become live in row order: grp_order). */
static inline __attribute__((always_inline)) unsigned grp_admit(mr_ctx *ctx, int row_hi)
{
    uint8_t *live = ctx->grp_live;
    unsigned nlive = ctx->grp_nlive;
    while (ctx->grp_next < ctx->grp_count &&
           ctx->grp[ctx->grp_order[ctx->grp_next]].row0 < row_hi) {
        uint8_t k = ctx->grp_order[ctx->grp_next++];
        unsigned j = nlive++;
        for (; j > 0 && live[j - 1u] > k; j--) /* keep bin order */
            live[j] = live[j - 1u];
        live[j] = k;
    }
    return nlive;
}

/* The carry cache: a pass without a setup cache (tcache_of found no room
 * for an entry) and with the per-primitive rows keeps the triangles that
 * continue below a band in bin bytes that no band reads any more. With
 * the rows a band reads primitive i (its record and vertices) only when
 * its row bytes meet the band, and the bands of a pass go down
 * (ensure_pass), so a primitive whose last row byte is below the band's
 * first (blo) is not read again in the pass. Two runs of such bytes:
 * - records s0 .. k - 1: s0 the pass's leading state records (read by
 *   every band), k the first record from s0 on whose last row byte is >=
 *   blo (a state record's is 255: the run stops there); k only grows.
 *   Entry j < 16 at top - (j + 1) E, top the end of record s0 aligned
 *   down to 8;
 * - vertex slots 0 .. m - 1, m from the vertex table (carry_verts): entry
 *   j >= 16 at bin + (j - 16) E; m only grows.
 * E is mr_raster_carry_entry_bytes(); an entry stays where it is as its
 * run grows. The entries kept from the last band form a list in bin
 * order (the link in each tag, its head in ctx->live_n; k in
 * ctx->live_v). A kept triangle continues into the next band (its rows
 * meet it, its group is live), and the band visits triangles in bin
 * order, so a triangle's entry is the list's next one or none. Only
 * speed: the pixels are those of a fresh setup (mr_raster_tri_carry). */
typedef struct carry {
    uint8_t *top;  /* entry j < 16 at top - (j + 1) E */
    uint8_t *vb;   /* entry j >= 16 at vb + (j - 16) E */
    uint32_t E;
    uint32_t used; /* bit j: entry j in either list */
    uint32_t all;  /* bit j: entry j in the band's runs */
    uint32_t cur;  /* the old list's next entry, MR_CARRY_END: none */
    uint32_t cur_id; /* its triangle, 0xFFFFFFFF: none */
    uint32_t *cur_p; /* its tag */
    uint32_t *tail; /* the new list's last entry's tag, or NULL */
    uint32_t head;
} carry;

/* entry j; its tag is its first word (mr_raster_tri_carry) */
static inline void *carry_slot(const carry *c, uint32_t j)
{
    return j < 16u ? c->top - (j + 1u) * c->E : c->vb + (j - 16u) * c->E;
}

/* the old list's next entry j */
static inline void carry_next(carry *c, uint32_t j)
{
    c->cur = j;
    if (j == MR_CARRY_END) {
        c->cur_id = 0xFFFFFFFFu;
        return;
    }
    c->cur_p = (uint32_t *)carry_slot(c, j);
    c->cur_id = *c->cur_p & 0xFFFFu;
}

/* The band's runs and the last band's list. */
static void carry_of(mr_ctx *ctx, carry *c, unsigned blo, const uint8_t *bend)
{
    const uint8_t *rows = ctx->prim_rows;
    uint16_t n = ctx->bin_pn;
    uint32_t s0 = 0;
    while (s0 < n && (unsigned)(((const mr_bprim *)(const void *)(bend - (s0 + 1u) *
                                 MR_BIN_PRIM_BYTES))->v[0] >> MR_BK_SHIFT) == MR_BK_STATE)
        s0++; /* before the run: never overwritten */
    uint32_t k = ctx->live_v > s0 ? ctx->live_v : s0;
    while (k < n && rows[2u * k + 1u] < blo)
        k++;
    ctx->live_v = (uint16_t)k;
    c->E = mr_raster_carry_entry_bytes();
    c->top = (uint8_t *)((uintptr_t)(bend - s0 * MR_BIN_PRIM_BYTES) & ~(uintptr_t)7u);
    const uint8_t *bot = bend - k * MR_BIN_PRIM_BYTES;
    uint32_t m = c->top > bot ? (uint32_t)(c->top - bot) / c->E : 0u;
    c->all = m >= 16u ? 0xFFFFu : (1u << m) - 1u;
    c->vb = (uint8_t *)ctx->tgt.bin;
    const uint8_t *vt = (const uint8_t *)ctx->tc_mem; /* carry_verts */
    if (vt) {
        m = (uint32_t)vt[2u + (blo >> vt[0])] << vt[1];
        m = (m < ctx->bin_vn ? m : ctx->bin_vn) * MR_BIN_VERT_BYTES / c->E;
        c->all |= (m >= 16u ? 0xFFFFu : (1u << m) - 1u) << 16;
    }
    c->used = 0;
    for (uint32_t j = ctx->live_n; j != MR_CARRY_END;
         j = *(const uint32_t *)carry_slot(c, j) >> 16)
        c->used |= 1u << j;
    carry_next(c, ctx->live_n);
    c->head = MR_CARRY_END;
    c->tail = NULL;
}

/* Triangle id (record p) of the band with the carry cache: its entry
 * continued, else set up in a free entry (kept when it continues), else
 * drawn without one. */
static __attribute__((noinline)) void carry_tri(carry *c, const mr_rband *rb, uint32_t id,
                                                const mr_bvert *bv, const mr_bprim *p)
{
    /* old entries of triangles before id were not visited (not met:
     * each continues into this band): dropped */
    while (c->cur_id < id) { /* cur < 32 (END has cur_id 2^32 - 1) */
        c->used &= ~(1u << (c->cur & 31u));
        carry_next(c, *c->cur_p >> 16);
    }
    uint32_t j, *e;
    if (c->cur_id == id) {
        j = c->cur & 31u; /* cur < 32: ids are below 2^16 */
        e = c->cur_p;
        carry_next(c, *e >> 16);
        if (!mr_raster_tri_carry(rb, e, bv, p)) {
            c->used &= ~(1u << j);
            return;
        }
    } else {
        uint32_t f = c->all & ~c->used;
        if (f == 0) {
            mr_raster_tri(rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2]);
            return;
        }
        j = 31u - mr_clz32(f & (0u - f)); /* the lowest free entry */
        e = (uint32_t *)carry_slot(c, j);
        if (!mr_raster_tri_into(rb, e, id, bv, p))
            return;
        c->used |= 1u << j;
    }
    /* it continues below the band: last in the new list */
    *e = id | (MR_CARRY_END << 16);
    if (c->tail)
        *c->tail = (*c->tail & 0xFFFFu) | (j << 16);
    else
        c->head = j;
    c->tail = e;
}

/* raster_rows of a pass with the carry cache: its live groups (as
 * raster_rows, out of line: the other passes' band loop is as without
 * the cache, measured). */
static __attribute__((noinline)) void carry_band(mr_ctx *ctx, const mr_rband *rb0)
{
    mr_rband rb = *rb0;
    uint16_t n = ctx->bin_pn;
    const uint8_t *const rows = ctx->prim_rows;
    mr_bvert *const bv = (mr_bvert *)ctx->tgt.bin;
    const uint8_t *const bend = (const uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    const int sh = ctx->rows_sh;
    unsigned blo = (unsigned)(rb.row_lo - ctx->pass_y0) >> sh;
    unsigned bhi = (unsigned)(rb.row_hi - 1 - ctx->pass_y0) >> sh;
    mr_tcache tc; /* none: for draw_prim */
    tc.mem = NULL;
    tc.n = 0;
    tc.stored = 0;
    carry cc;
    carry_of(ctx, &cc, blo, bend);
    /* a triangle continues below the band only if its last row byte is
     * >= cthr (with shift 0 the bytes are the rows: exactly then) */
    const unsigned cthr = sh ? bhi : bhi + 1u;
    const uint16_t g = ctx->grp_size;
    uint8_t *live = ctx->grp_live;
    unsigned nlive = grp_admit(ctx, rb.row_hi);
    unsigned kept = 0;
    for (unsigned q = 0; q < nlive; q++) {
        uint16_t k = live[q];
        if (ctx->grp[k].row1 < rb.row_lo)
            continue; /* finished: no later band of the pass touches it */
        live[kept++] = (uint8_t)k;
        if (k > 0)
            rb.flags = ctx->grp[k].flags;
        uint16_t i1 = (uint16_t)((k + 1u) * g > n ? n : (k + 1u) * g);
        for (uint16_t i = (uint16_t)(k * g); i < i1; i++) {
            if (rows[2u * i + 1u] < blo || rows[2u * i] > bhi)
                continue;
            const mr_bprim *p =
                (const mr_bprim *)(const void *)(bend - ((uint32_t)i + 1u) * MR_BIN_PRIM_BYTES);
            if ((unsigned)(p->v[0] >> MR_BK_SHIFT) != MR_BK_TRI
#if MR_CFG_PHONG
                || (rb.flags & MR_RF_PHONG)
#endif
            ) {
                draw_prim(ctx, &rb, &tc, i, bv, bend, 1);
                continue;
            }
            /* no entry, and it ends in the band or none is free: as
             * without the cache */
            if (i < cc.cur_id && (rows[2u * i + 1u] < cthr || !(cc.all & ~cc.used)))
                mr_raster_tri(&rb, bv + (p->v[0] & MR_BV_MASK), bv + p->v[1], bv + p->v[2]);
            else
                carry_tri(&cc, &rb, i, bv, p);
        }
    }
    ctx->grp_nlive = (uint8_t)kept;
    ctx->live_n = (uint16_t)cc.head;
}

static void raster_rows(mr_ctx *ctx, const mr_rband *rb0)
{
    mr_rband rb = *rb0;
    uint16_t n = ctx->bin_pn;
    mr_tcache tc;
    tc.mem = ctx->tc_mem; /* the pass's layout (tcache_of) */
    tc.n = ctx->tc_n;
    tc.stored = 0;
    const uint8_t *const rows = ctx->prim_rows;
    mr_bvert *const bv = (mr_bvert *)ctx->tgt.bin;
    const uint8_t *const bend = (const uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    /* the band's rows as the per-primitive row bytes (index_groups) */
    const int sh = ctx->rows_sh;
    unsigned blo = (unsigned)(rb.row_lo - ctx->pass_y0) >> sh;
    unsigned bhi = (unsigned)(rb.row_hi - 1 - ctx->pass_y0) >> sh;
    /* The bands of a pass go down (row_lo >= the last row_hi: a band above
     * bins the pass again, ensure_pass), so a group or a primitive is
     * started once and finished once, and a cache entry (the walk's hits,
     * mr_raster_walk; the carry cache) continues at row_lo. */
    MR_ASSERT(rb.row_lo >= ctx->grp_row);
    ctx->grp_row = rb.row_hi;
    if (ctx->prim_order) { /* the primitive lists (sort_by_rows) */
        uint16_t *L = ctx->prim_live;
        const uint16_t *st = ctx->row_start;
        unsigned ln = ctx->live_n;
        unsigned v = ctx->live_v;
        if (v == bhi) { /* one row byte starts: merge its primitives */
            unsigned bn = (unsigned)st[v + 1u] - st[v];
            if (bn > 0) {
                live_merge(L, ln, ctx->prim_order + st[v], bn);
                ln += bn;
            }
        } else if (v < bhi) { /* several (a merge each would cost more): scan */
            ln = 0;
            for (uint16_t i = 0; i < n; i++)
                if (rows[2u * i] <= bhi)
                    L[ln++] = i; /* the finished ones go below */
        }
        ctx->live_v = (uint16_t)(bhi + 1u);
        if (tc.n > 0 && ctx->walk) { /* the walk in mr_raster.c (its cache hits inline) */
#if MR_WALK_INLINE
            walk_band(ctx, &rb, &tc, ln, blo, L, rows, bv, bend);
#else
            walk_band(ctx, &rb, &tc, ln, blo);
#endif
            return;
        }
        unsigned kept = 0;
        for (unsigned q = 0; q < ln; q++) {
            uint16_t i = L[q];
            if (rows[2u * i + 1u] < blo)
                continue; /* finished: no later band of the pass touches it */
            L[kept++] = i;
            draw_prim(ctx, &rb, &tc, i, bv, bend, 1);
        }
        ctx->live_n = (uint16_t)kept;
        return;
    }
    if (tc.n == 0 && rows) {
        carry_band(ctx, rb0); /* the carry cache (carry_of) */
        return;
    }
    /* Live groups: those with row0 < row_hi of some band so far and
     * row1 >= this band's row_lo, in bin order. */
    const uint16_t g = ctx->grp_size;
    uint8_t *live = ctx->grp_live;
    unsigned nlive = grp_admit(ctx, rb.row_hi);
    unsigned kept = 0;
    for (unsigned q = 0; q < nlive; q++) {
        uint16_t k = live[q];
        if (ctx->grp[k].row1 < rb.row_lo)
            continue; /* finished: no later band of the pass touches it */
        live[kept++] = (uint8_t)k;
        /* state before the group: the flags of the band start, or of the
         * last state record of an earlier group */
        if (k > 0)
            rb.flags = ctx->grp[k].flags;
        uint16_t i1 = (uint16_t)((k + 1u) * g > n ? n : (k + 1u) * g);
        if (rows) {
            for (uint16_t i = (uint16_t)(k * g); i < i1; i++)
                if (!(rows[2u * i + 1u] < blo || rows[2u * i] > bhi))
                    draw_prim(ctx, &rb, &tc, i, bv, bend, 1);
        } else {
            for (uint16_t i = (uint16_t)(k * g); i < i1; i++)
                draw_prim(ctx, &rb, &tc, i, bv, bend, 0);
        }
    }
    ctx->grp_nlive = (uint8_t)kept;
}

int mr_frame_begin(mr_ctx *ctx, mr_draw_fn draw, void *draw_user)
{
    if (ctx->in_frame || ctx->in_begin || draw == NULL)
        return MR_E_INVALID_OPERATION;
    mr_stats z = {0};
    ctx->stats = z;
    for (int i = 0; i < 3; i++) {
        ctx->frame_clear[i] = ctx->st.clear_color[i];
        ctx->clear_rgb[i] = q16_to_u8(ctx->st.clear_color[i]);
    }
    ctx->clear_w565 = mr_raster_clear_word(ctx->clear_rgb);
    ctx->frame_enables = ctx->st.enables;
#if MR_CFG_STATE_SNAPSHOT
    snap_take(ctx);
#endif
    ctx->draw = draw;
    ctx->draw_user = draw_user;
    ctx->in_frame = 1;
    ctx->frame_status = MR_OK;
    ctx->band_y = 0;
    ctx->pass_y0 = ctx->pass_y1 = 0;
    ctx->cur_buf = 0;
#if MR_CFG_AA
    mr_aa_frame_begin(ctx); /* mr_aa.c: the sample frame into ctx->tgt */
#endif
    /* the fields of every band of the frame (mr_next_band sets the rest) */
    const mr_target *ot = &ctx->tgt;
#if MR_CFG_AA
    if (ctx->aa.active)
        ot = &ctx->aa.out;
#endif
    mr_band *b = &ctx->band;
    b->x = 0;
    b->width_px = ot->width_px;
    /* MR_FMT_ROW_BYTES, the 2-byte formats (RGB565, RGB565_BE) first */
    b->pitch_bytes = ot->format <= MR_FMT_RGB565_BE ? 2u * (uint32_t)ot->width_px
                                                    : MR_FMT_ROW_BYTES(ot->format, ot->width_px);
    b->format = ot->format;
    b->reserved = 0;
    return MR_OK;
}

/* MR_RF_DITHER when dithering is on at the frame start (GL state of the
 * clear and of the AA resolve), else 0. */
static uint32_t frame_dither_flag(const mr_ctx *ctx)
{
    uint32_t en = ctx->frame_enables;
    return (en & MR_CAP_BIT(MR_DITHER)) ? MR_RF_DITHER : 0;
}

/* Clears the rows [y0, y1) of rb (colour, depth) and rasterizes the
 * frame's primitives into them, running geometry passes as needed. */
static void draw_rows(mr_ctx *ctx, mr_rband *rb, int y0, int y1)
{
    rb->row_lo = (int16_t)y0;
    rb->row_hi = (int16_t)y1;
    {
        /* The clear colour is GL state of the frame start. */
        rb->flags = frame_dither_flag(ctx);
        mr_raster_clear(rb, ctx->clear_rgb, ctx->clear_w565);
        rb->flags = 0;
    }
    for (int y = y0; y < y1;) {
        ensure_pass(ctx, y);
        int end = ctx->pass_y1 < y1 ? ctx->pass_y1 : y1;
        if (end <= y) /* cannot happen: ensure_pass covers y */
            end = y + 1;
        rb->row_lo = (int16_t)y;
        rb->row_hi = (int16_t)end;
#if MR_CFG_RAYCAST
        if (ctx->ray.on) /* mr_ray.c: ray-cast objects first, then the bin */
            mr_ray_band(ctx, rb);
#endif
        raster_rows(ctx, rb);
        y = end;
    }
}

#if MR_CFG_AA
/* Antialiased band (mr_aa.c): the pixel rows [y0, y1) of out are drawn in
 * chunks of ctx->aa.rows rows, each as twice as many sample rows in the
 * scratch (ctx->tgt is the sample frame), then resolved into out. */
static void draw_rows_aa(mr_ctx *ctx, const mr_rband *out, int y0, int y1)
{
    mr_rband s;
    s.color = (uint8_t *)ctx->tgt.color[0];
    s.depth = ctx->tgt.depth;
    s.pitch = MR_FMT_ROW_BYTES(MR_FMT_RGB888, ctx->tgt.width_px);
    s.width = ctx->tgt.width_px;
    s.format = MR_FMT_RGB888;
    s.flags = 0;
    mr_rband o = *out;
    o.flags = frame_dither_flag(ctx);
    for (int py = y0; py < y1;) {
        int pe = py + ctx->aa.rows < y1 ? py + ctx->aa.rows : y1;
        s.y0 = (int16_t)(2 * py);
        draw_rows(ctx, &s, 2 * py, 2 * pe);
        mr_aa_resolve(&s, &o, py, pe);
        py = pe;
    }
}
#endif

const mr_band *mr_next_band(mr_ctx *ctx)
{
    /* the caller's target (with AA on, ctx->tgt is the sample frame) */
    const mr_target *ot = &ctx->tgt;
#if MR_CFG_AA
    if (ctx->aa.active)
        ot = &ctx->aa.out;
#endif
    if (!ctx->in_frame || ctx->band_y >= ot->height_px)
        return NULL;
    int y0 = ctx->band_y;
    int y1 = y0 + ot->band_rows;
    if (y1 > ot->height_px)
        y1 = ot->height_px;
    uint8_t buf = ctx->cur_buf;
    mr_band *b = &ctx->band; /* x, width, pitch, format: mr_frame_begin */
    mr_rband rb;
    rb.color = (uint8_t *)ot->color[buf];
    rb.depth = ot->depth;
    rb.pitch = b->pitch_bytes;
    rb.width = ot->width_px;
    rb.y0 = (int16_t)y0;
    rb.format = ot->format;
    rb.flags = 0;
    rb.row_lo = (int16_t)y0;
    rb.row_hi = (int16_t)y1;
#if MR_CFG_AA
    if (ctx->aa.active)
        draw_rows_aa(ctx, &rb, y0, y1);
    else
#endif
        draw_rows(ctx, &rb, y0, y1);
    b->y = (uint16_t)y0;
    b->height_px = (uint16_t)(y1 - y0);
    b->buffer_index = buf;
    b->last = (uint8_t)(y1 >= ot->height_px);
    b->pixels = rb.color;
    ctx->band_y = (int16_t)y1;
    /* (buf + 1) % color_count without the division: buf < color_count
     * (0 at the frame start, then this), color_count 1 or 2 (mr_init) */
    ctx->cur_buf = (uint8_t)(buf + 1u < ot->color_count ? buf + 1u : 0u);
    ctx->stats.bands++;
    return b;
}

int mr_frame_end(mr_ctx *ctx)
{
    if (!ctx->in_frame)
        return MR_E_INVALID_OPERATION;
    ctx->in_frame = 0;
#if MR_CFG_AA
    mr_aa_frame_end(ctx); /* the caller's target back into ctx->tgt */
#endif
#if MR_CFG_STATE_SNAPSHOT
    /* The state after the frame is the state the draw callback left. */
#endif
    return ctx->frame_status;
}

int mr_render_frame(mr_ctx *ctx, mr_draw_fn draw, void *draw_user,
                    mr_flush_fn flush, mr_wait_fn wait, void *io_user)
{
    int err = mr_frame_begin(ctx, draw, draw_user);
    if (err != MR_OK)
        return err;
    uint8_t pending[2] = {0, 0};
    for (;;) {
        /* Before rendering into a buffer, its previous transfer must end. */
        if (wait != NULL && pending[ctx->cur_buf]) {
            wait(io_user, ctx->cur_buf);
            pending[ctx->cur_buf] = 0;
        }
        const mr_band *b = mr_next_band(ctx);
        if (b == NULL)
            break;
        if (flush != NULL) {
            if (flush(io_user, b) < 0) {
                ctx->frame_status = MR_E_FLUSH;
                break;
            }
            pending[b->buffer_index] = 1;
        }
    }
    if (wait != NULL) {
        for (int i = 0; i < 2; i++)
            if (pending[i])
                wait(io_user, i);
    }
    return mr_frame_end(ctx);
}
