// program_variants.cpp: the program variants, built when first needed.
#include "render/program_variants.hpp"

namespace clshade {
namespace {

ProgramInfo program_info(const Queue& q, KernelTarget target, int lanes) {
    const bool cpu = target == KernelTarget::automatic ? (q.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0
                                                       : target == KernelTarget::cpu;
    if (lanes == 0) lanes = cpu ? 16 : 1;
    if (lanes != 1 && lanes != 4 && lanes != 8 && lanes != 16) {
        throw InputError("lanes: " + std::to_string(lanes) + " is not one of 1, 4, 8, 16");
    }
    // With a full tile row of lanes, one work-item rasterizes the whole tile.
    const int raster_rows = lanes == CLS_TILE_SIZE ? CLS_TILE_SIZE : 1;
    return ProgramInfo{nullptr, q.device, cpu, lanes, raster_rows};
}

}  // namespace

ProgramVariants::ProgramVariants(const Queue& q, const RenderOptions& options)
    : q_(q), info_(program_info(q, options.target, options.lanes)) {}

Pipeline& ProgramVariants::get(int textures) {
    std::unique_ptr<Pipeline>& p = pipelines_[textures];
    if (!p) {
        ProgramInfo info = info_;
        info.program = shared_program(q_.context, q_.device, {info.cpu_target, info.lanes, info.raster_rows, textures});
        p = std::make_unique<Pipeline>(info);
        p->binary_asked = hold_binaries_;
    }
    return *p;
}

void ProgramVariants::hold_binaries() {
    hold_binaries_ = true;
    for (auto& p : pipelines_)
        if (p) p->binary_asked = true;
}

bool ProgramVariants::store_binaries() {
    bool stored = true;
    for (auto& p : pipelines_)
        if (p) stored = keep_program_binary(p->program.program, true) && stored;
    return stored;
}

}  // namespace clshade
