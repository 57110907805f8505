// test_no_device.cpp [ref]: a [cl] test without an OpenCL device must not pass silently.
// Runs this test binary again with the ICD loader pointed at no vendors (so there is no
// OpenCL platform at all) on one [cl] test: it must fail with REQUIRE_CL's message, and
// with CLSHADE_TESTS_ALLOW_NO_OPENCL=1 it must pass with a visible "SKIPPED" warning.
#include <unistd.h>

#include <climits>

#include "helpers.hpp"

namespace {

std::string self() {
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    REQUIRE(n > 0);
    return std::string(buf, size_t(n));
}

test::CliRun run_without_opencl(const std::string& env) {
    return test::run_command(
        "OCL_ICD_VENDORS=/nonexistent-clshade-vendors OPENCL_VENDOR_PATH=/nonexistent-clshade-vendors " + env + " \"" +
        self() + "\" \"the same scene twice is bit-identical\" 2>&1");
}

}  // namespace

TEST_CASE("a [cl] test without an OpenCL device fails, or is reported as skipped when allowed", "[ref][no-device]") {
    test::CliRun strict = run_without_opencl("CLSHADE_TESTS_ALLOW_NO_OPENCL=");
    INFO(strict.output);
    CHECK(strict.code != 0);
    CHECK(strict.output.find("no OpenCL CPU device: this [cl] test cannot run") != std::string::npos);
    test::CliRun allowed = run_without_opencl("CLSHADE_TESTS_ALLOW_NO_OPENCL=1");
    INFO(allowed.output);
    CHECK(allowed.code == 0);
    CHECK(allowed.output.find("SKIPPED") != std::string::npos);
}
