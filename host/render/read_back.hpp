// read_back.hpp (internal): a drawn view's results, from its device arrays to where the
// caller wants them: the caller's device buffers, the caller's host memory, or the frame.
#pragma once

#include <string>

#include "render/view_job.hpp"

namespace clshade {

// On a device that shares the host's memory, a view read back to the host gets its
// 8-bit colour written by the kernels straight into its frame's pixels or the caller's
// memory (a CL_MEM_USE_HOST_PTR buffer in job.colour8_host): no read-back copy.
void direct_colour8(ViewJob& job, Queue& q, bool host_unified_memory);
// Let go of the direct 8-bit colour buffer (once its map completed, the pixels hold
// what the kernels wrote).
void release_colour8(ViewJob& job);

// Enqueue the reads of the view's counters, then its outputs from `a`: copies into the
// caller's device targets, or reads into the host (nothing here waits).
void enqueue_read_back(ViewJob& job, cl::CommandQueue& q, const ViewArrays& a);

// The finished view's frame, with its counters and (with profiling) stage times.
Frame finish_frame(ViewJob& job, const std::string& device, bool profiling);

}  // namespace clshade
