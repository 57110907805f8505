// scene_objects.cpp: a scene file's objects: their transforms (a matrix, or translate,
// rotate and scale) and meshes, a built-in primitive with its tessellation keys or a
// mesh file loaded through load_mesh. Errors name the file and the JSON path.
#include <cmath>
#include <filesystem>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"
#include "scene/scene_json.hpp"

namespace clshade {
namespace {

// A primitive's tessellation factor: a whole number of at least `lo`; the total it
// makes with the other factor is checked by make_*.
int count_param(const Node& n, const char* key, int def, int lo) {
    if (!n.has(key)) return def;
    int v = n[key].integer();
    if (v < lo) n[key].fail(std::to_string(v) + " is out of range; at least " + std::to_string(lo));
    return v;
}

float size_param(const Node& n, const char* key, float def) {
    if (!n.has(key)) return def;
    double v = n[key].number();
    if (!(v > 0.0 && v <= std::numeric_limits<float>::max())) {
        n[key].fail(n[key].raw().dump() + " is out of range; allowed: > 0 (and a finite float)");
    }
    return float(v);
}

// make_* with its InputError (a tessellation too large) under the object's JSON path.
template <typename F>
std::shared_ptr<const Mesh> build(const Node& n, F make) {
    return with_prefix(n.where(), [&] { return std::make_shared<Mesh>(make()); });
}

std::shared_ptr<const Mesh> parse_primitive(const Node& n) {
    if (!n.has("primitive")) n.fail("a mesh object needs \"primitive\" (sphere, torus, plane, cube)");
    std::string kind = n["primitive"].string();
    if (kind == "sphere") {
        n.expect_object({"primitive", "radius", "segments", "rings"});
        float radius = size_param(n, "radius", 1.0f);
        int segments = count_param(n, "segments", 32, 3), rings = count_param(n, "rings", 16, 2);
        return build(n, [&] { return make_sphere(radius, segments, rings); });
    }
    if (kind == "torus") {
        n.expect_object({"primitive", "major_radius", "minor_radius", "segments", "rings"});
        float major = size_param(n, "major_radius", 1.0f), minor = size_param(n, "minor_radius", 0.25f);
        int segments = count_param(n, "segments", 48, 3), rings = count_param(n, "rings", 24, 3);
        return build(n, [&] { return make_torus(major, minor, segments, rings); });
    }
    if (kind == "plane") {
        n.expect_object({"primitive", "size", "divisions"});
        glm::vec2 size(2.0f), div(1.0f);
        optional(n, "size", size, [&](const Node& v) { return v.vec<2>(size, 2); });
        if (!(size.x > 0 && size.y > 0)) n["size"].fail("both sizes must be > 0");
        optional(n, "divisions", div, [&](const Node& v) { return v.vec<2>(div, 2); });
        for (int i = 0; i < 2; ++i) {
            if (div[i] != std::floor(div[i]) || div[i] < 1 || div[i] > float(kMaxPrimitiveTriangles)) {
                n["divisions"].fail("each must be a whole number of at least 1");
            }
        }
        return build(n, [&] { return make_plane(size.x, size.y, int(div.x), int(div.y)); });
    }
    if (kind == "cube") {
        n.expect_object({"primitive", "size"});
        return std::make_shared<Mesh>(make_cube(size_param(n, "size", 2.0f)));
    }
    n["primitive"].fail("unknown primitive " + quote(kind) + "; allowed: sphere, torus, plane, cube");
}

}  // namespace

glm::mat4 parse_transform(const Node& n) {
    n.expect_object({"translate", "rotate", "scale", "matrix"});
    if (n.has("matrix")) {
        if (n.has("translate") || n.has("rotate") || n.has("scale")) {
            n.fail("give either \"matrix\" or translate/rotate/scale, not both");
        }
        Node m = n["matrix"];
        if (m.array_size() != 16) m.fail("expected 16 numbers (column-major), got " + std::to_string(m.array_size()));
        float v[16];
        for (size_t i = 0; i < 16; ++i) v[i] = float(m[i].number());
        return glm::make_mat4(v);
    }
    glm::vec3 t(0.0f), s(1.0f);
    glm::vec4 r(0, 0, 1, 0);
    optional(n, "translate", t, [&](const Node& v) { return v.vec<3>(t, 3); });
    optional(n, "rotate", r, [&](const Node& v) { return v.vec<4>(r, 4); });
    optional(n, "scale", s, [&](const Node& v) { return v.vec<3>(s, 3); });
    return with_prefix(n.where(), [&] { return make_transform(t, r, s); });
}

// An object's mesh: a primitive, or a file read with the object's "up", "normals" and
// "crease_angle" (which only mesh files take).
std::shared_ptr<const Mesh> parse_mesh(const Node& o, const std::string& base_dir, const std::string& asset_root,
                                       std::vector<std::string>& warnings, const std::string& file) {
    const Node n = o["mesh"];
    if (n.raw().is_object()) {
        for (const char* key : {"up", "normals", "crease_angle"})
            if (o.has(key)) o[key].fail("only mesh files take this key, not primitives");
        return parse_primitive(n);
    }
    MeshOptions options;
    options.asset_root = asset_root;
    if (o.has("up")) options.up = named(o["up"], parse_up_axis);
    if (o.has("normals")) options.normals = named(o["normals"], parse_normals);
    if (o.has("crease_angle")) {
        double a = o["crease_angle"].number();
        if (!(a >= 0.0 && a <= 180.0))
            o["crease_angle"].fail(o["crease_angle"].raw().dump() + " is out of range; allowed: [0, 180] degrees");
        options.crease_angle = float(a);
    }
    std::string rel = n.string();
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    Mesh mesh = with_prefix(file + ": " + n.path(), [&] { return load_mesh(p.string(), options); });
    add_mesh_warnings(mesh, p.string(), warnings);
    return std::make_shared<Mesh>(std::move(mesh));
}

}  // namespace clshade
