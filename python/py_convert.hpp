// py_convert.hpp: Python values to clshade's, with a TypeError or ValueError that names
// the argument (shared by the module's files).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include <glm/glm.hpp>
#include <vector>

#include <clshade/clshade.hpp>

namespace clshade_py {

namespace py = pybind11;

// The numbers of a sequence of `lo`..`hi` of them; a TypeError or ValueError names `what`.
inline std::vector<float> numbers(const py::handle& s, size_t lo, size_t hi, const char* what) {
    if (!py::isinstance<py::sequence>(s) || py::isinstance<py::str>(s)) {
        throw py::type_error(std::string(what) + ": expected a sequence of numbers, got " +
                             std::string(py::str(py::type::of(s).attr("__name__"))));
    }
    py::sequence seq = py::reinterpret_borrow<py::sequence>(s);
    size_t n = py::len(seq);
    if (n < lo || n > hi) {
        throw py::value_error(std::string(what) + ": expected " + std::to_string(lo) +
                              (lo == hi ? "" : " or " + std::to_string(hi)) + " numbers, got " + std::to_string(n));
    }
    std::vector<float> out;
    for (size_t i = 0; i < n; ++i) {
        if (!py::isinstance<py::float_>(seq[i]) && !py::isinstance<py::int_>(seq[i]) &&
            !py::hasattr(seq[i], "__float__")) {
            throw py::type_error(std::string(what) + ": element " + std::to_string(i) + " is not a number");
        }
        out.push_back(py::float_(seq[i]).cast<float>());
    }
    return out;
}

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// An optional argument as a float array; a TypeError names `what`.
inline FloatArray float_array(const py::object& o, const char* what) {
    try {
        return o.cast<FloatArray>();
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(what) + ": expected a float array");
    }
}

inline glm::vec3 vec3(const py::object& s, const char* what) {
    std::vector<float> v = numbers(s, 3, 3, what);
    return glm::vec3(v[0], v[1], v[2]);
}

inline glm::vec4 colour(const py::object& s, const char* what) {
    std::vector<float> v = numbers(s, 3, 4, what);
    return glm::vec4(v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f);
}

// A 4x4 numpy matrix (row-major, as numpy writes it) as a glm column-major one.
inline glm::mat4 mat4_from(const py::handle& a, const std::string& what) {
    FloatArray t = float_array(py::reinterpret_borrow<py::object>(a), what.c_str());
    if (t.ndim() != 2 || t.shape(0) != 4 || t.shape(1) != 4) throw py::value_error(what + ": expected a 4x4 array");
    glm::mat4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[c][r] = t.at(r, c);
    return m;
}

// Python's (x, y, z[, w]) for a vector.
template <int N>
py::tuple tuple(const glm::vec<N, float>& v) {
    py::tuple t(N);
    for (int i = 0; i < N; ++i) t[size_t(i)] = v[i];
    return t;
}

// The bindings of Camera, Light, Material and Scene (py_scene.cpp).
void bind_scene(py::module_& m);
// clshade.Camera, Light and Material (py_scene_types.cpp), for bind_scene.
void bind_scene_types(py::module_& m);

// Frames and what the Renderer's methods take (py_frames.cpp).
// An image as a float32 array: (H, W, C), or (H, W) for one channel; no copy.
py::array_t<float> image_array(clshade::Image&& img);
// The frame's outputs as numpy arrays, and its counts; `f` is left without pixels.
py::dict frame_dict(clshade::Frame&& f);
py::list frame_list(std::vector<clshade::Frame>& frames);
// The outputs named (a ValueError names an unknown one).
clshade::Outputs outputs_from(const std::vector<std::string>& names);
// Views for render_batch / render_async: the cameras, each with its own object poses.
std::vector<clshade::View> views_from(const std::vector<clshade::Camera>& cameras, const py::object& object_transforms);
// render_into: the frames of render_batch, each output with a target copied into the
// caller's array (checked first, all of them, so that nothing is written on an error).
py::list frames_into(std::vector<clshade::Frame>& frames, const py::list& targets);

}  // namespace clshade_py
