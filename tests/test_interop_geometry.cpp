// test_interop_geometry.cpp [cl]: geometry from the caller's device buffers
// (set_device_geometry in clshade/interop.hpp) renders as if uploaded, after the caller's
// kernel that writes it, and a batch of several views keeps its place in the caller's
// queue. (test_interop_events.cpp: renders chained to the caller's work by events.)
#include <chrono>
#include <cmath>
#include <thread>

#include "interop_caller.hpp"
#include "scenes.hpp"

using namespace clshade;
using namespace test::interop;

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
