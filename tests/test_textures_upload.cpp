// test_textures_upload.cpp [cl][ref]: textures on the device: the same meshes uploaded
// again with another texture (or none) render the new one, and textures over the
// device's texture memory are downscaled a level at a time, with a warning.
#include <algorithm>
#include <cmath>

#include "textured_quads.hpp"

using namespace clshade;
using namespace test::textures;

TEST_CASE("the same meshes uploaded again with another texture render the new one", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    auto red = texture(2, 2, [](int, int) { return glm::vec4(1, 0, 0, 1); });
    auto blue = texture(2, 2, [](int, int) { return glm::vec4(0, 0, 1, 1); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1}), unlit(red)));
    RenderOptions options;
    options.outputs = Outputs::all();
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(1, 0, 0, 1)));
    s.objects[0].material.texture = blue;  // the same mesh: only materials and textures go again
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(0, 0, 1, 1)));
    // Neither a texture nor the alpha test: the program without them (as a new
    // renderer's), then back to the one with them.
    s.objects[0].material.texture = nullptr;
    cl->upload(s);
    const Frame plain = cl->render();
    CHECK(close(pixel(plain, 20, 20), glm::vec4(1, 1, 1, 1)));
    auto fresh = test::cl_renderer(options);
    fresh->upload(s);
    CHECK(test::identical(plain, fresh->render()));
    s.objects[0].material.texture = red;
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(1, 0, 0, 1)));
}

TEST_CASE("textures over the device's texture memory are downscaled a level at a time, with a warning",
          "[cl][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    // A 64 x 64 float checker (5461 texels with its chain, 16 bytes each) and a 16 x 16
    // 8-bit one (341, 4 bytes each): room for 1365 float texels and 341 8-bit ones keeps
    // the small one and halves the large one, to its level 1.
    auto large =
        texture(64, 64, [](int i, int j) { return glm::vec4(float((i + j) % 2), float(i % 3) / 2.0f, 0.5f, 1.0f); });
    auto small = texture(16, 16, [](int i, int j) { return glm::u8vec4((i + j) % 2 * 255, i % 3 * 127, 128, 255); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 32, {0, 0}, {1, 1}), unlit(large)));
    s.objects.push_back(test::object(quad(sp, 0, 32, 64, 64, {0, 0}, {1, 1}), unlit(small)));
    RenderOptions options;
    options.outputs = Outputs::all();
    options.texture_memory = 1365 * 16 + 341 * 4;
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    cl->upload(s);
    const std::vector<std::string> warnings = cl->upload_warnings();
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("test texture: texture downscaled from 64 x 64 to 32 x 32") == 0);
    const Frame fitted = cl->render();
    // The fitted texel array: the large one's level 1 on (1365 texels, four words each),
    // then the small one's whole chain (341 words), nothing more.
    SceneBuffers b = flatten_scene(s);
    CHECK(fit_textures(b, {{large.get(), false}, {small.get(), false}}, {options.texture_memory, true}).size() == 1);
    CHECK(b.texels.size() == 1365 * 4 + 341);
    CHECK(b.textures[1].offset[0] == 1365 * 4);
    CHECK(b.textures[1].format == CLS_TEXELS_RGBA8);
    // The same as the scene whose large texture is its own level 1 from the start.
    const MipChain chain = build_mip_chain(*large);
    auto half = std::make_shared<Texture>(*large);
    half->width = half->height = 32;
    half->texels.assign(chain.texels.begin() + long(chain.offset[1]), chain.texels.begin() + long(chain.offset[2]));
    s.objects[0].material.texture = half;
    options.texture_memory = 0;
    auto plain = test::cl_renderer(options);
    plain->upload(s);
    CHECK(plain->upload_warnings().empty());
    CHECK(test::identical(fitted, plain->render()));
    // Not even 1 x 1 images fit: an InputError naming the caller's limit, which it is (it
    // named the device's room before), also below one texel. A failed upload leaves no
    // scene: uploading it again fails again (it was taken as uploaded before), and there
    // is nothing to render.
    for (uint64_t bytes : {uint64_t(sizeof(cls_float4)), uint64_t(1)}) {
        options.texture_memory = bytes;
        auto none = test::cl_renderer(options);
        CHECK_THROWS_AS(none->upload(s), InputError);
        CHECK_THROWS_WITH(none->upload(s), Catch::Contains("texture_memory: the scene's 2 textures do not fit "
                                                           "texture_memory's " +
                                                           std::to_string(bytes) + " bytes for textures"));
        CHECK_THROWS_AS(none->render(), InputError);
    }
}
