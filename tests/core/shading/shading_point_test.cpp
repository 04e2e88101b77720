// core/shading/shading_point.h and the textured path of the wave shader: a checkered texture on
// a quad, a textured sphere and a bump-mapped floor seen through whole waves agree with the
// one-ray oracle; texel colours show where the texture coordinates say.

#include <cmath>
#include <memory>
#include <vector>

#include "core/render/camera.h"
#include "core/render/wavefront.h"
#include "core/render/whitted.h"
#include "core/shading/shading_point.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// 2 x 2 texels, bottom row red, green; top row blue, white (as seen with t up).
std::shared_ptr<const Texture> checker() {
    Image img(2, 2);
    const float c[4][3] = {{0, 0, 1}, {1, 1, 1}, {1, 0, 0}, {0, 1, 0}}; // top row first
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k) img.pixel(i % 2, i / 2)[k] = c[i][k];
    return std::make_shared<const Texture>(img, TextureKind::colour);
}

/// Bumps: a scalar texture of soft rings.
std::shared_ptr<const Texture> bumps() {
    Image img(32, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const float r = std::hypot(float(x) - 15.5f, float(y) - 15.5f);
            img.pixel(x, y)[0] = 0.5f + 0.5f * std::sin(r * 0.8f);
        }
    return std::make_shared<const Texture>(img, TextureKind::scalar);
}

/// A unit quad in z = 0 (s along x, t along y) with the checker as a decal, a bump-mapped floor
/// under it, a textured sphere, a point light.
World textured_world() {
    WorldInput w;
    w.name = "textured";
    Material quad, floor, ball;
    quad.specular = {0.3f, 0.3f, 0.3f};
    floor.diffuse = {0.6f, 0.6f, 0.5f};
    ball.diffuse = {1, 1, 1};
    w.materials = {quad, floor, ball};
    w.material_maps.resize(3);
    w.material_maps[0][TextureSlot::diffuse] = {checker(), false, {}};
    w.material_maps[1][TextureSlot::bump] = {bumps(), false, {}};
    w.material_maps[1].bump_scale = 0.05f;
    w.material_maps[2][TextureSlot::diffuse] = {checker(), true, {}};
    const Vec3 z{0, 0, 0};
    const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c, float sa, float ta, float sb,
                         float tb, float sc, float tc, int m) {
        w.geometry.triangles.push_back({a, b, c});
        w.triangle_material.push_back(m);
        w.surfaces.triangles.push_back(triangle_shading(a, b, c, z, z, z, sa, ta, sb, tb, sc, tc));
    };
    add({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, 0, 0, 1, 0, 1, 1, 0);
    add({0, 0, 0}, {1, 1, 0}, {0, 1, 0}, 0, 0, 1, 1, 0, 1, 0);
    add({-3, -3, -1}, {3, -3, -1}, {3, 3, -1}, 0, 0, 2, 0, 2, 2, 1);
    add({-3, -3, -1}, {3, 3, -1}, {-3, 3, -1}, 0, 0, 2, 2, 0, 2, 1);
    w.geometry.spheres.push_back({Affine::translate({1.8f, 0.5f, -0.5f}), 0.5f});
    w.sphere_material.push_back(2);
    w.lights.push_back({{1, 2, 5}, {1, 1, 1}});
    w.camera = Camera::look_at({0.5f, -2.5f, 3.0f}, {0.5f, 0.5f, -0.5f}, {0, 0, 1}, 0.9f);
    return build_world(std::move(w));
}

} // namespace

TEST_CASE("a decal texture shows its texels where the coordinates say", "[shading][textured]") {
    const World w = textured_world();
    const struct {
        float x, y;
        Vec3 colour;
    } quadrants[] = {{0.25f, 0.25f, {1, 0, 0}},
                     {0.75f, 0.25f, {0, 1, 0}},
                     {0.25f, 0.75f, {0, 0, 1}},
                     {0.75f, 0.75f, {1, 1, 1}}};
    for (const auto& q : quadrants) {
        const Ray r{{q.x, q.y, 2}, {0, 0, -1}, 0.0f, kInf};
        const Hit h = w.geometry.intersect1(r);
        REQUIRE(h.prim >= 0);
        const ShadingPoint sp = shading_point(w, h, r.at(h.t));
        // Texel centres: bilinear weights are all on one texel.
        CHECK(sp.material.diffuse.x == Approx(q.colour.x));
        CHECK(sp.material.diffuse.y == Approx(q.colour.y));
        CHECK(sp.material.diffuse.z == Approx(q.colour.z));
        CHECK(sp.material.specular.x == 0.3f); // not mapped
    }
    // The floor: bumped normals differ from the flat one somewhere, and stay on its side.
    int tilted = 0;
    for (int i = 0; i < 50; ++i) {
        const Ray r{{-2.5f + 0.1f * float(i), -2.0f, 1}, {0, 0, -1}, 0.0f, kInf};
        const Hit h = w.geometry.intersect1(r);
        REQUIRE(h.prim >= 2);
        const ShadingPoint sp = shading_point(w, h, r.at(h.t));
        CHECK(sp.normal.z > 0.5f);
        CHECK(std::fabs(length(sp.normal) - 1.0f) < 1e-5f);
        tilted += sp.normal.z < 0.999f;
    }
    CHECK(tilted > 25);
}

TEST_CASE("textured and bumped waves agree with the one-ray oracle", "[shading][textured]") {
    const World w = textured_world();
    RayStream camera;
    const int width = 96, height = 72;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            camera.push(camera_rays<1>(w.camera, width, height, float(x) + 0.5f, float(y) + 0.5f));
    std::vector<Vec3> waves(camera.size());
    WaveCounters wc;
    shade_waves(w, camera, {4, 0.0f}, waves.data(), wc);
    WhittedCounters rc;
    double worst = 0;
    int lit_texels = 0;
    for (std::size_t i = 0; i < camera.size(); ++i) {
        const Ray r = camera.ray(i);
        const Vec3 one = whitted_shade_hit(w, r, w.geometry.intersect1(r), 0, 4, rc);
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, double(std::fabs(one[k] - waves[i][k])) /
                                        std::max(1.0, double(std::fabs(one[k]))));
        lit_texels += waves[i].x > waves[i].y + 0.3f; // the red quadrant, the sphere's red part
    }
    CHECK(worst < 1e-4);
    CHECK(wc.shadow == rc.shadow);
    CHECK(wc.reflection == rc.reflection);
    CHECK(lit_texels > 20);
}
