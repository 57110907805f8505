// test_public_header.cpp: the public API without OpenCL. clshade.hpp must not pull
// <CL/cl.h> into its users (only clshade/interop.hpp does): this file does not build if
// it does.
#include <clshade/clshade.hpp>

#ifdef CL_SUCCESS
#error "clshade/clshade.hpp includes the OpenCL headers; keep them in clshade/interop.hpp"
#endif

#include <catch2/catch.hpp>

TEST_CASE("the public header is free of OpenCL types", "[api]") {
    clshade::Scene scene;
    scene.objects.push_back(clshade::Object{});
    auto renderer = clshade::open_reference_renderer();
    CHECK(renderer->device_name() == "reference (C++)");
}
