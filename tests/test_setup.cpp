// test_setup.cpp [cl]: the setup stage: clipping, culling, snapping and the records
// the raster reads. setup.cl's setup_triangles kernel run on its own and held bit
// for bit against the shared scalar setup (cls_setup_triangle() in coverage.h) run on the
// host. The kernel takes unclipped triangles through its own vectorized copy of the
// classify/project/snap/fill-rule/depth-plane steps, CLS_LANES triangles at once, and
// only the rest through the shared code; every ClsSetupTri record it writes (slot t, and
// the extra pieces of clipped triangles, whose order is not fixed), every outcome byte and
// the extra-piece counter must equal the host's. Triangles: random ones on and off
// screen, vertices on pixel centres, sub-pixel and degenerate ones, both windings, ones
// crossing the near plane or behind the eye, slivers along the borders, NaN; every cull
// mode; 16, 8, 4 and 1 lanes. (test_setup_clipping.cpp: the same stage through the
// reference's setup and whole renderers.)
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <random>

#include "cl/cl.hpp"
#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"
#include "shared/coverage.h"

using namespace clshade;

namespace {

ClsView make_view(int w, int h, uint32_t cull, uint32_t n, uint32_t samples = 1) {
    ClsView view{};
    view.samples = samples;
    view.width = uint32_t(w);
    view.height = uint32_t(h);
    view.tiles_x = uint32_t((w + CLS_TILE_SIZE - 1) / CLS_TILE_SIZE);
    view.tiles_y = uint32_t((h + CLS_TILE_SIZE - 1) / CLS_TILE_SIZE);
    view.num_vertices = 3 * n;
    view.num_triangles = n;
    view.cull = cull;
    view.half_w = 0.5f * float(w);
    view.half_h = 0.5f * float(h);
    view.guard_x = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / w - 1.0);
    view.guard_y = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / h - 1.0);
    return view;
}

// Clip-space triangles of every kind the setup stage distinguishes.
std::vector<std::array<ClsClipVert, 3>> triangles(const ClsView& view, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.3f, 1.3f), uw(0.4f, 3.0f), uz(-0.95f, 0.95f), small(-0.02f, 0.02f);
    std::vector<std::array<ClsClipVert, 3>> out;
    auto at_centre = [&](int px, int py, float w) {  // a pixel centre, scaled by w
        return ClsClipVert{float(((px + 0.5) / view.half_w - 1.0) * w), float((1.0 - (py + 0.5) / view.half_h) * w),
                           0.25f * w, w};
    };
    auto at_screen = [&](double sx, double sy) {
        return ClsClipVert{float(sx / view.half_w - 1.0), float(1.0 - sy / view.half_h), 0.5f, 1.0f};
    };
    for (int i = 0; i < 700; ++i) {
        std::array<ClsClipVert, 3> t;
        int kind = i % 7;
        if (kind == 6) {
            // Slivers along a border that cover no pixel centre: their vertices are in or
            // out of the viewport one by one, which decides "degenerate" or "outside".
            std::uniform_real_distribution<double> edge(-3.0, 0.45),
                along(-12.0, double(std::max(view.width, view.height)) + 12.0);
            for (auto& v : t) {
                double e = edge(rng), a = along(rng);
                int side = (i / 7) % 4;
                v = side == 0   ? at_screen(e, a)
                    : side == 1 ? at_screen(view.width - e, a)
                    : side == 2 ? at_screen(a, e)
                                : at_screen(a, view.height - e);
            }
            out.push_back(t);
            continue;
        }
        if (kind == 0 || kind == 1) {
            // Anywhere near the screen, perspective (w varies per vertex).
            for (auto& v : t) {
                float w = uw(rng);
                v = ClsClipVert{u(rng) * w, u(rng) * w, uz(rng) * w, w};
            }
        } else if (kind == 2) {
            // Vertices on pixel centres: edges through centres, exact fill-rule cases.
            std::uniform_int_distribution<int> px(0, int(view.width) - 1), py(0, int(view.height) - 1);
            float w = (i % 12 == 2) ? 1.0f : 2.0f;
            int x0 = px(rng), y0 = py(rng), d = 1 + i % 7;
            t = {at_centre(x0, y0, w), at_centre(x0 + d * (i % 3 == 0 ? 1 : 2), y0, w), at_centre(x0, y0 + d, w)};
            if (i % 4 == 0) std::swap(t[1], t[2]);
        } else if (kind == 3 && i % 2 == 0) {
            // Small: sub-pixel to a few pixels.
            float cx = u(rng), cy = u(rng);
            for (auto& v : t) v = ClsClipVert{cx + small(rng), cy + small(rng), 0.1f, 1.0f};
        } else if (kind == 3 && i % 4 == 1) {
            // Within 1.5 pixels: many hold a centre in their box and miss it (cls_piece_misses).
            std::uniform_real_distribution<double> x(0.0, view.width), y(0.0, view.height), near(-0.75, 0.75);
            double cx = x(rng), cy = y(rng);
            for (auto& v : t) v = at_screen(cx + near(rng), cy + near(rng));
        } else if (kind == 3) {
            // Under a pixel, a centre on its right or bottom edge: covered by neither fill
            // rule, so it misses (on its left or top edge it would not).
            std::uniform_int_distribution<int> px(1, int(view.width) - 2), py(1, int(view.height) - 2);
            double cx = px(rng) + 0.5, cy = py(rng) + 0.5, d = (i / 28) % 2 ? -1.0 : 1.0;
            if ((i / 14) % 2)  // a vertical edge through the centre
                t = {at_screen(cx, cy - 0.6), at_screen(cx, cy + 0.4), at_screen(cx - 0.6 * d, cy - 0.3)};
            else  // a horizontal one
                t = {at_screen(cx - 0.6, cy), at_screen(cx + 0.4, cy), at_screen(cx - 0.3, cy + 0.6 * d)};
        } else if (kind == 4) {
            // Crossing the near plane, behind the eye, or past the far plane.
            for (auto& v : t) {
                float w = uw(rng);
                v = ClsClipVert{u(rng) * w, u(rng) * w, uz(rng) * w, w};
            }
            if (i % 3 == 0)
                t[0].z = -1.5f * t[0].w;
            else if (i % 3 == 1)
                t[1] = ClsClipVert{t[1].x, t[1].y, 0.5f, -0.7f};
            else
                t[2].z = 1.3f * t[2].w;
        } else {
            // Degenerate (collinear), zero-area after snapping, wholly outside, NaN/Inf.
            float x = u(rng), y = u(rng);
            if (i % 4 == 0)
                t = {ClsClipVert{x, y, 0, 1}, ClsClipVert{x + 0.2f, y + 0.1f, 0, 1},
                     ClsClipVert{x + 0.4f, y + 0.2f, 0, 1}};
            else if (i % 4 == 1)
                t = {ClsClipVert{x, y, 0, 1}, ClsClipVert{x + 0.3f, y, 0, 1}, ClsClipVert{x + 0.1f, y + 1e-6f, 0, 1}};
            else if (i % 4 == 2)
                t = {ClsClipVert{3, y, 0, 1}, ClsClipVert{4, y + 1, 0, 1}, ClsClipVert{3.5f, y - 1, 0, 1}};
            else
                t = {ClsClipVert{x, y, 0, 1}, ClsClipVert{i % 8 == 3 ? NAN : INFINITY, y, 0, 1},
                     ClsClipVert{x, y + 0.3f, 0, 1}};
        }
        out.push_back(t);
    }
    // Within 1.5 pixels and crossing the far plane: clipped into pieces as small, many of
    // which hold a centre in their box and miss it; the scalar path bins those to no tile.
    std::uniform_real_distribution<double> x(0.0, view.width), y(0.0, view.height), near(-0.75, 0.75);
    for (int i = 0; i < 40; ++i) {
        const double cx = x(rng), cy = y(rng);
        std::array<ClsClipVert, 3> t;
        for (auto& v : t) v = at_screen(cx + near(rng), cy + near(rng));
        t[i % 3].z = 1.4f;
        out.push_back(t);
    }
    return out;
}

bool same_bits(const ClsSetupTri& a, const ClsSetupTri& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool bytes_less(const ClsSetupTri& a, const ClsSetupTri& b) { return std::memcmp(&a, &b, sizeof a) < 0; }

struct Counts {
    size_t direct = 0, clipped = 0, empty = 0, culled = 0;
    size_t misses = 0;          // first pieces binned to no tile (cls_piece_misses)
    size_t clipped_misses = 0;  // pieces of clipped triangles binned to no tile, every piece
};

// Run setup_triangles on `tris` and compare everything it writes with the shared code.
void check_setup(cl::Context& ctx, cl::CommandQueue& queue, cl::Kernel& kernel, const ClsView& view,
                 const std::vector<std::array<ClsClipVert, 3>>& tris, Counts& counts) {
    const uint32_t n = uint32_t(tris.size());
    std::vector<ClsTriangleIn> in(n);
    std::vector<cls_float4> clip_pos(3 * n);
    for (uint32_t t = 0; t < n; ++t) {
        in[t] = ClsTriangleIn{3 * t, 3 * t + 1, 3 * t + 2, 0};
        for (int k = 0; k < 3; ++k) {
            const ClsClipVert& c = tris[t][k];
            clip_pos[3 * t + k] = cls_make_float4(c.x, c.y, c.z, c.w);
        }
    }
    const uint32_t extra_capacity = CLS_MAX_SUBTRIS * n;
    cl::Buffer tri_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n * sizeof(ClsTriangleIn), in.data());
    cl::Buffer clip_buf(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, clip_pos.size() * sizeof(cls_float4),
                        clip_pos.data());
    // Poison the setup records so that an unwritten field cannot match by chance.
    std::vector<ClsSetupTri> setup(n + extra_capacity);
    std::memset(setup.data(), 0xA5, setup.size() * sizeof(ClsSetupTri));
    cl::Buffer setup_buf(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, setup.size() * sizeof(ClsSetupTri),
                         setup.data());
    std::vector<cl_uint2> tiles(setup.size());
    std::memset(tiles.data(), 0xA5, tiles.size() * sizeof(cl_uint2));
    cl::Buffer tiles_buf(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, tiles.size() * sizeof(cl_uint2), tiles.data());
    std::vector<float> zmins(setup.size(), -7.0f);
    cl::Buffer zmins_buf(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, zmins.size() * sizeof(float), zmins.data());
    std::vector<unsigned char> outcome(n, 0xFF);
    cl::Buffer outcome_buf(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, n, outcome.data());
    ClsStats stats{};
    cl::Buffer stats_buf(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, sizeof stats, &stats);
    int a = 0;
    kernel.setArg(a++, view);
    kernel.setArg(a++, tri_buf);
    kernel.setArg(a++, clip_buf);
    kernel.setArg(a++, extra_capacity);
    kernel.setArg(a++, setup_buf);
    kernel.setArg(a++, tiles_buf);
    kernel.setArg(a++, zmins_buf);
    kernel.setArg(a++, outcome_buf);
    kernel.setArg(a++, stats_buf);
    queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(n), cl::NullRange);
    queue.enqueueReadBuffer(setup_buf, CL_TRUE, 0, setup.size() * sizeof(ClsSetupTri), setup.data());
    queue.enqueueReadBuffer(tiles_buf, CL_TRUE, 0, tiles.size() * sizeof(cl_uint2), tiles.data());
    queue.enqueueReadBuffer(zmins_buf, CL_TRUE, 0, zmins.size() * sizeof(float), zmins.data());
    queue.enqueueReadBuffer(outcome_buf, CL_TRUE, 0, n, outcome.data());
    queue.enqueueReadBuffer(stats_buf, CL_TRUE, 0, sizeof stats, &stats);

    std::vector<ClsSetupTri> extra_expected;
    size_t slot_mismatch = 0, outcome_mismatch = 0, not_empty = 0;
    for (uint32_t t = 0; t < n; ++t) {
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int count, split, back;
        int category = cls_setup_triangle(tris[t].data(), t, &view, pieces, &count, &split, &back);
        unsigned expect =
            unsigned(category) | unsigned(count) << 3 | unsigned(category == CLS_SETUP_DRAWN && split) << 6;
        if (outcome[t] != expect) {
            ++outcome_mismatch;
            UNSCOPED_INFO("triangle " << t << ": outcome " << int(outcome[t]) << ", shared code " << expect);
        }
        if (count > 0) {
            if (!same_bits(setup[t], pieces[0])) {
                ++slot_mismatch;
                UNSCOPED_INFO("triangle " << t << ": slot record differs from the shared code's first piece");
            }
            for (int k = 1; k < count; ++k) extra_expected.push_back(pieces[k]);
            (split ? counts.clipped : counts.direct)++;
            counts.misses += size_t(cls_piece_misses(pieces[0], int(view.samples)));
            for (int k = 0; k < count && split; ++k)
                counts.clipped_misses += size_t(cls_piece_misses(pieces[k], int(view.samples)));
        } else {
            not_empty += setup[t].min_x <= setup[t].max_x && setup[t].min_y <= setup[t].max_y;
            (category == CLS_SETUP_DRAWN || category == CLS_SETUP_DEGENERATE || category == CLS_SETUP_OUTSIDE
                 ? counts.empty
                 : counts.culled)++;
        }
    }
    CHECK(outcome_mismatch == 0);
    CHECK(slot_mismatch == 0);
    CHECK(not_empty == 0);
    REQUIRE(stats.extra_pieces == extra_expected.size());
    std::vector<ClsSetupTri> extra_got(setup.begin() + n, setup.begin() + n + stats.extra_pieces);
    std::sort(extra_expected.begin(), extra_expected.end(), bytes_less);
    std::sort(extra_got.begin(), extra_got.end(), bytes_less);
    size_t extra_mismatch = 0;
    for (size_t i = 0; i < extra_got.size(); ++i) extra_mismatch += !same_bits(extra_got[i], extra_expected[i]);
    CHECK(extra_mismatch == 0);

    // Beside every slot written, the tiles it is binned to (the binning kernels read
    // these, not the records): tx0 | tx1 << 16, ty0 | ty1 << 16, none for an empty box
    // or a small piece that misses every centre (cls_bin_range); and the piece's zmin,
    // which binning puts in the tiles' lists.
    size_t tiles_mismatch = 0, zmin_mismatch = 0;
    for (size_t i = 0; i < n + stats.extra_pieces; ++i) {
        int32_t tx0, ty0, tx1, ty1;
        cls_bin_range(setup[i], int(view.samples), &tx0, &ty0, &tx1, &ty1);
        // (A slot without a piece holds an empty box and nothing else defined: its
        // vertices may be any bits, so its zmin is not computed.)
        if (tx1 >= tx0 && ty1 >= ty0) {
            const float zmin = cls_piece_zmin(&setup[i]);
            if (std::memcmp(&zmins[i], &zmin, sizeof(float)) != 0 && ++zmin_mismatch <= 4)
                UNSCOPED_INFO("slot " << i << ": zmin " << zmins[i] << ", record's " << zmin);
        }
        const int32_t gx0 = int32_t(tiles[i].s[0] & 0xFFFF), gx1 = int32_t(tiles[i].s[0] >> 16);
        const int32_t gy0 = int32_t(tiles[i].s[1] & 0xFFFF), gy1 = int32_t(tiles[i].s[1] >> 16);
        const bool empty = tx1 < tx0 || ty1 < ty0, got_empty = gx1 < gx0 || gy1 < gy0;
        if (empty != got_empty || (!empty && (gx0 != tx0 || gx1 != tx1 || gy0 != ty0 || gy1 != ty1))) {
            if (++tiles_mismatch <= 4)
                UNSCOPED_INFO("slot " << i << ": tiles " << gx0 << ".." << gx1 << " x " << gy0 << ".." << gy1
                                      << ", its box's " << tx0 << ".." << tx1 << " x " << ty0 << ".." << ty1);
        }
    }
    CHECK(tiles_mismatch == 0);
    CHECK(zmin_mismatch == 0);
}

}  // namespace

TEST_CASE("the vector setup path writes the shared scalar setup's records bit for bit", "[cl][setup]") {
    const test::Device* shared = test::device();
    REQUIRE_CL(shared);
    cl::Device dev(shared->device, true);
    cl::Context ctx(shared->context, true);
    cl::CommandQueue queue(shared->queue, true);
    for (int lanes : {16, 8, 4, 1}) {
        cl::Program program = build_program(ctx, dev, {true, lanes, 1});
        cl::Kernel kernel(program, "setup_triangles");
        Counts counts;
        for (uint32_t cull : {CLS_CULL_NONE, CLS_CULL_BACK, CLS_CULL_FRONT}) {
            for (auto size : {std::pair<int, int>(64, 48), std::pair<int, int>(37, 29)}) {
                ClsView probe_view = make_view(size.first, size.second, cull, 0);
                auto tris = triangles(probe_view, uint32_t(7 + cull + size.first));
                tris.resize(tris.size() - 3);  // not a multiple of the lane count
                // 4 samples once: small pieces that miss every centre are binned then.
                const uint32_t samples = cull == CLS_CULL_FRONT && size.first == 64 ? 4 : 1;
                ClsView view = make_view(size.first, size.second, cull, uint32_t(tris.size()), samples);
                INFO(lanes << " lanes, cull " << cull << ", " << size.first << "x" << size.second << ", " << samples
                           << " samples");
                check_setup(ctx, queue, kernel, view, tris, counts);
            }
        }
        // Every path ran: the vector path (drawn, unclipped), clipping, empty and culled.
        INFO(lanes << " lanes: " << counts.direct << " direct, " << counts.clipped << " clipped, " << counts.empty
                   << " empty, " << counts.culled << " culled, " << counts.misses << " binned to no tile, "
                   << counts.clipped_misses << " clipped pieces binned to no tile");
        CHECK(counts.direct > 1000);
        CHECK(counts.clipped > 100);
        CHECK(counts.empty > 100);
        CHECK(counts.culled > 100);
        CHECK(counts.misses > 50);
        CHECK(counts.clipped_misses > 10);
    }
}
