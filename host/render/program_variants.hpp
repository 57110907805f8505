// program_variants.hpp (internal): a renderer's programs, one Pipeline per variant: for
// scenes with PBR materials, for those with textures or the alpha test, or for those with
// none of them (CLS_TEXTURES, cl.hpp's kProgram*). Each is
// built (or loaded from the program cache) the first time a scene needs it, so a
// renderer builds only the variants its scenes use.
#pragma once

#include <memory>

#include "pipeline.hpp"

namespace clshade {

class ProgramVariants {
  public:
    // For options.target and options.lanes (RenderOptions); InputError if the lanes are
    // not one of 0, 1, 4, 8, 16.
    ProgramVariants(const Queue& q, const RenderOptions& options);

    // The variant's stages (their kernels' signatures are checked when it is made).
    Pipeline& get(int textures);
    // clshade::warmup(): no binary goes to the program cache until store_binaries() (a
    // driver may serialize a program once, so the first frames' binary would lack the
    // later ones' kernels).
    void hold_binaries();
    // Store the binaries of the programs it built or loaded, whatever their origin;
    // whether every one was written.
    bool store_binaries();

  private:
    const Queue& q_;
    ProgramInfo info_;                        // target, lanes and raster rows; no program
    std::unique_ptr<Pipeline> pipelines_[3];  // [CLS_TEXTURES], each once a scene needed it
    bool hold_binaries_ = false;
};

}  // namespace clshade
