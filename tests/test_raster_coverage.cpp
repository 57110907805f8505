// test_raster_coverage.cpp [ref][cl]: which pixels a triangle covers and which triangle
// keeps them, at one sample per pixel (the pixel centres). The coverage rule: the
// top-left fill rule case by case, tilings that must cover every pixel exactly once,
// sub-pixel triangles, and huge triangles far outside the screen. The tables run on the
// shared coverage.h directly and through whole renderers, the reference and the OpenCL
// kernels (raster_coverage.hpp). (test_raster_multisample.cpp: the same at every sample;
// test_raster_determinism.cpp: the same scene, the same bits.)
#include "raster_coverage.hpp"

using namespace clshade;
using namespace test::raster;

// fill rule: centres on top, left, bottom, right edges and on vertices
void fill_rule_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView view = make_view(8, 8);
    // A: top edge y = 0.5, left edge x = 0.5, hypotenuse x + y = 5 (its bottom-right).
    Coverage a = cover(src, view, {screen_tri(view, 0.5, 0.5, 4.5, 0.5, 0.5, 4.5)});
    CHECK(a.at(0, 0) == 1);  // vertex on the top and left edges
    CHECK(a.at(2, 0) == 1);  // on the top edge
    CHECK(a.at(0, 2) == 1);  // on the left edge
    CHECK(a.at(2, 2) == 0);  // on the hypotenuse (a right edge)
    CHECK(a.at(4, 0) == 0);  // vertex where top edge meets the hypotenuse
    CHECK(a.at(0, 4) == 0);  // vertex where left edge meets the hypotenuse
    CHECK(a.at(1, 1) == 1);  // strictly inside
    // B: the other half of the square: bottom edge y = 4.5, right edge x = 4.5.
    Coverage b = cover(src, view, {screen_tri(view, 4.5, 4.5, 0.5, 4.5, 4.5, 0.5)});
    CHECK(b.at(2, 2) == 1);  // the hypotenuse is B's top-left edge
    CHECK(b.at(2, 4) == 0);  // on the bottom edge
    CHECK(b.at(4, 2) == 0);  // on the right edge
    CHECK(b.at(4, 4) == 0);  // bottom-right vertex
    // Winding does not matter for coverage: B reversed covers the same pixels.
    Coverage b2 = cover(src, view, {screen_tri(view, 4.5, 4.5, 4.5, 0.5, 0.5, 4.5)});
    CHECK(b2.count == b.count);
    // Together: each of the 4x4 centres inside the square exactly once.
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(a.at(x, y) + b.at(x, y) == (x < 4 && y < 4 ? 1 : 0));
    // A horizontal bottom edge and a vertical right edge exclude their centres.
    Coverage c = cover(src, view, {screen_tri(view, 6.5, 1.5, 6.5, 6.5, 1.5, 6.5)});
    CHECK(c.at(6, 3) == 0);
    CHECK(c.at(3, 6) == 0);
    CHECK(c.at(5, 5) == 1);
}

// sub-pixel triangles cover the centres they contain and nothing else
void subpixel_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView view = make_view(16, 16);
    int drawn = 0;
    // Between pixel centres: nothing to cover, so it is culled.
    Coverage none = cover(src, view, {screen_tri(view, 3.6, 3.6, 3.9, 3.6, 3.6, 3.9)}, &drawn);
    CHECK(drawn == 0);
    for (int v : none.count) CHECK(v == 0);
    // Around one centre: exactly that pixel.
    Coverage one = cover(src, view, {screen_tri(view, 5.4, 7.4, 5.7, 7.45, 5.45, 7.7)}, &drawn);
    CHECK(drawn == 1);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) CHECK(one.at(x, y) == (x == 5 && y == 7 ? 1 : 0));
    // Collapses to zero area on the 1/256 grid: culled.
    Coverage flat = cover(src, view, {screen_tri(view, 2.0, 2.0, 9.0, 2.0, 5.0, 2.0005)}, &drawn);
    CHECK(drawn == 0);
}

TEST_CASE("huge triangles far off screen are clipped to the guard band, never dropped", "[ref][coverage]") {
    ClsView view = make_view(64, 48);
    int drawn = 0;
    // Vertices a million viewports away; the triangle still covers the whole screen.
    std::array<ClsClipVert, 3> huge = {ClsClipVert{-1e6f, -1e6f, 0, 1}, ClsClipVert{3e6f, -1e6f, 0, 1},
                                       ClsClipVert{-1e6f, 3e6f, 0, 1}};
    Coverage c = cover(view, {huge}, &drawn);
    CHECK(drawn == 1);
    for (int v : c.count) CHECK(v == 1);
    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int n, split, back;
    cls_setup_triangle(huge.data(), 0, &view, pieces, &n, &split, &back);
    CHECK(split == 1);
    for (int k = 0; k < n; ++k)
        for (int v = 0; v < 3; ++v) {
            // Within the guard band, give or take float rounding at 2^20 pixels.
            const int limit = (1 << (CLS_GUARD_LOG2 + CLS_SUBPIXEL_LOG2)) + 16 * CLS_SUBPIXEL;
            CHECK(std::abs(pieces[k].x[v]) <= limit);
            CHECK(std::abs(pieces[k].y[v]) <= limit);
        }
    // Two huge triangles sharing a diagonal: every pixel exactly once.
    std::array<ClsClipVert, 3> h1 = {ClsClipVert{-5e5f, -7e5f, 0, 1}, ClsClipVert{6e5f, -7e5f, 0, 1},
                                     ClsClipVert{6e5f, 4e5f, 0, 1}};
    std::array<ClsClipVert, 3> h2 = {ClsClipVert{-5e5f, -7e5f, 0, 1}, ClsClipVert{6e5f, 4e5f, 0, 1},
                                     ClsClipVert{-5e5f, 4e5f, 0, 1}};
    Coverage pair = cover(view, {h1, h2});
    for (int v : pair.count) CHECK(v == 1);
    // Wholly to the right of the view volume: rejected.
    std::array<ClsClipVert, 3> off = {ClsClipVert{2e6f, 0, 0, 1}, ClsClipVert{3e6f, 1, 0, 1},
                                      ClsClipVert{2e6f, 1e6f, 0, 1}};
    CHECK(cls_setup_triangle(off.data(), 0, &view, pieces, &n, &split, &back) == CLS_SETUP_OUTSIDE);
    CHECK(n == 0);
    // Partly behind the eye (w < 0): clipped at the near plane, not dropped.
    std::array<ClsClipVert, 3> behind = {ClsClipVert{0, -0.5f, 0, 1}, ClsClipVert{0.5f, 0.5f, 0, 1},
                                         ClsClipVert{-3, 3, 2, -2}};
    CHECK(cls_setup_triangle(behind.data(), 0, &view, pieces, &n, &split, &back) == CLS_SETUP_DRAWN);
    CHECK(split == 1);
    CHECK(n >= 1);
}

TEST_CASE("NaN and Inf vertices are culled", "[ref][coverage]") {
    ClsView view = make_view(16, 16);
    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int n, split, back;
    std::array<ClsClipVert, 3> t = {ClsClipVert{0, 0, 0, 1}, ClsClipVert{NAN, 0, 0, 1}, ClsClipVert{0, 1, 0, 1}};
    CHECK(cls_setup_triangle(t.data(), 0, &view, pieces, &n, &split, &back) == CLS_SETUP_NONFINITE);
    t[1] = ClsClipVert{INFINITY, 0, 0, 1};
    CHECK(cls_setup_triangle(t.data(), 0, &view, pieces, &n, &split, &back) == CLS_SETUP_NONFINITE);
    CHECK(n == 0);
}

// The tables (above and in raster_coverage.hpp), from the shared rule, the reference
// renderer and the kernels (whose vector setup path and raster have their own copies of
// the rule's steps).
TEST_CASE("coverage tables: the shared rule and the reference renderer", "[ref][coverage]") {
    for (Source src : {Source::Shared, Source::Reference}) {
        fill_rule_cases(src);
        fan_cases(src);
        grid_cases(src);
        subpixel_cases(src);
    }
}

TEST_CASE("coverage tables: the OpenCL renderer, vector and one-lane builds", "[cl][coverage]") {
    on_kernels([] {
        fill_rule_cases(Source::Kernels);
        fan_cases(Source::Kernels);
        grid_cases(Source::Kernels);
        subpixel_cases(Source::Kernels);
    });
}
