// validate.cpp: the scene format's allowed values, checked before anything is
// uploaded. Messages use the JSON paths of docs/scene-format.md.
#include <cmath>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"
#include "shared/limits.h"

static_assert(clshade::kMaxImageSize == CLS_MAX_IMAGE_SIZE, "the public limit is the kernels' limit");

namespace clshade {
namespace {

[[noreturn]] void bad(const std::string& path, const std::string& what) { throw InputError(path + ": " + what); }

template <int N>
void finite(const glm::vec<N, float>& v, const std::string& path) {
    for (int i = 0; i < N; ++i) {
        if (!std::isfinite(v[i])) bad(path, "component " + std::to_string(i) + " is not a finite number");
    }
}

// A float field: its range (below) says what it allows, NaN included.
void finite(float, const std::string&) {}

void range(double v, double lo, double hi, const std::string& path) {
    if (!(v >= lo && v <= hi)) bad(path, num(v) + " is out of range; allowed: [" + num(lo) + ", " + num(hi) + "]");
}

// A texture (scenes built in code are held to the import's rules); path names it.
void check_texture(const Texture& t, const std::string& path) {
    if (t.width < 1 || t.height < 1 || t.width > kMaxTextureSize || t.height > kMaxTextureSize ||
        uint64_t(t.width) * uint64_t(t.height) > kMaxTextureTexels) {
        bad(path, t.source + " is " + std::to_string(t.width) + " x " + std::to_string(t.height) +
                      " texels; allowed: 1.." + std::to_string(kMaxTextureSize) + " on a side, at most " +
                      std::to_string(kMaxTextureTexels) + " texels");
    }
    if (!t.texels.empty() && !t.rgba8.empty()) {
        bad(path, t.source + ": both texels (float) and rgba8 (8-bit) are set; a texture holds one");
    }
    if (t.count() != size_t(t.width) * size_t(t.height)) {
        bad(path, t.source + ": " + std::to_string(t.count()) + " texels for " + std::to_string(t.width) + " x " +
                      std::to_string(t.height));
    }
    for (size_t i = 0; i < t.texels.size(); ++i)
        for (int c = 0; c < 4; ++c)
            if (!(std::fabs(t.texels[i][c]) <= kMaxTexelValue)) {
                bad(path, t.source + ": texel " + std::to_string(i) + " channel " + std::to_string(c) + " is " +
                              std::to_string(t.texels[i][c]) + "; allowed: finite, at most 65504 in magnitude");
            }
    for (Wrap w : {t.wrap_s, t.wrap_t})
        if (w != Wrap::Repeat && w != Wrap::ClampToEdge && w != Wrap::MirroredRepeat) bad(path, "bad wrap mode");
}

// A material's textures and alpha test.
void check_texture(const Material& m, const std::string& path) {
    if (!std::isfinite(m.alpha_cutoff)) bad(path + ".alpha_cutoff", "is not a finite number");
    if (m.texture) check_texture(*m.texture, path + ".texture");
    const std::pair<const std::shared_ptr<const Texture>*, const char*> pbr[] = {
        {&m.metallic_roughness_texture, ".metallic_roughness_texture"},
        {&m.emissive_texture, ".emissive_texture"},
        {&m.occlusion_texture, ".occlusion_texture"}};
    for (const auto& [texture, name] : pbr)
        if (*texture) check_texture(**texture, path + name);
}

// An optional per-vertex attribute: none, or one finite value per position.
template <typename V>
void check_per_vertex(const Mesh& m, const std::vector<V>& values, const std::string& what, const std::string& path) {
    if (!values.empty() && values.size() != m.positions.size()) {
        bad(path, m.source + ": " + std::to_string(values.size()) + " " + what + "s for " +
                      std::to_string(m.positions.size()) + " positions");
    }
    for (size_t v = 0; v < values.size(); ++v)
        finite(values[v], path + ": " + m.source + ": " + what + " " + std::to_string(v));
}

void check_mesh(const Mesh& m, const std::string& path) {
    if (m.triangles.empty()) bad(path, m.source + " has no triangles (it is empty or holds only points or lines)");
    if (m.normals.size() != m.positions.size()) {
        bad(path, m.source + ": " + std::to_string(m.normals.size()) + " normals for " +
                      std::to_string(m.positions.size()) + " positions");
    }
    check_per_vertex(m, m.colours, "vertex colour", path);
    check_per_vertex(m, m.uvs, "texture coordinate", path);
    for (const MeshPart& p : m.parts) {
        if (p.vertex_colours && m.colours.empty())
            bad(path, m.source + ": a part has vertex colours but the mesh has none");
        check_texture(p.material, path + ": " + m.source + ": a part's material");
    }
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            if (m.triangles[t][k] >= m.positions.size()) {
                bad(path, m.source + ": triangle " + std::to_string(t) + " uses vertex " +
                              std::to_string(m.triangles[t][k]) + " but there are only " +
                              std::to_string(m.positions.size()) + " vertices");
            }
        }
    }
}

// A camera's or a point light's point within +-kMaxViewCoordinate.
void within_view(const glm::dvec3& v, const std::string& path) {
    for (int k = 0; k < 3; ++k) {
        if (std::fabs(v[k]) > kMaxViewCoordinate) {
            bad(path, "component " + std::to_string(k) + " is " + num(v[k]) + "; allowed: within +-" +
                          num(kMaxViewCoordinate));
        }
    }
}

}  // namespace

void check_world_coordinates(const Object& o, const std::string& path) {
    if (!o.mesh) return;
    const glm::dmat4 world(o.world_from_object);
    const std::vector<glm::vec3>& positions = o.mesh->positions;
    for (size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3& p = positions[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;  // culled
        const glm::dvec3 w = glm::dvec3(world * glm::dvec4(p, 1.0));
        for (int k = 0; k < 3; ++k) {
            if (!(std::fabs(w[k]) <= kMaxCoordinate)) {
                bad(path, o.mesh->source + ": vertex " + std::to_string(v) + " lies at " + num(w[k]) +
                              " (world space, component " + std::to_string(k) +
                              "); clshade renders coordinates within +-" + num(kMaxCoordinate) +
                              ", beyond which float's squared lengths overflow: scale the model down or move it");
            }
        }
    }
}

MeshCensus mesh_census(const Mesh& m) {
    MeshCensus c;
    for (const glm::uvec3& t : m.triangles) {
        if (t.x >= m.positions.size() || t.y >= m.positions.size() || t.z >= m.positions.size()) continue;
        glm::vec3 a = m.positions[t.x], b = m.positions[t.y], d = m.positions[t.z];
        bool ok = true;
        for (int i = 0; i < 3; ++i) ok &= std::isfinite(a[i]) && std::isfinite(b[i]) && std::isfinite(d[i]);
        if (!ok)
            ++c.nonfinite;
        else if (glm::cross(b - a, d - a) == glm::vec3(0.0f))
            ++c.zero_area;
        else
            ++c.drawable;
    }
    return c;
}

void add_mesh_warnings(const Mesh& mesh, const std::string& path, std::vector<std::string>& out) {
    std::string warning = mesh_warning(mesh);
    if (!warning.empty()) out.push_back(path + ": " + warning);
    out.insert(out.end(), mesh.warnings.begin(), mesh.warnings.end());
}

std::string mesh_warning(const Mesh& m) {
    MeshCensus c = mesh_census(m);
    if (c.nonfinite + c.zero_area == 0) return "";
    return std::to_string(c.nonfinite) + " triangle(s) with NaN/Inf vertices and " + std::to_string(c.zero_area) +
           " of zero area will be culled";
}

void validate_camera(const Camera& c, const std::string& path) {
    finite(c.eye, path + ".eye");
    finite(c.target, path + ".target");
    within_view(glm::dvec3(c.eye), path + ".eye");
    within_view(glm::dvec3(c.target), path + ".target");
    finite(c.up, path + ".up");
    if (!(c.fovy > 0.0f && c.fovy < 180.0f))
        bad(path + ".fovy", num(c.fovy) + " is out of range; allowed: (0, 180) degrees");
    if (!(c.near > 0.0f)) bad(path + ".near", num(c.near) + " is out of range; allowed: > 0");
    if (!(c.far > c.near) || !std::isfinite(c.far)) {
        bad(path + ".far", num(c.far) + " must be finite and greater than near (" + num(c.near) + ")");
    }
    glm::vec3 dir = c.target - c.eye;
    if (glm::length(dir) == 0.0f) bad(path + ".target", "equals " + path + ".eye; the view direction is undefined");
    if (glm::length(glm::cross(dir, c.up)) == 0.0f) bad(path + ".up", "is zero or parallel to the view direction");
}

void validate_light(const Light& l, const std::string& path) {
    const std::string p = path + ".";
#define CLSHADE_FIELD_FINITE(name, ...) finite(l.name, p + #name);
    CLSHADE_LIGHT_FIELDS(CLSHADE_FIELD_FINITE)
#undef CLSHADE_FIELD_FINITE
    if (l.position == glm::vec4(0.0f)) bad(p + "position", "is all zero; a direction or a point is needed");
    if (l.position.w != 0.0f) within_view(glm::dvec3(l.position) / double(l.position.w), p + "position");
    for (int k = 0; k < 3; ++k) {
        if (!(l.attenuation[k] >= 0.0f))
            bad(p + "attenuation",
                "component " + std::to_string(k) + " is " + num(l.attenuation[k]) + "; allowed: >= 0");
    }
    if (l.attenuation == glm::vec3(0.0f)) bad(p + "attenuation", "all three are 0; at least one must be > 0");
    if (!((l.spot_cutoff >= 0.0f && l.spot_cutoff <= 90.0f) || l.spot_cutoff == 180.0f)) {
        bad(p + "spot_cutoff", num(l.spot_cutoff) + " is out of range; allowed: [0, 90] or exactly 180");
    }
    if (l.spot_cutoff != 180.0f && glm::length(l.spot_direction) == 0.0f)
        bad(p + "spot_direction", "is zero for a spotlight");
    range(l.spot_exponent, 0, 128, p + "spot_exponent");
}

void validate_material(const Material& m, const std::string& path) {
    const std::string p = path + ".";
#define CLSHADE_FIELD_FINITE(name, ...) finite(m.name, p + #name);
    CLSHADE_MATERIAL_FIELDS(CLSHADE_FIELD_FINITE)
    CLSHADE_PBR_FIELDS(CLSHADE_FIELD_FINITE)
#undef CLSHADE_FIELD_FINITE
    range(m.shininess, 0, 128, p + "shininess");
    if (m.model != MaterialModel::BlinnPhong && m.model != MaterialModel::Pbr) bad(p + "model", "bad material model");
    for (int k = 0; k < 4; ++k) {
        const TextureTransform& t = m.transforms[k];
        const std::string at = p + "transforms[" + std::to_string(k) + "]";
        finite(glm::vec4(t.offset, t.scale), at);
        if (!std::isfinite(t.rotation)) bad(at + ".rotation", "is not a finite number");
    }
    range(m.metallic, 0, 1, p + "metallic");
    range(m.roughness, 0, 1, p + "roughness");
    range(m.occlusion_strength, 0, 1, p + "occlusion_strength");
}

glm::mat4 make_transform(const glm::vec3& translate, const glm::vec4& rotate, const glm::vec3& scale) {
    const glm::vec3 axis(rotate.y, rotate.z, rotate.w);
    if (rotate.x != 0.0f && glm::length(axis) == 0.0f) throw InputError("rotate: rotation axis is zero");
    glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
    if (rotate.x != 0.0f) m = glm::rotate(m, glm::radians(rotate.x), glm::normalize(axis));
    return glm::scale(m, scale);
}

void validate_scene(const Scene& s) {
    range(s.image.width, 1, kMaxImageSize, "image.width");
    range(s.image.height, 1, kMaxImageSize, "image.height");
    finite(s.image.background, "image.background");
    if (s.image.colour_space != ColourSpace::Auto && s.image.colour_space != ColourSpace::Linear &&
        s.image.colour_space != ColourSpace::Srgb)
        bad("image.colour_space", "bad colour space");
    const int n = s.image.samples;
    if (n != 1 && n != 2 && n != 4 && n != 8 && n != 16)
        bad("image.samples", std::to_string(n) + " is not a sample count; allowed: 1, 2, 4, 8, 16");
    validate_camera(s.camera, "camera");
    finite(s.light_model.ambient, "light_model.ambient");
    for (size_t i = 0; i < s.lights.size(); ++i) validate_light(s.lights[i], "lights[" + std::to_string(i) + "]");
    // Vertex indices and triangle ids are 32-bit, 0xFFFFFFFF meaning "none".
    uint64_t vertices = 0, triangles = 0;
    for (const Object& o : s.objects) {
        if (!o.mesh) continue;
        vertices += o.mesh->positions.size();
        triangles += o.mesh->triangles.size();
    }
    if (vertices >= 0xFFFFFFFFull || triangles >= 0xFFFFFFFFull) {
        bad("objects", "the scene has " + std::to_string(vertices) + " vertices and " + std::to_string(triangles) +
                           " triangles; at most 4294967294 of each");
    }
    for (size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        std::string p = "objects[" + std::to_string(i) + "].";
        for (int k = 0; k < 4; ++k) finite(o.world_from_object[k], p + "transform");
        validate_material(o.material, p + "material");
        check_texture(o.material, p + "material");
        if (!o.mesh) bad(p + "mesh", "no mesh");
        check_mesh(*o.mesh, p + "mesh");
        check_world_coordinates(o, p + "mesh");
    }
}

Shading parse_shading(const std::string& s) {
    const std::pair<const char*, Shading> names[] = {
        {"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}};
    return value_named(s, names, "a shading mode");
}

UpAxis parse_up_axis(const std::string& s) {
    const std::pair<const char*, UpAxis> names[] = {{"+x", UpAxis::PosX}, {"-x", UpAxis::NegX}, {"+y", UpAxis::PosY},
                                                    {"-y", UpAxis::NegY}, {"+z", UpAxis::PosZ}, {"-z", UpAxis::NegZ}};
    return value_named(s, names, "an axis");
}

Normals parse_normals(const std::string& s) {
    const std::pair<const char*, Normals> names[] = {
        {"auto", Normals::Auto}, {"file", Normals::File}, {"smooth", Normals::Smooth}, {"flat", Normals::Flat}};
    return value_named(s, names, "a normals mode");
}

const char* to_string(Shading s) {
    switch (s) {
        case Shading::Flat:
            return "flat";
        case Shading::Gouraud:
            return "gouraud";
        default:
            return "phong";
    }
}

}  // namespace clshade
