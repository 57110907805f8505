// test_interop.cpp [cl]: renders chained to the caller's OpenCL work by events
// (clshade/interop.hpp). render_to_device fills every output's device target with the
// host frame's bits and returns before the device is done; it starts only once the
// caller's events completed; the caller's kernel that waits for `done` sees the final
// image, also when the first attempt outgrew the buffers and was drawn again, also with
// the caller's kernel on the renderer's own queue; bad requests are refused up front.
// (A failed wait event is not tested: PoCL 3.1 aborts or hangs when a failed event
// travels through a chain of commands, whoever's they are.)
#include <chrono>
#include <cmath>
#include <thread>

#include "helpers.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

// The caller's OpenCL objects, a program of its own and buffers it owns.
struct Caller : test::CallerOpenCL {
    cl_program program = nullptr;
    std::vector<cl_mem> buffers;
    Caller() {
        // The caller's work after a render (inverting an RGBA8 image) and before one
        // (writing vertex positions).
        const char* src =
            "__kernel void invert(__global const uchar4* in, __global uchar4* out) {\n"
            "    size_t i = get_global_id(0);\n"
            "    out[i] = (uchar4)(255) - in[i];\n"
            "}\n"
            "__kernel void copy4(__global const float4* in, __global float4* out) {\n"
            "    out[get_global_id(0)] = in[get_global_id(0)];\n"
            "}\n";
        cl_int err;
        program = clCreateProgramWithSource(context, 1, &src, nullptr, &err);
        REQUIRE(err == CL_SUCCESS);
        REQUIRE(clBuildProgram(program, 1, &device, "", nullptr, nullptr) == CL_SUCCESS);
    }
    ~Caller() {
        for (cl_mem m : buffers) clReleaseMemObject(m);
        clReleaseProgram(program);
    }
    cl_mem buffer(size_t bytes) {
        cl_int err;
        cl_mem m = clCreateBuffer(context, CL_MEM_READ_WRITE, bytes, nullptr, &err);
        REQUIRE(err == CL_SUCCESS);
        std::vector<unsigned char> junk(bytes, 0xA5);  // what a target holds before
        REQUIRE(clEnqueueWriteBuffer(queue, m, CL_TRUE, 0, bytes, junk.data(), 0, nullptr, nullptr) == CL_SUCCESS);
        buffers.push_back(m);
        return m;
    }
    template <typename T>
    std::vector<T> read(cl_mem m, size_t count) {
        std::vector<T> out(count);
        REQUIRE(clEnqueueReadBuffer(queue, m, CL_TRUE, 0, count * sizeof(T), out.data(), 0, nullptr, nullptr) ==
                CL_SUCCESS);
        return out;
    }
    // invert(in) -> out on `q`, after `after`; returns the kernel's event.
    cl_event invert(cl_command_queue q, cl_mem in, cl_mem out, size_t pixels, cl_event after) {
        cl_int err;
        cl_kernel k = clCreateKernel(program, "invert", &err);
        REQUIRE(err == CL_SUCCESS);
        clSetKernelArg(k, 0, sizeof in, &in);
        clSetKernelArg(k, 1, sizeof out, &out);
        cl_event ev = nullptr;
        REQUIRE(clEnqueueNDRangeKernel(q, k, 1, nullptr, &pixels, nullptr, after ? 1 : 0, after ? &after : nullptr,
                                       &ev) == CL_SUCCESS);
        clReleaseKernel(k);
        return ev;
    }
};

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

namespace {

// Vertex positions and normals as the caller's float4 buffers hold them.
std::vector<cl_float4> float4s(const std::vector<glm::vec3>& v) {
    std::vector<cl_float4> out;
    for (const glm::vec3& p : v) out.push_back(cl_float4{{p.x, p.y, p.z, 1.0f}});
    return out;
}

}  // namespace

TEST_CASE("geometry from the caller's device buffers renders as if uploaded", "[cl][interop]") {
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    Scene s = test::tricky_scene();
    REQUIRE(s.objects.size() >= 2);
    const size_t moving = s.objects.size() - 1;  // not the first: its vertices start past 0
    const Mesh& mesh = *s.objects[moving].mesh;
    // The step of a simulation: every vertex moved, the normals turned.
    Mesh moved = mesh;
    for (size_t i = 0; i < moved.positions.size(); ++i) {
        glm::vec3& p = moved.positions[i];
        p += glm::vec3(0.25f, 0.1f * std::sin(p.x * 3.0f), 0.0f);
        moved.normals[i] = glm::normalize(moved.normals[i] + glm::vec3(0.3f, 0.0f, 0.0f));
    }
    auto render_with = [&](const Mesh& m, bool normals_too) {
        Scene e = s;
        Mesh with = mesh;
        with.positions = m.positions;
        if (normals_too) with.normals = m.normals;
        e.objects[moving].mesh = std::make_shared<Mesh>(with);
        auto r = test::cl_renderer();
        r->upload(e);
        return r->render();
    };
    const size_t n = mesh.positions.size();
    cl_mem staging = caller.buffer(n * 16), positions = caller.buffer(n * 16), normals = caller.buffer(n * 16);
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    r->upload(s);
    const Frame uploaded = r->render();
    for (bool normals_too : {false, true}) {
        INFO((normals_too ? "positions and normals" : "positions"));
        REQUIRE(clEnqueueWriteBuffer(caller.queue, staging, CL_TRUE, 0, n * 16, float4s(moved.positions).data(), 0,
                                     nullptr, nullptr) == CL_SUCCESS);
        REQUIRE(clEnqueueWriteBuffer(caller.queue, normals, CL_TRUE, 0, n * 16, float4s(moved.normals).data(), 0,
                                     nullptr, nullptr) == CL_SUCCESS);
        // The caller's kernel writes the positions; the render waits for it.
        cl_int err;
        cl_command_queue other = clCreateCommandQueue(caller.context, caller.device, 0, &err);
        REQUIRE(err == CL_SUCCESS);
        cl_kernel copy = clCreateKernel(caller.program, "copy4", &err);
        REQUIRE(err == CL_SUCCESS);
        clSetKernelArg(copy, 0, sizeof staging, &staging);
        clSetKernelArg(copy, 1, sizeof positions, &positions);
        cl_event wrote;
        REQUIRE(clEnqueueNDRangeKernel(other, copy, 1, nullptr, &n, nullptr, 0, nullptr, &wrote) == CL_SUCCESS);
        clFlush(other);
        set_device_geometry(*r, moving, DeviceGeometry{positions, normals_too ? normals : nullptr});
        DeviceRender dr = render_async(*r, {View{s.camera, {}}}, {wrote});
        const Frame got = dr.frames.get().at(0);
        CHECK(test::identical(got, render_with(moved, normals_too)));
        CHECK_FALSE(test::identical(got, uploaded));
        // The plain entry points read it too.
        CHECK(test::identical(r->render(), got));
        clReleaseEvent(wrote);
        clReleaseKernel(copy);
        clReleaseCommandQueue(other);
    }
    set_device_geometry(*r, moving, DeviceGeometry{});  // the uploaded geometry again
    CHECK(test::identical(r->render(), uploaded));
    set_device_geometry(*r, moving, DeviceGeometry{positions, nullptr});
    r->upload(s);  // ends the binding
    CHECK(test::identical(r->render(), uploaded));

    SECTION("refused") {
        cl_mem small = caller.buffer(n * 12);
        CHECK_THROWS_WITH(set_device_geometry(*r, moving, DeviceGeometry{small, nullptr}),
                          "set_device_geometry: object " + std::to_string(moving) + "'s positions buffer has " +
                              std::to_string(n * 12) + " bytes; its " + std::to_string(n) + " vertices need " +
                              std::to_string(n * 16) + " (a float4 each)");
        CHECK_THROWS_WITH(set_device_geometry(*r, moving, DeviceGeometry{positions, small}),
                          "set_device_geometry: object " + std::to_string(moving) + "'s normals buffer has " +
                              std::to_string(n * 12) + " bytes; its " + std::to_string(n) + " vertices need " +
                              std::to_string(n * 16) + " (a float4 each)");
        CHECK_THROWS_WITH(set_device_geometry(*r, 0, DeviceGeometry{nullptr, normals}),
                          "set_device_geometry: normals without positions");
        CHECK_THROWS_WITH(set_device_geometry(*r, s.objects.size(), DeviceGeometry{positions, nullptr}),
                          "set_device_geometry: object " + std::to_string(s.objects.size()) + " of a scene with " +
                              std::to_string(s.objects.size()) + " objects");
        auto other = open_renderer("cpu");
        other->upload(s);
        CHECK_THROWS_WITH(set_device_geometry(*other, moving, DeviceGeometry{positions, nullptr}),
                          "set_device_geometry: object " + std::to_string(moving) +
                              "'s positions buffer belongs to another OpenCL context than "
                              "the renderer's");
        auto fresh = open_renderer(caller.context, caller.device, caller.queue);
        CHECK_THROWS_WITH(set_device_geometry(*fresh, 0, DeviceGeometry{positions, nullptr}),
                          "set_device_geometry: render: no scene uploaded; call upload(scene) first");
        auto ref = open_renderer("reference");
        CHECK_THROWS_WITH(set_device_geometry(*ref, 0, DeviceGeometry{positions, nullptr}),
                          "set_device_geometry: reference (C++) has no OpenCL device");
    }
}

TEST_CASE("a batch keeps its place in the caller's queue with two views in flight", "[cl][interop]") {
    // A batch of several views runs on the caller's queue and a second one of the
    // renderer's: still, every view sees what the caller's queue did before the batch
    // (here: device geometry it writes), and nothing the caller enqueues after it.
    REQUIRE_CL(test::cl_renderer());
    Caller caller;
    Scene s = test::tricky_scene();
    const size_t moving = s.objects.size() - 1;
    const Mesh& mesh = *s.objects[moving].mesh;
    const size_t n = mesh.positions.size();
    std::vector<glm::vec3> moved = mesh.positions, after = mesh.positions;
    for (size_t i = 0; i < n; ++i) moved[i] += glm::vec3(0.3f, 0.0f, 0.0f), after[i] -= glm::vec3(0.4f, 0.2f, 0.0f);
    std::vector<View> views;
    for (int i = 0; i < 6; ++i) {
        View v{s.camera, {}};
        v.camera.eye += glm::vec3(0.2f * float(i), 0.0f, 0.0f);
        views.push_back(v);
    }
    Scene e = s;
    Mesh with = mesh;
    with.positions = moved;
    e.objects[moving].mesh = std::make_shared<Mesh>(with);
    auto plain = test::cl_renderer();
    plain->upload(e);
    const std::vector<Frame> expect = plain->render_batch(views);

    cl_mem positions = caller.buffer(n * 16);
    auto r = open_renderer(caller.context, caller.device, caller.queue);
    r->upload(s);
    set_device_geometry(*r, moving, DeviceGeometry{positions, nullptr});
    // The caller's queue waits for `gate`, then writes the moved positions; the batch,
    // then the caller's next write, are behind it.
    cl_int err;
    cl_event gate = clCreateUserEvent(caller.context, &err);
    REQUIRE(clEnqueueBarrierWithWaitList(caller.queue, 1, &gate, nullptr) == CL_SUCCESS);
    const std::vector<cl_float4> first = float4s(moved), next = float4s(after);
    REQUIRE(clEnqueueWriteBuffer(caller.queue, positions, CL_FALSE, 0, n * 16, first.data(), 0, nullptr, nullptr) ==
            CL_SUCCESS);
    auto frames = r->render_async(views);
    REQUIRE(clEnqueueWriteBuffer(caller.queue, positions, CL_FALSE, 0, n * 16, next.data(), 0, nullptr, nullptr) ==
            CL_SUCCESS);
    clFlush(caller.queue);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // what does not wait would run now
    REQUIRE(clSetUserEventStatus(gate, CL_COMPLETE) == CL_SUCCESS);
    const std::vector<Frame> got = frames.get();
    REQUIRE(got.size() == views.size());
    for (size_t i = 0; i < views.size(); ++i) {
        INFO("view " << i);
        CHECK(test::identical(got[i], expect[i]));
    }
    REQUIRE(clFinish(caller.queue) == CL_SUCCESS);
    clReleaseEvent(gate);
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
