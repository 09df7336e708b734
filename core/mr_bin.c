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

static mr_bprim *prim_slot(const mr_ctx *ctx, uint16_t i)
{
    uint8_t *end = (uint8_t *)ctx->tgt.bin + ctx->bin_bytes;
    return (mr_bprim *)(void *)(end - ((uint32_t)i + 1u) * MR_BIN_PRIM_BYTES);
}

/* mr_bin_alloc_verts, mr_bin_vert, mr_bin_push, mr_bin_state: static
 * inline in mr_internal.h */

const mr_bprim *mr_bin_prim(const mr_ctx *ctx, uint16_t i)
{
    MR_ASSERT(i < ctx->bin_pn);
    return prim_slot(ctx, i);
}
