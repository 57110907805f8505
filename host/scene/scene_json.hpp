// scene_json.hpp: what the two halves of the JSON scene reader share (scene_json.cpp:
// the document, image, camera, lights and materials; scene_objects.cpp: objects'
// transforms and meshes): a JSON value with its path (Node), whose errors name the file
// and the JSON path, and the helpers that read optional keys with it.
#pragma once

#include <cmath>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {

inline std::string type_name(const nlohmann::json& j) {
    return j.is_number()    ? "a number"
           : j.is_string()  ? "a string"
           : j.is_boolean() ? "a boolean"
           : j.is_array()   ? "an array"
           : j.is_object()  ? "an object"
                            : "null";
}

// A JSON value with its path, for messages.
class Node {
  public:
    Node(const nlohmann::json& j, std::string path, const std::string& file)
        : j_(j), path_(std::move(path)), file_(file) {}

    // "file: path", the prefix of this value's messages.
    std::string where() const { return file_ + ": " + (path_.empty() ? std::string("(top level)") : path_); }
    [[noreturn]] void fail(const std::string& what) const { throw InputError(where() + ": " + what); }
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
    const nlohmann::json& raw() const { return j_; }
    const std::string& path() const { return path_; }

  private:
    std::string child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    const nlohmann::json& j_;
    std::string path_;
    const std::string& file_;
};

template <typename T, typename F>
void optional(const Node& n, const char* key, T& out, F get) {
    if (n.has(key)) out = get(n[key]);
}

inline glm::vec4 colour(const Node& n, glm::vec4 def) { return n.vec<4>(def, 3); }

// A string value through one of the name parsers (parse_shading, ...), its error under
// the value's JSON path.
template <typename F>
auto named(const Node& n, F parse) -> decltype(parse(std::string())) {
    const std::string s = n.string();  // a non-string fails with its own path, once
    return with_prefix(n.where(), [&] { return parse(s); });
}

// The object's "transform" (scene_objects.cpp).
glm::mat4 parse_transform(const Node& n);

// An object's mesh: a primitive, or a file read with the object's "up", "normals" and
// "crease_angle" (which only mesh files take) and the scene's asset root ("": none); a
// file's warning goes to `warnings` (scene_objects.cpp).
std::shared_ptr<const Mesh> parse_mesh(const Node& o, const std::string& base_dir, const std::string& asset_root,
                                       std::vector<std::string>& warnings, const std::string& file);

}  // namespace clshade
