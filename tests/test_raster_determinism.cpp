// test_raster_determinism.cpp [cl]: the same scene gives bit-identical output on every
// run (depth ties go to the earlier triangle), for every work-group size and every lane
// width.
#include "helpers.hpp"
#include "scenes.hpp"

using namespace clshade;

TEST_CASE("the same scene twice is bit-identical", "[cl][determinism]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    cl->upload(test::tricky_scene());
    Frame a = cl->render(), b = cl->render();
    CHECK(test::identical(a, b));
    // The tiles' lists are in piece order (nothing here is clipped), so even the work
    // the raster did, which depends on that order, is the same.
    CHECK(a.stats.fragments == b.stats.fragments);
    CHECK(a.stats.clipped_split == 0);
    // Equal depth: the earlier object (the red sphere) keeps the pixel.
    size_t green = 0;
    for (size_t p = 0; p < a.triangle.size(); ++p) {
        uint32_t per_sphere = 40 * (2 * 20 - 2);
        green += a.triangle[p] != 0xFFFFFFFFu && a.triangle[p] >= per_sphere && a.triangle[p] < 2 * per_sphere;
    }
    CHECK(green == 0);
}

TEST_CASE("work-group size does not change a bit, lane width only the last bit of a colour", "[cl][determinism]") {
    Scene s = test::tricky_scene();
    for (int lanes : {1, 4, 16}) {
        RenderOptions base_options;
        base_options.lanes = lanes;
        if (lanes == 1) base_options.target = KernelTarget::gpu;  // one lane: as a GPU runs it
        auto base = test::cl_renderer(base_options);
        REQUIRE_CL(base);
        base->upload(s);
        Frame expect = base->render();
        for (size_t local : {1, 16, 64, 256}) {
            RenderOptions o = base_options;
            o.local_size = local;
            auto r = test::cl_renderer(o);
            r->upload(s);
            INFO("local size " << local << ", lanes " << lanes);
            Frame f = r->render();
            CHECK(test::identical(f, expect));
            CHECK(f.stats.fragments == expect.stats.fragments);
        }
        // Another lane width is another build of the kernels: PoCL's scalar and vector
        // math may round differently in the last bit, but coverage and depth are exact.
        auto wide = test::cl_renderer();
        wide->upload(s);
        Frame w = wide->render();
        test::Diff d = test::compare(expect, w, 0.0f);
        INFO("lanes " << lanes << " vs the default: " << d.describe());
        CHECK(d.owner_mismatch == 0);
        CHECK(d.depth_over == 0);  // exact, and no NaN
        CHECK(d.colour_nan == 0);
        CHECK(d.max_colour <= 2e-7f);
    }
}
