// framing.cpp: what it takes to render a model file with no scene file: the scene's
// bounding box, a camera framed on it, the default light rig and the default scene.
#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {

Bounds scene_bounds(const Scene& scene) {
    // The world-space points that triangles use and that are finite.
    std::vector<glm::vec3> points;
    for (const Object& o : scene.objects) {
        if (!o.mesh) continue;
        const Mesh& m = *o.mesh;
        std::vector<char> used(m.positions.size(), 0);
        for (const glm::uvec3& t : m.triangles)
            for (int k = 0; k < 3; ++k)
                if (t[k] < used.size()) used[t[k]] = 1;
        for (size_t i = 0; i < m.positions.size(); ++i) {
            glm::vec3 p = glm::vec3(o.world_from_object * glm::vec4(m.positions[i], 1.0f));
            if (used[i] && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) points.push_back(p);
        }
    }
    Bounds b;
    for (const glm::vec3& p : points) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
    for (const glm::vec3& p : points) b.radius = std::max(b.radius, glm::length(p - b.centre()));
    return b;
}

Camera frame_camera(const Scene& scene, const Framing& f) {
    if (!(f.elevation > -90.0f && f.elevation < 90.0f)) {
        throw InputError("elevation: " + std::to_string(f.elevation) + " is out of range; allowed: (-90, 90) degrees");
    }
    if (!std::isfinite(f.azimuth)) throw InputError("azimuth: expected a finite number of degrees");
    if (!(f.fovy > 0.0f && f.fovy < 180.0f)) {
        throw InputError("fovy: " + std::to_string(f.fovy) + " is out of range; allowed: (0, 180) degrees");
    }
    for (size_t i = 0; i < scene.objects.size(); ++i)
        check_world_coordinates(scene.objects[i], "objects[" + std::to_string(i) + "].mesh");
    const Bounds b = scene_bounds(scene);
    if (b.empty()) throw InputError("nothing to frame: the scene has no finite vertex");
    // A point or a flat speck still gets a sphere to frame.
    const double r = 1.05 * std::max(double(b.radius), 1e-6 * std::max(1.0, double(glm::length(b.centre()))));
    const glm::dvec3 target = f.target ? glm::dvec3(*f.target) : glm::dvec3(b.centre());
    // The narrower field of view: vertical, or horizontal when the image is taller than wide.
    const double half_v = glm::radians(double(f.fovy)) / 2.0;
    const double aspect = double(scene.image.width) / double(scene.image.height);
    const double half = std::min(half_v, std::atan(std::tan(half_v) * aspect));
    glm::dvec3 eye;
    if (f.eye) {
        eye = glm::dvec3(*f.eye);
    } else {
        const double az = glm::radians(double(f.azimuth)), el = glm::radians(double(f.elevation));
        const glm::dvec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
        eye = target + dir * (r / std::sin(half));
    }
    const double distance = glm::length(eye - glm::dvec3(b.centre()));
    Camera c;
    c.eye = glm::vec3(eye);
    c.target = glm::vec3(target);
    c.up = glm::vec3(0, 1, 0);
    c.fovy = f.fovy;
    c.far = float(distance + r);
    c.near = float(std::max(distance - r, 1e-4 * (distance + r)));
    // What float cannot hold is the framing's doing, not a camera the user gave.
    auto within = [](const glm::dvec3& v) {
        return std::fabs(v.x) <= kMaxViewCoordinate && std::fabs(v.y) <= kMaxViewCoordinate &&
               std::fabs(v.z) <= kMaxViewCoordinate;
    };
    for (const auto& [given, name] : {std::make_pair(f.eye, "eye"), std::make_pair(f.target, "target")}) {
        if (given && !within(glm::dvec3(*given)))
            throw InputError(std::string(name) + ": lies beyond +-" + num(kMaxViewCoordinate) + ", float's reach");
    }
    const bool in_float = std::isfinite(c.far) && within(eye) && within(target);
    if (!in_float || !(c.far > c.near)) {
        throw InputError("fovy: " + num(f.fovy) + " is too narrow to frame the scene: the framed camera would stand " +
                         num(distance) + " from the scene's centre (its bounding radius " + num(r) + "), " +
                         (in_float ? "too far for float depth to tell near from far"
                                   : "beyond +-" + num(kMaxViewCoordinate) + ", float's reach"));
    }
    if (glm::length(c.target - c.eye) == 0.0f)
        throw InputError("eye: equals the target; the view direction is undefined");
    if (glm::length(glm::cross(c.target - c.eye, c.up)) == 0.0f) {
        throw InputError("eye: straight above or below the target; the up axis (+Y) is parallel to the view direction");
    }
    return c;
}

std::vector<Light> default_lights() {
    auto light = [](glm::vec3 towards, float diffuse, float specular) {
        Light l;
        l.space = LightSpace::Eye;
        l.position = glm::vec4(glm::normalize(towards), 0.0f);
        l.diffuse = glm::vec4(glm::vec3(diffuse), 1.0f);
        l.specular = glm::vec4(glm::vec3(specular), 1.0f);
        return l;
    };
    return {light({-0.5f, 0.6f, 1.0f}, 0.75f, 0.5f),    // key: upper left, in front
            light({0.7f, 0.1f, 0.5f}, 0.3f, 0.0f),      // fill: right, low
            light({0.2f, 0.4f, -1.0f}, 0.35f, 0.25f)};  // rim: from behind
}

Scene model_scene(const std::string& path, const MeshOptions& options) {
    Scene s;
    Object o;
    auto mesh = std::make_shared<Mesh>(load_mesh(path, options));
    if (mesh_census(*mesh).drawable == 0) {
        throw InputError(path + ": the model has no drawable triangle (every one is degenerate or not finite)");
    }
    add_mesh_warnings(*mesh, path, s.warnings);
    // The file's sides: two-sided lighting and no culling where some material is seen
    // from both sides; back faces culled where every one is front-only.
    const auto& parts = mesh->parts;
    auto all_sides = [&](Sides sides) {
        return !parts.empty() &&
               std::all_of(parts.begin(), parts.end(), [&](const MeshPart& p) { return p.material.sides == sides; });
    };
    s.light_model.two_side =
        std::any_of(parts.begin(), parts.end(), [](const MeshPart& p) { return p.material.sides == Sides::Both; });
    if (all_sides(Sides::Front)) s.cull = Cull::Back;
    o.mesh = std::move(mesh);
    o.file_materials = true;
    s.objects.push_back(o);
    s.lights = default_lights();
    s.camera = frame_camera(s);
    return s;
}

}  // namespace clshade
