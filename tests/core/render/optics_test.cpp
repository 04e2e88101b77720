// core/render/optics.h and refraction in the wave shader: Snell's law, total internal
// reflection, a slab, and a clear sphere that is invisible.

#include <cmath>

#include "core/render/camera.h"
#include "core/render/light.h"
#include "core/render/optics.h"
#include "core/render/wavefront.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

Vec3 at_angle(float theta) { // unit direction going down (-y) at theta from the normal +y
    return {std::sin(theta), -std::cos(theta), 0.0f};
}

} // namespace

TEST_CASE("refraction obeys Snell's law and reflects totally beyond the critical angle",
          "[render][optics]") {
    const Vec3 up{0, 1, 0};
    for (float deg = 0.0f; deg < 89.0f; deg += 7.5f) {
        const float theta = deg * 3.14159265f / 180.0f;
        Vec3 t;
        REQUIRE(refract(at_angle(theta), up, 1.0f / 1.5f, t)); // into glass
        CHECK(length(t) == Approx(1.0f).epsilon(1e-6));
        CHECK(t.y < 0.0f);                                                    // goes on through
        CHECK(std::fabs(t.x) == Approx(std::sin(theta) / 1.5f).margin(1e-6)); // sin t = sin i / n
        CHECK(t.z == 0.0f);
        // Out of glass again at the refracted angle: back to the original direction.
        Vec3 back;
        REQUIRE(refract(t, up, 1.5f, back));
        CHECK(back.x == Approx(std::sin(theta)).margin(1e-5));
        CHECK(back.y == Approx(-std::cos(theta)).margin(1e-5));
    }
    // From glass into air beyond the critical angle asin(1 / 1.5) = 41.8 degrees: none.
    Vec3 t{7, 7, 7};
    CHECK_FALSE(refract(at_angle(0.75f), {0, 1, 0}, 1.5f, t));
    CHECK(t.x == 7.0f);
    CHECK(refract(at_angle(0.72f), {0, 1, 0}, 1.5f, t)); // just below it
    // Mirror reflection keeps the tangential part and flips the normal one.
    const Vec3 r = reflect(at_angle(0.5f), {0, 1, 0});
    CHECK(r.x == Approx(std::sin(0.5f)));
    CHECK(r.y == Approx(std::cos(0.5f)));
}

TEST_CASE("a clear sphere of index 1 is invisible; one of glass bends and reflects",
          "[render][optics]") {
    auto world_with = [](float ior) {
        WorldInput w;
        Material clear;
        clear.transparency = 1.0f;
        clear.ior = ior;
        clear.ambient = clear.diffuse = {0, 0, 0};
        w.materials = {clear};
        w.geometry.spheres.push_back({Affine::identity(), 1.0f});
        w.sphere_material = {0};
        w.background = {0.25f, 0.5f, 0.75f};
        w.camera = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.6f);
        return build_world(std::move(w));
    };
    RayStream rays;
    for (int i = 0; i < 64; ++i) {
        const float x = -0.15f + 0.3f * float(i) / 63.0f;
        rays.push(Ray{{x, 0.013f * float(i % 5), 5.0f}, {0, 0, -1}, 0.0f, kInf});
    }
    std::vector<Vec3> out(rays.size());
    WaveCounters counters;
    shade_waves(world_with(1.0f), rays, {}, out.data(), counters);
    for (const Vec3& c : out) {
        CHECK(c.x == 0.25f);
        CHECK(c.y == 0.5f);
        CHECK(c.z == 0.75f);
    }
    CHECK(counters.refraction == 2 * rays.size()); // in and out of the sphere
    CHECK(counters.reflection == 0);
    // Glass: still the background colour seen through it (no absorption, no Fresnel); no total
    // internal reflection in a sphere (the inside angle equals the refracted one)...
    WaveCounters glass;
    std::vector<Vec3> out2(rays.size());
    shade_waves(world_with(1.5f), rays, {}, out2.data(), glass);
    CHECK(glass.reflection == 0);
    for (const Vec3& c : out2) CHECK(c.y == Approx(0.5f));
}

TEST_CASE("inside a glass block, a steep ray is reflected totally", "[render][optics]") {
    WorldInput w;
    Material glass;
    glass.transparency = 1.0f;
    glass.ambient = glass.diffuse = {0, 0, 0};
    w.materials = {glass};
    w.geometry.boxes.push_back({Affine::identity(), {2, 2, 2}});
    w.box_material = {0};
    w.background = {1, 1, 1};
    const World world = build_world(std::move(w));
    RayStream rays;
    // From the centre to the right face (x = 1) at 43.5 degrees from its normal, beyond the
    // critical angle asin(1 / 1.5) = 41.8: reflected; at 16.7 degrees it leaves.
    rays.push(Ray{{0, 0, 0}, {1.0f, 0.95f, 0}, 0.0f, kInf});
    rays.push(Ray{{0, 0, 0}, {1.0f, 0.3f, 0}, 0.0f, kInf});
    std::vector<Vec3> out(2);
    WaveCounters c;
    shade_waves(world, rays, {1, 0.0f}, out.data(), c);
    CHECK(c.reflection == 1); // the steep ray, reflected at the right face
    CHECK(c.refraction == 1); // the shallow one, out through it
}

TEST_CASE("shadows of transparent surfaces are attenuated and tinted", "[render][optics]") {
    // A white floor at y = 0 lit from straight above; a pane at y = 5 between them.
    auto shade_floor = [](float pane_transparency, const Vec3& pane_colour) {
        WorldInput w;
        Material floor, pane;
        floor.ambient = {0, 0, 0};
        floor.diffuse = {1, 1, 1};
        pane.ambient = {0, 0, 0};
        pane.diffuse = pane_colour;
        pane.transparency = pane_transparency;
        w.materials = {floor, pane};
        const float s = 20.0f, p = 3.0f;
        w.geometry.triangles = {{{-s, 0, -s}, {-s, 0, s}, {s, 0, s}},
                                {{-s, 0, -s}, {s, 0, s}, {s, 0, -s}},
                                {{-p, 5, -p}, {-p, 5, p}, {p, 5, p}},
                                {{-p, 5, -p}, {p, 5, p}, {p, 5, -p}}};
        w.triangle_material = {0, 0, 1, 1};
        w.lights = {{{0, 10, 0}, {1, 1, 1}}};
        const World world = build_world(std::move(w));
        RayStream rays; // from low at the side, under the pane, onto the floor at the origin
        rays.push(Ray{{-5, 1, 0.1f}, Vec3{5, -1, -0.1f}, 0.0f, kInf});
        Vec3 out;
        WaveCounters c;
        shade_waves(world, rays, {0, 0.0f}, &out, c);
        return out;
    };
    const Vec3 open = shade_floor(1.0f, {1, 1, 1}); // a clear white pane lets all light through
    CHECK(open.x == Approx(1.0f).epsilon(1e-4));    // Lambert, light straight above
    const Vec3 half = shade_floor(0.5f, {1, 1, 1});
    CHECK(half.x == Approx(0.5f * open.x).epsilon(1e-5));
    const Vec3 red = shade_floor(1.0f, {1, 0, 0}); // a clear red pane: a red shadow
    CHECK(red.x == Approx(open.x).epsilon(1e-5));
    CHECK(red.y == 0.0f);
    const Vec3 opaque = shade_floor(0.0f, {1, 1, 1});
    CHECK(opaque.x == 0.0f);
}

TEST_CASE("lights: point, directional and spot", "[render][light]") {
    const Vec3 o{0, 0, 0};
    const Light point{{0, 4, 0}, {1, 1, 1}};
    const Ray rp = shadow_ray(point, o);
    CHECK(rp.dir.y == 4.0f);
    CHECK(rp.tmax == 1.0f);
    const Light sun{{0, 0, 0}, {2, 2, 2}, Light::Kind::directional, {0, -1, 0}};
    const Ray rs = shadow_ray(sun, o);
    CHECK(rs.dir.y == 1.0f);
    CHECK(rs.tmax == kInf);
    CHECK(light_arriving(sun, {0, 1, 0}).x == 2.0f);
    // A spot pointing down with a 0.3 rad cut-off: lit on the axis, dark at 0.35 rad.
    Light spot{{0, 4, 0}, {1, 1, 1}, Light::Kind::spot, {0, -1, 0}};
    spot.cut_off_angle = 0.3f;
    CHECK(light_arriving(spot, {0, 1, 0}).x == 1.0f);
    CHECK(light_arriving(spot, {std::sin(0.25f), std::cos(0.25f), 0}).x == 1.0f);
    CHECK(light_arriving(spot, {std::sin(0.35f), std::cos(0.35f), 0}).x == 0.0f);
    spot.drop_off_rate = 0.5f; // cos^64 of the angle from the axis
    CHECK(light_arriving(spot, {std::sin(0.2f), std::cos(0.2f), 0}).x ==
          Approx(std::pow(std::cos(0.2f), 64.0f)));
}

TEST_CASE("area lights: 9 shadow rays in full light or shadow, 45 in the penumbra",
          "[render][light][area]") {
    // A floor at y = 0, a 1 x 1 area light facing down at y = 4 over the origin, and an opaque
    // square at y = 2 over x in [1, 3]: from x = 3 the light is hidden, from x = -2 in full
    // view, and from x = 2 partly (the square's soft shadow edge).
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
    const World world = build_world(std::move(w));
    auto shade_at = [&](float x, int samples, int refine) {
        RayStream rays;
        rays.push(Ray{{x, 1, 0.1f}, {0, -1, 0}, 0.0f, kInf});
        Vec3 out;
        WaveCounters c;
        shade_waves(world, rays, {0, 0.0f, samples, refine, ShadowRule::seed}, &out, c);
        return std::pair{out.x, c.shadow};
    };
    const auto [lit, lit_rays] = shade_at(-2.0f, 9, 2);
    const auto [dark, dark_rays] = shade_at(3.0f, 9, 2);
    const auto [soft, soft_rays] = shade_at(2.0f, 9, 2);
    CHECK(lit_rays == 9);
    CHECK(dark_rays == 9);
    CHECK(soft_rays == 45);
    CHECK(lit > 0.0f);
    CHECK(dark == 0.0f);
    CHECK(soft > 0.0f);
    // From (2, 0, 0.1) the square hides the half of the light with x > 0 (the line to it crosses
    // y = 2 at x >= 1). The right answer is then 0.8 times the cosine averaged over the light,
    // counting the visible half only: 0.3478 (a midpoint sum over the light). Measured, the 45
    // refined rays are off by 0.008, the 9 unrefined ones by 0.037: 0.015 holds refined and
    // fails unrefined.
    double penumbra = 0.0;
    const int cells = 400;
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            const double lx = -0.5 + (i + 0.5) / cells, lz = -0.5 + (j + 0.5) / cells;
            if (lx < 0.0)
                penumbra += 4.0 / std::sqrt((lx - 2) * (lx - 2) + 16 + (lz - 0.1) * (lz - 0.1));
        }
    penumbra *= 0.8 / (double(cells) * cells);
    const auto [unrefined, unrefined_rays] = shade_at(2.0f, 9, 1);
    CHECK(unrefined_rays == 9); // refinement off
    CHECK(soft == Approx(penumbra).margin(0.015));
    CHECK(std::fabs(soft - penumbra) < std::fabs(unrefined - penumbra)); // refining helps
    // Lit, the estimate is the Lambert term averaged over the light: near that of a point light
    // at its centre (0, 4, 0), seen from (-2, 0, 0.1): diffuse 0.8 times cos = 4 / |(2, 4, 0.1)|.
    CHECK(lit == Approx(0.8f * 4.0f / std::sqrt(20.01f)).epsilon(0.05));
}

TEST_CASE("area light shadows pass transparent surfaces attenuated and tinted",
          "[render][light][area]") {
    // The floor under a 1 x 1 area light at y = 4; a pane at y = 2 covering the whole light
    // from the origin, half transparent and red, or clear and white.
    auto shade = [](float transparency, const Vec3& colour, bool whole) {
        WorldInput w;
        Material floor, pane;
        floor.ambient = pane.ambient = {0, 0, 0};
        floor.diffuse = {1, 1, 1};
        pane.diffuse = colour;
        pane.transparency = transparency;
        w.materials = {floor, pane};
        // The pane over x in [-5, 5], or [-5, 0] (half the light seen through it).
        const float s = 20.0f, p = 5.0f, right = whole ? p : 0.0f;
        w.geometry.triangles = {{{-s, 0, -s}, {-s, 0, s}, {s, 0, s}},
                                {{-s, 0, -s}, {s, 0, s}, {s, 0, -s}},
                                {{-p, 2, -p}, {-p, 2, p}, {right, 2, p}},
                                {{-p, 2, -p}, {right, 2, p}, {right, 2, -p}}};
        w.triangle_material = {0, 0, 1, 1};
        Light area{{-0.5f, 4, -0.5f}, {1, 1, 1}, Light::Kind::area};
        area.edge_u = {1, 0, 0}, area.edge_v = {0, 0, 1};
        w.lights = {area};
        const World world = build_world(std::move(w));
        RayStream rays;
        rays.push(Ray{{0.013f, 1, 0.011f}, {0, -1, 0}, 0.0f, kInf});
        Vec3 out;
        WaveCounters c;
        shade_waves(world, rays, {0, 0.0f, 9, 2, ShadowRule::seed}, &out, c);
        return std::pair{out, c.shadow};
    };
    const auto [clear, clear_rays] = shade(1.0f, {1, 1, 1}, true);
    const auto [half, half_rays] = shade(0.5f, {1, 0, 0}, true);
    CHECK(clear.x > 0.5f);
    // Every ray passes the same pane: no penumbra, 9 rays and 9 continuations past the pane.
    CHECK(half_rays == 18);
    CHECK(half.x == Approx(0.5f * clear.x).epsilon(1e-5));
    CHECK(half.y == 0.0f);
    // Half the light seen through the pane: the rays disagree, so the point is refined (45
    // rays, plus a continuation for each that passes the pane), and half the light is dimmed.
    const auto [part, part_rays] = shade(0.5f, {1, 1, 1}, false);
    CHECK(part_rays > 45);
    CHECK(part_rays < 90);
    CHECK(part.x == Approx(0.75f * clear.x).epsilon(0.1));
}

TEST_CASE("Lambert and Phong terms match their closed forms", "[render][light]") {
    Material m;
    m.diffuse = {0.5f, 0.25f, 1.0f};
    m.specular = {0.2f, 0.2f, 0.2f};
    m.shininess = 0.25f; // exponent 32
    const Vec3 n{0, 0, 1};
    const float a = 0.6f; // the light 0.6 rad from the normal, the viewer 0.2 rad the other way
    const Vec3 l{std::sin(a), 0, std::cos(a)}, view{-std::sin(0.2f), 0, std::cos(0.2f)};
    const Vec3 seen = phong(m, n, l, view, {2, 2, 2});
    // The half vector is 0.2 rad from n: specular 0.2 * 2 * cos(0.2)^32.
    const float spec = 0.2f * 2.0f * std::pow(std::cos(0.2f), 32.0f);
    CHECK(seen.x == Approx(0.5f * 2.0f * std::cos(a) + spec));
    CHECK(seen.y == Approx(0.25f * 2.0f * std::cos(a) + spec));
    // Shininess 0: exponent 1 (at least), not 0.
    m.shininess = 0.0f;
    const Vec3 dull = phong(m, n, l, view, {1, 1, 1});
    CHECK(dull.z == Approx(std::cos(a) + 0.2f * std::cos(0.2f)));
    // No specular colour: Lambert only, even where the half vector faces away.
    m.specular = {0, 0, 0};
    CHECK(phong(m, n, l, view, {1, 1, 1}).x == Approx(0.5f * std::cos(a)));
}

TEST_CASE("Schlick's term: 4% at normal incidence on glass, 1 at grazing and beyond TIR",
          "[render][optics]") {
    CHECK(schlick(1.0f, 1.0f, 1.5f) == Approx(0.04f));
    CHECK(schlick(1.0f, 1.5f, 1.0f) == Approx(0.04f)); // same either way at normal incidence
    CHECK(schlick(0.0f, 1.0f, 1.5f) == Approx(1.0f));
    CHECK(schlick(0.5f, 1.5f, 1.0f) == 1.0f); // 60 degrees inside glass: beyond 41.8
    const float r45 = schlick(std::cos(0.785398f), 1.0f, 1.5f);
    CHECK(r45 > 0.04f);
    CHECK(r45 < 0.1f);
    // In the wave shader: a clear pane seen head-on sends 4% of its weight to the mirror ray.
    WorldInput w;
    Material pane;
    pane.ambient = pane.diffuse = {0, 0, 0};
    pane.transparency = 1.0f;
    w.materials = {pane};
    w.geometry.triangles = {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}}};
    w.triangle_material = {0};
    w.background = {1, 1, 1};
    w.lights = {{{0, 0, 5}, {0, 0, 0}}};
    const World world = build_world(std::move(w));
    RayStream rays;
    rays.push(Ray{{0.2f, -0.3f, 1}, {0, 0, -1}, 0.0f, kInf});
    Vec3 plain, fresnel;
    WaveCounters c0, c1;
    WaveSettings s{1, 0.0f};
    shade_waves(world, rays, s, &plain, c0);
    s.schlick = true;
    shade_waves(world, rays, s, &fresnel, c1);
    CHECK(c0.reflection == 0); // no specular colour, no Fresnel: no mirror ray
    CHECK(c1.reflection == 1);
    CHECK(plain.x == Approx(1.0f));   // the background through the pane
    CHECK(fresnel.x == Approx(1.0f)); // 96% through and 4% reflected: both see the background
}
