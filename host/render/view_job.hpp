// view_job.hpp (internal): one view in flight, from the moment it is prepared until its
// frame is taken: its inputs, the capacities it was enqueued with, and the host memory
// its results are read into.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "clshade/interop.hpp"
#include "render/output_table.hpp"
#include "scene_buffers.hpp"
#include "stages/stages.hpp"

namespace clshade {

struct Pipeline;

struct ViewJob {
    PreparedView view;
    Pipeline* pipe = nullptr;  // the stages of the scene it was enqueued with
    Outputs want;              // what the shade kernels write
    bool read_outputs = true;  // read them back into `out` (false: they go to device targets)
    const DeviceTargets* targets = nullptr;
    int slot = 0;      // its ViewDrawer slot: arrays and, in a batch, queue
    HostTargets host;  // the caller's memory for outputs (render_into); null: into `out`
    Capacities room;
    Frame out;
    ClsStats st{};
    uint32_t pairs = 0;  // (tile, piece) pairs the view needed
    std::vector<uint32_t> per_tile;
    // Outputs whose device element is wider than their channels, before they are repacked
    // (output_staged), by OutputIndex.
    std::array<std::vector<cls_float4>, kOutputCount> staging;
    StageEvents events;
    std::vector<cl::Event> wait;                // what its first command waits for (then cleared)
    std::vector<DeviceGeometryRange> geometry;  // the caller's device geometry when it was enqueued
    // The 8-bit colour written straight into host.colour8 or out.colour8
    // (read_back.hpp, direct_colour8), mapped for reading on map_queue once drawn.
    cl::Buffer colour8_host;
    void* colour8_mapped = nullptr;
    cl::CommandQueue map_queue;

    // What the stages need beyond the view's size and outputs.
    ViewNeeds needs() const { return ViewNeeds{view.textured_gouraud, !geometry.empty(), view.gouraud}; }
};

}  // namespace clshade
