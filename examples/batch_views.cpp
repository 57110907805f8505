// batch_views.cpp: a compute user's view of clshade: upload a mesh once, render a batch
// of views in one call, and copy the 8-bit colour and the exact triangle ids into the
// program's own buffers (here, one contiguous array per output for all views).
#include <cstdio>
#include <cstring>

#include <clshade/clshade.hpp>

int main(int argc, char** argv) {
    try {
        clshade::Scene scene = clshade::load_scene(argc > 1 ? argv[1] : "examples/materials.json");
        scene.image.width = 256;
        scene.image.height = 128;
        clshade::RenderOptions options;
        options.outputs = clshade::Outputs::none();
        options.outputs.colour8 = options.outputs.triangle = true;
        auto renderer = clshade::open_renderer(argc > 2 ? argv[2] : "", options);
        renderer->upload(scene);

        std::vector<clshade::View> views;
        for (const clshade::Camera& c : clshade::orbit_cameras(scene.camera, 16)) views.push_back({c, {}});
        std::vector<clshade::Frame> frames = renderer->render_batch(views);

        const size_t pixels = size_t(scene.image.width) * scene.image.height;
        std::vector<unsigned char> rgba(views.size() * pixels * 4);  // the program's own buffers
        std::vector<uint32_t> ids(views.size() * pixels);
        for (size_t v = 0; v < frames.size(); ++v) {
            std::memcpy(&rgba[v * pixels * 4], frames[v].colour8.pixels.data(), pixels * 4);
            std::memcpy(&ids[v * pixels], frames[v].triangle.data(), pixels * 4);
        }
        size_t covered = 0;
        for (uint32_t id : ids) covered += id != 0xFFFFFFFFu;
        std::printf("%zu views of %dx%d on %s: %zu covered pixels\n", frames.size(), scene.image.width,
                    scene.image.height, renderer->device_name().c_str(), covered);
    } catch (const clshade::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
