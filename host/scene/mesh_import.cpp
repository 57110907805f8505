// mesh_import.cpp: mesh files through assimp, isolated. An importer that meets a hostile
// file may assert, crash, loop forever or take all memory; none of that may reach the
// caller. So the import runs in a child process (fork) with bounded time and address
// space, and the child sends the flattened mesh back through a pipe; whatever happens
// to the child becomes an InputError naming the file.
//
// In the child the node hierarchy is flattened with each node's accumulated transform
// (normals by its inverse transpose; mirroring nodes reverse their winding), turned so
// that the file's up axis is +Y; polygons are triangulated, points and lines dropped,
// the file's materials ignored; normals come from the file or are generated with a
// crease angle (MeshOptions). Files the model refers to (glTF buffers, OBJ material libraries) are opened
// only inside the model's own folder tree, after symlinks (ConfinedIOSystem).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <assimp/DefaultIOSystem.h>
#include <assimp/material.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define CLSHADE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CLSHADE_ASAN 1
#endif
#endif
#ifdef CLSHADE_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

namespace clshade {
namespace fs = std::filesystem;
namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

glm::mat4 to_glm(const aiMatrix4x4& m) {
    // assimp is row-major (a1..a4 is the first row); glm is column-major.
    return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// The rotation that turns `up` to +Y (a right-handed turn of 90 or 180 degrees).
glm::mat4 up_to_y(UpAxis up) {
    switch (up) {
        case UpAxis::PosX: return glm::mat4(0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);   // (x,y,z) -> (-y, x, z)
        case UpAxis::NegX: return glm::mat4(0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);   // (x,y,z) -> (y, -x, z)
        case UpAxis::NegY: return glm::mat4(1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);  // (x,y,z) -> (x, -y, -z)
        case UpAxis::PosZ: return glm::mat4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);   // (x,y,z) -> (x, z, -y)
        case UpAxis::NegZ: return glm::mat4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);   // (x,y,z) -> (x, -z, y)
        default: return glm::mat4(1.0f);
    }
}

// The file's own up axis: what the importer reports (FBX's UpAxis; assimp's Collada
// reader turns Z_UP files itself), +Z for Blender files, else +Y.
UpAxis file_up_axis(const aiScene* scene, const std::string& path) {
    int axis = -1, sign = 1;
    if (scene->mMetaData && scene->mMetaData->Get("UpAxis", axis)) {
        scene->mMetaData->Get("UpAxisSign", sign);
        const UpAxis pos[3] = {UpAxis::PosX, UpAxis::PosY, UpAxis::PosZ}, neg[3] = {UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
        if (axis >= 0 && axis < 3) return sign < 0 ? neg[axis] : pos[axis];
    }
    return lower_extension(path) == ".blend" ? UpAxis::PosZ : UpAxis::PosY;
}

// The file's material in OpenGL's terms (docs/scene-format.md, "Materials from the
// file"); OpenGL's default material where the file has none.
Material file_material(const aiScene* scene, unsigned index, bool ply) {
    Material m;
    if (index >= scene->mNumMaterials) return m;
    const aiMaterial* a = scene->mMaterials[index];
    // A file without materials: assimp's stand-in is called DefaultMaterial (STL, OBJ
    // without MTL), or is the unnamed white one its PLY reader makes.
    aiString name;
    const bool named = a->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
    if ((named && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) || (ply && !named)) return m;
    auto rgb = [&](const char* key, unsigned type, unsigned idx, glm::vec4& out) {
        aiColor4D c;
        if (a->Get(key, type, idx, c) != AI_SUCCESS) return false;
        out = glm::vec4(c.r, c.g, c.b, out.a);
        return true;
    };
    float metallic = 0.0f, roughness = 1.0f;
    if (a->Get(AI_MATKEY_METALLIC_FACTOR, metallic) == AI_SUCCESS) {
        // Metallic-roughness (glTF 2.0): the documented approximation.
        aiColor4D base(1, 1, 1, 1);
        a->Get(AI_MATKEY_BASE_COLOR, base);
        a->Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
        metallic = glm::clamp(metallic, 0.0f, 1.0f);
        roughness = glm::clamp(roughness, 0.0f, 1.0f);
        const glm::vec3 b(base.r, base.g, base.b);
        m.diffuse = glm::vec4(b * (1.0f - metallic), base.a);
        m.ambient = glm::vec4(b * (1.0f - metallic), 1.0f);
        m.specular = glm::vec4(glm::mix(glm::vec3(0.04f), b, metallic), 1.0f);
        // The Blinn-Phong exponent of the same highlight width: 2 / alpha^2 - 2, with
        // alpha = roughness^2.
        const float r4 = roughness * roughness * roughness * roughness;
        m.shininess = r4 > 0.0f ? glm::clamp(2.0f / r4 - 2.0f, 0.0f, 128.0f) : 128.0f;
        m.emission = glm::vec4(0, 0, 0, 1);
        rgb(AI_MATKEY_COLOR_EMISSIVE, m.emission);
        return m;
    }
    // Classic colours (OBJ/MTL, 3DS, FBX, Collada, ...): Ka, Kd, Ks, Ke, Ns, d.
    rgb(AI_MATKEY_COLOR_AMBIENT, m.ambient);
    rgb(AI_MATKEY_COLOR_DIFFUSE, m.diffuse);
    rgb(AI_MATKEY_COLOR_SPECULAR, m.specular);
    rgb(AI_MATKEY_COLOR_EMISSIVE, m.emission);
    float shininess = 0.0f, opacity = 1.0f;
    if (a->Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess)) {
        m.shininess = glm::clamp(shininess, 0.0f, 128.0f);
    }
    if (a->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && std::isfinite(opacity)) {
        m.diffuse.a = glm::clamp(opacity, 0.0f, 1.0f);
    }
    return m;
}

struct Flattener {
    const aiScene* scene;
    MeshOptions options;
    bool file_normals_usable;  // false for STL: its facet normals are recomputed
    bool ply;                  // a PLY file (whose reader makes up an unnamed material)
    Mesh out;

    void append_node(const aiNode* node, const glm::mat4& parent, int depth) {
        if (depth > 1024) throw InputError("the node hierarchy is deeper than 1024 levels");
        glm::mat4 world = parent * to_glm(node->mTransformation);
        glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
        // A mirroring transform turns counter-clockwise triangles clockwise: reverse them.
        const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
            if (node->mMeshes[k] >= scene->mNumMeshes) throw InputError("a node refers to a mesh that does not exist");
            append_part(scene->mMeshes[node->mMeshes[k]], world, normal_matrix, mirrored);
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(node->mChildren[c], world, depth + 1);
    }

    void append_part(const aiMesh* am, const glm::mat4& world, const glm::mat3& normal_matrix, bool mirrored) {
        const bool own_normals = am->HasNormals() && options.normals != Normals::Smooth &&
                                 options.normals != Normals::Flat && (file_normals_usable || options.normals == Normals::File);
        Mesh part;
        for (unsigned i = 0; i < am->mNumVertices; ++i) {
            const aiVector3D& p = am->mVertices[i];
            part.positions.emplace_back(world * glm::vec4(p.x, p.y, p.z, 1.0f));
            if (own_normals) {
                const aiVector3D& n = am->mNormals[i];
                glm::vec3 tn = normal_matrix * glm::vec3(n.x, n.y, n.z);
                float len = glm::length(tn);
                part.normals.push_back(len > 0.0f ? tn / len : glm::vec3(0, 0, 1));
            }
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
            const aiFace& face = am->mFaces[f];
            // Points and lines are dropped; triangulation left only triangles otherwise.
            if (face.mNumIndices != 3) continue;
            for (int i = 0; i < 3; ++i) {
                if (face.mIndices[i] >= am->mNumVertices) {
                    throw InputError(std::string("mesh \"") + am->mName.C_Str() + "\": face " + std::to_string(f) +
                                     " uses vertex " + std::to_string(face.mIndices[i]) + " but there are only " +
                                     std::to_string(am->mNumVertices));
                }
            }
            if (mirrored) part.triangles.emplace_back(face.mIndices[0], face.mIndices[2], face.mIndices[1]);
            else part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        if (!own_normals) compute_crease_normals(part, options.normals == Normals::Flat ? 0.0f : options.crease_angle);
        if (out.positions.size() + part.positions.size() >= 0xFFFFFFFFull) throw InputError("more than 2^32 - 2 vertices");
        uint32_t base = uint32_t(out.positions.size());
        out.parts.push_back(MeshPart{base, uint32_t(part.positions.size()), file_material(scene, am->mMaterialIndex, ply)});
        out.positions.insert(out.positions.end(), part.positions.begin(), part.positions.end());
        out.normals.insert(out.normals.end(), part.normals.begin(), part.normals.end());
        for (const glm::uvec3& t : part.triangles) out.triangles.push_back(t + glm::uvec3(base));
    }
};

// Is `p` (absolute, symlinks resolved) inside folder `root` (the same)?
bool inside(const fs::path& p, const fs::path& root) {
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == p.end() || *q != *r) return false;
    return true;
}

// assimp's file access, confined to the model's folder tree: a file that resolves
// elsewhere (an absolute path, ".." past the folder, a symlink out) is not opened, and
// the first such refusal is kept for the error message.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
  public:
    explicit ConfinedIOSystem(fs::path root) : root_(std::move(root)) {}

    bool Exists(const char* file) const override { return allowed(file) && DefaultIOSystem::Exists(file); }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        return allowed(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
    }

    const std::string& refused() const { return refused_; }

  private:
    bool allowed(const char* file) const {
        std::error_code ec;
        fs::path p = fs::weakly_canonical(fs::absolute(file, ec), ec);
        if (!ec && inside(p, root_)) return true;
        if (refused_.empty()) refused_ = ec ? std::string(file) : p.string();
        return false;
    }
    fs::path root_;
    mutable std::string refused_;
};

// The import proper (in the child): the file -> a flattened Mesh.
Mesh import_mesh(const std::string& path, const fs::path& root, const MeshOptions& options) {
    Assimp::Importer importer;
    auto* io = new ConfinedIOSystem(root);  // the importer owns it
    importer.SetIOHandler(io);
    // Keep degenerate and NaN triangles as they are: they are culled and counted.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
    if (!io->refused().empty()) {
        throw InputError("refers to " + io->refused() + ", which is outside the model's folder " + root.string() +
                         "; a model may only refer to files inside its own folder");
    }
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        std::string why = importer.GetErrorString();
        throw InputError("cannot read mesh" + (why.empty() ? std::string() : ": " + why));
    }
    Flattener flat{scene, options, lower_extension(path) != ".stl", lower_extension(path) == ".ply", {}};
    flat.append_node(scene->mRootNode, up_to_y(options.up.value_or(file_up_axis(scene, path))), 0);
    return std::move(flat.out);
}

// The pipe protocol: a tag byte, then for 'M' the counts and the arrays, for 'E' the
// message's length and text.
struct Header {
    uint64_t tag, vertices, triangles, parts;
};

// A MeshPart on the pipe.
struct PartRecord {
    uint32_t first_vertex, vertex_count;
    float emission[4], ambient[4], diffuse[4], specular[4], shininess;

    static PartRecord of(const MeshPart& p) {
        PartRecord r{p.first_vertex, p.vertex_count, {}, {}, {}, {}, p.material.shininess};
        for (int c = 0; c < 4; ++c) {
            r.emission[c] = p.material.emission[c];
            r.ambient[c] = p.material.ambient[c];
            r.diffuse[c] = p.material.diffuse[c];
            r.specular[c] = p.material.specular[c];
        }
        return r;
    }
    MeshPart part() const {
        MeshPart p{first_vertex, vertex_count, {}};
        p.material.emission = glm::vec4(emission[0], emission[1], emission[2], emission[3]);
        p.material.ambient = glm::vec4(ambient[0], ambient[1], ambient[2], ambient[3]);
        p.material.diffuse = glm::vec4(diffuse[0], diffuse[1], diffuse[2], diffuse[3]);
        p.material.specular = glm::vec4(specular[0], specular[1], specular[2], specular[3]);
        p.material.shininess = shininess;
        return p;
    }
};

bool write_all(int fd, const void* data, size_t bytes) {
    const char* p = static_cast<const char*>(data);
    while (bytes) {
        ssize_t n = write(fd, p, bytes);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        bytes -= size_t(n);
    }
    return true;
}

[[noreturn]] void child_main(int fd, const std::string& path, const fs::path& root, const MeshOptions& options,
                             rlim_t memory) {
    // A fault dies by its own signal, which the parent reports, whatever handlers the
    // caller's process installed (a runtime's, a fuzzer's).
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGSYS}) signal(sig, SIG_DFL);
#ifdef CLSHADE_ASAN
    __sanitizer_set_death_callback(nullptr);  // a fuzzer's, which would report the importer's fault as its own
#endif
    // The library never prints: the importer's own messages (its assertions) go nowhere.
    int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
    }
    if (memory) {
        struct rlimit lim = {memory, memory};
        setrlimit(RLIMIT_AS, &lim);
    }
    int code = 0;
    try {
        Mesh m = import_mesh(path, root, options);
        Header h{'M', m.positions.size(), m.triangles.size(), m.parts.size()};
        std::vector<PartRecord> parts;
        for (const MeshPart& p : m.parts) parts.push_back(PartRecord::of(p));
        bool ok = write_all(fd, &h, sizeof h) &&
                  write_all(fd, m.positions.data(), m.positions.size() * sizeof(glm::vec3)) &&
                  write_all(fd, m.normals.data(), m.normals.size() * sizeof(glm::vec3)) &&
                  write_all(fd, m.triangles.data(), m.triangles.size() * sizeof(glm::uvec3)) &&
                  write_all(fd, parts.data(), parts.size() * sizeof(PartRecord));
        code = ok ? 0 : 3;
    } catch (const std::bad_alloc&) {
        code = 4;
    } catch (const std::exception& e) {
        std::string what = e.what();
        if (what.size() > 2000) what.resize(2000);
        Header h{'E', what.size(), 0, 0};
        code = write_all(fd, &h, sizeof h) && write_all(fd, what.data(), what.size()) ? 0 : 3;
    }
    _exit(code);
}

// Reads the child's answer before a deadline.
class PipeReader {
  public:
    PipeReader(int fd, std::chrono::steady_clock::time_point deadline) : fd_(fd), deadline_(deadline) {}
    // false at end of file, on a read error or when the deadline passes (timed_out()).
    bool read(void* data, size_t bytes) {
        char* p = static_cast<char*>(data);
        while (bytes) {
            int ms = int(std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - std::chrono::steady_clock::now())
                             .count());
            if (ms <= 0) return !(timed_out_ = true);
            struct pollfd pfd = {fd_, POLLIN, 0};
            int r = poll(&pfd, 1, ms);
            if (r < 0 && errno == EINTR) continue;
            if (r == 0) return !(timed_out_ = true);
            if (r < 0) return false;
            ssize_t n = ::read(fd_, p, bytes);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return false;
            p += n;
            bytes -= size_t(n);
        }
        return true;
    }
    bool timed_out() const { return timed_out_; }

  private:
    int fd_;
    std::chrono::steady_clock::time_point deadline_;
    bool timed_out_ = false;
};

template <typename T>
bool read_vector(PipeReader& in, std::vector<T>& v, uint64_t n) {
    v.resize(size_t(n));
    return in.read(v.data(), v.size() * sizeof(T));
}

// Seconds the import may take: CLSHADE_IMPORT_TIMEOUT, else 30 s + 1 s per MiB.
double import_seconds(uint64_t file_bytes) {
    if (const char* env = std::getenv("CLSHADE_IMPORT_TIMEOUT")) {
        double s = std::atof(env);
        if (s > 0) return s;
    }
    return 30.0 + double(file_bytes) / double(1 << 20);
}

// The child's address-space limit: CLSHADE_IMPORT_MEMORY_MB, else the machine's physical
// memory; none under AddressSanitizer, which reserves far more address space than it uses.
rlim_t import_memory() {
#ifdef CLSHADE_ASAN
    return 0;
#endif
    if (const char* env = std::getenv("CLSHADE_IMPORT_MEMORY_MB")) {
        long long mb = std::atoll(env);
        if (mb > 0) return rlim_t(mb) << 20;
    }
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? rlim_t(pages) * rlim_t(page) : 0;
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
        throw InputError("crease_angle: " + std::to_string(options.crease_angle) + " is out of range; allowed: [0, 180] degrees");
    }
    if (path.size() > 4096) throw InputError("a mesh path of " + std::to_string(path.size()) + " characters is too long");
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) throw InputError(path + ": cannot open mesh file: " + ec.message());
    if (!fs::exists(st)) throw InputError(path + ": mesh file not found");
    if (!fs::is_regular_file(st)) throw InputError(path + ": mesh file is not a regular file");
    const uint64_t bytes = fs::file_size(path, ec);
    if (ec) throw InputError(path + ": cannot open mesh file: " + ec.message());
    if (bytes > kMaxMeshFileBytes) {
        throw InputError(path + ": mesh file has " + std::to_string(bytes) + " bytes; at most " +
                         std::to_string(kMaxMeshFileBytes) + " are read");
    }
    fs::path root = fs::canonical(path, ec).parent_path();
    if (ec) throw InputError(path + ": cannot open mesh file: " + ec.message());
    try {
        precheck(path);
    } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
    }

    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw Error(path + ": cannot start the mesh importer: pipe: " + std::strerror(errno));
    const double seconds = import_seconds(bytes);
    const rlim_t memory = import_memory();
    pid_t pid = fork();
    if (pid < 0) {
        int err = errno;
        close(fds[0]);
        close(fds[1]);
        throw Error(path + ": cannot start the mesh importer: fork: " + std::strerror(err));
    }
    if (pid == 0) {
        close(fds[0]);
        child_main(fds[1], path, root, options, memory);
    }
    close(fds[1]);

    // Read the answer, then reap the child (killed first if it overran).
    PipeReader in(fds[0], std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                   std::chrono::duration<double>(seconds)));
    Header h{};
    Mesh mesh;
    std::string message;
    bool complete = in.read(&h, sizeof h);
    std::vector<PartRecord> parts;
    if (complete && h.tag == 'M' && h.vertices < 0xFFFFFFFFull && h.triangles <= uint64_t(1) << 34 &&
        h.parts <= h.vertices + 1) {
        complete = read_vector(in, mesh.positions, h.vertices) && read_vector(in, mesh.normals, h.vertices) &&
                   read_vector(in, mesh.triangles, h.triangles) && read_vector(in, parts, h.parts);
    } else if (complete && h.tag == 'E' && h.vertices <= 2000) {
        message.resize(size_t(h.vertices));
        complete = in.read(&message[0], message.size());
    } else {
        complete = false;
    }
    const bool timed_out = in.timed_out();
    close(fds[0]);
    if (timed_out) kill(pid, SIGKILL);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }

    if (timed_out) {
        throw InputError(path + ": the mesh importer did not finish within " + std::to_string(int(seconds)) +
                         " s (CLSHADE_IMPORT_TIMEOUT sets the limit)");
    }
    if (WIFSIGNALED(status)) {
        throw InputError(path + ": the mesh importer crashed on this file (signal " + std::to_string(WTERMSIG(status)) +
                         ", " + strsignal(WTERMSIG(status)) + ")");
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 4) {
        throw InputError(path + ": the mesh importer ran out of memory (CLSHADE_IMPORT_MEMORY_MB sets the limit)");
    }
    if (!complete || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw InputError(path + ": the mesh importer failed on this file");
    }
    if (h.tag == 'E') throw InputError(path + ": " + message);
    // The parts must cover the vertices in order, one after the other.
    uint64_t next = 0;
    for (const PartRecord& r : parts) {
        if (r.first_vertex != next) throw InputError(path + ": the mesh importer failed on this file (bad parts)");
        next += r.vertex_count;
        mesh.parts.push_back(r.part());
    }
    if (next != mesh.positions.size()) throw InputError(path + ": the mesh importer failed on this file (bad parts)");
    mesh.source = path;
    if (mesh.triangles.empty()) throw InputError(path + ": mesh has no triangles (it is empty or holds only points or lines)");
    return mesh;
}

}  // namespace clshade
