// pipeline.hpp (internal): the stages of one program variant, and the table of stages
// in launch order (pipeline.cpp). Everything around it (upload, scheduling views,
// read-back, the public facade) is in host/render/.
#pragma once

#include <atomic>

#include "cl/cl.hpp"
#include "stages/stages.hpp"

namespace clshade {

struct ViewJob;

struct Pipeline {
    explicit Pipeline(const ProgramInfo& p) : program(p), vertex(p), setup(p), bin(p), raster(p), shade(p) {}

    // A view's stages on `q` in a's arrays, in launch order (nothing here waits). Its
    // per-view inputs are already written and its arrays reserved.
    void enqueue(Queue& q, const ViewJob& job, const SceneArrays& scene, ViewArrays& a);

    // After its first frames every kernel they needed has run, so the program's binary
    // holds those kernels compiled.
    void first_frames_done() {
        if (!binary_asked.exchange(true)) keep_program_binary(program.program);
    }

    ProgramInfo program;
    VertexStage vertex;
    SetupStage setup;
    BinStage bin;
    RasterStage raster;
    ShadeStage shade;
    std::atomic<bool> binary_asked{false};  // set from either thread
};

}  // namespace clshade
