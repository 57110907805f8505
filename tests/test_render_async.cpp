// test_render_async.cpp [cl]: who owns a render_async() batch. The renderer does: the
// future only refers to it. Dropping the future without get() must be safe (the device
// still writes the batch's results into host memory the renderer keeps), destroying the
// renderer before get() must leave the future usable, and upload() must finish
// outstanding batches first, so that a view redrawn after an overflow is drawn from the
// scene it was enqueued with, not the new one. The frames are big (more than 32 MiB of
// float colour each: glibc gives such blocks back to the system on free, so a write into
// a freed one faults at once instead of corrupting the heap quietly).
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"

using namespace clshade;

namespace {

constexpr float kColourTolerance = 0.1f / 255.0f;  // as in test_kernel_vs_ref.cpp (measured there)

Scene big_scene() {
    Scene s;
    s.image.width = 1600;
    s.image.height = 1400;
    s.camera.eye = glm::vec3(0.5f, 1.0f, 4.0f);
    Light l;
    l.position = glm::vec4(1, 2, 3, 0);
    s.lights = {l};
    s.objects = {test::object(make_sphere(1.0f, 48, 24), test::shiny({0.8f, 0.4f, 0.2f})),
                 test::object(make_plane(6, 6, 8, 8), Material{}, glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)))};
    return s;
}

// Stacked screen-filling quads: far more (tile, piece) pairs than a new renderer's first
// guess, so that the first attempt at every view overflows and is drawn again.
Scene overflowing_scene(float r, float g, float b) {
    Scene s;
    s.image.width = 320;
    s.image.height = 240;
    s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
    Light l;
    l.position = glm::vec4(0.3f, 0.5f, 1.0f, 0.0f);
    s.lights = {l};
    Mesh m;
    for (int k = 0; k < 40; ++k) {
        float z = -0.05f * float(k), y = 0.02f * float(k);
        uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {glm::vec3(-4, -3 + y, z), glm::vec3(4, -3, z), glm::vec3(4, 3, z), glm::vec3(-4, 3 - y, z)});
        for (int i = 0; i < 4; ++i) m.normals.emplace_back(0.0f, 0.2f * float(k % 3), 1.0f);
        m.triangles.emplace_back(base, base + 1, base + 2);
        m.triangles.emplace_back(base, base + 2, base + 3);
    }
    s.objects = {test::object(m, test::shiny({r, g, b}))};
    return s;
}

std::vector<View> views_of(const Scene& s, int n) {
    std::vector<View> v;
    for (int i = 0; i < n; ++i) {
        Camera c = s.camera;
        c.eye.x += 0.1f * float(i);
        v.push_back(View{c, {}});
    }
    return v;
}

}  // namespace

TEST_CASE("render_async: a future dropped without get() is safe and the renderer goes on", "[cl][async]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = big_scene();
    cl->upload(s);
    std::vector<View> views = views_of(s, 3);
    std::vector<Frame> expect = cl->render_batch(views);
    // Dropped at once, while the device is still rendering into the batch's memory.
    { auto dropped = cl->render_async(views); }
    { auto dropped = cl->render_async(views); }
    // Later work is unaffected (and garbage written into freed memory would show up in
    // these big allocations or crash).
    std::vector<Frame> again = cl->render_batch(views);
    for (size_t i = 0; i < views.size(); ++i) CHECK(test::identical(again[i], expect[i]));
    // Dropped again, then the renderer is destroyed with the batch outstanding.
    { auto dropped = cl->render_async(views); }
    cl.reset();
}

TEST_CASE("render_async: the future outlives the renderer", "[cl][async]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = big_scene();
    cl->upload(s);
    std::vector<View> views = views_of(s, 2);
    std::vector<Frame> expect = cl->render_batch(views);
    auto pending = cl->render_async(views);
    cl.reset();  // finishes the batch
    // Reuse the freed renderer's memory (every small size class, filled with garbage):
    // a future that still reached into it would now read nonsense or crash.
    std::vector<std::unique_ptr<unsigned char[]>> scribble;
    for (size_t n = 16; n <= 16384; n += 16) {
        scribble.emplace_back(new unsigned char[n]);
        std::memset(scribble.back().get(), 0xA5, n);
    }
    std::vector<Frame> frames = pending.get();
    REQUIRE(frames.size() == views.size());
    for (size_t i = 0; i < views.size(); ++i) CHECK(test::identical(frames[i], expect[i]));
}

TEST_CASE("render_async: upload() before get() does not redraw overflowed views with the new scene", "[cl][async]") {
    Scene red = overflowing_scene(0.9f, 0.1f, 0.1f), blue = overflowing_scene(0.1f, 0.2f, 0.9f);
    // Another mesh: other geometry, another triangle count.
    blue.objects[0].mesh = test::mesh(make_sphere(1.5f, 8, 6));
    auto ref = open_renderer("reference");
    ref->upload(red);
    std::vector<View> views = views_of(red, 3);
    std::vector<Frame> expect = ref->render_batch(views);
    for (bool same_meshes : {false, true}) {
        INFO((same_meshes ? "new materials only" : "new geometry"));
        auto cl = test::cl_renderer();  // new: its first guess of the pair list is too small
        REQUIRE_CL(cl);
        cl->upload(red);
        auto pending = cl->render_async(views);
        Scene next = same_meshes ? red : blue;
        if (same_meshes) next.objects[0].material = test::shiny({0.1f, 0.9f, 0.1f});
        cl->upload(next);
        std::vector<Frame> frames = pending.get();
        REQUIRE(frames.size() == views.size());
        for (size_t i = 0; i < views.size(); ++i) {
            test::Diff d = test::compare(frames[i], expect[i], kColourTolerance);
            INFO("view " << i << ": " << d.describe());
            CHECK(d.ok());
        }
        // And the new scene is what renders next.
        auto ref_next = open_renderer("reference");
        ref_next->upload(next);
        test::Diff d = test::compare(cl->render(), ref_next->render(), kColourTolerance);
        INFO("after: " << d.describe());
        CHECK(d.ok());
    }
}
