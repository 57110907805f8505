// py_frames.cpp: frames as Python values: each output a numpy array that takes over
// the frame's memory, the counts beside them; the output names and the views the
// Renderer's methods take; render_into's copy into the caller's arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <functional>

#include "py_convert.hpp"

namespace clshade_py {

using namespace clshade;

namespace {

// A numpy array over the vector's memory, without a copy: the vector moves into a
// capsule that the array owns. shape is (height, width[, channels]).
template <typename T>
py::array_t<T> adopt(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
    auto* owned = new std::vector<T>(std::move(v));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>(shape, owned->data(), free_when_done);
}

template <typename T>
std::vector<py::ssize_t> image_shape(const T& img) {
    std::vector<py::ssize_t> shape = {img.height, img.width};
    if (img.channels > 1) shape.push_back(img.channels);
    return shape;
}

// An output's elements, and its numpy shape: an image's (H, W[, C]); ids (H, W), and
// (H, W, samples) per sample.
template <typename I>
auto& pixels_of(I& image) {
    return image.pixels;
}
Ids& pixels_of(Ids& ids) { return ids; }
template <typename I>
std::vector<py::ssize_t> output_shape(const I& image, int, int, bool) {
    return image_shape(image);
}
std::vector<py::ssize_t> output_shape(const Ids& ids, int w, int h, bool per_sample) {
    if (!per_sample) return {h, w};
    return {h, w, py::ssize_t(ids.size()) / std::max<py::ssize_t>(1, py::ssize_t(w) * h)};
}

// The frame's width and height: its image outputs' (0 when it has none).
std::pair<int, int> frame_size(const Frame& f) {
    int w = 0, h = 0;
    auto take = [&](const auto& image) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(image)>, Ids>) {
            if (image.width) w = image.width, h = image.height;
        }
    };
#define CLSHADE_OUTPUT_SIZE(name, ...) take(f.name);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_SIZE)
#undef CLSHADE_OUTPUT_SIZE
    return {w, h};
}

// Output `name` into d as a numpy array that takes over its memory (no copy), if made.
template <typename I>
void put_output(py::dict& d, const char* name, I& image, int w, int h, bool per_sample) {
    if (pixels_of(image).empty()) return;
    std::vector<py::ssize_t> shape = output_shape(image, w, h, per_sample);
    d[name] = adopt(std::move(pixels_of(image)), std::move(shape));
}

// One output of a frame as raw memory, for render_into: its bytes, numpy dtype and
// shape; clear() drops it from the frame once it went into the caller's array.
struct FrameOutput {
    const void* data = nullptr;
    size_t bytes = 0;
    py::dtype dtype;
    std::vector<py::ssize_t> shape;
    std::function<void()> clear;
};

template <typename T>
FrameOutput output_of(std::vector<T>& v, std::vector<py::ssize_t> shape) {
    return FrameOutput{v.data(), v.size() * sizeof(T), py::dtype::of<T>(), std::move(shape), [&v] { v = {}; }};
}

// The frame's output `name`, or no data (an unknown name: data null, shape empty).
FrameOutput frame_output(Frame& f, const std::string& name, int width, int height) {
#define CLSHADE_OUTPUT_OF(name_, on, frame_t, host_t, device_t, channels, per_sample) \
    if (name == #name_) return output_of(pixels_of(f.name_), output_shape(f.name_, width, height, per_sample));
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_OF)
#undef CLSHADE_OUTPUT_OF
    return FrameOutput{};
}

std::string shape_text(const std::vector<py::ssize_t>& shape) {
    std::string out;
    for (py::ssize_t d : shape) out += (out.empty() ? "" : ", ") + std::to_string(d);
    return "(" + out + ")";
}

}  // namespace

py::array_t<float> image_array(Image&& img) {
    if (img.pixels.empty()) return py::array_t<float>();
    std::vector<py::ssize_t> shape = image_shape(img);
    return adopt(std::move(img.pixels), shape);
}

// The frame's outputs as numpy arrays, and its counts; `f` is left without pixels.
py::dict frame_dict(Frame&& f) {
    py::dict d;
    const auto [w, h] = frame_size(f);
#define CLSHADE_OUTPUT_PUT(name, on, frame_t, host_t, device_t, channels, per_sample) \
    put_output(d, #name, f.name, w, h, per_sample);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_PUT)
#undef CLSHADE_OUTPUT_PUT
    if (f.stats.stage_times) {
        py::dict ms;
        for (const auto& [stage, t] : f.stats.stage_ms) ms[py::str(stage)] = t;
        d["stage_ms"] = ms;
    } else {
        d["stage_ms"] = py::none();  // a caller's queue without profiling
    }
    d["pixels_covered"] = f.stats.pixels_covered;
    d["triangles_in"] = f.stats.triangles_in;
    return d;
}

Outputs outputs_from(const std::vector<std::string>& names) {
    static const std::pair<const char*, bool Outputs::*> kNames[] = {
#define CLSHADE_OUTPUT_NAME(name, ...) {#name, &Outputs::name},
        CLSHADE_OUTPUTS(CLSHADE_OUTPUT_NAME)
#undef CLSHADE_OUTPUT_NAME
    };
    Outputs o = Outputs::none();
    for (const std::string& n : names) {
        auto it = std::find_if(std::begin(kNames), std::end(kNames), [&](const auto& k) { return n == k.first; });
        if (it == std::end(kNames)) throw py::value_error("unknown output \"" + n + "\"");
        o.*(it->second) = true;
    }
    return o;
}

py::list frame_list(std::vector<Frame>& frames) {
    py::list out;
    for (Frame& f : frames) out.append(frame_dict(std::move(f)));
    return out;
}

// Views for render_batch / render_async: the cameras, each with its own object poses.
std::vector<View> views_from(const std::vector<Camera>& cameras, const py::object& object_transforms) {
    std::vector<View> views;
    for (const Camera& c : cameras) views.push_back(View{c, {}});
    if (object_transforms.is_none()) return views;
    py::sequence per_view = object_transforms.cast<py::sequence>();
    if (py::len(per_view) != cameras.size()) {
        throw py::value_error("object_transforms: " + std::to_string(py::len(per_view)) + " entries for " +
                              std::to_string(cameras.size()) + " cameras");
    }
    for (size_t v = 0; v < views.size(); ++v) {
        if (per_view[v].is_none()) continue;
        py::sequence poses = per_view[v].cast<py::sequence>();
        for (size_t o = 0; o < py::len(poses); ++o) {
            views[v].world_from_object.push_back(
                mat4_from(poses[o], "object_transforms[" + std::to_string(v) + "][" + std::to_string(o) + "]"));
        }
    }
    return views;
}

// render_into: the frames of render_batch, each output with a target copied into the
// caller's array (checked first, all of them, so that nothing is written on an error).
py::list frames_into(std::vector<Frame>& frames, const py::list& targets) {
    struct Copy {
        FrameOutput from;
        py::array to;
    };
    std::vector<Copy> copies;
    for (size_t i = 0; i < frames.size(); ++i) {
        const std::string where = "targets[" + std::to_string(i) + "]";
        if (!py::isinstance<py::dict>(targets[i]))
            throw py::type_error(where + ": expected a dict of output name -> array");
        Frame& f = frames[i];
        const auto [w, h] = frame_size(f);
        for (const auto& [key, value] : targets[i].cast<py::dict>()) {
            const std::string name = py::str(key), at = where + "[\"" + name + "\"]";
            FrameOutput from = frame_output(f, name, w, h);
            if (from.shape.empty()) throw py::value_error(where + ": unknown output \"" + name + "\"");
            if (from.bytes == 0)
                throw InputError(at + ": the renderer does not make this output (Renderer(outputs=...))");
            const std::string want = "a C-contiguous, writeable " + std::string(py::str(from.dtype)) +
                                     " array of shape " + shape_text(from.shape);
            if (!py::isinstance<py::array>(value)) throw py::type_error(at + ": expected " + want);
            py::array a = value.cast<py::array>();
            const std::vector<py::ssize_t> got(a.shape(), a.shape() + a.ndim());
            const bool c_order = (a.flags() & py::array::c_style) != 0;
            if (!a.dtype().attr("__eq__")(from.dtype).cast<bool>() || got != from.shape || !c_order || !a.writeable()) {
                throw py::value_error(at + ": expected " + want + "; got " + std::string(py::str(a.dtype())) + " " +
                                      shape_text(got) + (a.writeable() ? "" : ", read-only") +
                                      (c_order ? "" : ", not C-contiguous"));
            }
            copies.push_back(Copy{std::move(from), std::move(a)});
        }
    }
    for (Copy& c : copies) {
        std::memcpy(c.to.mutable_data(), c.from.data, c.from.bytes);
        c.from.clear();
    }
    return frame_list(frames);
}

}  // namespace clshade_py
