// Geometry::transmit: the light let through along shadow segments from one traversal, against
// its scalar oracle, closest hit after closest hit (intersect1), each surface's pass multiplied.

#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/geometry.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// Sources of the scene's CSG leaves, as Hit::prim of kind csg (the World's csg_material list).
enum CsgSource : std::int32_t { kBody = 0, kPip = 1, kLens = 2 };

/// A floor of two opaque triangles at z = 0; a transparent die (a cube minus two opaque pip
/// spheres) floating above it; a transparent lens (the intersection of two spheres) beside it; an
/// opaque sphere and a transparent plain sphere (no CSG: transmit leaves its rays to the caller).
GeometryInput scene() {
    GeometryInput in;
    in.triangles = {{{-20, -20, 0}, {20, -20, 0}, {20, 20, 0}},
                    {{-20, -20, 0}, {20, 20, 0}, {-20, 20, 0}}};
    in.spheres = {{Affine::translate({6, 0, 1}), 1.0f}, {Affine::translate({-6, 0, 1}), 1.0f}};
    csg::Tree die;
    const std::int32_t cube = die.box({Affine::translate({0, 0, 1.5f}), {2, 2, 2}});
    const std::int32_t pip_a = die.sphere({Affine::translate({0, 0, 2.5f}), 0.3f});
    const std::int32_t pip_b = die.sphere({Affine::translate({0.5f, 0.5f, 2.5f}), 0.3f});
    die.subtract(die.subtract(cube, pip_a), pip_b);
    die.set_source(cube, PrimKind::csg, kBody);
    die.set_source(pip_a, PrimKind::csg, kPip);
    die.set_source(pip_b, PrimKind::csg, kPip);
    in.csg.push_back(die);
    csg::Tree lens;
    const std::int32_t a = lens.sphere({Affine::translate({0, 4, 0.5f}), 1.5f});
    const std::int32_t b = lens.sphere({Affine::translate({0, 4, 2.5f}), 1.5f});
    lens.intersect(a, b);
    lens.set_source(a, PrimKind::csg, kLens);
    lens.set_source(b, PrimKind::csg, kLens);
    in.csg.push_back(lens);
    return in;
}

Transmission passes() {
    Transmission t;
    t.triangle = {{0, 0, 0}, {0, 0, 0}};
    t.sphere = {{0, 0, 0}, {0.5f, 0.25f, 0.5f}};
    t.csg = {{0.8f, 0.4f, 0.2f}, {0, 0, 0}, {0.9f, 0.9f, 0.6f}};
    return t;
}

/// The oracle: closest hits one after another, each one's pass multiplied, until the end of the
/// segment or darkness. Sets crossed_plain when a transparent sphere is crossed.
Vec3 by_hits(const Geometry& g, const Transmission& pass, Ray r, bool& crossed_plain) {
    Vec3 through{1, 1, 1};
    crossed_plain = false;
    for (int i = 0; i < 64; ++i) {
        const Hit h = g.intersect1(r);
        if (h.prim < 0) return through;
        const Vec3& f = pass.of(PrimKind(h.kind), h.prim);
        if (PrimKind(h.kind) == PrimKind::sphere && max_component(f) > 0.0f) crossed_plain = true;
        through = through * f;
        if (max_component(through) <= 0.0f) return {0, 0, 0};
        // Strictly past it: the kernels' scaled t test can return a hit at t == tmin again.
        r.tmin = std::nextafter(h.t, kInf);
    }
    FAIL("more than 64 surfaces along one segment");
    return through;
}

/// Shadow rays as a renderer makes them: from points on the floor and on the solids, 16 rays
/// each toward jittered points of a light above, so that packets share an origin.
RayStream shadow_rays(std::mt19937& rng, int points) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    RayStream rays;
    for (int p = 0; p < points; ++p) {
        const Vec3 from{-8 + 16 * u(rng), -3 + 10 * u(rng), 0.001f + 2.5f * u(rng) * u(rng)};
        for (int k = 0; k < 16; ++k) {
            const Vec3 to{-1 + 2 * u(rng), 1 + 2 * u(rng), 9};
            rays.push(Ray{from, to - from, 0.0f, 1.0f - 1e-4f});
        }
    }
    return rays;
}

void check_against_oracle(const Geometry& g, const Transmission& pass, const RayStream& rays,
                          int& tinted, int& dark, int& lit, int& redone) {
    std::vector<Vec3> through;
    std::vector<std::uint8_t> redo;
    g.transmit(rays, through, redo);
    REQUIRE(through.size() == rays.padded_size());
    REQUIRE(redo.size() == rays.padded_size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        bool plain = false;
        const Vec3 want = by_hits(g, pass, rays.ray(i), plain);
        if (redo[i]) {
            ++redone;
            continue;
        }
        INFO("ray " << i << " from (" << rays.ox[i] << ", " << rays.oy[i] << ", " << rays.oz[i]
                    << ") along (" << rays.dx[i] << ", " << rays.dy[i] << ", " << rays.dz[i]
                    << ")");
        // A ray through a transparent plain sphere is always left to the caller.
        CHECK_FALSE(plain);
        for (int k = 0; k < 3; ++k) CHECK(through[i][k] == Approx(want[k]).margin(1e-6));
        if (max_component(want) <= 0.0f)
            ++dark;
        else if (want.x == 1.0f && want.y == 1.0f && want.z == 1.0f)
            ++lit;
        else
            ++tinted;
    }
}

} // namespace

TEST_CASE("geometry: transmit multiplies the passes of every surface crossed, as closest hits do",
          "[geometry][csg][transmit]") {
    Geometry g = Geometry::build(scene());
    const Transmission pass = passes();
    g.set_transmission(pass);
    std::mt19937 rng(7);
    const RayStream rays = shadow_rays(rng, 400);
    int tinted = 0, dark = 0, lit = 0, redone = 0;
    check_against_oracle(g, pass, rays, tinted, dark, lit, redone);
    // The cases all occur: through the die or the lens, blocked, in the clear, left to passes.
    CHECK(tinted > 100);
    CHECK(dark > 100);
    CHECK(lit > 100);
    CHECK(redone > 0);
}

TEST_CASE("geometry: transmit's hard cases", "[geometry][csg][transmit]") {
    Geometry g = Geometry::build(scene());
    const Transmission pass = passes();
    g.set_transmission(pass);
    std::vector<Vec3> through;
    std::vector<std::uint8_t> redo;
    auto one = [&](const Ray& r) {
        RayStream s;
        s.push(r);
        g.transmit(s, through, redo);
        return through[0];
    };
    // Straight down through the die's body beside the pips (two faces of the body), then the
    // floor: dark; stopped short of the floor: the body's pass twice.
    CHECK(one(Ray{{-0.7f, -0.7f, 5}, {0, 0, -1}, 0, 10}).x == 0.0f);
    Vec3 t = one(Ray{{-0.7f, -0.7f, 5}, {0, 0, -1}, 0, 4.8f});
    CHECK(redo[0] == 0);
    CHECK(t.x == Approx(0.64f));
    CHECK(t.y == Approx(0.16f));
    CHECK(t.z == Approx(0.04f));
    // From inside the body outward: one face.
    t = one(Ray{{-0.7f, -0.7f, 1.5f}, {0, 0, 1}, 0, 4});
    CHECK(t.x == Approx(0.8f));
    CHECK(t.z == Approx(0.2f));
    // Into a pip's hollow from above: the pip's opaque surface.
    CHECK(one(Ray{{0, 0, 5}, {0, 0, -1}, 0, 3.5f}).x == 0.0f);
    // Along the die's top face, in its plane: no crossing of the constructed volume's inside,
    // the same answer as closest hits give.
    bool plain = false;
    const Ray grazing{{-3, -0.7f, 2.5f}, {1, 0, 0}, 0, 6};
    const Vec3 want = by_hits(g, pass, grazing, plain);
    t = one(grazing);
    for (int k = 0; k < 3; ++k) CHECK(t[k] == Approx(want[k]));
    // A segment ending inside the body counts only the face it crossed.
    t = one(Ray{{-0.7f, -0.7f, 5}, {0, 0, -1}, 0, 3.5f});
    CHECK(t.y == Approx(0.4f));
    // Non-finite rays hit nothing: all light, nothing left to redo.
    const float nan = std::nanf("");
    t = one(Ray{{nan, 0, 5}, {0, 0, -1}, 0, 10});
    CHECK(redo[0] == 0);
    CHECK(t.x == 1.0f);
    t = one(Ray{{0, 0, 5}, {0, 0, -1}, 0, std::numeric_limits<float>::infinity()});
    CHECK(t.x == 0.0f);
    // The transparent plain sphere: left to the caller.
    one(Ray{{-6, 0, 5}, {0, 0, -1}, 0, 3.5f});
    CHECK(redo[0] == 1);
    // The empty stream.
    g.transmit(RayStream{}, through, redo);
    CHECK(through.empty());
}

TEST_CASE("geometry: transmit with spatial splits, triangles stored in several leaves",
          "[geometry][csg][transmit]") {
    // Long slivers across the die scene make the builder cut triangles; every third sliver is
    // transparent (its rays are left to the caller, never counted twice), the others opaque.
    GeometryInput in = scene();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-6.0f, 6.0f), z(0.2f, 4.0f), w(0.02f, 0.1f);
    for (int i = 0; i < 400; ++i) {
        const Vec3 a{u(rng), u(rng), z(rng)}, b{u(rng), u(rng), z(rng)};
        in.triangles.push_back({a, b, b + Vec3{w(rng), w(rng), w(rng)}});
    }
    Transmission pass = passes();
    pass.triangle.resize(in.triangles.size(), Vec3{0, 0, 0});
    for (std::size_t i = 2; i < in.triangles.size(); i += 3) pass.triangle[i] = {0.5f, 0.5f, 0.5f};
    bvh::Config split;
    split.spatial_splits = true;
    bvh::BuildReport report;
    Geometry cut = Geometry::build(in, split, &report);
    Geometry whole = Geometry::build(in);
    REQUIRE(report.duplicates > 0);
    cut.set_transmission(pass), whole.set_transmission(pass);
    const RayStream rays = shadow_rays(rng, 300);
    std::vector<Vec3> a, b;
    std::vector<std::uint8_t> redo_a, redo_b;
    cut.transmit(rays, a, redo_a);
    whole.transmit(rays, b, redo_b);
    int compared = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        bool plain = false;
        const Vec3 want = by_hits(whole, pass, rays.ray(i), plain);
        if (!redo_a[i]) {
            ++compared;
            for (int k = 0; k < 3; ++k) CHECK(a[i][k] == Approx(want[k]).margin(1e-6));
        }
        if (!redo_b[i])
            for (int k = 0; k < 3; ++k) CHECK(b[i][k] == Approx(want[k]).margin(1e-6));
    }
    CHECK(compared > 1000);
}

TEST_CASE("geometry: transmit without a table leaves every ray to the caller",
          "[geometry][transmit]") {
    const Geometry g = Geometry::build(scene());
    std::mt19937 rng(3);
    const RayStream rays = shadow_rays(rng, 4);
    std::vector<Vec3> through;
    std::vector<std::uint8_t> redo;
    g.transmit(rays, through, redo);
    for (std::size_t i = 0; i < rays.size(); ++i) CHECK(redo[i] == 1);
}
