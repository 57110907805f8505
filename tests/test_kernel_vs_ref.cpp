// test_kernel_vs_ref.cpp [cl]: the OpenCL pipeline on PoCL against the C++ reference
// on many scenes: every light type, every shading mode, two-sided lighting, the local
// viewer, culling, clipping and real meshes. The same triangle must own every pixel,
// colours may differ by at most 2/255 per channel, depth by at most 1e-6.
#include <CL/cl.h>

#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"

using namespace clshade;

namespace {

constexpr float kColourTolerance = 2.0f / 255.0f;
constexpr float kDepthTolerance = 1e-6f;

Light directional(glm::vec3 towards, glm::vec3 colour) {
    Light l;
    l.position = glm::vec4(towards, 0.0f);
    l.diffuse = glm::vec4(colour, 1.0f);
    l.specular = glm::vec4(colour, 1.0f);
    return l;
}

Light point(glm::vec3 at, glm::vec3 colour, glm::vec3 attenuation) {
    Light l;
    l.position = glm::vec4(at, 1.0f);
    l.diffuse = glm::vec4(colour, 1.0f);
    l.specular = glm::vec4(colour, 1.0f);
    l.ambient = glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
    l.attenuation = attenuation;
    return l;
}

Light spot(glm::vec3 at, glm::vec3 dir, float cutoff, float exponent) {
    Light l = point(at, glm::vec3(1.0f, 0.95f, 0.8f), glm::vec3(1.0f, 0.05f, 0.01f));
    l.spot_direction = dir;
    l.spot_cutoff = cutoff;
    l.spot_exponent = exponent;
    return l;
}

Scene base_scene(int w = 160, int h = 120) {
    Scene s;
    s.image.width = w;
    s.image.height = h;
    s.image.background = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
    s.camera.eye = glm::vec3(0.5f, 1.5f, 5.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, 0.0f);
    return s;
}

glm::mat4 trs(glm::vec3 t, float angle = 0.0f, glm::vec3 axis = glm::vec3(0, 1, 0), glm::vec3 s = glm::vec3(1.0f)) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    if (angle != 0.0f) m = glm::rotate(m, glm::radians(angle), axis);
    return glm::scale(m, s);
}

struct NamedScene {
    std::string name;
    Scene scene;
};

std::vector<NamedScene> scenes() {
    std::vector<NamedScene> out;
    {
        Scene s = base_scene();
        s.lights = {directional({1, 1, 1}, {1, 0.9f, 0.8f}), directional({-1, 0.2f, 0.5f}, {0.2f, 0.3f, 0.6f})};
        s.objects = {test::object(make_sphere(1.0f, 12, 6), test::shiny({0.8f, 0.3f, 0.2f}, 20.0f)),
                     test::object(make_plane(6, 6, 3, 3), Material{}, trs({0, -1, 0}))};
        out.push_back({"directional lights, coarse sphere", s});
    }
    {
        Scene s = base_scene();
        s.light_model.local_viewer = true;
        s.lights = {point({1.5f, 1.0f, 1.5f}, {1, 1, 1}, {0.5f, 0.2f, 0.05f}), point({-2, 0.5f, 0.5f}, {0.3f, 0.6f, 1}, {1, 0, 0.2f})};
        s.objects = {test::object(make_torus(1.0f, 0.35f, 24, 12), test::shiny({0.3f, 0.7f, 0.3f}, 64.0f), trs({0, 0, 0}, 60, {1, 0, 0})),
                     test::object(make_plane(8, 8, 8, 8), Material{}, trs({0, -1.2f, 0}))};
        out.push_back({"attenuated point lights, local viewer", s});
    }
    {
        Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 4, 4);
        s.lights = {spot({0, 3, 0}, {0, -1, 0}, 30.0f, 8.0f), spot({2, 2, 2}, {-1, -1, -1}, 20.0f, 0.0f)};
        s.objects = {test::object(make_plane(6, 6, 24, 24), test::shiny({0.9f, 0.9f, 0.9f}, 10.0f))};
        out.push_back({"spotlights on a tessellated plane", s});
    }
    {
        // An open, tilted plane seen from behind, two-sided: lit with the negated normal.
        Scene s = base_scene();
        s.light_model.two_side = true;
        s.lights = {directional({0.3f, 0.5f, 1}, {1, 1, 1})};
        Material m = test::shiny({0.2f, 0.5f, 0.9f}, 16.0f);
        s.objects = {test::object(make_plane(3, 3, 4, 4), m, trs({0, 0, 0}, 110, {1, 0, 0})),
                     test::object(make_sphere(0.6f, 10, 6), m, trs({1.2f, 0.5f, 0.5f}))};
        out.push_back({"two-sided lighting", s});
    }
    {
        Scene s = base_scene();
        s.cull = Cull::Back;
        s.lights = {directional({1, 2, 3}, {1, 1, 1})};
        s.objects = {test::object(make_cube(1.5f), test::shiny({0.7f, 0.7f, 0.2f}), trs({0, 0, 0}, 35, {1, 1, 0})),
                     test::object(make_plane(3, 3, 2, 2), Material{}, trs({0, -1.5f, 0}, 180, {1, 0, 0}))};
        out.push_back({"back-face culling", s});
        s.cull = Cull::Front;
        out.push_back({"front-face culling", s});
    }
    {
        // The camera inside a big sphere and just above a floor: near-plane clipping.
        Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 0.3f, 0);
        s.camera.target = glm::vec3(0, 0, -1);
        s.camera.near = 0.5f;
        s.camera.far = 20.0f;
        s.light_model.two_side = true;
        s.lights = {point({0, 2, -2}, {1, 1, 1}, {1, 0.1f, 0.02f})};
        s.objects = {test::object(make_plane(40, 40, 10, 10), test::shiny({0.6f, 0.6f, 0.6f}, 4.0f)),
                     test::object(make_sphere(8.0f, 16, 8), Material{}, trs({0, 0, 0})),
                     test::object(make_cube(1.0f), test::shiny({1, 0, 0}), trs({0.4f, 0.2f, -1.0f}, 30))};
        out.push_back({"near and far clipping", s});
    }
    {
        Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 0.5f, 3.2f);
        s.lights = {directional({1, 1, 1}, {1, 1, 1}), point({-1, 1, 2}, {0.5f, 0.3f, 0.2f}, {1, 0, 0})};
        Material m = test::shiny({0.7f, 0.6f, 0.5f}, 50.0f);
        m.emission = glm::vec4(0.05f, 0.0f, 0.1f, 1.0f);
        m.diffuse.a = 0.6f;
        s.objects = {test::object(load_mesh("/usr/share/assimp/models/PLY/Wuson.ply"), m, trs({0, -1, 0}, -30))};
        out.push_back({"real mesh (Wuson.ply)", s});
    }
    return out;
}

}  // namespace

namespace {

void check_against_reference(Renderer& cl) {
    auto ref = open_renderer("reference");
    for (NamedScene& ns : scenes()) {
        for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            ns.scene.shading = mode;
            cl.upload(ns.scene);
            ref->upload(ns.scene);
            Frame a = cl.render(), b = ref->render();
            test::Diff d = test::compare(a, b, kColourTolerance);
            INFO(ns.name << ", " << to_string(mode) << ": " << d.describe());
            CHECK(d.owner_mismatch == 0);
            CHECK(d.colour_over == 0);
            CHECK(d.max_depth <= kDepthTolerance);
            CHECK(a.stats.pixels_covered > 0);
            // The counters agree too, and account for every triangle.
            CHECK(a.stats.triangles_in == b.stats.triangles_in);
            CHECK(a.stats.drawn == b.stats.drawn);
            CHECK(a.stats.culled_facing == b.stats.culled_facing);
            CHECK(a.stats.clipped_split == b.stats.clipped_split);
            // The kernels skip triangles hidden behind a tile's farthest depth before
            // counting their samples; the reference counts every covered sample.
            CHECK(a.stats.fragments <= b.stats.fragments);
            CHECK(a.stats.fragments >= a.stats.pixels_covered);
            CHECK(a.stats.pixels_covered == b.stats.pixels_covered);
            CHECK(a.stats.triangles_in == a.stats.drawn + a.stats.culled_nonfinite + a.stats.culled_degenerate +
                                              a.stats.culled_facing + a.stats.clipped_out);
        }
    }
}

}  // namespace

TEST_CASE("kernels match the reference on every scene and shading mode", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    check_against_reference(*cl);
}

TEST_CASE("kernels built as for a GPU (one pixel per work-item) match the reference", "[cl][end-to-end]") {
    RenderOptions gpu_like;
    gpu_like.lanes = 1;
    gpu_like.local_size = 256;
    auto cl = test::cl_renderer(gpu_like);
    REQUIRE_CL(cl);
    check_against_reference(*cl);
}

TEST_CASE("culling and clipping do what they say", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    std::vector<NamedScene> all = scenes();
    auto find = [&](const std::string& name) {
        for (auto& ns : all)
            if (ns.name == name) return ns.scene;
        FAIL("no scene " << name);
        return Scene{};
    };
    cl->upload(find("back-face culling"));
    RenderStats back = cl->render().stats;
    CHECK(back.culled_facing >= 6);  // half the cube, the plane turned away
    cl->upload(find("front-face culling"));
    RenderStats front = cl->render().stats;
    CHECK(front.culled_facing >= 6);
    cl->upload(find("near and far clipping"));
    RenderStats clip = cl->render().stats;
    CHECK(clip.clipped_split > 0);
    CHECK(clip.setup_triangles > clip.drawn);
}

TEST_CASE("triangles with NaN/Inf vertices or zero area are culled and counted, the rest renders", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Mesh m = make_plane(2, 2, 2, 2);
    size_t good = m.triangles.size();
    m.positions.push_back(glm::vec3(NAN, 0, 0));
    m.normals.emplace_back(0, 1, 0);
    m.triangles.emplace_back(0, 1, uint32_t(m.positions.size() - 1));
    m.positions.push_back(glm::vec3(INFINITY, 0, 0));
    m.normals.emplace_back(0, 1, 0);
    m.triangles.emplace_back(uint32_t(m.positions.size() - 1), 1, 2);
    m.triangles.emplace_back(0, 1, 1);  // zero area
    Scene s = base_scene();
    s.lights = {directional({0, 1, 0}, {1, 1, 1})};
    s.objects = {test::object(m)};
    cl->upload(s);
    auto ref = open_renderer("reference");
    ref->upload(s);
    Frame a = cl->render(), b = ref->render();
    CHECK(a.stats.culled_nonfinite == 2);
    CHECK(a.stats.culled_degenerate == 1);
    CHECK(a.stats.drawn == good);
    test::Diff d = test::compare(a, b, kColourTolerance);
    INFO(d.describe());
    CHECK(d.owner_mismatch == 0);
    CHECK(d.colour_over == 0);
}

TEST_CASE("a renderer on the caller's own context and queue gives the same image", "[cl][end-to-end]") {
    auto own = test::cl_renderer();
    REQUIRE_CL(own);
    test::CallerOpenCL caller;
    cl_context ctx = caller.context;
    cl_device_id device = caller.device;
    cl_command_queue q = caller.queue;
    Scene s = scenes().front().scene;
    {
        auto byo = open_renderer(ctx, device, q);
        byo->upload(s);
        own->upload(s);
        Frame a = byo->render(), b = own->render();
        CHECK(test::identical(a, b));
        CHECK(a.stats.stage_ms.empty());  // the caller's queue has no profiling
    }
    // The caller's objects are still usable after the renderer is gone.
    CHECK(clFinish(q) == CL_SUCCESS);
}

TEST_CASE("every example scene renders the same on the kernels and the reference", "[cl][end-to-end][examples]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    size_t n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(CLSHADE_SOURCE_DIR) + "/examples")) {
        if (entry.path().extension() != ".json") continue;
        ++n;
        Scene s = load_scene(entry.path().string());
        cl->upload(s);
        ref->upload(s);
        Frame a = cl->render(), b = ref->render();
        test::Diff d = test::compare(a, b, kColourTolerance);
        INFO(entry.path().filename().string() << ": " << d.describe());
        CHECK(d.owner_mismatch == 0);
        CHECK(d.colour_over == 0);
        CHECK(d.max_depth <= kDepthTolerance);
    }
    CHECK(n >= 5);
}

TEST_CASE("8-bit colour is round(clamp(c, 0, 1) * 255) of the float colour, outputs are optional", "[cl][end-to-end]") {
    RenderOptions o;
    o.outputs.colour8 = true;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    Scene s = scenes().front().scene;
    cl->upload(s);
    Frame f = cl->render();
    CHECK(f.colour8.pixels == to_8bit(f.colour).pixels);
    CHECK(to_8bit(0.5f / 255.0f) == 1);  // halves round up
    CHECK(to_8bit(-1.0f) == 0);
    CHECK(to_8bit(2.0f) == 255);
    // Only what is asked for comes back; the counters always do.
    o.outputs = Outputs{false, true, false, false};
    auto lean = test::cl_renderer(o);
    lean->upload(s);
    Frame g = lean->render();
    CHECK(g.colour.pixels.empty());
    CHECK(g.depth.pixels.empty());
    CHECK(g.triangle.empty());
    CHECK(g.colour8.pixels == f.colour8.pixels);
    CHECK(g.stats.pixels_covered == f.stats.pixels_covered);
    auto ref = open_reference_renderer(o.outputs);
    ref->upload(s);
    Frame r = ref->render();
    CHECK(r.colour.pixels.empty());
    CHECK(r.colour8.pixels.size() == f.colour8.pixels.size());
}

TEST_CASE("object ids, eye distance, normals and barycentrics match the reference", "[cl][end-to-end]") {
    RenderOptions o;
    o.outputs = Outputs{true, false, true, true, true, true, true, true, true};
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(o.outputs);
    for (NamedScene& ns : scenes()) {
        cl->upload(ns.scene);
        ref->upload(ns.scene);
        Frame a = cl->render(), b = ref->render();
        INFO(ns.name);
        REQUIRE(a.triangle == b.triangle);
        CHECK(a.object == b.object);
        auto worst = [](const Image& x, const Image& y, bool relative) {
            REQUIRE(x.pixels.size() == y.pixels.size());
            double m = 0.0;
            for (size_t i = 0; i < x.pixels.size(); ++i) {
                double d = std::fabs(double(x.pixels[i]) - double(y.pixels[i]));
                if (relative) d /= std::max(1.0, std::fabs(double(y.pixels[i])));
                m = std::max(m, d);
            }
            return m;
        };
        CHECK(worst(a.eye_distance, b.eye_distance, true) < 1e-4);
        CHECK(worst(a.normal_eye, b.normal_eye, false) < 2e-3);
        CHECK(worst(a.normal_world, b.normal_world, false) < 2e-3);
        CHECK(worst(a.barycentric, b.barycentric, false) < 2e-3);
        // Object ids are exact and say which object owns the pixel.
        size_t covered = 0;
        for (size_t p = 0; p < a.object.size(); ++p) {
            covered += a.object[p] != 0xFFFFFFFFu;
            if (a.triangle[p] == 0xFFFFFFFFu) CHECK(a.object[p] == 0xFFFFFFFFu);
        }
        CHECK(covered == a.stats.pixels_covered);
    }
}

TEST_CASE("outputs into the caller's memory and into cl_mem buffers on the caller's context", "[cl][end-to-end]") {
    auto probe = test::cl_renderer();
    REQUIRE_CL(probe);
    Scene s = scenes().front().scene;
    const size_t pixels = size_t(s.image.width) * s.image.height;
    RenderOptions o;
    o.outputs = Outputs{true, true, true, true, true, false, false, false, false};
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
    CHECK(frames[0].colour8.pixels.empty());                        // it went to the target
    CHECK(frames[0].colour.pixels == expect.colour.pixels);          // no target: still in the frame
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
        std::vector<RenderStats> st = byo->render_to_device({View{s.camera, {}}}, {dt});
        CHECK(st.at(0).pixels_covered == expect.stats.pixels_covered);
        std::vector<unsigned char> back(pixels * 4);
        std::vector<uint32_t> back_tri(pixels);
        REQUIRE(clEnqueueReadBuffer(q, colour8, CL_TRUE, 0, pixels * 4, back.data(), 0, nullptr, nullptr) == CL_SUCCESS);
        REQUIRE(clEnqueueReadBuffer(q, tris, CL_TRUE, 0, pixels * 4, back_tri.data(), 0, nullptr, nullptr) == CL_SUCCESS);
        CHECK(back == expect.colour8.pixels);
        CHECK(back_tri == expect.triangle);
        dt.triangle = small;  // too small: bad input, nothing written
        CHECK_THROWS_AS(byo->render_to_device({View{s.camera, {}}}, {dt}), InputError);
    }
    auto ref = open_renderer("reference");
    ref->upload(s);
    CHECK_THROWS_AS(ref->render_to_device({View{s.camera, {}}}, {DeviceTargets{}}), InputError);
    clReleaseMemObject(small);
    clReleaseMemObject(tris);
    clReleaseMemObject(colour8);
}
