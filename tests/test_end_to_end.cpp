// test_end_to_end.cpp [cl]: the whole OpenCL pipeline on PoCL against the C++ reference
// on many scenes (test::scenes(): every light type, every shading mode, two-sided
// lighting, the local viewer, culling, clipping, real meshes, edges through pixel centres
// and exact depth ties) and on every example scene, also built as for a GPU, on the
// caller's own context and into the caller's memory. The same triangle must own every
// pixel and depth must be bit-identical; colours may differ by the measured tolerance
// (helpers.hpp).
#include <CL/cl.h>

#include <cstdio>
#include <filesystem>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

// How many pixel centres of a scene lie exactly on a piece's edge, and how many covered
// centres tie exactly in depth with an earlier piece (from the shared setup).
struct EdgeCases {
    size_t on_edge = 0, ties = 0;
};

EdgeCases edge_cases(const Scene& s) {
    SceneBuffers b = flatten_scene(s);
    PreparedView prepared = prepare_view(s, s.camera, b);
    RefSetup setup = setup_ref(prepared, b, vertex_ref(prepared, b));
    EdgeCases e;
    std::vector<float> depth(size_t(prepared.params.width) * prepared.params.height, 2.0f);
    for (const ClsSetupTri& t : setup.pieces) {
        for (int y = t.min_y; y <= t.max_y; ++y) {
            for (int x = t.min_x; x <= t.max_x; ++x) {
                int64_t cx = cls_pixel_centre(x), cy = cls_pixel_centre(y);
                for (int k = 0; k < 3; ++k) {
                    int j = k == 2 ? 0 : k + 1;
                    e.on_edge += cls_edge(t.x[k], t.y[k], t.x[j], t.y[j], cx, cy) == 0;
                }
                if (!cls_covers(&t, x, y)) continue;
                float z = cls_depth_at(&t, x, y);
                float& d = depth[size_t(y) * prepared.params.width + x];
                e.ties += z == d;
                d = std::min(d, z);
            }
        }
    }
    return e;
}

void check_against_reference(Renderer& cl, const char* build) {
    auto ref = open_renderer("reference");
    float worst_colour = 0.0f, worst_depth = 0.0f;
    size_t rows = 0, edge_rows = 0;
    for (test::NamedScene& ns : test::scenes()) {
        for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            ns.scene.shading = mode;
            cl.upload(ns.scene);
            ref->upload(ns.scene);
            Frame a = cl.render(), b = ref->render();
            test::Diff d = test::compare(a, b, test::kColourTolerance, test::kDepthTolerance);
            INFO(ns.name << ", " << to_string(mode) << ": " << d.describe());
            ++rows;
            worst_colour = std::max(worst_colour, d.max_colour);
            worst_depth = std::max(worst_depth, d.max_depth);
            CHECK(d.owner_mismatch == 0);
            CHECK(d.colour_over == 0);
            CHECK(d.depth_over == 0);
            CHECK(a.stats.pixels_covered > 0);
            // The counters agree too, and account for every triangle.
            CHECK(a.stats.triangles_in == b.stats.triangles_in);
            CHECK(a.stats.drawn == b.stats.drawn);
            CHECK(a.stats.culled_facing == b.stats.culled_facing);
            CHECK(a.stats.culled_degenerate == b.stats.culled_degenerate);
            CHECK(a.stats.clipped_out == b.stats.clipped_out);
            CHECK(a.stats.clipped_split == b.stats.clipped_split);
            CHECK(a.stats.setup_triangles == b.stats.setup_triangles);
            // The kernels skip triangles hidden behind a tile's farthest depth before
            // counting their samples; the reference counts every covered sample.
            CHECK(a.stats.fragments <= b.stats.fragments);
            CHECK(a.stats.fragments >= a.stats.pixels_covered);
            CHECK(a.stats.pixels_covered == b.stats.pixels_covered);
            CHECK(a.stats.triangles_in == a.stats.drawn + a.stats.culled_nonfinite + a.stats.culled_degenerate +
                                              a.stats.culled_facing + a.stats.clipped_out);
            // The screen-aligned scenes really put pixel centres on edges and tie depths.
            if (ns.name == "edges through pixel centres" || ns.name == "depth ties between coplanar triangles") {
                ++edge_rows;
                EdgeCases e = edge_cases(ns.scene);
                INFO(e.on_edge << " pixel centres on an edge, " << e.ties << " exact depth ties");
                CHECK(e.on_edge > 200);
                if (ns.name == "depth ties between coplanar triangles") CHECK(e.ties > 1000);
            }
        }
    }
    CHECK(edge_rows == 6);
    // The measured differences, for the tolerances above.
    std::printf("kernels (%s) vs reference, %zu rows: max colour difference %.4f/255, max depth difference %g\n", build,
                rows, worst_colour * 255.0f, worst_depth);
}

}  // namespace

TEST_CASE("kernels match the reference on every scene and shading mode", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    check_against_reference(*cl, "16 lanes");
}

TEST_CASE("kernels built as for a GPU (one pixel per work-item) match the reference", "[cl][end-to-end]") {
    RenderOptions gpu_like;
    gpu_like.target = KernelTarget::gpu;
    gpu_like.local_size = 256;
    auto cl = test::cl_renderer(gpu_like);
    REQUIRE_CL(cl);
    check_against_reference(*cl, "1 lane, GPU-like");
}

TEST_CASE("a renderer on the caller's own context and queue gives the same image", "[cl][end-to-end]") {
    auto own = test::cl_renderer();
    REQUIRE_CL(own);
    test::CallerOpenCL caller;
    cl_context ctx = caller.context;
    cl_device_id device = caller.device;
    cl_command_queue q = caller.queue;
    Scene s = test::scenes().front().scene;
    {
        auto byo = open_renderer(ctx, device, q);
        byo->upload(s);
        own->upload(s);
        Frame a = byo->render(), b = own->render();
        CHECK(test::identical(a, b));
        CHECK(a.stats.stage_ms.empty());  // the caller's queue has no profiling, and says so
        CHECK_FALSE(a.stats.stage_times);
        CHECK(b.stats.stage_times);  // the fixture's queue has profiling
        CHECK(b.stats.stage_ms.size() == 5);
    }
    // The caller's objects are still usable after the renderer is gone.
    CHECK(clFinish(q) == CL_SUCCESS);
}

TEST_CASE("every example scene renders the same on the kernels and the reference", "[cl][end-to-end][examples]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    size_t n = 0;
    float worst_colour = 0.0f, worst_depth = 0.0f;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(CLSHADE_SOURCE_DIR) + "/examples")) {
        if (entry.path().extension() != ".json") continue;
        ++n;
        Scene s = load_scene(entry.path().string());
        cl->upload(s);
        ref->upload(s);
        Frame a = cl->render(), b = ref->render();
        bool textured = false, pbr = false;
        for (const Object& o : s.objects) {
            pbr |= o.material.model == MaterialModel::Pbr;
            for (const MeshPart& p : o.mesh->parts) textured |= o.file_materials && p.material.texture != nullptr;
        }
        test::Diff d = test::compare(a, b,
                                     pbr        ? test::kPbrColourTolerance
                                     : textured ? test::kTexturedColourTolerance
                                                : test::kColourTolerance,
                                     test::kDepthTolerance);
        INFO(entry.path().filename().string() << ": " << d.describe());
        if (pbr) {
            // PBR's V is the direction to the eye, so the interpolated position counts, and
            // at a silhouette's sliver triangles, nearly edge-on, the kernels' float
            // interpolation and the reference's double ray-plane intersection part by up
            // to 0.02 in the normal (metal_roughness.json: 31 of 409,600 pixels over
            // kPbrColourTolerance at its 4 samples, 12 at one, at most 2.17/255,
            // 2026-12-25): the rest is held to the tolerance, those few (at most 1 in
            // 10,000) to kPbrSliverTolerance.
            CHECK(d.owner_mismatch + d.depth_over + d.colour_nan == 0);
            CHECK(d.colour_over <= d.pixels / 10000);
            CHECK(d.max_colour <= test::kPbrSliverTolerance);
        } else {
            CHECK(d.ok());
        }
        worst_colour = std::max(worst_colour, d.max_colour);
        worst_depth = std::max(worst_depth, d.max_depth);
    }
    std::printf("kernels vs reference, %zu example scenes: max colour difference %.4f/255, max depth difference %g\n",
                n, worst_colour * 255.0f, worst_depth);
    CHECK(n >= 5);
}

TEST_CASE("render_into fills every output's memory, on both renderers", "[cl][end-to-end]") {
    REQUIRE_CL(test::device());
    Scene s = test::tricky_scene();
    s.image.samples = 4;
    const size_t n = size_t(s.image.width) * s.image.height;
    RenderOptions o;
    o.outputs = Outputs::all();
    std::unique_ptr<Renderer> renderers[2] = {test::cl_renderer(o), open_reference_renderer(o.outputs)};
    for (auto& r : renderers) {
        INFO(r->device_name());
        r->upload(s);
        const Frame expect = r->render();
        std::vector<unsigned char> colour8(n * 4);
        std::vector<float> colour(n * 4), depth(n), eye(n), ne(n * 3), nw(n * 3), bary(n * 3), coverage(n);
        std::vector<uint32_t> tri(n), obj(n), samples(n * 4);
        HostTargets t{colour8.data(), colour.data(), depth.data(), tri.data(),      obj.data(),    eye.data(),
                      ne.data(),      nw.data(),     bary.data(),  coverage.data(), samples.data()};
        const Frame f = r->render_into({View{s.camera, {}}}, {t}).at(0);
        CHECK(colour8 == expect.colour8.pixels);
        CHECK(colour == expect.colour.pixels);
        CHECK(depth == expect.depth.pixels);
        CHECK(tri == expect.triangle);
        CHECK(obj == expect.object);
        CHECK(eye == expect.eye_distance.pixels);
        CHECK(ne == expect.normal_eye.pixels);
        CHECK(nw == expect.normal_world.pixels);
        CHECK(bary == expect.barycentric.pixels);
        CHECK(coverage == expect.coverage.pixels);
        CHECK(samples == expect.sample_triangle);
        CHECK(f.colour.pixels.empty());
        CHECK(f.sample_triangle.empty());
        CHECK(f.stats.pixels_covered == expect.stats.pixels_covered);
    }
    // A target for an output the renderer does not make is refused, not left unwritten.
    auto plain = test::cl_renderer();
    plain->upload(s);
    std::vector<float> normals(n * 3);
    HostTargets t;
    t.normal_world = normals.data();
    CHECK_THROWS_WITH(plain->render_into({View{s.camera, {}}}, {t}),
                      "render_into: targets[0].normal_world: the renderer does not make this output "
                      "(RenderOptions::outputs)");
}

TEST_CASE("outputs into the caller's memory and into cl_mem buffers on the caller's context", "[cl][end-to-end]") {
    REQUIRE_CL(test::device());
    Scene s = test::scenes().front().scene;
    const size_t pixels = size_t(s.image.width) * s.image.height;
    RenderOptions o;
    o.outputs = Outputs::none();
    o.outputs.colour = o.outputs.colour8 = o.outputs.depth = o.outputs.triangle = o.outputs.object = true;
    // The caller's host memory.
    auto r = test::cl_renderer(o);
    r->upload(s);
    Frame expect = r->render();
    std::vector<unsigned char> rgba(pixels * 4);
    std::vector<float> depth(pixels);
    std::vector<uint32_t> tri(pixels), obj(pixels);
    HostTargets t;
    t.colour8 = rgba.data();
    t.depth = depth.data();
    t.triangle = tri.data();
    t.object = obj.data();
    std::vector<Frame> frames = r->render_into({View{s.camera, {}}}, {t});
    CHECK(rgba == expect.colour8.pixels);
    CHECK(depth == expect.depth.pixels);
    CHECK(tri == expect.triangle);
    CHECK(obj == expect.object);
    CHECK(frames[0].colour8.pixels.empty());                 // it went to the target
    CHECK(frames[0].colour.pixels == expect.colour.pixels);  // no target: still in the frame
    CHECK(frames[0].stats.pixels_covered == expect.stats.pixels_covered);

    // cl_mem buffers on the caller's context, filled on the device.
    test::CallerOpenCL caller;
    cl_context ctx = caller.context;
    cl_device_id device = caller.device;
    cl_command_queue q = caller.queue;
    cl_int err;
    cl_mem colour8 = clCreateBuffer(ctx, CL_MEM_READ_WRITE, pixels * 4, nullptr, &err);
    cl_mem tris = clCreateBuffer(ctx, CL_MEM_READ_WRITE, pixels * 4, nullptr, &err);
    cl_mem small = clCreateBuffer(ctx, CL_MEM_READ_WRITE, 16, nullptr, &err);
    {
        auto byo = open_renderer(ctx, device, q);
        byo->upload(s);
        DeviceTargets dt;
        dt.colour8 = colour8;
        dt.triangle = tris;
        DeviceRender dr = render_to_device(*byo, {View{s.camera, {}}}, {dt});
        CHECK(dr.frames.get().at(0).stats.pixels_covered == expect.stats.pixels_covered);
        std::vector<unsigned char> back(pixels * 4);
        std::vector<uint32_t> back_tri(pixels);
        REQUIRE(clEnqueueReadBuffer(q, colour8, CL_TRUE, 0, pixels * 4, back.data(), 0, nullptr, nullptr) ==
                CL_SUCCESS);
        REQUIRE(clEnqueueReadBuffer(q, tris, CL_TRUE, 0, pixels * 4, back_tri.data(), 0, nullptr, nullptr) ==
                CL_SUCCESS);
        CHECK(back == expect.colour8.pixels);
        CHECK(back_tri == expect.triangle);
        dt.triangle = small;  // too small: bad input, nothing written
        CHECK_THROWS_AS(render_to_device(*byo, {View{s.camera, {}}}, {dt}), InputError);
    }
    auto ref = open_renderer("reference");
    ref->upload(s);
    CHECK_THROWS_AS(render_to_device(*ref, {View{s.camera, {}}}, {DeviceTargets{}}), InputError);
    clReleaseMemObject(small);
    clReleaseMemObject(tris);
    clReleaseMemObject(colour8);
}
