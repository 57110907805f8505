/* limits.h: the sizes every stage agrees on, written as *_LOG2 constants with the
 * derived sizes next to them. Changing one here changes host, kernels and reference. */
#ifndef CLSHADE_LIMITS_H
#define CLSHADE_LIMITS_H

/* Sub-pixel precision of snapped vertex positions: 1/256 pixel. */
#define CLS_SUBPIXEL_LOG2 8
#define CLS_SUBPIXEL (1 << CLS_SUBPIXEL_LOG2)

/* Screen tiles are 16x16 pixels; one work-group rasterizes one tile. */
#define CLS_TILE_LOG2 4
#define CLS_TILE_SIZE (1 << CLS_TILE_LOG2)
#define CLS_TILE_PIXELS (CLS_TILE_SIZE * CLS_TILE_SIZE)

/* Guard band: after clipping, every window coordinate lies within +-2^20 pixels, so
 * snapped coordinates fit in 29 bits and edge functions in 64-bit integers. */
#define CLS_GUARD_LOG2 20
/* A projected coordinate past twice the guard band (only a vertex at w ~ 0 gets there,
 * or one that is not finite) is not snapped: its triangle covers nothing. */
#define CLS_SCREEN_LIMIT ((float)(1 << (CLS_GUARD_LOG2 + 1)))

/* Clipping one triangle against near, far and four guard-band planes yields a convex
 * polygon of at most 3 + 6 vertices, i.e. at most 7 triangles of a fan. */
#define CLS_CLIP_MAX_VERTS 9
#define CLS_MAX_SUBTRIS (CLS_CLIP_MAX_VERTS - 2)

/* Scans process blocks of 2^10 elements per work-item. */
#define CLS_SCAN_BLOCK_LOG2 10
#define CLS_SCAN_BLOCK (1 << CLS_SCAN_BLOCK_LOG2)

/* Margin under a piece's least vertex depth within which its interpolated depths may
 * fall by rounding (they are convex combinations of the vertex depths up to ~1e-7). */
#define CLS_ZMIN_MARGIN 1e-6f

/* Visibility-buffer value of a pixel no triangle covers. */
#define CLS_NO_TRIANGLE 0xFFFFFFFFu

/* Multisampling: 1, 2, 4, 8 or 16 samples per pixel (coverage.h has the positions). */
#define CLS_MAX_SAMPLES 16

/* Largest image side accepted by the scene format. */
#define CLS_MAX_IMAGE_SIZE 16384

#endif /* CLSHADE_LIMITS_H */
