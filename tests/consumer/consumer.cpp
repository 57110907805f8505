// consumer.cpp: a library user's program. Renders one triangle with the reference
// renderer through the public API only, and checks a pixel inside it and one outside.
// Built against an install (find_package, pkg-config) and as a subdirectory
// (add_subdirectory): see run.sh.

// The package defines nothing for its users (the OpenCL version is theirs), and its
// include path is include/ only (not clshade's host/ and kernels/).
#ifdef CL_TARGET_OPENCL_VERSION
#error "clshade's package defines CL_TARGET_OPENCL_VERSION for its users"
#endif
#if __has_include("scene_buffers.hpp") || __has_include("cl/cl.hpp") || __has_include("shared/types.h")
#error "clshade's package puts its own host/ or kernels/ on its users' include path"
#endif

#include <clshade/clshade.hpp>

#include <cstdio>

bool interop_compiles_with_opencl_hpp_first();
bool interop_compiles_with_opencl_hpp_after();

int main() {
    clshade::Scene scene;
    scene.image.width = 64;
    scene.image.height = 48;
    scene.lights.emplace_back();  // directional, from (1, 1, 1)
    auto mesh = std::make_shared<clshade::Mesh>();
    mesh->positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    mesh->normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    mesh->triangles = {{0, 1, 2}};
    clshade::Object object;
    object.mesh = mesh;
    scene.objects.push_back(object);

    auto renderer = clshade::open_renderer("reference");
    renderer->upload(scene);
    clshade::Frame frame = renderer->render();  // the scene's camera: from +Z at the origin
    const int w = scene.image.width, cx = w / 2, cy = scene.image.height / 2;
    bool centre = frame.triangle[size_t(cy) * w + cx] == 0 && frame.colour.at(cx, cy, 0) > 0.1f;
    bool corner = frame.triangle[0] == 0xFFFFFFFFu;
    bool interop = interop_compiles_with_opencl_hpp_first() && interop_compiles_with_opencl_hpp_after();
    std::printf("consumer: centre %s, corner %s, %s\n", centre ? "lit triangle 0" : "WRONG",
                corner ? "background" : "COVERED", interop ? "interop linked" : "interop WRONG");
    return centre && corner && interop ? 0 : 1;
}
