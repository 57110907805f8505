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
#include "scenes.hpp"

using namespace clshade;

namespace {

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
    Scene s = test::big_scene();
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
    Scene s = test::big_scene();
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
    Scene red = test::overflowing_scene(0.9f, 0.1f, 0.1f), blue = test::overflowing_scene(0.1f, 0.2f, 0.9f);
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
            test::Diff d = test::compare(frames[i], expect[i], test::kColourTolerance);
            INFO("view " << i << ": " << d.describe());
            CHECK(d.ok());
        }
        // And the new scene is what renders next.
        auto ref_next = open_renderer("reference");
        ref_next->upload(next);
        test::Diff d = test::compare(cl->render(), ref_next->render(), test::kColourTolerance);
        INFO("after: " << d.describe());
        CHECK(d.ok());
    }
}
