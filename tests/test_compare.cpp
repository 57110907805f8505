// test_compare.cpp [ref]: the comparison the other tests rely on (helpers.hpp). A NaN in
// either frame's colour or depth is a mismatch that no max() can hide, coverage is
// counted from both sides (a pixel only the first frame covers, one only the second
// covers, one both cover with different triangles), and every output is held to its
// own tolerance. Frames are made by hand, so each case is known exactly.
#include <cmath>

#include "helpers.hpp"

using namespace clshade;

namespace {

// A w x h frame: uniform grey, depth 0.5, covered by triangle 7 everywhere.
Frame frame(int w = 4, int h = 3) {
    Frame f;
    f.colour = Image(w, h, 4);
    for (float& c : f.colour.pixels) c = 0.5f;
    f.depth = Image(w, h, 1);
    for (float& z : f.depth.pixels) z = 0.5f;
    f.triangle.assign(size_t(w) * h, 7u);
    return f;
}

}  // namespace

TEST_CASE("compare: equal frames are ok", "[ref][compare]") {
    test::Diff d = test::compare(frame(), frame(), 0.0f, 0.0f);
    CHECK(d.ok());
    CHECK(d.pixels == 12);
    CHECK(d.max_colour == 0.0f);
}

TEST_CASE("compare: a NaN on either side is a mismatch", "[ref][compare]") {
    for (int side = 0; side < 2; ++side) {
        INFO("NaN in frame " << side);
        Frame a = frame(), b = frame();
        Frame& bad = side ? b : a;
        bad.colour.pixels[5 * 4 + 1] = NAN;  // the max over channels used to keep the last value
        test::Diff d = test::compare(a, b, 1.0f, 1.0f);
        CHECK(d.colour_nan == 1);
        CHECK(d.colour_over == 1);
        CHECK_FALSE(d.ok());
        // A NaN in the first channel, then larger values: still counted.
        Frame c = frame(), e = frame();
        (side ? e : c).colour.pixels[0] = NAN;
        CHECK(test::compare(c, e, 1.0f).colour_over == 1);
        Frame z = frame(), y = frame();
        (side ? y : z).depth.pixels[3] = NAN;
        test::Diff dz = test::compare(z, y, 1.0f, 1.0f);
        CHECK(dz.depth_nan == 1);
        CHECK(dz.depth_over == 1);
        CHECK_FALSE(dz.ok());
    }
}

TEST_CASE("compare: coverage differences are counted from both sides", "[ref][compare]") {
    Frame a = frame(), b = frame();
    a.triangle[0] = 0xFFFFFFFFu;  // covered only in b
    b.triangle[1] = 0xFFFFFFFFu;  // covered only in a
    b.triangle[2] = 3u;           // covered by another triangle
    test::Diff d = test::compare(a, b, 0.0f);
    CHECK(d.only_b == 1);
    CHECK(d.only_a == 1);
    CHECK(d.other_triangle == 1);
    CHECK(d.owner_mismatch == 3);
    CHECK_FALSE(d.ok());
    // Symmetric: swapping the frames swaps the one-sided counts.
    test::Diff s = test::compare(b, a, 0.0f);
    CHECK(s.only_a == 1);
    CHECK(s.only_b == 1);
    CHECK(s.owner_mismatch == 3);
}

TEST_CASE("compare: each output against its own tolerance", "[ref][compare]") {
    Frame a = frame(), b = frame();
    b.colour.pixels[4] += 0.01f;
    b.depth.pixels[2] += 1e-7f;
    test::Diff d = test::compare(a, b, 0.02f, 0.0f);
    CHECK(d.colour_over == 0);
    CHECK(d.depth_over == 1);  // depth is compared exactly by default
    CHECK(d.max_colour == Approx(0.01f));
    CHECK_FALSE(d.ok());
    CHECK(test::compare(a, b, 0.005f, 1e-6f).colour_over == 1);
    CHECK(test::compare(a, b, 0.02f, 1e-6f).ok());
}
