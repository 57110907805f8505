// py_scene_types.cpp: clshade.Camera, Light and Material, each field checked where it is
// received with the scene file's rules (validate_camera, validate_light,
// validate_material). Light's and Material's fields come from their tables
// (CLSHADE_LIGHT_FIELDS, CLSHADE_MATERIAL_FIELDS).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>

#include "py_convert.hpp"

namespace py = pybind11;
using namespace clshade;

namespace clshade_py {
namespace {

void check_camera(const Camera& c) { validate_camera(c, "camera"); }
void check_light(const Light& l) { validate_light(l, "light"); }
void check_material(const Material& m) { validate_material(m, "material"); }

// A value of T changed by `set`, kept only if it passes `check` (which throws).
template <typename T, typename Set, typename Check>
void checked_set(T& value, Set set, Check check) {
    T copy = value;
    set(copy);
    check(copy);
    value = copy;
}

// A read-write vector property of T, checked after every assignment.
template <int N, typename T, typename Check>
void vector_property(py::class_<T>& c, const char* name, glm::vec<N, float> T::*field, Check check, const char* doc) {
    c.def_property(
        name, [field](const T& t) { return tuple(t.*field); },
        [field, name, check](T& t, const py::object& v) {
            checked_set(
                t,
                [&](T& x) {
                    if constexpr (N == 3)
                        x.*field = vec3(v, name);
                    else
                        x.*field = colour(v, name);
                },
                check);
        },
        doc);
}

template <typename T, typename Check>
void float_property(py::class_<T>& c, const char* name, float T::*field, Check check, const char* doc) {
    c.def_property(
        name, [field](const T& t) { return t.*field; },
        [field, check](T& t, float v) {
            checked_set(
                t, [&](T& x) { x.*field = v; }, check);
        },
        doc);
}

std::string repr3(const glm::vec3& v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

std::string repr4(const glm::vec4& v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ", " << v.w << ")";
    return s.str();
}

// A field for __repr__.
std::string repr_of(const glm::vec4& v) { return repr4(v); }
float repr_of(float v) { return v; }

void bind_camera(py::module_& m) {
    py::class_<Camera> c(m, "Camera", "A gluLookAt camera with a gluPerspective projection.");
    c.def(py::init([](const py::object& eye, const py::object& target, const py::object& up, float fovy, float near,
                      float far) {
              Camera k;
              k.eye = vec3(eye, "eye");
              k.target = vec3(target, "target");
              k.up = vec3(up, "up");
              k.fovy = fovy;
              k.near = near;
              k.far = far;
              check_camera(k);
              return k;
          }),
          py::arg("eye") = tuple(Camera{}.eye), py::arg("target") = tuple(Camera{}.target),
          py::arg("up") = tuple(Camera{}.up), py::arg("fovy") = Camera{}.fovy, py::arg("near") = Camera{}.near,
          py::arg("far") = Camera{}.far);
    vector_property<3>(c, "eye", &Camera::eye, check_camera, "The eye point, world space.");
    vector_property<3>(c, "target", &Camera::target, check_camera, "The point looked at.");
    vector_property<3>(c, "up", &Camera::up, check_camera, "The up direction (not parallel to the view).");
    float_property(c, "fovy", &Camera::fovy, check_camera, "Vertical field of view, degrees, (0, 180).");
    float_property(c, "near", &Camera::near, check_camera, "Near plane distance, > 0.");
    float_property(c, "far", &Camera::far, check_camera, "Far plane distance, > near.");
    c.def("__repr__", [](const Camera& k) {
        std::ostringstream s;
        s << "Camera(eye=" << repr3(k.eye) << ", target=" << repr3(k.target) << ", up=" << repr3(k.up)
          << ", fovy=" << k.fovy << ", near=" << k.near << ", far=" << k.far << ")";
        return s.str();
    });
}

// The fields of CLSHADE_LIGHT_FIELDS and CLSHADE_MATERIAL_FIELDS, by kind: the
// constructor's parameter, its value from Python and its default, and the property.
#define CLSHADE_PY_PARAM_Colour const py::object&
#define CLSHADE_PY_PARAM_Vec3 const py::object&
#define CLSHADE_PY_PARAM_Vec4 const py::object&
#define CLSHADE_PY_PARAM_Float float
glm::vec4 from_Colour(const py::object& v, const char* what) { return colour(v, what); }
glm::vec4 from_Vec4(const py::object& v, const char* what) {
    std::vector<float> n = numbers(v, 4, 4, what);
    return glm::vec4(n[0], n[1], n[2], n[3]);
}
glm::vec3 from_Vec3(const py::object& v, const char* what) { return vec3(v, what); }
float from_Float(float v, const char*) { return v; }
template <int N>
py::tuple default_of(const glm::vec<N, float>& v) {
    return tuple(v);
}
float default_of(float v) { return v; }
template <typename T, typename Check>
void field_property(py::class_<T>& c, const char* name, glm::vec4 T::*field, Check check, const char* doc) {
    vector_property<4>(c, name, field, check, doc);
}
template <typename T, typename Check>
void field_property(py::class_<T>& c, const char* name, glm::vec3 T::*field, Check check, const char* doc) {
    vector_property<3>(c, name, field, check, doc);
}
template <typename T, typename Check>
void field_property(py::class_<T>& c, const char* name, float T::*field, Check check, const char* doc) {
    float_property(c, name, field, check, doc);
}
#define CLSHADE_PY_FIELD_PARAM(name, kind, ...) CLSHADE_PY_PARAM_##kind name,
#define CLSHADE_PY_FIELD_SET(name, kind, ...) to.name = from_##kind(name, #name);
#define CLSHADE_PY_FIELD_ARG(name, ...) py::arg(#name) = default_of(d.name),

void bind_light(py::module_& m) {
    py::class_<Light> c(m, "Light", "An OpenGL light (glLight), in world or eye space.");
    const Light d;
    c.def(py::init([](CLSHADE_LIGHT_FIELDS(CLSHADE_PY_FIELD_PARAM) const std::string& space) {
              Light to;
              CLSHADE_LIGHT_FIELDS(CLSHADE_PY_FIELD_SET)
              if (space == "eye")
                  to.space = LightSpace::Eye;
              else if (space != "world")
                  throw InputError("space: \"" + space + "\" is not a light space; allowed: world, eye");
              check_light(to);
              return to;
          }),
          CLSHADE_LIGHT_FIELDS(CLSHADE_PY_FIELD_ARG) py::arg("space") = "world",
          "position: (x, y, z, w), w = 0 directional (towards the light); space \"eye\" fixes the light to the "
          "viewer (glLight with an identity modelview). docs/scene-format.md has every field's range.");
#define CLSHADE_PY_FIELD_PROPERTY(name, kind, init, what) field_property(c, #name, &Light::name, check_light, what);
    CLSHADE_LIGHT_FIELDS(CLSHADE_PY_FIELD_PROPERTY)
#undef CLSHADE_PY_FIELD_PROPERTY
    c.def_property_readonly(
        "space", [](const Light& l) { return l.space == LightSpace::Eye ? "eye" : "world"; }, "\"world\" or \"eye\".");
    c.def("__repr__", [](const Light& l) {
        std::ostringstream s;
        s << "Light(position=" << repr4(l.position) << ", diffuse=" << repr4(l.diffuse)
          << ", specular=" << repr4(l.specular) << ", spot_cutoff=" << l.spot_cutoff << ", space='"
          << (l.space == LightSpace::Eye ? "eye" : "world") << "')";
        return s.str();
    });
}

MaterialModel material_model(const std::string& s) {
    if (s == "blinn-phong") return MaterialModel::BlinnPhong;
    if (s == "pbr") return MaterialModel::Pbr;
    throw InputError("model: \"" + s + "\" is not a material model; allowed: blinn-phong, pbr");
}
const char* model_name(MaterialModel m) { return m == MaterialModel::Pbr ? "pbr" : "blinn-phong"; }

void bind_material(py::module_& m) {
    py::class_<Material> c(m, "Material",
                           "A material, front and back: OpenGL's glMaterial (model \"blinn-phong\") or glTF's "
                           "metallic-roughness (model \"pbr\": base_colour, metallic, roughness, emission).");
    const Material d;
    c.def(py::init([](CLSHADE_MATERIAL_FIELDS(CLSHADE_PY_FIELD_PARAM) CLSHADE_PBR_FIELDS(CLSHADE_PY_FIELD_PARAM)
                          std::optional<float>
                              alpha,
                      const std::string& model) {
              Material to;
              CLSHADE_MATERIAL_FIELDS(CLSHADE_PY_FIELD_SET)
              CLSHADE_PBR_FIELDS(CLSHADE_PY_FIELD_SET)
              to.model = material_model(model);
              if (alpha) (to.model == MaterialModel::Pbr ? to.base_colour : to.diffuse).a = *alpha;
              check_material(to);
              return to;
          }),
          CLSHADE_MATERIAL_FIELDS(CLSHADE_PY_FIELD_ARG) CLSHADE_PBR_FIELDS(CLSHADE_PY_FIELD_ARG) py::arg("alpha") =
              py::none(),
          py::arg("model") = "blinn-phong",
          "Colours are RGB or RGBA; alpha (if given) sets the diffuse alpha (PBR: the base colour's), which is the "
          "output alpha. docs/scene-format.md has every field's range and the PBR contract.");
#define CLSHADE_PY_FIELD_PROPERTY(name, kind, init, what) \
    field_property(c, #name, &Material::name, check_material, what);
    CLSHADE_MATERIAL_FIELDS(CLSHADE_PY_FIELD_PROPERTY)
    CLSHADE_PBR_FIELDS(CLSHADE_PY_FIELD_PROPERTY)
#undef CLSHADE_PY_FIELD_PROPERTY
    c.def_property(
        "model", [](const Material& k) { return model_name(k.model); },
        [](Material& k, const std::string& v) { k.model = material_model(v); }, "\"blinn-phong\" or \"pbr\".");
    c.def("__repr__", [](const Material& k) {
        std::ostringstream s;
        s << "Material(model='" << model_name(k.model) << "', ";
        const char* sep = "";
#define CLSHADE_PY_FIELD_REPR(name, ...)      \
    s << sep << #name "=" << repr_of(k.name); \
    sep = ", ";
        if (k.model == MaterialModel::Pbr) {
            s << "emission=" << repr_of(k.emission);
            sep = ", ";
            CLSHADE_PBR_FIELDS(CLSHADE_PY_FIELD_REPR)
        } else {
            CLSHADE_MATERIAL_FIELDS(CLSHADE_PY_FIELD_REPR)
        }
#undef CLSHADE_PY_FIELD_REPR
        s << ")";
        return s.str();
    });
}
#undef CLSHADE_PY_FIELD_PARAM
#undef CLSHADE_PY_FIELD_SET
#undef CLSHADE_PY_FIELD_ARG

}  // namespace

void bind_scene_types(py::module_& m) {
    bind_camera(m);
    bind_light(m);
    bind_material(m);
}

}  // namespace clshade_py
