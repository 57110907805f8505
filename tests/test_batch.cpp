// test_batch.cpp [cl]: many views of one upload: a batch equals one-at-a-time renders,
// per-view object transforms, bad transform lists, and views whose bins outgrow the
// first guess of the buffers (drawn again, nothing lost).
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

std::vector<View> orbit(const Scene& s, int n, bool move_objects) {
    std::vector<View> views;
    for (int i = 0; i < n; ++i) {
        View v;
        float a = 6.2831853f * float(i) / float(n);
        v.camera = s.camera;
        v.camera.eye = glm::vec3(5.0f * std::sin(a), 1.5f, 5.0f * std::cos(a));
        if (move_objects) {
            v.world_from_object = {glm::rotate(glm::mat4(1.0f), a, glm::vec3(1, 0, 0)),
                                   glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, 0.3f * float(i), 0))};
        }
        views.push_back(v);
    }
    return views;
}

}  // namespace

TEST_CASE("a batch of views equals rendering them one at a time", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = test::two_objects();
    cl->upload(s);
    for (bool move : {false, true}) {
        std::vector<View> views = orbit(s, 6, move);
        std::vector<Frame> batch = cl->render_batch(views);
        REQUIRE(batch.size() == views.size());
        for (size_t i = 0; i < views.size(); ++i) {
            INFO("view " << i << (move ? " with its own transforms" : ""));
            Frame one;
            if (move) {
                one = cl->render_batch({views[i]}).front();
            } else {
                one = cl->render(views[i].camera);
            }
            CHECK(test::identical(batch[i], one));
            CHECK(batch[i].stats.pixels_covered > 0);
        }
        // The views differ from each other (the camera or the objects really moved).
        CHECK_FALSE(test::identical(batch[0], batch[1]));
    }
}

TEST_CASE("per-view transforms pose the objects as the scene's transforms would", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = test::two_objects();
    View v;
    v.camera = s.camera;
    v.world_from_object = {glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0, 1, 0)), glm::mat4(1.0f)};
    Scene posed = s;
    posed.objects[0].world_from_object = v.world_from_object[0];
    posed.objects[1].world_from_object = v.world_from_object[1];
    cl->upload(posed);
    Frame expect = cl->render();
    cl->upload(s);
    CHECK(test::identical(cl->render_batch({v}).front(), expect));
    auto ref = open_renderer("reference");
    ref->upload(s);
    test::Diff d = test::compare(ref->render_batch({v}).front(), expect, 2.0f / 255.0f);
    INFO(d.describe());
    CHECK(d.owner_mismatch == 0);
    CHECK(d.colour_over == 0);
    // A list of the wrong length, or with NaN, is bad input.
    v.world_from_object.pop_back();
    CHECK_THROWS_AS(cl->render_batch({v}), InputError);
    v.world_from_object = {glm::mat4(NAN), glm::mat4(1.0f)};
    CHECK_THROWS_AS(cl->render_batch({v}), InputError);
}

TEST_CASE("views whose bins outgrow the first guess are drawn again, nothing lost", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    // Two triangles over the whole 640x480 picture: 2 x 1200 tile entries, more than
    // the first guess of 4 per triangle plus one per tile.
    Scene s;
    s.image.width = 640;
    s.image.height = 480;
    s.camera.eye = glm::vec3(0, 3, 0.001f);
    s.camera.target = glm::vec3(0, 0, 0);
    Light l;
    l.position = glm::vec4(0, 1, 0, 0);
    s.lights = {l};
    s.objects = {test::object(make_plane(40, 40, 1, 1))};
    cl->upload(s);
    auto ref = open_renderer("reference");
    ref->upload(s);
    std::vector<Frame> frames = cl->render_batch({View{s.camera, {}}, View{s.camera, {}}});
    Frame expect = ref->render();
    for (const Frame& f : frames) {
        test::Diff d = test::compare(f, expect, 2.0f / 255.0f);
        INFO(d.describe());
        CHECK(d.owner_mismatch == 0);
        CHECK(f.stats.pixels_covered == size_t(640) * 480);
    }
    // Only the second view of a batch (the second slot) outgrowing them, then only the
    // first: each view's own need decides.
    Camera far = s.camera;
    far.eye = glm::vec3(0, 300, 0.1f);
    for (bool second : {true, false}) {
        INFO((second ? "the second view" : "the first view") << " outgrows the buffers");
        auto fresh = test::cl_renderer();
        fresh->upload(s);
        std::vector<View> views = {View{far, {}}, View{far, {}}};
        views[second ? 1 : 0].camera = s.camera;
        std::vector<Frame> got = fresh->render_batch(views);
        const Frame& big = got[second ? 1 : 0];
        test::Diff d = test::compare(big, expect, 2.0f / 255.0f);
        INFO(d.describe());
        CHECK(d.owner_mismatch == 0);
        CHECK(big.stats.tile_pairs == frames[0].stats.tile_pairs);
        CHECK(test::identical(got[second ? 0 : 1], fresh->render(far)));
    }
}

TEST_CASE("distinct renderers render concurrently on distinct threads", "[cl][batch]") {
    auto probe = test::cl_renderer();
    REQUIRE_CL(probe);
    Scene a = test::two_objects(), b = test::two_objects();
    b.shading = Shading::Flat;
    b.camera.eye = glm::vec3(2, 3, 4);
    // Expected: one after the other on one renderer. The scenes share their meshes.
    b.objects = a.objects;
    probe->upload(a);
    Frame expect_a = probe->render();
    probe->upload(b);
    Frame expect_b = probe->render();
    std::vector<Frame> got_a, got_b;
    auto work = [](const Scene& s, std::vector<Frame>& out) {
        auto r = open_renderer("cpu");
        r->upload(s);
        for (int i = 0; i < 5; ++i) out.push_back(r->render());
    };
    std::thread ta(work, std::cref(a), std::ref(got_a)), tb(work, std::cref(b), std::ref(got_b));
    ta.join();
    tb.join();
    for (const Frame& f : got_a) CHECK(test::identical(f, expect_a));
    for (const Frame& f : got_b) CHECK(test::identical(f, expect_b));
}

TEST_CASE("uploading the same meshes again changes materials and lights without the geometry", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = test::two_objects();
    cl->upload(s);
    Frame first = cl->render();
    // New materials and lights on the same meshes: the picture follows them.
    Scene changed = s;
    changed.objects[0].material.diffuse = glm::vec4(0.1f, 0.9f, 0.2f, 1.0f);
    changed.lights[0].diffuse = glm::vec4(0.5f, 0.5f, 1.0f, 1.0f);
    cl->upload(changed);
    Frame second = cl->render();
    auto fresh = test::cl_renderer();
    fresh->upload(changed);
    CHECK(test::identical(second, fresh->render()));
    CHECK_FALSE(test::identical(second, first));
    CHECK(second.triangle == first.triangle);
}

TEST_CASE("render_async returns at once and gives the batch's frames", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = test::two_objects();
    cl->upload(s);
    std::vector<View> views = orbit(s, 5, true);
    std::vector<Frame> expect = cl->render_batch(views);
    auto future = cl->render_async(views);
    std::vector<Frame> got = future.get();
    REQUIRE(got.size() == expect.size());
    for (size_t i = 0; i < got.size(); ++i) CHECK(test::identical(got[i], expect[i]));
    auto ref = open_renderer("reference");
    ref->upload(s);
    CHECK(ref->render_async({views[0]}).get().size() == 1);
}

TEST_CASE("several render_async batches may be outstanding at once", "[cl][batch]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    Scene s = test::two_objects();
    cl->upload(s);
    std::vector<View> first = orbit(s, 4, false), second = orbit(s, 3, true);
    std::vector<Frame> expect_first = cl->render_batch(first), expect_second = cl->render_batch(second);
    auto a = cl->render_async(first);
    auto b = cl->render_async(second);  // enqueued behind the first
    std::vector<Frame> got_b = b.get(), got_a = a.get();
    for (size_t i = 0; i < first.size(); ++i) CHECK(test::identical(got_a[i], expect_first[i]));
    for (size_t i = 0; i < second.size(); ++i) CHECK(test::identical(got_b[i], expect_second[i]));
}
