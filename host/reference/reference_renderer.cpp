// reference_renderer.cpp: the reference as a Renderer ("--device reference"): the five
// reference stages in pipeline order, timed on the host.
#include <chrono>

#include "clshade/errors.hpp"
#include "reference/reference.hpp"

namespace clshade {
namespace {

class ReferenceRenderer final : public Renderer {
  public:
    explicit ReferenceRenderer(const Outputs& outputs) : outputs_(outputs) {}

    Outputs outputs() const override { return outputs_; }

    std::string device_name() const override { return "reference (C++)"; }

    void upload(const Scene& scene) override {
        validate_scene(scene);
        scene_ = scene;
        buffers_ = flatten_scene(scene_);
        uploaded_ = true;
    }

    Frame render() override { return render(scene_.camera); }

    Frame render(const Camera& camera) override { return render_view(View{camera, {}}); }

    std::vector<Frame> render_batch(const std::vector<View>& views) override {
        std::vector<Frame> frames;
        for (const View& v : views) frames.push_back(render_view(v));
        return frames;
    }

  private:
    Frame render_view(const View& view) {
        if (!uploaded_) throw InputError(kNothingUploaded);
        Frame out;
        RenderStats& st = out.stats;
        st.device = device_name();
        st.stage_times = true;  // host time per stage
        auto clock = std::chrono::steady_clock::now();
        auto lap = [&](const char* stage) {
            auto now = std::chrono::steady_clock::now();
            st.stage_ms.emplace_back(stage, std::chrono::duration<double, std::milli>(now - clock).count());
            clock = now;
        };
        PreparedView prepared = prepare_view(scene_, buffers_, view);
        std::vector<RefVertex> verts = vertex_ref(prepared, buffers_);
        lap("vertex");
        RefSetup setup = setup_ref(prepared, buffers_, verts);
        lap("setup");
        // The alpha test only where some material has one.
        std::function<bool(uint32_t, int, int)> discard;
        if (prepared.params.alpha_test) {
            discard = [&](uint32_t tri, int x, int y) {
                return alpha_discard_ref(prepared, buffers_, verts, setup, tri, x, y);
            };
        }
        RefVisibility vis = raster_ref(prepared.params, setup.pieces, discard);  // the pixel centres
        const int n = int(prepared.params.samples);
        std::vector<RefVisibility> samples;
        for (int k = 0; n > 1 && k < n; ++k)
            samples.push_back(
                raster_ref(prepared.params, setup.pieces, discard, cls_sample_dx(n, k), cls_sample_dy(n, k)));
        lap("raster");
        out.colour = n > 1 ? resolve_ref(prepared, buffers_, verts, setup, samples)
                           : shade_ref(prepared, buffers_, verts, setup, vis);
        lap("shade");

        st.triangles_in = setup.triangles.size();
        for (const RefTriangle& t : setup.triangles) {
            st.drawn += t.category == CLS_SETUP_DRAWN;
            st.culled_nonfinite += t.category == CLS_SETUP_NONFINITE;
            st.culled_degenerate += t.category == CLS_SETUP_DEGENERATE;
            st.culled_facing += t.category == CLS_SETUP_FACING;
            st.clipped_out += t.category == CLS_SETUP_OUTSIDE;
            st.clipped_split += t.category == CLS_SETUP_DRAWN && t.split;
        }
        st.setup_triangles = setup.pieces.size();
        st.fragments = vis.fragments;
        for (uint32_t id : vis.tri) st.pixels_covered += id != CLS_NO_TRIANGLE;
        extras_ref(prepared, buffers_, verts, setup, vis, outputs_, out);
        // The same outputs as the OpenCL renderer returns.
        if (outputs_.colour8) out.colour8 = to_8bit(out.colour, prepared.params.srgb_out != 0);
        if (!outputs_.colour) out.colour = Image();
        if (outputs_.depth) {
            out.depth = Image(int(prepared.params.width), int(prepared.params.height), 1);
            out.depth.pixels = std::move(vis.depth);
        }
        const size_t pixels = vis.tri.size();
        if (outputs_.coverage) {
            out.coverage = Image(int(prepared.params.width), int(prepared.params.height), 1);
            for (size_t p = 0; p < pixels; ++p) {
                int owned = 0;
                for (const RefVisibility& sample : samples) owned += sample.tri[p] != CLS_NO_TRIANGLE;
                out.coverage.pixels[p] = n > 1 ? float(owned) / float(n) : vis.tri[p] != CLS_NO_TRIANGLE ? 1.0f : 0.0f;
            }
        }
        if (outputs_.sample_triangle) {
            out.sample_triangle = n > 1 ? std::vector<uint32_t>(pixels * size_t(n)) : vis.tri;
            for (int k = 0; n > 1 && k < n; ++k)
                for (size_t p = 0; p < pixels; ++p)
                    out.sample_triangle[p * size_t(n) + size_t(k)] = samples[size_t(k)].tri[p];
        }
        if (outputs_.triangle) out.triangle = std::move(vis.tri);
        return out;
    }

    Outputs outputs_;
    Scene scene_;
    bool uploaded_ = false;
    SceneBuffers buffers_;
};

}  // namespace

std::unique_ptr<Renderer> open_reference_renderer(const Outputs& outputs) {
    return std::make_unique<ReferenceRenderer>(outputs);
}

}  // namespace clshade
