// warmup.cpp: clshade::warmup(), which compiles every kernel a scene can need and keeps
// the programs in the program cache.
#include "cl/program_cache.hpp"
#include "render/device_rendering.hpp"
#include "shared/types.h"

namespace clshade {
namespace {

// warmup()'s scene: a cube in each shading mode under a point light and a spot light,
// textured and alpha-tested (for the plain program variant, neither; for the PBR one,
// with a textured PBR cube besides), so that every kernel and every branch a scene can
// need runs.
Scene warmup_scene(int variant) {
    const bool textures = variant != kProgramPlain;
    auto texture = std::make_shared<Texture>();
    texture->width = texture->height = 4;
    texture->source = "warmup texture";
    for (int i = 0; i < 16; ++i) texture->texels.push_back(glm::vec4(i & 1, (i >> 1) & 1, 1, (i & 3) ? 1.0f : 0.0f));
    auto cube = std::make_shared<Mesh>(make_cube(1.0f));
    for (const glm::vec3& p : cube->positions) cube->uvs.emplace_back(p.x + p.z, p.y + p.z);
    Scene scene;
    scene.image.width = 64, scene.image.height = 48;
    scene.camera.eye = {0, 1, 4};
    Light point, spot;
    point.position = {2, 2, 2, 1};
    point.attenuation = {1, 0.1f, 0.01f};
    spot.position = {0, 3, 3, 1};
    spot.spot_direction = {0, -1, -1};
    spot.spot_cutoff = 40, spot.spot_exponent = 8;
    scene.lights = {point, spot};
    const Shading modes[3] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    for (int i = 0; i < 3; ++i) {
        Object o;
        o.mesh = cube;
        o.world_from_object = make_transform({1.2f * (i - 1), 0, 0}, {30, 1, 1, 0});
        o.material.specular = glm::vec4(0.5f);
        o.material.shininess = 20;
        if (textures) {
            o.material.texture = texture;
            o.material.alpha_cutoff = 0.5f;
        }
        o.shading = modes[i];
        scene.objects.push_back(o);
    }
    if (variant == kProgramPbr) {
        Object o = scene.objects[0];
        o.world_from_object = make_transform({0, 1.2f, 0}, {30, 1, 1, 0});
        o.material.model = MaterialModel::Pbr;
        o.material.metallic_roughness_texture = o.material.emissive_texture = o.material.occlusion_texture = texture;
        scene.objects.push_back(o);
    }
    return scene;
}

}  // namespace

WarmupResult warmup(const std::string& device, const RenderOptions& options) {
    RenderOptions all = options;
    all.outputs = Outputs::all();
    std::unique_ptr<Renderer> renderer = open_renderer(device, all);
    detail::DeviceRendering* cl = renderer->device_rendering();
    if (!cl) throw InputError("warmup: the reference renderer has no kernels to compile");
    cl->hold_binaries();
    for (int variant : {kProgramPbr, kProgramTextures, kProgramPlain}) {  // every program variant
        Scene scene = warmup_scene(variant);
        for (int samples : {1, 4}) {
            scene.image.samples = samples;
            renderer->upload(scene);
            renderer->render();
        }
        // And with device geometry (vertex_gather).
        std::vector<cls_float4> positions;
        for (const glm::vec3& p : scene.objects[0].mesh->positions) positions.push_back(cls_float4{p.x, p.y, p.z, 1});
        cl_guard([&] {
            cl::Buffer buffer(cl::Context(cl->context(), true), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                              positions.size() * sizeof(cls_float4), positions.data());
            cl->set_device_geometry(0, DeviceGeometry{buffer(), nullptr});
            renderer->render();
        });
    }
    WarmupResult result{renderer->device_name(), program_cache_dir(), cl->store_binaries(), ""};
    if (result.cache_dir.empty()) {
        result.cache_off = "CLSHADE_CACHE_DIR is empty, or the kernels come from CLSHADE_KERNEL_DIR";
    } else if (std::string why = program_cache_refusal(result.cache_dir); !why.empty()) {
        result.cache_off = "the cache folder " + why + "; it is not used";
        result.cache_dir.clear();
    }
    return result;
}

}  // namespace clshade
