// raster_coverage.hpp: what the coverage tables of test_raster_coverage.cpp and
// test_raster_multisample.cpp share: a view of w x h pixels at g_samples samples per
// pixel, triangles placed by screen position, and coverage counted from the shared rule
// (coverage.h) called directly or through a whole renderer, the reference or the OpenCL
// kernels (triangle ids rendered in scene order and reversed, on coplanar geometry where
// every pixel is a depth tie); and the two tilings that run at one sample and at every
// sample: a fan around a point and a jittered grid.
#pragma once

#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"

namespace test::raster {

using namespace clshade;

// Samples per pixel of the coverage tables (1: the pixel centres).
inline int g_samples = 1;

inline ClsView make_view(int w, int h) {
    ClsView view{};
    view.samples = uint32_t(g_samples);
    view.width = uint32_t(w);
    view.height = uint32_t(h);
    view.half_w = 0.5f * w;
    view.half_h = 0.5f * h;
    view.guard_x = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / w - 1.0);
    view.guard_y = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / h - 1.0);
    return view;
}

// A clip-space vertex (w = 1) at screen position (sx, sy) of the view.
inline ClsClipVert at_screen(const ClsView& view, double sx, double sy, double z = 0.0) {
    return ClsClipVert{float(sx / view.half_w - 1.0), float(1.0 - sy / view.half_h), float(z), 1.0f};
}

// Where coverage comes from: the shared rule called directly, or a whole renderer.
enum class Source { Shared, Reference, Kernels };
inline const char* name(Source s) {
    return s == Source::Shared ? "shared coverage.h" : s == Source::Reference ? "reference" : "kernels";
}

struct Coverage {
    std::vector<int>
        count;  // pieces covering each sample (pixel * samples + s; from a renderer: 0, 1, or 2 for "more")
    int w = 0, h = 0, n = 1;
    int at(int x, int y, int s = 0) const { return count[(size_t(y) * w + x) * n + s]; }
};

// The renderer that the kernel source uses (set by on_kernels() below).
inline clshade::Renderer* g_kernels = nullptr;

// The triangles as a scene of one mesh on the plane z = 0 (test::ScreenPlane), in the
// given order or reversed; every pixel is a depth tie, so the earliest triangle covering
// a centre owns it.
inline Scene screen_scene(const ClsView& view, const std::vector<std::array<ClsClipVert, 3>>& tris, bool reversed) {
    test::ScreenPlane sp{int(view.width), int(view.height)};
    Mesh m;
    for (size_t i = 0; i < tris.size(); ++i) {
        const auto& t = tris[reversed ? tris.size() - 1 - i : i];
        for (const ClsClipVert& v : t) {
            // Back from clip space (w = 1) to the screen position, then onto the plane.
            double sx = (double(v.x) / v.w + 1.0) * view.half_w, sy = (1.0 - double(v.y) / v.w) * view.half_h;
            m.positions.push_back(sp.at(sx, sy));
            m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        }
        uint32_t b = uint32_t(3 * i);
        m.triangles.emplace_back(b, b + 1, b + 2);
    }
    Scene s;
    s.image.width = int(view.width);
    s.image.height = int(view.height);
    s.image.samples = int(view.samples);
    s.camera = sp.camera();
    s.objects = {test::object(m)};
    return s;
}

// Coverage counts through a renderer: render in scene order and reversed. A centre no
// triangle covers has no owner; one that exactly one covers has the same owner both
// ways; one that two or more cover has the first in one order and the last in the
// other. `drawn` counts the drawn triangles (the renderer's counter).
inline Coverage cover_rendered(Renderer& r, const ClsView& view, const std::vector<std::array<ClsClipVert, 3>>& tris,
                               int* drawn) {
    Coverage c;
    c.w = int(view.width);
    c.h = int(view.height);
    c.n = int(view.samples);
    c.count.assign(size_t(c.w) * c.h * c.n, 0);
    r.upload(screen_scene(view, tris, false));
    Frame forward = r.render();
    r.upload(screen_scene(view, tris, true));
    Frame backward = r.render();
    if (drawn) *drawn = int(forward.stats.drawn);
    CHECK(forward.stats.drawn == backward.stats.drawn);
    const uint32_t n = uint32_t(tris.size()), none = 0xFFFFFFFFu;
    // The owners the shared rule gives: the first and the last triangle covering a centre.
    std::vector<uint32_t> shared_first(c.count.size(), none), shared_last(c.count.size(), none);
    for (uint32_t t = 0; t < n; ++t) {
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int k, split, back;
        cls_setup_triangle(tris[t].data(), t, &view, pieces, &k, &split, &back);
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

inline Coverage cover(Source source, const ClsView& view, const std::vector<std::array<ClsClipVert, 3>>& tris,
                      int* drawn = nullptr) {
    if (source == Source::Reference) {
        RenderOptions o;
        o.outputs.sample_triangle = true;
        auto ref = open_renderer("reference", o);
        return cover_rendered(*ref, view, tris, drawn);
    }
    if (source == Source::Kernels) {
        REQUIRE(g_kernels);
        return cover_rendered(*g_kernels, view, tris, drawn);
    }
    Coverage c;
    c.w = int(view.width);
    c.h = int(view.height);
    c.n = int(view.samples);
    c.count.assign(size_t(c.w) * c.h * c.n, 0);
    if (drawn) *drawn = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int n, split, back;
        int cat = cls_setup_triangle(tris[t].data(), uint32_t(t), &view, pieces, &n, &split, &back);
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

inline Coverage cover(const ClsView& view, const std::vector<std::array<ClsClipVert, 3>>& tris, int* drawn = nullptr) {
    return cover(Source::Shared, view, tris, drawn);
}

inline std::array<ClsClipVert, 3> screen_tri(const ClsView& view, double ax, double ay, double bx, double by, double cx,
                                             double cy) {
    return {at_screen(view, ax, ay), at_screen(view, bx, by), at_screen(view, cx, cy)};
}

// a fan around a point covers every pixel of its polygon once
inline void fan_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView view = make_view(64, 64);
    // Square [2.5, 60.5]^2 with points along its edges, fanned around an off-grid centre
    // and, separately, around a centre that sits on a pixel centre.
    std::vector<glm::dvec2> ring;
    for (int i = 0; i < 8; ++i) ring.emplace_back(2.5 + 58.0 * i / 8, 2.5);
    for (int i = 0; i < 8; ++i) ring.emplace_back(60.5, 2.5 + 58.0 * i / 8);
    for (int i = 0; i < 8; ++i) ring.emplace_back(60.5 - 58.0 * i / 8, 60.5);
    for (int i = 0; i < 8; ++i) ring.emplace_back(2.5, 60.5 - 58.0 * i / 8);
    Coverage whole =
        cover(src, view,
              {screen_tri(view, 2.5, 2.5, 60.5, 2.5, 60.5, 60.5), screen_tri(view, 2.5, 2.5, 60.5, 60.5, 2.5, 60.5)});
    for (glm::dvec2 centre : {glm::dvec2(31.37, 29.81), glm::dvec2(30.5, 30.5)}) {
        std::vector<std::array<ClsClipVert, 3>> fan;
        for (size_t i = 0; i < ring.size(); ++i) {
            glm::dvec2 a = ring[i], b = ring[(i + 1) % ring.size()];
            fan.push_back(screen_tri(view, centre.x, centre.y, a.x, a.y, b.x, b.y));
        }
        Coverage c = cover(src, view, fan);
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
inline void grid_cases(Source src) {
    INFO("coverage from " << name(src));
    ClsView view = make_view(80, 60);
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
            tris.push_back(screen_tri(view, a.x, a.y, b.x, b.y, c.x, c.y));
            tris.push_back(screen_tri(view, a.x, a.y, c.x, c.y, d.x, d.y));
        }
    }
    Coverage c = cover(src, view, tris);
    Coverage whole = cover(
        src, view,
        {screen_tri(view, 3.25, 2.5, 75.75, 2.5, 75.75, 57.5), screen_tri(view, 3.25, 2.5, 75.75, 57.5, 3.25, 57.5)});
    size_t twice = 0, holes = 0;
    for (size_t p = 0; p < c.count.size(); ++p) {
        twice += c.count[p] > 1;
        holes += whole.count[p] == 1 && c.count[p] == 0;
    }
    INFO(twice << " pixels hit twice, " << holes << " holes");
    CHECK(c.count == whole.count);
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

}  // namespace test::raster
