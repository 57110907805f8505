// interop_events.cpp: a simulation on the device, rendered each step, chained by events
// with no host wait between the steps (clshade/interop.hpp).
//
// On the caller's own context and queue, each of N steps is:
//   1. the caller's kernel `wave` moves the vertices of a plane (a ripple, with normals),
//   2. clshade renders the plane from those device buffers into a device target
//      (render_to_device, waiting for the step's event),
//   3. the caller's kernel `brightness` sums the frame's 8-bit luminance on the device
//      (waiting for the render's `done`).
// The host only enqueues; it waits once, at the end, reads the sums and writes the last
// frame. Usage: clshade_interop_example [STEPS] [OUT.png]
// This program uses the OpenCL 1.2 API (clCreateCommandQueue): it says so before the
// OpenCL headers, which clshade/interop.hpp includes, see 3.0 by default.
#define CL_TARGET_OPENCL_VERSION 120

#include <cstdio>
#include <string>
#include <vector>

#include <clshade/clshade.hpp>
#include <clshade/interop.hpp>

namespace {

const char* kCallerKernels = R"CL(
// The plane's vertex i at time t: y = 0.15 sin(4 r - t) with r its distance from the
// centre, and the normal of that surface.
__kernel void wave(__global const float4* rest, float t, __global float4* pos, __global float4* nrm) {
    size_t i = get_global_id(0);
    float4 p = rest[i];
    float r = sqrt(p.x * p.x + p.z * p.z);
    float d = 0.6f * cos(4.0f * r - t);  // dy/dr
    float s = r > 0.0f ? d / r : 0.0f;
    pos[i] = (float4)(p.x, 0.15f * sin(4.0f * r - t), p.z, 1.0f);
    nrm[i] = (float4)(normalize((float3)(-s * p.x, 1.0f, -s * p.z)), 0.0f);
}
// The frame's summed luminance (Rec. 601 weights, 8-bit), one work-item per row.
__kernel void brightness(__global const uchar4* rgba, uint width, __global uint* rows, uint first) {
    size_t y = get_global_id(0);
    uint sum = 0;
    for (uint x = 0; x < width; ++x) {
        uchar4 c = rgba[y * width + x];
        sum += (299u * c.x + 587u * c.y + 114u * c.z) / 1000u;
    }
    rows[first + y] = sum;
}
)CL";

void check(cl_int err, const char* call) {
    if (err != CL_SUCCESS) throw clshade::DeviceError(std::string(call) + " failed: " + std::to_string(err));
}

}  // namespace

int main(int argc, char** argv) {
    const int steps = argc > 1 ? std::stoi(argv[1]) : 24;
    const std::string out = argc > 2 ? argv[2] : "interop_events.png";
    try {
        // The caller's OpenCL: the first device (a GPU if there is one, else the CPU).
        cl_platform_id platform;
        cl_device_id device;
        check(clGetPlatformIDs(1, &platform, nullptr), "clGetPlatformIDs");
        if (clGetDeviceIDs(platform, CL_DEVICE_TYPE_GPU, 1, &device, nullptr) != CL_SUCCESS)
            check(clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 1, &device, nullptr), "clGetDeviceIDs");
        cl_int err;
        cl_context context = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
        check(err, "clCreateContext");
        cl_command_queue queue = clCreateCommandQueue(context, device, 0, &err);
        check(err, "clCreateCommandQueue");
        cl_program program = clCreateProgramWithSource(context, 1, &kCallerKernels, nullptr, &err);
        check(err, "clCreateProgramWithSource");
        check(clBuildProgram(program, 1, &device, "", nullptr, nullptr), "clBuildProgram");
        cl_kernel wave = clCreateKernel(program, "wave", &err);
        check(err, "clCreateKernel(wave)");
        cl_kernel brightness = clCreateKernel(program, "brightness", &err);
        check(err, "clCreateKernel(brightness)");

        // The scene: a finely divided plane, lit by a key light.
        clshade::Scene scene;
        scene.image.width = 480, scene.image.height = 320;
        scene.camera.eye = {0, 3.4f, 4.8f};
        clshade::Light key;
        key.position = {0.4f, 1.0f, 0.6f, 0};
        key.specular = {0.8f, 0.8f, 0.8f, 1};
        scene.lights.push_back(key);
        clshade::Object sheet;
        sheet.mesh = std::make_shared<clshade::Mesh>(clshade::make_plane(4, 4, 96, 96));
        sheet.material.diffuse = {0.2f, 0.45f, 0.8f, 1};
        sheet.material.specular = {0.6f, 0.6f, 0.6f, 1};
        sheet.material.shininess = 60;
        scene.objects.push_back(sheet);
        const std::vector<glm::vec3>& rest_positions = sheet.mesh->positions;
        const size_t n = rest_positions.size(), pixels = size_t(scene.image.width) * scene.image.height;

        // The caller's buffers: the rest shape, the moving shape, the frame, the sums.
        std::vector<cl_float4> rest;
        for (const glm::vec3& p : rest_positions) rest.push_back(cl_float4{{p.x, p.y, p.z, 1}});
        cl_mem rest_buf = clCreateBuffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n * 16, rest.data(), &err);
        check(err, "clCreateBuffer(rest)");
        cl_mem pos = clCreateBuffer(context, CL_MEM_READ_WRITE, n * 16, nullptr, &err);
        cl_mem nrm = clCreateBuffer(context, CL_MEM_READ_WRITE, n * 16, nullptr, &err);
        cl_mem frame = clCreateBuffer(context, CL_MEM_READ_WRITE, pixels * 4, nullptr, &err);
        cl_mem rows = clCreateBuffer(context, CL_MEM_READ_WRITE, size_t(steps) * scene.image.height * 4, nullptr, &err);
        check(err, "clCreateBuffer");

        auto renderer = clshade::open_renderer(context, device, queue);
        renderer->upload(scene);
        clshade::set_device_geometry(*renderer, 0, clshade::DeviceGeometry{pos, nrm});
        clshade::DeviceTargets target;
        target.colour8 = frame;

        std::vector<clshade::DeviceRender> renders;
        cl_event summed = nullptr;  // the previous step's last command
        for (int step = 0; step < steps; ++step) {
            // 1. The simulation step, after the previous step's sum has read the frame
            //    (the vertex buffers are the render's input until its `done`).
            const float t = 0.35f * float(step);
            clSetKernelArg(wave, 0, sizeof rest_buf, &rest_buf);
            clSetKernelArg(wave, 1, sizeof t, &t);
            clSetKernelArg(wave, 2, sizeof pos, &pos);
            clSetKernelArg(wave, 3, sizeof nrm, &nrm);
            cl_event moved;
            check(clEnqueueNDRangeKernel(queue, wave, 1, nullptr, &n, nullptr, summed ? 1 : 0,
                                         summed ? &summed : nullptr, &moved),
                  "clEnqueueNDRangeKernel(wave)");
            if (summed) clReleaseEvent(summed);
            // 2. The render, after the step.
            renders.push_back(
                clshade::render_to_device(*renderer, {clshade::View{scene.camera, {}}}, {target}, {moved}));
            clReleaseEvent(moved);
            // 3. The caller's kernel on the frame, after the render.
            const cl_uint width = cl_uint(scene.image.width), first = cl_uint(step * scene.image.height);
            const size_t height = size_t(scene.image.height);
            clSetKernelArg(brightness, 0, sizeof frame, &frame);
            clSetKernelArg(brightness, 1, sizeof width, &width);
            clSetKernelArg(brightness, 2, sizeof rows, &rows);
            clSetKernelArg(brightness, 3, sizeof first, &first);
            check(clEnqueueNDRangeKernel(queue, brightness, 1, nullptr, &height, nullptr, 1, &renders.back().done,
                                         &summed),
                  "clEnqueueNDRangeKernel(brightness)");
        }
        clFlush(queue);

        // The one host wait: the last sum, then the results.
        check(clWaitForEvents(1, &summed), "clWaitForEvents");
        clReleaseEvent(summed);
        std::vector<cl_uint> sums(size_t(steps) * scene.image.height);
        check(clEnqueueReadBuffer(queue, rows, CL_TRUE, 0, sums.size() * 4, sums.data(), 0, nullptr, nullptr),
              "clEnqueueReadBuffer(rows)");
        for (int step = 0; step < steps; ++step) {
            double total = 0;
            for (int y = 0; y < scene.image.height; ++y) total += sums[size_t(step) * scene.image.height + y];
            const clshade::Frame counters = renders[size_t(step)].frames.get().at(0);
            std::printf("step %2d: mean luminance %.2f, %llu pixels covered\n", step, total / double(pixels),
                        (unsigned long long)counters.stats.pixels_covered);
        }
        clshade::Image8 last{scene.image.width, scene.image.height, 4, std::vector<unsigned char>(pixels * 4)};
        check(clEnqueueReadBuffer(queue, frame, CL_TRUE, 0, pixels * 4, last.pixels.data(), 0, nullptr, nullptr),
              "clEnqueueReadBuffer(frame)");
        clshade::write_image(out, last);
        std::printf("rendered %d steps on %s; the last frame is %s\n", steps, renderer->device_name().c_str(),
                    out.c_str());

        renders.clear();
        renderer.reset();
        for (cl_mem m : {rest_buf, pos, nrm, frame, rows}) clReleaseMemObject(m);
        clReleaseKernel(wave);
        clReleaseKernel(brightness);
        clReleaseProgram(program);
        clReleaseCommandQueue(queue);
        clReleaseContext(context);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "interop_events: %s\n", e.what());
        return 1;
    }
    return 0;
}
