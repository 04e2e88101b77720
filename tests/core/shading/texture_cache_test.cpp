// core/shading/texture_cache.h: decoding by kind (sRGB colour, linear scalar, EXR as is), one read
// per file however it is spelled and however many threads ask, errors that name the path.

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/image/srgb.h"
#include "core/shading/texture.h"
#include "core/shading/texture_cache.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
using namespace pips;

namespace {

// A fresh folder per test case (CTest runs test cases in parallel processes).
fs::path folder(const std::string& name) {
    const fs::path d = fs::path(PIPS_TEST_TMP) / "texture_cache" / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// 2 x 1: left texel linear (0.5, 0.25, 1), right texel (0, 1, 0.0031).
Image two_texels() {
    Image image(2, 1);
    const float values[6] = {0.5f, 0.25f, 1.0f, 0.0f, 1.0f, 0.0031f};
    for (int i = 0; i < 6; ++i) image.rgb[std::size_t(i)] = values[i];
    return image;
}

template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    FAIL("no pips::Error thrown");
    return {};
}

} // namespace

TEST_CASE("colour maps decode 8-bit files from sRGB, scalar maps read them linear",
          "[shading][texture_cache]") {
    const fs::path dir = folder("decode");
    const std::string png = (dir / "map.png").string();
    write_png(two_texels(), png);
    TextureCache cache;
    const auto colour = cache.get(png, TextureKind::colour);
    const auto scalar = cache.get(png, TextureKind::scalar);
    REQUIRE(colour->channels() == 3);
    REQUIRE(scalar->channels() == 1);
    CHECK(colour->width() == 2);
    CHECK(colour->height() == 1);
    // The codes write_png stored, decoded each way.
    const std::uint8_t code = to_srgb8(0.5f);
    CHECK(code == 188);
    CHECK(colour->texel(0, 0, 0) == srgb8_to_linear(code));
    CHECK(colour->texel(0, 0, 0) == Approx(0.5f).margin(0.003));
    CHECK(colour->texel(1, 0, 0) == Approx(0.25f).margin(0.003));
    CHECK(colour->texel(2, 0, 0) == 1.0f);
    CHECK(colour->texel(1, 1, 0) == 1.0f);
    CHECK(colour->texel(2, 1, 0) == srgb8_to_linear(to_srgb8(0.0031f)));
    CHECK(scalar->texel(0, 0, 0) == float(code) / 255.0f);
    CHECK(scalar->texel(0, 1, 0) == 0.0f);
    // Through a lookup too: halfway between the two texels.
    CHECK(sample_scalar<1>(*scalar, 0.5f, 0.5f, TextureWraps{}) ==
          Approx((float(code) / 255.0f) / 2).epsilon(1e-6));
    CHECK(cache.loads() == 2);
    CHECK(cache.size() == 2);
}

TEST_CASE("EXR maps are linear whatever their kind", "[shading][texture_cache]") {
    const fs::path dir = folder("exr");
    const std::string exr = (dir / "map.exr").string();
    write_exr(two_texels(), exr); // R, G, B as half: 0.5, 0.25, 1 and 0 are exact
    TextureCache cache;
    const auto colour = cache.get(exr, TextureKind::colour);
    const auto scalar = cache.get(exr, TextureKind::scalar);
    CHECK(colour->texel(0, 0, 0) == 0.5f);
    CHECK(colour->texel(1, 0, 0) == 0.25f);
    CHECK(colour->texel(2, 0, 0) == 1.0f);
    CHECK(scalar->texel(0, 0, 0) == 0.5f);
    CHECK(scalar->texel(0, 1, 0) == 0.0f);
}

TEST_CASE("many lookups of one file, under any spelling and from many threads, read it once",
          "[shading][texture_cache]") {
    const fs::path dir = folder("once");
    fs::create_directories(dir / "sub");
    const std::string png = (dir / "map.png").string();
    write_png(two_texels(), png);
    const std::vector<std::string> spellings = {png, (dir / "." / "map.png").string(),
                                                (dir / "sub" / ".." / "map.png").string(),
                                                (dir / "sub" / ".." / "." / "map.png").string()};
    std::error_code ec;
    fs::create_symlink(png, dir / "link.png", ec);
    const bool linked = !ec;

    TextureCache cache;
    const std::shared_ptr<const Texture> first = cache.get(png, TextureKind::colour);
    std::atomic<int> same{0}, calls{0};
    std::vector<std::thread> threads;
    for (int k = 0; k < 8; ++k)
        threads.emplace_back([&, k] {
            for (int i = 0; i < 200; ++i) {
                const std::string& p = spellings[std::size_t(i + k) % spellings.size()];
                if (cache.get(p, TextureKind::colour) == first) ++same;
                ++calls;
            }
        });
    for (auto& t : threads) t.join();
    CHECK(calls == 1600);
    CHECK(same == 1600);
    if (linked) CHECK(cache.get((dir / "link.png").string(), TextureKind::colour) == first);
    CHECK(cache.loads() == 1);
    CHECK(cache.size() == 1);
    // The same file as a scalar map is another texture.
    CHECK(cache.get(png, TextureKind::scalar) != first);
    CHECK(cache.loads() == 2);
}

TEST_CASE("threads racing for a file nobody has read yet share one read",
          "[shading][texture_cache]") {
    const fs::path dir = folder("race");
    const std::string png = (dir / "map.png").string();
    write_png(two_texels(), png);
    TextureCache cache;
    std::vector<std::shared_ptr<const Texture>> got(16);
    std::vector<std::thread> threads;
    for (int k = 0; k < 16; ++k)
        threads.emplace_back([&, k] { got[std::size_t(k)] = cache.get(png, TextureKind::scalar); });
    for (auto& t : threads) t.join();
    for (const auto& g : got) CHECK(g == got[0]);
    CHECK(cache.loads() == 1);
}

TEST_CASE("a missing or unreadable file throws pips::Error naming its path",
          "[shading][texture_cache]") {
    const fs::path dir = folder("errors");
    const std::string missing = (dir / "no such map.png").string();
    TextureCache cache;
    const std::string message = error_of([&] { cache.get(missing, TextureKind::colour); });
    CHECK_THAT(message, Catch::Contains(missing));
    CHECK(cache.loads() == 0);
    CHECK(cache.size() == 0);

    const std::string junk = (dir / "junk.png").string();
    std::ofstream(junk) << "not an image at all";
    CHECK_THAT(error_of([&] { cache.get(junk, TextureKind::scalar); }), Catch::Contains(junk));

    // Failures are not remembered: once the file is there, it loads.
    write_png(two_texels(), missing);
    const auto tex = cache.get(missing, TextureKind::colour);
    CHECK(tex->width() == 2);
    CHECK(cache.loads() == 1);
}
