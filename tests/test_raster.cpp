// test_raster.cpp [ref][cl]: which pixels a triangle covers and which triangle keeps
// them. The coverage rule: the top-left fill rule case by case, tilings that must cover
// every pixel exactly once, sub-pixel triangles, and huge triangles far outside the
// screen; with several samples per pixel, the fill rule at every sample of every
// pattern and the tilings (near-plane clipping too) at every sample. The tables run on the shared coverage.h directly
// and through whole renderers, the reference and the OpenCL kernels (coverage counts from triangle ids rendered in
// scene order and reversed, on coplanar geometry where every pixel is a depth tie).
// Then determinism: the same scene gives bit-identical output on every run (depth ties
// go to the earlier triangle), for every work-group size and every lane width.
#include <cstdlib>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

// Samples per pixel of the coverage tables (1: the pixel centres).
int g_samples = 1;

ClsView frame(int w, int h) {
    ClsView f{};
    f.samples = uint32_t(g_samples);
    f.width = uint32_t(w);
    f.height = uint32_t(h);
    f.half_w = 0.5f * w;
    f.half_h = 0.5f * h;
    f.guard_x = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / w - 1.0);
    f.guard_y = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / h - 1.0);
    return f;
}

// A clip-space vertex (w = 1) at screen position (sx, sy) of frame f.
ClsClipVert at_screen(const ClsView& f, double sx, double sy, double z = 0.0) {
    return ClsClipVert{float(sx / f.half_w - 1.0), float(1.0 - sy / f.half_h), float(z), 1.0f};
}

// Where coverage comes from: the shared rule called directly, or a whole renderer.
enum class Source { Shared, Reference, Kernels };
const char* name(Source s) {
    return s == Source::Shared ? "shared coverage.h" : s == Source::Reference ? "reference" : "kernels";
}

struct Coverage {
    std::vector<int>
        count;  // pieces covering each sample (pixel * samples + s; from a renderer: 0, 1, or 2 for "more")
    int w = 0, h = 0, n = 1;
    int at(int x, int y, int s = 0) const { return count[(size_t(y) * w + x) * n + s]; }
};

// The renderer that the kernel source uses (set by the [cl] test cases below).
clshade::Renderer* g_kernels = nullptr;

// The triangles as a scene of one mesh on the plane z = 0 (test::ScreenPlane), in the
// given order or reversed; every pixel is a depth tie, so the earliest triangle covering
// a centre owns it.
Scene screen_scene(const ClsView& f, const std::vector<std::array<ClsClipVert, 3>>& tris, bool reversed) {
    test::ScreenPlane sp{int(f.width), int(f.height)};
    Mesh m;
    for (size_t i = 0; i < tris.size(); ++i) {
        const auto& t = tris[reversed ? tris.size() - 1 - i : i];
        for (const ClsClipVert& v : t) {
            // Back from clip space (w = 1) to the screen position, then onto the plane.
            double sx = (double(v.x) / v.w + 1.0) * f.half_w, sy = (1.0 - double(v.y) / v.w) * f.half_h;
            m.positions.push_back(sp.at(sx, sy));
            m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        }
        uint32_t b = uint32_t(3 * i);
        m.triangles.emplace_back(b, b + 1, b + 2);
    }
    Scene s;
    s.image.width = int(f.width);
    s.image.height = int(f.height);
    s.image.samples = int(f.samples);
    s.camera = sp.camera();
    s.objects = {test::object(m)};
    return s;
}

// Coverage counts through a renderer: render in scene order and reversed. A centre no
// triangle covers has no owner; one that exactly one covers has the same owner both
// ways; one that two or more cover has the first in one order and the last in the
// other. `drawn` counts the drawn triangles (the renderer's counter).
Coverage cover_rendered(Renderer& r, const ClsView& f, const std::vector<std::array<ClsClipVert, 3>>& tris,
                        int* drawn) {
    Coverage c;
    c.w = int(f.width);
    c.h = int(f.height);
    c.n = int(f.samples);
    c.count.assign(size_t(c.w) * c.h * c.n, 0);
    r.upload(screen_scene(f, tris, false));
    Frame forward = r.render();
    r.upload(screen_scene(f, tris, true));
    Frame backward = r.render();
    if (drawn) *drawn = int(forward.stats.drawn);
    CHECK(forward.stats.drawn == backward.stats.drawn);
    const uint32_t n = uint32_t(tris.size()), none = 0xFFFFFFFFu;
    // The owners the shared rule gives: the first and the last triangle covering a centre.
    std::vector<uint32_t> shared_first(c.count.size(), none), shared_last(c.count.size(), none);
    for (uint32_t t = 0; t < n; ++t) {
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int k, split, back;
        cls_setup_triangle(tris[t].data(), t, &f, pieces, &k, &split, &back);
        for (int i = 0; i < k; ++i)
            for (int y = pieces[i].min_y; y <= pieces[i].max_y; ++y)
                for (int x = pieces[i].min_x; x <= pieces[i].max_x; ++x)
                    for (int s = 0; s < c.n; ++s) {
                        if (!cls_covers_sample(&pieces[i], x, y, cls_sample_dx(c.n, s), cls_sample_dy(c.n, s)))
                            continue;
                        size_t p = (size_t(y) * c.w + x) * c.n + s;
                        if (shared_first[p] == none) shared_first[p] = t;
                        shared_last[p] = t;
                    }
    }
    size_t other_owner = 0;
    REQUIRE(forward.sample_triangle.size() == c.count.size());
    REQUIRE(backward.sample_triangle.size() == c.count.size());
    for (size_t p = 0; p < c.count.size(); ++p) {
        uint32_t first = forward.sample_triangle[p], last = backward.sample_triangle[p];
        other_owner += first != shared_first[p] || (last == none ? none : n - 1 - last) != shared_last[p];
        REQUIRE((first == none) == (last == none));
        if (first == none) continue;
        REQUIRE(first < n);
        REQUIRE(last < n);
        c.count[p] = first == n - 1 - last ? 1 : 2;
    }
    INFO(other_owner << " samples owned by another triangle than the shared rule says");
    CHECK(other_owner == 0);
    return c;
}

Coverage cover(Source source, const ClsView& f, const std::vector<std::array<ClsClipVert, 3>>& tris,
               int* drawn = nullptr) {
    if (source == Source::Reference) {
        RenderOptions o;
        o.outputs.sample_triangle = true;
        auto ref = open_renderer("reference", o);
        return cover_rendered(*ref, f, tris, drawn);
    }
    if (source == Source::Kernels) {
        REQUIRE(g_kernels);
        return cover_rendered(*g_kernels, f, tris, drawn);
    }
    Coverage c;
    c.w = int(f.width);
    c.h = int(f.height);
    c.n = int(f.samples);
    c.count.assign(size_t(c.w) * c.h * c.n, 0);
    if (drawn) *drawn = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int n, split, back;
        int cat = cls_setup_triangle(tris[t].data(), uint32_t(t), &f, pieces, &n, &split, &back);
        if (drawn) *drawn += cat == CLS_SETUP_DRAWN;
        for (int k = 0; k < n; ++k) {
            const ClsSetupTri& p = pieces[k];
            CHECK(p.min_x >= 0);
            CHECK(p.max_x < c.w);
            for (int y = p.min_y; y <= p.max_y; ++y)
                for (int x = p.min_x; x <= p.max_x; ++x)
                    for (int s = 0; s < c.n; ++s)
                        c.count[(size_t(y) * c.w + x) * c.n + s] +=
                            cls_covers_sample(&p, x, y, cls_sample_dx(c.n, s), cls_sample_dy(c.n, s));
        }
    }
    return c;
}

Coverage cover(const ClsView& f, const std::vector<std::array<ClsClipVert, 3>>& tris, int* drawn = nullptr) {
    return cover(Source::Shared, f, tris, drawn);
}

std::array<ClsClipVert, 3> screen_tri(const ClsView& f, double ax, double ay, double bx, double by, double cx,
                                      double cy) {
    return {at_screen(f, ax, ay), at_screen(f, bx, by), at_screen(f, cx, cy)};
}

}  // namespace

// fill rule: centres on top, left, bottom, right edges and on vertices
void fill_rule_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView f = frame(8, 8);
    // A: top edge y = 0.5, left edge x = 0.5, hypotenuse x + y = 5 (its bottom-right).
    Coverage a = cover(src, f, {screen_tri(f, 0.5, 0.5, 4.5, 0.5, 0.5, 4.5)});
    CHECK(a.at(0, 0) == 1);  // vertex on the top and left edges
    CHECK(a.at(2, 0) == 1);  // on the top edge
    CHECK(a.at(0, 2) == 1);  // on the left edge
    CHECK(a.at(2, 2) == 0);  // on the hypotenuse (a right edge)
    CHECK(a.at(4, 0) == 0);  // vertex where top edge meets the hypotenuse
    CHECK(a.at(0, 4) == 0);  // vertex where left edge meets the hypotenuse
    CHECK(a.at(1, 1) == 1);  // strictly inside
    // B: the other half of the square: bottom edge y = 4.5, right edge x = 4.5.
    Coverage b = cover(src, f, {screen_tri(f, 4.5, 4.5, 0.5, 4.5, 4.5, 0.5)});
    CHECK(b.at(2, 2) == 1);  // the hypotenuse is B's top-left edge
    CHECK(b.at(2, 4) == 0);  // on the bottom edge
    CHECK(b.at(4, 2) == 0);  // on the right edge
    CHECK(b.at(4, 4) == 0);  // bottom-right vertex
    // Winding does not matter for coverage: B reversed covers the same pixels.
    Coverage b2 = cover(src, f, {screen_tri(f, 4.5, 4.5, 4.5, 0.5, 0.5, 4.5)});
    CHECK(b2.count == b.count);
    // Together: each of the 4x4 centres inside the square exactly once.
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) CHECK(a.at(x, y) + b.at(x, y) == (x < 4 && y < 4 ? 1 : 0));
    // A horizontal bottom edge and a vertical right edge exclude their centres.
    Coverage c = cover(src, f, {screen_tri(f, 6.5, 1.5, 6.5, 6.5, 1.5, 6.5)});
    CHECK(c.at(6, 3) == 0);
    CHECK(c.at(3, 6) == 0);
    CHECK(c.at(5, 5) == 1);
}

// a fan around a point covers every pixel of its polygon once
void fan_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView f = frame(64, 64);
    // Square [2.5, 60.5]^2 with points along its edges, fanned around an off-grid centre
    // and, separately, around a centre that sits on a pixel centre.
    std::vector<glm::dvec2> ring;
    for (int i = 0; i < 8; ++i) ring.emplace_back(2.5 + 58.0 * i / 8, 2.5);
    for (int i = 0; i < 8; ++i) ring.emplace_back(60.5, 2.5 + 58.0 * i / 8);
    for (int i = 0; i < 8; ++i) ring.emplace_back(60.5 - 58.0 * i / 8, 60.5);
    for (int i = 0; i < 8; ++i) ring.emplace_back(2.5, 60.5 - 58.0 * i / 8);
    Coverage whole =
        cover(src, f, {screen_tri(f, 2.5, 2.5, 60.5, 2.5, 60.5, 60.5), screen_tri(f, 2.5, 2.5, 60.5, 60.5, 2.5, 60.5)});
    for (glm::dvec2 centre : {glm::dvec2(31.37, 29.81), glm::dvec2(30.5, 30.5)}) {
        std::vector<std::array<ClsClipVert, 3>> fan;
        for (size_t i = 0; i < ring.size(); ++i) {
            glm::dvec2 a = ring[i], b = ring[(i + 1) % ring.size()];
            fan.push_back(screen_tri(f, centre.x, centre.y, a.x, a.y, b.x, b.y));
        }
        Coverage c = cover(src, f, fan);
        size_t twice = 0, holes = 0, inside = 0;
        for (size_t p = 0; p < c.count.size(); ++p) {
            twice += c.count[p] > 1;
            holes += whole.count[p] == 1 && c.count[p] == 0;
            inside += whole.count[p];
        }
        INFO("centre (" << centre.x << ", " << centre.y << "): " << twice << " pixels hit twice, " << holes
                        << " holes");
        CHECK(inside == size_t(58 * 58 * g_samples));
        CHECK(twice == 0);
        CHECK(holes == 0);
        CHECK(c.count == whole.count);
    }
}

// a jittered grid of triangles covers every pixel once
void grid_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView f = frame(80, 60);
    const int n = 12;
    std::srand(7);
    // Grid vertices over [3.25, 75.75] x [2.5, 57.5]; interior ones jittered.
    std::vector<glm::dvec2> v((n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            glm::dvec2 p(3.25 + 72.5 * i / n, 2.5 + 55.0 * j / n);
            if (i > 0 && i < n && j > 0 && j < n)
                p += glm::dvec2(std::rand() % 100 - 50, std::rand() % 100 - 50) * 0.02;  // < 1 px: no folds
            v[j * (n + 1) + i] = p;
        }
    }
    std::vector<std::array<ClsClipVert, 3>> tris;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            glm::dvec2 a = v[j * (n + 1) + i], b = v[j * (n + 1) + i + 1], c = v[(j + 1) * (n + 1) + i + 1],
                       d = v[(j + 1) * (n + 1) + i];
            tris.push_back(screen_tri(f, a.x, a.y, b.x, b.y, c.x, c.y));
            tris.push_back(screen_tri(f, a.x, a.y, c.x, c.y, d.x, d.y));
        }
    }
    Coverage c = cover(src, f, tris);
    Coverage whole = cover(
        src, f, {screen_tri(f, 3.25, 2.5, 75.75, 2.5, 75.75, 57.5), screen_tri(f, 3.25, 2.5, 75.75, 57.5, 3.25, 57.5)});
    size_t twice = 0, holes = 0;
    for (size_t p = 0; p < c.count.size(); ++p) {
        twice += c.count[p] > 1;
        holes += whole.count[p] == 1 && c.count[p] == 0;
    }
    INFO(twice << " pixels hit twice, " << holes << " holes");
    CHECK(c.count == whole.count);
}

// sub-pixel triangles cover the centres they contain and nothing else
void subpixel_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView f = frame(16, 16);
    int drawn = 0;
    // Between pixel centres: nothing to cover, so it is culled.
    Coverage none = cover(src, f, {screen_tri(f, 3.6, 3.6, 3.9, 3.6, 3.6, 3.9)}, &drawn);
    CHECK(drawn == 0);
    for (int v : none.count) CHECK(v == 0);
    // Around one centre: exactly that pixel.
    Coverage one = cover(src, f, {screen_tri(f, 5.4, 7.4, 5.7, 7.45, 5.45, 7.7)}, &drawn);
    CHECK(drawn == 1);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) CHECK(one.at(x, y) == (x == 5 && y == 7 ? 1 : 0));
    // Collapses to zero area on the 1/256 grid: culled.
    Coverage flat = cover(src, f, {screen_tri(f, 2.0, 2.0, 9.0, 2.0, 5.0, 2.0005)}, &drawn);
    CHECK(drawn == 0);
}

// every sample of the pattern (g_samples) exactly on a top, left, bottom and right edge
// and on a vertex
void sample_fill_rule_cases(Source src) {
    INFO("coverage from " << name(src) << ", " << g_samples << " samples");
    ClsView f = frame(8, 8);
    for (int s = 0; s < g_samples; ++s) {
        // The sample of pixel (3, 3), in pixels.
        const double px = 3.5 + cls_sample_dx(g_samples, s) / double(CLS_SUBPIXEL);
        const double py = 3.5 + cls_sample_dy(g_samples, s) / double(CLS_SUBPIXEL);
        INFO("sample " << s << " at (" << px << ", " << py << ")");
        // A horizontal edge through it, the triangle below (a top edge) or above (a bottom edge).
        CHECK(cover(src, f, {screen_tri(f, px - 2, py, px + 2, py, px, py + 2)}).at(3, 3, s) == 1);
        CHECK(cover(src, f, {screen_tri(f, px - 2, py, px + 2, py, px, py - 2)}).at(3, 3, s) == 0);
        // A vertical edge through it, the triangle to the right (a left edge) or left (a right edge).
        CHECK(cover(src, f, {screen_tri(f, px, py - 2, px, py + 2, px + 2, py)}).at(3, 3, s) == 1);
        CHECK(cover(src, f, {screen_tri(f, px, py - 2, px, py + 2, px - 2, py)}).at(3, 3, s) == 0);
        // A vertex on it: of the four triangles around it, exactly one has the sample.
        const double d[5][2] = {{2, 0}, {0, 2}, {-2, 0}, {0, -2}, {2, 0}};
        std::vector<std::array<ClsClipVert, 3>> fan;
        for (int k = 0; k < 4; ++k)
            fan.push_back(screen_tri(f, px, py, px + d[k][0], py + d[k][1], px + d[k + 1][0], py + d[k + 1][1]));
        CHECK(cover(src, f, fan).at(3, 3, s) == 1);
        // A sliver around the sample alone, between pixel centres: drawn, and it has the sample.
        if (cls_sample_dx(g_samples, s) == 0) continue;
        int drawn = 0;
        Coverage sliver =
            cover(src, f, {screen_tri(f, px - 0.04, py - 1.5, px + 0.04, py - 1.5, px, py + 1.5)}, &drawn);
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
    ClsView f = frame(48, 40);
    // w = 1 throughout; z from -2 (the bottom edge, in front of the near plane z = -w) to
    // 0.5: the lower part is clipped away along y_ndc = -0.3.
    const ClsClipVert a{-1.3f, -1.4f, -2.0f, 1.0f}, b{1.2f, -1.4f, -2.0f, 1.0f}, c{1.2f, 1.3f, 0.5f, 1.0f},
        d{-1.3f, 1.3f, 0.5f, 1.0f};
    int drawn = 0;
    Coverage pair = cover(src, f, {{a, b, c}, {a, c, d}}, &drawn);
    CHECK(drawn == 2);
    size_t covered = 0, twice = 0;
    for (int v : pair.count) covered += v > 0, twice += v > 1;
    CHECK(twice == 0);
    // About the visible part: 48 columns by the rows above y_ndc = -0.3 (26 of 40).
    CHECK(covered > size_t(48 * 24 * g_samples));
    CHECK(covered < size_t(48 * 28 * g_samples));
}

TEST_CASE("huge triangles far off screen are clipped to the guard band, never dropped", "[ref][coverage]") {
    ClsView f = frame(64, 48);
    int drawn = 0;
    // Vertices a million viewports away; the triangle still covers the whole screen.
    std::array<ClsClipVert, 3> huge = {ClsClipVert{-1e6f, -1e6f, 0, 1}, ClsClipVert{3e6f, -1e6f, 0, 1},
                                       ClsClipVert{-1e6f, 3e6f, 0, 1}};
    Coverage c = cover(f, {huge}, &drawn);
    CHECK(drawn == 1);
    for (int v : c.count) CHECK(v == 1);
    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int n, split, back;
    cls_setup_triangle(huge.data(), 0, &f, pieces, &n, &split, &back);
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
    Coverage pair = cover(f, {h1, h2});
    for (int v : pair.count) CHECK(v == 1);
    // Wholly to the right of the view volume: rejected.
    std::array<ClsClipVert, 3> off = {ClsClipVert{2e6f, 0, 0, 1}, ClsClipVert{3e6f, 1, 0, 1},
                                      ClsClipVert{2e6f, 1e6f, 0, 1}};
    CHECK(cls_setup_triangle(off.data(), 0, &f, pieces, &n, &split, &back) == CLS_SETUP_OUTSIDE);
    CHECK(n == 0);
    // Partly behind the eye (w < 0): clipped at the near plane, not dropped.
    std::array<ClsClipVert, 3> behind = {ClsClipVert{0, -0.5f, 0, 1}, ClsClipVert{0.5f, 0.5f, 0, 1},
                                         ClsClipVert{-3, 3, 2, -2}};
    CHECK(cls_setup_triangle(behind.data(), 0, &f, pieces, &n, &split, &back) == CLS_SETUP_DRAWN);
    CHECK(split == 1);
    CHECK(n >= 1);
}

TEST_CASE("NaN and Inf vertices are culled", "[ref][coverage]") {
    ClsView f = frame(16, 16);
    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int n, split, back;
    std::array<ClsClipVert, 3> t = {ClsClipVert{0, 0, 0, 1}, ClsClipVert{NAN, 0, 0, 1}, ClsClipVert{0, 1, 0, 1}};
    CHECK(cls_setup_triangle(t.data(), 0, &f, pieces, &n, &split, &back) == CLS_SETUP_NONFINITE);
    t[1] = ClsClipVert{INFINITY, 0, 0, 1};
    CHECK(cls_setup_triangle(t.data(), 0, &f, pieces, &n, &split, &back) == CLS_SETUP_NONFINITE);
    CHECK(n == 0);
}

// The tables above, from the shared rule, the reference renderer and the kernels (whose
// vector setup path and raster have their own copies of the rule's steps).
TEST_CASE("coverage tables: the shared rule and the reference renderer", "[ref][coverage]") {
    for (Source src : {Source::Shared, Source::Reference}) {
        fill_rule_cases(src);
        fan_cases(src);
        grid_cases(src);
        subpixel_cases(src);
    }
}

// `tables()` with g_kernels the OpenCL renderer, in its vector and one-lane builds.
template <typename F>
void on_kernels(F&& tables) {
    for (int lanes : {16, 1}) {
        RenderOptions o;
        o.lanes = lanes;
        o.outputs.sample_triangle = true;
        auto cl = test::cl_renderer(o);
        REQUIRE_CL(cl);
        g_kernels = cl.get();
        INFO(lanes << " lanes");
        tables();
        g_kernels = nullptr;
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

TEST_CASE("the same scene twice is bit-identical", "[cl][determinism]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    cl->upload(test::tricky_scene());
    Frame a = cl->render(), b = cl->render();
    CHECK(test::identical(a, b));
    // The tiles' lists are in piece order (nothing here is clipped), so even the work
    // the raster did, which depends on that order, is the same.
    CHECK(a.stats.fragments == b.stats.fragments);
    CHECK(a.stats.clipped_split == 0);
    // Equal depth: the earlier object (the red sphere) keeps the pixel.
    size_t green = 0;
    for (size_t p = 0; p < a.triangle.size(); ++p) {
        uint32_t per_sphere = 40 * (2 * 20 - 2);
        green += a.triangle[p] != 0xFFFFFFFFu && a.triangle[p] >= per_sphere && a.triangle[p] < 2 * per_sphere;
    }
    CHECK(green == 0);
}

TEST_CASE("work-group size does not change a bit, lane width only the last bit of a colour", "[cl][determinism]") {
    Scene s = test::tricky_scene();
    for (int lanes : {1, 4, 16}) {
        RenderOptions base_options;
        base_options.lanes = lanes;
        auto base = test::cl_renderer(base_options);
        REQUIRE_CL(base);
        base->upload(s);
        Frame expect = base->render();
        for (size_t local : {1, 16, 64, 256}) {
            RenderOptions o = base_options;
            o.local_size = local;
            auto r = test::cl_renderer(o);
            r->upload(s);
            INFO("local size " << local << ", lanes " << lanes);
            Frame f = r->render();
            CHECK(test::identical(f, expect));
            CHECK(f.stats.fragments == expect.stats.fragments);
        }
        // Another lane width is another build of the kernels: PoCL's scalar and vector
        // math may round differently in the last bit, but coverage and depth are exact.
        auto wide = test::cl_renderer();
        wide->upload(s);
        Frame w = wide->render();
        test::Diff d = test::compare(expect, w, 0.0f);
        INFO("lanes " << lanes << " vs the default: " << d.describe());
        CHECK(d.owner_mismatch == 0);
        CHECK(d.depth_over == 0);  // exact, and no NaN
        CHECK(d.colour_nan == 0);
        CHECK(d.max_colour <= 2e-7f);
    }
}
