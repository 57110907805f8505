// test_multisample.cpp [cl][ref]: several samples per pixel. The patterns themselves;
// a closed-form resolve; the kernels against the reference at 2, 4, 8 and 16 samples on
// the comparison scenes (the same owner for every sample, colour within tolerance, every
// other output bit-identical to one sample); determinism; the memory a 16384 x 16384
// view at 16 samples needs, decided before anything is allocated. (The fill rule and the
// tilings at every sample: test_raster_multisample.cpp.)
#include <algorithm>
#include <filesystem>

#include "helpers.hpp"
#include "scene_buffers.hpp"
#include "scenes.hpp"
#include "shared/coverage.h"
#include "render/view_drawer.hpp"
#include "stages/view_arrays.hpp"

using namespace clshade;

namespace {

const int kSampleCounts[] = {2, 4, 8, 16};

Frame render_with(Renderer& r, Scene s, int samples) {
    s.image.samples = samples;
    r.upload(s);
    return r.render();
}

// Two unlit quads (emission only) side by side on the plane z = 0, meeting at screen x = `edge`.
Scene two_colours(double edge, glm::vec4 left, glm::vec4 right) {
    test::ScreenPlane sp{16, 16};
    Scene s;
    s.image.width = sp.width;
    s.image.height = sp.height;
    s.camera = sp.camera();
    s.light_model.ambient = glm::vec4(0, 0, 0, 1);
    auto quad = [&](double x0, double x1, glm::vec4 colour) {
        Mesh m;
        m.positions = {sp.at(x0, 16), sp.at(x1, 16), sp.at(x1, 0), sp.at(x0, 0)};
        m.normals.assign(4, glm::vec3(0, 0, 1));
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        Material mat;
        mat.emission = colour;
        mat.ambient = glm::vec4(0, 0, 0, 1);
        mat.diffuse = glm::vec4(0, 0, 0, colour.a);
        return test::object(m, mat);
    };
    s.objects = {quad(-4, edge, left), quad(edge, 20, right)};
    return s;
}

}  // namespace

TEST_CASE("sample patterns: the Direct3D 11 standard positions, on the fixed-point grid", "[ref][multisample]") {
    // 4x as Direct3D (and llvmpipe) have it, in 1/16 pixel from the centre.
    const int four[4][2] = {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}};
    for (int s = 0; s < 4; ++s) {
        CHECK(cls_sample_dx(4, s) == four[s][0] * CLS_SUBPIXEL / 16);
        CHECK(cls_sample_dy(4, s) == four[s][1] * CLS_SUBPIXEL / 16);
    }
    CHECK(cls_sample_dx(1, 0) == 0);
    CHECK(cls_sample_dy(1, 0) == 0);
    for (int n : kSampleCounts) {
        // Distinct positions inside the pixel ([-8, 7] sixteenths), centred on the pixel.
        int sum_x = 0, sum_y = 0;
        for (int s = 0; s < n; ++s) {
            INFO(n << " samples, sample " << s);
            CHECK(std::abs(cls_sample_dx(n, s)) <= CLS_SUBPIXEL / 2);
            CHECK(std::abs(cls_sample_dy(n, s)) <= CLS_SUBPIXEL / 2);
            CHECK(cls_sample_dx(n, s) % (CLS_SUBPIXEL / 16) == 0);
            sum_x += cls_sample_dx(n, s);
            sum_y += cls_sample_dy(n, s);
            for (int t = 0; t < s; ++t)
                CHECK((cls_sample_dx(n, s) != cls_sample_dx(n, t) || cls_sample_dy(n, s) != cls_sample_dy(n, t)));
        }
        CHECK(std::abs(sum_x) <= n * CLS_SUBPIXEL / 16);
        CHECK(std::abs(sum_y) <= n * CLS_SUBPIXEL / 16);
    }
}

TEST_CASE("resolve in closed form: an edge that splits a pixel's samples 2/2 gives the mean",
          "[cl][ref][multisample]") {
    // A vertical edge through the centres of column 7 (x = 7.5): of the 4x pattern's
    // samples, x offsets -2, 6, -6, 2 sixteenths, two lie left and two right.
    const glm::vec4 red(1, 0, 0, 1), blue(0, 0, 1, 0.5f);
    Scene s = two_colours(7.5, red, blue);
    RenderOptions o;
    o.outputs = Outputs::all();
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference", o);
    for (Renderer* r : {cl.get(), ref.get()}) {
        INFO(r->device_name());
        Frame one = render_with(*r, s, 1), four = render_with(*r, s, 4);
        for (int y = 0; y < 16; ++y) {
            INFO("row " << y);
            const glm::vec4 mean = 0.5f * (red + blue);
            for (int k = 0; k < 4; ++k) CHECK(four.colour.at(7, y, k) == mean[k]);  // exact in float
            // Fully inside one quad: bit-identical to one sample.
            for (int x : {3, 11})
                for (int k = 0; k < 4; ++k) CHECK(four.colour.at(x, y, k) == one.colour.at(x, y, k));
            CHECK(four.coverage.at(7, y, 0) == 1.0f);
        }
        // Every other output is the pixel centre's.
        CHECK(four.triangle == one.triangle);
        CHECK(four.depth.pixels == one.depth.pixels);
        CHECK(four.object == one.object);
    }
    // Half the samples over the background: coverage 1/2, colour the mean with it.
    Scene half = two_colours(7.5, red, blue);
    half.objects.pop_back();
    Frame f = render_with(*cl, half, 4), centres = render_with(*cl, half, 1);
    // The counters are the centres' too: column 7's centres lie on the quad's right edge
    // (not covered), its samples left of them are.
    CHECK(f.stats.fragments == centres.stats.fragments);
    CHECK(f.stats.pixels_covered == centres.stats.pixels_covered);
    CHECK(f.stats.pixels_covered == 7 * 16);
    CHECK(f.coverage.at(7, 5, 0) == 0.5f);
    CHECK(f.coverage.at(3, 5, 0) == 1.0f);
    CHECK(f.coverage.at(11, 5, 0) == 0.0f);
    CHECK(f.colour.at(7, 5, 0) == 0.5f);  // (1 + 1 + 0 + 0) / 4 over the black background
    CHECK(f.colour.at(7, 5, 3) == 1.0f);  // the background's alpha is 1 too
}

TEST_CASE("kernels against the reference at 2, 4, 8 and 16 samples on the comparison scenes",
          "[cl][ref][multisample][end-to-end]") {
    RenderOptions o;
    o.outputs = Outputs::all();
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_renderer("reference", o);
    float worst = 0.0f;
    for (const test::NamedScene& ns : test::scenes()) {
        Frame one = render_with(*cl, ns.scene, 1);
        for (int n : kSampleCounts) {
            INFO(ns.name << ", " << n << " samples");
            Frame a = render_with(*cl, ns.scene, n), b = render_with(*ref, ns.scene, n);
            CHECK(a.sample_triangle == b.sample_triangle);  // every sample's owner
            CHECK(a.coverage.pixels == b.coverage.pixels);
            test::Diff d = test::compare(a, b, test::kColourTolerance);
            INFO(d.describe());
            CHECK(d.ok());
            worst = std::max(worst, d.max_colour);
            // Every output but colour and coverage: the pixel centre's, as at one sample.
            CHECK(a.triangle == one.triangle);
            CHECK(a.depth.pixels == one.depth.pixels);
            CHECK(a.object == one.object);
            CHECK(a.eye_distance.pixels == one.eye_distance.pixels);
            CHECK(a.normal_eye.pixels == one.normal_eye.pixels);
            CHECK(a.normal_world.pixels == one.normal_world.pixels);
            CHECK(a.barycentric.pixels == one.barycentric.pixels);
            // Sampling does change the colour (along edges; the closed-form test holds
            // the inside of a triangle bit-identical).
            CHECK(a.colour.pixels != one.colour.pixels);
        }
    }
    std::printf("kernels vs reference, multisampled comparison scenes: max colour difference %.4f/255\n",
                worst * 255.0f);
}

TEST_CASE("multisampling is deterministic: runs, work-group sizes and lane widths", "[cl][multisample][determinism]") {
    Scene s = test::tricky_scene();
    for (int n : {4, 16}) {
        s.image.samples = n;
        RenderOptions base_options;
        base_options.outputs.sample_triangle = base_options.outputs.coverage = true;
        auto base = test::cl_renderer(base_options);
        REQUIRE_CL(base);
        base->upload(s);
        const Frame expect = base->render();
        CHECK(test::identical(base->render(), expect));
        for (int lanes : {1, 4, 16}) {
            for (size_t local : {1, 64, 256}) {
                RenderOptions o = base_options;
                o.lanes = lanes;
                if (lanes == 1) o.target = KernelTarget::gpu;  // one lane: as a GPU runs it
                o.local_size = local;
                auto r = test::cl_renderer(o);
                r->upload(s);
                const Frame f = r->render();
                INFO(n << " samples, " << lanes << " lanes, local size " << local);
                CHECK(f.sample_triangle == expect.sample_triangle);
                CHECK(f.coverage.pixels == expect.coverage.pixels);
                if (lanes == 16) {
                    CHECK(test::identical(f, expect));
                } else {
                    // Another lane width is another build: the last bit of a colour (test_raster_determinism.cpp).
                    test::Diff d = test::compare(expect, f, 0.0f);
                    CHECK(d.owner_mismatch == 0);
                    CHECK(d.max_colour <= 2e-7f);
                }
            }
        }
    }
}

TEST_CASE("16384 x 16384 at 16 samples: the memory is decided before anything is allocated",
          "[cl][multisample][memory]") {
    Scene s = test::scenes().front().scene;
    s.image.width = s.image.height = kMaxImageSize;
    s.image.samples = 16;
    const SceneBuffers buffers = flatten_scene(s);
    const ClsView view = prepare_view(s, s.camera, buffers).params;
    Capacities room;
    room.guess_pairs(view);
    Outputs colour8 = Outputs::none();
    colour8.colour8 = true;
    // Samples stay on chip: the arrays grow with the pixels, a few bytes each.
    const DeviceMemory fits = ViewArrays::need(view, room, colour8, ViewNeeds{});
    const uint64_t pixels = uint64_t(kMaxImageSize) * kMaxImageSize;
    CHECK(fits.total < pixels * 16);
    CHECK(fits.largest == pixels * 4);  // depth, triangle ids, 8-bit colour: 1 GiB each
    // Device geometry adds the copy of the vertices (32 bytes each; 16 when unused).
    CHECK(ViewArrays::need(view, room, colour8, ViewNeeds{false, true}).total ==
          fits.total + uint64_t(view.num_vertices) * sizeof(ClsVertexIn) - 16);
    // Every sample's triangle as an output is 16 GiB in one buffer: more than this
    // device's largest, so the render fails at once with the memory it needs.
    Outputs samples = colour8;
    samples.sample_triangle = true;
    const DeviceMemory over = ViewArrays::need(view, room, samples, ViewNeeds{});
    CHECK(over.largest == pixels * 16 * 4);
    CHECK(over.largest_name == "sample_triangle");
    const std::string refusal = "16384 x 16384 view at 16 sample(s) per pixel needs ";
    const std::string largest = "the largest buffer, sample_triangle, 16384 MiB";
    // The decision, against a device of 8 GiB with 2 GiB buffers (any machine) ...
    DeviceFacts small;
    small.name = "a small device";
    small.global_memory = uint64_t(8) << 30;
    small.max_buffer = uint64_t(2) << 30;
    CHECK_THROWS_WITH(check_view_memory(view, over, small),
                      Catch::Contains(refusal) && Catch::Contains(largest) &&
                          Catch::Contains("a small device has 8192 MiB, at most 2048 MiB per buffer"));
    CHECK_NOTHROW(check_view_memory(view, fits, DeviceFacts{"", false, false, fits.total, fits.largest}));
    // ... and on this device, which refuses it (the view was decided before anything was
    // allocated) unless it allows a 16 GiB buffer, and then renders it.
    RenderOptions o;
    o.outputs = samples;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    cl_ulong max_buffer = 0, global = 0;
    REQUIRE(clGetDeviceInfo(test::device()->device, CL_DEVICE_MAX_MEM_ALLOC_SIZE, sizeof max_buffer, &max_buffer,
                            nullptr) == CL_SUCCESS);
    REQUIRE(clGetDeviceInfo(test::device()->device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof global, &global, nullptr) ==
            CL_SUCCESS);
    cl->upload(s);
    if (over.largest > max_buffer || over.total > global)
        CHECK_THROWS_WITH(cl->render(), Catch::Contains(refusal) && Catch::Contains(largest));
    else
        CHECK(cl->render().sample_triangle.size() == pixels * 16);
}

TEST_CASE("the CLI: --samples, --coverage and their bad values", "[cl][multisample][cli]") {
    const std::filesystem::path d = std::filesystem::path(CLSHADE_TEST_TMP) / "multisample-cli";
    std::filesystem::create_directories(d);
    const std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/showcase.json";
    const std::string png = (d / "aa.png").string(), exr = (d / "coverage.exr").string();
    test::CliRun ok = test::run_cli("render \"" + scene + "\" --width 96 --height 54 --samples 4 -o \"" + png +
                                    "\" --coverage \"" + exr + "\"");
    INFO(ok.output);
    REQUIRE(ok.code == 0);
    const Image coverage = read_image(exr);
    REQUIRE(coverage.channels == 1);
    size_t partial = 0;
    for (float c : coverage.pixels) {
        CHECK((c == 0.0f || c == 0.25f || c == 0.5f || c == 0.75f || c == 1.0f));
        partial += c > 0.0f && c < 1.0f;
    }
    CHECK(partial > 0);  // the spheres' outlines
    // A sample count that is not one, and a coverage file that cannot hold floats: exit 2, no file.
    const std::string bad = (d / "bad.png").string();
    test::CliRun three = test::run_cli("render \"" + scene + "\" --samples 3 -o \"" + bad + "\"");
    CHECK(three.code == 2);
    CHECK(three.output.find("--samples") != std::string::npos);
    test::CliRun eight_bit = test::run_cli("render \"" + scene + "\" --coverage \"" + bad + "\" -o \"" + bad + "\"");
    CHECK(eight_bit.code == 2);
    CHECK(eight_bit.output.find("--coverage") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(bad));
}
