/* shade.cl: stage 5. One work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer and each covered pixel's ClsTriShade record (attribute planes,
 * see types.h), and write the colour: the triangle's flat colour, the interpolated
 * vertex colours (gouraud), or the lighting equation at the interpolated eye-space
 * position with the interpolated, renormalised normal (phong). The phong lanes' planes
 * are gathered, then interpolated and lit together on vectors. Uncovered pixels get
 * the background. The colour is written as float RGBA and/or as 8-bit RGBA
 * (round(clamp(c, 0, 1) * 255), halves up). */
#include "shared/coverage.h"
#include "lighting.h"

CLS_ALWAYS_INLINE uchar4 cls_to_8bit(float4 c) { return convert_uchar4(floor(clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f)); }

__kernel void shade_pixels(ClsFrame f, __global const uint* vis_tri, __global const ClsMaterial* materials,
                           __global const ClsLight* lights, __global const ClsTriShade* tri_shade, uint write_float,
                           __global float4* colour, uint write_8bit, __global uchar4* colour8) {
    uint pixels = f.width * f.height;
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= pixels) return;

    /* All background (common around objects): write it and stop. */
    int covered = 0;
    for (int l = 0; l < CLS_LANES; ++l) covered |= base + (uint)l < pixels && vis_tri[base + (uint)l] != CLS_NO_TRIANGLE;
    if (!covered) {
        uchar4 bg8 = cls_to_8bit(f.background);
        for (int l = 0; l < CLS_LANES && base + (uint)l < pixels; ++l) {
            if (write_float) colour[base + (uint)l] = f.background;
            if (write_8bit) colour8[base + (uint)l] = bg8;
        }
        return;
    }

    float4 out[CLS_LANES];
    float G[23][CLS_LANES];  /* phong lanes: q.xy, then the w plane and six attribute planes */
    int material[CLS_LANES];
    int any_phong = 0;
    for (int l = 0; l < CLS_LANES; ++l) {
        uint p = base + (uint)l;
        uint id = p < pixels ? vis_tri[p] : CLS_NO_TRIANGLE;
        material[l] = -1;
        out[l] = f.background;
        /* Nothing covers this pixel => background. */
        if (id == CLS_NO_TRIANGLE) continue;
        __global const ClsTriShade* s = &tri_shade[id];
        float4 wp = s->w_plane;
        uint mode = as_uint(wp.w) & 3u;
        if (mode == CLS_SHADE_FLAT) {
            out[l] = s->a[0];
            continue;
        }
        /* The pixel centre relative to the planes' origin. */
        float3 q = (float3)((float)(p % f.width) + 0.5f - s->a[0].w, (float)(p / f.width) + 0.5f - s->a[1].w, 1.0f);
        if (mode == CLS_SHADE_GOURAUD) {
            float inv_w = 1.0f / dot(wp.xyz, q);
            out[l] = (float4)(dot(s->a[0].xyz, q), dot(s->a[1].xyz, q), dot(s->a[2].xyz, q), dot(s->a[3].xyz, q)) * inv_w;
            continue;
        }
        if (!any_phong)
            for (int k = 0; k < 23; ++k)
                for (int j = 0; j < CLS_LANES; ++j) G[k][j] = k == 4 ? 1.0f : 0.0f;
        G[0][l] = q.x;
        G[1][l] = q.y;
        G[2][l] = wp.x;
        G[3][l] = wp.y;
        G[4][l] = wp.z;
        for (int k = 0; k < 6; ++k) {
            float4 a = s->a[k];
            G[5 + 3 * k][l] = a.x;
            G[6 + 3 * k][l] = a.y;
            G[7 + 3 * k][l] = a.z;
        }
        material[l] = (int)(as_uint(wp.w) >> 2);
        any_phong = 1;
    }
    if (any_phong) {
        /* Perspective-correct interpolation of position and normal, then lighting. */
        floatN qx = vloadN(0, G[0]), qy = vloadN(0, G[1]);
#define CLS_PLANE(k) (vloadN(0, G[5 + 3 * (k)]) * qx + vloadN(0, G[6 + 3 * (k)]) * qy + vloadN(0, G[7 + 3 * (k)]))
        floatN inv_w = 1.0f / (vloadN(0, G[2]) * qx + vloadN(0, G[3]) * qy + vloadN(0, G[4]));
        floatN px = CLS_PLANE(0) * inv_w, py = CLS_PLANE(1) * inv_w, pz = CLS_PLANE(2) * inv_w;
        floatN nx = CLS_PLANE(3) * inv_w, ny = CLS_PLANE(4) * inv_w, nz = CLS_PLANE(5) * inv_w;
#undef CLS_PLANE
        cls_normalize_n(&nx, &ny, &nz);
        ClsMaterialN m = cls_material_n(materials, material);
        floatN r, g, b;
        cls_light_n(px, py, pz, nx, ny, nz, &m, lights, f, &r, &g, &b);
        float R[CLS_LANES], Gr[CLS_LANES], B[CLS_LANES];
        vstoreN(r, 0, R);
        vstoreN(g, 0, Gr);
        vstoreN(b, 0, B);
        for (int l = 0; l < CLS_LANES; ++l)
            if (material[l] >= 0) out[l] = (float4)(R[l], Gr[l], B[l], clamp(materials[material[l]].diffuse.w, 0.0f, 1.0f));
    }
    for (int l = 0; l < CLS_LANES && base + (uint)l < pixels; ++l) {
        if (write_float) colour[base + (uint)l] = out[l];
        if (write_8bit) colour8[base + (uint)l] = cls_to_8bit(out[l]);
    }
}
