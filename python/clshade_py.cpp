// clshade_py.cpp: the Python module (pybind11): clshade.Scene, clshade.Renderer, frames
// as dicts of numpy arrays, meshes handed in as numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include <clshade/clshade.hpp>

namespace py = pybind11;
using namespace clshade;

namespace {

// The numbers of a sequence of `lo`..`hi` of them; a TypeError or ValueError names `what`.
std::vector<float> numbers(const py::handle& s, size_t lo, size_t hi, const char* what) {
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
FloatArray float_array(const py::object& o, const char* what) {
    try {
        return o.cast<FloatArray>();
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(what) + ": expected a float array");
    }
}

glm::vec3 vec3(const py::object& s, const char* what) {
    std::vector<float> v = numbers(s, 3, 3, what);
    return glm::vec3(v[0], v[1], v[2]);
}

glm::vec4 colour(const py::object& s, const char* what) {
    std::vector<float> v = numbers(s, 3, 4, what);
    return glm::vec4(v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f);
}

py::array_t<float> image(const Image& img) {
    if (img.pixels.empty()) return py::array_t<float>();
    std::vector<py::ssize_t> shape = {img.height, img.width};
    if (img.channels > 1) shape.push_back(img.channels);
    py::array_t<float> a(shape);
    std::copy(img.pixels.begin(), img.pixels.end(), a.mutable_data());
    return a;
}

py::dict frame_dict(const Frame& f) {
    py::dict d;
    if (!f.colour.pixels.empty()) d["colour"] = image(f.colour);
    if (!f.colour8.pixels.empty()) {
        py::array_t<uint8_t> a({f.colour8.height, f.colour8.width, 4});
        std::copy(f.colour8.pixels.begin(), f.colour8.pixels.end(), a.mutable_data());
        d["colour8"] = a;
    }
    if (!f.depth.pixels.empty()) d["depth"] = image(f.depth);
    auto ids = [&](const std::vector<uint32_t>& v, int w, int h) {
        py::array_t<uint32_t> a({h, w});
        std::copy(v.begin(), v.end(), a.mutable_data());
        return a;
    };
    int w = 0, h = 0;
    for (const Image* i : {&f.colour, &f.depth, &f.eye_distance})
        if (i->width) w = i->width, h = i->height;
    if (!w && f.colour8.width) w = f.colour8.width, h = f.colour8.height;
    if (!f.triangle.empty()) d["triangle"] = ids(f.triangle, w, h);
    if (!f.object.empty()) d["object"] = ids(f.object, w, h);
    if (!f.eye_distance.pixels.empty()) d["eye_distance"] = image(f.eye_distance);
    if (!f.normal_eye.pixels.empty()) d["normal_eye"] = image(f.normal_eye);
    if (!f.normal_world.pixels.empty()) d["normal_world"] = image(f.normal_world);
    if (!f.barycentric.pixels.empty()) d["barycentric"] = image(f.barycentric);
    d["pixels_covered"] = f.stats.pixels_covered;
    d["triangles_in"] = f.stats.triangles_in;
    return d;
}

Outputs outputs_from(const std::vector<std::string>& names) {
    Outputs o = Outputs::none();
    for (const std::string& n : names) {
        if (n == "colour")
            o.colour = true;
        else if (n == "colour8")
            o.colour8 = true;
        else if (n == "depth")
            o.depth = true;
        else if (n == "triangle")
            o.triangle = true;
        else if (n == "object")
            o.object = true;
        else if (n == "eye_distance")
            o.eye_distance = true;
        else if (n == "normal_eye")
            o.normal_eye = true;
        else if (n == "normal_world")
            o.normal_world = true;
        else if (n == "barycentric")
            o.barycentric = true;
        else
            throw py::value_error("unknown output \"" + n + "\"");
    }
    return o;
}

}  // namespace

PYBIND11_MODULE(_clshade, m) {
    m.doc() = "clshade: OpenGL fixed-function (Blinn-Phong) shading on OpenCL devices";
    py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
    py::register_exception<DeviceError>(m, "DeviceError", PyExc_RuntimeError);

    py::class_<Camera>(m, "Camera")
        .def(py::init<>())
        .def_property(
            "eye", [](const Camera& c) { return py::make_tuple(c.eye.x, c.eye.y, c.eye.z); },
            [](Camera& c, const py::object& v) { c.eye = vec3(v, "eye"); })
        .def_property(
            "target", [](const Camera& c) { return py::make_tuple(c.target.x, c.target.y, c.target.z); },
            [](Camera& c, const py::object& v) { c.target = vec3(v, "target"); })
        .def_property(
            "up", [](const Camera& c) { return py::make_tuple(c.up.x, c.up.y, c.up.z); },
            [](Camera& c, const py::object& v) { c.up = vec3(v, "up"); })
        .def_readwrite("fovy", &Camera::fovy)
        .def_readwrite("near", &Camera::near)
        .def_readwrite("far", &Camera::far);

    py::class_<Scene>(m, "Scene")
        .def(py::init<>())
        .def_static("load", &load_scene, py::arg("path"), "Load a scene file (docs/scene-format.md).")
        .def_property(
            "width", [](const Scene& s) { return s.image.width; }, [](Scene& s, int v) { s.image.width = v; })
        .def_property(
            "height", [](const Scene& s) { return s.image.height; }, [](Scene& s, int v) { s.image.height = v; })
        .def_property(
            "shading", [](const Scene& s) { return std::string(to_string(s.shading)); },
            [](Scene& s, const std::string& v) { s.shading = parse_shading(v); })
        .def_readwrite("camera", &Scene::camera)
        .def(
            "add_light",
            [](Scene& s, const py::object& position, const py::object& diffuse, const py::object& specular,
               const std::string& space) {
                Light l;
                if (space == "eye")
                    l.space = LightSpace::Eye;
                else if (space != "world")
                    throw py::value_error("space: expected \"world\" or \"eye\"");
                std::vector<float> p = numbers(position, 4, 4, "position (w = 0: directional)");
                l.position = glm::vec4(p[0], p[1], p[2], p[3]);
                l.diffuse = colour(diffuse, "diffuse");
                l.specular = colour(specular, "specular");
                s.lights.push_back(l);
            },
            py::arg("position"), py::arg("diffuse") = py::make_tuple(1, 1, 1),
            py::arg("specular") = py::make_tuple(1, 1, 1), py::arg("space") = "world",
            "Add a light; space \"eye\" fixes it to the viewer (glLight with an identity modelview).")
        .def_static(
            "model",
            [](const std::string& path, const std::string& up, const std::string& normals) {
                MeshOptions o;
                if (!up.empty()) o.up = parse_up_axis(up);
                if (!normals.empty()) o.normals = parse_normals(normals);
                return model_scene(path, o);
            },
            py::arg("path"), py::arg("up") = "", py::arg("normals") = "",
            "The default scene of a model file: framed camera, eye-space key/fill/rim lights (docs/scene-format.md).")
        .def(
            "bounds",
            [](const Scene& s) {
                Bounds b = scene_bounds(s);
                if (b.empty()) throw py::value_error("the scene has no finite vertex");
                return py::make_tuple(py::make_tuple(b.min.x, b.min.y, b.min.z),
                                      py::make_tuple(b.max.x, b.max.y, b.max.z), b.radius);
            },
            "(min, max, radius): the world-space bounding box and the sphere about its centre.")
        .def(
            "frame",
            [](Scene& s, float azimuth, float elevation, float fovy) {
                Framing f;
                f.azimuth = azimuth;
                f.elevation = elevation;
                f.fovy = fovy;
                s.camera = frame_camera(s, f);
                return s.camera;
            },
            py::arg("azimuth") = 35.0f, py::arg("elevation") = 25.0f, py::arg("fovy") = 45.0f,
            "Frame the camera on the objects (as camera.frame in a scene file); returns the camera.")
        .def(
            "add_mesh",
            [](Scene& s, py::array_t<float, py::array::c_style | py::array::forcecast> positions,
               py::array_t<uint32_t, py::array::c_style | py::array::forcecast> triangles, py::object normals,
               const py::object& diffuse, const py::object& specular, float shininess, py::object transform,
               py::object colours) {
                if (positions.ndim() != 2 || positions.shape(1) != 3)
                    throw py::value_error("positions: expected an (N, 3) array");
                if (triangles.ndim() != 2 || triangles.shape(1) != 3)
                    throw py::value_error("triangles: expected an (M, 3) array");
                auto mesh = std::make_shared<Mesh>();
                mesh->source = "numpy mesh";
                for (py::ssize_t i = 0; i < positions.shape(0); ++i)
                    mesh->positions.emplace_back(positions.at(i, 0), positions.at(i, 1), positions.at(i, 2));
                for (py::ssize_t i = 0; i < triangles.shape(0); ++i)
                    mesh->triangles.emplace_back(triangles.at(i, 0), triangles.at(i, 1), triangles.at(i, 2));
                if (normals.is_none()) {
                    compute_smooth_normals(*mesh);
                } else {
                    FloatArray n = float_array(normals, "normals");
                    if (n.ndim() != 2 || n.shape(0) != positions.shape(0) || n.shape(1) != 3) {
                        throw py::value_error("normals: expected an (N, 3) array like positions");
                    }
                    for (py::ssize_t i = 0; i < n.shape(0); ++i)
                        mesh->normals.emplace_back(n.at(i, 0), n.at(i, 1), n.at(i, 2));
                }
                Object o;
                o.material.diffuse = colour(diffuse, "diffuse");
                o.material.specular = colour(specular, "specular");
                o.material.shininess = shininess;
                if (!colours.is_none()) {
                    // Vertex colours: one part with the object's material, its ambient
                    // and diffuse replaced per vertex (as a model file's would be).
                    FloatArray c = float_array(colours, "colours");
                    if (c.ndim() != 2 || c.shape(0) != positions.shape(0) || (c.shape(1) != 3 && c.shape(1) != 4)) {
                        throw py::value_error("colours: expected an (N, 3) or (N, 4) array like positions");
                    }
                    for (py::ssize_t i = 0; i < c.shape(0); ++i) {
                        mesh->colours.emplace_back(c.at(i, 0), c.at(i, 1), c.at(i, 2),
                                                   c.shape(1) == 4 ? c.at(i, 3) : 1.0f);
                    }
                    mesh->parts = {MeshPart{0, uint32_t(mesh->positions.size()), o.material, true}};
                    o.file_materials = true;
                }
                o.mesh = mesh;
                if (!transform.is_none()) {
                    FloatArray t = float_array(transform, "transform");
                    if (t.ndim() != 2 || t.shape(0) != 4 || t.shape(1) != 4)
                        throw py::value_error("transform: expected a 4x4 array");
                    for (int r = 0; r < 4; ++r)
                        for (int c = 0; c < 4; ++c) o.world_from_object[c][r] = t.at(r, c);  // numpy is row-major
                }
                s.objects.push_back(o);
            },
            py::arg("positions"), py::arg("triangles"), py::arg("normals") = py::none(),
            py::arg("diffuse") = py::make_tuple(0.8, 0.8, 0.8, 1.0), py::arg("specular") = py::make_tuple(0, 0, 0),
            py::arg("shininess") = 0.0f, py::arg("transform") = py::none(), py::arg("colours") = py::none(),
            "Add an object from (N, 3) float positions and (M, 3) integer triangles (counter-clockwise = front); "
            "colours, an (N, 3) or (N, 4) array, replace the material's ambient and diffuse per vertex "
            "(glColorMaterial(GL_AMBIENT_AND_DIFFUSE)).");

    py::class_<Renderer, std::unique_ptr<Renderer>>(m, "Renderer")
        .def(py::init([](const std::string& device, const std::vector<std::string>& outputs) {
                 RenderOptions o;
                 o.outputs = outputs_from(outputs);
                 return open_renderer(device, o);
             }),
             py::arg("device") = "", py::arg("outputs") = std::vector<std::string>{"colour", "depth", "triangle"},
             "device: cpu, gpu, P:D, reference or '' (default). outputs: any of colour, colour8, depth, triangle, "
             "object, eye_distance, normal_eye, normal_world, barycentric.")
        .def_property_readonly("device", &Renderer::device_name)
        .def("upload", &Renderer::upload, py::arg("scene"))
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
                return frame_dict(f);
            },
            py::arg("camera") = py::none(), "Render the uploaded scene; returns a dict of numpy arrays.")
        .def(
            "render_batch",
            [](Renderer& r, const std::vector<Camera>& cameras) {
                std::vector<View> views;
                for (const Camera& c : cameras) views.push_back(View{c, {}});
                std::vector<Frame> frames;
                {
                    py::gil_scoped_release release;
                    frames = r.render_batch(views);
                }
                py::list out;
                for (const Frame& f : frames) out.append(frame_dict(f));
                return out;
            },
            py::arg("cameras"), "Render many cameras in one call; returns a list of dicts.");

    m.def(
        "orbit_cameras",
        [](const Camera& c, size_t n, double degrees) {
            if (n < 1 || n > 10000000)
                throw py::value_error("n: expected 1..10000000 cameras, got " + std::to_string(n));
            if (!std::isfinite(degrees)) throw py::value_error("degrees: expected a finite number");
            return orbit_cameras(c, n, degrees);
        },
        py::arg("camera"), py::arg("n"), py::arg("degrees") = 360.0);
    m.def("write_image", [](const std::string& path, py::array_t<float, py::array::c_style | py::array::forcecast> a) {
        if (a.ndim() != 3) throw py::value_error("expected an (H, W, C) float array");
        Image img(int(a.shape(1)), int(a.shape(0)), int(a.shape(2)));
        std::copy(a.data(), a.data() + a.size(), img.pixels.begin());
        write_image(path, img);
    });
}
