// scene_json.cpp: the JSON scene format (docs/scene-format.md) -> Scene. Every key has
// a default, an unknown key is an error, and every error names the file and the JSON
// path. Range checks live in validate_scene(), whose paths are the JSON paths. This file
// reads the document, image, camera, lights and materials; scene_objects.cpp the
// objects' transforms and meshes.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"
#include "scene/scene_json.hpp"

namespace clshade {
namespace {

using nlohmann::json;

Shading shading_value(const Node& n) { return named(n, parse_shading); }

void parse_image(const Node& n, ImageSettings& im) {
    n.expect_object({"width", "height", "background", "samples", "colour_space"});
    optional(n, "width", im.width, [](const Node& v) { return v.integer(); });
    optional(n, "height", im.height, [](const Node& v) { return v.integer(); });
    optional(n, "background", im.background, [&](const Node& v) { return colour(v, im.background); });
    optional(n, "samples", im.samples, [](const Node& v) { return v.integer(); });
    optional(n, "colour_space", im.colour_space, [](const Node& v) {
        return named(v, [](const std::string& s) {
            const std::pair<const char*, ColourSpace> names[] = {
                {"auto", ColourSpace::Auto}, {"linear", ColourSpace::Linear}, {"srgb", ColourSpace::Srgb}};
            return value_named(s, names, "a colour space");
        });
    });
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
    if (framing)
        n.expect_object({"frame", "eye", "target", "up", "fovy", "near", "far"});
    else
        n.expect_object({"eye", "target", "up", "fovy", "near", "far"});
    optional(n, "eye", c.eye, [&](const Node& v) { return v.vec<3>(c.eye, 3); });
    optional(n, "target", c.target, [&](const Node& v) { return v.vec<3>(c.target, 3); });
    optional(n, "up", c.up, [&](const Node& v) { return v.vec<3>(c.up, 3); });
    optional(n, "fovy", c.fovy, [](const Node& v) { return float(v.number()); });
    optional(n, "near", c.near, [](const Node& v) { return float(v.number()); });
    optional(n, "far", c.far, [](const Node& v) { return float(v.number()); });
}

// A field of CLSHADE_LIGHT_FIELDS or CLSHADE_MATERIAL_FIELDS from its node, by kind.
glm::vec4 field_Colour(const Node& v, const glm::vec4& current) { return colour(v, current); }
glm::vec4 field_Vec4(const Node& v, const glm::vec4& current) { return v.vec<4>(current, 4); }
glm::vec3 field_Vec3(const Node& v, const glm::vec3& current) { return v.vec<3>(current, 3); }
float field_Float(const Node& v, float) { return float(v.number()); }
#define CLSHADE_FIELD_KEY(name, ...) #name,
#define CLSHADE_FIELD_PARSE(name, kind, ...) \
    optional(n, #name, to.name, [&](const Node& v) { return field_##kind(v, to.name); });

void parse_light(const Node& n, Light& to) {
    n.expect_object({"space", CLSHADE_LIGHT_FIELDS(CLSHADE_FIELD_KEY)});
    optional(n, "space", to.space, [](const Node& v) {
        return named(v, [](const std::string& s) {
            const std::pair<const char*, LightSpace> names[] = {{"world", LightSpace::World}, {"eye", LightSpace::Eye}};
            return value_named(s, names, "a light space");
        });
    });
    CLSHADE_LIGHT_FIELDS(CLSHADE_FIELD_PARSE)
}

// A Blinn-Phong material's fields, or with "model": "pbr" a PBR one's (and its emission).
void parse_material(const Node& n, Material& to) {
    optional(n, "model", to.model, [](const Node& v) {
        return named(v, [](const std::string& s) {
            const std::pair<const char*, MaterialModel> names[] = {{"blinn-phong", MaterialModel::BlinnPhong},
                                                                   {"pbr", MaterialModel::Pbr}};
            return value_named(s, names, "a material model");
        });
    });
    if (to.model == MaterialModel::Pbr) {
        n.expect_object({"model", "emission", CLSHADE_PBR_FIELDS(CLSHADE_FIELD_KEY)});
        optional(n, "emission", to.emission, [&](const Node& v) { return colour(v, to.emission); });
        CLSHADE_PBR_FIELDS(CLSHADE_FIELD_PARSE)
        return;
    }
    n.expect_object({"model", CLSHADE_MATERIAL_FIELDS(CLSHADE_FIELD_KEY)});
    CLSHADE_MATERIAL_FIELDS(CLSHADE_FIELD_PARSE)
}
#undef CLSHADE_FIELD_KEY
#undef CLSHADE_FIELD_PARSE

}  // namespace

void parse_camera_json(const json& j, const std::string& file, const std::string& path, Camera& camera) {
    parse_camera(Node(j, path, file), camera);
}

Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                  const std::string& asset_root) {
    json doc = parse_json(text, name);
    Scene s;
    Node root(doc, "", name);
    root.expect_object({"image", "camera", "shading", "cull", "light_model", "lights", "objects", "asset_root"});
    // The models' asset root: the caller's, else the file's (relative to the scene file).
    std::string assets = asset_root;
    if (assets.empty() && root.has("asset_root")) {
        std::filesystem::path p(root["asset_root"].string());
        assets = (p.is_relative() ? std::filesystem::path(base_dir) / p : p).string();
    }
    if (root.has("image")) parse_image(root["image"], s.image);
    std::optional<Framing> framing;
    if (root.has("camera")) parse_camera(root["camera"], s.camera, &framing);
    if (root.has("shading")) s.shading = shading_value(root["shading"]);
    if (root.has("cull")) {
        std::string v = root["cull"].string();
        if (v == "none")
            s.cull = Cull::None;
        else if (v == "back")
            s.cull = Cull::Back;
        else if (v == "front")
            s.cull = Cull::Front;
        else
            root["cull"].fail(quote(v) + " is not a cull mode; allowed: none, back, front");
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
            obj.mesh = parse_mesh(o, base_dir, assets, s.warnings, name);
            s.objects.push_back(std::move(obj));
        }
    }
    if (framing) {
        // Framed on the objects once they are loaded.
        s.camera = with_prefix(root["camera"].where(), [&] { return frame_camera(s, *framing); });
    }
    with_prefix(name, [&] { validate_scene(s); });
    return s;
}

bool is_scene_file(const std::string& path) { return lower_extension(path) == ".json"; }

Scene load_scene(const std::string& path, const std::string& asset_root) {
    if (!is_scene_file(path)) {
        MeshOptions options;
        options.asset_root = asset_root;
        return model_scene(path, options);
    }
    std::string text = read_text_file(path, "scene file");
    std::string base = std::filesystem::path(path).parent_path().string();
    return parse_scene(text, path, base.empty() ? "." : base, asset_root);
}

}  // namespace clshade
