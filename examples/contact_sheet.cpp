// contact_sheet.cpp: render model files from their files alone (the default scene of
// clshade::model_scene: framed, upright, the default light rig) and tile the pictures
// into one image, row by row in the order given.
//
//   clshade_contact_sheet OUT.png LIST.txt [MODEL_DIR] [--columns N] [--size WxH] [--device SPEC]
//
// LIST.txt names one model per line (relative to MODEL_DIR, default: the list's folder),
// optionally followed by its up axis (+z, ...); '#' starts a comment line. A model that
// cannot be rendered stops the sheet with its error.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <clshade/clshade.hpp>

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    int columns = 6, w = 200, h = 150;
    std::string device;
    std::vector<std::string> positional;
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--columns" && i + 1 < args.size())
            columns = std::stoi(args[++i]);
        else if (args[i] == "--size" && i + 1 < args.size())
            std::sscanf(args[++i].c_str(), "%dx%d", &w, &h);
        else if (args[i] == "--device" && i + 1 < args.size())
            device = args[++i];
        else
            positional.push_back(args[i]);
    }
    if (positional.size() < 2 || columns < 1 || w < 1 || h < 1) {
        std::fprintf(stderr,
                     "usage: clshade_contact_sheet OUT.png LIST.txt [MODEL_DIR] [--columns N] [--size WxH] "
                     "[--device SPEC]\n");
        return 2;
    }
    namespace fs = std::filesystem;
    const std::string dir = positional.size() > 2 ? positional[2] : fs::path(positional[1]).parent_path().string();
    std::vector<std::pair<std::string, std::string>> models;  // path, up axis
    std::ifstream list(positional[1]);
    for (std::string line; std::getline(list, line);) {
        std::istringstream words(line);
        std::string path, up;
        if (!(words >> path) || path[0] == '#') continue;
        words >> up;
        models.emplace_back((fs::path(dir) / path).string(), up);
    }
    if (models.empty()) {
        std::fprintf(stderr, "%s: no models listed\n", positional[1].c_str());
        return 2;
    }
    try {
        clshade::RenderOptions options;
        options.outputs.depth = options.outputs.triangle = false;
        auto renderer = clshade::open_renderer(device, options);
        const int rows = int((models.size() + size_t(columns) - 1) / size_t(columns));
        const glm::vec4 background(0.15f, 0.15f, 0.18f, 1.0f);
        clshade::Image sheet(columns * w, rows * h, 4);
        for (size_t p = 0; p < sheet.pixels.size(); ++p) sheet.pixels[p] = background[int(p % 4)];
        for (size_t m = 0; m < models.size(); ++m) {
            clshade::MeshOptions mesh;
            if (!models[m].second.empty()) mesh.up = clshade::parse_up_axis(models[m].second);
            clshade::Scene scene = clshade::model_scene(models[m].first, mesh);
            scene.image.width = w;
            scene.image.height = h;
            scene.image.background = background;
            scene.camera = clshade::frame_camera(scene);
            renderer->upload(scene);
            clshade::Frame f = renderer->render();
            const int x0 = int(m % size_t(columns)) * w, y0 = int(m / size_t(columns)) * h;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    for (int c = 0; c < 4; ++c) sheet.at(x0 + x, y0 + y, c) = f.colour.at(x, y, c);
            std::printf("%s: %llu pixels covered\n", models[m].first.c_str(),
                        (unsigned long long)f.stats.pixels_covered);
        }
        clshade::write_image(positional[0], sheet);
    } catch (const clshade::Error& e) {
        std::fprintf(stderr, "clshade_contact_sheet: %s\n", e.what());
        return 1;
    }
    return 0;
}
