// fuzz_mesh.cpp: libFuzzer harness for mesh files (load_mesh through assimp). The first
// input byte picks the file's extension, and so the importer: (byte - '0') % 9 indexes
// .ply .obj .stl .off .gltf .glb .dae .fbx .3ds, so '0' is PLY, '1' OBJ and so on; the rest
// is the file. A mesh that loads is checked the way a scene's is (mesh_warning,
// validate_scene) and rendered by the reference renderer at a few pixels. A
// clshade::Error is the expected answer to a bad file; anything else (a crash, another
// exception, a sanitizer report, a hang) is a finding.
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz_common.hpp"
#include "scene/scene_internal.hpp"

// The import's own deadline (load_mesh's child process) well inside libFuzzer's -timeout
// of 10 s, so that an importer that hangs is the InputError it is for users, not a hang.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    setenv("CLSHADE_IMPORT_TIMEOUT", "3", 1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const char* const extensions[] = {"ply", "obj", "stl", "off", "gltf", "glb", "dae", "fbx", "3ds"};
    if (size < 1) return 0;
    const char* ext = extensions[uint8_t(data[0] - '0') % 9];
    std::string path = fuzz::write_file(std::string("in.") + ext, data + 1, size - 1);
    try {
        clshade::Mesh mesh = clshade::load_mesh(path);
        clshade::mesh_warning(mesh);
        clshade::Scene scene;
        scene.lights.emplace_back();
        scene.objects.emplace_back();
        scene.objects.back().mesh = std::make_shared<clshade::Mesh>(std::move(mesh));
        clshade::validate_scene(scene);
        fuzz::render_tiny(scene);
        fuzz::report("loaded");
    } catch (const clshade::Error& e) {
        fuzz::report(e.what());
    }
    return 0;
}
