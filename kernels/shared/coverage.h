/* coverage.h: the position path and the coverage rule, written once and compiled into
 * the kernels and the C++ reference alike, so that both agree bit for bit on which
 * triangle owns every pixel. It covers: object -> clip transform and clipping (clip.h),
 * perspective divide and viewport, snapping to a 1/CLS_SUBPIXEL grid, integer edge
 * functions with the top-left fill rule, and the window-depth plane used by the depth
 * test. Shading math is NOT here: the reference
 * writes its own, so that comparing the two catches a kernel's mistake.
 * Every float expression below is written in a fixed order, and both compilers are
 * told not to contract a*b+c into fma, so host and device round identically. */
#ifndef CLSHADE_COVERAGE_H
#define CLSHADE_COVERAGE_H

#include "clip.h"

/* Result of setting up one triangle. */
#define CLS_SETUP_DRAWN 0
#define CLS_SETUP_NONFINITE 1
#define CLS_SETUP_DEGENERATE 2
#define CLS_SETUP_FACING 3
#define CLS_SETUP_OUTSIDE 4
#define CLS_SETUP_CATEGORIES 5

/* Perspective divide and viewport: screen x right, y down, z = window depth in [0,1].
 * One division per vertex: the coordinates are scaled by 1/w. */
CLS_FUNC void cls_project(ClsClipVert v, float half_w, float half_h, float* sx, float* sy, float* sz) {
    float inv_w = 1.0f / v.w;
    *sx = (v.x * inv_w) * half_w + half_w;
    *sy = half_h - (v.y * inv_w) * half_h;
    *sz = (v.z * inv_w) * 0.5f + 0.5f;
}

/* Snap a screen coordinate to the fixed-point grid (round half to even). */
CLS_FUNC int32_t cls_snap(float s) { return (int32_t)cls_rint(s * (float)CLS_SUBPIXEL); }

/* Edge function of edge a->b at point p, in fixed-point units squared; with the
 * triangle counter-clockwise on screen (positive area) the inside is positive. */
CLS_FUNC int64_t cls_edge(int32_t ax, int32_t ay, int32_t bx, int32_t by, int64_t px, int64_t py) {
    return (int64_t)(bx - ax) * (py - ay) - (int64_t)(by - ay) * (px - ax);
}

/* Top-left fill rule: a pixel centre exactly on an edge belongs to the triangle only
 * if the edge is a top edge (horizontal, interior below) or a left edge. With the
 * orientation above, those are the edges running up (dy < 0) or exactly right. A
 * centre is covered when edge + bias >= 0 for all three edges. */
CLS_FUNC int32_t cls_fill_bias(int32_t ax, int32_t ay, int32_t bx, int32_t by) {
    int32_t dx = bx - ax, dy = by - ay;
    return (dy < 0 || (dy == 0 && dx > 0)) ? 0 : -1;
}

/* Fixed-point position of the centre of pixel column (or row) p. */
CLS_FUNC int64_t cls_pixel_centre(int32_t p) { return (int64_t)p * CLS_SUBPIXEL + CLS_SUBPIXEL / 2; }

/* Multisampling's sample positions: the Direct3D 11 standard patterns (Mesa's llvmpipe
 * uses the same), in 1/16 pixel from the pixel centre, x right and y down; the pattern
 * of n samples (1: the centre, 2, 4, 8, 16) is entries n - 1 .. 2 n - 2. They lie on the
 * 1/CLS_SUBPIXEL grid, so a sample's coverage is decided exactly like a centre's. */
CLS_TABLE int32_t cls_sample_pattern[2 * CLS_MAX_SAMPLES - 1][2] = {
    {0, 0},                                                                      /* 1 */
    {4, 4},   {-4, -4},                                                          /* 2 */
    {-2, -6}, {6, -2},  {-6, 2},  {2, 6},                                        /* 4 */
    {1, -3},  {-1, 3},  {5, 1},   {-3, -5}, {-5, 5},  {-7, -1}, {3, 7}, {7, -7}, /* 8 */
    {1, 1},   {-1, -3}, {-3, 2},  {4, -1},  {-5, -2}, {2, 5},   {5, 3}, {3, -5}, /* 16 */
    {-2, 6},  {0, -7},  {-4, -6}, {-6, 4},  {-8, 0},  {7, -4},  {6, 7}, {-7, -8}};

/* Sample s of the n-sample pattern, in fixed-point units from the pixel centre. */
CLS_FUNC int32_t cls_sample_dx(int n, int s) { return cls_sample_pattern[n - 1 + s][0] * (CLS_SUBPIXEL / 16); }
CLS_FUNC int32_t cls_sample_dy(int n, int s) { return cls_sample_pattern[n - 1 + s][1] * (CLS_SUBPIXEL / 16); }

/* Does the setup triangle cover the point (dx, dy) fixed-point units from the centre of
 * pixel (px, py) (a sample; (0, 0): the centre)? */
CLS_FUNC int cls_covers_sample(CLS_GLOBAL const ClsSetupTri* t, int32_t px, int32_t py, int32_t dx, int32_t dy) {
    int64_t cx = cls_pixel_centre(px) + dx, cy = cls_pixel_centre(py) + dy;
    for (int k = 0; k < 3; ++k) {
        int j = k == 2 ? 0 : k + 1;
        if (cls_edge(t->x[k], t->y[k], t->x[j], t->y[j], cx, cy) + cls_fill_bias(t->x[k], t->y[k], t->x[j], t->y[j]) <
            0)
            return 0;
    }
    return 1;
}

/* Does the setup triangle cover the centre of pixel (px, py)? */
CLS_FUNC int cls_covers(CLS_GLOBAL const ClsSetupTri* t, int32_t px, int32_t py) {
    return cls_covers_sample(t, px, py, 0, 0);
}

/* Window depth of the setup triangle at the point (dx, dy) fixed-point units from the
 * centre of pixel (px, py), clamped to [0,1]. The raster kernel evaluates the same
 * expression on vectors, in the same order. */
CLS_FUNC float cls_depth_at_sample(CLS_GLOBAL const ClsSetupTri* t, int32_t px, int32_t py, int32_t dx, int32_t dy) {
    float fx = (float)((int32_t)cls_pixel_centre(px) + dx - t->x[0]);
    float fy = (float)((int32_t)cls_pixel_centre(py) + dy - t->y[0]);
    float z = (t->z0 + t->dzdx * fx) + t->dzdy * fy;
    return z < 0.0f ? 0.0f : (z > 1.0f ? 1.0f : z);
}

/* The same at the pixel centre. */
CLS_FUNC float cls_depth_at(CLS_GLOBAL const ClsSetupTri* t, int32_t px, int32_t py) {
    return cls_depth_at_sample(t, px, py, 0, 0);
}

/* Pixel range [lo, hi] whose centres lie in the fixed-point interval [a, b]. */
CLS_FUNC void cls_pixel_span(int32_t a, int32_t b, int32_t size, int32_t* lo, int32_t* hi) {
    const int32_t centre = CLS_SUBPIXEL / 2;
    /* ceil((a - centre) / SUBPIXEL) and floor((b - centre) / SUBPIXEL), kept non-negative
     * before shifting so that no right shift of a negative number is needed. */
    *lo = a <= centre ? 0 : ((a - centre + CLS_SUBPIXEL - 1) >> CLS_SUBPIXEL_LOG2);
    *hi = b < centre ? -1 : ((b - centre) >> CLS_SUBPIXEL_LOG2);
    if (*hi > size - 1) *hi = size - 1;
}

/* How far (fixed-point units) a pixel's samples reach past its centre: a triangle's
 * pixel box is widened by it when there are several samples, so that it holds every
 * pixel with a sample inside (the patterns reach -8/16 .. 7/16 pixel). */
CLS_FUNC int32_t cls_box_margin(uint32_t samples) { return samples > 1 ? CLS_SUBPIXEL / 2 : 0; }

/* Build the screen triangle from three projected vertices. Returns 0 when it is
 * degenerate after snapping, or its box (widened by `margin`, cls_box_margin) holds no
 * pixel of the viewport. */
CLS_FUNC int cls_make_setup_tri(const float* sx, const float* sy, const float* sz, uint32_t tri, int32_t width,
                                int32_t height, int32_t margin, ClsSetupTri* out) {
    /* A vertex the fixed-point grid cannot hold (NaN, or beyond CLS_SCREEN_LIMIT) =>
     * nothing to cover (snapping it would overflow). */
    for (int i = 0; i < 3; ++i) {
        if (!(cls_fabs(sx[i]) <= CLS_SCREEN_LIMIT && cls_fabs(sy[i]) <= CLS_SCREEN_LIMIT)) return 0;
    }
    int32_t x0 = cls_snap(sx[0]), y0 = cls_snap(sy[0]);
    int32_t x1 = cls_snap(sx[1]), y1 = cls_snap(sy[1]);
    int32_t x2 = cls_snap(sx[2]), y2 = cls_snap(sy[2]);
    float z0 = sz[0], z1 = sz[1], z2 = sz[2];
    int64_t area = cls_edge(x0, y0, x1, y1, x2, y2);
    /* Zero area after snapping => nothing to cover. */
    if (area == 0) return 0;
    /* Make it counter-clockwise on screen (positive area) by swapping vertices 1, 2. */
    if (area < 0) {
        int32_t tx = x1, ty = y1;
        float tz = z1;
        x1 = x2;
        y1 = y2;
        z1 = z2;
        x2 = tx;
        y2 = ty;
        z2 = tz;
        area = -area;
    }
    out->x[0] = x0;
    out->x[1] = x1;
    out->x[2] = x2;
    out->y[0] = y0;
    out->y[1] = y1;
    out->y[2] = y2;
    /* Pixel bounding box, clipped to the viewport. */
    int32_t minx = x0 < x1 ? x0 : x1, maxx = x0 > x1 ? x0 : x1;
    int32_t miny = y0 < y1 ? y0 : y1, maxy = y0 > y1 ? y0 : y1;
    minx = x2 < minx ? x2 : minx;
    maxx = x2 > maxx ? x2 : maxx;
    miny = y2 < miny ? y2 : miny;
    maxy = y2 > maxy ? y2 : maxy;
    int32_t lo_x, hi_x, lo_y, hi_y;
    cls_pixel_span(minx - margin, maxx + margin, width, &lo_x, &hi_x);
    cls_pixel_span(miny - margin, maxy + margin, height, &lo_y, &hi_y);
    if (lo_x > hi_x || lo_y > hi_y) return 0;
    out->min_x = (uint16_t)lo_x;
    out->min_y = (uint16_t)lo_y;
    out->max_x = (uint16_t)hi_x;
    out->max_y = (uint16_t)hi_y;
    /* Depth plane through the snapped vertices: z = z0 + dzdx * dx + dzdy * dy. */
    float dx1 = (float)(x1 - x0), dy1 = (float)(y1 - y0);
    float dx2 = (float)(x2 - x0), dy2 = (float)(y2 - y0);
    float inv_area = 1.0f / (float)area;
    out->z0 = z0;
    out->dzdx = ((z1 - z0) * dy2 - (z2 - z0) * dy1) * inv_area;
    out->dzdy = ((z2 - z0) * dx1 - (z1 - z0) * dx2) * inv_area;
    out->tri = tri;
    return 1;
}

/* The piece's least depth: its depth plane's (unclamped, evaluated as cls_depth_at_sample
 * does) at the nearest vertex. No pixel of the piece is nearer, by more than rounding,
 * than this less CLS_ZMIN_MARGIN: the raster's depth rejection of whole pieces. */
CLS_FUNC float cls_piece_zmin(const ClsSetupTri* t) {
    float z = t->z0;
    for (int k = 1; k < 3; ++k) {
        float zk = (t->z0 + t->dzdx * (float)(t->x[k] - t->x[0])) + t->dzdy * (float)(t->y[k] - t->y[0]);
        z = zk < z ? zk : z;
    }
    return z;
}

CLS_FUNC int cls_finite(ClsClipVert v) {
    return cls_isfinite(v.x) && cls_isfinite(v.y) && cls_isfinite(v.z) && cls_isfinite(v.w);
}

/* First step of setup: classify triangle c[0..3). Returns CLS_SETUP_DRAWN when it goes
 * on to be clipped and projected, else why it is dropped. *back: clockwise in window
 * space; *needs_clip: some vertex is outside the near, far or a guard-band plane. */
CLS_FUNC int cls_setup_classify(const ClsClipVert* c, const ClsView* view, int* back, int* needs_clip) {
    *back = 0;
    *needs_clip = 0;
    /* NaN or Inf anywhere => cull. */
    if (!cls_finite(c[0]) || !cls_finite(c[1]) || !cls_finite(c[2])) return CLS_SETUP_NONFINITE;
    /* Wholly outside one plane of the view volume => trivially rejected. */
    int out_l = 1, out_r = 1, out_b = 1, out_t = 1, out_n = 1, out_f = 1;
    for (int k = 0; k < 3; ++k) {
        out_l &= c[k].x < -c[k].w;
        out_r &= c[k].x > c[k].w;
        out_b &= c[k].y < -c[k].w;
        out_t &= c[k].y > c[k].w;
        out_n &= c[k].z < -c[k].w;
        out_f &= c[k].z > c[k].w;
    }
    if (out_l | out_r | out_b | out_t | out_n | out_f) return CLS_SETUP_OUTSIDE;
    /* Facing, from the unclipped triangle; zero => edge-on or degenerate. */
    float orient = cls_clip_orientation(c[0], c[1], c[2]);
    if (orient == 0.0f) return CLS_SETUP_DEGENERATE;
    *back = orient < 0.0f;
    if ((view->cull == CLS_CULL_BACK && *back) || (view->cull == CLS_CULL_FRONT && !*back)) return CLS_SETUP_FACING;
    /* Outside near, far or a guard-band plane (cls_plane_distance() < 0), unrolled. */
    for (int k = 0; k < 3; ++k) {
        float gxw = view->guard_x * c[k].w, gyw = view->guard_y * c[k].w;
        *needs_clip |= (c[k].z + c[k].w < 0.0f) | (c[k].w - c[k].z < 0.0f) | (gxw - c[k].x < 0.0f) |
                       (gxw + c[k].x < 0.0f) | (gyw - c[k].y < 0.0f) | (gyw + c[k].y < 0.0f);
    }
    return CLS_SETUP_DRAWN;
}

/* Project the convex polygon poly[0..n) and write its fan (0, i, i+1) of screen
 * triangles to out[] (at most n - 2). Returns how many cover a pixel centre. */
CLS_FUNC int cls_setup_fan(const ClsClipVert* poly, int n, uint32_t tri, const ClsView* view, ClsSetupTri* out) {
    if (n == 3) {
        float sx[3], sy[3], sz[3];
        for (int i = 0; i < 3; ++i) cls_project(poly[i], view->half_w, view->half_h, &sx[i], &sy[i], &sz[i]);
        return cls_make_setup_tri(sx, sy, sz, tri, (int32_t)view->width, (int32_t)view->height,
                                  cls_box_margin(view->samples), out);
    }
    float sx[CLS_CLIP_MAX_VERTS], sy[CLS_CLIP_MAX_VERTS], sz[CLS_CLIP_MAX_VERTS];
    for (int i = 0; i < n; ++i) cls_project(poly[i], view->half_w, view->half_h, &sx[i], &sy[i], &sz[i]);
    int count = 0;
    for (int i = 1; i + 1 < n; ++i) {
        float px[3] = {sx[0], sx[i], sx[i + 1]};
        float py[3] = {sy[0], sy[i], sy[i + 1]};
        float pz[3] = {sz[0], sz[i], sz[i + 1]};
        count += cls_make_setup_tri(px, py, pz, tri, (int32_t)view->width, (int32_t)view->height,
                                    cls_box_margin(view->samples), &out[count]);
    }
    return count;
}

/* Why a classified triangle produced no pieces: off to the side of the viewport
 * (outside) or too small to cover a pixel centre (degenerate). */
CLS_FUNC int cls_empty_category(const ClsClipVert* poly, int n, const ClsView* view) {
    int onscreen = 0;
    for (int i = 0; i < n; ++i) {
        float sx, sy, sz;
        cls_project(poly[i], view->half_w, view->half_h, &sx, &sy, &sz);
        onscreen |= sx >= 0.0f && sx <= (float)view->width && sy >= 0.0f && sy <= (float)view->height;
    }
    return onscreen ? CLS_SETUP_DEGENERATE : CLS_SETUP_OUTSIDE;
}

/* Clip the classified triangle c[0..3) into poly[] (CLS_CLIP_MAX_VERTS) and write its
 * pieces to out[] (CLS_MAX_SUBTRIS). Returns the piece count; *n gets the polygon's. */
CLS_FUNC int cls_setup_clipped(const ClsClipVert* c, uint32_t tri, const ClsView* view, ClsClipVert* poly, int* n,
                               ClsSetupTri* out) {
    ClsClipVert scratch[CLS_CLIP_MAX_VERTS];
    int split;
    poly[0] = c[0];
    poly[1] = c[1];
    poly[2] = c[2];
    *n = cls_clip_triangle(poly, scratch, view->guard_x, view->guard_y, &split);
    return *n ? cls_setup_fan(poly, *n, tri, view, out) : 0;
}

/* The whole setup of original triangle `tri` with clip-space vertices c[0..3):
 * classify it and write its screen pieces (at most CLS_MAX_SUBTRIS) to out[]. Returns
 * the category (CLS_SETUP_*); *count gets the number of pieces, *split whether
 * clipping was needed, *back whether it is clockwise in window space. The kernels run
 * the same steps, with a direct path for triangles that need no clipping. */
CLS_FUNC int cls_setup_triangle(const ClsClipVert* c, uint32_t tri, const ClsView* view, ClsSetupTri* out, int* count,
                                int* split, int* back) {
    *count = 0;
    int category = cls_setup_classify(c, view, back, split);
    if (category != CLS_SETUP_DRAWN) {
        *split = 0;
        return category;
    }
    ClsClipVert poly[CLS_CLIP_MAX_VERTS];
    int n = 3;
    if (*split) {
        *count = cls_setup_clipped(c, tri, view, poly, &n, out);
        if (n == 0) return CLS_SETUP_OUTSIDE;
    } else {
        *count = cls_setup_fan(c, 3, tri, view, out);
    }
    return *count > 0 ? CLS_SETUP_DRAWN : cls_empty_category(*split ? poly : c, n, view);
}

/* Tile range [tx0,tx1] x [ty0,ty1] a setup triangle's bounding box touches (none for
 * an empty box: min > max). Box coordinates are never negative. */
CLS_FUNC void cls_tile_range(ClsSetupTri t, int32_t* tx0, int32_t* ty0, int32_t* tx1, int32_t* ty1) {
    *tx0 = t.min_x >> CLS_TILE_LOG2;
    *ty0 = t.min_y >> CLS_TILE_LOG2;
    *tx1 = t.max_x < t.min_x ? *tx0 - 1 : t.max_x >> CLS_TILE_LOG2;
    *ty1 = t.max_y < t.min_y ? *ty0 - 1 : t.max_y >> CLS_TILE_LOG2;
}

/* A piece whose vertices span less than this (fixed-point units: 2 pixels) in x and in
 * y has at most 2 x 2 pixel centres in its box. */
#define CLS_SMALL_PIECE (2 * CLS_SUBPIXEL)

/* Does a piece that small miss every pixel centre of its box (edge functions and fill
 * rule as the raster's)? With one sample per pixel it then has nothing to rasterize,
 * and setup bins it to no tile: it stays drawn and counted, and no output changes. Most
 * triangles of a dense mesh seen from afar are such. With several samples: never. */
CLS_FUNC int cls_piece_misses(ClsSetupTri t, int samples) {
    if (samples != 1 || t.min_x > t.max_x || t.min_y > t.max_y) return 0;
    int32_t xmin = t.x[0], xmax = t.x[0], ymin = t.y[0], ymax = t.y[0];
    for (int k = 1; k < 3; ++k) {
        xmin = t.x[k] < xmin ? t.x[k] : xmin;
        xmax = t.x[k] > xmax ? t.x[k] : xmax;
        ymin = t.y[k] < ymin ? t.y[k] : ymin;
        ymax = t.y[k] > ymax ? t.y[k] : ymax;
    }
    if (xmax - xmin >= CLS_SMALL_PIECE || ymax - ymin >= CLS_SMALL_PIECE) return 0;
    for (int32_t py = t.min_y; py <= (int32_t)t.max_y; ++py) {
        for (int32_t px = t.min_x; px <= (int32_t)t.max_x; ++px) {
            int inside = 1;
            for (int k = 0; k < 3; ++k) {
                int j = k == 2 ? 0 : k + 1;
                inside &= cls_edge(t.x[k], t.y[k], t.x[j], t.y[j], cls_pixel_centre(px), cls_pixel_centre(py)) +
                              cls_fill_bias(t.x[k], t.y[k], t.x[j], t.y[j]) >=
                          0;
            }
            if (inside) return 0;
        }
    }
    return 1;
}

/* The tiles a piece is binned to: those its box touches (cls_tile_range), none if it
 * misses every centre (cls_piece_misses). */
CLS_FUNC void cls_bin_range(ClsSetupTri t, int samples, int32_t* tx0, int32_t* ty0, int32_t* tx1, int32_t* ty1) {
    cls_tile_range(t, tx0, ty0, tx1, ty1);
    if (cls_piece_misses(t, samples)) *tx1 = *tx0 - 1;
}

#endif /* CLSHADE_COVERAGE_H */
