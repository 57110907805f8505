// uploaded_scene.cpp: a scene's buffers onto the device, and the caller's device geometry.
#include "render/uploaded_scene.hpp"

#include <algorithm>

#include "render/device_rendering.hpp"

namespace clshade {

bool UploadedScene::upload(const Scene& scene, Queue& q, ProgramVariants& programs,
                           const TextureBudget& texture_memory) {
    device_geometry_.clear();  // the caller's device geometry ends here
    const bool keep_geometry = same_meshes(scene_, scene);
    std::vector<TextureEntry> before, after;
    flatten_materials(scene_, nullptr, &before);
    std::vector<ClsMaterial> materials = flatten_materials(scene, nullptr, &after);
    auto any = [&](auto f) { return std::any_of(materials.begin(), materials.end(), f); };
    const int textures = any(material_pbr) ? kProgramPbr
                         : any([](const ClsMaterial& m) { return m.texture >= 0 || m.alpha_cutoff >= 0.0f; })
                             ? kProgramTextures
                             : kProgramPlain;
    Pipeline* pipe = nullptr;
    cl_guard([&] { pipe = &programs.get(textures); });  // built (or loaded) when first needed
    const bool keep_textures = keep_geometry && before == after;
    scene_ = scene;
    try {
        if (keep_geometry) {
            buffers_.materials = std::move(materials);
            if (!keep_textures) flatten_textures(after, buffers_);
        } else {
            buffers_ = flatten_scene(scene_);
        }
        if (!keep_textures) warnings_ = fit_textures(buffers_, after, texture_memory);
        cl_guard([&] {
            if (!keep_geometry) {
                write_array(q, arrays_.vertices, buffers_.vertices, CL_TRUE);
                write_array(q, arrays_.vertex_attrs, buffers_.vertex_attrs, CL_TRUE);
                write_array(q, arrays_.triangles, buffers_.triangles, CL_TRUE);
            }
            if (!keep_textures) {
                write_array(q, arrays_.textures, buffers_.textures, CL_TRUE);
                write_array(q, arrays_.texels, buffers_.texels, CL_TRUE);
            }
            write_array(q, arrays_.materials, buffers_.materials, CL_TRUE);
        });
    } catch (...) {
        // A scene that did not reach the device is not there: the next upload starts afresh.
        scene_ = Scene{};
        buffers_ = SceneBuffers{};
        pipeline_ = nullptr;
        uploaded_ = false;
        throw;
    }
    pipeline_ = pipe;
    uploaded_ = true;
    return !keep_geometry;
}

void UploadedScene::bind_geometry(size_t object, const DeviceGeometry& g, cl_context context) {
    require("set_device_geometry");
    if (object >= scene_.objects.size()) {
        throw InputError("set_device_geometry: object " + std::to_string(object) + " of a scene with " +
                         std::to_string(scene_.objects.size()) + " objects");
    }
    const cl_uint first = buffers_.first_vertex[object];
    const cl_uint count = cl_uint(scene_.objects[object].mesh->positions.size());
    auto checked = [&](cl_mem m, const char* what) {
        const size_t bytes = size_t(count) * sizeof(cls_float4);
        check_caller_buffer(
            m, context, bytes, "set_device_geometry: object " + std::to_string(object) + "'s " + what + " buffer",
            "its " + std::to_string(count) + " vertices need " + std::to_string(bytes) + " (a float4 each)");
        return cl::Buffer(m, true);
    };
    DeviceGeometryRange bound{object, first, count, {}, {}};
    if (g.positions) {
        bound.positions = checked(g.positions, "positions");
        if (g.normals) bound.normals = checked(g.normals, "normals");
    } else if (g.normals) {
        throw InputError("set_device_geometry: normals without positions");
    }
    device_geometry_.erase(std::remove_if(device_geometry_.begin(), device_geometry_.end(),
                                          [&](const DeviceGeometryRange& b) { return b.object == object; }),
                           device_geometry_.end());
    if (g.positions) device_geometry_.push_back(std::move(bound));
}

void UploadedScene::prepare(ViewJob& job, const View& view, const Outputs& outputs) const {
    job.view = prepare_view(scene_, buffers_, view);
    job.pipe = pipeline_;
    job.want = outputs;
    job.geometry = device_geometry_;
}

void UploadedScene::require(const char* call) const {
    if (uploaded_) return;
    throw InputError(call ? std::string(call) + ": " + kNothingUploaded : std::string(kNothingUploaded));
}

}  // namespace clshade
