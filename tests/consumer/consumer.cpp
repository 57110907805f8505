// consumer.cpp: renders a sphere with the reference renderer through the installed
// package and checks the picture has it in the middle and background in the corner.
#include <clshade/clshade.hpp>

#include <cstdio>

int main() {
    clshade::Scene scene;
    scene.image.width = 64;
    scene.image.height = 48;
    scene.lights.emplace_back();
    clshade::Object ball;
    ball.mesh = std::make_shared<clshade::Mesh>(clshade::make_sphere(1.0f, 16, 8));
    scene.objects.push_back(ball);
    auto renderer = clshade::open_renderer("reference");
    renderer->upload(scene);
    clshade::Frame frame = renderer->render();
    bool centre = frame.triangle[24 * 64 + 32] != 0xFFFFFFFFu;
    bool corner = frame.triangle[0] == 0xFFFFFFFFu;
    std::printf("consumer: centre %s, corner %s\n", centre ? "covered" : "EMPTY", corner ? "background" : "COVERED");
    return centre && corner ? 0 : 1;
}
