// mesh_import.cpp: mesh files through assimp, isolated. An importer that meets a hostile
// file may assert, crash, loop forever or take all memory; none of that may reach the
// caller. So the import (assimp_import.cpp) runs in a child process (child_process.hpp)
// with bounded time and address space, and the child sends the flattened mesh back
// through a pipe; whatever happens to the child becomes an InputError naming the file.
// The textures the mesh names are decoded after it, in children of their own
// (texture_child.cpp).
#include <algorithm>
#include <cstring>
#include <optional>
#include <filesystem>
#include <fstream>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "io/child_process.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {
namespace fs = std::filesystem;
namespace {

// The pipe protocol: a tag, then for 'M' the counts and the arrays (the parts' texture
// paths and material names as one string, then the embedded images), for 'E' the
// message's length and text.
struct Header {
    uint64_t tag, vertices, triangles, parts, colours, uvs, text, embedded;
};

// A MeshPart and its PartTextures on the pipe; its strings (each slot's texture path,
// then the material's name) follow in the header's text.
struct SlotRecord {
    int32_t embedded;
    uint32_t wrap_s, wrap_t, path_bytes;
    int32_t tex_coord;
    float transform[5];  // offset, scale, rotation
};
struct PartRecord {
    uint32_t first_vertex, vertex_count;
    uint32_t model, sides;
    float emission[4], ambient[4], diffuse[4], specular[4], shininess;
    float base_colour[4], metallic, roughness, occlusion_strength;
    uint32_t vertex_colours;
    float alpha_cutoff;
    SlotRecord slot[kTextureSlots];
    uint32_t blend, has_uvs;
    uint32_t name_bytes;

    static PartRecord of(const MeshPart& p, const PartTextures& t) {
        const Material& m = p.material;
        PartRecord r{};
        r.first_vertex = p.first_vertex;
        r.vertex_count = p.vertex_count;
        r.model = uint32_t(m.model);
        r.sides = uint32_t(m.sides);
        for (int c = 0; c < 4; ++c) {
            r.emission[c] = m.emission[c];
            r.ambient[c] = m.ambient[c];
            r.diffuse[c] = m.diffuse[c];
            r.specular[c] = m.specular[c];
            r.base_colour[c] = m.base_colour[c];
        }
        r.shininess = m.shininess;
        r.metallic = m.metallic;
        r.roughness = m.roughness;
        r.occlusion_strength = m.occlusion_strength;
        r.vertex_colours = p.vertex_colours;
        r.alpha_cutoff = m.alpha_cutoff;
        for (int k = 0; k < kTextureSlots; ++k) {
            const TextureRef& ref = t.slot[k];
            const TextureTransform& tt = m.transforms[k];
            r.slot[k] =
                SlotRecord{ref.embedded,         uint32_t(ref.wrap_s),
                           uint32_t(ref.wrap_t), uint32_t(ref.path.size()),
                           ref.tex_coord,        {tt.offset.x, tt.offset.y, tt.scale.x, tt.scale.y, tt.rotation}};
        }
        r.blend = t.blend;
        r.has_uvs = t.has_uvs;
        r.name_bytes = uint32_t(t.material.size());
        return r;
    }
    static std::string text_of(const PartTextures& t) {
        std::string text;
        for (const TextureRef& ref : t.slot) text += ref.path;
        return text + t.material;
    }
    // The part, or nothing if a field is out of its range.
    std::optional<MeshPart> part() const {
        if (model > uint32_t(MaterialModel::Pbr) || sides > uint32_t(Sides::Front)) return std::nullopt;
        MeshPart p{first_vertex, vertex_count, {}};
        Material& m = p.material;
        m.model = MaterialModel(model);
        m.sides = Sides(sides);
        auto v4 = [](const float(&c)[4]) { return glm::vec4(c[0], c[1], c[2], c[3]); };
        m.emission = v4(emission);
        m.ambient = v4(ambient);
        m.diffuse = v4(diffuse);
        m.specular = v4(specular);
        m.base_colour = v4(base_colour);
        m.shininess = shininess;
        m.metallic = metallic;
        m.roughness = roughness;
        m.occlusion_strength = occlusion_strength;
        m.alpha_cutoff = alpha_cutoff;
        for (int k = 0; k < kTextureSlots; ++k) {
            const float* t = slot[k].transform;
            m.transforms[k] = TextureTransform{{t[0], t[1]}, {t[2], t[3]}, t[4]};
        }
        p.vertex_colours = vertex_colours != 0;
        return p;
    }
    // The PartTextures, their strings from `text` at `at` (moved on); false if they do
    // not fit or a slot is out of range (`embedded`: the images sent).
    bool textures(const std::string& text, size_t& at, uint64_t embedded, PartTextures& t) const {
        for (int k = 0; k < kTextureSlots; ++k) {
            const SlotRecord& r = slot[k];
            if (r.path_bytes > 4096 || text.size() - at < r.path_bytes || r.wrap_s > 2 || r.wrap_t > 2 ||
                r.embedded < kEmbeddedEmpty || r.embedded >= int64_t(embedded))
                return false;
            t.slot[k] =
                TextureRef{text.substr(at, r.path_bytes), r.embedded, Wrap(r.wrap_s), Wrap(r.wrap_t), r.tex_coord};
            at += r.path_bytes;
        }
        if (name_bytes > 256 || text.size() - at < name_bytes) return false;
        t.material = text.substr(at, name_bytes);
        at += name_bytes;
        t.blend = blend != 0;
        t.has_uvs = has_uvs != 0;
        return true;
    }
};

// An EmbeddedImage on the pipe, followed by its bytes.
struct EmbeddedRecord {
    uint32_t width, height;
    char hint[16];
    uint64_t bytes;
};
// The most bytes of embedded images one import may send.
constexpr uint64_t kMaxEmbeddedBytes = uint64_t(1) << 30;

// The child: the import, its answer on `fd`; the exit status.
int child_main(int fd, const std::string& path, const fs::path& root, const std::string& folder,
               const MeshOptions& options) {
    int code = 0;
    try {
        ImportedMesh im = import_mesh(path, root, folder, options);
        const Mesh& m = im.mesh;
        std::vector<PartRecord> parts;
        std::string text;
        for (size_t k = 0; k < m.parts.size(); ++k) {
            parts.push_back(PartRecord::of(m.parts[k], im.textures[k]));
            text += PartRecord::text_of(im.textures[k]);
        }
        uint64_t embedded_bytes = 0;
        for (const EmbeddedImage& e : im.embedded) embedded_bytes += e.bytes.size();
        if (embedded_bytes > kMaxEmbeddedBytes) throw InputError("the embedded textures have more than 1 GiB");
        Header h{'M',          m.positions.size(), m.triangles.size(), m.parts.size(), m.colours.size(),
                 m.uvs.size(), text.size(),        im.embedded.size()};
        bool ok =
            write_all(fd, &h, sizeof h) && write_all(fd, m.positions.data(), m.positions.size() * sizeof(glm::vec3)) &&
            write_all(fd, m.normals.data(), m.normals.size() * sizeof(glm::vec3)) &&
            write_all(fd, m.colours.data(), m.colours.size() * sizeof(glm::vec4)) &&
            write_all(fd, m.uvs.data(), m.uvs.size() * sizeof(glm::vec2)) &&
            write_all(fd, m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3)) &&
            write_all(fd, parts.data(), parts.size() * sizeof(PartRecord)) && write_all(fd, text.data(), text.size());
        for (const EmbeddedImage& e : im.embedded) {
            EmbeddedRecord r{e.width, e.height, {}, e.bytes.size()};
            std::memcpy(r.hint, e.hint.data(), std::min(e.hint.size(), sizeof r.hint - 1));
            ok = ok && write_all(fd, &r, sizeof r) && write_all(fd, e.bytes.data(), e.bytes.size());
        }
        code = ok ? 0 : 3;
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        std::string what = e.what();
        if (what.size() > 2000) what.resize(2000);
        Header h{'E', what.size(), 0, 0, 0, 0, 0, 0};
        code = write_all(fd, &h, sizeof h) && write_all(fd, what.data(), what.size()) ? 0 : 3;
    }
    return code;
}

// Checks for what the importer cannot survive and that a look at the file settles
// at once (the child would otherwise hang until its deadline).
void precheck(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(65536, '\0');
    in.read(&head[0], std::streamsize(head.size()));
    head.resize(size_t(in.gcount()));
    if (head.compare(0, 3, "ply") == 0 && head.find("end_header") == std::string::npos) {
        throw InputError("cannot read mesh: a PLY file whose header has no end_header in its first 64 KiB");
    }
}

}  // namespace

Mesh load_mesh(const std::string& path, const MeshOptions& options) {
    if (!(options.crease_angle >= 0.0f && options.crease_angle <= 180.0f)) {
        throw InputError("crease_angle: " + std::to_string(options.crease_angle) +
                         " is out of range; allowed: [0, 180] degrees");
    }
    if (path.size() > 4096)
        throw InputError("a mesh path of " + std::to_string(path.size()) + " characters is too long");
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw InputError(path + ": cannot open mesh file: " + ec.message());
    if (!fs::exists(st)) throw InputError(path + ": mesh file not found");
    if (!fs::is_regular_file(st)) throw InputError(path + ": mesh file is not a regular file");
    const uint64_t bytes = fs::file_size(path, ec);
    if (ec) throw InputError(path + ": cannot open mesh file: " + ec.message());
    if (bytes > kMaxMeshFileBytes) {
        throw InputError(path + ": mesh file has " + std::to_string(bytes) + " bytes; at most " +
                         std::to_string(kMaxMeshFileBytes) + " are read");
    }
    const fs::path model = fs::canonical(path, ec);
    if (ec) throw InputError(path + ": cannot open mesh file: " + ec.message());
    // The folder the model may read from: its own, or the asset root that holds it.
    fs::path root = model.parent_path();
    if (!options.asset_root.empty()) {
        root = fs::canonical(options.asset_root, ec);
        if (ec || !fs::is_directory(root))
            throw InputError("asset root \"" + options.asset_root + "\": not a folder" +
                             (ec ? " (" + ec.message() + ")" : ""));
        std::string resolved;
        if (!confined(model, root, resolved))
            throw InputError(path + ": the model is outside its asset root " + root.string());
    }
    const std::string folder = (options.asset_root.empty() ? "the model's folder " : "the asset root ") + root.string();
    with_prefix(path, [&] { precheck(path); });

    const double seconds = import_seconds(bytes);
    ChildProcess in(path + ": the mesh importer", import_memory(), seconds,
                    [&](int fd) { return child_main(fd, path, root, folder, options); });
    // Read the answer, then reap the child (killed first if it overran).
    Header h{};
    ImportedMesh imported;
    Mesh& mesh = imported.mesh;
    std::string message, text;
    bool complete = in.read(&h, sizeof h);
    std::vector<PartRecord> parts;
    if (complete && h.tag == 'M' && h.vertices < 0xFFFFFFFFull && h.triangles <= uint64_t(1) << 34 &&
        h.parts <= h.vertices + 1 && (h.colours == 0 || h.colours == h.vertices) &&
        (h.uvs == 0 || h.uvs == h.vertices) && h.text <= h.parts * (kTextureSlots * 4096 + 256) &&
        h.embedded <= h.parts * kTextureSlots) {
        complete = in.read_vector(mesh.positions, h.vertices) && in.read_vector(mesh.normals, h.vertices) &&
                   in.read_vector(mesh.colours, h.colours) && in.read_vector(mesh.uvs, h.uvs) &&
                   in.read_vector(mesh.triangles, h.triangles) && in.read_vector(parts, h.parts);
        text.resize(size_t(h.text));
        complete = complete && in.read(&text[0], text.size());
        uint64_t total = 0;
        for (uint64_t k = 0; complete && k < h.embedded; ++k) {
            EmbeddedRecord r{};
            complete = in.read(&r, sizeof r) && r.bytes <= kMaxEmbeddedBytes - total;
            if (!complete) break;
            total += r.bytes;
            EmbeddedImage e{r.width, r.height, std::string(r.hint, strnlen(r.hint, sizeof r.hint)), {}};
            e.bytes.resize(size_t(r.bytes));
            complete = in.read(&e.bytes[0], e.bytes.size());
            imported.embedded.push_back(std::move(e));
        }
    } else if (complete && h.tag == 'E' && h.vertices <= 2000) {
        message.resize(size_t(h.vertices));
        complete = in.read(&message[0], message.size());
    } else {
        complete = false;
    }
    const int status = in.finish();
    const std::string failure = in.failure(status);
    if (!failure.empty()) throw InputError(path + ": the mesh importer " + failure);
    if (!complete) throw InputError(path + ": the mesh importer failed on this file");
    if (h.tag == 'E') throw InputError(path + ": " + message);
    // The parts must cover the vertices in order, one after the other.
    uint64_t next = 0;
    size_t at = 0;
    for (const PartRecord& r : parts) {
        if (r.first_vertex != next) throw InputError(path + ": the mesh importer failed on this file (bad parts)");
        next += r.vertex_count;
        const std::optional<MeshPart> part = r.part();
        imported.textures.emplace_back();
        if (!part || !r.textures(text, at, h.embedded, imported.textures.back()))
            throw InputError(path + ": the mesh importer failed on this file (bad parts)");
        mesh.parts.push_back(*part);
        if (r.vertex_colours && mesh.colours.empty()) {
            throw InputError(path + ": the mesh importer failed on this file (bad parts)");
        }
    }
    if (next != mesh.positions.size()) throw InputError(path + ": the mesh importer failed on this file (bad parts)");
    mesh.source = path;
    if (mesh.triangles.empty())
        throw InputError(path + ": mesh has no triangles (it is empty or holds only points or lines)");
    attach_textures(imported, path, root, folder);
    return std::move(imported.mesh);
}

}  // namespace clshade