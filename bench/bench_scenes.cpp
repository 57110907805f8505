// bench_scenes.cpp: see bench_scenes.hpp.
#include "bench_scenes.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "../tests/scenes.hpp"  // test::object, test::directional (no Catch)

namespace bench {
namespace {

clshade::Material material(glm::vec3 diffuse, glm::vec3 specular, float shininess) {
    clshade::Material m;
    m.ambient = glm::vec4(0.3f * diffuse, 1.0f);
    m.diffuse = glm::vec4(diffuse, 1.0f);
    m.specular = glm::vec4(specular, 1.0f);
    m.shininess = shininess;
    return m;
}

}  // namespace

clshade::Scene engine_scene(int width, int height) {
    clshade::Scene s;
    s.image.width = width;
    s.image.height = height;
    s.image.background = glm::vec4(0.9f, 0.9f, 0.92f, 1.0f);
    s.camera.eye = glm::vec3(560, 400, 800);
    s.camera.target = glm::vec3(40, 20, 0);
    s.camera.fovy = 40.0f;
    s.camera.near = 10.0f;
    s.camera.far = 3000.0f;
    s.lights = {test::directional({1, 2, 1.5f}, {0.9f, 0.85f, 0.8f}),
                test::directional({-1, 0.5f, -1}, {0.3f, 0.35f, 0.5f}),
                test::directional({0, -1, 0.3f}, {0.2f, 0.2f, 0.2f})};
    s.objects = {test::object(
        clshade::load_mesh("/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"),
        material({0.55f, 0.57f, 0.6f}, {0.6f, 0.6f, 0.6f}, 40.0f))};
    return s;
}

clshade::Scene sphere_scene(int width, int height, int approx_triangles) {
    // segments * (2 * rings - 2) triangles with segments = 2 * rings.
    int rings = int(std::lround(std::sqrt(approx_triangles / 4.0)));
    clshade::Scene s;
    s.image.width = width;
    s.image.height = height;
    s.camera.eye = glm::vec3(0, 0.5f, 3.2f);
    s.lights = {test::directional({1, 1, 1}, {1, 0.95f, 0.9f}),
                test::directional({-1, -0.3f, 0.5f}, {0.2f, 0.3f, 0.6f})};
    s.objects = {test::object(clshade::make_sphere(1.0f, 2 * rings, rings),
                              material({0.8f, 0.3f, 0.2f}, {0.7f, 0.7f, 0.7f}, 32.0f))};
    return s;
}

clshade::Scene lights_scene(int width, int height, int num_lights) {
    clshade::Scene s;
    s.image.width = width;
    s.image.height = height;
    s.camera.eye = glm::vec3(0, 4, 9);
    s.camera.target = glm::vec3(0, 0.5f, 0);
    s.light_model.local_viewer = true;
    s.light_model.ambient = glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
    // Cycle directional / attenuated point / spot lights around the scene.
    for (int i = 0; i < num_lights; ++i) {
        float a = 6.2831853f * float(i) / float(num_lights);
        glm::vec3 colour(0.5f + 0.5f * std::cos(a), 0.5f + 0.5f * std::cos(a + 2.1f), 0.5f + 0.5f * std::cos(a + 4.2f));
        colour *= 2.0f / float(std::max(num_lights, 2));
        clshade::Light l = test::directional({std::cos(a), 1.5f, std::sin(a)}, colour);
        if (i % 3 == 1) {
            l.position = glm::vec4(3.0f * std::cos(a), 1.5f, 3.0f * std::sin(a), 1.0f);
            l.attenuation = glm::vec3(0.5f, 0.1f, 0.02f);
        } else if (i % 3 == 2) {
            l.position = glm::vec4(2.0f * std::cos(a), 4.0f, 2.0f * std::sin(a), 1.0f);
            l.spot_direction = glm::vec3(-std::cos(a), -2.0f, -std::sin(a));
            l.spot_cutoff = 30.0f;
            l.spot_exponent = 8.0f;
            l.attenuation = glm::vec3(1.0f, 0.02f, 0.0f);
        }
        s.lights.push_back(l);
    }
    s.objects = {
        test::object(clshade::make_plane(12, 12, 256, 256), material({0.7f, 0.7f, 0.7f}, {0.3f, 0.3f, 0.3f}, 16.0f)),
        test::object(
            clshade::make_torus(1.0f, 0.35f, 128, 64), material({0.75f, 0.61f, 0.23f}, {0.63f, 0.56f, 0.37f}, 51.2f),
            glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(-2.2f, 1.0f, 0.0f)), 1.2f, glm::vec3(1, 0, 0))),
        test::object(clshade::make_sphere(1.0f, 128, 64), material({0.15f, 0.25f, 0.8f}, {0.8f, 0.8f, 0.8f}, 96.0f),
                     glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f))),
        test::object(clshade::load_mesh("/usr/share/assimp/models/PLY/Wuson.ply"),
                     material({0.7f, 0.7f, 0.6f}, {0.0f, 0.0f, 0.0f}, 0.0f),
                     glm::translate(glm::mat4(1.0f), glm::vec3(2.3f, 0.9f, 0.0f)))};
    return s;
}

clshade::Scene model_scene(const std::string& path, int width, int height, bool textured) {
    clshade::Scene s = clshade::model_scene(path);
    s.image.width = width;
    s.image.height = height;
    s.camera = clshade::frame_camera(s);
    if (!textured) {
        for (clshade::Object& o : s.objects) {
            auto mesh = std::make_shared<clshade::Mesh>(*o.mesh);
            for (clshade::MeshPart& p : mesh->parts) p.material.texture = nullptr;
            o.mesh = mesh;
        }
    }
    return s;
}

clshade::Scene pbr_scene(clshade::Scene s) {
    auto to_pbr = [](clshade::Material& m) {
        m.model = clshade::MaterialModel::Pbr;
        m.base_colour = m.diffuse;
        m.metallic = 0.5f;
        m.roughness = 0.4f;
        m.metallic_roughness_texture = m.texture;
    };
    for (clshade::Object& o : s.objects) {
        to_pbr(o.material);
        auto mesh = std::make_shared<clshade::Mesh>(*o.mesh);
        for (clshade::MeshPart& p : mesh->parts) to_pbr(p.material);
        o.mesh = mesh;
    }
    return s;
}

}  // namespace bench
