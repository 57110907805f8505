// py_scene.cpp: clshade.Scene (Camera, Light, Material: py_scene_types.cpp). Every value is checked where
// it is received, with the scene file's rules and messages (validate_camera,
// validate_light, validate_material), so a bad value fails at the call that gives it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "py_convert.hpp"

using namespace clshade;

namespace clshade_py {
namespace {

Cull parse_cull(const std::string& s) {
    if (s == "none") return Cull::None;
    if (s == "back") return Cull::Back;
    if (s == "front") return Cull::Front;
    throw InputError("cull: \"" + s + "\" is not a cull mode; allowed: none, back, front");
}

// An RGB(A) colour whose components are all finite.
glm::vec4 finite_colour(const py::object& v, const char* what) {
    glm::vec4 c = colour(v, what);
    for (int k = 0; k < 4; ++k) {
        if (!std::isfinite(c[k])) {
            throw InputError(std::string(what) + ": component " + std::to_string(k) + " is not a finite number");
        }
    }
    return c;
}

const char* cull_name(Cull c) { return c == Cull::Back ? "back" : c == Cull::Front ? "front" : "none"; }

// The scene's warnings (culled triangles, unusable textures) through Python's warnings
// module, as clshade.Warning; a filter that makes them errors raises here.
Scene warned(Scene s) {
    py::object category = py::module_::import("clshade._clshade").attr("Warning");
    for (const std::string& w : s.warnings) {
        if (PyErr_WarnEx(category.ptr(), w.c_str(), 2) != 0) throw py::error_already_set();
    }
    return s;
}

int image_side(int v, const char* what) {
    if (v < 1 || v > kMaxImageSize) {
        throw InputError(std::string(what) + ": " + std::to_string(v) + " is out of range; allowed: [1, " +
                         std::to_string(kMaxImageSize) + "]");
    }
    return v;
}

void check_material(const Material& m) { validate_material(m, "material"); }

// A texture from an (H, W, 3) or (H, W, 4) array, row 0 the image's top (the Texture's
// row 0 is its bottom: t = 0), wrapped by `wrap` on both axes: 8-bit texels from a
// uint8 array (c / 255, 4 bytes a texel on the device), float from any other.
std::shared_ptr<const Texture> texture_from(const py::object& array, const std::string& wrap) {
    using Bytes = py::array_t<uint8_t, py::array::c_style>;
    const bool is_8bit = py::isinstance<py::array>(array) && py::array(array).dtype().is(py::dtype::of<uint8_t>());
    const py::array a = is_8bit ? py::array(Bytes::ensure(array)) : py::array(float_array(array, "texture"));
    if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
        throw py::value_error("texture: expected an (H, W, 3) or (H, W, 4) array (uint8 or float)");
    auto t = std::make_shared<Texture>();
    if (a.shape(0) > kMaxTextureSize || a.shape(1) > kMaxTextureSize ||
        uint64_t(a.shape(0)) * uint64_t(a.shape(1)) > kMaxTextureTexels) {
        throw py::value_error("texture: " + std::to_string(a.shape(1)) + " x " + std::to_string(a.shape(0)) +
                              " texels; at most " + std::to_string(kMaxTextureSize) + " on a side and " +
                              std::to_string(kMaxTextureTexels) + " texels");
    }
    t->width = int(a.shape(1));
    t->height = int(a.shape(0));
    const bool rgba = a.shape(2) == 4;
    auto fill = [&](auto view, auto& texels, auto one) {
        for (int y = 0; y < t->height; ++y) {
            for (int x = 0; x < t->width; ++x) {
                const py::ssize_t row = t->height - 1 - y;
                texels.emplace_back(view(row, x, 0), view(row, x, 1), view(row, x, 2), rgba ? view(row, x, 3) : one);
            }
        }
    };
    if (is_8bit)
        fill(Bytes(a).unchecked<3>(), t->rgba8, uint8_t(255));
    else
        fill(FloatArray(a).unchecked<3>(), t->texels, 1.0f);
    if (wrap == "repeat")
        t->wrap_s = Wrap::Repeat;
    else if (wrap == "clamp_to_edge")
        t->wrap_s = Wrap::ClampToEdge;
    else if (wrap == "mirrored_repeat")
        t->wrap_s = Wrap::MirroredRepeat;
    else
        throw py::value_error("texture_wrap: \"" + wrap + "\" is not one of repeat, clamp_to_edge, mirrored_repeat");
    t->wrap_t = t->wrap_s;
    t->source = "numpy texture";
    return t;
}

}  // namespace

void bind_scene(py::module_& m) {
    bind_scene_types(m);
    py::class_<Scene>(m, "Scene",
                      "A scene in OpenGL's fixed-function terms: image, camera, lights, objects (meshes with "
                      "materials and transforms), light model. Scene() is the scene format's defaults, empty.")
        .def(py::init<>())
        .def("__repr__",
             [](const Scene& s) {
                 size_t triangles = 0;
                 for (const Object& o : s.objects) triangles += o.mesh ? o.mesh->triangles.size() : 0;
                 return "Scene(width=" + std::to_string(s.image.width) + ", height=" + std::to_string(s.image.height) +
                        ", samples=" + std::to_string(s.image.samples) + ", shading='" + to_string(s.shading) +
                        "', lights=" + std::to_string(s.lights.size()) +
                        ", objects=" + std::to_string(s.objects.size()) + ", triangles=" + std::to_string(triangles) +
                        ")";
             })
        .def_static(
            "load",
            [](const std::string& path, const std::string& asset_root) { return warned(load_scene(path, asset_root)); },
            py::arg("path"), py::arg("asset_root") = "",
            "Load a scene file (docs/scene-format.md); its warnings go to Python's warnings (clshade.Warning). "
            "asset_root: the folder its models may read from (default: the file's \"asset_root\", else each "
            "model's own folder).")
        .def_property(
            "width", [](const Scene& s) { return s.image.width; },
            [](Scene& s, int v) { s.image.width = image_side(v, "width"); }, "Image width in pixels (image.width).")
        .def_property(
            "height", [](const Scene& s) { return s.image.height; },
            [](Scene& s, int v) { s.image.height = image_side(v, "height"); }, "Image height in pixels (image.height).")
        .def_property(
            "samples", [](const Scene& s) { return s.image.samples; },
            [](Scene& s, int v) {
                if (v != 1 && v != 2 && v != 4 && v != 8 && v != 16) {
                    throw InputError("samples: " + std::to_string(v) +
                                     " is not a sample count; allowed: 1, 2, 4, 8, 16");
                }
                s.image.samples = v;
            },
            "Samples per pixel (image.samples): 1, 2, 4, 8 or 16.")
        .def_property(
            "shading", [](const Scene& s) { return std::string(to_string(s.shading)); },
            [](Scene& s, const std::string& v) { s.shading = parse_shading(v); },
            "The scene's shading: flat, gouraud or phong (objects may override it).")
        .def_readwrite("camera", &Scene::camera, "The Camera render() uses when given none.")
        .def(
            "add_light", [](Scene& s, const Light& l) { s.lights.push_back(l); }, py::arg("light"), "Add a Light.")
        .def(
            "add_light",
            [](Scene& s, const py::object& position, const py::kwargs& fields) {
                py::object light = py::module_::import("clshade").attr("Light");
                s.lights.push_back(light(position, **fields).cast<Light>());
            },
            py::arg("position"),
            "Add a light from Light's keywords (position, ambient, diffuse, specular, attenuation, "
            "spot_direction, spot_cutoff, spot_exponent, space).")
        .def_property_readonly(
            "lights", [](const Scene& s) { return s.lights; }, "The lights (copies; add with add_light).")
        .def_property(
            "background", [](const Scene& s) { return tuple(s.image.background); },
            [](Scene& s, const py::object& v) { s.image.background = finite_colour(v, "background"); },
            "RGBA of the pixels no triangle covers.")
        .def_property(
            "cull", [](const Scene& s) { return cull_name(s.cull); },
            [](Scene& s, const std::string& v) { s.cull = parse_cull(v); }, "\"none\", \"back\" or \"front\".")
        .def_property(
            "ambient", [](const Scene& s) { return tuple(s.light_model.ambient); },
            [](Scene& s, const py::object& v) { s.light_model.ambient = finite_colour(v, "ambient"); },
            "The light model's global ambient (GL_LIGHT_MODEL_AMBIENT).")
        .def_property(
            "local_viewer", [](const Scene& s) { return s.light_model.local_viewer; },
            [](Scene& s, bool v) { s.light_model.local_viewer = v; }, "GL_LIGHT_MODEL_LOCAL_VIEWER.")
        .def_property(
            "two_side", [](const Scene& s) { return s.light_model.two_side; },
            [](Scene& s, bool v) { s.light_model.two_side = v; }, "GL_LIGHT_MODEL_TWO_SIDE.")
        .def_static(
            "model",
            [](const std::string& path, const std::string& up, const std::string& normals,
               const std::string& asset_root) {
                MeshOptions o;
                if (!up.empty()) o.up = parse_up_axis(up);
                if (!normals.empty()) o.normals = parse_normals(normals);
                o.asset_root = asset_root;
                return warned(model_scene(path, o));
            },
            py::arg("path"), py::arg("up") = "", py::arg("normals") = "", py::arg("asset_root") = "",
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
               py::object colours, std::optional<Material> material, const std::string& shading,
               const py::object& translate, const py::object& rotate, const py::object& scale, py::object uvs,
               py::object texture, const std::string& texture_wrap) {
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
                if (material) {
                    o.material = *material;
                } else {
                    o.material.diffuse = colour(diffuse, "diffuse");
                    o.material.specular = colour(specular, "specular");
                    o.material.shininess = shininess;
                    check_material(o.material);
                }
                if (!shading.empty()) o.shading = parse_shading(shading);
                if (!uvs.is_none()) {
                    FloatArray t = float_array(uvs, "uvs");
                    if (t.ndim() != 2 || t.shape(0) != positions.shape(0) || t.shape(1) != 2)
                        throw py::value_error("uvs: expected an (N, 2) array like positions");
                    for (py::ssize_t i = 0; i < t.shape(0); ++i) mesh->uvs.emplace_back(t.at(i, 0), t.at(i, 1));
                }
                if (!texture.is_none()) {
                    if (uvs.is_none()) throw py::value_error("texture: give uvs too (the mesh's texture coordinates)");
                    o.material.texture = texture_from(texture, texture_wrap);
                }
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
                const bool helpers = !translate.is_none() || !rotate.is_none() || !scale.is_none();
                if (helpers && !transform.is_none()) {
                    throw InputError("transform: give either transform or translate/rotate/scale, not both");
                }
                if (helpers) {
                    std::vector<float> r = rotate.is_none() ? std::vector<float>{0, 0, 0, 1}
                                                            : numbers(rotate, 4, 4, "rotate (degrees, axis x, y, z)");
                    o.world_from_object = make_transform(
                        translate.is_none() ? glm::vec3(0.0f) : vec3(translate, "translate"),
                        glm::vec4(r[0], r[1], r[2], r[3]), scale.is_none() ? glm::vec3(1.0f) : vec3(scale, "scale"));
                }
                if (!transform.is_none()) o.world_from_object = mat4_from(transform, "transform");
                s.objects.push_back(o);
            },
            py::arg("positions"), py::arg("triangles"), py::arg("normals") = py::none(),
            py::arg("diffuse") = py::make_tuple(0.8, 0.8, 0.8, 1.0), py::arg("specular") = py::make_tuple(0, 0, 0),
            py::arg("shininess") = 0.0f, py::arg("transform") = py::none(), py::arg("colours") = py::none(),
            py::arg("material") = py::none(), py::arg("shading") = "", py::arg("translate") = py::none(),
            py::arg("rotate") = py::none(), py::arg("scale") = py::none(), py::arg("uvs") = py::none(),
            py::arg("texture") = py::none(), py::arg("texture_wrap") = "repeat",
            "Add an object from (N, 3) float positions and (M, 3) integer triangles (counter-clockwise = front); "
            "colours, an (N, 3) or (N, 4) array, replace the material's ambient and diffuse per vertex "
            "(glColorMaterial(GL_AMBIENT_AND_DIFFUSE)); material (a Material) replaces diffuse/specular/shininess; "
            "shading (flat, gouraud, phong) overrides the scene's; translate, rotate (degrees, axis) and scale "
            "make the transform as in a scene file (T * R * S), or transform gives the 4x4 matrix; "
            "uvs, an (N, 2) array, are texture coordinates (t = 0 at the image's bottom row) and texture, an "
            "(H, W, 3) or (H, W, 4) array with row 0 the image's top (as read_image gives it), the "
            "material's texture (uint8: 8-bit texels, c / 255; else float), wrapped by texture_wrap (repeat, "
            "clamp_to_edge, mirrored_repeat).");
}

}  // namespace clshade_py
