// test_setup_clipping.cpp [cl][ref]: the setup stage through the reference's setup and
// whole renderers: a grid crossing the near plane stays watertight, culling and clipping
// counters, NaN/Inf and zero-area triangles, and the guard band (a triangle reaching 10^7
// pixels off screen). (test_setup.cpp: the setup kernel against the shared scalar setup,
// bit for bit.)
#include <cstdlib>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"
#include "shared/coverage.h"

using namespace clshade;

TEST_CASE("a grid crossing the near plane stays watertight after clipping", "[ref][coverage]") {
    // A floor under a low camera: the floor runs behind the near plane (clipped there)
    // and past both sides; only its far edge, a horizontal line, is on screen.
    Scene scene;
    scene.image.width = 96;
    scene.image.height = 64;
    scene.camera.eye = glm::vec3(0.0f, 0.5f, 0.0f);
    scene.camera.target = glm::vec3(0.0f, 0.3f, -1.0f);
    scene.camera.near = 0.1f;
    // Rows run from z = 5 (behind the eye) to z = -40, so the first row crosses the
    // near plane and is still on screen.
    auto make_floor = [](int nx, int nz, bool jitter) {
        Mesh m;
        std::srand(11);
        for (int j = 0; j <= nz; ++j) {
            for (int i = 0; i <= nx; ++i) {
                glm::vec3 p(-30.0f + 60.0f * i / nx, 0.0f, 5.0f - 45.0f * j / nz);
                if (jitter && i > 0 && i < nx && j > 0 && j < nz)
                    p += glm::vec3(std::rand() % 100 - 50, 0, std::rand() % 100 - 50) * 0.005f;
                m.positions.push_back(p);
                m.normals.emplace_back(0, 1, 0);
            }
        }
        for (int j = 0; j < nz; ++j) {
            for (int i = 0; i < nx; ++i) {
                uint32_t a = j * (nx + 1) + i, b = a + 1, d = a + nx + 1, c = d + 1;
                m.triangles.emplace_back(a, c, b);
                m.triangles.emplace_back(a, d, c);
            }
        }
        return m;
    };
    auto coverage = [&](const Mesh& m, uint64_t* split) {
        scene.objects = {test::object(m)};
        SceneBuffers b = flatten_scene(scene);
        PreparedView prepared = prepare_view(scene, scene.camera, b);
        RefSetup s = setup_ref(prepared, b, vertex_ref(prepared, b));
        *split = 0;
        for (const RefTriangle& t : s.triangles) *split += t.split;
        std::vector<int> count(size_t(prepared.params.width) * prepared.params.height, 0);
        for (const ClsSetupTri& p : s.pieces)
            for (int y = p.min_y; y <= p.max_y; ++y)
                for (int x = p.min_x; x <= p.max_x; ++x)
                    count[size_t(y) * prepared.params.width + x] += cls_covers(&p, x, y);
        return count;
    };
    uint64_t split_fine = 0, split_coarse = 0;
    std::vector<int> fine = coverage(make_floor(40, 5, true), &split_fine);
    std::vector<int> coarse = coverage(make_floor(1, 1, false), &split_coarse);
    CHECK(split_fine > 0);
    CHECK(split_coarse > 0);
    size_t covered = 0;
    for (int v : coarse) covered += v;
    CHECK(covered > 96 * 20);  // the floor fills the lower part of the picture
    CHECK(fine == coarse);
}

TEST_CASE("culling and clipping do what they say", "[cl][end-to-end]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    std::vector<test::NamedScene> all = test::scenes();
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
    Scene s = test::base_scene();
    s.lights = {test::directional({0, 1, 0}, {1, 1, 1})};
    s.objects = {test::object(m)};
    cl->upload(s);
    auto ref = open_renderer("reference");
    ref->upload(s);
    Frame a = cl->render(), b = ref->render();
    CHECK(a.stats.culled_nonfinite == 2);
    CHECK(a.stats.culled_degenerate == 1);
    CHECK(a.stats.drawn == good);
    test::Diff d = test::compare(a, b, test::kColourTolerance, test::kDepthTolerance);
    INFO(d.describe());
    CHECK(d.ok());
}

TEST_CASE("a triangle reaching 10^7 pixels off screen is clipped to the guard band and fills the view",
          "[cl][overflow]") {
    // Snapped coordinates only fit 32 bits within 2^23 pixels: without the guard band
    // the huge triangle would wrap around.
    Scene s;
    s.image.width = 100;  // not a whole number of tiles either way: partial tile rows and columns
    s.image.height = 60;
    s.camera.eye = glm::vec3(0.0f, 0.0f, 1.0f);
    s.lights = {test::sun()};
    Mesh m;
    m.positions = {glm::vec3(-1e5f, -1e5f, 0.0f), glm::vec3(3e5f, -1e5f, 0.0f), glm::vec3(-1e5f, 3e5f, 0.0f),
                   glm::vec3(0.1f, 0.1f, 0.2f),   glm::vec3(0.3f, 0.1f, 0.2f),  glm::vec3(0.1f, 0.3f, 0.2f)};
    m.normals.assign(6, glm::vec3(0.0f, 0.0f, 1.0f));
    m.triangles = {glm::uvec3(0, 1, 2), glm::uvec3(3, 4, 5)};
    s.objects = {test::object(m, test::shiny({0.5f, 0.5f, 0.9f}))};
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame a = cl->render(), b = ref->render();
    test::Diff d = test::compare(a, b, test::kColourTolerance);
    INFO(d.describe());
    CHECK(d.ok());
    CHECK(b.stats.clipped_split == 1);
    size_t huge = 0, small = 0;
    for (uint32_t id : b.triangle) {
        huge += id == 0;
        small += id == 1;
    }
    CHECK(huge + small == b.triangle.size());
    CHECK(small > 50);
}
