// clshade_py.cpp: the Python module (pybind11): clshade.Scene, clshade.Renderer, frames
// as dicts of numpy arrays, meshes handed in as numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <future>
#include <optional>
#include <thread>

#include <clshade/clshade.hpp>

#include "py_convert.hpp"

namespace py = pybind11;
using namespace clshade;
using namespace clshade_py;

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

py::array_t<float> image(Image&& img) {
    if (img.pixels.empty()) return py::array_t<float>();
    std::vector<py::ssize_t> shape = image_shape(img);
    return adopt(std::move(img.pixels), shape);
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

// render_async's result: the future, kept until result() takes it.
struct PendingFrames {
    std::future<std::vector<Frame>> future;
};

}  // namespace

PYBIND11_MODULE(_clshade, m) {
    m.doc() = "clshade: OpenGL fixed-function (Blinn-Phong) shading on OpenCL devices";
    py::register_exception<InputError>(m, "InputError", PyExc_ValueError).doc() =
        "Bad input: a scene, mesh, jobs file or value (the message names it and what is allowed).";
    py::register_exception<DeviceError>(m, "DeviceError", PyExc_RuntimeError).doc() =
        "An OpenCL or device failure (the message names the call and the error).";
    m.attr("Warning") = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
        "clshade.Warning", "A non-fatal finding while loading: culled triangles, a texture that cannot be used.",
        PyExc_UserWarning, nullptr));

    bind_scene(m);

    py::class_<Renderer, std::unique_ptr<Renderer>>(
        m, "Renderer",
        "A renderer on one OpenCL device (or the C++ reference): upload() a Scene once, then render it from any "
        "camera. Used by one thread at a time.")
        .def("__repr__",
             [](const Renderer& r) {
                 std::string outputs;
                 const Outputs o = r.outputs();
                 const std::pair<bool, const char*> all[] = {
#define CLSHADE_OUTPUT_ON(name, ...) {o.name, #name},
                     CLSHADE_OUTPUTS(CLSHADE_OUTPUT_ON)
#undef CLSHADE_OUTPUT_ON
                 };
                 for (const auto& [on, name] : all)
                     if (on) outputs += std::string(outputs.empty() ? "" : ", ") + "'" + name + "'";
                 return "Renderer(device='" + r.device_name() + "', outputs=[" + outputs + "])";
             })
        .def(py::init([](const std::string& device, const std::vector<std::string>& outputs, uint64_t texture_memory) {
                 RenderOptions o;
                 o.outputs = outputs_from(outputs);
                 o.texture_memory = texture_memory;
                 return open_renderer(device, o);
             }),
             py::arg("device") = "", py::arg("outputs") = std::vector<std::string>{"colour", "depth", "triangle"},
             py::arg("texture_memory") = 0,
             "device: cpu, gpu, P:D, reference or '' (default). outputs: any of colour, colour8, depth, triangle, "
             "object, eye_distance, normal_eye, normal_world, barycentric, position_eye, coverage, sample_triangle (H, "
             "W, "
             "samples). "
             "texture_memory: bytes for the scene's "
             "textures on the device (0: the largest buffer it allows); textures over it are downscaled, with a "
             "clshade.Warning at upload.")
        .def_property_readonly("device", &Renderer::device_name, "The device's description.")
        .def(
            "upload",
            [](Renderer& r, const Scene& scene) {
                r.upload(scene);
                // What the upload did not refuse (textures downscaled to fit the device).
                py::object category = py::module_::import("clshade._clshade").attr("Warning");
                for (const std::string& w : r.upload_warnings())
                    if (PyErr_WarnEx(category.ptr(), w.c_str(), 1) != 0) throw py::error_already_set();
            },
            py::arg("scene"),
            "Validate the scene and send it to the device (replacing the last one); a scene with the same meshes "
            "sends only its materials. Textures downscaled to fit are clshade.Warning.")
        .def(
            "render",
            // The camera is converted by pybind11 before the call, with the GIL held (a
            // conversion after releasing it crashed the interpreter on a wrong type).
            [](Renderer& r, std::optional<Camera> camera) {
                Frame f;
                {
                    py::gil_scoped_release release;
                    f = camera ? r.render(*camera) : r.render();
                }
                return frame_dict(std::move(f));
            },
            py::arg("camera") = py::none(), "Render the uploaded scene; returns a dict of numpy arrays.")
        .def(
            "render_batch",
            [](Renderer& r, const std::vector<Camera>& cameras, const py::object& object_transforms) {
                std::vector<View> views = views_from(cameras, object_transforms);
                std::vector<Frame> frames;
                {
                    py::gil_scoped_release release;
                    frames = r.render_batch(views);
                }
                return frame_list(frames);
            },
            py::arg("cameras"), py::arg("object_transforms") = py::none(),
            "Render many cameras in one call; returns a list of dicts. object_transforms, if given, has one "
            "entry per camera: a list of 4x4 world-from-object matrices, one per object (that view's poses), "
            "or None for the scene's.")
        .def(
            "render_async",
            [](Renderer& r, const std::vector<Camera>& cameras, const py::object& object_transforms) {
                return PendingFrames{r.render_async(views_from(cameras, object_transforms))};
            },
            py::arg("cameras"), py::arg("object_transforms") = py::none(), py::keep_alive<0, 1>(),
            "render_batch without waiting: returns an object whose result() waits for the list of dicts "
            "(the device works meanwhile).");

    m.attr("Renderer").attr("render_into") = py::cpp_function(
        [](Renderer& r, const std::vector<Camera>& cameras, const py::list& targets,
           const py::object& object_transforms) {
            if (py::len(targets) != cameras.size()) {
                throw py::value_error("targets: " + std::to_string(py::len(targets)) + " entries for " +
                                      std::to_string(cameras.size()) + " cameras");
            }
            std::vector<View> views = views_from(cameras, object_transforms);
            std::vector<Frame> frames;
            {
                py::gil_scoped_release release;
                frames = r.render_batch(views);
            }
            return frames_into(frames, targets);
        },
        py::name("render_into"), py::is_method(m.attr("Renderer")), py::arg("cameras"), py::arg("targets"),
        py::arg("object_transforms") = py::none(),
        "render_batch into the caller's numpy arrays: targets[i] is a dict of output name -> array for camera i, "
        "each C-contiguous, writeable, of the output's dtype and shape (colour8 uint8 (H, W, 4), colour float32 "
        "(H, W, 4), depth, eye_distance, coverage float32 (H, W), triangle, object uint32 (H, W), normal_eye, "
        "normal_world, barycentric float32 (H, W, 3), sample_triangle uint32 (H, W, samples)); every target is "
        "checked before any is written. Returns the frames as render_batch does, without the outputs that went "
        "into arrays.");

    py::class_<PendingFrames>(m, "PendingFrames", "The frames of a render_async call.")
        .def(
            "result",
            [](PendingFrames& p) {
                if (!p.future.valid()) throw InputError("result: already taken");
                std::vector<Frame> frames;
                {
                    py::gil_scoped_release release;
                    frames = p.future.get();
                }
                return frame_list(frames);
            },
            "Wait for the frames (a list of dicts, as render_batch returns); once only.");

    m.def(
        "orbit_cameras",
        [](const Camera& c, size_t n, double degrees) {
            if (n < 1 || n > 10000000)
                throw py::value_error("n: expected 1..10000000 cameras, got " + std::to_string(n));
            if (!std::isfinite(degrees)) throw py::value_error("degrees: expected a finite number");
            return orbit_cameras(c, n, degrees);
        },
        py::arg("camera"), py::arg("n"), py::arg("degrees") = 360.0,
        "n cameras turning camera's eye about its target around its up axis, by `degrees` in all (camera i at "
        "degrees * i / n), as a jobs file's orbit.");
    m.def("version", &version, "The library's version, \"MAJOR.MINOR.PATCH\".");
    m.def(
        "run_batch",
        [](const std::string& jobs, const std::string& output_dir, const std::vector<std::string>& devices, bool force,
           size_t shard, size_t shards, size_t views_per_call, bool strict, const py::object& progress) {
            if (devices.empty()) throw py::value_error("devices: expected at least one device");
            if (shards < 1 || shard >= shards) {
                throw py::value_error("shard: expected 0 <= shard < shards, got " + std::to_string(shard) + " of " +
                                      std::to_string(shards));
            }
            if (views_per_call < 1 || views_per_call > 4096)
                throw py::value_error("views_per_call: expected 1..4096, got " + std::to_string(views_per_call));
            if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
                throw py::type_error("progress: expected a callable (done, todo, seconds) or None");
            BatchPlan plan = load_batch(jobs, output_dir);
            BatchOptions o;
            o.devices = devices;
            o.force = force;
            o.shard = shard, o.shards = shards;
            o.views_per_call = views_per_call;
            o.strict = strict;
            // The batch runs on a thread of its own while this one, with the GIL, watches
            // for Ctrl-C (Python's signal handlers run only on the main thread); the
            // progress callback runs on the batch's threads with the GIL, and what it
            // raises, or an interrupt, stops the batch at the next frame.
            std::atomic<bool> interrupted{false};
            o.progress = [&progress, &interrupted](const BatchProgress& p) {
                if (interrupted) throw std::runtime_error("interrupted");
                if (progress.is_none()) return;
                py::gil_scoped_acquire hold;
                progress(p.done, p.todo, p.seconds);
            };
            BatchSummary s;
            std::exception_ptr failure;
            std::atomic<bool> finished{false};
            std::thread runner([&] {
                try {
                    s = run_batch(plan, o);
                } catch (...) {
                    failure = std::current_exception();
                }
                finished = true;
            });
            while (!finished) {
                {
                    py::gil_scoped_release release;
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
                }
                if (!interrupted && PyErr_CheckSignals() != 0) interrupted = true;  // the error stays set
            }
            {
                py::gil_scoped_release release;
                runner.join();
            }
            if (interrupted) throw py::error_already_set();
            if (failure) std::rethrow_exception(failure);
            py::object category = py::module_::import("clshade._clshade").attr("Warning");
            for (const std::string& w : s.warnings)
                if (PyErr_WarnEx(category.ptr(), w.c_str(), 1) != 0) throw py::error_already_set();
            py::dict d;
            d["total"] = s.total, d["in_shard"] = s.in_shard, d["skipped"] = s.skipped, d["rendered"] = s.rendered;
            d["seconds"] = s.seconds, d["triangles"] = s.triangles, d["pixels"] = s.pixels;
            d["rendered_frames"] = s.rendered_frames, d["blank_frames"] = s.blank_frames;
            d["warnings"] = s.warnings;
            return d;
        },
        py::arg("jobs"), py::arg("output_dir"), py::arg("devices") = std::vector<std::string>{""},
        py::arg("force") = false, py::arg("shard") = 0, py::arg("shards") = 1, py::arg("views_per_call") = 8,
        py::arg("strict") = false, py::arg("progress") = py::none(),
        "Render the frames of a jobs file (docs/batch-format.md) into output_dir, as `clshade batch` does: "
        "frames whose files exist are skipped unless force, frames with index % shards == shard only, one "
        "renderer per entry of devices. progress(done, todo, seconds) is called after each written frame "
        "(from the batch's threads); an exception it raises, or Ctrl-C, stops the batch and is raised here. "
        "Returns the summary as a dict.");
    m.def(
        "read_image", [](const std::string& path) { return image(read_image(path)); }, py::arg("path"),
        "Read an image file as float32: (H, W, C), or (H, W) for one channel; 8-bit files scaled to [0, 1].");
    m.def(
        "write_image",
        [](const std::string& path, py::array_t<float, py::array::c_style | py::array::forcecast> a) {
            if (a.ndim() != 3) throw py::value_error("expected an (H, W, C) float array");
            Image img(int(a.shape(1)), int(a.shape(0)), int(a.shape(2)));
            std::copy(a.data(), a.data() + a.size(), img.pixels.begin());
            write_image(path, img);
        },
        py::arg("path"), py::arg("image"), "Write an (H, W, C) float image; the extension picks the format.");
}
