// raster_ref.cpp: stage 4 of the reference. No tiles and no bins: every piece in scene
// order, every pixel of its box, the shared coverage rule and depth plane, and a plain
// z-buffer with OpenGL's LESS test. (The kernel resolves by the smallest (depth,
// triangle) instead; this loop is what that must equal.) The alpha test, if any, drops a
// fragment before the depth test. With several samples per pixel it runs once per
// sample, at the sample's offset from every pixel centre.
#include "reference/reference.hpp"

namespace clshade {

RefVisibility raster_ref(const ClsView& view, const std::vector<ClsSetupTri>& pieces,
                         const std::function<bool(uint32_t, int, int)>& discard, int32_t dx, int32_t dy) {
    RefVisibility vis;
    vis.depth.assign(size_t(view.width) * view.height, 1.0f);
    vis.tri.assign(size_t(view.width) * view.height, CLS_NO_TRIANGLE);
    for (const ClsSetupTri& t : pieces) {
        for (int y = t.min_y; y <= t.max_y; ++y) {
            for (int x = t.min_x; x <= t.max_x; ++x) {
                if (!cls_covers_sample(&t, x, y, dx, dy)) continue;
                ++vis.fragments;
                if (discard && discard(t.tri, x, y)) continue;
                float z = cls_depth_at_sample(&t, x, y, dx, dy);
                size_t p = size_t(y) * view.width + x;
                // kernel: min over (depth, triangle); reference: in-order LESS.
                if (z < vis.depth[p]) {
                    vis.depth[p] = z;
                    vis.tri[p] = t.tri;
                }
            }
        }
    }
    return vis;
}

}  // namespace clshade
