// core/shading/texture.h: bilinear lookups on known texels, wrap modes, the t = 0 row, NaN and huge
// coordinates, gradients against finite differences, and packets against the scalar oracle.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/image/image.h"
#include "core/shading/texture.h"
#include "tests/support/float_cases.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using pips::test::PacketWidths;
using pips::test::same_float;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr TextureWraps kRepeat{TextureWrap::repeat, TextureWrap::repeat};
constexpr TextureWraps kClamp{TextureWrap::clamp, TextureWrap::clamp};

// An image from rows of red values, written top row first as a picture is; green and blue hold
// 100 + red and 200 + red, so a scalar texture that kept them would show.
Image picture(const std::vector<std::vector<float>>& rows_top_first) {
    const int h = int(rows_top_first.size());
    const int w = int(rows_top_first[0].size());
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = image.pixel(x, y);
            const float r = rows_top_first[std::size_t(y)][std::size_t(x)];
            p[0] = r;
            p[1] = 100.0f + r;
            p[2] = 200.0f + r;
        }
    return image;
}

float at(const Texture& tex, float s, float t, TextureWraps wrap = kRepeat) {
    return sample_scalar<1>(tex, s, t, wrap);
}

// 2 x 2: bottom row 1 2, top row 3 5.
Texture two_by_two() {
    return Texture(picture({{3, 5}, {1, 2}}), TextureKind::scalar);
}

// 3 x 2: bottom row 0 3 6, top row 9 12 30.
Texture three_by_two() {
    return Texture(picture({{9, 12, 30}, {0, 3, 6}}), TextureKind::scalar);
}

Texture random_texture(int w, int h, TextureKind kind, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> value(-2.0f, 3.0f);
    Image image(w, h);
    for (float& v : image.rgb) v = value(rng);
    return Texture(image, kind);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// The planes

TEST_CASE("a texture keeps R, G, B planes for colour and the red plane for scalar maps",
          "[shading][texture]") {
    const Image image = picture({{9, 12, 30}, {0, 3, 6}});
    const Texture colour(image, TextureKind::colour);
    CHECK(colour.width() == 3);
    CHECK(colour.height() == 2);
    CHECK(colour.channels() == 3);
    CHECK(colour.kind() == TextureKind::colour);
    const Texture scalar(image, TextureKind::scalar);
    CHECK(scalar.channels() == 1);
    CHECK(scalar.kind() == TextureKind::scalar);
    // Row 0 of the planes is the picture's bottom row.
    CHECK(colour.texel(0, 0, 0) == 0.0f);
    CHECK(colour.texel(0, 2, 0) == 6.0f);
    CHECK(colour.texel(0, 2, 1) == 30.0f);
    CHECK(colour.texel(1, 1, 0) == 103.0f);
    CHECK(colour.texel(2, 1, 1) == 212.0f);
    CHECK(scalar.texel(0, 1, 1) == 12.0f);
    // A scalar map's every channel reads its one plane.
    CHECK(scalar.texel(2, 1, 1) == 12.0f);
}

TEST_CASE("a bump map keeps the spread of its slopes at each mip level", "[shading][texture]") {
    // Columns alternating 0 and 1 in s, 8 x 4 texels: the forward differences are +8 and -8
    // (one texel is 1/8 of s, wrapping at the right edge), so every texel of levels 1 and up
    // holds slopes +-8 in s and 0 in t: variance 64 in ss, 0 in st and tt.
    Image image(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) image.pixel(x, y)[0] = float(x % 2);
    const Texture bump(image, TextureKind::bump);
    CHECK(bump.kind() == TextureKind::bump);
    CHECK(bump.channels() == 1);
    CHECK(bump.slope_spread(0) == nullptr);
    REQUIRE(bump.levels() == 4); // 8x4, 4x2, 2x1, 1x1
    for (int l = 1; l < bump.levels(); ++l) {
        INFO("level " << l);
        const Texture* spread = bump.slope_spread(l);
        REQUIRE(spread != nullptr);
        CHECK(spread->width() == bump.level(l).width());
        CHECK(spread->height() == bump.level(l).height());
        for (int y = 0; y < spread->height(); ++y)
            for (int x = 0; x < spread->width(); ++x) {
                CHECK(spread->texel(0, x, y) == Approx(64.0f));
                CHECK(spread->texel(1, x, y) == Approx(0.0f).margin(1e-6));
                CHECK(spread->texel(2, x, y) == Approx(0.0f).margin(1e-6));
            }
    }
    CHECK(bump.slope_spread(4) == nullptr);
    // A constant map has no spread; other kinds keep none.
    const Texture flat(Image(8, 4), TextureKind::bump);
    CHECK(flat.slope_spread(2)->texel(0, 0, 0) == 0.0f);
    CHECK(Texture(image, TextureKind::scalar).slope_spread(1) == nullptr);
    CHECK(Texture(image, TextureKind::colour).slope_spread(1) == nullptr);
}

TEST_CASE("an empty image makes no texture", "[shading][texture]") {
    CHECK_THROWS_AS(Texture(Image(), TextureKind::colour), Error);
    CHECK_THROWS_AS(Texture(Image(0, 4), TextureKind::scalar), Error);
}

// ---------------------------------------------------------------------------------------------
// Bilinear lookups on known texels

TEST_CASE("2x2 bilinear: texel centres, midpoints, corners; t = 0 is the bottom row",
          "[shading][texture]") {
    const Texture tex = two_by_two();
    for (const TextureWraps wrap : {kRepeat, kClamp}) {
        // Texel centres at 1/4 and 3/4 are the texels themselves.
        CHECK(at(tex, 0.25f, 0.25f, wrap) == 1.0f);
        CHECK(at(tex, 0.75f, 0.25f, wrap) == 2.0f);
        CHECK(at(tex, 0.25f, 0.75f, wrap) == 3.0f);
        CHECK(at(tex, 0.75f, 0.75f, wrap) == 5.0f);
        // Midpoints between two centres and the middle of all four.
        CHECK(at(tex, 0.5f, 0.25f, wrap) == 1.5f);
        CHECK(at(tex, 0.5f, 0.75f, wrap) == 4.0f);
        CHECK(at(tex, 0.25f, 0.5f, wrap) == 2.0f);
        CHECK(at(tex, 0.75f, 0.5f, wrap) == 3.5f);
        CHECK(at(tex, 0.5f, 0.5f, wrap) == 2.75f);
        // A quarter of the way from one centre to the next.
        CHECK(at(tex, 0.375f, 0.25f, wrap) == 1.25f);
    }
    // Corners: repeat blends across the seam with the opposite edge, clamp keeps the corner
    // texel.
    for (const float s : {0.0f, 1.0f})
        for (const float t : {0.0f, 1.0f}) CHECK(at(tex, s, t, kRepeat) == 2.75f);
    CHECK(at(tex, 0.0f, 0.0f, kClamp) == 1.0f);
    CHECK(at(tex, 1.0f, 0.0f, kClamp) == 2.0f);
    CHECK(at(tex, 0.0f, 1.0f, kClamp) == 3.0f);
    CHECK(at(tex, 1.0f, 1.0f, kClamp) == 5.0f);
    // Edge midpoints.
    CHECK(at(tex, 0.0f, 0.25f, kRepeat) == 1.5f);
    CHECK(at(tex, 0.0f, 0.25f, kClamp) == 1.0f);
    CHECK(at(tex, 0.25f, 1.0f, kRepeat) == 2.0f);
    CHECK(at(tex, 0.25f, 1.0f, kClamp) == 3.0f);
}

TEST_CASE("3x2 bilinear: non-power-of-two width", "[shading][texture]") {
    const Texture tex = three_by_two();
    const auto near = [](float v) { return Approx(v).margin(1e-5); };
    for (const TextureWraps wrap : {kRepeat, kClamp}) {
        // Centres at s = 1/6, 1/2, 5/6 and t = 1/4, 3/4.
        CHECK(at(tex, 1.0f / 6, 0.25f, wrap) == near(0.0f));
        CHECK(at(tex, 0.5f, 0.25f, wrap) == 3.0f);
        CHECK(at(tex, 5.0f / 6, 0.25f, wrap) == near(6.0f));
        CHECK(at(tex, 1.0f / 6, 0.75f, wrap) == near(9.0f));
        CHECK(at(tex, 0.5f, 0.75f, wrap) == 12.0f);
        CHECK(at(tex, 5.0f / 6, 0.75f, wrap) == near(30.0f));
        // Midpoints.
        CHECK(at(tex, 1.0f / 3, 0.25f, wrap) == near(1.5f));
        CHECK(at(tex, 2.0f / 3, 0.75f, wrap) == near(21.0f));
        CHECK(at(tex, 0.5f, 0.5f, wrap) == 7.5f);
        CHECK(at(tex, 1.0f / 3, 0.5f, wrap) == near(6.0f));
        CHECK(at(tex, 2.0f / 3, 0.5f, wrap) == near(12.75f));
    }
    // Corners.
    CHECK(at(tex, 0.0f, 0.0f, kRepeat) == near((6.0f + 0.0f + 30.0f + 9.0f) / 4));
    CHECK(at(tex, 1.0f, 1.0f, kRepeat) == near(11.25f));
    CHECK(at(tex, 0.0f, 0.0f, kClamp) == 0.0f);
    CHECK(at(tex, 1.0f, 0.0f, kClamp) == 6.0f);
    CHECK(at(tex, 0.0f, 1.0f, kClamp) == 9.0f);
    CHECK(at(tex, 1.0f, 1.0f, kClamp) == 30.0f);
    // The seam in s under repeat, at the bottom row's centre height: half of 6, half of 0.
    CHECK(at(tex, 0.0f, 0.25f, kRepeat) == 3.0f);
}

TEST_CASE("colour lookups interpolate every channel alike", "[shading][texture]") {
    const Texture tex(picture({{9, 12, 30}, {0, 3, 6}}), TextureKind::colour);
    const TextureRgb<1> c = sample_rgb<1>(tex, 0.5f, 0.5f, kRepeat);
    CHECK(c.r == 7.5f);
    CHECK(c.g == 107.5f);
    CHECK(c.b == 207.5f);
    // A scalar map sampled as colour is grey.
    const Texture grey = three_by_two();
    const TextureRgb<1> g = sample_rgb<1>(grey, 0.5f, 0.5f, kRepeat);
    CHECK(g.r == 7.5f);
    CHECK(g.g == 7.5f);
    CHECK(g.b == 7.5f);
}

// ---------------------------------------------------------------------------------------------
// Wrap modes at and beyond the edges

TEST_CASE("repeat tiles, clamp extends the edge texels", "[shading][texture]") {
    const Texture tex = two_by_two();
    // Repeat: whole periods away is the same place.
    for (const float k : {-3.0f, -1.0f, 1.0f, 2.0f, 17.0f}) {
        CHECK(at(tex, 0.25f + k, 0.25f, kRepeat) == 1.0f);
        CHECK(at(tex, 0.75f, 0.75f + k, kRepeat) == 5.0f);
        CHECK(at(tex, 0.5f + k, 0.5f - k, kRepeat) == 2.75f);
    }
    CHECK(at(tex, -0.25f, 0.25f, kRepeat) == 2.0f);
    CHECK(at(tex, 1.125f, 0.25f, kRepeat) == 1.25f);
    // Clamp: beyond an edge is the edge.
    CHECK(at(tex, -0.5f, 0.25f, kClamp) == 1.0f);
    CHECK(at(tex, -3.0f, -7.0f, kClamp) == 1.0f);
    CHECK(at(tex, 7.0f, 0.75f, kClamp) == 5.0f);
    CHECK(at(tex, 1.5f, 0.5f, kClamp) == 3.5f);
    CHECK(at(tex, 0.5f, -1.0f, kClamp) == 1.5f);
    // Per axis: s repeats, t clamps.
    const TextureWraps mixed{TextureWrap::repeat, TextureWrap::clamp};
    CHECK(at(tex, 0.0f, 0.0f, mixed) == 1.5f);
    CHECK(at(tex, 1.25f, -2.0f, mixed) == 1.0f);
    CHECK(at(tex, -0.25f, 5.0f, mixed) == 5.0f);
    const TextureWraps other{TextureWrap::clamp, TextureWrap::repeat};
    CHECK(at(tex, 0.0f, 0.0f, other) == 2.0f);
    CHECK(at(tex, -2.0f, 1.25f, other) == 1.0f);
}

TEST_CASE("NaN and inf coordinates read as 0; huge ones stay in range", "[shading][texture]") {
    const Texture tex = three_by_two();
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (const TextureWraps wrap :
         {kRepeat, kClamp, TextureWraps{TextureWrap::repeat, TextureWrap::clamp}}) {
        for (const float bad : {kNaN, -kNaN, inf, -inf}) {
            CHECK(at(tex, bad, 0.75f, wrap) == at(tex, 0.0f, 0.75f, wrap));
            CHECK(at(tex, 0.5f, bad, wrap) == at(tex, 0.5f, 0.0f, wrap));
            CHECK(at(tex, bad, bad, wrap) == at(tex, 0.0f, 0.0f, wrap));
        }
    }
    // Every float of 2^23 and above is a whole number of periods.
    for (const float huge : {1e9f, -1e9f, 3e38f, -3e38f, 8388608.0f}) {
        CHECK(at(tex, huge, 0.25f, kRepeat) == at(tex, 0.0f, 0.25f, kRepeat));
        CHECK(at(tex, 0.5f, huge, kRepeat) == at(tex, 0.5f, 0.0f, kRepeat));
    }
    CHECK(at(tex, 1e9f, 1e9f, kClamp) == 30.0f);
    CHECK(at(tex, -1e9f, -1e9f, kClamp) == 0.0f);
    // Below the period, just under 0 and just under 1.
    const float tiny = std::numeric_limits<float>::denorm_min();
    CHECK(at(tex, -tiny, 0.25f, kRepeat) == at(tex, 0.0f, 0.25f, kRepeat));
    CHECK(at(tex, std::nextafter(1.0f, 0.0f), 0.25f, kRepeat) == Approx(3.0f).margin(1e-5));
}

TEST_CASE("a 1x1 texture is constant everywhere", "[shading][texture]") {
    const Texture tex(picture({{0.625f}}), TextureKind::scalar);
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (const TextureWraps wrap : {kRepeat, kClamp})
        for (const float s : {0.0f, 0.5f, 1.0f, -0.3f, 2.7f, 1e9f, kNaN, inf, -inf})
            for (const float t : {0.0f, 0.99f, -5.0f, kNaN}) {
                CHECK(at(tex, s, t, wrap) == 0.625f);
                const TextureGradient<1> g = sample_gradient<1>(tex, s, t, wrap);
                CHECK(g.value == 0.625f);
                CHECK(g.ds == 0.0f);
                CHECK(g.dt == 0.0f);
            }
}

// ---------------------------------------------------------------------------------------------
// Gradients

TEST_CASE("the gradient of a 2x2 map is the slope of its bilinear patch", "[shading][texture]") {
    const Texture tex = two_by_two();
    // Middle: d/ds = 2 * mean of (2 - 1, 5 - 3), d/dt = 2 * (mean top - mean bottom).
    TextureGradient<1> g = sample_gradient<1>(tex, 0.5f, 0.5f, kRepeat);
    CHECK(g.value == 2.75f);
    CHECK(g.ds == 3.0f);
    CHECK(g.dt == 5.0f);
    // On the bottom-left centre the patch above-right holds: slopes of its bottom and left edges.
    g = sample_gradient<1>(tex, 0.25f, 0.25f, kClamp);
    CHECK(g.value == 1.0f);
    CHECK(g.ds == 2.0f);
    CHECK(g.dt == 4.0f);
    // Clamped: flat outside [0,1] and in the outer half texel.
    g = sample_gradient<1>(tex, -1.0f, 0.5f, kClamp);
    CHECK(g.ds == 0.0f);
    CHECK(g.dt == 4.0f);
    g = sample_gradient<1>(tex, 0.1f, 0.9f, kClamp);
    CHECK(g.ds == 0.0f);
    CHECK(g.dt == 0.0f);
    // Repeat: across the seam the slope runs from the last column back to the first.
    g = sample_gradient<1>(tex, 0.0f, 0.25f, kRepeat);
    CHECK(g.value == 1.5f);
    CHECK(g.ds == 2.0f * (1.0f - 2.0f));
}

TEST_CASE("gradients match central finite differences", "[shading][texture]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coord(-1.5f, 2.5f);
    int checked = 0;
    for (const auto& [w, h] : {std::pair{5, 4}, std::pair{3, 2}, std::pair{8, 1}, std::pair{1, 6}})
        for (const TextureWraps wrap :
             {kRepeat, kClamp, TextureWraps{TextureWrap::clamp, TextureWrap::repeat}}) {
            const Texture tex =
                random_texture(w, h, TextureKind::scalar, std::uint32_t(w * 10 + h));
            for (int i = 0; i < 400; ++i) {
                const float s = coord(rng), t = coord(rng);
                // Keep away from the creases (texel-centre lines, and 0 and 1 where clamp
                // starts): within a patch the function is bilinear and the difference exact.
                const auto off_crease = [](float c, int n, TextureWrap mode) {
                    if (mode == TextureWrap::clamp &&
                        (std::abs(c) < 0.01f || std::abs(c - 1) < 0.01f))
                        return false;
                    const float u = c * float(n) - 0.5f;
                    const float f = u - std::floor(u);
                    return f > 0.02f && f < 0.98f;
                };
                if (!off_crease(s, w, wrap.s) || !off_crease(t, h, wrap.t)) continue;
                const float d = 1e-3f / float(std::max(w, h));
                const TextureGradient<1> g = sample_gradient<1>(tex, s, t, wrap);
                // Divided by the steps the floats really took (exact by Sterbenz).
                const float s1 = s + d, s0 = s - d, t1 = t + d, t0 = t - d;
                const float ds = (at(tex, s1, t, wrap) - at(tex, s0, t, wrap)) / (s1 - s0);
                const float dt = (at(tex, s, t1, wrap) - at(tex, s, t0, wrap)) / (t1 - t0);
                CHECK(g.value == at(tex, s, t, wrap));
                CHECK(g.ds == Approx(ds).margin(0.02));
                CHECK(g.dt == Approx(dt).margin(0.02));
                ++checked;
            }
        }
    CHECK(checked > 1500);
}

// ---------------------------------------------------------------------------------------------
// Packets against the scalar oracle

namespace {

// Coordinates of every kind: in range, beyond the edges, texel centres and corners, huge,
// denormal, NaN and inf.
std::vector<float> coordinates(std::uint32_t seed) {
    std::vector<float> c = pips::test::special_floats();
    for (const float v : {0.25f, 0.5f, 0.75f, 1.0f / 6, 1.0f / 3, 1.0f, -0.25f, 1.25f, 1e9f, -1e9f,
                          123456.789f, -0.0f})
        c.push_back(v);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> near(-2.0f, 3.0f);
    for (int i = 0; i < 600; ++i) c.push_back(near(rng));
    const auto wild = pips::test::random_floats(200, seed + 1, -30, 40);
    c.insert(c.end(), wild.begin(), wild.end());
    std::shuffle(c.begin(), c.end(), rng);
    while (c.size() % 16) c.push_back(0.5f);
    return c;
}

} // namespace

TEMPLATE_LIST_TEST_CASE("packet lookups and gradients equal the scalar ones lane by lane",
                        "[shading][texture]", PacketWidths) {
    constexpr int K = TestType::value;
    const std::vector<Texture> textures = {
        random_texture(1, 1, TextureKind::colour, 1),  random_texture(2, 2, TextureKind::colour, 2),
        random_texture(3, 2, TextureKind::colour, 3),  random_texture(7, 5, TextureKind::colour, 4),
        random_texture(13, 1, TextureKind::scalar, 5), random_texture(1, 9, TextureKind::scalar, 6),
        random_texture(64, 33, TextureKind::scalar, 7)};
    const std::vector<float> s_all = coordinates(11), t_all = coordinates(12);
    std::mt19937 rng(13);
    int lanes_checked = 0;
    for (const Texture& tex : textures) {
        float lo = tex.texel(0, 0, 0), hi = lo;
        for (int c = 0; c < tex.channels(); ++c)
            for (int y = 0; y < tex.height(); ++y)
                for (int x = 0; x < tex.width(); ++x) {
                    lo = std::min(lo, tex.texel(c, x, y));
                    hi = std::max(hi, tex.texel(c, x, y));
                }
        for (const TextureWraps wrap :
             {kRepeat, kClamp, TextureWraps{TextureWrap::repeat, TextureWrap::clamp},
              TextureWraps{TextureWrap::clamp, TextureWrap::repeat}}) {
            for (std::size_t base = 0; base + K <= s_all.size(); base += K) {
                // Every 4th packet fully active, the others random masks (some empty).
                const std::uint32_t bits =
                    (base / K) % 4 == 0 ? (1u << K) - 1 : std::uint32_t(rng()) & ((1u << K) - 1);
                const vbool<K> active = lane_mask<K>(bits);
                const vfloat<K> s = load_unaligned<K>(s_all.data() + base);
                const vfloat<K> t = load_unaligned<K>(t_all.data() + base);
                const TextureRgb<K> rgb = sample_rgb<K>(tex, s, t, wrap, active);
                const vfloat<K> v = sample_scalar<K>(tex, s, t, wrap, active);
                const TextureGradient<K> g = sample_gradient<K>(tex, s, t, wrap, active);
                for (int i = 0; i < K; ++i) {
                    const float si = s_all[base + std::size_t(i)],
                                ti = t_all[base + std::size_t(i)];
                    if ((bits >> i) & 1u) {
                        const TextureRgb<1> e = sample_rgb<1>(tex, si, ti, wrap);
                        const TextureGradient<1> eg = sample_gradient<1>(tex, si, ti, wrap);
                        CHECK(same_float(lane(rgb.r, i), e.r));
                        CHECK(same_float(lane(rgb.g, i), e.g));
                        CHECK(same_float(lane(rgb.b, i), e.b));
                        CHECK(same_float(lane(v, i), e.r));
                        CHECK(same_float(lane(g.value, i), eg.value));
                        CHECK(same_float(lane(g.ds, i), eg.ds));
                        CHECK(same_float(lane(g.dt, i), eg.dt));
                        // Interpolation never leaves the texels' range, whatever the input.
                        CHECK(e.r >= lo - 1e-5f);
                        CHECK(e.r <= hi + 1e-5f);
                        CHECK(std::isfinite(eg.ds));
                        CHECK(std::isfinite(eg.dt));
                        ++lanes_checked;
                    } else {
                        CHECK(lane(rgb.r, i) == 0.0f);
                        CHECK(lane(rgb.g, i) == 0.0f);
                        CHECK(lane(rgb.b, i) == 0.0f);
                        CHECK(lane(v, i) == 0.0f);
                        CHECK(lane(g.value, i) == 0.0f);
                        CHECK(lane(g.ds, i) == 0.0f);
                        CHECK(lane(g.dt, i) == 0.0f);
                    }
                }
            }
        }
    }
    CHECK(lanes_checked > 10000);
}
