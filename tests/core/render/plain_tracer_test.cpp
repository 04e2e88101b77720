// core/render/plain_tracer.h: what pixels see, and the same image for any thread count.

#include <cstring>

#include <tbb/global_control.h>

#include "core/error.h"
#include "core/render/plain_tracer.h"
#include "scene/builtin.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// One red unit sphere at the origin, one light, seen from +z.
World one_sphere() {
    World w;
    Material red;
    red.diffuse = {1, 0, 0};
    red.ambient = {0, 0, 0};
    w.materials.push_back(red);
    w.spheres.push_back({{0, 0, 0}, 1.0f, 0});
    w.lights.push_back({{0, 0, 10}, {1, 1, 1}});
    w.background = {0, 0, 0.5f};
    w.camera = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.785398f);
    return w;
}

} // namespace

TEST_CASE("trace_plain finds the closest primitive with its normal", "[render][plain]") {
    const World w = scene::builtin_scene("test");
    // Straight down onto the floor between the spheres.
    const PlainHit floor = trace_plain(w, Ray{{3.5f, 5.0f, 3.5f}, {0, -1, 0}, 0.0f, kInf});
    REQUIRE(floor.hit);
    CHECK(floor.t == Approx(5.0f));
    CHECK(floor.normal.y == Approx(1.0f));
    // Down onto the top of the mirror sphere (centre (-1.3, 1, 0), radius 1): t = 5 - 2.
    const PlainHit top = trace_plain(w, Ray{{-1.3f, 5.0f, 0.0f}, {0, -1, 0}, 0.0f, kInf});
    REQUIRE(top.hit);
    CHECK(top.t == Approx(3.0f));
    CHECK(top.material == w.spheres[0].material);
    // Up into the sky.
    CHECK_FALSE(trace_plain(w, Ray{{0, 0.5f, 0}, {0, 1, 0.1f}, 0.0f, kInf}).hit);
    // From under the floor, the normal faces the ray.
    const PlainHit below = trace_plain(w, Ray{{3.5f, -1.0f, 3.5f}, {0, 1, 0}, 0.0f, kInf});
    REQUIRE(below.hit);
    CHECK(below.normal.y == Approx(-1.0f));
}

TEST_CASE("a lit sphere: red where lit head-on, background around it", "[render][plain]") {
    PlainSettings s;
    s.width = 33;
    s.height = 33;
    s.samples_per_side = 1;
    const Image img = render_plain(one_sphere(), s);
    const float* centre = img.pixel(16, 16);
    // Head-on: n.l = 1, diffuse red 1, light 1.
    CHECK(centre[0] == Approx(1.0f).margin(1e-3));
    CHECK(centre[1] == 0.0f);
    CHECK(centre[2] == 0.0f);
    const float* corner = img.pixel(0, 0);
    CHECK(corner[0] == 0.0f);
    CHECK(corner[2] == 0.5f);
}

TEST_CASE("the image is bit-identical for 1 and 2 threads", "[render][plain]") {
    const World w = scene::builtin_scene("test");
    PlainSettings s;
    s.width = 97; // not a multiple of the tile size
    s.height = 61;
    s.samples_per_side = 2;
    s.aovs = {"depth", "normal"};
    Image one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = render_plain(w, s);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = render_plain(w, s);
    }
    REQUIRE(one.rgb.size() == two.rgb.size());
    CHECK(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)) == 0);
    REQUIRE(one.channels.size() == 4);
    CHECK(one.channels[0].name == "depth");
    CHECK(one.channels[1].name == "normal.X");
    for (std::size_t c = 0; c < one.channels.size(); ++c)
        CHECK(one.channels[c].values == two.channels[c].values);
}

TEST_CASE("render_plain rejects bad settings", "[render][plain]") {
    const World w = one_sphere();
    PlainSettings s;
    s.width = 0;
    CHECK_THROWS_AS(render_plain(w, s), Error);
    s.width = 8;
    s.height = 8;
    s.aovs = {"albedo"};
    CHECK_THROWS_WITH(render_plain(w, s), Catch::Contains("unknown AOV 'albedo'"));
}
