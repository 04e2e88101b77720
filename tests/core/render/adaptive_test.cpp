// core/render/adaptive.h: the quadtree sampler against images whose right answers are known:
// flat regions, one sharp edge, sub-pixel patterns, noise, and thread and tile independence.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/render/adaptive.h"
#include "core/render/sample_hash.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// A shader from a function of the position.
template <class F>
ShadeSamples shader(F f) {
    return [f](const float* x, const float* y, std::size_t n, float, Shaded* out) {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3 c = f(x[i], y[i]);
            out[i] = {c, c};
        }
    };
}

AdaptiveSettings settings(int w, int h, int spp_min, int spp_max) {
    AdaptiveSettings s;
    s.width = w, s.height = h, s.spp_min = spp_min, s.spp_max = spp_max;
    return s;
}

std::uint32_t samples_at(const AdaptiveResult& r, int w, int x, int y) {
    return r.samples_in_pixel[std::size_t(y) * std::size_t(w) + std::size_t(x)];
}

} // namespace

TEST_CASE("flat images get exactly the minimum samples", "[render][adaptive]") {
    for (int spp_min : {1, 4, 16}) {
        INFO("spp_min " << spp_min);
        const AdaptiveSettings s = settings(37, 23, spp_min, 64);
        const AdaptiveResult r = render_adaptive(s, shader([](float, float) {
                                                     return Vec3{0.25f, 0.5f, 0.75f};
                                                 }));
        pips::test::require_finite(r.image);
        std::uint64_t total = 0;
        for (std::uint32_t n : r.samples_in_pixel) {
            CHECK(n == std::uint32_t(spp_min));
            total += n;
        }
        // Coarse samples are kept, so the samples shaded are exactly those in the pixels.
        CHECK(r.samples == total);
        for (std::size_t i = 0; i < r.image.pixel_count(); ++i) {
            CHECK(r.image.rgb[3 * i] == Approx(0.25f));
            CHECK(r.image.rgb[3 * i + 2] == Approx(0.75f));
        }
    }
}

TEST_CASE("a sharp edge is refined along the edge and nowhere else", "[render][adaptive]") {
    const RefineRule rule = GENERATE(RefineRule::error, RefineRule::mitchell);
    INFO((rule == RefineRule::error ? "error" : "mitchell"));
    const int w = 48, h = 32;
    const float edge = 20.37f; // a vertical edge through pixel column 20
    AdaptiveSettings s = settings(w, h, 1, 64);
    s.refine = rule;
    const AdaptiveResult r =
        render_adaptive(s, shader([&](float x, float) {
                            return x < edge ? Vec3{1, 1, 1} : Vec3{0.05f, 0.05f, 0.05f};
                        }));
    pips::test::require_finite(r.image);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::uint32_t n = samples_at(r, w, x, y);
            CHECK(n <= 64);
            if (x <= 18 || x >= 22) CHECK(n == 1); // two pixels away: flat neighbourhoods
        }
        CHECK(samples_at(r, w, 20, y) > 4); // the edge pixel is refined below a quarter pixel
    }
    // The edge pixel converges to the covered fraction (0.37 of white): measured, the worst
    // row is off by 0.025 at 64 spp, by 0.12 with the same sampler stopped at 16 spp, 0.35 at 4
    // and 0.60 at 1 (one sample gives 1 or 0.05). 0.04 holds at 64 and fails at 16 and below.
    for (int y = 0; y < h; ++y) {
        INFO("row " << y << ", " << samples_at(r, w, 20, y) << " samples");
        const float v = r.image.pixel(20, y)[0];
        CHECK(std::fabs(v - (0.37f + 0.63f * 0.05f)) < 0.04f);
    }
}

TEST_CASE("the maximum is never exceeded, and noise reaches it", "[render][adaptive]") {
    const RefineRule rule = GENERATE(RefineRule::error, RefineRule::mitchell);
    for (int spp_max : {1, 4, 16, 64}) {
        INFO("spp_max " << spp_max << (rule == RefineRule::error ? ", error" : ", mitchell"));
        AdaptiveSettings s = settings(19, 13, 1, spp_max);
        s.refine = rule;
        const AdaptiveResult r =
            render_adaptive(s, shader([](float x, float y) {
                                const float v = hash_uniform(std::uint64_t(x * 4096.0f),
                                                             std::uint64_t(y * 4096.0f), 0, 0);
                                return Vec3{v, v, v};
                            }));
        pips::test::require_finite(r.image);
        std::uint32_t most = 0;
        for (std::uint32_t n : r.samples_in_pixel) {
            CHECK(n >= 1);
            CHECK(n <= std::uint32_t(spp_max));
            most = std::max(most, n);
        }
        CHECK(most == std::uint32_t(spp_max));
    }
}

TEST_CASE("regions are averaged by area", "[render][adaptive]") {
    // Every pixel white on its left quarter, with 16 forced samples per pixel (a 4x4 grid of
    // regions, one jittered sample each), is exactly 1/4; white on its left half with 4 (2x2)
    // exactly 1/2: the region edges fall on the pattern's, wherever the samples land.
    auto left = [](float part) {
        return shader([part](float x, float) {
            return x - std::floor(x) < part ? Vec3{1, 1, 1} : Vec3{0, 0, 0};
        });
    };
    const AdaptiveResult r16 = render_adaptive(settings(9, 7, 16, 16), left(0.25f));
    const AdaptiveResult r4 = render_adaptive(settings(9, 7, 4, 4), left(0.5f));
    pips::test::require_finite(r16.image);
    pips::test::require_finite(r4.image);
    for (std::size_t i = 0; i < r16.image.pixel_count(); ++i) {
        CHECK(r16.image.rgb[3 * i] == Approx(0.25).epsilon(1e-6));
        CHECK(r4.image.rgb[3 * i] == Approx(0.5).epsilon(1e-6));
        CHECK(r16.samples_in_pixel[i] == 16);
    }
}

TEST_CASE("samples lie in the image, one per region, with the first kept", "[render][adaptive]") {
    const int w = 21, h = 11;
    std::mutex m;
    std::vector<std::pair<float, float>> seen;
    const AdaptiveResult r =
        render_adaptive(settings(w, h, 4, 4),
                        [&](const float* x, const float* y, std::size_t n, float, Shaded* out) {
                            const std::lock_guard lock(m);
                            for (std::size_t i = 0; i < n; ++i) {
                                seen.emplace_back(x[i], y[i]);
                                out[i].colour = out[i].plain = Vec3{x[i], y[i], 0};
                            }
                        });
    pips::test::require_finite(r.image);
    CHECK(seen.size() == std::size_t(w * h * 4));
    std::vector<int> per_cell(std::size_t(w * h * 4), 0);
    for (const auto& [x, y] : seen) {
        REQUIRE(x >= 0.0f);
        REQUIRE(x < float(w));
        REQUIRE(y >= 0.0f);
        REQUIRE(y < float(h));
        ++per_cell[std::size_t(int(y * 2)) * std::size_t(2 * w) + std::size_t(int(x * 2))];
    }
    for (int n : per_cell) CHECK(n == 1); // each half-pixel cell got exactly one sample
    CHECK(r.samples == seen.size());
}

TEST_CASE("the image does not depend on threads or tiles", "[render][adaptive]") {
    auto scene = shader([](float x, float y) {
        const float r = std::hypot(x - 30.3f, y - 17.1f);
        const float v = r < 12.0f ? 0.9f : (std::fmod(x + y, 7.0f) < 3.5f ? 0.2f : 0.05f);
        return Vec3{v, v * 0.5f, 1.0f - v};
    });
    AdaptiveSettings s = settings(61, 35, 1, 64);
    s.refine = GENERATE(RefineRule::error, RefineRule::mitchell);
    s.seed = 7;
    auto render_with = [&](int threads, int tile) {
        s.tile = tile;
        AdaptiveResult r;
        tbb::task_arena(threads).execute([&] { r = render_adaptive(s, scene); });
        return r;
    };
    const AdaptiveResult a = render_with(1, 16), b = render_with(2, 16), c = render_with(2, 4);
    pips::test::require_finite(a.image);
    CHECK(a.image.rgb == b.image.rgb);
    CHECK(a.image.rgb == c.image.rgb);
    CHECK(a.samples_in_pixel == b.samples_in_pixel);
    CHECK(a.samples_in_pixel == c.samples_in_pixel);
    CHECK(a.samples == c.samples);
    s.seed = 8;
    const AdaptiveResult d = render_with(2, 16);
    pips::test::require_finite(d.image);
    CHECK(d.image.rgb != a.image.rgb); // the seed moves the samples
}

TEST_CASE("every level is shown, coarse to fine", "[render][adaptive]") {
    std::vector<int> levels;
    std::vector<float> first;
    const AdaptiveResult r = render_adaptive(
        settings(20, 12, 1, 16), shader([](float x, float) {
            return Vec3{x, x, x};
        }),
        [&](int level, int count, const Image& img) {
            CHECK(count == 5 + 2 + 1); // 32 = 2^5 covers 20 pixels; 16 spp is 2 levels more
            CHECK(img.width == 20);
            CHECK(pips::test::first_non_finite(img).empty()); // a preview is a render too
            levels.push_back(level);
            if (level == 0) first = img.rgb;
        });
    pips::test::require_finite(r.image);
    REQUIRE(levels.size() == 8);
    for (int i = 0; i < 8; ++i) CHECK(levels[std::size_t(i)] == i);
    // The root level is one region: one colour everywhere.
    for (float v : first) CHECK(v == first[0]);
    CHECK(r.levels == 8);
}

TEST_CASE("bad sampler settings are one clear error", "[render][adaptive][errors]") {
    auto flat = shader([](float, float) { return Vec3{0, 0, 0}; });
    CHECK_THROWS_WITH(render_adaptive(settings(0, 10, 1, 64), flat),
                      Catch::Contains("at least 1x1"));
    CHECK_THROWS_WITH(render_adaptive(settings(10, 10, 2, 64), flat),
                      Catch::Contains("minimum samples"));
    CHECK_THROWS_WITH(render_adaptive(settings(10, 10, 1, 4096), flat),
                      Catch::Contains("maximum samples"));
    CHECK_THROWS_WITH(render_adaptive(settings(10, 10, 16, 4), flat), Catch::Contains("exceeds"));
    // Pixel indices are 32-bit: refused before anything is allocated.
    CHECK_THROWS_WITH(render_adaptive(settings(65536, 65537, 1, 1), flat),
                      Catch::Contains("exceeds 2^32 pixels"));
    AdaptiveSettings s = settings(10, 10, 1, 64);
    s.contrast = {0.4f, 0.0f, 0.6f};
    CHECK_THROWS_WITH(render_adaptive(s, flat), Catch::Contains("(0, 1]"));
    s.contrast = {0.4f, std::nanf(""), 0.6f};
    CHECK_THROWS_WITH(render_adaptive(s, flat), Catch::Contains("(0, 1]"));
    s.contrast = {0.4f, 0.3f, 0.6f};
    for (float bad : {0.0f, -0.01f, std::nanf(""), INFINITY}) {
        s.tolerance = bad;
        CHECK_THROWS_WITH(render_adaptive(s, flat), Catch::Contains("tolerance"));
    }
}

namespace {

/// The most samples any pixel got.
std::uint32_t most_samples(const AdaptiveResult& r) {
    return *std::max_element(r.samples_in_pixel.begin(), r.samples_in_pixel.end());
}

/// A vertical edge through pixel column 10 between two greys.
AdaptiveResult edge_between(float left, float right, RefineRule rule, float tolerance = 0.01f) {
    AdaptiveSettings s = settings(24, 12, 1, 256);
    s.refine = rule, s.tolerance = tolerance;
    return render_adaptive(s, shader([=](float x, float) {
                               const float v = x < 10.37f ? left : right;
                               return Vec3{v, v, v};
                           }));
}

} // namespace

TEST_CASE("the error rule refines a region while its share of the pixel times the difference "
          "around it exceeds the tolerance",
          "[render][adaptive]") {
    // A difference of 0.5: regions next to the edge split at depth 0 (0.5 > t), 1 (> 4t), 2
    // (> 16t) and 3 (> 64t) while those limits stay below it; at depth 2 and below only the
    // regions along the edge do, so the edge pixel stops short of a full grid there.
    // t = 0.05: 0.05, 0.2, 0.8: depths 0 and 1 split, every quarter of the edge pixel: 16.
    CHECK(most_samples(edge_between(0.25f, 0.75f, RefineRule::error, 0.05f)) == 16);
    // t = 0.01: 0.01, 0.04, 0.16, 0.64: depth 2 splits too, so more than 16, at most 64.
    const std::uint32_t at_001 = most_samples(edge_between(0.25f, 0.75f, RefineRule::error, 0.01f));
    CHECK(at_001 > 16);
    CHECK(at_001 <= 64);
    // t = 0.005: 0.005, 0.02, 0.08, 0.32 (< 0.5): depth 3 splits, more than 64.
    CHECK(most_samples(edge_between(0.25f, 0.75f, RefineRule::error, 0.005f)) > 64);
    // t = 0.6: nothing splits, not even at pixel size.
    CHECK(most_samples(edge_between(0.25f, 0.75f, RefineRule::error, 0.6f)) == 1);
    // Pixels whose neighbourhoods hold one grey stay at one sample.
    const AdaptiveResult r = edge_between(0.25f, 0.75f, RefineRule::error);
    for (int y = 0; y < 12; ++y)
        for (int x : {0, 7, 13, 23}) CHECK(samples_at(r, 24, x, y) == 1);
}

TEST_CASE("the error rule counts differences in the image's units, Mitchell's relative to their "
          "brightness",
          "[render][adaptive]") {
    // In the dark, 0.010 against 0.020: Mitchell's contrast 1/3 is above the green threshold
    // 0.3, so the seed's rule refines it; a difference of 0.01 moves no pixel by more than the
    // tolerance 0.01, so the error rule leaves it.
    CHECK(most_samples(edge_between(0.010f, 0.020f, RefineRule::mitchell)) > 1);
    CHECK(most_samples(edge_between(0.010f, 0.020f, RefineRule::error)) == 1);
    // In the light, 0.90 against 0.95: contrast 0.027, below every threshold, so the seed's rule
    // leaves it; 0.05 splits pixels (> 0.01) and their quarters (> 0.04), not sixteenths (0.16).
    CHECK(most_samples(edge_between(0.90f, 0.95f, RefineRule::mitchell)) == 1);
    CHECK(most_samples(edge_between(0.90f, 0.95f, RefineRule::error)) == 16);
}

TEST_CASE("batches shaded elsewhere, late and from other threads, give the same image",
          "[render][adaptive]") {
    // A RemoteShade that takes every other batch and shades it on another thread when the level
    // drains, in reverse order: the image must be the local one, bit for bit (the sampler adds
    // samples to their pixels after the level, each pixel's in its own order).
    auto colour = [](float x, float y) {
        const float r = std::hypot(x - 21.3f, y - 14.1f);
        const float v = r < 9.0f ? 0.85f : (std::fmod(x * 0.7f + y, 5.0f) < 2.5f ? 0.3f : 0.1f);
        return Vec3{v, 0.5f * v, 1.0f - v};
    };
    const ShadeSamples shade = shader(colour);
    AdaptiveSettings s = settings(47, 29, 1, 64);
    s.seed = 5;
    const AdaptiveResult local = render_adaptive(s, shade);
    struct Taken {
        const float *x, *y;
        std::size_t n;
        Shaded* out;
        std::function<void(bool)> done;
    };
    std::mutex m;
    std::vector<Taken> taken;
    std::size_t offered = 0;
    RemoteShade remote;
    remote.offer = [&](const float* x, const float* y, std::size_t n, float, Shaded* out,
                       std::function<void(bool)> done) {
        const std::lock_guard lock(m);
        if (offered++ % 2 == 0) return false;
        taken.push_back({x, y, n, out, std::move(done)});
        return true;
    };
    remote.drain = [&] {
        std::vector<Taken> now;
        {
            const std::lock_guard lock(m);
            now.swap(taken);
        }
        std::thread worker([&] {
            for (auto it = now.rbegin(); it != now.rend(); ++it) {
                for (std::size_t i = 0; i < it->n; ++i) {
                    const Vec3 c = colour(it->x[i], it->y[i]);
                    it->out[i] = {c, c};
                }
                it->done(true);
            }
        });
        worker.join();
    };
    const AdaptiveResult split = render_adaptive(s, shade, {}, {}, &remote);
    CHECK(offered > 10);
    CHECK(split.image.rgb == local.image.rgb);
    CHECK(split.samples_in_pixel == local.samples_in_pixel);
    CHECK(split.samples == local.samples);
}

TEST_CASE("the error rule compares the shader's plain colours, Mitchell's rule the colours",
          "[render][adaptive]") {
    // Stripes one pixel wide in the colour, none in the plain colour: the error rule leaves every
    // pixel at one sample, Mitchell's contrast splits them all to the most.
    const auto stripes = [](bool plain_too) {
        return [plain_too](const float* x, const float* y, std::size_t n, float, Shaded* out) {
            (void)y;
            for (std::size_t i = 0; i < n; ++i) {
                const Vec3 c = int(x[i]) % 2 ? Vec3{0.9f, 0.9f, 0.9f} : Vec3{0.1f, 0.1f, 0.1f};
                out[i] = {c, plain_too ? c : Vec3{0.5f, 0.5f, 0.5f}};
            }
        };
    };
    AdaptiveSettings s = settings(16, 8, 1, 16);
    const AdaptiveResult flat = render_adaptive(s, stripes(false));
    const AdaptiveResult seen = render_adaptive(s, stripes(true));
    s.refine = RefineRule::mitchell;
    const AdaptiveResult mitchell = render_adaptive(s, stripes(false));
    for (std::size_t p = 0; p < flat.samples_in_pixel.size(); ++p) {
        CHECK(flat.samples_in_pixel[p] == 1);
        CHECK(seen.samples_in_pixel[p] > 1);
        CHECK(mitchell.samples_in_pixel[p] > 1);
    }
    // The image is made of the colours either way.
    CHECK(flat.image.pixel(3, 2)[0] == Approx(0.9f));
    CHECK(flat.image.pixel(4, 2)[0] == Approx(0.1f));
}
