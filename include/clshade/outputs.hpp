// outputs.hpp: the table of what a render can return. Outputs (what to make), Frame's
// images, HostTargets, DeviceTargets (interop.hpp), the device arrays, the read-back and
// the Python module are all made from CLSHADE_OUTPUTS, so that adding an output is one
// entry here plus the kernel code that writes it.
#pragma once

#include <cstdint>
#include <vector>

#include "clshade/image.hpp"

namespace clshade {

// Per-pixel ids: row-major, row 0 at the top, one uint32 per pixel (or per sample).
using Ids = std::vector<uint32_t>;

// X(name, on, frame, host, device, channels, per_sample):
//   name        the output's name (Outputs::name, Frame::name, the targets' name)
//   on          made by default (Outputs{})
//   frame       its type in a Frame: Image (float), Image8 or Ids
//   host        the element type of a HostTargets pointer
//   device      the element type of its device buffer (OpenCL C's float4 is x, y, z, 0
//               for three channels) and of a DeviceTargets buffer
//   channels    per pixel in the Frame and the host targets
//   per_sample  1: one element per sample (pixel * samples + s), else one per pixel
// What each holds:
//   colour8          RGBA 8-bit: to_8bit(colour)
//   colour           RGBA float, clamped to [0,1]
//   depth            window depth in [0,1], 1 where uncovered
//   triangle         scene-order triangle index, or 0xFFFFFFFF
//   object           object index, or 0xFFFFFFFF (exact, 32 bits)
//   eye_distance     where a triangle covers the pixel centre (0 elsewhere): the
//                    distance from the eye to the point
//   normal_eye       there: the unit normal lighting used, in eye space (negated on back
//                    faces under two-sided lighting)
//   normal_world     the same in world space
//   barycentric      there: the perspective-correct weights of the triangle's vertices
//                    v0, v1, v2 (summing to 1)
//   position_eye     there: the point in eye space (the camera at the origin looking
//                    down -Z, as OpenGL's eye coordinates; its length is eye_distance)
//   coverage         the fraction of the pixel's samples that a triangle owns (1 or 0 at
//                    one sample per pixel): a matte
//   sample_triangle  the triangle that owns each sample (in the pattern's order), or
//                    0xFFFFFFFF (at one sample: the same as triangle)
// Every output but colour, colour8, coverage and sample_triangle is the pixel centre's,
// whatever the samples. A new output goes at the end, so that the targets' fields keep
// their places (HostTargets{...} and DeviceTargets{...} written in order).
// clang-format off
#define CLSHADE_OUTPUTS(X)                                                       \
    X(colour8,         false, Image8, unsigned char, cl_uchar4,  4, 0)           \
    X(colour,          true,  Image,  float,         cls_float4, 4, 0)           \
    X(depth,           true,  Image,  float,         cl_float,   1, 0)           \
    X(triangle,        true,  Ids,    uint32_t,      cl_uint,    1, 0)           \
    X(object,          false, Ids,    uint32_t,      cl_uint,    1, 0)           \
    X(eye_distance,    false, Image,  float,         cl_float,   1, 0)           \
    X(normal_eye,      false, Image,  float,         cls_float4, 3, 0)           \
    X(normal_world,    false, Image,  float,         cls_float4, 3, 0)           \
    X(barycentric,     false, Image,  float,         cls_float4, 3, 0)           \
    X(coverage,        false, Image,  float,         cl_float,   1, 0)           \
    X(sample_triangle, false, Ids,    uint32_t,      cl_uint,    1, 1)           \
    X(position_eye,    false, Image,  float,         cls_float4, 3, 0)
// clang-format on

// What render() returns; each output costs a copy from the device.
struct Outputs {
#define CLSHADE_OUTPUT_FLAG(name, on, ...) bool name = on;
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_FLAG)
#undef CLSHADE_OUTPUT_FLAG

    // Nothing (then set the fields wanted), or everything.
    static Outputs none() { return every(false); }
    static Outputs all() { return every(true); }

  private:
    static Outputs every(bool on) {
        Outputs o;
#define CLSHADE_OUTPUT_SET(name, ...) o.name = on;
        CLSHADE_OUTPUTS(CLSHADE_OUTPUT_SET)
#undef CLSHADE_OUTPUT_SET
        return o;
    }
};

// Memory of the caller's where render_into() puts a view's outputs, each laid out as the
// Frame's: width * height elements of `channels` (`samples` for the per-sample ones). A
// null pointer leaves that output in the Frame; a target for an output the renderer
// does not make (RenderOptions::outputs) is an InputError.
struct HostTargets {
#define CLSHADE_OUTPUT_HOST(name, on, frame_t, host_t, ...) host_t* name = nullptr;
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_HOST)
#undef CLSHADE_OUTPUT_HOST
};

}  // namespace clshade
