// scene_buffers.cpp: Scene -> SceneBuffers and Camera -> PreparedView. Matrices are built in
// double (gluLookAt, gluPerspective) and rounded to float once.
#include "scene_buffers.hpp"

#include <cmath>
#include <cstring>

#include <algorithm>

#include "clshade/errors.hpp"
#include "scene/texture.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace clshade {
namespace {

cls_float4 f4(const glm::dvec4& v) { return cls_make_float4(float(v.x), float(v.y), float(v.z), float(v.w)); }
cls_float4 f4(const glm::vec4& v) { return cls_make_float4(v.x, v.y, v.z, v.w); }

void store(cls_float4 (&dst)[4], const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c) dst[c] = f4(m[c]);
}

// Does the object draw its mesh's parts with their own materials?
bool by_parts(const Object& o) { return o.file_materials && !o.mesh->parts.empty(); }

// The 32-bit words a texel of a texture of `format` (CLS_TEXELS_*) takes.
uint64_t words_per_texel(uint32_t format) { return format == CLS_TEXELS_RGBA8 ? 1 : 4; }

// glTF's KHR_texture_transform (uv' = T R S uv, v down) as the affine map of this
// (s, t) = (u, 1 - v) space's coordinates (ClsMaterial.uv_transform's rows), in double:
// s' = cos sx s - sin sy t + sin sy + ox, t' = sin sx s + cos sy t + 1 - cos sy - oy.
void store_uv_transform(cls_float4 (&rows)[2], const TextureTransform& t) {
    const double c = std::cos(double(t.rotation)), s = std::sin(double(t.rotation));
    const double sx = t.scale.x, sy = t.scale.y, ox = t.offset.x, oy = t.offset.y;
    rows[0] = f4(glm::dvec4(c * sx, -s * sy, s * sy + ox, 0.0));
    rows[1] = f4(glm::dvec4(s * sx, c * sy, 1.0 - c * sy - oy, 0.0));
}

// A texture's mip chain appended to the texel array (as 32-bit words, its format's),
// and its table entry.
ClsTexture add_texture(const TextureEntry& entry, std::vector<uint32_t>& words) {
    const Texture& t = *entry.texture;
    const MipChain chain = build_mip_chain(t);
    const uint32_t format = t.is_8bit() ? CLS_TEXELS_RGBA8 : CLS_TEXELS_FLOAT;
    const uint64_t stride = words_per_texel(format), count = t.is_8bit() ? chain.rgba8.size() : chain.texels.size();
    if (words.size() + count * stride > 0xFFFFFFFFull)
        throw InputError("the scene's textures have more than 2^32 words (16 GiB) of texels");
    auto wrap = [](Wrap w) {
        return w == Wrap::ClampToEdge      ? CLS_WRAP_CLAMP_TO_EDGE
               : w == Wrap::MirroredRepeat ? CLS_WRAP_MIRRORED_REPEAT
                                           : CLS_WRAP_REPEAT;
    };
    ClsTexture e{};
    e.width = uint32_t(t.width);
    e.height = uint32_t(t.height);
    e.levels = uint32_t(chain.size.size());
    e.wrap_s = wrap(t.wrap_s);
    e.wrap_t = wrap(t.wrap_t);
    e.format = format;
    e.srgb = entry.srgb;
    for (size_t l = 0; l < chain.size.size(); ++l) e.offset[l] = uint32_t(words.size() + chain.offset[l] * stride);
    const size_t first = words.size();
    words.resize(first + count * stride);
    if (t.is_8bit()) {
        for (size_t i = 0; i < count; ++i) {
            const glm::u8vec4 c = chain.rgba8[i];
            words[first + i] = uint32_t(c.r) | uint32_t(c.g) << 8 | uint32_t(c.b) << 16 | uint32_t(c.a) << 24;
        }
    } else {
        std::memcpy(&words[first], chain.texels.data(), count * sizeof(glm::vec4));
    }
    return e;
}

}  // namespace

void flatten_textures(const std::vector<TextureEntry>& table, SceneBuffers& b) {
    b.textures.clear();
    b.texels.clear();
    for (const TextureEntry& t : table) b.textures.push_back(add_texture(t, b.texels));
}

std::string TextureBudget::describe() const {
    const std::string amount =
        bytes < (uint64_t(1) << 20) ? std::to_string(bytes) + " bytes" : std::to_string(bytes >> 20) + " MiB";
    return callers ? "texture_memory's " + amount : "the device's " + amount;
}

std::vector<std::string> fit_textures(SceneBuffers& b, const std::vector<TextureEntry>& table,
                                      const TextureBudget& budget) {
    const uint64_t max_words = budget.bytes / sizeof(uint32_t);
    if (b.texels.size() <= max_words) return {};
    const size_t n = b.textures.size();
    // The words of texture i's chain from level d on (its last level: one texel).
    auto chain_from = [&](size_t i, uint32_t d) {
        const ClsTexture& t = b.textures[i];
        return uint64_t(d + 1 < t.levels ? t.offset[t.levels - 1] - t.offset[d] : 0) + words_per_texel(t.format);
    };
    std::vector<uint32_t> dropped(n, 0);
    uint64_t total = b.texels.size();
    while (total > max_words) {
        size_t pick = n;
        uint64_t largest = 0;
        for (size_t i = 0; i < n; ++i) {
            const ClsTexture& t = b.textures[i];
            const uint64_t base = uint64_t(std::max(1u, t.width >> dropped[i])) * std::max(1u, t.height >> dropped[i]);
            if (dropped[i] + 1 < t.levels && base > largest) largest = base, pick = i;
        }
        if (pick == n) {
            const std::string why = "the scene's " + std::to_string(n) + " textures do not fit " + budget.describe() +
                                    " for textures even at 1 x 1 (4 bytes a texel at 8 bits, 16 as float)";
            if (budget.callers) throw InputError("texture_memory: " + why);
            throw DeviceError(why);
        }
        total -= chain_from(pick, dropped[pick]) - chain_from(pick, dropped[pick] + 1);
        ++dropped[pick];
    }
    std::vector<std::string> warnings;
    std::vector<uint32_t> texels;
    texels.reserve(total);
    for (size_t i = 0; i < n; ++i) {
        ClsTexture& t = b.textures[i];
        const uint32_t d = dropped[i], first = t.offset[d];
        const uint64_t count = chain_from(i, d);
        if (d > 0) {
            warnings.push_back(table[i].texture->source + ": texture downscaled from " + std::to_string(t.width) +
                               " x " + std::to_string(t.height) + " to " + std::to_string(std::max(1u, t.width >> d)) +
                               " x " + std::to_string(std::max(1u, t.height >> d)) + " to fit " + budget.describe() +
                               " for textures");
        }
        ClsTexture fitted{};
        fitted.width = std::max(1u, t.width >> d);
        fitted.height = std::max(1u, t.height >> d);
        fitted.levels = t.levels - d;
        fitted.wrap_s = t.wrap_s;
        fitted.wrap_t = t.wrap_t;
        fitted.format = t.format;
        fitted.srgb = t.srgb;
        for (uint32_t l = 0; l < fitted.levels; ++l)
            fitted.offset[l] = uint32_t(texels.size() + t.offset[d + l] - first);
        texels.insert(texels.end(), b.texels.begin() + first, b.texels.begin() + first + count);
        t = fitted;
    }
    b.texels = std::move(texels);
    return warnings;
}

SceneBuffers flatten_scene(const Scene& scene) {
    SceneBuffers b;
    std::vector<TextureEntry> textures;
    b.materials = flatten_materials(scene, &b.scene_object, &textures);
    flatten_textures(textures, b);
    uint32_t entry = 0;  // the object table's first entry of the current object
    for (const Object& object : scene.objects) {
        const Mesh& mesh = *object.mesh;
        // Each vertex's entry: its part's (parts cover the vertices in order).
        std::vector<uint32_t> vertex_entry(mesh.positions.size(), entry);
        if (by_parts(object)) {
            for (size_t k = 0; k < mesh.parts.size(); ++k) {
                const MeshPart& part = mesh.parts[k];
                for (uint32_t i = part.first_vertex;
                     i < part.first_vertex + part.vertex_count && i < vertex_entry.size(); ++i)
                    vertex_entry[i] = entry + uint32_t(k);
            }
        }
        if (by_parts(object)) {
            for (const MeshPart& part : mesh.parts) b.colour_material.push_back(part.vertex_colours);
        } else {
            b.colour_material.push_back(0);
        }
        uint32_t base = uint32_t(b.vertices.size());
        b.first_vertex.push_back(base);
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3 &p = mesh.positions[i], &n = mesh.normals[i];
            const glm::vec4 c = mesh.colours.empty() ? glm::vec4(1.0f) : mesh.colours[i];
            const glm::vec2 uv = mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i];
            b.vertices.push_back(ClsVertexIn{p.x, p.y, p.z, vertex_entry[i], n.x, n.y, n.z, 0.0f});
            b.vertex_attrs.push_back(ClsVertexAttr{f4(c), uv.x, uv.y, {0, 0}});
        }
        for (const glm::uvec3& t : mesh.triangles) {
            uint32_t e = t.x < vertex_entry.size() ? vertex_entry[t.x] : entry;
            b.triangles.push_back(ClsTriangleIn{base + t.x, base + t.y, base + t.z, e});
        }
        entry += by_parts(object) ? uint32_t(mesh.parts.size()) : 1u;
    }
    return b;
}

bool material_textured(const ClsMaterial& m) {
    return m.texture >= 0 || (material_pbr(m) && (m.metallic_roughness_texture >= 0 || m.emissive_texture >= 0 ||
                                                  m.occlusion_texture >= 0));
}

std::vector<ClsMaterial> flatten_materials(const Scene& scene, std::vector<uint32_t>* scene_object,
                                           std::vector<TextureEntry>* textures) {
    std::vector<ClsMaterial> out;
    std::vector<TextureEntry> table;  // each (texture, encoding) once, in first use
    auto add = [&](const Material& m, size_t o) {
        const bool uvs = !scene.objects[o].mesh->uvs.empty();
        auto index = [&](const std::shared_ptr<const Texture>& t, bool srgb) {
            if (!t || !uvs) return int32_t(-1);
            const TextureEntry entry{t.get(), srgb};
            const size_t at = size_t(std::find(table.begin(), table.end(), entry) - table.begin());
            if (at == table.size()) table.push_back(entry);
            return int32_t(at);
        };
        ClsMaterial c{};
        c.alpha_cutoff = m.alpha_cutoff;
        for (int k = 0; k < 4; ++k)
            store_uv_transform(c.uv_transform[k], m.model == MaterialModel::Pbr ? m.transforms[k] : TextureTransform{});
        c.metallic_roughness_texture = c.emissive_texture = c.occlusion_texture = -1;
        c.emission = f4(m.emission);
        if (m.model == MaterialModel::Pbr) {
            c.model = CLS_MODEL_PBR;
            c.diffuse = f4(m.base_colour);
            c.metallic = m.metallic;
            c.roughness = m.roughness;
            c.occlusion_strength = m.occlusion_strength;
            c.texture = index(m.texture, true);
            c.metallic_roughness_texture = index(m.metallic_roughness_texture, false);
            c.emissive_texture = index(m.emissive_texture, true);
            c.occlusion_texture = index(m.occlusion_texture, false);
        } else {
            c.model = CLS_MODEL_BLINN_PHONG;
            c.ambient = f4(m.ambient);
            c.diffuse = f4(m.diffuse);
            c.specular = f4(m.specular);
            c.shininess = m.shininess;
            c.texture = index(m.texture, false);
        }
        out.push_back(c);
        if (scene_object) scene_object->push_back(uint32_t(o));
    };
    for (size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        if (by_parts(object)) {
            for (const MeshPart& part : object.mesh->parts) add(part.material, o);
        } else {
            add(object.material, o);
        }
    }
    if (textures) *textures = std::move(table);
    return out;
}

bool srgb_output(const Scene& scene, const std::vector<ClsMaterial>& materials) {
    if (scene.image.colour_space != ColourSpace::Auto) return scene.image.colour_space == ColourSpace::Srgb;
    return std::any_of(materials.begin(), materials.end(), material_pbr);
}

bool same_meshes(const Scene& a, const Scene& b) {
    if (a.objects.size() != b.objects.size() || a.objects.empty()) return false;
    // The same meshes drawn by the same parts: the object table keeps its layout.
    for (size_t o = 0; o < a.objects.size(); ++o)
        if (a.objects[o].mesh != b.objects[o].mesh || by_parts(a.objects[o]) != by_parts(b.objects[o])) return false;
    return true;
}

PreparedView prepare_view(const Scene& scene, const Camera& cam, const SceneBuffers& buffers) {
    PreparedView prepared;
    const int w = scene.image.width, h = scene.image.height;
    glm::dmat4 eye_from_world = glm::lookAt(glm::dvec3(cam.eye), glm::dvec3(cam.target), glm::dvec3(cam.up));
    prepared.world_from_eye = glm::inverse(glm::dmat3(eye_from_world));
    prepared.clip_from_eye =
        glm::perspective(glm::radians(double(cam.fovy)), double(w) / double(h), double(cam.near), double(cam.far));

    // Does lighting need the eye position? Not for an infinite viewer and lights at
    // infinity (position.w 0, which the view's matrix keeps): phong records then hold
    // the normal only (types.h).
    prepared.params.shade_position = scene.light_model.local_viewer;
    for (const Light& l : scene.lights) prepared.params.shade_position |= l.position.w != 0.0f;
    for (const ClsMaterial& m : buffers.materials) prepared.params.shade_position |= material_pbr(m);

    // One entry per part with a material of its own: the scene object's transforms and
    // shading, the part's material.
    for (size_t e = 0; e < buffers.scene_object.size(); ++e) {
        const uint32_t o = buffers.scene_object[e];
        ClsObject obj{};
        glm::dmat4 eye_from_object = eye_from_world * glm::dmat4(scene.objects[o].world_from_object);
        store(obj.clip_from_object, prepared.clip_from_eye * eye_from_object);
        store(obj.eye_from_object, eye_from_object);
        store(obj.normal_from_object, glm::dmat4(glm::transpose(glm::inverse(glm::dmat3(eye_from_object)))));
        obj.material = uint32_t(e);
        obj.scene_object = o;
        obj.colour_material = buffers.colour_material[e];
        // PBR materials are shaded per pixel whatever the mode.
        Shading mode =
            material_pbr(buffers.materials[e]) ? Shading::Phong : scene.objects[o].shading.value_or(scene.shading);
        obj.shading = mode == Shading::Flat      ? CLS_SHADE_FLAT
                      : mode == Shading::Gouraud ? CLS_SHADE_GOURAUD
                                                 : CLS_SHADE_PHONG;
        const bool textured = material_textured(buffers.materials[e]);
        prepared.gouraud |= obj.shading == CLS_SHADE_GOURAUD;
        prepared.textured_gouraud |= obj.shading == CLS_SHADE_GOURAUD && textured;
        // The shading records are as long as the longest any object needs (types.h).
        const uint32_t record = textured                           ? CLS_RECORD_TEXTURED
                                : obj.shading == CLS_SHADE_GOURAUD ? CLS_RECORD_GOURAUD
                                : obj.shading == CLS_SHADE_FLAT    ? CLS_RECORD_FLAT
                                : obj.colour_material              ? CLS_RECORD_PHONG_COLOURED
                                : prepared.params.shade_position   ? CLS_RECORD_PHONG
                                                                   : CLS_RECORD_PHONG_NORMAL;
        prepared.params.shade_stride = std::max(prepared.params.shade_stride, record);
        prepared.objects.push_back(obj);
    }
    for (const Light& l : scene.lights) {
        ClsLight cl{};
        // Eye-space lights are already where the kernels light: the identity modelview.
        const glm::dmat4 eye_from_light = l.space == LightSpace::Eye ? glm::dmat4(1.0) : eye_from_world;
        cl.position = f4(eye_from_light * glm::dvec4(l.position));
        cl.ambient = f4(l.ambient);
        cl.diffuse = f4(l.diffuse);
        cl.specular = f4(l.specular);
        glm::dvec3 sd = glm::dmat3(eye_from_light) * glm::dvec3(l.spot_direction);
        double len = glm::length(sd);
        cl.spot_direction = f4(glm::dvec4(len > 0.0 ? sd / len : sd, 0.0));
        cl.k0 = l.attenuation.x;
        cl.k1 = l.attenuation.y;
        cl.k2 = l.attenuation.z;
        cl.spot_cos_cutoff = float(std::cos(glm::radians(double(l.spot_cutoff))));
        cl.spot_exponent = l.spot_exponent;
        cl.is_spot = l.spot_cutoff != 180.0f;
        prepared.lights.push_back(cl);
    }

    ClsView& view = prepared.params;
    view.width = uint32_t(w);
    view.height = uint32_t(h);
    view.tiles_x = uint32_t((w + CLS_TILE_SIZE - 1) / CLS_TILE_SIZE);
    view.tiles_y = uint32_t((h + CLS_TILE_SIZE - 1) / CLS_TILE_SIZE);
    view.num_vertices = uint32_t(buffers.vertices.size());
    view.num_triangles = uint32_t(buffers.triangles.size());
    view.num_lights = uint32_t(prepared.lights.size());
    view.cull = scene.cull == Cull::Back ? CLS_CULL_BACK : scene.cull == Cull::Front ? CLS_CULL_FRONT : CLS_CULL_NONE;
    view.two_side = scene.light_model.two_side;
    view.local_viewer = scene.light_model.local_viewer;
    view.samples = uint32_t(scene.image.samples);
    view.srgb_out = srgb_output(scene, buffers.materials);
    for (const ClsMaterial& m : buffers.materials) view.alpha_test |= m.alpha_cutoff >= 0.0f;
    view.half_w = 0.5f * float(w);
    view.half_h = 0.5f * float(h);
    // Guard band: |screen coordinate| stays within 2^CLS_GUARD_LOG2 pixels.
    view.guard_x = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / w - 1.0);
    view.guard_y = float(std::ldexp(1.0, CLS_GUARD_LOG2 + 1) / h - 1.0);
    view.global_ambient = f4(scene.light_model.ambient);
    view.background = f4(scene.image.background);
    return prepared;
}

PreparedView prepare_view(const Scene& scene, const SceneBuffers& buffers, const View& view) {
    if (view.world_from_object.empty()) return prepare_view(scene, view.camera, buffers);
    if (view.world_from_object.size() != scene.objects.size()) {
        throw InputError("view: " + std::to_string(view.world_from_object.size()) + " transforms for " +
                         std::to_string(scene.objects.size()) + " objects");
    }
    Scene posed = scene;
    for (size_t o = 0; o < posed.objects.size(); ++o) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(view.world_from_object[o][c][r])) {
                    throw InputError("view: transform of object " + std::to_string(o) + " is not finite");
                }
        posed.objects[o].world_from_object = view.world_from_object[o];
    }
    return prepare_view(posed, view.camera, buffers);
}

}  // namespace clshade
