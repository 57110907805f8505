/* shade.cl: stage 5. One work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer and each covered pixel's ClsTriShade record (attribute planes,
 * see types.h), and write the colour: the triangle's flat colour, the interpolated
 * vertex colours (gouraud), or the lighting equation at the interpolated eye-space
 * position with the interpolated, renormalised normal (phong). Each lane's planes are
 * gathered first; interpolation, lighting and the 8-bit conversion then run on all
 * lanes at once. Uncovered pixels get the background. The colour is written as float
 * RGBA and/or as 8-bit RGBA (round(clamp(c, 0, 1) * 255), halves up). */
#include "shared/coverage.h"
#include "lighting.h"

#define CLS_LANE_UNUSED 3u /* a lane's mode when it is background or flat */

CLS_ALWAYS_INLINE floatN cls_to_8bit_n(floatN c) { return floor(clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f); }

__kernel void shade_pixels(ClsFrame f, __global const uint* vis_tri, __global const ClsMaterial* materials,
                           __global const ClsLight* lights, __global const ClsTriShade* tri_shade, uint write_float,
                           __global float4* colour, uint write_8bit, __global uchar4* colour8) {
    uint pixels = f.width * f.height;
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= pixels) return;
    /* Pixel coordinates of lane 0 (lanes run on along the row, wrapping to the next). */
    uint x = base % f.width, y = base / f.width;

    /* Gather: the final colour of background and flat lanes, the planes of the others. */
    float C[4][CLS_LANES];   /* rgba */
    float G[23][CLS_LANES];  /* q.xy, the w plane, six attribute planes */
    uint mode[CLS_LANES];
    int material[CLS_LANES];
    int interpolated = 0, any_phong = 0;
    CLS_FILL_ROWS(G, 23, 0.0f);
    vstoreN((floatN)(1.0f), 0, G[4]);  /* w = 1 on unused lanes */
    for (int l = 0; l < CLS_LANES; ++l, ++x) {
        if (x >= f.width) x = 0, ++y;
        uint p = base + (uint)l;
        uint id = p < pixels ? vis_tri[p] : CLS_NO_TRIANGLE;
        float4 c = f.background;
        mode[l] = CLS_LANE_UNUSED;
        material[l] = -1;
        if (id != CLS_NO_TRIANGLE) {
            __global const ClsTriShade* s = &tri_shade[id];
            float4 wp = s->w_plane;
            uint m = as_uint(wp.w) & 3u;
            if (m == CLS_SHADE_FLAT) {
                c = s->a[0];
            } else {
                mode[l] = m;
                interpolated = 1;
                /* The pixel centre relative to the planes' origin. */
                G[0][l] = (float)x + 0.5f - s->a[0].w;
                G[1][l] = (float)y + 0.5f - s->a[1].w;
                G[2][l] = wp.x;
                G[3][l] = wp.y;
                G[4][l] = wp.z;
                float4 a0 = s->a[0], a1 = s->a[1], a2 = s->a[2], a3 = s->a[3], a4 = s->a[4], a5 = s->a[5];
                G[5][l] = a0.x, G[6][l] = a0.y, G[7][l] = a0.z;
                G[8][l] = a1.x, G[9][l] = a1.y, G[10][l] = a1.z;
                G[11][l] = a2.x, G[12][l] = a2.y, G[13][l] = a2.z;
                G[14][l] = a3.x, G[15][l] = a3.y, G[16][l] = a3.z;
                G[17][l] = a4.x, G[18][l] = a4.y, G[19][l] = a4.z;
                G[20][l] = a5.x, G[21][l] = a5.y, G[22][l] = a5.z;
                if (m == CLS_SHADE_PHONG) {
                    material[l] = (int)(as_uint(wp.w) >> 2);
                    c.w = clamp(materials[material[l]].diffuse.w, 0.0f, 1.0f);
                    any_phong = 1;
                }
            }
        }
        C[0][l] = c.x;
        C[1][l] = c.y;
        C[2][l] = c.z;
        C[3][l] = c.w;
    }

    floatN r = vloadN(0, C[0]), g = vloadN(0, C[1]), b = vloadN(0, C[2]), a = vloadN(0, C[3]);
    if (interpolated) {
        /* Perspective-correct interpolation: value = plane . q / (w plane . q). */
        uint modes[CLS_LANES];
        for (int l = 0; l < CLS_LANES; ++l) modes[l] = mode[l];
        uintN lane_mode = vloadN(0, modes);
        floatN qx = vloadN(0, G[0]), qy = vloadN(0, G[1]);
#define CLS_PLANE(k) (vloadN(0, G[5 + 3 * (k)]) * qx + vloadN(0, G[6 + 3 * (k)]) * qy + vloadN(0, G[7 + 3 * (k)]))
        floatN inv_w = 1.0f / (vloadN(0, G[2]) * qx + vloadN(0, G[3]) * qy + vloadN(0, G[4]));
        floatN v0 = CLS_PLANE(0) * inv_w, v1 = CLS_PLANE(1) * inv_w, v2 = CLS_PLANE(2) * inv_w;
        floatN v3 = CLS_PLANE(3) * inv_w;
        /* Gouraud lanes: the interpolated colour. */
        intN gouraud = lane_mode == CLS_SHADE_GOURAUD;
        r = select(r, v0, gouraud);
        g = select(g, v1, gouraud);
        b = select(b, v2, gouraud);
        a = select(a, v3, gouraud);
        /* Phong lanes: light the interpolated position with the renormalised normal. */
        if (any_phong) {
            floatN nx = v3, ny = CLS_PLANE(4) * inv_w, nz = CLS_PLANE(5) * inv_w;
            cls_normalize_n(&nx, &ny, &nz);
            ClsMaterialN m = cls_material_n(materials, material);
            floatN lr, lg, lb;
            cls_light_n(v0, v1, v2, nx, ny, nz, &m, lights, f, &lr, &lg, &lb);
            intN phong = lane_mode == CLS_SHADE_PHONG;
            r = select(r, lr, phong);
            g = select(g, lg, phong);
            b = select(b, lb, phong);
        }
#undef CLS_PLANE
    }

    /* Write float and/or 8-bit colour. */
    vstoreN(r, 0, C[0]);
    vstoreN(g, 0, C[1]);
    vstoreN(b, 0, C[2]);
    vstoreN(a, 0, C[3]);
    float E[4][CLS_LANES];
    if (write_8bit) {
        vstoreN(cls_to_8bit_n(r), 0, E[0]);
        vstoreN(cls_to_8bit_n(g), 0, E[1]);
        vstoreN(cls_to_8bit_n(b), 0, E[2]);
        vstoreN(cls_to_8bit_n(a), 0, E[3]);
    }
    for (int l = 0; l < CLS_LANES && base + (uint)l < pixels; ++l) {
        if (write_float) colour[base + (uint)l] = (float4)(C[0][l], C[1][l], C[2][l], C[3][l]);
        if (write_8bit) colour8[base + (uint)l] = (uchar4)((uchar)E[0][l], (uchar)E[1][l], (uchar)E[2][l], (uchar)E[3][l]);
    }
}
