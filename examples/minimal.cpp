// minimal.cpp: the README's library example, built with the project so it cannot rot.
// Builds a scene in code, renders it on the default device and writes a PNG.
#include <cstdio>

#include <clshade/clshade.hpp>

int main(int argc, char** argv) {
    try {
        clshade::Scene scene;
        scene.image.width = 320;
        scene.image.height = 240;
        clshade::Light key;
        key.position = {1, 2, 3, 0};  // directional, towards the light
        scene.lights.push_back(key);
        clshade::Object ball;
        ball.mesh = std::make_shared<clshade::Mesh>(clshade::make_sphere(1.0f, 48, 24));
        ball.material.diffuse = {0.8f, 0.2f, 0.1f, 1.0f};
        ball.material.specular = {0.6f, 0.6f, 0.6f, 1.0f};
        ball.material.shininess = 40;
        scene.objects.push_back(ball);

        auto renderer = clshade::open_renderer(argc > 1 ? argv[1] : "");  // "cpu", "gpu", "reference", ...
        renderer->upload(scene);                                          // geometry stays on the device
        for (float x : {-2.0f, 0.0f, 2.0f}) {
            clshade::Camera cam = scene.camera;
            cam.eye = {x, 1.0f, 5.0f};
            clshade::Frame frame = renderer->render(cam);  // colour, depth, triangle ids
            clshade::write_image("minimal_" + std::to_string(int(x)) + ".png", frame.colour);
        }
        std::printf("rendered on %s\n", renderer->device_name().c_str());
    } catch (const clshade::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
