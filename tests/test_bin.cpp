// test_bin.cpp [cl]: the bin stage (kernels/bin.cl) at its capacities, and the
// measure-and-redraw paths around it (host/stages/view_arrays.cpp, host/pipeline.cpp),
// shown to run. A view whose (tile, piece) pairs outgrow the pair list guessed from the scene, and one whose
// clipped triangles' extra pieces (binned after the per-triangle slots) outgrow the
// initial extra region (1024), are drawn again with room; each scene is built so that
// the first attempt cannot fit (checked from the reference's own setup), and the final
// frame must equal the reference's, which it cannot if the redraw is skipped, drawn with
// the old capacity, or loses pieces. Also an image of more tiles than one block of the
// tile scan holds.
#include <functional>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"
#include "stages/view_arrays.hpp"

using namespace clshade;

namespace {

// What the reference's setup says the view needs: pieces beyond one per triangle, and
// (tile, piece) pairs.
struct Need {
    uint64_t extra = 0, pairs = 0, triangles = 0, tiles = 0;
};

Need need(const Scene& s) {
    SceneBuffers b = flatten_scene(s);
    PreparedView prepared = prepare_view(s, s.camera, b);
    RefSetup setup = setup_ref(prepared, b, vertex_ref(prepared, b));
    Need n;
    n.triangles = b.triangles.size();
    n.tiles = uint64_t(prepared.params.tiles_x) * prepared.params.tiles_y;
    uint64_t drawn = 0;
    for (const RefTriangle& t : setup.triangles) drawn += t.category == CLS_SETUP_DRAWN;
    n.extra = setup.pieces.size() - drawn;
    for (const ClsSetupTri& p : setup.pieces) {
        int32_t tx0, ty0, tx1, ty1;
        cls_bin_range(p, int(prepared.params.samples), &tx0, &ty0, &tx1, &ty1);
        if (tx1 >= tx0 && ty1 >= ty0) n.pairs += uint64_t(tx1 - tx0 + 1) * uint64_t(ty1 - ty0 + 1);
    }
    return n;
}

// Render twice on `cl`: the redraw (first), then the grown buffers (no redraw). Each
// frame must match `expect`, the reference's; `check` looks at each one further.
void render_twice(Renderer& cl, const Frame& expect, const std::function<void(const Frame&)>& check) {
    for (int attempt = 0; attempt < 2; ++attempt) {
        Frame a = cl.render();
        test::Diff d = test::compare(a, expect, test::kColourTolerance);
        INFO("render " << attempt << ": " << d.describe());
        CHECK(d.ok());
        check(a);
    }
}

}  // namespace

TEST_CASE("a view with more (tile, piece) pairs than the first guess is drawn again and matches", "[cl][overflow]") {
    Scene s = test::many_pairs_scene();
    Need n = need(s);
    // The first attempt cannot fit: Capacities::guess_pairs (view_arrays.cpp) guesses
    // max(4 * triangles + tiles, 1024).
    INFO(n.pairs << " pairs for " << n.triangles << " triangles over " << n.tiles << " tiles");
    REQUIRE(n.pairs > std::max<uint64_t>(4 * n.triangles + n.tiles, 1024) * 2);
    // With the 8-bit colour too: on a device sharing the host's memory the kernels write
    // it into the frame itself, which a redraw must leave holding the final image.
    RenderOptions o;
    o.outputs.colour8 = true;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame expect = ref->render();
    render_twice(*cl, expect, [&](const Frame& a) {
        CHECK(a.stats.pixels_covered == uint64_t(s.image.width) * s.image.height);
        CHECK(a.stats.tile_pairs == n.pairs);
        CHECK(a.colour8.pixels == to_8bit(a.colour).pixels);
    });
    // A batch of views, each overflowing in turn (a new renderer starts from the guess).
    auto fresh = test::cl_renderer(o);
    fresh->upload(s);
    Camera moved = s.camera;
    moved.eye = glm::vec3(0.3f, -0.2f, 4.0f);
    std::vector<Frame> frames = fresh->render_batch({View{s.camera, {}}, View{moved, {}}, View{s.camera, {}}});
    CHECK(test::compare(frames[0], expect, test::kColourTolerance).ok());
    CHECK(test::compare(frames[2], expect, test::kColourTolerance).ok());
    CHECK(test::compare(frames[1], ref->render(moved), test::kColourTolerance).ok());
    for (const Frame& f : frames) CHECK(f.colour8.pixels == to_8bit(f.colour).pixels);

    // The same batch into the caller's memory (render_into: on a device sharing the
    // host's memory the kernels write the 8-bit colour there), each view overflowing in
    // turn, one target at an odd address: the redraws leave the final images there.
    auto into = test::cl_renderer(o);
    into->upload(s);
    const size_t pixels = size_t(s.image.width) * s.image.height;
    std::vector<std::vector<unsigned char>> rgba(3, std::vector<unsigned char>(pixels * 4 + 1, 7));
    std::vector<std::vector<float>> colour(3, std::vector<float>(pixels * 4));
    std::vector<HostTargets> targets(3);
    for (size_t i = 0; i < 3; ++i) {
        targets[i].colour8 = rgba[i].data() + (i == 1);
        targets[i].colour = colour[i].data();
    }
    std::vector<Frame> put = into->render_into({View{s.camera, {}}, View{moved, {}}, View{s.camera, {}}}, targets);
    for (size_t i = 0; i < 3; ++i) {
        INFO("view " << i);
        CHECK(std::equal(frames[i].colour8.pixels.begin(), frames[i].colour8.pixels.end(), targets[i].colour8));
        CHECK(colour[i] == frames[i].colour.pixels);
        CHECK(rgba[i][i == 1 ? 0 : pixels * 4] == 7);  // the byte beside the target is untouched
        CHECK(put[i].colour8.pixels.empty());
        CHECK((put[i].colour8.width == s.image.width && put[i].colour8.height == s.image.height));
        CHECK(put[i].stats.tile_pairs == frames[i].stats.tile_pairs);
    }
}

TEST_CASE("a view with more clipped pieces than the extra region holds is drawn again and matches", "[cl][overflow]") {
    Scene s = test::many_extra_pieces_scene(1600);
    Need n = need(s);
    INFO(n.extra << " extra pieces");
    REQUIRE(n.extra > clshade::Capacities::kInitialExtraPieces + 256);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    Frame expect = ref->render();
    render_twice(*cl, expect, [&](const Frame& a) {
        CHECK(a.stats.clipped_split == expect.stats.clipped_split);
        CHECK(a.stats.clipped_split >= 1600);
        CHECK(a.stats.setup_triangles == expect.stats.setup_triangles);
        CHECK(a.stats.setup_triangles - a.stats.drawn == n.extra);
    });
}

TEST_CASE("an image of more tiles than one scan block holds bins and matches the reference", "[cl][overflow]") {
    // 720 x 560 pixels: 45 x 35 = 1575 tiles, more than CLS_SCAN_BLOCK, so the tile scan
    // runs its block-sums pass.
    Scene s;
    s.image.width = 720;
    s.image.height = 560;
    s.camera.eye = glm::vec3(0.4f, 1.2f, 4.0f);
    s.lights = {test::sun()};
    s.objects = {
        test::object(make_sphere(1.0f, 32, 16), test::shiny({0.8f, 0.3f, 0.3f})),
        test::object(make_plane(8, 8, 12, 12), Material{}, glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)))};
    REQUIRE((720 / CLS_TILE_SIZE) * (560 / CLS_TILE_SIZE) > CLS_SCAN_BLOCK);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference");
    cl->upload(s);
    ref->upload(s);
    test::Diff d = test::compare(cl->render(), ref->render(), test::kColourTolerance);
    INFO(d.describe());
    CHECK(d.ok());
}
