// clshade_py.cpp: the Python module (pybind11): clshade.Renderer and PendingFrames.
// Scene and its parts: py_scene.cpp, py_scene_types.cpp; frames as dicts of numpy
// arrays, and what the methods take: py_frames.cpp.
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
        "read_image", [](const std::string& path) { return image_array(read_image(path)); }, py::arg("path"),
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
