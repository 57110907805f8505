// scene_json.cpp: the JSON scene format (docs/scene-format.md) -> Scene. Every key has
// a default, an unknown key is an error, and every error names the file and the JSON
// path. Range checks live in validate_scene(), whose paths are the JSON paths.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {
namespace {

using nlohmann::json;

std::string type_name(const json& j) {
    return j.is_number() ? "a number" : j.is_string() ? "a string" : j.is_boolean() ? "a boolean"
         : j.is_array() ? "an array" : j.is_object() ? "an object" : "null";
}

// A JSON value with its path, for messages.
class Node {
  public:
    Node(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + what);
    }
    // Require an object whose keys are all in `allowed`.
    void expect_object(std::initializer_list<const char*> allowed) const {
        if (!j_.is_object()) fail("expected an object, got " + type_name(j_));
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            bool ok = false;
            for (const char* k : allowed) ok |= it.key() == k;
            if (!ok) {
                std::string list;
                for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
                Node(it.value(), child_path(it.key()), file_).fail("unknown key; allowed keys here: " + list);
            }
        }
    }
    bool has(const char* key) const { return j_.contains(key); }
    Node operator[](const char* key) const { return Node(j_.at(key), child_path(key), file_); }
    Node operator[](size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_); }
    size_t array_size() const {
        if (!j_.is_array()) fail("expected an array, got " + type_name(j_));
        return j_.size();
    }
    double number() const {
        if (!j_.is_number()) fail("expected a number, got " + type_name(j_));
        double v = j_.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        return v;
    }
    int integer() const {
        double v = number();
        if (v != std::floor(v) || std::fabs(v) > 1e9) fail("expected a whole number, got " + j_.dump());
        return int(v);
    }
    bool boolean() const {
        if (!j_.is_boolean()) fail("expected true or false, got " + type_name(j_));
        return j_.get<bool>();
    }
    std::string string() const {
        if (!j_.is_string()) fail("expected a string, got " + type_name(j_));
        return j_.get<std::string>();
    }
    // A vector of `lo`..`hi` numbers; missing trailing components keep `v`'s values.
    template <int N>
    glm::vec<N, float> vec(glm::vec<N, float> v, size_t lo) const {
        size_t n = array_size();
        if (n < lo || n > N) {
            fail("expected " + (lo == N ? std::to_string(N) : std::to_string(lo) + " or " + std::to_string(N)) +
                 " numbers, got " + std::to_string(n));
        }
        for (size_t i = 0; i < n; ++i) v[int(i)] = float((*this)[i].number());
        return v;
    }
    const json& raw() const { return j_; }
    const std::string& path() const { return path_; }

  private:
    std::string child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    const json& j_;
    std::string path_;
    const std::string& file_;
};

template <typename T, typename F>
void optional(const Node& n, const char* key, T& out, F get) {
    if (n.has(key)) out = get(n[key]);
}

glm::vec4 colour(const Node& n, glm::vec4 def) { return n.vec<4>(def, 3); }

// A string value through one of the name parsers (parse_shading, ...), its error under
// the value's JSON path.
template <typename F>
auto named(const Node& n, F parse) -> decltype(parse(std::string())) {
    try {
        return parse(n.string());
    } catch (const InputError& e) {
        n.fail(e.what());
    }
}

Shading shading_value(const Node& n) { return named(n, parse_shading); }

void parse_image(const Node& n, ImageSettings& im) {
    n.expect_object({"width", "height", "background", "samples"});
    optional(n, "width", im.width, [](const Node& v) { return v.integer(); });
    optional(n, "height", im.height, [](const Node& v) { return v.integer(); });
    optional(n, "background", im.background, [&](const Node& v) { return colour(v, im.background); });
    optional(n, "samples", im.samples, [](const Node& v) { return v.integer(); });
}

// The camera keys; with "frame", the framing keys too (into `framing`, else refused).
void parse_camera(const Node& n, Camera& c, std::optional<Framing>* framing = nullptr) {
    if (framing && n.has("frame") && n["frame"].boolean()) {
        n.expect_object({"frame", "azimuth", "elevation", "fovy", "eye", "target"});
        Framing f;
        optional(n, "azimuth", f.azimuth, [](const Node& v) { return float(v.number()); });
        optional(n, "elevation", f.elevation, [](const Node& v) { return float(v.number()); });
        optional(n, "fovy", f.fovy, [](const Node& v) { return float(v.number()); });
        if (n.has("eye")) f.eye = n["eye"].vec<3>(glm::vec3(0.0f), 3);
        if (n.has("target")) f.target = n["target"].vec<3>(glm::vec3(0.0f), 3);
        *framing = f;
        return;
    }
    if (framing) n.expect_object({"frame", "eye", "target", "up", "fovy", "near", "far"});
    else n.expect_object({"eye", "target", "up", "fovy", "near", "far"});
    optional(n, "eye", c.eye, [&](const Node& v) { return v.vec<3>(c.eye, 3); });
    optional(n, "target", c.target, [&](const Node& v) { return v.vec<3>(c.target, 3); });
    optional(n, "up", c.up, [&](const Node& v) { return v.vec<3>(c.up, 3); });
    optional(n, "fovy", c.fovy, [](const Node& v) { return float(v.number()); });
    optional(n, "near", c.near, [](const Node& v) { return float(v.number()); });
    optional(n, "far", c.far, [](const Node& v) { return float(v.number()); });
}

void parse_light(const Node& n, Light& l) {
    n.expect_object({"space", "position", "ambient", "diffuse", "specular", "attenuation", "spot_direction",
                     "spot_cutoff", "spot_exponent"});
    optional(n, "space", l.space, [](const Node& v) {
        return named(v, [](const std::string& s) {
            if (s == "world") return LightSpace::World;
            if (s == "eye") return LightSpace::Eye;
            throw InputError(quote(s) + " is not a light space; allowed: world, eye");
        });
    });
    optional(n, "position", l.position, [&](const Node& v) { return v.vec<4>(l.position, 4); });
    optional(n, "ambient", l.ambient, [&](const Node& v) { return colour(v, l.ambient); });
    optional(n, "diffuse", l.diffuse, [&](const Node& v) { return colour(v, l.diffuse); });
    optional(n, "specular", l.specular, [&](const Node& v) { return colour(v, l.specular); });
    optional(n, "attenuation", l.attenuation, [&](const Node& v) { return v.vec<3>(l.attenuation, 3); });
    optional(n, "spot_direction", l.spot_direction, [&](const Node& v) { return v.vec<3>(l.spot_direction, 3); });
    optional(n, "spot_cutoff", l.spot_cutoff, [](const Node& v) { return float(v.number()); });
    optional(n, "spot_exponent", l.spot_exponent, [](const Node& v) { return float(v.number()); });
}

void parse_material(const Node& n, Material& m) {
    n.expect_object({"emission", "ambient", "diffuse", "specular", "shininess"});
    optional(n, "emission", m.emission, [&](const Node& v) { return colour(v, m.emission); });
    optional(n, "ambient", m.ambient, [&](const Node& v) { return colour(v, m.ambient); });
    optional(n, "diffuse", m.diffuse, [&](const Node& v) { return colour(v, m.diffuse); });
    optional(n, "specular", m.specular, [&](const Node& v) { return colour(v, m.specular); });
    optional(n, "shininess", m.shininess, [](const Node& v) { return float(v.number()); });
}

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
    glm::vec3 axis(r.y, r.z, r.w);
    if (r.x != 0.0f && glm::length(axis) == 0.0f) n["rotate"].fail("rotation axis is zero");
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    if (r.x != 0.0f) m = glm::rotate(m, glm::radians(r.x), glm::normalize(axis));
    return glm::scale(m, s);
}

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
    try {
        return std::make_shared<Mesh>(make());
    } catch (const InputError& e) {
        n.fail(e.what());
    }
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

// An object's mesh: a primitive, or a file read with the object's "up", "normals" and
// "crease_angle" (which only mesh files take).
std::shared_ptr<const Mesh> parse_mesh(const Node& o, const std::string& base_dir, std::vector<std::string>& warnings,
                                       const std::string& file) {
    const Node n = o["mesh"];
    if (n.raw().is_object()) {
        for (const char* key : {"up", "normals", "crease_angle"})
            if (o.has(key)) o[key].fail("only mesh files take this key, not primitives");
        return parse_primitive(n);
    }
    MeshOptions options;
    if (o.has("up")) options.up = named(o["up"], parse_up_axis);
    if (o.has("normals")) options.normals = named(o["normals"], parse_normals);
    if (o.has("crease_angle")) {
        double a = o["crease_angle"].number();
        if (!(a >= 0.0 && a <= 180.0)) o["crease_angle"].fail(o["crease_angle"].raw().dump() + " is out of range; allowed: [0, 180] degrees");
        options.crease_angle = float(a);
    }
    std::string rel = n.string();
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    Mesh mesh;
    try {
        mesh = load_mesh(p.string(), options);
    } catch (const InputError& e) {
        throw InputError(file + ": " + n.path() + ": " + e.what());
    }
    std::string warning = mesh_warning(mesh);
    if (!warning.empty()) warnings.push_back(p.string() + ": " + warning);
    return std::make_shared<Mesh>(std::move(mesh));
}

}  // namespace

void parse_camera_json(const json& j, const std::string& file, const std::string& path, Camera& camera) {
    parse_camera(Node(j, path, file), camera);
}

std::string quote(const std::string& value) {
    constexpr size_t kShown = 64;
    if (value.size() <= kShown) return "\"" + value + "\"";
    return "\"" + value.substr(0, kShown) + "\"... (" + std::to_string(value.size()) + " characters)";
}

std::string read_text_file(const std::string& path, const std::string& what, size_t limit) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
    int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) throw InputError(path + ": cannot open " + what + ": " + std::strerror(errno));
    struct stat st;
    std::string text;
    try {
        if (fstat(fd, &st) != 0) throw InputError(path + ": cannot read " + what + ": " + std::strerror(errno));
        if (!S_ISREG(st.st_mode)) throw InputError(path + ": " + what + " is not a regular file");
        if (size_t(st.st_size) > limit) {
            throw InputError(path + ": " + what + " has " + std::to_string(st.st_size) + " bytes; at most " +
                             std::to_string(limit) + " are read");
        }
        text.resize(size_t(st.st_size));
        size_t done = 0;
        while (done < text.size()) {
            ssize_t n = read(fd, &text[done], text.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw InputError(path + ": cannot read " + what + ": " + std::strerror(errno));
            if (n == 0) break;  // the file shrank meanwhile
            done += size_t(n);
        }
        text.resize(done);
    } catch (...) {
        close(fd);
        throw;
    }
    close(fd);
    return text;
}

json parse_json(const std::string& text, const std::string& name) {
    try {
        return json::parse(text);
    } catch (const json::exception& e) {
        // nlohmann's message carries the line and column; drop its "[json.exception...]"
        // tag, and cut what it quotes of the text.
        std::string msg = e.what();
        auto pos = msg.find("] ");
        if (pos != std::string::npos) msg = msg.substr(pos + 2);
        if (msg.size() > 300) msg = msg.substr(0, 300) + "...";
        throw InputError(name + ": invalid JSON: " + msg);
    }
}

Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
    json doc = parse_json(text, name);
    Scene s;
    Node root(doc, "", name);
    root.expect_object({"image", "camera", "shading", "cull", "light_model", "lights", "objects"});
    if (root.has("image")) parse_image(root["image"], s.image);
    std::optional<Framing> framing;
    if (root.has("camera")) parse_camera(root["camera"], s.camera, &framing);
    if (root.has("shading")) s.shading = shading_value(root["shading"]);
    if (root.has("cull")) {
        std::string v = root["cull"].string();
        if (v == "none") s.cull = Cull::None;
        else if (v == "back") s.cull = Cull::Back;
        else if (v == "front") s.cull = Cull::Front;
        else root["cull"].fail(quote(v) + " is not a cull mode; allowed: none, back, front");
    }
    if (root.has("light_model")) {
        Node lm = root["light_model"];
        lm.expect_object({"ambient", "local_viewer", "two_side"});
        optional(lm, "ambient", s.light_model.ambient, [&](const Node& v) { return colour(v, s.light_model.ambient); });
        optional(lm, "local_viewer", s.light_model.local_viewer, [](const Node& v) { return v.boolean(); });
        optional(lm, "two_side", s.light_model.two_side, [](const Node& v) { return v.boolean(); });
    }
    if (root.has("lights")) {
        Node ls = root["lights"];
        for (size_t i = 0; i < ls.array_size(); ++i) {
            s.lights.emplace_back();
            parse_light(ls[i], s.lights.back());
        }
    }
    if (root.has("objects")) {
        Node os = root["objects"];
        for (size_t i = 0; i < os.array_size(); ++i) {
            Node o = os[i];
            o.expect_object({"mesh", "transform", "material", "shading", "up", "normals", "crease_angle"});
            if (!o.has("mesh")) o.fail("an object needs \"mesh\" (a file name or a primitive)");
            Object obj;
            if (o.has("transform")) obj.world_from_object = parse_transform(o["transform"]);
            // A mesh file's parts keep the file's materials unless a material is given.
            const bool file_mesh = o["mesh"].raw().is_string();
            obj.file_materials = file_mesh;
            if (o.has("material")) {
                Node m = o["material"];
                if (m.raw().is_string()) {
                    if (m.string() != "file") m.fail(quote(m.string()) + ": expected a material object or \"file\"");
                    if (!file_mesh) m.fail("\"file\" is for mesh files; a primitive takes a material object");
                } else {
                    obj.file_materials = false;
                    parse_material(m, obj.material);
                }
            }
            if (o.has("shading")) obj.shading = shading_value(o["shading"]);
            obj.mesh = parse_mesh(o, base_dir, s.warnings, name);
            s.objects.push_back(std::move(obj));
        }
    }
    if (framing) {
        // Framed on the objects once they are loaded.
        try {
            s.camera = frame_camera(s, *framing);
        } catch (const InputError& e) {
            root["camera"].fail(e.what());
        }
    }
    try {
        validate_scene(s);
    } catch (const InputError& e) {
        throw InputError(name + ": " + e.what());
    }
    return s;
}

bool is_scene_file(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext == ".json";
}

Scene load_scene(const std::string& path) {
    if (!is_scene_file(path)) return model_scene(path);
    std::string text = read_text_file(path, "scene file");
    std::string base = std::filesystem::path(path).parent_path().string();
    return parse_scene(text, path, base.empty() ? "." : base);
}

}  // namespace clshade
