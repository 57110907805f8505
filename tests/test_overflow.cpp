// test_overflow.cpp [cl]: the measure-and-redraw paths of host/pipeline.cpp, shown to
// run. A view whose (tile, piece) pairs outgrow the pair list guessed from the scene,
// and one whose clipped triangles' extra pieces outgrow the initial extra region (1024),
// are drawn again with room; each scene is built so that the first attempt cannot fit
// (checked from the reference's own setup), and the final frame must equal the
// reference's, which it cannot if the redraw is skipped, drawn with the old capacity,
// or loses pieces. Also the guard band: a triangle reaching 10^7 pixels off screen.
#include <glm/gtc/matrix_transform.hpp>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"

using namespace clshade;

namespace {

// Tolerances as in test_kernel_vs_ref.cpp (measured there).
constexpr float kColourTolerance = 0.1f / 255.0f;

constexpr uint32_t kInitialExtraCapacity = 1024;  // pipeline.cpp's extra_capacity_ start

// What the reference's setup says the view needs: pieces beyond one per triangle, and
// (tile, piece) pairs.
struct Need {
    uint64_t extra = 0, pairs = 0, triangles = 0, tiles = 0;
};

Need need(const Scene& s) {
    SceneBuffers b = flatten_scene(s);
    PreparedView fs = prepare_view(s, s.camera, b);
    RefSetup setup = setup_ref(fs, b, vertex_ref(fs, b));
    Need n;
    n.triangles = b.triangles.size();
    n.tiles = uint64_t(fs.params.tiles_x) * fs.params.tiles_y;
    uint64_t drawn = 0;
    for (const RefTriangle& t : setup.triangles) drawn += t.category == CLS_SETUP_DRAWN;
    n.extra = setup.pieces.size() - drawn;
    for (const ClsSetupTri& p : setup.pieces) {
        int32_t tx0, ty0, tx1, ty1;
        cls_tile_range(&p, &tx0, &ty0, &tx1, &ty1);
        if (tx1 >= tx0 && ty1 >= ty0) n.pairs += uint64_t(tx1 - tx0 + 1) * uint64_t(ty1 - ty0 + 1);
    }
    return n;
}

Light sun() {
    Light l;
    l.position = glm::vec4(0.3f, 0.6f, 1.0f, 0.0f);
    l.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    return l;
}

// Layers of screen-filling quads at different depths: every triangle touches every tile.
Scene many_pairs_scene() {
    Scene s;
    s.image.width = 320;
    s.image.height = 240;
    s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
    s.lights = {sun()};
    Mesh m;
    for (int k = 0; k < 40; ++k) {
        float z = -0.05f * float(k), tilt = 0.01f * float(k % 7);
        uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {glm::vec3(-4, -3, z), glm::vec3(4, -3, z + tilt), glm::vec3(4, 3, z), glm::vec3(-4, 3, z - tilt)});
        for (int i = 0; i < 4; ++i) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        // Alternate which diagonal splits the quad, so the layers do not share edges.
        if (k % 2) {
            m.triangles.emplace_back(base, base + 1, base + 2);
            m.triangles.emplace_back(base, base + 2, base + 3);
        } else {
            m.triangles.emplace_back(base, base + 1, base + 3);
            m.triangles.emplace_back(base + 1, base + 2, base + 3);
        }
    }
    // A holed pattern in front, so that deeper layers show through in places.
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j) {
            if ((i + j) % 2) continue;
            float x = -3.6f + 1.2f * float(i), y = -2.4f + 1.2f * float(j);
            uint32_t base = uint32_t(m.positions.size());
            m.positions.insert(m.positions.end(), {glm::vec3(x, y, 0.5f), glm::vec3(x + 1.1f, y, 0.5f), glm::vec3(x + 1.1f, y + 1.1f, 0.6f)});
            for (int k = 0; k < 3; ++k) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
            m.triangles.emplace_back(base, base + 1, base + 2);
        }
    Material mat = test::shiny({0.6f, 0.5f, 0.4f});
    s.objects = {test::object(m, mat)};
    return s;
}

// A fan of long triangles from behind the eye into the view: each is cut by the near
// plane into a quad, i.e. two pieces, both on screen.
Scene many_extra_pieces_scene(int n) {
    Scene s;
    s.image.width = 160;
    s.image.height = 120;
    s.camera.eye = glm::vec3(0.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
    s.camera.near = 0.5f;
    s.lights = {sun()};
    s.light_model.two_side = true;
    Mesh m;
    for (int i = 0; i < n; ++i) {
        glm::mat4 r = glm::rotate(glm::mat4(1.0f), glm::radians(360.0f * float(i) / float(n)), glm::vec3(0, 0, 1));
        uint32_t base = uint32_t(m.positions.size());
        m.positions.push_back(glm::vec3(0.0f, 0.0f, 1.0f));
        m.positions.push_back(glm::vec3(r * glm::vec4(0.45f, -0.12f, -2.0f - 0.001f * float(i % 50), 1.0f)));
        m.positions.push_back(glm::vec3(r * glm::vec4(0.45f, 0.12f, -2.0f, 1.0f)));
        for (int k = 0; k < 3; ++k) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        m.triangles.emplace_back(base, base + 1, base + 2);
    }
    s.objects = {test::object(m, test::shiny({0.3f, 0.7f, 0.5f}))};
    return s;
}

}  // namespace

TEST_CASE("a view with more (tile, piece) pairs than the first guess is drawn again and matches", "[cl][overflow]") {
    Scene s = many_pairs_scene();
    Need n = need(s);
    // The first attempt cannot fit: pipeline.cpp guesses max(4 * triangles + tiles, 1024).
    INFO(n.pairs << " pairs for " << n.triangles << " triangles over " << n.tiles << " tiles");
    REQUIRE(n.pairs > std::max<uint64_t>(4 * n.triangles + n.tiles, 1024) * 2);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame expect = ref->render();
    // Twice: the redraw (first), then the grown list (no redraw).
    for (int attempt = 0; attempt < 2; ++attempt) {
        Frame a = cl->render();
        test::Diff d = test::compare(a, expect, kColourTolerance);
        INFO("render " << attempt << ": " << d.describe());
        CHECK(d.ok());
        CHECK(a.stats.pixels_covered == uint64_t(s.image.width) * s.image.height);
    }
    // A batch of views, each overflowing in turn (a new renderer starts from the guess).
    auto fresh = test::cl_renderer();
    fresh->upload(s);
    Camera moved = s.camera;
    moved.eye = glm::vec3(0.3f, -0.2f, 4.0f);
    std::vector<Frame> frames = fresh->render_batch({View{s.camera, {}}, View{moved, {}}, View{s.camera, {}}});
    CHECK(test::compare(frames[0], expect, kColourTolerance).ok());
    CHECK(test::compare(frames[2], expect, kColourTolerance).ok());
    CHECK(test::compare(frames[1], ref->render(moved), kColourTolerance).ok());
}

TEST_CASE("a view with more clipped pieces than the extra region holds is drawn again and matches", "[cl][overflow]") {
    Scene s = many_extra_pieces_scene(1600);
    Need n = need(s);
    INFO(n.extra << " extra pieces");
    REQUIRE(n.extra > kInitialExtraCapacity + 256);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame expect = ref->render();
    for (int attempt = 0; attempt < 2; ++attempt) {
        Frame a = cl->render();
        test::Diff d = test::compare(a, expect, kColourTolerance);
        INFO("render " << attempt << ": " << d.describe());
        CHECK(d.ok());
        CHECK(a.stats.clipped_split == expect.stats.clipped_split);
        CHECK(a.stats.clipped_split >= 1600);
        CHECK(a.stats.setup_triangles == expect.stats.setup_triangles);
        CHECK(a.stats.setup_triangles - a.stats.drawn == n.extra);
    }
}

TEST_CASE("a triangle reaching 10^7 pixels off screen is clipped to the guard band and fills the view", "[cl][overflow]") {
    // Snapped coordinates only fit 32 bits within 2^23 pixels: without the guard band
    // the huge triangle would wrap around.
    Scene s;
    s.image.width = 100;  // not a whole number of tiles either way: partial tile rows and columns
    s.image.height = 60;
    s.camera.eye = glm::vec3(0.0f, 0.0f, 1.0f);
    s.lights = {sun()};
    Mesh m;
    m.positions = {glm::vec3(-1e5f, -1e5f, 0.0f), glm::vec3(3e5f, -1e5f, 0.0f), glm::vec3(-1e5f, 3e5f, 0.0f),
                   glm::vec3(0.1f, 0.1f, 0.2f), glm::vec3(0.3f, 0.1f, 0.2f), glm::vec3(0.1f, 0.3f, 0.2f)};
    m.normals.assign(6, glm::vec3(0.0f, 0.0f, 1.0f));
    m.triangles = {glm::uvec3(0, 1, 2), glm::uvec3(3, 4, 5)};
    s.objects = {test::object(m, test::shiny({0.5f, 0.5f, 0.9f}))};
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame a = cl->render(), b = ref->render();
    test::Diff d = test::compare(a, b, kColourTolerance);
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

TEST_CASE("an image of more tiles than one scan block holds bins and matches the reference", "[cl][overflow]") {
    // 720 x 560 pixels: 45 x 35 = 1575 tiles, more than CLS_SCAN_BLOCK, so the tile scan
    // runs its block-sums pass.
    Scene s;
    s.image.width = 720;
    s.image.height = 560;
    s.camera.eye = glm::vec3(0.4f, 1.2f, 4.0f);
    s.lights = {sun()};
    s.objects = {test::object(make_sphere(1.0f, 32, 16), test::shiny({0.8f, 0.3f, 0.3f})),
                 test::object(make_plane(8, 8, 12, 12), Material{}, glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)))};
    REQUIRE((720 / CLS_TILE_SIZE) * (560 / CLS_TILE_SIZE) > CLS_SCAN_BLOCK);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    test::Diff d = test::compare(cl->render(), ref->render(), kColourTolerance);
    INFO(d.describe());
    CHECK(d.ok());
}
