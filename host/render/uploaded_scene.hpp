// uploaded_scene.hpp (internal): the scene a renderer holds on its device: its buffers
// (geometry, materials, textures), the program variant it needs, and the caller's
// device geometry bound to its objects. Views are prepared from it.
#pragma once

#include <string>
#include <vector>

#include "render/program_variants.hpp"
#include "render/view_job.hpp"

namespace clshade {

class UploadedScene {
  public:
    // Upload `scene` (validated) on q: the same meshes again send only the materials, and
    // the textures if they changed (compared while both scenes hold theirs); textures
    // are fitted into the texture budget. Ends every device geometry binding. Returns
    // whether the geometry is new.
    bool upload(const Scene& scene, Queue& q, ProgramVariants& programs, const TextureBudget& texture_memory);
    // Take scene object `object`'s vertices from the caller's buffers on `context`.
    void bind_geometry(size_t object, const DeviceGeometry& g, cl_context context);
    // A view's inputs, with `outputs` and the device geometry bound now. InputError
    // before the first upload.
    void prepare(ViewJob& job, const View& view, const Outputs& outputs) const;
    // InputError (prefixed by `call`) unless a scene was uploaded.
    void require(const char* call = nullptr) const;

    const SceneArrays& arrays() const { return arrays_; }
    const std::vector<std::string>& warnings() const { return warnings_; }
    const Scene& scene() const { return scene_; }

  private:
    Scene scene_;
    bool uploaded_ = false;
    SceneBuffers buffers_;
    SceneArrays arrays_;
    Pipeline* pipeline_ = nullptr;  // the variant the scene needs
    std::vector<std::string> warnings_;
    std::vector<DeviceGeometryRange> device_geometry_;  // set_device_geometry's bindings, until upload()
};

}  // namespace clshade
