/*
 * mr_bin.c - the primitive store of one geometry pass.
 *
 * Layout of the caller's bin bytes: vertex slots (mr_bvert, 12 bytes) from
 * the start upwards, primitive records (mr_bprim, 6 bytes) from the end
 * downwards, record i at end - (i + 1) * 6. The pass is full when a request
 * would make them overlap; the frame loop then re-runs the pass over fewer
 * rows (mr_frame.c), so a full bin never loses a primitive silently.
 */
#include "mr_internal.h"

void mr_bin_reset(mr_ctx *ctx)
{
    /* the pass's bytes: all of the bin, or below the part of the state
     * snapshot kept at its top (mr_frame.c; whole words) */
    ctx->bin_bytes = ctx->tgt.bin_bytes;
#if MR_CFG_STATE_SNAPSHOT
    if (ctx->snap_spill)
        ctx->bin_bytes = (ctx->tgt.bin_bytes & ~3u) - ctx->snap_spill;
#endif
    uint32_t max_v = ctx->bin_bytes / MR_BIN_VERT_BYTES;
    uint32_t max_p = ctx->bin_bytes / MR_BIN_PRIM_BYTES;
    ctx->bin_vcap = (uint16_t)(max_v > MR_BIN_MAX_VERTS ? MR_BIN_MAX_VERTS : max_v);
    ctx->bin_pcap = (uint16_t)(max_p > 0xFFFEu ? 0xFFFEu : max_p);
    ctx->bin_vn = 0;
    ctx->bin_pn = 0;
    ctx->bin_full = 0;
    ctx->raster_flags = 0xFFFFFFFFu; /* forces a state record first */
}

static int bin_fits(const mr_ctx *ctx, uint32_t vn, uint32_t pn)
{
    return vn <= ctx->bin_vcap && pn <= ctx->bin_pcap &&
           vn * MR_BIN_VERT_BYTES + pn * MR_BIN_PRIM_BYTES <= ctx->bin_bytes;
}

uint16_t mr_bin_alloc_verts(mr_ctx *ctx, unsigned n)
{
    uint32_t vn = (uint32_t)ctx->bin_vn + n;
    if (ctx->bin_full || !bin_fits(ctx, vn, ctx->bin_pn)) {
        ctx->bin_full = 1;
        return MR_NO_VERT;
    }
    uint16_t first = ctx->bin_vn;
    ctx->bin_vn = (uint16_t)vn;
    return first;
}

mr_bvert *mr_bin_vert(mr_ctx *ctx, uint16_t i)
{
    MR_ASSERT(i < ctx->bin_vn);
    return (mr_bvert *)ctx->tgt.bin + i;
}

static mr_bprim *prim_slot(const mr_ctx *ctx, uint16_t i)
{
    uint8_t *end = (uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    return (mr_bprim *)(void *)(end - ((uint32_t)i + 1u) * MR_BIN_PRIM_BYTES);
}

int mr_bin_push(mr_ctx *ctx, unsigned kind, uint16_t v0, uint16_t v1, uint16_t v2)
{
    uint32_t pn = (uint32_t)ctx->bin_pn + 1u;
    if (ctx->bin_full || !bin_fits(ctx, ctx->bin_vn, pn)) {
        ctx->bin_full = 1;
        return -1;
    }
    mr_bprim *p = prim_slot(ctx, ctx->bin_pn);
    p->v[0] = (uint16_t)((kind << MR_BK_SHIFT) | (v0 & MR_BV_MASK));
    p->v[1] = v1;
    p->v[2] = v2;
    ctx->bin_pn = (uint16_t)pn;
    if (kind != MR_BK_STATE)
        ctx->stats.prims_binned++;
    return 0;
}

int mr_bin_state(mr_ctx *ctx, uint32_t flags)
{
    if (flags == ctx->raster_flags)
        return 0;
    if (mr_bin_push(ctx, MR_BK_STATE, 0, (uint16_t)(flags & 0xFFFFu),
                    (uint16_t)(flags >> 16)) != 0)
        return -1;
    ctx->raster_flags = flags;
    return 0;
}

const mr_bprim *mr_bin_prim(const mr_ctx *ctx, uint16_t i)
{
    MR_ASSERT(i < ctx->bin_pn);
    return prim_slot(ctx, i);
}
