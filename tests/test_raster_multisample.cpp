// test_raster_multisample.cpp [ref][cl]: coverage with several samples per pixel: the
// fill rule at every sample of every pattern and the tilings (near-plane clipping too)
// at every sample, on the shared coverage.h directly and through whole renderers, the
// reference and the OpenCL kernels (raster_coverage.hpp). (test_raster_coverage.cpp: the
// same tables at the pixel centres.)
#include "raster_coverage.hpp"

using namespace clshade;
using namespace test::raster;

// every sample of the pattern (g_samples) exactly on a top, left, bottom and right edge
// and on a vertex
void sample_fill_rule_cases(Source src) {
    INFO("coverage from " << name(src) << ", " << g_samples << " samples");
    ClsView view = make_view(8, 8);
    for (int s = 0; s < g_samples; ++s) {
        // The sample of pixel (3, 3), in pixels.
        const double px = 3.5 + cls_sample_dx(g_samples, s) / double(CLS_SUBPIXEL);
        const double py = 3.5 + cls_sample_dy(g_samples, s) / double(CLS_SUBPIXEL);
        INFO("sample " << s << " at (" << px << ", " << py << ")");
        // A horizontal edge through it, the triangle below (a top edge) or above (a bottom edge).
        CHECK(cover(src, view, {screen_tri(view, px - 2, py, px + 2, py, px, py + 2)}).at(3, 3, s) == 1);
        CHECK(cover(src, view, {screen_tri(view, px - 2, py, px + 2, py, px, py - 2)}).at(3, 3, s) == 0);
        // A vertical edge through it, the triangle to the right (a left edge) or left (a right edge).
        CHECK(cover(src, view, {screen_tri(view, px, py - 2, px, py + 2, px + 2, py)}).at(3, 3, s) == 1);
        CHECK(cover(src, view, {screen_tri(view, px, py - 2, px, py + 2, px - 2, py)}).at(3, 3, s) == 0);
        // A vertex on it: of the four triangles around it, exactly one has the sample.
        const double d[5][2] = {{2, 0}, {0, 2}, {-2, 0}, {0, -2}, {2, 0}};
        std::vector<std::array<ClsClipVert, 3>> fan;
        for (int k = 0; k < 4; ++k)
            fan.push_back(screen_tri(view, px, py, px + d[k][0], py + d[k][1], px + d[k + 1][0], py + d[k + 1][1]));
        CHECK(cover(src, view, fan).at(3, 3, s) == 1);
        // A sliver around the sample alone, between pixel centres: drawn, and it has the sample.
        if (cls_sample_dx(g_samples, s) == 0) continue;
        int drawn = 0;
        Coverage sliver =
            cover(src, view, {screen_tri(view, px - 0.04, py - 1.5, px + 0.04, py - 1.5, px, py + 1.5)}, &drawn);
        CHECK(drawn == 1);
        CHECK(sliver.at(3, 3, s) == 1);
    }
}

// a quad through the near plane, as two triangles sharing a diagonal: every sample of
// what is left of it exactly once (the shared rule only: the rendered tables put every
// triangle on one plane in front of the camera)
void near_clipped_cases() {
    const Source src = Source::Shared;
    INFO(g_samples << " samples");
    ClsView view = make_view(48, 40);
    // w = 1 throughout; z from -2 (the bottom edge, in front of the near plane z = -w) to
    // 0.5: the lower part is clipped away along y_ndc = -0.3.
    const ClsClipVert a{-1.3f, -1.4f, -2.0f, 1.0f}, b{1.2f, -1.4f, -2.0f, 1.0f}, c{1.2f, 1.3f, 0.5f, 1.0f},
        d{-1.3f, 1.3f, 0.5f, 1.0f};
    int drawn = 0;
    Coverage pair = cover(src, view, {{a, b, c}, {a, c, d}}, &drawn);
    CHECK(drawn == 2);
    size_t covered = 0, twice = 0;
    for (int v : pair.count) covered += v > 0, twice += v > 1;
    CHECK(twice == 0);
    // About the visible part: 48 columns by the rows above y_ndc = -0.3 (26 of 40).
    CHECK(covered > size_t(48 * 24 * g_samples));
    CHECK(covered < size_t(48 * 28 * g_samples));
}

TEST_CASE("coverage tables at every sample of every pattern: the shared rule and the reference",
          "[ref][coverage][multisample]") {
    for (int n : {2, 4, 8, 16}) {
        g_samples = n;
        for (Source src : {Source::Shared, Source::Reference}) {
            sample_fill_rule_cases(src);
            fan_cases(src);
            grid_cases(src);
        }
        near_clipped_cases();
    }
    g_samples = 1;
}

TEST_CASE("coverage tables at every sample of every pattern: the OpenCL renderer, vector and one-lane builds",
          "[cl][coverage][multisample]") {
    on_kernels([] {
        for (int n : {2, 4, 8, 16}) {
            g_samples = n;
            sample_fill_rule_cases(Source::Kernels);
            fan_cases(Source::Kernels);
            grid_cases(Source::Kernels);
        }
        g_samples = 1;
    });
}
