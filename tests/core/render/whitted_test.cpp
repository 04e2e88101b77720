// core/render/whitted.h: what pixels see, and the same image for any thread count.

#include <cmath>
#include <cstring>

#include <tbb/global_control.h>

#include "core/error.h"
#include "core/render/whitted.h"
#include "scene/builtin.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// One red unit sphere at the origin, one light, seen from +z.
World one_sphere() {
    WorldInput w;
    Material red;
    red.diffuse = {1, 0, 0};
    red.ambient = {0, 0, 0};
    w.materials.push_back(red);
    w.geometry.spheres.push_back({Affine::identity(), 1.0f});
    w.sphere_material.push_back(0);
    w.lights.push_back({{0, 0, 10}, {1, 1, 1}});
    w.background = {0, 0, 0.5f};
    w.camera = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.785398f);
    return build_world(std::move(w));
}

} // namespace

TEST_CASE("the test scene through the BVH: the closest primitive with its normal",
          "[render][whitted]") {
    const World w = scene::builtin_scene("test");
    const Geometry& g = w.geometry;
    // Straight down onto the floor between the spheres: y = 0, normal (0, 1, 0) by winding.
    const Hit floor = g.intersect1(Ray{{3.5f, 5.0f, 3.5f}, {0, -1, 0}, 0.0f, kInf});
    REQUIRE(floor.prim >= 0);
    CHECK(PrimKind(floor.kind) == PrimKind::triangle);
    CHECK(floor.t == Approx(5.0f));
    CHECK(std::fabs(floor.ng.y) == Approx(1.0f));
    // Down onto the top of the mirror sphere (centre (-1.3, 1, 0), radius 1): t = 5 - 2.
    const Hit top = g.intersect1(Ray{{-1.3f, 5.0f, 0.0f}, {0, -1, 0}, 0.0f, kInf});
    REQUIRE(top.prim == 0);
    CHECK(PrimKind(top.kind) == PrimKind::sphere);
    CHECK(top.t == Approx(3.0f));
    CHECK(top.ng.y == Approx(1.0f));
    CHECK(w.material_of(top) == w.sphere_material[0]);
    // Up into the sky.
    CHECK(g.intersect1(Ray{{0, 0.5f, 0}, {0, 1, 0.1f}, 0.0f, kInf}).prim == -1);
    CHECK_FALSE(g.occluded1(Ray{{0, 0.5f, 0}, {0, 1, 0.1f}, 0.0f, kInf}));
    CHECK(g.occluded1(Ray{{3.5f, 5.0f, 3.5f}, {0, -1, 0}, 0.0f, kInf}));
}

TEST_CASE("a lit sphere: red where lit head-on, background around it", "[render][whitted]") {
    WhittedSettings s;
    s.width = 33;
    s.height = 33;
    s.samples_per_side = 1;
    const Image img = render_whitted(one_sphere(), s);
    test::require_finite(img);
    const float* centre = img.pixel(16, 16);
    // Head-on: n.l = 1, diffuse red 1, light 1.
    CHECK(centre[0] == Approx(1.0f).margin(1e-3));
    CHECK(centre[1] == 0.0f);
    CHECK(centre[2] == 0.0f);
    const float* corner = img.pixel(0, 0);
    CHECK(corner[0] == 0.0f);
    CHECK(corner[2] == 0.5f);
}

TEST_CASE("the image is bit-identical for 1 and 2 threads", "[render][whitted]") {
    const World w = scene::builtin_scene("test");
    WhittedSettings s;
    s.width = 97; // not a multiple of the tile size
    s.height = 61;
    s.samples_per_side = 2;
    s.aovs = {"depth", "normal"};
    Image one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = render_whitted(w, s);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = render_whitted(w, s);
    }
    test::require_finite(one);
    test::require_finite(two);
    REQUIRE(one.rgb.size() == two.rgb.size());
    CHECK(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)) == 0);
    REQUIRE(one.channels.size() == 4);
    CHECK(one.channels[0].name == "depth");
    CHECK(one.channels[1].name == "normal.X");
    for (std::size_t c = 0; c < one.channels.size(); ++c)
        CHECK(one.channels[c].values == two.channels[c].values);
}

TEST_CASE("render_whitted rejects bad settings", "[render][whitted]") {
    const World w = one_sphere();
    WhittedSettings s;
    s.width = 0;
    CHECK_THROWS_AS(render_whitted(w, s), Error);
    s.width = 8;
    s.height = 8;
    s.aovs = {"albedo"};
    CHECK_THROWS_WITH(render_whitted(w, s), Catch::Contains("unknown AOV 'albedo'"));
}
