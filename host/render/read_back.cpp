// read_back.cpp: a drawn view's counters and outputs, from the device to the frame (or
// the caller's targets). Every output is handled by its row of CLSHADE_OUTPUTS; only the
// 8-bit colour (written in place on host-memory devices) and the per-sample triangles
// (the centre's triangles at one sample) have a case of their own.
#include "render/read_back.hpp"

#include <map>
#include <type_traits>

namespace clshade {
namespace {

template <typename T, typename H>
void read(cl::CommandQueue& q, const cl::Buffer& from, size_t count, H* to) {
    q.enqueueReadBuffer(from, CL_FALSE, 0, count * sizeof(T), to);
}

// The device buffer that holds output `index` of the view.
const cl::Buffer& output_buffer(const ViewArrays& a, const cl::Buffer& own, int index, const ClsView& view) {
    if (index == kOutput_colour8) return a.colour8_target();
    if (index == kOutput_sample_triangle && view.samples == 1) return a.triangle.buffer();  // the sample is the centre
    return own;
}

// One output into the host: the frame's image or the caller's memory, through staging
// where the device element is wider than the channels.
template <typename H, typename D, int channels, typename I>
void read_output(ViewJob& job, cl::CommandQueue& q, const cl::Buffer& from, int index, bool want, H* target, I& image,
                 bool per_sample) {
    const ClsView& view = job.view.params;
    const size_t pixels = size_t(view.width) * view.height, n = output_count(pixels, view.samples, per_sample);
    job.staging[index].clear();
    if (index == kOutput_colour8 && job.colour8_host()) {
        job.map_queue = q;
        job.colour8_mapped = q.enqueueMapBuffer(job.colour8_host, CL_FALSE, CL_MAP_READ, 0, pixels * sizeof(cl_uchar4));
        return;
    }
    if (!want) return;
    if constexpr (output_staged<H, D>(channels)) {
        static_assert(std::is_same_v<D, cls_float4>, "staged outputs are float4 on the device");
        job.staging[index].resize(n);
        read<D>(q, from, n, job.staging[index].data());
    } else {
        read<D>(q, from, n, place(target, image, int(view.width), int(view.height), channels, n * channels));
    }
}

// A staged output into the host as its channels (x, y, z of each float4).
template <typename H, typename D, int channels, typename I>
void repack(const std::vector<cls_float4>& from, H* target, I& image, int w, int h) {
    if constexpr (output_staged<H, D>(channels)) {
        if (from.empty()) return;
        H* to = place(target, image, w, h, channels, from.size() * channels);
        for (const cls_float4& v : from) {
            to[0] = v.x, to[1] = v.y, to[2] = v.z;
            to += channels;
        }
    }
}

}  // namespace

void direct_colour8(ViewJob& job, Queue& q, bool host_unified_memory) {
    release_colour8(job);
    if (!host_unified_memory || !job.want.colour8 || !job.read_outputs || job.targets) return;
    const ClsView& view = job.view.params;
    const int w = int(view.width), h = int(view.height);
    const size_t n = size_t(w) * h * sizeof(cl_uchar4);  // bytes, a byte per channel
    job.colour8_host = cl::Buffer(q.context, CL_MEM_WRITE_ONLY | CL_MEM_USE_HOST_PTR, n,
                                  place(job.host.colour8, job.out.colour8, w, h, 4, n));
}

void release_colour8(ViewJob& job) {
    if (!job.colour8_host()) return;
    if (job.colour8_mapped) job.map_queue.enqueueUnmapMemObject(job.colour8_host, job.colour8_mapped);
    job.colour8_host = cl::Buffer();
    job.colour8_mapped = nullptr;
}

void enqueue_read_back(ViewJob& job, cl::CommandQueue& q, const ViewArrays& a) {
    const ClsView& view = job.view.params;
    const size_t pixels = size_t(view.width) * view.height, tiles = size_t(view.tiles_x) * view.tiles_y;
    job.per_tile.resize(tiles * 2);
    read<ClsStats>(q, a.stats.buffer(), 1, &job.st);
    read<cl_uint>(q, a.pairs_needed.buffer(), 1, &job.pairs);
    read<cl_uint>(q, a.tile_stats.buffer(), tiles * 2, job.per_tile.data());
    if (job.targets) {
        const DeviceTargets& t = *job.targets;
        auto copy = [&](cl_mem to, const cl::Buffer& from, size_t bytes) {
            if (to) q.enqueueCopyBuffer(from, cl::Buffer(to, true), 0, 0, bytes);
        };
#define CLSHADE_OUTPUT_COPY(name, on, frame_t, host_t, device_t, channels, per_sample) \
    copy(t.name, output_buffer(a, a.name.buffer(), kOutput_##name, view),              \
         output_count(pixels, view.samples, per_sample) * sizeof(device_t));
        CLSHADE_OUTPUTS(CLSHADE_OUTPUT_COPY)
#undef CLSHADE_OUTPUT_COPY
    }
    if (!job.read_outputs) return;
#define CLSHADE_OUTPUT_READ(name, on, frame_t, host_t, device_t, channels, per_sample)                       \
    read_output<host_t, device_t, channels>(job, q, output_buffer(a, a.name.buffer(), kOutput_##name, view), \
                                            kOutput_##name, job.want.name, job.host.name, job.out.name, per_sample);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_READ)
#undef CLSHADE_OUTPUT_READ
}

Frame finish_frame(ViewJob& job, const std::string& device, bool profiling) {
    release_colour8(job);
    Frame out = std::move(job.out);
    const int w = int(job.view.params.width), h = int(job.view.params.height);
#define CLSHADE_OUTPUT_REPACK(name, on, frame_t, host_t, device_t, channels, per_sample) \
    repack<host_t, device_t, channels>(job.staging[kOutput_##name], job.host.name, out.name, w, h);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_REPACK)
#undef CLSHADE_OUTPUT_REPACK
    const ClsStats& st = job.st;
    RenderStats& s = out.stats;
    s.device = device;
    s.triangles_in = st.triangles_in;
    s.culled_nonfinite = st.culled_nonfinite;
    s.culled_degenerate = st.culled_degenerate;
    s.culled_facing = st.culled_facing;
    s.clipped_out = st.clipped_out;
    s.clipped_split = st.clipped_split;
    s.drawn = st.drawn;
    s.setup_triangles = st.setup_tris;
    s.tile_pairs = job.pairs;
    for (size_t t = 0; t * 2 < job.per_tile.size(); ++t) {
        s.fragments += job.per_tile[2 * t];
        s.pixels_covered += job.per_tile[2 * t + 1];
    }
    s.stage_times = profiling;
    if (profiling) {
        std::map<std::string, double> ms;
        std::vector<std::string> order;
        for (auto& [stage, ev] : job.events) {
            double t =
                (ev.getProfilingInfo<CL_PROFILING_COMMAND_END>() - ev.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
                1e-6;
            if (!ms.count(stage)) order.push_back(stage);
            ms[stage] += t;
        }
        for (const std::string& stage : order) s.stage_ms.emplace_back(stage, ms[stage]);
    }
    return out;
}

}  // namespace clshade
