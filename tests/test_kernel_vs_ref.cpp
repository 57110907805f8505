// test_kernel_vs_ref.cpp [cl]: the OpenCL pipeline on PoCL against the C++ reference
// on many scenes: every light type, every shading mode, two-sided lighting, the local
// viewer, culling, clipping, real meshes, edges through pixel centres and exact depth
// ties. The same triangle must own every pixel and depth must be bit-identical; colours
// may differ by the measured tolerance below.
#include <CL/cl.h>

#include <cstdio>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "frame.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"

using namespace clshade;

namespace {

// Tolerances, each just above the largest difference measured over every comparison scene
// here and in examples/ (2026-12-15, PoCL 3.1 pthread on this project's 2-vCPU machine;
// the tests print the measured values when run directly):
// - colour: measured 0.024/255 (scenes below) and 0.061/255 (examples/), from the
//   kernels' exp2/log2 pow and float interpolation against the reference's double
//   math; 0.1/255 leaves room for another CPU's rounding, and is 20x below the 2/255
//   this used to be (a single wrong term moves colours by far more);
// - depth and triangle ids: bit-identical (both run the shared depth plane and
//   coverage rule), so compared exactly;
// - extras: eye distance measured 1.3e-5 (relative), normals 6.8e-5, barycentrics 2.6e-4.
constexpr float kColourTolerance = 0.1f / 255.0f;
constexpr float kDepthTolerance = 0.0f;
constexpr double kEyeDistanceTolerance = 2e-5, kNormalTolerance = 1e-4, kBarycentricTolerance = 4e-4;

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

// Geometry at exact screen positions (see test::ScreenPlane): a triangle, and a w x h
// rectangle at (x, y) as two triangles split along its diagonal (clockwise if `cw`).
void add_screen_tri(Mesh& m, const test::ScreenPlane& sp, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, double z = 0.0) {
    uint32_t base = uint32_t(m.positions.size());
    for (glm::dvec2 p : {a, b, c}) {
        m.positions.push_back(sp.at(p.x, p.y, z));
        m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
    m.triangles.emplace_back(base, base + 1, base + 2);
}

void add_screen_quad(Mesh& m, const test::ScreenPlane& sp, double x, double y, double w, double h, bool cw, double z = 0.0) {
    glm::dvec2 p00(x, y), p10(x + w, y), p11(x + w, y + h), p01(x, y + h);
    // Screen y runs down: (p01, p11, p10) is counter-clockwise in window space.
    if (cw) {
        add_screen_tri(m, sp, p01, p10, p11, z);
        add_screen_tri(m, sp, p01, p00, p10, z);
    } else {
        add_screen_tri(m, sp, p01, p11, p10, z);
        add_screen_tri(m, sp, p01, p10, p00, z);
    }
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
        // Edges through pixel centres: squares with corners on pixel centres share their
        // sides with their neighbours, and their diagonals pass through pixel centres too;
        // every other square winds clockwise. The fill rule decides every edge pixel.
        test::ScreenPlane sp{96, 64};
        Scene s = base_scene(sp.width, sp.height);
        s.camera = sp.camera();
        // The third light grazes the surface exactly (n.L == 0): the f_i gate keeps its
        // highlight off, although n.h > 0.
        s.lights = {directional({0.3f, 0.4f, 1}, {1, 1, 1}), point({0.5f, 0.5f, 1.0f}, {0.6f, 0.5f, 0.3f}, {1, 0.2f, 0.1f}),
                    directional({1, 0, 0}, {0.5f, 0.5f, 0.5f})};
        Mesh m;
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 8; ++i) add_screen_quad(m, sp, 4.5 + 11 * i, 3.5 + 11 * j, 11, 11, (i + j) % 2 == 1);
        // A fan whose edges have slopes 1:2 and 2:1 through pixel centres.
        add_screen_tri(m, sp, {40.5, 60.5}, {50.5, 55.5}, {60.5, 60.5});
        add_screen_tri(m, sp, {40.5, 60.5}, {45.5, 50.5}, {50.5, 55.5});
        s.objects = {test::object(m, test::shiny({0.7f, 0.6f, 0.4f}, 12.0f))};
        out.push_back({"edges through pixel centres", s});
    }
    {
        // Depth ties: coplanar overlapping quads on z = 0 (the same window depth bit for
        // bit), an exact duplicate, and one quad in front of part of them. Where depths
        // are equal the earlier triangle in scene order keeps the pixel.
        test::ScreenPlane sp{80, 64};
        Scene s = base_scene(sp.width, sp.height);
        s.camera = sp.camera();
        s.lights = {directional({-0.2f, 0.5f, 1}, {1, 1, 1})};
        Mesh a, b, c, front;
        add_screen_quad(a, sp, 8.5, 8.5, 40, 30, false);
        add_screen_quad(b, sp, 24.5, 16.5, 40, 30, true);
        add_screen_quad(b, sp, 8.5, 8.5, 40, 30, false);  // an exact duplicate of a's quad
        add_screen_quad(c, sp, 16.25, 4.75, 30.5, 50.5, false);
        add_screen_quad(front, sp, 30.5, 30.5, 20, 20, false, 0.5);
        // Hierarchical depth rejection at its margin: a tile filled by 24 coplanar quads
        // (so the raster's farthest-depth bound has been refreshed), then, later in scene
        // order, a quad a few float steps of window depth nearer, which must still win.
        Mesh stack, nearer;
        for (int k = 0; k < 24; ++k) add_screen_quad(stack, sp, 48.0, 32.0, 32.0, 32.0, k % 2 == 0);
        add_screen_quad(nearer, sp, 52.5, 36.5, 20.0, 20.0, false, 1e-5);
        s.objects = {test::object(a, test::shiny({1, 0.2f, 0.2f})), test::object(b, test::shiny({0.2f, 1, 0.2f})),
                     test::object(c, test::shiny({0.2f, 0.2f, 1})), test::object(front, test::shiny({1, 1, 0.2f})),
                     test::object(stack, test::shiny({0.5f, 0.5f, 0.5f})), test::object(nearer, test::shiny({0.9f, 0.5f, 0.1f}))};
        out.push_back({"depth ties between coplanar triangles", s});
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

// How many pixel centres of a scene lie exactly on a piece's edge, and how many covered
// centres tie exactly in depth with an earlier piece (from the shared setup).
struct EdgeCases {
    size_t on_edge = 0, ties = 0;
};

EdgeCases edge_cases(const Scene& s) {
    SceneBuffers b = flatten_scene(s);
    FrameSetup fs = prepare_frame(s, s.camera, b);
    RefSetup setup = setup_ref(fs, b, vertex_ref(fs, b));
    EdgeCases e;
    std::vector<float> depth(size_t(fs.frame.width) * fs.frame.height, 2.0f);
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
                float& d = depth[size_t(y) * fs.frame.width + x];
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
    for (NamedScene& ns : scenes()) {
        for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            ns.scene.shading = mode;
            cl.upload(ns.scene);
            ref->upload(ns.scene);
            Frame a = cl.render(), b = ref->render();
            test::Diff d = test::compare(a, b, kColourTolerance, kDepthTolerance);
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
    std::printf("kernels (%s) vs reference, %zu rows: max colour difference %.4f/255, max depth difference %g\n", build, rows,
                worst_colour * 255.0f, worst_depth);
}

}  // namespace

TEST_CASE("kernels match the reference on every scene and shading mode", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    check_against_reference(*cl, "16 lanes");
}

TEST_CASE("kernels built as for a GPU (one pixel per work-item) match the reference", "[cl][end-to-end]") {
    RenderOptions gpu_like;
    gpu_like.lanes = 1;
    gpu_like.local_size = 256;
    auto cl = test::cl_renderer(gpu_like);
    REQUIRE_CL(cl);
    check_against_reference(*cl, "1 lane, GPU-like");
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
    Scene culled = find("back-face culling");
    cl->upload(culled);
    Frame back_frame = cl->render();
    RenderStats back = back_frame.stats;
    CHECK(back.culled_facing >= 6);  // half the cube, the plane turned away
    culled.cull = Cull::None;
    cl->upload(culled);
    Frame none_frame = cl->render();
    cl->upload(find("front-face culling"));
    Frame front_frame = cl->render();
    RenderStats front = front_frame.stats;
    CHECK(front.culled_facing >= 6);
    // Which faces go: the closed cube's nearest faces face the viewer, so culling back
    // faces leaves its pixels as they are; culling front faces shows its inside.
    const uint32_t cube_tris = uint32_t(make_cube(1.5f).triangles.size());
    size_t cube = 0, same_back = 0, same_front = 0;
    for (size_t p = 0; p < none_frame.triangle.size(); ++p) {
        if (none_frame.triangle[p] >= cube_tris) continue;
        ++cube;
        same_back += back_frame.triangle[p] == none_frame.triangle[p];
        same_front += front_frame.triangle[p] == none_frame.triangle[p];
    }
    CHECK(cube > 500);
    CHECK(same_back == cube);
    CHECK(same_front == 0);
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
    test::Diff d = test::compare(a, b, kColourTolerance, kDepthTolerance);
    INFO(d.describe());
    CHECK(d.ok());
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
    float worst_colour = 0.0f, worst_depth = 0.0f;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(CLSHADE_SOURCE_DIR) + "/examples")) {
        if (entry.path().extension() != ".json") continue;
        ++n;
        Scene s = load_scene(entry.path().string());
        cl->upload(s);
        ref->upload(s);
        Frame a = cl->render(), b = ref->render();
        test::Diff d = test::compare(a, b, kColourTolerance, kDepthTolerance);
        INFO(entry.path().filename().string() << ": " << d.describe());
        CHECK(d.ok());
        worst_colour = std::max(worst_colour, d.max_colour);
        worst_depth = std::max(worst_depth, d.max_depth);
    }
    std::printf("kernels vs reference, %zu example scenes: max colour difference %.4f/255, max depth difference %g\n", n,
                worst_colour * 255.0f, worst_depth);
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
    o.outputs = Outputs::none();
    o.outputs.colour8 = true;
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
    o.outputs = Outputs::all();
    o.outputs.colour8 = false;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(o.outputs);
    double measured[4] = {0, 0, 0, 0};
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
                if (std::isnan(x.pixels[i]) || std::isnan(y.pixels[i])) return double(INFINITY);  // NaN: a mismatch
                double d = std::fabs(double(x.pixels[i]) - double(y.pixels[i]));
                if (relative) d /= std::max(1.0, std::fabs(double(y.pixels[i])));
                m = std::max(m, d);
            }
            return m;
        };
        double e[4] = {worst(a.eye_distance, b.eye_distance, true), worst(a.normal_eye, b.normal_eye, false),
                       worst(a.normal_world, b.normal_world, false), worst(a.barycentric, b.barycentric, false)};
        for (int k = 0; k < 4; ++k) measured[k] = std::max(measured[k], e[k]);
        CHECK(e[0] <= kEyeDistanceTolerance);
        CHECK(e[1] <= kNormalTolerance);
        CHECK(e[2] <= kNormalTolerance);
        CHECK(e[3] <= kBarycentricTolerance);
        // Object ids are exact and say which object owns the pixel.
        size_t covered = 0;
        for (size_t p = 0; p < a.object.size(); ++p) {
            covered += a.object[p] != 0xFFFFFFFFu;
            if (a.triangle[p] == 0xFFFFFFFFu) CHECK(a.object[p] == 0xFFFFFFFFu);
        }
        CHECK(covered == a.stats.pixels_covered);
    }
    std::printf("extras vs reference: eye distance %.3g (relative), eye normal %.3g, world normal %.3g, barycentric %.3g\n",
                measured[0], measured[1], measured[2], measured[3]);
}

TEST_CASE("outputs into the caller's memory and into cl_mem buffers on the caller's context", "[cl][end-to-end]") {
    REQUIRE_CL(test::device());
    Scene s = scenes().front().scene;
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
