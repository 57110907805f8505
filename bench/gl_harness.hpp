// gl_harness.hpp: Mesa llvmpipe (through OSMesa) rendering a clshade scene, for the
// side-by-side bench: OpenGL's fixed-function lighting (glLight/glMaterial) for
// gouraud, and a GLSL program with the same equation for phong (per fragment) and
// flat (per triangle, lit at the centroid with the face normal).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <clshade/scene.hpp>

namespace bench {

class GlHarness {
  public:
    GlHarness();
    ~GlHarness();
    std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    // Upload the scene's meshes (once) and set its lights and materials; with
    // image.samples > 1, frames are drawn into a multisampled framebuffer of that many
    // samples (llvmpipe's own multisampling) and resolved into the image.
    void upload(const clshade::Scene& scene);
    // Draw one frame of the uploaded scene in `mode` and wait for it (glFinish).
    void render(clshade::Shading mode);
    // The last frame, RGBA8, row 0 at the top.
    std::vector<unsigned char> pixels() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace bench
