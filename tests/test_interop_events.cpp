// test_interop_events.cpp [cl]: renders chained to the caller's OpenCL work by events
// (clshade/interop.hpp). render_to_device fills every output's device target with the
// host frame's bits and returns before the device is done; it starts only once the
// caller's events completed; the caller's kernel that waits for `done` sees the final
// image, also when the first attempt outgrew the buffers and was drawn again, also with
// the caller's kernel on the renderer's own queue; bad requests are refused up front.
// (A failed wait event is not tested: PoCL 3.1 aborts or hangs when a failed event
// travels through a chain of commands, whoever's they are.) (test_interop_geometry.cpp:
// geometry from the caller's device buffers.)
#include <chrono>
#include <thread>

#include "interop_caller.hpp"
#include "scenes.hpp"

using namespace clshade;
using namespace test::interop;

namespace {

cl_int status(cl_event e) {
    cl_int s = 0;
    REQUIRE(clGetEventInfo(e, CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof s, &s, nullptr) == CL_SUCCESS);
    return s;
}

std::vector<float> xyz(const std::vector<cl_float4>& v) {
    std::vector<float> out;
    for (const cl_float4& p : v) {
        CHECK(p.s[3] == 0.0f);
        out.insert(out.end(), {p.s[0], p.s[1], p.s[2]});
    }
    return out;
}

// The scene on the tests' shared renderer, with 8-bit colour too.
Frame render_8bit(const Scene& s) {
    RenderOptions o;
    o.outputs.colour8 = true;
    auto r = test::cl_renderer(o);
    r->upload(s);
    return r->render();
}

std::vector<unsigned char> inverted(std::vector<unsigned char> v) {
    for (unsigned char& c : v) c = 255 - c;
    return v;
}

}  // namespace

TEST_CASE("render_to_device fills every output's target with the host frame's bits", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    for (int samples : {1, 4}) {
        INFO(samples << " samples");
        Scene s = test::tricky_scene();
        s.image.samples = samples;
        RenderOptions all;
        all.outputs = Outputs::all();
        auto r = open_renderer(caller.context, caller.device, caller.queue, all);
        r->upload(s);
        const Frame expect = r->render();
        const size_t n = size_t(s.image.width) * s.image.height;
        DeviceTargets t;
        t.colour8 = caller.buffer(n * 4), t.colour = caller.buffer(n * 16), t.depth = caller.buffer(n * 4);
        t.triangle = caller.buffer(n * 4), t.object = caller.buffer(n * 4), t.eye_distance = caller.buffer(n * 4);
        t.normal_eye = caller.buffer(n * 16), t.normal_world = caller.buffer(n * 16);
        t.barycentric = caller.buffer(n * 16), t.coverage = caller.buffer(n * 4);
        t.sample_triangle = caller.buffer(n * samples * 4);
        DeviceRender dr = render_to_device(*r, {View{s.camera, {}}}, {t});
        REQUIRE(clWaitForEvents(1, &dr.done) == CL_SUCCESS);
        const Frame counters = dr.frames.get().at(0);
        CHECK(counters.stats.pixels_covered == expect.stats.pixels_covered);
        CHECK(counters.colour.pixels.empty());  // the outputs went to the targets
        CHECK(caller.read<unsigned char>(t.colour8, n * 4) == expect.colour8.pixels);
        CHECK(caller.read<float>(t.colour, n * 4) == expect.colour.pixels);
        CHECK(caller.read<float>(t.depth, n) == expect.depth.pixels);
        CHECK(caller.read<uint32_t>(t.triangle, n) == expect.triangle);
        CHECK(caller.read<uint32_t>(t.object, n) == expect.object);
        CHECK(caller.read<float>(t.eye_distance, n) == expect.eye_distance.pixels);
        CHECK(xyz(caller.read<cl_float4>(t.normal_eye, n)) == expect.normal_eye.pixels);
        CHECK(xyz(caller.read<cl_float4>(t.normal_world, n)) == expect.normal_world.pixels);
        CHECK(xyz(caller.read<cl_float4>(t.barycentric, n)) == expect.barycentric.pixels);
        CHECK(caller.read<float>(t.coverage, n) == expect.coverage.pixels);
        CHECK(caller.read<uint32_t>(t.sample_triangle, n * samples) == expect.sample_triangle);
    }
}

TEST_CASE("render_to_device waits for the caller's events and chains the caller's kernel", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    // The renderer on a queue of its own and on the caller's queue: there the caller's
    // kernel that waits for `done` sits on the very queue the render is on.
    for (bool same_queue : {false, true}) {
        INFO((same_queue ? "the caller's queue" : "another queue of the caller's context"));
        // A scene whose first attempt outgrows a new renderer's buffers: `done` must
        // wait for the redraw.
        Scene s = test::overflowing_scene(0.9f, 0.3f, 0.1f);
        const Frame expect = render_8bit(s);
        cl_int err;
        cl_command_queue own = clCreateCommandQueue(caller.context, caller.device, 0, &err);
        REQUIRE(err == CL_SUCCESS);
        auto r = open_renderer(caller.context, caller.device, same_queue ? caller.queue : own);
        clReleaseCommandQueue(own);  // the renderer retains it
        r->upload(s);
        const size_t n = size_t(s.image.width) * s.image.height;
        DeviceTargets t;
        t.colour8 = caller.buffer(n * 4);
        cl_mem out = caller.buffer(n * 4);
        cl_event gate = clCreateUserEvent(caller.context, &err);
        REQUIRE(err == CL_SUCCESS);
        DeviceRender dr = render_to_device(*r, {View{s.camera, {}}}, {t}, {gate});
        cl_event inverted_done = caller.invert(caller.queue, t.colour8, out, n, dr.done);
        REQUIRE(clFlush(caller.queue) == CL_SUCCESS);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        CHECK(status(dr.done) > CL_COMPLETE);  // not started: the gate is closed
        CHECK(status(inverted_done) > CL_COMPLETE);
        REQUIRE(clSetUserEventStatus(gate, CL_COMPLETE) == CL_SUCCESS);
        REQUIRE(clWaitForEvents(1, &inverted_done) == CL_SUCCESS);
        CHECK(status(dr.done) == CL_COMPLETE);
        CHECK(caller.read<unsigned char>(out, n * 4) == inverted(expect.colour8.pixels));
        CHECK(dr.frames.get().at(0).stats.pixels_covered == expect.stats.pixels_covered);
        // The renderer's own later work waits for it too, and is right.
        CHECK(test::identical(r->render(), expect));
        clReleaseEvent(inverted_done);
        clReleaseEvent(gate);
    }
}

TEST_CASE("render_async with a wait list gives back the event and the same frames", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    Scene s = test::overflowing_scene(0.2f, 0.6f, 0.9f);
    r->upload(s);
    std::vector<View> views;
    for (int i = 0; i < 3; ++i) views.push_back(View{s.camera, {}}), views.back().camera.eye.x += 0.2f * float(i);
    cl_int err;
    cl_event gate = clCreateUserEvent(caller.context, &err);
    DeviceRender dr = render_async(*r, views, {gate});
    auto later = r->render_async(views);  // a plain batch, queued behind the gated one
    REQUIRE(clSetUserEventStatus(gate, CL_COMPLETE) == CL_SUCCESS);
    std::vector<Frame> frames = dr.frames.get();
    CHECK(status(dr.done) == CL_COMPLETE);
    std::vector<Frame> after = later.get();
    std::vector<Frame> expect = r->render_batch(views);
    REQUIRE(frames.size() == 3);
    REQUIRE(after.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        CHECK(test::identical(frames[i], expect[i]));
        CHECK(test::identical(after[i], expect[i]));
    }
    clReleaseEvent(gate);
}

TEST_CASE("chained renders refuse bad requests before enqueuing anything", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    Scene s = test::tricky_scene();
    CHECK_THROWS_WITH(render_to_device(*r, {View{s.camera, {}}}, {DeviceTargets{}}),
                      "render: no scene uploaded; call upload(scene) first");
    r->upload(s);
    const size_t n = size_t(s.image.width) * s.image.height;
    DeviceTargets t;
    t.normal_eye = caller.buffer(n * 12);  // float3 packed: too small, float4 it is
    CHECK_THROWS_WITH(render_to_device(*r, {View{s.camera, {}}}, {t}),
                      "render_to_device: the normal_eye buffer of view 0 has " + std::to_string(n * 12) +
                          " bytes; it needs " + std::to_string(n * 16));
    CHECK_THROWS_WITH(render_to_device(*r, {View{s.camera, {}}}, {}), "render_to_device: 0 targets for 1 views");
    CHECK_THROWS_WITH(render_async(*r, {View{s.camera, {}}}, {nullptr}), "render_async: wait_for[0] is null");
    auto other = open_renderer("cpu");  // a context of its own
    other->upload(s);
    DeviceTargets foreign;
    foreign.colour8 = caller.buffer(n * 4);
    CHECK_THROWS_WITH(render_to_device(*other, {View{s.camera, {}}}, {foreign}),
                      "render_to_device: the colour8 buffer of view 0 belongs to another OpenCL context than the "
                      "renderer's");
    auto ref = open_renderer("reference");
    ref->upload(s);
    CHECK_THROWS_WITH(render_async(*ref, {View{s.camera, {}}}, {}),
                      "render_async: reference (C++) has no OpenCL device");
    cl_int err;
    cl_command_queue ooo =
        clCreateCommandQueue(caller.context, caller.device, CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE, &err);
    if (err == CL_SUCCESS) {
        CHECK_THROWS_WITH(open_renderer(caller.context, caller.device, ooo),
                          "open_renderer: the queue executes out of order; clshade needs an in-order queue");
        clReleaseCommandQueue(ooo);
    }
}

TEST_CASE("a renderer destroyed with a chained render outstanding finishes it first", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    Scene s = test::overflowing_scene(0.5f, 0.5f, 0.1f);
    const Frame expect = render_8bit(s);
    DeviceRender dr;
    const size_t n = size_t(s.image.width) * s.image.height;
    DeviceTargets t;
    t.colour8 = caller.buffer(n * 4);
    {
        auto r = open_renderer(caller.context, caller.device, caller.queue);
        r->upload(s);
        dr = render_to_device(*r, {View{s.camera, {}}}, {t});
    }
    CHECK(status(dr.done) == CL_COMPLETE);
    CHECK(dr.frames.get().size() == 1);
    CHECK(caller.read<unsigned char>(t.colour8, n * 4) == expect.colour8.pixels);
}

TEST_CASE("a chained render that cannot be enqueued throws at once and leaves the renderer working", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller, stranger;  // two contexts
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    Scene s = test::overflowing_scene(0.3f, 0.8f, 0.4f);
    r->upload(s);
    const Frame expect = render_8bit(s);
    const size_t n = size_t(s.image.width) * s.image.height;
    DeviceTargets t;
    t.colour8 = caller.buffer(n * 4);
    cl_int err;
    // A batch still waiting for the caller (its gate closed): what is enqueued after it
    // waits for it on the device.
    cl_event gate = clCreateUserEvent(caller.context, &err);
    DeviceRender first = render_to_device(*r, {View{s.camera, {}}}, {t}, {gate});
    // An event of another context cannot be waited for: the call throws, without waiting
    // for the first batch or for its own events.
    cl_event foreign = clCreateUserEvent(stranger.context, &err);
    CHECK_THROWS_AS(render_to_device(*r, {View{s.camera, {}}}, {t}, {foreign}), DeviceError);
    REQUIRE(clSetUserEventStatus(gate, CL_COMPLETE) == CL_SUCCESS);
    CHECK(first.frames.get().at(0).stats.pixels_covered == expect.stats.pixels_covered);
    CHECK(status(first.done) == CL_COMPLETE);
    CHECK(caller.read<unsigned char>(t.colour8, n * 4) == expect.colour8.pixels);
    CHECK(test::identical(r->render(), expect));  // the failed batch does not hold later work
    clSetUserEventStatus(foreign, CL_COMPLETE);
    clReleaseEvent(foreign);
    clReleaseEvent(gate);
}

TEST_CASE("targets released by the caller right after the call stay valid until done", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    Scene s = test::overflowing_scene(0.7f, 0.2f, 0.6f);  // drawn twice: the redraw writes them again
    r->upload(s);
    const size_t n = size_t(s.image.width) * s.image.height;
    cl_int err;
    DeviceTargets t;
    t.colour8 = clCreateBuffer(caller.context, CL_MEM_READ_WRITE, n * 4, nullptr, &err);
    t.depth = clCreateBuffer(caller.context, CL_MEM_READ_WRITE, n * 4, nullptr, &err);
    DeviceRender dr = render_to_device(*r, {View{s.camera, {}}}, {t});
    clReleaseMemObject(t.colour8);  // the caller's only references
    clReleaseMemObject(t.depth);
    CHECK(dr.frames.get().at(0).stats.pixels_covered > 0);
    CHECK(status(dr.done) == CL_COMPLETE);
}
