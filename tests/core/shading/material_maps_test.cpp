// core/shading/material_maps.h: decal and modulate per slot, Blinn's bump normal on a known
// ramp, the packet path (apply_maps<W>) against the one-lane oracle on mixed batches, probes
// along long footprints, and filtered bump maps against the mean of their unfiltered shading.

#include <cmath>
#include <memory>
#include <random>

#include "core/render/light.h"
#include "core/shading/material_maps.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// A w x h colour texture whose texel (x, y) (y from the bottom) is (x, y, x + y) / 16.
std::shared_ptr<const Texture> ramp_texture(int w, int h, TextureKind kind) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(x, h - 1 - y);
            p[0] = float(x) / 16.0f, p[1] = float(y) / 16.0f, p[2] = float(x + y) / 16.0f;
        }
    return std::make_shared<const Texture>(img, kind);
}

SurfacePoint at(float s, float t) {
    SurfacePoint sp;
    sp.ns = {0, 0, 1}, sp.s = s, sp.t = t, sp.dpds = {1, 0, 0}, sp.dpdt = {0, 1, 0};
    return sp;
}

} // namespace

TEST_CASE("decal replaces, modulate multiplies, shininess always modulates", "[shading][maps]") {
    std::vector<Material> materials(2);
    materials[0].diffuse = {0.5f, 0.5f, 0.5f};
    materials[0].shininess = 0.5f;
    materials[0].transparency = 0.4f;
    materials[1] = materials[0];
    std::vector<MaterialMaps> maps(2);
    const auto colour = ramp_texture(4, 4, TextureKind::colour);
    const auto scalar = ramp_texture(4, 4, TextureKind::scalar);
    maps[0][TextureSlot::diffuse] = {colour, false, {}};
    maps[0][TextureSlot::shininess] = {scalar, false, {}};
    maps[1][TextureSlot::diffuse] = {colour, true, {}};
    maps[1][TextureSlot::transparency] = {scalar, true, {}};
    MapBatch batch;
    // Texel (2, 1)'s centre: s = 2.5 / 4, t = 1.5 / 4.
    batch.push(0, at(2.5f / 4, 1.5f / 4));
    batch.push(1, at(2.5f / 4, 1.5f / 4));
    apply_maps<W>(materials, maps, batch);
    CHECK(batch.result[0].diffuse.x == Approx(2.0f / 16));
    CHECK(batch.result[0].diffuse.y == Approx(1.0f / 16));
    CHECK(batch.result[0].diffuse.z == Approx(3.0f / 16));
    CHECK(batch.result[0].shininess == Approx(0.5f * 2.0f / 16)); // "decal" shininess modulates
    CHECK(batch.result[0].transparency == 0.4f);                  // no map: untouched
    CHECK(batch.result[1].diffuse.x == Approx(0.5f * 2.0f / 16));
    CHECK(batch.result[1].transparency == Approx(0.4f * 2.0f / 16));
    CHECK(batch.result[1].shininess == 0.5f);
    CHECK(batch.normal[0].z == 1.0f); // no bump map: the normal stays
}

TEST_CASE("an opacity map scales the material's opacity: transparency 1 - (1 - t) * texel",
          "[shading][maps]") {
    // An OBJ map_d: d 0.6 (transparency 0.4) times a texel of 2/16 is an opacity of 0.075.
    std::vector<Material> materials(1);
    materials[0].transparency = 0.4f;
    std::vector<MaterialMaps> maps(1);
    maps[0][TextureSlot::transparency] = {ramp_texture(4, 4, TextureKind::scalar), false, {}, true};
    for (int lanes : {1, W}) {
        MapBatch batch;
        batch.push(0, at(2.5f / 4, 1.5f / 4)); // texel (2, 1): red 2/16
        batch.push(0, at(0.5f / 4, 1.5f / 4)); // texel (0, 1): red 0, clear
        if (lanes == 1)
            apply_maps<1>(materials, maps, batch);
        else
            apply_maps<W>(materials, maps, batch);
        CHECK(batch.result[0].transparency == Approx(1.0f - 0.6f * 2.0f / 16));
        CHECK(batch.result[1].transparency == 1.0f);
    }
}

TEST_CASE("a bump ramp tilts the normal by atan(scale * slope)", "[shading][maps]") {
    // h = s: dh/ds = 1. Tangents (1, 0, k) and (0, 1, 0): normal (-k, 0, 1) / |..|.
    const Vec3 n = bumped_normal({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 1.0f, 0.0f, 0.5f);
    CHECK(n.x == Approx(-0.5f / std::sqrt(1.25f)));
    CHECK(n.y == Approx(0.0f).margin(1e-7));
    CHECK(n.z == Approx(1.0f / std::sqrt(1.25f)));
    // A flat height leaves the normal; degenerate tangents too.
    const Vec3 same = bumped_normal({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 0.0f, 0.0f, 0.5f);
    CHECK(same.z == 1.0f);
    const Vec3 none = bumped_normal({0, 1, 0}, {0, 0, 0}, {0, 0, 0}, 3.0f, 2.0f, 0.5f);
    CHECK(none.y == 1.0f);
    // Tangents whose cross product points the other way still give a normal on n's side.
    const Vec3 flipped = bumped_normal({0, 0, 1}, {0, 1, 0}, {1, 0, 0}, 0.2f, 0.1f, 1.0f);
    CHECK(flipped.z > 0.9f);

    // Through apply_maps: red ramps 1/16 per texel in s and a texel is 1/4 of s, so dh/ds = 0.25.
    std::vector<Material> materials(1);
    std::vector<MaterialMaps> maps(1);
    maps[0][TextureSlot::bump] = {
        ramp_texture(4, 4, TextureKind::scalar), false, {TextureWrap::clamp, TextureWrap::clamp}};
    maps[0].bump_scale = 0.5f;
    MapBatch batch;
    batch.push(0, at(0.5f, 0.5f));
    apply_maps<1>(materials, maps, batch);
    CHECK(batch.normal[0].x == Approx(-0.5f * 0.25f / std::sqrt(1.0f + 0.125f * 0.125f)));
}

TEST_CASE("apply_maps on packets agrees with the one-lane oracle", "[shading][maps]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.5f, 2.5f);
    std::vector<Material> materials(4);
    std::vector<MaterialMaps> maps(4);
    const auto a = ramp_texture(5, 3, TextureKind::colour);
    const auto b = ramp_texture(8, 8, TextureKind::colour);
    const auto h = ramp_texture(6, 7, TextureKind::scalar);
    const auto bump = ramp_texture(6, 7, TextureKind::bump); // with its slopes' spread
    maps[0][TextureSlot::diffuse] = {a, false, {}};
    maps[0][TextureSlot::bump] = {h, false, {}};
    maps[1][TextureSlot::diffuse] = {b, true, {TextureWrap::clamp, TextureWrap::repeat}};
    maps[1][TextureSlot::specular] = {a, false, {}};
    maps[2][TextureSlot::diffuse] = {a, false, {TextureWrap::clamp, TextureWrap::clamp}};
    maps[2][TextureSlot::ambient] = {b, true, {}};
    maps[3][TextureSlot::transparency] = {h, false, {}};
    maps[1][TextureSlot::transparency] = {h, false, {}, true}; // an opacity map
    maps[3][TextureSlot::bump] = {bump, false, {TextureWrap::clamp, TextureWrap::clamp}};
    maps[2][TextureSlot::bump] = {bump, false, {}};
    for (int i = 0; i < 4; ++i) {
        materials[std::size_t(i)].diffuse = {0.1f * float(i + 1), 0.5f, 0.9f};
        materials[std::size_t(i)].specular = {0.3f, 0.2f, 0.1f};
        materials[std::size_t(i)].shininess = 0.25f * float(i);
    }
    MapBatch packet, lanes;
    const int n = 3 * W + 5; // a partial last packet
    for (int i = 0; i < n; ++i) {
        SurfacePoint sp = at(u(rng), u(rng));
        sp.dpds = {1, 0.2f, 0}, sp.dpdt = {0.1f, 1, 0.3f};
        const std::uint32_t m = std::uint32_t(rng() % 4);
        // Footprints from none to many texels: lanes on several mip levels at once.
        const float footprint = i % 5 == 0 ? 0.0f : std::exp2(u(rng) * 4.0f - 6.0f);
        // Round footprints and long ones (up to 16 widths: more probes than kMaxProbes).
        const Vec3 major =
            i % 3 == 0 ? Vec3{0, 0, 0} : Vec3{u(rng), u(rng), 0.3f * u(rng)} * (footprint * 6.0f);
        packet.push(m, sp, footprint, major);
        lanes.push(m, sp, footprint, major);
    }
    apply_maps<W>(materials, maps, packet);
    apply_maps<1>(materials, maps, lanes);
    for (int i = 0; i < n; ++i) {
        const Material& p = packet.result[std::size_t(i)];
        const Material& l = lanes.result[std::size_t(i)];
        INFO("point " << i);
        for (int k = 0; k < 3; ++k) {
            CHECK(p.diffuse[k] == Approx(l.diffuse[k]).margin(1e-6));
            CHECK(p.ambient[k] == Approx(l.ambient[k]).margin(1e-6));
            CHECK(p.specular[k] == Approx(l.specular[k]).margin(1e-6));
            CHECK(packet.normal[std::size_t(i)][k] ==
                  Approx(lanes.normal[std::size_t(i)][k]).margin(1e-5));
        }
        CHECK(p.transparency == Approx(l.transparency).margin(1e-6));
        CHECK(p.shininess == Approx(l.shininess).margin(1e-6));
    }
}

TEST_CASE("mip levels average 2 x 2 texels down to one", "[shading][maps][mip]") {
    Image img(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) img.pixel(x, y)[0] = float(x + 4 * y);
    const Texture tex(img, TextureKind::scalar);
    REQUIRE(tex.levels() == 3);
    CHECK(tex.level(1).width() == 2);
    CHECK(tex.level(2).width() == 1);
    // Plane rows run bottom up: texel (0, 0) of level 0 is the picture's bottom-left, 12.
    CHECK(tex.level(1).texel(0, 0, 0) == Approx((12 + 13 + 8 + 9) / 4.0f));
    CHECK(tex.level(2).texel(0, 0, 0) == Approx(7.5f)); // the mean of 0 .. 15
    Image odd(5, 1);
    const Texture t5(odd, TextureKind::scalar);
    CHECK(t5.levels() == 3); // 5, 2, 1
}

TEST_CASE("a footprint picks the mip level: fine checks blur to grey", "[shading][maps][mip]") {
    // 64 x 64 texels alternating 0 and 1: any footprint of a texel or more averages them.
    Image img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int k = 0; k < 3; ++k) img.pixel(x, y)[k] = float((x + y) % 2);
    std::vector<Material> materials(1);
    std::vector<MaterialMaps> maps(1);
    maps[0][TextureSlot::diffuse] = {
        std::make_shared<const Texture>(img, TextureKind::colour), false, {}};
    // dP/ds, dP/dt unit: a footprint of 1/64 world units is one texel; colour lookups take
    // level log2(footprint / sqrt(3)) (kLodBias), so `box` texels make level 0.
    const float texel = 1.0f / 64.0f, box = std::sqrt(3.0f) * texel;
    MapBatch batch;
    batch.push(0, at(4.5f * texel, 0.5f * texel), 0.0f);         // no footprint: texel (4, 0), 1
    batch.push(0, at(4.5f * texel, 0.5f * texel), 0.5f * texel); // under a texel: the same
    batch.push(0, at(0.37f, 0.61f), 2.0f * box);                 // level 1: all 0.5
    batch.push(0, at(0.37f, 0.61f), 64.0f * box);                // the 1 x 1 level
    batch.push(0, at(0.37f, 0.61f), 1000.0f);                    // beyond it: the same
    apply_maps<W>(materials, maps, batch);
    CHECK(batch.result[0].diffuse.x == Approx(1.0f));
    CHECK(batch.result[1].diffuse.x == Approx(1.0f));
    for (int i = 2; i < 5; ++i) CHECK(batch.result[std::size_t(i)].diffuse.x == Approx(0.5f));
    // Between levels the two around the footprint blend: sqrt(2) boxes is half way from level 0
    // (at a texel centre: 1) to level 1 (0.5).
    MapBatch between;
    between.push(0, at(4.5f * texel, 0.5f * texel), std::sqrt(2.0f) * box);
    apply_maps<1>(materials, maps, between);
    CHECK(between.result[0].diffuse.x == Approx(0.75f));
}

TEST_CASE("a long footprint takes probes along its long axis", "[shading][maps][mip]") {
    Image img(64, 64);
    const Texture tex(img, TextureKind::colour);
    const Vec3 ds{1, 0, 0}, dt{0, 1, 0};
    // Colour lookups take level log2(width / sqrt(3)) (kLodBias): widths in units of `box`.
    const float texel = 1.0f / 64.0f, box = std::sqrt(3.0f) * texel;
    // Round, 4 boxes: one probe on level 2.
    ProbePlan p = probe_plan(tex, ds, dt, 4.0f * box, {0, 0, 0});
    CHECK(p.count == 1);
    CHECK(float(p.level) + p.frac == Approx(2.0f));
    // 2 boxes across, 8 along s: 4 probes 2 boxes apart, each on level 1.
    p = probe_plan(tex, ds, dt, 2.0f * box, {8.0f * box, 0, 0});
    CHECK(p.count == 4);
    CHECK(float(p.level) + p.frac == Approx(1.0f)); // level 1, up to rounding
    CHECK(p.step_s == Approx(2.0f * box));
    CHECK(p.step_t == Approx(0.0f).margin(1e-7));
    // Along t, on a surface whose t runs twice as fast: 16 boxes long, 1 across in s.
    p = probe_plan(tex, ds, {0, 0.5f, 0}, 1.0f * box, {0, 8.0f * box, 0});
    CHECK(p.count == kMaxProbes);
    CHECK(p.step_t == Approx(16.0f * box / float(kMaxProbes)));
    CHECK(float(p.level) + p.frac == Approx(1.0f)); // probes of 16 / 8 = 2 boxes
    // Bump maps take level log2(width) itself: 4 texels, level 2.
    Image flat(64, 64);
    const Texture bump(flat, TextureKind::bump);
    CHECK(probe_plan(bump, ds, dt, 4.0f * texel, {0, 0, 0}).level == 2);
    CHECK(probe_plan(bump, ds, dt, 4.0f * texel, {0, 0, 0}).frac == Approx(0.0f).margin(1e-5));
    // Degenerate tangents, NaN and zero widths: one probe of level 0.
    for (const ProbePlan& d : {probe_plan(tex, {0, 0, 0}, dt, texel, {0, 0, 0}),
                               probe_plan(tex, ds, ds, texel, {texel, 0, 0}),
                               probe_plan(tex, ds, dt, std::nanf(""), {texel, 0, 0}),
                               probe_plan(tex, ds, dt, 0.0f, {texel, 0, 0})}) {
        CHECK(d.count == 1);
        CHECK(d.level == 0);
        CHECK(d.frac == 0.0f);
    }
}

TEST_CASE("probes average the texture along a long footprint", "[shading][maps][mip]") {
    // Columns of 0 and 1 in s, constant in t. A footprint half a texel across reads level 0;
    // long along t it still reads one column, long along s its probes average the columns.
    Image img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int k = 0; k < 3; ++k) img.pixel(x, y)[k] = float(x % 2);
    std::vector<Material> materials(1);
    std::vector<MaterialMaps> maps(1);
    maps[0][TextureSlot::diffuse] = {
        std::make_shared<const Texture>(img, TextureKind::colour), false, {}};
    const float texel = 1.0f / 64.0f;
    MapBatch batch;
    batch.push(0, at(5.5f * texel, 0.3f), 0.5f * texel, {0, 4.0f * texel, 0});
    batch.push(0, at(5.5f * texel, 0.3f), 0.5f * texel, {4.0f * texel, 0, 0});
    apply_maps<1>(materials, maps, batch);
    CHECK(batch.result[0].diffuse.x == Approx(1.0f));
    // 8 probes half a texel apart, from 3.75 to 7.25 texels: the bilinear ramps between the
    // columns average to 0.5.
    CHECK(batch.result[1].diffuse.x == Approx(0.5f));
}

TEST_CASE("a filtered bump map shades as the mean of its unfiltered normals",
          "[shading][maps][bump]") {
    // A sinusoid of period 8 texels in s tilts normals by up to ~0.1 rad. Over a footprint of
    // 16 texels (two periods) the mean slope is 0: plain filtering flattens the bumps away,
    // and the spread of the slopes brings back the dimmer, wider highlight they make.
    const int n = 64;
    Image img(n, n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            for (int k = 0; k < 3; ++k)
                img.pixel(x, y)[k] = 0.5f + 0.5f * std::sin(2.0f * 3.14159265f * float(x) / 8.0f);
    std::vector<Material> materials(2);
    materials[0].diffuse = {0.8f, 0.8f, 0.8f};
    materials[0].specular = {0.5f, 0.5f, 0.5f};
    materials[0].shininess = 0.4f; // exponent 51
    materials[1] = materials[0];
    std::vector<MaterialMaps> maps(2);
    maps[0][TextureSlot::bump] = {
        std::make_shared<const Texture>(img, TextureKind::bump), false, {}};
    maps[1][TextureSlot::bump] = {
        std::make_shared<const Texture>(img, TextureKind::scalar), false, {}};
    maps[0].bump_scale = maps[1].bump_scale = 0.004f;
    const Vec3 l = normalize(Vec3{0.3f, 0.1f, 1.0f}), view = normalize(Vec3{-0.3f, -0.1f, 1.0f});
    const Vec3 white{1, 1, 1};
    const float texel = 1.0f / float(n);
    // The reference: the mean of the shading of level-0 normals over the footprint's texels.
    MapBatch fine;
    const int grid = 128;
    for (int j = 0; j < grid; ++j)
        for (int i = 0; i < grid; ++i)
            fine.push(0, at((16.0f + 16.0f * (float(i) + 0.5f) / float(grid)) * texel,
                            (16.0f + 16.0f * (float(j) + 0.5f) / float(grid)) * texel));
    apply_maps<1>(materials, maps, fine);
    Vec3 mean{0, 0, 0};
    for (std::size_t k = 0; k < fine.size(); ++k)
        mean += phong(fine.result[k], fine.normal[k], l, view, white);
    mean = mean * (1.0f / float(fine.size()));
    MapBatch coarse;
    coarse.push(0, at(24.0f * texel, 24.0f * texel), 16.0f * texel);
    coarse.push(1, at(24.0f * texel, 24.0f * texel), 16.0f * texel);
    apply_maps<1>(materials, maps, coarse);
    const float spread = phong(coarse.result[0], coarse.normal[0], l, view, white).x;
    const float flat = phong(coarse.result[1], coarse.normal[1], l, view, white).x;
    INFO("mean of fine " << mean.x << ", with spread " << spread << ", flattened " << flat);
    CHECK(coarse.result[0].shininess < materials[0].shininess);
    CHECK(coarse.result[1].shininess == materials[0].shininess);
    CHECK(std::fabs(flat - mean.x) > 0.02f);            // the flattened highlight is too bright
    CHECK(std::fabs(spread - mean.x) < 0.01f * mean.x); // the spread one is within 1%
}
