// The corners rule of area-light shadows (ShadowRule::corners in core/render/wavefront.cpp):
// its ray counts in full light, full shadow, the penumbra and the penumbra's rim; its estimate
// against the visible part of the light; its independence of the batch; and the seed's rule
// beside it, unchanged.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/render/wavefront.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// A floor at y = 0, a 1 x 1 area light facing down at y = 4 over x, z in [-0.5, 0.5], and an
/// opaque square at y = 2 over x in [1, 3]. Seen from (x, 0, z) the square hides the light's
/// points with lx >= 2 - x (the line to them crosses y = 2 at x >= 1): nothing for x < 1.5,
/// all of it for x > 2.5, in between a strip.
World occluder_world() {
    WorldInput w;
    Material floor, blocker;
    floor.ambient = blocker.ambient = {0, 0, 0};
    w.materials = {floor, blocker};
    const float s = 20.0f;
    w.geometry.triangles = {{{-s, 0, -s}, {-s, 0, s}, {s, 0, s}},
                            {{-s, 0, -s}, {s, 0, s}, {s, 0, -s}},
                            {{1, 2, -2}, {1, 2, 2}, {3, 2, 2}},
                            {{1, 2, -2}, {3, 2, 2}, {3, 2, -2}}};
    w.triangle_material = {0, 0, 1, 1};
    Light area{{-0.5f, 4, -0.5f}, {1, 1, 1}, Light::Kind::area};
    area.edge_u = {1, 0, 0}, area.edge_v = {0, 0, 1}; // front: u x v = (0, -1, 0), down
    w.lights = {area};
    return build_world(std::move(w));
}

/// Floor points seen straight down from y = 1.
RayStream looking_down(const std::vector<Vec3>& at) {
    RayStream rays;
    for (const Vec3& p : at) rays.push(Ray{{p.x, 1, p.z}, {0, -1, 0}, 0.0f, kInf});
    return rays;
}

struct Shaded {
    std::vector<Vec3> colour;
    std::uint64_t shadow_rays;
};
Shaded shade(const World& world, const std::vector<Vec3>& at, int samples, int refine,
             ShadowRule rule) {
    const RayStream rays = looking_down(at);
    Shaded r{std::vector<Vec3>(at.size()), 0};
    WaveCounters c;
    shade_waves(world, rays, {0, 0.0f, samples, refine, rule}, r.colour.data(), c);
    r.shadow_rays = c.shadow;
    return r;
}
Shaded corners(const World& world, float x, float z = 0.1f, int samples = 64, int refine = 4) {
    return shade(world, {{x, 0, z}}, samples, refine, ShadowRule::corners);
}

/// The right answer from (x, 0, z): diffuse 0.8 times the cosine 4 / |light point - (x, 0, z)|,
/// averaged over the light with the points lx >= 2 - x hidden (`hidden`; else over all of it):
/// a midpoint sum, 400 x 400, over the visible rectangle, so the edge falls between cells.
double visible_term(float x, float z, bool hidden = true) {
    const double top = hidden ? std::clamp(2.0 - double(x), -0.5, 0.5) : 0.5;
    const int cells = 400;
    const double du = (top + 0.5) / cells, dv = 1.0 / cells;
    double sum = 0.0;
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            const double lx = -0.5 + (i + 0.5) * du, lz = -0.5 + (j + 0.5) * dv;
            sum += 4.0 / std::sqrt((lx - x) * (lx - x) + 16 + (lz - z) * (lz - z));
        }
    return 0.8 * sum * du * dv;
}

} // namespace

TEST_CASE("corners rule: 8 shadow rays in full light or shadow, 68 in the penumbra",
          "[render][light][area]") {
    const World world = occluder_world();
    // 64 and 4: the 4 corners and 64 / 4^2 = 4 Sobol points first; the penumbra goes on to 64.
    const Shaded lit = corners(world, -2.0f), dark = corners(world, 3.0f),
                 soft = corners(world, 2.0f);
    CHECK(lit.shadow_rays == 8);
    CHECK(dark.shadow_rays == 8);
    CHECK(soft.shadow_rays == 4 + 64);
    CHECK(dark.colour[0].x == 0.0f);
    // In full light no ray counts toward the estimate: the 64 unshadowed terms are averaged, a
    // smooth integrand on a scrambled net, within 1e-4 of the exact mean.
    CHECK(lit.colour[0].x == Approx(visible_term(-2.0f, 0.1f)).margin(1e-4));
    // In the penumbra, 64 Sobol rays: 0.34781 against 0.347814 here (the RMS error over many
    // penumbra points is 0.0047, next test).
    CHECK(soft.colour[0].x == Approx(visible_term(2.0f, 0.1f)).margin(0.01));
    // Refine 1: 64 Sobol rays wherever, no corners; refine 8: 64 / 64 = 1 first Sobol ray.
    CHECK(corners(world, -2.0f, 0.1f, 64, 1).shadow_rays == 64);
    CHECK(corners(world, 3.0f, 0.1f, 64, 8).shadow_rays == 5);
    CHECK(corners(world, 2.0f, 0.1f, 64, 8).shadow_rays == 4 + 64);
    // 16 and 2: corners and 4 first, 16 in all.
    CHECK(corners(world, 2.0f, 0.1f, 16, 2).shadow_rays == 4 + 16);
}

TEST_CASE("corners rule: the rim of the penumbra, where a jittered grid agrees, is refined",
          "[render][light][area]") {
    // From x = 1.55 the square hides the strip lx >= 0.45 of the light, 5% of it. The seed's 9
    // jittered rays put 3 cells on the strip, each ray in it with probability 0.15, so they
    // all agree at 61% of such points, which then read as fully lit: 12 of these 20. A corner
    // sees the strip from every one of them.
    const World world = occluder_world();
    const float x = 1.55f;
    int seed_unrefined = 0, corners_refined = 0;
    double seed_error = 0.0, corners_error = 0.0;
    for (int k = 0; k < 20; ++k) {
        const float z = -0.45f + 0.05f * float(k);
        const double want = visible_term(x, z);
        const Shaded seed = shade(world, {{x, 0, z}}, 9, 2, ShadowRule::seed);
        const Shaded rim = corners(world, x, z);
        seed_unrefined += seed.shadow_rays == 9;
        corners_refined += rim.shadow_rays == 68;
        seed_error += std::pow(seed.colour[0].x - want, 2.0);
        corners_error += std::pow(rim.colour[0].x - want, 2.0);
    }
    CHECK(seed_unrefined == 12);
    CHECK(corners_refined == 20);
    // RMS errors, measured: the seed's 0.034 (its unrefined points are off by the hidden 5%,
    // about 0.037), the corners rule's 0.0043.
    seed_error = std::sqrt(seed_error / 20), corners_error = std::sqrt(corners_error / 20);
    INFO("rms error: seed " << seed_error << ", corners " << corners_error);
    CHECK(seed_error > 0.02);
    CHECK(corners_error < 0.25 * seed_error);
}

TEST_CASE("corners rule: the estimate converges to the visible part of the light",
          "[render][light][area]") {
    // RMS error over 32 penumbra points (x from 1.6 to 2.4, the strip hiding 10% to 90% of the
    // light) as the Sobol set grows: a stratified set's error falls faster than 1 / sqrt(N);
    // measured 0.0166, 0.0047, 0.0012, 0.00032 for N = 16, 64, 256, 1024, about 1 / N.
    const World world = occluder_world();
    std::vector<Vec3> at;
    std::vector<double> want;
    for (int k = 0; k < 32; ++k) {
        const float x = 1.6f + 0.8f * float(k) / 31.0f, z = -0.3f + 0.6f * float(k % 7) / 6.0f;
        at.push_back({x, 0, z});
        want.push_back(visible_term(x, z));
    }
    auto rms = [&](int samples) {
        const Shaded s = shade(world, at, samples, 4, ShadowRule::corners);
        double e = 0.0;
        for (std::size_t i = 0; i < at.size(); ++i) e += std::pow(s.colour[i].x - want[i], 2.0);
        return std::sqrt(e / double(at.size()));
    };
    const double e16 = rms(16), e64 = rms(64), e256 = rms(256), e1024 = rms(1024);
    INFO("rms error 16: " << e16 << ", 64: " << e64 << ", 256: " << e256 << ", 1024: " << e1024);
    CHECK(e64 < 0.5 * e16);
    CHECK(e256 < 0.5 * e64);
    CHECK(e1024 < 0.5 * e256);
    CHECK(e1024 < 5e-4);
}

TEST_CASE("corners rule: a point's shadow does not depend on the batch it is shaded in",
          "[render][light][area]") {
    // Lit, dark, penumbra and rim points, alone, together, and in reverse order: the same
    // colours bit for bit and the same rays (the scramble is hashed from the point itself).
    const World world = occluder_world();
    const std::vector<Vec3> at = {
        {-2, 0, 0.1f}, {3, 0, 0.2f}, {2, 0, -0.1f}, {1.55f, 0, 0.3f}, {1.9f, 0, 0.05f}};
    const Shaded together = shade(world, at, 64, 4, ShadowRule::corners);
    std::vector<Vec3> reversed(at.rbegin(), at.rend());
    const Shaded backwards = shade(world, reversed, 64, 4, ShadowRule::corners);
    std::uint64_t alone_rays = 0;
    for (std::size_t i = 0; i < at.size(); ++i) {
        const Shaded alone = shade(world, {at[i]}, 64, 4, ShadowRule::corners);
        alone_rays += alone.shadow_rays;
        CHECK(std::memcmp(&alone.colour[0], &together.colour[i], sizeof(Vec3)) == 0);
        CHECK(std::memcmp(&backwards.colour[at.size() - 1 - i], &together.colour[i],
                          sizeof(Vec3)) == 0);
    }
    CHECK(alone_rays == together.shadow_rays);
    CHECK(backwards.shadow_rays == together.shadow_rays);
    CHECK(together.shadow_rays == 8 + 8 + 68 + 68 + 68);
}

TEST_CASE("corners rule: a transparent occluder's shadow is sampled, not inferred",
          "[render][light][area]") {
    // A half-transparent red pane over the whole light: every corner sees the light through
    // it, but the corners cannot vouch for the inside of a transparent solid, so the point gets
    // the whole set: 68 rays, each passing the pane (one continuation each).
    WorldInput w;
    Material floor, pane;
    floor.ambient = pane.ambient = {0, 0, 0};
    floor.diffuse = {1, 1, 1};
    pane.diffuse = {1, 0, 0};
    pane.transparency = 0.5f;
    w.materials = {floor, pane};
    const float s = 20.0f, p = 5.0f;
    w.geometry.triangles = {{{-s, 0, -s}, {-s, 0, s}, {s, 0, s}},
                            {{-s, 0, -s}, {s, 0, s}, {s, 0, -s}},
                            {{-p, 2, -p}, {-p, 2, p}, {p, 2, p}},
                            {{-p, 2, -p}, {p, 2, p}, {p, 2, -p}}};
    w.triangle_material = {0, 0, 1, 1};
    Light area{{-0.5f, 4, -0.5f}, {1, 1, 1}, Light::Kind::area};
    area.edge_u = {1, 0, 0}, area.edge_v = {0, 0, 1};
    w.lights = {area};
    const World world = build_world(std::move(w));
    const Shaded r = shade(world, {{0.013f, 0, 0.011f}}, 64, 4, ShadowRule::corners);
    CHECK(r.shadow_rays == 2 * 68);
    // Half the light, red only: 0.5 times the clear floor's term (diffuse 1, not 0.8).
    const double clear = visible_term(0.013f, 0.011f, false) / 0.8;
    CHECK(r.colour[0].x == Approx(0.5 * clear).margin(1e-4));
    CHECK(r.colour[0].y == 0.0f);
}

TEST_CASE("seed rule: 9 rays in full light or shadow, 45 in the penumbra, as before",
          "[render][light][area]") {
    // The seed's rule, selected explicitly, is the one the default was before the corners rule:
    // the same ray counts, and at the penumbra point the same estimate, bit for bit.
    const World world = occluder_world();
    CHECK(shade(world, {{-2, 0, 0.1f}}, 9, 2, ShadowRule::seed).shadow_rays == 9);
    CHECK(shade(world, {{3, 0, 0.1f}}, 9, 2, ShadowRule::seed).shadow_rays == 9);
    const Shaded soft = shade(world, {{2, 0, 0.1f}}, 9, 2, ShadowRule::seed);
    CHECK(soft.shadow_rays == 45);
    CHECK(soft.colour[0].x == 0x1.5c0caap-2f); // 0.33989206, as the seed rule gave it before
    // The defaults are the corners rule with 64 and 4.
    const WaveSettings defaults;
    CHECK(defaults.shadow_rule == ShadowRule::corners);
    CHECK(defaults.shadow_samples == 64);
    CHECK(defaults.shadow_refine == 4);
}
