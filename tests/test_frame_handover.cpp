// test_frame_handover.cpp [cl]: render() hands over the frame it rendered rather than a
// copy of it. It once returned front() of its one-view batch, copying every output
// (at 1080p, 8 MB of 8-bit colour and 2,000 page faults a frame). Counted with a global
// operator new that tallies the blocks of at least one output's size while a render
// runs; nothing else of the frame comes near that size. Its own binary
// (clshade_handover_tests), so that the replacement touches no other test; every
// unaligned form of new and delete is replaced, so that under ASan no block is
// allocated by its operator new and freed by ours.
#include <atomic>
#include <cstdlib>
#include <new>

#include "helpers.hpp"
#include "scenes.hpp"

namespace {

std::atomic<bool> counting{false};
std::atomic<size_t> big_blocks{0};
size_t big_size = SIZE_MAX;

}  // namespace

namespace {

void* counted(std::size_t n) noexcept {
    if (counting.load(std::memory_order_relaxed) && n >= big_size) big_blocks.fetch_add(1);
    return std::malloc(n ? n : 1);
}

void* counted_or_throw(std::size_t n) {
    if (void* p = counted(n)) return p;
    throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return counted_or_throw(n); }
void* operator new[](std::size_t n) { return counted_or_throw(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

using namespace clshade;

TEST_CASE("render() hands over the frame it rendered: each output is allocated once", "[cl][frame]") {
    RenderOptions options;
    options.outputs = Outputs::none();
    options.outputs.colour8 = options.outputs.colour = options.outputs.triangle = true;
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    const Scene s = test::lit_scene(256, 192);
    cl->upload(s);
    cl->render();  // the device buffers' first allocations
    big_size = size_t(256) * 192 * 4;
    big_blocks = 0;
    counting = true;
    Frame f = cl->render();
    counting = false;
    CHECK(f.colour8.pixels.size() == big_size);
    CHECK(big_blocks == 3);  // colour8, colour, triangle
}
