/* common.h (kernels only): small helpers more than one stage uses. */
#ifndef CLSHADE_COMMON_H
#define CLSHADE_COMMON_H

#include "shared/coverage.h"

#define CLS_ALWAYS_INLINE static inline __attribute__((always_inline))

/* The clip-space vertices of triangle t, as the shared setup rule takes them. */
CLS_ALWAYS_INLINE void cls_load_clip(__global const ClsVertexOut* v, ClsTriangleIn t, ClsClipVert* c) {
    float4 p[3] = {v[t.v0].clip, v[t.v1].clip, v[t.v2].clip};
    for (int k = 0; k < 3; ++k) {
        c[k].x = p[k].x;
        c[k].y = p[k].y;
        c[k].z = p[k].z;
        c[k].w = p[k].w;
    }
}

#endif /* CLSHADE_COMMON_H */
