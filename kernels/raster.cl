/* raster.cl: stage 4. One work-group per 16x16 screen tile. Each work-item owns a block
 * of CLS_RASTER_ROWS rows x CLS_LANES pixels (the whole tile on CPU devices, one pixel
 * on GPUs) and keeps its best depth and triangle in registers: no atomics on pixels,
 * one write per pixel. For every setup triangle binned to the tile: coverage by the
 * shared integer edge functions and fill rule, window depth by the shared plane, and
 * the depth test LESS with ties going to the smaller triangle index (= earlier in the
 * scene), which equals OpenGL's in-order LESS test whatever order the tile's list is in.
 * Out: depth (cleared to 1; written only with write_depth, for the depth output),
 * triangle (CLS_NO_TRIANGLE where uncovered), per tile the covered samples that were
 * depth-tested and the covered pixels, and a visible flag per triangle that owns a
 * pixel (for shade_triangles). With several samples per pixel, raster_samples (below)
 * then rasterizes the samples and resolves the colour.
 * Alpha test (scenes with view.alpha_test): a fragment of a triangle whose material has an
 * alpha cutoff, and whose alpha (texel alpha x the material's or the interpolated
 * vertex colour's, as shade_pixels computes it) is below the cutoff, is discarded
 * before the depth test: it leaves no depth, id or colour. */
#include "shared/coverage.h"
#include "fragment.h"
#include "alpha_test.h"

#ifndef CLS_RASTER_ROWS
#define CLS_RASTER_ROWS 1
#endif

/* The block's farthest depth is refreshed once per this many of the tile's triangles
 * (a power of two). */
#define CLS_ZMAX_REFRESH 16u

/* Triangles whose edges all span fewer fixed-point units than this (64 pixels) in x and
 * y take the 32-bit edge functions (see below). */
#define CLS_EDGE32_EXTENT (1L << 14)

/* Count row r's covered centres (the fragments), then the alpha test (at the pixel
 * centre) and the depth test LESS (equal depth goes to the earlier triangle) for the
 * covered samples. */
#define CLS_DEPTH_TEST(r, cov)                                                                           \
    do {                                                                                                 \
        if (s == n) covered += 1 & (cov);                                                                \
        float fy = (float)((y0 + (r)) * CLS_SUBPIXEL + CLS_SUBPIXEL / 2 + sdy - t->y[0]);                \
        floatN z = zx + t->dzdy * fy;                                                                    \
        z = select(z, (floatN)(0.0f), z < 0.0f);                                                         \
        z = select(z, (floatN)(1.0f), z > 1.0f);                                                         \
        intN pass = (cov) & ((z < bz[r]) | ((z == bz[r]) & (bt[r] > tri) & (bt[r] != CLS_NO_TRIANGLE))); \
        if (masked && CLS_ANY(pass))                                                                     \
            pass = alpha_test_row(&alpha, centre_x, (float)(y0 + (r)) + 0.5f, pass, textures, texels);   \
        bz[r] = select(bz[r], z, pass);                                                                  \
        bt[r] = select(bt[r], (uintN)(tri), pass);                                                       \
    } while (0)

/* Rows rs0..rs1: a sample is covered where all three edge values are >= 0 (32- or
 * 64-bit lanes, as a 32-bit mask); then the values step to the next row and the row's
 * covered samples, if it has any, take the depth test (skipping a row with none: 5-7%
 * of the raster's time with 4 and 16 samples). */
#define CLS_COVER_ROWS()                                                               \
    do {                                                                               \
        for (int r = rs0; r <= rs1; ++r) {                                             \
            intN cov = convert_intN((edge[0] >= 0) & (edge[1] >= 0) & (edge[2] >= 0)); \
            edge[0] += step[0];                                                        \
            edge[1] += step[1];                                                        \
            edge[2] += step[2];                                                        \
            if (CLS_ANY(cov)) CLS_DEPTH_TEST(r, cov);                                  \
        }                                                                              \
    } while (0)

/* Work-item lid's block of tile `tile`: rows y0 .. y0 + CLS_RASTER_ROWS - 1, columns
 * x0 + lane. */
CLS_ALWAYS_INLINE void block_origin(ClsView view, uint tile, uint lid, int* x0, int* y0) {
    int first = (int)lid * CLS_LANES * CLS_RASTER_ROWS;
    *x0 = (int)(tile % view.tiles_x) * CLS_TILE_SIZE + first % CLS_TILE_SIZE;
    *y0 = (int)(tile / view.tiles_x) * CLS_TILE_SIZE + first / CLS_TILE_SIZE;
}

/* One pass of the work-item's block (rows y0 .. y0 + CLS_RASTER_ROWS - 1, columns
 * x0 + lane) over the tile's pieces begin .. end, every pixel sampled at the n samples
 * of its pattern (n = 0: none) and at its centre (sample n): coverage by the shared
 * integer edge functions and fill rule, the alpha test, window depth by the shared
 * plane and the depth test. best_z and best_tri[s * CLS_RASTER_ROWS + r] get the winner
 * of sample s in row r; returns the covered centres per lane. */
CLS_NOINLINE intN raster_pass(ClsView view, int x0, int y0, int n, __global const ClsSetupTri* pieces,
                              __global const uint2* tile_pieces, uint begin, uint end,
                              __global const ClsTriangleIn* tris, __global const float4* clip_pos,
                              __global const ClsVertexAttr* vattr, __global const ClsObject* objects,
                              __global const ClsMaterial* materials, __global const ClsTexture* textures,
                              __global const uint* texels, floatN* best_z, uintN* best_tri) {
    intN px = (intN)(x0) + CLS_LANE_IDS;
    longN cx = convert_longN(px) * CLS_SUBPIXEL + CLS_SUBPIXEL / 2; /* fixed-point pixel centres */
    floatN centre_x = convert_floatN(px) + 0.5f;                    /* the same in pixels */
    /* Pixels outside the image start at depth 0: nothing passes LESS there, so they
     * never hold the block's farthest depth up. */
    intN inside_x = px < (int)view.width;
    for (int r = 0; r < CLS_RASTER_ROWS; ++r) {
        floatN z = select((floatN)(0.0f), (floatN)(1.0f), inside_x & (intN)(y0 + r < (int)view.height ? -1 : 0));
        for (int s = 0; s <= n; ++s) {
            best_z[s * CLS_RASTER_ROWS + r] = z;
            best_tri[s * CLS_RASTER_ROWS + r] = (uintN)(CLS_NO_TRIANGLE);
        }
    }
    intN covered = (intN)(0);

    /* The farthest depth the block holds, refreshed every few triangles: a triangle
     * whose nearest vertex (less a margin for rounding) lies beyond it cannot win any
     * pixel of the block, and is skipped (hierarchical depth rejection). */
    float block_zmax = 1.0f;
    for (uint k = begin; k < end; ++k) {
        if (((k - begin) & (CLS_ZMAX_REFRESH - 1u)) == CLS_ZMAX_REFRESH - 1u) {
            floatN m = best_z[0];
            for (int r = 1; r < (n + 1) * CLS_RASTER_ROWS; ++r) m = max(m, best_z[r]);
            block_zmax = cls_hmax_n(m);
        }
        /* The record of the piece CLS_RASTER_AHEAD places on (target.h): both cache lines
         * the 48-byte record may lie on, unless the piece is rejected already (block_zmax
         * only falls). */
        if (CLS_PREFETCH && k + CLS_RASTER_AHEAD < end) {
            const uint2 ahead = tile_pieces[k + CLS_RASTER_AHEAD];
            if (!(as_float(ahead.y) - CLS_ZMIN_MARGIN > block_zmax)) {
                __global const char* record = (__global const char*)&pieces[ahead.x];
                cls_prefetch(record);
                cls_prefetch(record + sizeof(ClsSetupTri) - 1);
            }
        }
        /* The list has each piece's zmin beside its index: a rejected piece's record is
         * never read. */
        const uint2 entry = tile_pieces[k];
        if (as_float(entry.y) - CLS_ZMIN_MARGIN > block_zmax) continue;
        __global const ClsSetupTri* t = &pieces[entry.x];
        /* Only the rows and columns of the block inside the triangle's box. */
        int r0 = max(t->min_y - y0, 0), r1 = min(t->max_y - y0, CLS_RASTER_ROWS - 1);
        if (r0 > r1 || t->max_x < x0 || t->min_x > x0 + CLS_LANES - 1) continue;
        uint tri = t->tri;
        AlphaTest alpha;
        int masked =
            CLS_TEXTURES && view.alpha_test &&
            alpha_test_setup(tri, t->x[0], t->y[0], view, tris, clip_pos, vattr, objects, materials, textures, &alpha);
        /* The coverage rule (cls_covers_sample, cls_depth_at_sample) restated on vectors,
         * not called: the rule evaluates one sample from scratch with 64-bit edges, and
         * this loop steps the edges row by row, in 32 bits where the extent allows, which
         * is most of the raster's speed. Integers are exact, so coverage is the rule's; the
         * depth is the rule's expression in its order. Held to the rule bit for bit by the
         * coverage tables of tests/test_raster_coverage.cpp and test_raster_multisample.cpp
         * (vector and one-lane builds) and the ids and depths of test_end_to_end.cpp. */
        long ex[3], ey[3], bias[3];
        long extent = 0;
        for (int e = 0; e < 3; ++e) {
            int j = e == 2 ? 0 : e + 1;
            ex[e] = (long)(t->x[j] - t->x[e]);
            ey[e] = (long)(t->y[j] - t->y[e]);
            bias[e] = cls_fill_bias(t->x[e], t->y[e], t->x[j], t->y[j]);
            long ax = ex[e] < 0 ? -ex[e] : ex[e], ay = ey[e] < 0 ? -ey[e] : ey[e];
            extent = max(extent, max(ax, ay));
        }
        /* The piece's vertical extent (fixed point): a sample row outside it has nothing. */
        const int ymin = min(min(t->y[0], t->y[1]), t->y[2]), ymax = max(max(t->y[0], t->y[1]), t->y[2]);
        for (int s = 0; s <= n; ++s) {
            /* Sample s: its offset, its rows' best, the depth plane at its columns (the
             * shared cls_depth_at_sample(), same order of operations). */
            const int sdx = s < n ? cls_sample_dx(n, s) : 0, sdy = s < n ? cls_sample_dy(n, s) : 0;
            floatN* bz = best_z + s * CLS_RASTER_ROWS;
            uintN* bt = best_tri + s * CLS_RASTER_ROWS;
            /* With samples, the rows whose sample lies within the piece's vertical extent (the
             * widened box holds more). */
            int rs0 = r0, rs1 = r1;
            if (n > 0) {
                int lo, hi;
                cls_pixel_span(ymin - sdy, ymax - sdy, (int)view.height, &lo, &hi);
                rs0 = max(r0, lo - y0), rs1 = min(r1, hi - y0);
                if (rs0 > rs1) continue;
            }
            floatN zx = t->z0 + t->dzdx * convert_floatN(convert_intN(cx) + sdx - t->x[0]);
            long cy0 = (long)(y0 + rs0) * CLS_SUBPIXEL + CLS_SUBPIXEL / 2 + sdy;
            /* Edge functions (the shared cls_edge() + fill bias) at row r0, stepped row by
             * row. A triangle under CLS_EDGE32_EXTENT across keeps every value of the block
             * within 32 bits (|E| < 2 * 2^14 * (2^14 + 2^12), 2^12 being a tile's width in
             * fixed units), so half-width vectors do. */
            if (extent < CLS_EDGE32_EXTENT) {
                intN edge[3];
                int step[3];
                for (int e = 0; e < 3; ++e) {
                    long at_x0 = ex[e] * (cy0 - (long)t->y[e]) -
                                 ey[e] * ((long)x0 * CLS_SUBPIXEL + CLS_SUBPIXEL / 2 + sdx - (long)t->x[e]) + bias[e];
                    edge[e] = (int)at_x0 - (int)ey[e] * CLS_SUBPIXEL * CLS_LANE_IDS;
                    step[e] = (int)ex[e] * CLS_SUBPIXEL;
                }
                CLS_COVER_ROWS();
            } else {
                longN edge[3];
                long step[3];
                for (int e = 0; e < 3; ++e) {
                    edge[e] = ex[e] * (cy0 - (long)t->y[e]) - ey[e] * (cx + sdx - (long)t->x[e]) + bias[e];
                    step[e] = ex[e] * CLS_SUBPIXEL;
                }
                CLS_COVER_ROWS();
            }
        }
    }

    return covered;
}

/* The block's pixel centres (best_z, best_tri: one row each) that lie inside the
 * image into depth and triangle, each winner marked in `visible` (if given), and the
 * tile's counters: fragments (covered centres) and covered pixels. Every work-item of
 * the group calls it. */
CLS_ALWAYS_INLINE void write_centres(ClsView view, uint tile, uint lid, int x0, int y0, intN covered,
                                     const floatN* best_z, const uintN* best_tri, uint write_depth,
                                     __global float* depth, __global uint* triangle, __global uint* tile_stats,
                                     __global uchar* visible, __local uint* group_counts) {
    if (lid == 0) group_counts[0] = group_counts[1] = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
    /* Write the pixels that lie inside the image; count fragments and covered pixels. */
    intN owned_lanes = (intN)(0);
    for (int r = 0; r < CLS_RASTER_ROWS; ++r) {
        int y = y0 + r;
        if (y >= (int)view.height) break;
        uint row = (uint)y * view.width + (uint)x0;
        uint ids[CLS_LANES];
        vstoreN(best_tri[r], 0, ids);
        if (x0 + CLS_LANES <= (int)view.width) {
            if (write_depth) vstoreN(best_z[r], 0, depth + row);
            vstoreN(best_tri[r], 0, triangle + row);
        } else {
            float zs[CLS_LANES];
            vstoreN(best_z[r], 0, zs);
            for (int l = 0; x0 + l < (int)view.width; ++l) {
                if (write_depth) depth[row + (uint)l] = zs[l];
                triangle[row + (uint)l] = ids[l];
            }
        }
        /* (Columns outside the image hold no triangle: they start at depth 0.) */
        owned_lanes += (best_tri[r] != CLS_NO_TRIANGLE) & 1;
        /* Mark each run of equal ids' triangle visible once (every writer stores 1). */
        if (!visible) continue;
        for (uint runs = cls_run_starts(best_tri[r]); runs; runs &= runs - 1u) visible[ids[cls_lowest_lane(runs)]] = 1;
    }
    int counts[CLS_LANES], owned_counts[CLS_LANES];
    vstoreN(covered, 0, counts);
    vstoreN(owned_lanes, 0, owned_counts);
    uint frags = 0, pixels = 0;
    for (int l = 0; l < CLS_LANES; ++l) frags += (uint)counts[l], pixels += (uint)owned_counts[l];
    atomic_add(&group_counts[0], frags);
    atomic_add(&group_counts[1], pixels);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (lid == 0) {
        tile_stats[2 * tile] = group_counts[0];
        tile_stats[2 * tile + 1] = group_counts[1];
    }
}

__kernel void raster_tiles(ClsView view, __global const ClsSetupTri* pieces, uint pair_capacity,
                           __global const uint2* tile_pieces, __global const uint* tile_start,
                           __global const uint* tile_counts, __global const ClsTriangleIn* tris,
                           __global const float4* clip_pos, __global const ClsVertexAttr* vattr,
                           __global const ClsObject* objects, __global const ClsMaterial* materials,
                           __global const ClsTexture* textures, __global const uint* texels, uint write_depth,
                           __global float* depth, __global uint* triangle, __global uint* tile_stats,
                           __global uchar* visible) {
    uint tile = get_group_id(0);
    uint lid = get_local_id(0);
    int x0, y0;
    block_origin(view, tile, lid, &x0, &y0);
    /* (A list cut short by pair_capacity only happens in a frame that is drawn again.) */
    uint begin = tile_start[tile], end = min(begin + tile_counts[tile], pair_capacity);
    /* The rows of ids (and depths) the block writes at the end, asked for writing now. */
    for (int r = 0; CLS_PREFETCH && r < CLS_RASTER_ROWS && y0 + r < (int)view.height; ++r) {
        uint row = (uint)(y0 + r) * view.width + (uint)x0;
        cls_prefetch_write(triangle + row);
        if (write_depth) cls_prefetch_write(depth + row);
    }
    floatN best_z[CLS_RASTER_ROWS];
    uintN best_tri[CLS_RASTER_ROWS];
    intN covered = raster_pass(view, x0, y0, 0, pieces, tile_pieces, begin, end, tris, clip_pos, vattr, objects,
                               materials, textures, texels, best_z, best_tri);

    __local uint counts[2]; /* the tile's fragments and covered pixels */
    write_centres(view, tile, lid, x0, y0, covered, best_z, best_tri, write_depth, depth, triangle, tile_stats, visible,
                  counts);
}

/* raster_samples' resolve: the block's rows of samples (best_tri) shaded and averaged
 * into the outputs. */
CLS_NOINLINE void resolve_samples(ClsView view, int x0, int y0, const uintN* best_tri,
                                  __global const ClsMaterial* materials, __global const ClsTexture* textures,
                                  __global const uint* texels, __global const ClsLight* lights,
                                  __global const float4* tri_shade, uint write_float, __global float4* colour,
                                  uint write_8bit, __global uchar4* colour8, uint write_coverage,
                                  __global float* coverage, uint write_samples, __global uint* sample_tri) {
    const int n = (int)view.samples;
    const float inv_n = 1.0f / (float)n;
    for (int r = 0; r < CLS_RASTER_ROWS; ++r) {
        int y = y0 + r;
        if (y >= (int)view.height) break;
        /* The row's (pixel, triangle) pairs, each once (CLS_NO_TRIANGLE: the
         * background), sample by sample: pair_of[s][l] is sample s of pixel l's. */
        uint ids[CLS_MAX_SAMPLES][CLS_LANES], pair_id[CLS_MAX_SAMPLES * CLS_LANES];
        float pair_x[CLS_MAX_SAMPLES * CLS_LANES];
        int pair_of[CLS_MAX_SAMPLES][CLS_LANES], pairs = 0;
        for (int s = 0; s < n; ++s) {
            vstoreN(best_tri[s * CLS_RASTER_ROWS + r], 0, ids[s]);
            for (int l = 0; l < CLS_LANES; ++l) {
                int t = 0;
                while (t < s && ids[t][l] != ids[s][l]) ++t;
                if (t < s) {
                    pair_of[s][l] = pair_of[t][l];
                    continue;
                }
                pair_of[s][l] = pairs;
                pair_id[pairs] = ids[s][l];
                pair_x[pairs++] = (float)(x0 + l) + 0.5f;
            }
        }
        /* Each pair shaded once at its pixel's centre, CLS_LANES pairs at a time. */
        float pair_colour[4][CLS_MAX_SAMPLES * CLS_LANES], cy[CLS_LANES];
        for (int l = 0; l < CLS_LANES; ++l) cy[l] = (float)y + 0.5f;
        for (int first = 0; first < pairs; first += CLS_LANES) {
            uint chunk[CLS_LANES];
            float cx[CLS_LANES];
            for (int l = 0; l < CLS_LANES; ++l) {
                const int k = min(first + l, pairs - 1);
                chunk[l] = first + l < pairs ? pair_id[k] : CLS_NO_TRIANGLE;
                cx[l] = pair_x[k];
            }
            floatN c[4];
            cls_shade_block(chunk, cx, cy, view, materials, lights, tri_shade, textures, texels, c);
            for (int k = 0; k < 4; ++k) vstoreN(c[k], 0, &pair_colour[k][first]);
        }
        /* The mean of each pixel's samples, in sample order; the owned fraction. */
        float C[4][CLS_LANES], cov[CLS_LANES];
        for (int l = 0; l < CLS_LANES; ++l) {
            float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            int owned = 0;
            for (int s = 0; s < n; ++s) {
                for (int k = 0; k < 4; ++k) sum[k] += pair_colour[k][pair_of[s][l]];
                owned += ids[s][l] != CLS_NO_TRIANGLE;
            }
            for (int k = 0; k < 4; ++k) C[k][l] = sum[k] * inv_n;
            cov[l] = (float)owned * inv_n;
        }
        uint packed[CLS_LANES];
        vstoreN(cls_pack_8bit_n(vloadN(0, C[0]), vloadN(0, C[1]), vloadN(0, C[2]), vloadN(0, C[3]), view.srgb_out), 0,
                packed);
        /* The row's pixels inside the image. */
        uint row = (uint)y * view.width + (uint)x0;
        for (int l = 0; l < CLS_LANES && x0 + l < (int)view.width; ++l) {
            uint p = row + (uint)l;
            if (write_float) colour[p] = (float4)(C[0][l], C[1][l], C[2][l], C[3][l]);
            if (write_8bit) ((__global uint*)colour8)[p] = packed[l];
            if (write_coverage) coverage[p] = cov[l];
            if (write_samples)
                for (int s = 0; s < n; ++s) sample_tri[p * (uint)n + (uint)s] = ids[s][l];
        }
    }
}

/* Multisampling (view.samples > 1), in place of raster_tiles and after shade_triangles
 * (every drawn triangle's record): one pass of the block over the tile's pieces for
 * every sample of the pattern and the pixel centre, each sample's winner kept on chip;
 * the centres are written as raster_tiles writes them (depth, ids, the counters: every
 * output but colour is the centre's), then the samples are resolved row by row. Each
 * (pixel, triangle) pair that owns a sample is shaded once, at the pixel centre
 * (fragment.h, the row's pairs CLS_LANES at a time), a sample no triangle owns is the
 * background, and the pixel is the plain mean of its samples' colours in sample order,
 * before the 8-bit conversion. Writes the colour (float and/or 8-bit), the coverage (the
 * fraction of owned samples) and, if asked for, every sample's triangle
 * (sample_tri[pixel * samples + s]). */
__kernel void raster_samples(ClsView view, __global const ClsSetupTri* pieces, uint pair_capacity,
                             __global const uint2* tile_pieces, __global const uint* tile_start,
                             __global const uint* tile_counts, __global const ClsTriangleIn* tris,
                             __global const float4* clip_pos, __global const ClsVertexAttr* vattr,
                             __global const ClsObject* objects, __global const ClsMaterial* materials,
                             __global const ClsTexture* textures, __global const uint* texels,
                             __global const ClsLight* lights, __global const float4* tri_shade, uint write_float,
                             __global float4* colour, uint write_8bit, __global uchar4* colour8, uint write_coverage,
                             __global float* coverage, uint write_samples, __global uint* sample_tri, uint write_depth,
                             __global float* depth, __global uint* triangle, __global uint* tile_stats) {
    uint tile = get_group_id(0);
    uint lid = get_local_id(0);
    int x0, y0;
    block_origin(view, tile, lid, &x0, &y0);
    uint begin = tile_start[tile], end = min(begin + tile_counts[tile], pair_capacity);
    const int n = (int)view.samples;
    floatN best_z[(CLS_MAX_SAMPLES + 1) * CLS_RASTER_ROWS];
    uintN best_tri[(CLS_MAX_SAMPLES + 1) * CLS_RASTER_ROWS];
    intN covered = raster_pass(view, x0, y0, n, pieces, tile_pieces, begin, end, tris, clip_pos, vattr, objects,
                               materials, textures, texels, best_z, best_tri);
    __local uint counts[2];
    write_centres(view, tile, lid, x0, y0, covered, best_z + n * CLS_RASTER_ROWS, best_tri + n * CLS_RASTER_ROWS,
                  write_depth, depth, triangle, tile_stats, 0, counts);
    resolve_samples(view, x0, y0, best_tri, materials, textures, texels, lights, tri_shade, write_float, colour,
                    write_8bit, colour8, write_coverage, coverage, write_samples, sample_tri);
}
