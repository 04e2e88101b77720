#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>

#include "core/error.h"
#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/image/srgb.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
using pips::Encoding;
using pips::Image;

namespace {

// ---------------------------------------------------------------------------------------------
// Files

// Test cases run in parallel processes (CTest), so every test case uses file names of its own.
std::string tmp(const std::string& name) {
    static const fs::path dir = [] {
        const fs::path d = fs::path(PIPS_TEST_TMP) / "image_io";
        fs::create_directories(d);
        return d;
    }();
    return (dir / name).string();
}

void put(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
}

std::string get(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void truncate_to_half(const std::string& path) {
    const std::string bytes = get(path);
    REQUIRE(bytes.size() > 100);
    put(path, bytes.substr(0, bytes.size() / 2));
}

// Names the temporary files write_atomically may have left next to path.
std::vector<std::string> leftovers(const std::string& path) {
    std::vector<std::string> found;
    const std::string prefix = fs::path(path).filename().string() + ".tmp.";
    for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path()))
        if (entry.path().filename().string().rfind(prefix, 0) == 0)
            found.push_back(entry.path().string());
    return found;
}

// The message of the pips::Error that f throws; any other exception fails the test.
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const pips::Error& e) {
        return e.what();
    }
    FAIL("no pips::Error thrown");
    return {};
}

// ---------------------------------------------------------------------------------------------
// Images

// An 8-bit sRGB code per channel of (x, y): neighbours differ, no two pixels of a small image are
// alike, so a flip, transposition or channel swap shows.
std::uint8_t code_at(int x, int y, int c) {
    return std::uint8_t((x * 37 + y * 101 + c * 59 + 11));
}

Image code_image(int w, int h) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                image.pixel(x, y)[c] = pips::srgb8_to_linear(code_at(x, y, c));
    return image;
}

// Every value exactly the decoding of the expected code.
void check_codes(const Image& image, int w, int h) {
    REQUIRE(image.width == w);
    REQUIRE(image.height == h);
    REQUIRE(image.rgb.size() == std::size_t(w) * h * 3);
    int mismatches = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                if (image.pixel(x, y)[c] != pips::srgb8_to_linear(code_at(x, y, c))) ++mismatches;
    CHECK(mismatches == 0);
    CHECK(pips::to_srgb8(image.pixel(0, 0)[0]) == code_at(0, 0, 0));
    CHECK(pips::to_srgb8(image.pixel(w - 1, h - 1)[2]) == code_at(w - 1, h - 1, 2));
}

// HDR values with at least half's smallest normal magnitude, so that half's relative rounding
// error bound 2^-11 holds for all of them.
float hdr_at(int x, int y, int c) {
    const float v = std::ldexp(1.0f + 0.123f * float(x) + 0.0456f * float(c), y - 6);
    return (x + y + c) % 5 == 0 ? -v : v;
}

// ---------------------------------------------------------------------------------------------
// Hand-made files

void put_u32_be(std::string& s, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) s += char((v >> shift) & 0xff);
}
void put_u32_le(std::string& s, std::uint32_t v) {
    for (int shift = 0; shift < 32; shift += 8) s += char((v >> shift) & 0xff);
}
void put_u64_le(std::string& s, std::uint64_t v) {
    for (int shift = 0; shift < 64; shift += 8) s += char((v >> shift) & 0xff);
}
void put_float_le(std::string& s, float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    put_u32_le(s, bits);
}

// CRC-32 of ISO 3309 as PNG uses it (PNG specification, annex D).
std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t crc = 0xffffffffu;
    for (const char ch : bytes) {
        crc ^= std::uint8_t(ch);
        for (int k = 0; k < 8; ++k) crc = crc & 1 ? 0xedb88320u ^ (crc >> 1) : crc >> 1;
    }
    return crc ^ 0xffffffffu;
}

// A PNG whose rows (each a filter byte 0 then samples) go into one stored, uncompressed deflate
// block (RFC 1950, RFC 1951 section 3.2.4), so no zlib is needed.
std::string make_png(int w, int h, int bit_depth, int colour_type, const std::string& rows) {
    const auto chunk = [](const std::string& type, const std::string& data) {
        std::string c;
        put_u32_be(c, std::uint32_t(data.size()));
        c += type + data;
        put_u32_be(c, crc32(type + data));
        return c;
    };
    std::string ihdr;
    put_u32_be(ihdr, std::uint32_t(w));
    put_u32_be(ihdr, std::uint32_t(h));
    ihdr += {char(bit_depth), char(colour_type), 0, 0, 0};
    REQUIRE(rows.size() < 65536);
    std::string z = {0x78, 0x01, 0x01};
    const auto len = std::uint16_t(rows.size());
    z += {char(len & 0xff), char(len >> 8), char(~len & 0xff), char((~len >> 8) & 0xff)};
    z += rows;
    std::uint32_t a = 1, b = 0; // Adler-32
    for (const char ch : rows) {
        a = (a + std::uint8_t(ch)) % 65521;
        b = (b + a) % 65521;
    }
    put_u32_be(z, (b << 16) | a);
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) +
           chunk("IEND", "");
}

struct ExrChannel {
    std::string name;
    std::vector<float> values; // row by row over the data window
};

// An uncompressed scanline OpenEXR file with FLOAT channels, after "The OpenEXR File Layout"
// (openexr.com/en/latest/OpenEXRFileLayout.html). channels must be sorted by name.
std::string make_exr(int x0, int y0, int x1, int y1, const std::vector<ExrChannel>& channels) {
    const auto attribute = [](std::string& s, const std::string& name, const std::string& type,
                              const std::string& value) {
        s += name + '\0' + type + '\0';
        put_u32_le(s, std::uint32_t(value.size()));
        s += value;
    };
    const auto box = [](int a, int b, int c, int d) {
        std::string v;
        for (const int i : {a, b, c, d}) put_u32_le(v, std::uint32_t(i));
        return v;
    };
    std::string s;
    put_u32_le(s, 20000630); // magic
    put_u32_le(s, 2);        // version 2, single-part scanline
    std::string list;
    for (const ExrChannel& c : channels) {
        list += c.name + '\0';
        put_u32_le(list, 2);          // FLOAT
        list += std::string(4, '\0'); // pLinear, reserved
        put_u32_le(list, 1);
        put_u32_le(list, 1);
    }
    list += '\0';
    attribute(s, "channels", "chlist", list);
    attribute(s, "compression", "compression", std::string(1, '\0'));
    attribute(s, "dataWindow", "box2i", box(x0, y0, x1, y1));
    attribute(s, "displayWindow", "box2i", box(0, 0, 99, 99));
    attribute(s, "lineOrder", "lineOrder", std::string(1, '\0'));
    std::string one;
    put_float_le(one, 1.0f);
    attribute(s, "pixelAspectRatio", "float", one);
    attribute(s, "screenWindowCenter", "v2f", std::string(8, '\0'));
    attribute(s, "screenWindowWidth", "float", one);
    s += '\0';
    const int w = x1 - x0 + 1, h = y1 - y0 + 1;
    const std::size_t line_bytes = std::size_t(w) * channels.size() * 4;
    const std::size_t table_end = s.size() + std::size_t(h) * 8;
    for (int y = 0; y < h; ++y) put_u64_le(s, table_end + std::size_t(y) * (8 + line_bytes));
    for (int y = 0; y < h; ++y) {
        put_u32_le(s, std::uint32_t(y0 + y));
        put_u32_le(s, std::uint32_t(line_bytes));
        for (const ExrChannel& c : channels)
            for (int x = 0; x < w; ++x) put_float_le(s, c.values[std::size_t(y * w + x)]);
    }
    return s;
}

const Image::Channel* find_channel(const Image& image, const std::string& name) {
    for (const Image::Channel& c : image.channels)
        if (c.name == name) return &c;
    return nullptr;
}

} // namespace

// -------------------------------------------------------------------------------------------------
// Round trips

TEST_CASE("image_io: PNG round trip keeps every 8-bit code", "[image_io]") {
    for (const auto& [w, h] : {std::pair{1, 1}, {7, 5}, {8, 3}, {3, 8}}) {
        INFO(w << "x" << h);
        const std::string path =
            tmp("round_trip_" + std::to_string(w) + "x" + std::to_string(h) + ".png");
        pips::write_png(code_image(w, h), path);
        check_codes(pips::read_image(path), w, h);
        CHECK(leftovers(path).empty());
    }
}

TEST_CASE("image_io: PPM round trip keeps every 8-bit code", "[image_io]") {
    for (const auto& [w, h] : {std::pair{1, 1}, {7, 5}, {8, 3}, {3, 8}}) {
        INFO(w << "x" << h);
        const std::string path =
            tmp("round_trip_" + std::to_string(w) + "x" + std::to_string(h) + ".ppm");
        pips::write_ppm(code_image(w, h), path);
        check_codes(pips::read_image(path), w, h);
        // The bytes themselves: a P6 header, then the codes top row first.
        const std::string bytes = get(path);
        const std::string header = "P6\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
        REQUIRE(bytes.size() == header.size() + std::size_t(w) * h * 3);
        CHECK(bytes.substr(0, header.size()) == header);
        CHECK(std::uint8_t(bytes[header.size()]) == code_at(0, 0, 0));
        if (h > 1)
            CHECK(std::uint8_t(bytes[header.size() + 3 * std::size_t(w) + 1]) == code_at(0, 1, 1));
    }
}

TEST_CASE("image_io: EXR round trip within half precision, extra channels exact", "[image_io]") {
    for (const auto& [w, h] : {std::pair{1, 1}, {7, 5}, {3, 8}}) {
        INFO(w << "x" << h);
        Image image(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) image.pixel(x, y)[c] = hdr_at(x, y, c);
        // References only once both exist: add_channel may move the earlier ones.
        image.add_channel("depth");
        image.add_channel("normal.X");
        std::vector<float>& depth = image.channels[0].values;
        std::vector<float>& normal_x = image.channels[1].values;
        for (std::size_t i = 0; i < depth.size(); ++i) {
            depth[i] = 1000.0f / float(i + 3) + 0.1234567f; // not representable as half
            normal_x[i] = std::sin(float(i)) * 1e-7f;
        }
        const std::string path =
            tmp("round_trip_" + std::to_string(w) + "x" + std::to_string(h) + ".exr");
        pips::write_exr(image, path);
        const Image back = pips::read_image(path);
        REQUIRE(back.width == w);
        REQUIRE(back.height == h);
        int outside = 0;
        for (std::size_t i = 0; i < image.rgb.size(); ++i)
            if (!(std::abs(back.rgb[i] - image.rgb[i]) <= std::abs(image.rgb[i]) * 0x1p-11f))
                ++outside;
        CHECK(outside == 0);
        CHECK(back.pixel(0, 0)[0] == Approx(hdr_at(0, 0, 0)).epsilon(0x1p-11));
        CHECK(back.pixel(w - 1, h - 1)[1] == Approx(hdr_at(w - 1, h - 1, 1)).epsilon(0x1p-11));
        REQUIRE(back.channels.size() == 2);
        const Image::Channel* d = find_channel(back, "depth");
        const Image::Channel* n = find_channel(back, "normal.X");
        REQUIRE(d);
        REQUIRE(n);
        CHECK(d->values == image.channels[0].values);
        CHECK(n->values == image.channels[1].values);
        CHECK(leftovers(path).empty());
    }
}

TEST_CASE("image_io: top-left stays top-left in every format", "[image_io]") {
    Image image(4, 2);
    image.pixel(0, 0)[0] = 1.0f; // top-left red
    image.pixel(3, 1)[2] = 1.0f; // bottom-right blue
    image.pixel(3, 0)[1] = 1.0f; // top-right green
    for (const std::string ext : {".png", ".ppm", ".exr"}) {
        INFO(ext);
        const std::string path = tmp("orientation" + ext);
        pips::write_image(image, path);
        const Image back = pips::read_image(path);
        REQUIRE(back.width == 4);
        REQUIRE(back.height == 2);
        CHECK(back.rgb == image.rgb); // 0 and 1 are exact in all three formats
        CHECK(back.pixel(0, 0)[0] == 1.0f);
        CHECK(back.pixel(3, 1)[2] == 1.0f);
    }
}

TEST_CASE("image_io: write_image dispatches on the extension in any case", "[image_io]") {
    const Image image = code_image(3, 2);
    const std::string png = tmp("dispatch.PNG"), ppm = tmp("dispatch.Ppm"),
                      exr = tmp("dispatch.eXr");
    pips::write_image(image, png);
    pips::write_image(image, ppm);
    pips::write_image(image, exr);
    CHECK(get(png).substr(0, 4) == "\x89PNG");
    CHECK(get(ppm).substr(0, 3) == "P6\n");
    CHECK(get(exr).substr(0, 4) == "\x76\x2f\x31\x01");
}

TEST_CASE("image_io: the format comes from the bytes, not the name", "[image_io]") {
    const std::string ppm_named_png = tmp("really_a_ppm.png");
    const std::string png_named_ppm = tmp("really_a_png.ppm");
    pips::write_ppm(code_image(5, 3), tmp("magic.ppm"));
    pips::write_png(code_image(5, 3), tmp("magic.png"));
    fs::copy_file(tmp("magic.ppm"), ppm_named_png, fs::copy_options::overwrite_existing);
    fs::copy_file(tmp("magic.png"), png_named_ppm, fs::copy_options::overwrite_existing);
    check_codes(pips::read_image(ppm_named_png), 5, 3);
    check_codes(pips::read_image(png_named_ppm), 5, 3);
}

TEST_CASE("image_io: 8-bit encoding: linear is code/255, sRGB decodes the curve", "[image_io]") {
    const std::string path = tmp("encoding.png");
    pips::write_png(code_image(7, 5), path);
    const Image srgb = pips::read_image(path, Encoding::srgb);
    const Image linear = pips::read_image(path, Encoding::linear);
    REQUIRE(linear.width == 7);
    int linear_off = 0, srgb_off = 0;
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::uint8_t code = code_at(x, y, c);
                if (linear.pixel(x, y)[c] != float(code) / 255.0f) ++linear_off;
                if (srgb.pixel(x, y)[c] != pips::srgb8_to_linear(code)) ++srgb_off;
            }
    CHECK(linear_off == 0);
    CHECK(srgb_off == 0);
    // The default is sRGB.
    CHECK(pips::read_image(path).rgb == srgb.rgb);
}

TEST_CASE("image_io: 16-bit PNG and alpha", "[image_io]") {
    SECTION("16-bit RGB") {
        const std::uint16_t s[6] = {0xffff, 0x8000, 0x0001, 0x0000, 0x1234, 0xabcd};
        std::string rows(1, '\0');
        for (const std::uint16_t v : s) rows += {char(v >> 8), char(v & 0xff)};
        const std::string path = tmp("sixteen.png");
        put(path, make_png(2, 1, 16, 2, rows));
        const Image linear = pips::read_image(path, Encoding::linear);
        const Image srgb = pips::read_image(path, Encoding::srgb);
        REQUIRE(linear.width == 2);
        REQUIRE(linear.height == 1);
        for (int i = 0; i < 6; ++i) {
            INFO("sample " << i);
            CHECK(linear.rgb[std::size_t(i)] == float(s[i]) / 65535.0f);
            CHECK(srgb.rgb[std::size_t(i)] == pips::srgb_to_linear(float(s[i]) / 65535.0f));
        }
    }
    SECTION("8-bit RGBA: alpha dropped, colour not premultiplied") {
        const std::string path = tmp("alpha.png");
        put(path, make_png(1, 1, 8, 6, std::string("\0\xff\x80\x00\x00", 5)));
        const Image image = pips::read_image(path);
        REQUIRE(image.rgb.size() == 3);
        CHECK(image.rgb[0] == 1.0f);
        CHECK(image.rgb[1] == pips::srgb8_to_linear(0x80));
        CHECK(image.rgb[2] == 0.0f);
        CHECK(image.channels.empty());
    }
}

TEST_CASE("image_io: JPEG through stb_image", "[image_io]") {
    // Top half white, bottom half black, split on a block boundary: quality 100 keeps it within a
    // code or two.
    std::vector<unsigned char> pixels(16 * 16 * 3, 0);
    std::fill(pixels.begin(), pixels.begin() + 16 * 8 * 3, 255);
    const std::string path = tmp("halves.jpg");
    REQUIRE(stbi_write_jpg(path.c_str(), 16, 16, 3, pixels.data(), 100));
    const Image image = pips::read_image(path, Encoding::linear);
    REQUIRE(image.width == 16);
    REQUIRE(image.height == 16);
    CHECK(image.pixel(0, 0)[0] >= 253.0f / 255.0f);
    CHECK(image.pixel(15, 7)[2] >= 253.0f / 255.0f);
    CHECK(image.pixel(0, 8)[1] <= 2.0f / 255.0f);
    CHECK(image.pixel(15, 15)[0] <= 2.0f / 255.0f);
}

TEST_CASE("image_io: truncated JPEG", "[image_io]") {
    std::vector<unsigned char> noise(64 * 64 * 3);
    for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = std::uint8_t((i * 2654435761u) >> 13);
    const std::string path = tmp("truncated.jpg");
    const std::string prefix = path + ": cannot decode JPEG image: ";
    REQUIRE(stbi_write_jpg(path.c_str(), 64, 64, 3, noise.data(), 90));
    const std::string whole = get(path);
    SECTION("in the pixel data: stb_image's reason") {
        truncate_to_half(path);
        const std::string message = error_of([&] { pips::read_image(path); });
        CHECK_THAT(message, Catch::StartsWith(prefix));
        CHECK(message.size() > prefix.size());
    }
    SECTION("in the header") {
        put(path, whole.substr(0, 40));
        CHECK(error_of([&] { pips::read_image(path); }) == prefix + "corrupt or truncated header");
    }
}

TEST_CASE("image_io: hand-written PPM and PGM files", "[image_io]") {
    SECTION("P3 with comments") {
        const std::string path = tmp("plain.ppm");
        put(path,
            "P3\n# a comment\n2 2 # after height\n255\n255 0 0   0 255 0\n0 0 255 10 20 30\n");
        const Image image = pips::read_image(path, Encoding::linear);
        REQUIRE(image.width == 2);
        REQUIRE(image.height == 2);
        const std::vector<float> expected = {1, 0, 0, 0,           1,           0,
                                             0, 0, 1, 10 / 255.0f, 20 / 255.0f, 30 / 255.0f};
        CHECK(image.rgb == expected);
        CHECK(pips::read_image(path).pixel(1, 1)[0] == pips::srgb8_to_linear(10));
    }
    SECTION("P2, maxval 15, grey expanded to RGB") {
        const std::string path = tmp("plain.pgm");
        put(path, "P2 3 1 15\n0 7\t15");
        const Image image = pips::read_image(path, Encoding::linear);
        REQUIRE(image.width == 3);
        REQUIRE(image.height == 1);
        CHECK(image.rgb == std::vector<float>{0, 0, 0, 7 / 15.0f, 7 / 15.0f, 7 / 15.0f, 1, 1, 1});
        const Image srgb = pips::read_image(path);
        CHECK(srgb.rgb[3] == pips::srgb_to_linear(7 / 15.0f));
    }
    SECTION("P2 with maxval 1000") {
        const std::string path = tmp("plain_wide.pgm");
        put(path, "P2\n1 2\n1000\n1000\n250\n");
        const Image image = pips::read_image(path, Encoding::linear);
        REQUIRE(image.height == 2);
        CHECK(image.pixel(0, 0)[1] == 1.0f);
        CHECK(image.pixel(0, 1)[2] == 0.25f);
    }
    SECTION("P5") {
        const std::string path = tmp("raw.pgm");
        put(path, std::string("P5\n2 1\n255\n\x00\x80", 13));
        const Image image = pips::read_image(path);
        REQUIRE(image.width == 2);
        CHECK(image.rgb == std::vector<float>{0, 0, 0, pips::srgb8_to_linear(0x80),
                                              pips::srgb8_to_linear(0x80),
                                              pips::srgb8_to_linear(0x80)});
    }
    SECTION("P6 with maxval 65535: big-endian 16-bit samples") {
        const std::string path = tmp("raw16.ppm");
        put(path, std::string("P6\n1 2\n65535\n") +
                      std::string("\xff\xff\x80\x00\x00\x01\x00\x00\x12\x34\xab\xcd", 12));
        const Image image = pips::read_image(path, Encoding::linear);
        REQUIRE(image.width == 1);
        REQUIRE(image.height == 2);
        CHECK(image.rgb == std::vector<float>{1.0f, 0x8000 / 65535.0f, 1 / 65535.0f, 0.0f,
                                              0x1234 / 65535.0f, 0xabcd / 65535.0f});
        CHECK(pips::read_image(path).pixel(0, 1)[1] == pips::srgb_to_linear(0x1234 / 65535.0f));
    }
    SECTION("P6 with comments in the header and data after the image") {
        const std::string path = tmp("commented.ppm");
        put(path, std::string("P6 #c\n2#c\n 1 #c\n255\n\x01\x02\x03\x04\x05\x06\n", 27));
        const Image image = pips::read_image(path, Encoding::linear);
        REQUIRE(image.width == 2);
        CHECK(image.pixel(1, 0)[2] == 6 / 255.0f);
    }
}

TEST_CASE("image_io: hand-written EXR files", "[image_io]") {
    SECTION("data window away from the origin, extra channel") {
        // 3x2 data window at (10, 20) inside a 100x100 display window.
        const std::vector<float> r = {0.25f, 0.5f, 1, 2, 4, 8}, g = {1, 1, 1, 0, 0, 0},
                                 b = {0, 0.125f, 0, 0, 0, 16};
        const std::vector<float> z = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
        const std::string path = tmp("window.exr");
        put(path, make_exr(10, 20, 12, 21, {{"B", b}, {"G", g}, {"R", r}, {"Z", z}}));
        const Image image = pips::read_image(path);
        REQUIRE(image.width == 3);
        REQUIRE(image.height == 2);
        for (int i = 0; i < 6; ++i) {
            INFO("pixel " << i);
            CHECK(image.rgb[3 * std::size_t(i)] == r[std::size_t(i)]);
            CHECK(image.rgb[3 * std::size_t(i) + 1] == g[std::size_t(i)]);
            CHECK(image.rgb[3 * std::size_t(i) + 2] == b[std::size_t(i)]);
        }
        REQUIRE(image.channels.size() == 1);
        CHECK(image.channels[0].name == "Z");
        CHECK(image.channels[0].values == z); // read as float, not through half
    }
    SECTION("luminance only: grey RGB") {
        const std::string path = tmp("luminance.exr");
        put(path, make_exr(0, 0, 1, 0, {{"Y", {0.5f, 3.0f}}}));
        const Image image = pips::read_image(path);
        REQUIRE(image.width == 2);
        CHECK(image.rgb == std::vector<float>{0.5f, 0.5f, 0.5f, 3, 3, 3});
        CHECK(image.channels.empty());
    }
    SECTION("alpha dropped") {
        const std::string path = tmp("alpha.exr");
        put(path, make_exr(0, 0, 0, 0, {{"A", {0.5f}}, {"B", {3}}, {"G", {2}}, {"R", {1}}}));
        const Image image = pips::read_image(path);
        CHECK(image.rgb == std::vector<float>{1, 2, 3}); // not premultiplied or divided
        CHECK(image.channels.empty());
    }
    SECTION("no colour channel is an error") {
        const std::string path = tmp("depth_only.exr");
        put(path, make_exr(0, 0, 0, 0, {{"Z", {1}}}));
        CHECK_THAT(error_of([&] { pips::read_image(path); }), Catch::Contains(path));
    }
}

TEST_CASE("image_io: exrheader accepts a written EXR", "[image_io]") {
    Image image = code_image(7, 5);
    image.add_channel("depth");
    image.add_channel("normal.X");
    const std::string path = tmp("exrheader.exr"), out = tmp("exrheader.txt");
    pips::write_exr(image, path);
    // Required, not skipped: a missing tool would otherwise pass with nothing checked, and
    // scripts/setup installs it.
    {
        INFO("exrheader is not on PATH: install the Debian package openexr (scripts/setup does)");
        REQUIRE(std::system("command -v exrheader >/dev/null 2>&1") == 0);
    }
    REQUIRE(std::system(("exrheader '" + path + "' >'" + out + "' 2>&1").c_str()) == 0);
    const std::string text = get(out);
    CHECK_THAT(text, Catch::Contains("R, 16-bit floating-point"));
    CHECK_THAT(text, Catch::Contains("G, 16-bit floating-point"));
    CHECK_THAT(text, Catch::Contains("B, 16-bit floating-point"));
    CHECK_THAT(text, Catch::Contains("depth, 32-bit floating-point"));
    CHECK_THAT(text, Catch::Contains("normal.X, 32-bit floating-point"));
    CHECK_THAT(text, Catch::Contains("zip"));
}

// -------------------------------------------------------------------------------------------------
// Errors

TEST_CASE("image_io: reading errors name the file", "[image_io]") {
    SECTION("missing file") {
        const std::string path = tmp("does_not_exist.png");
        CHECK(error_of([&] { pips::read_image(path); }) ==
              "cannot open '" + path + "': No such file or directory");
    }
    SECTION("a text file named .png") {
        const std::string path = tmp("text.png");
        put(path, "this is not an image\n");
        CHECK(error_of([&] { pips::read_image(path); }) ==
              "'" + path + "' is not a PNG, JPEG, PPM or EXR image");
    }
    SECTION("an empty file") {
        const std::string path = tmp("empty.ppm");
        put(path, "");
        CHECK(error_of([&] { pips::read_image(path); }) ==
              "'" + path + "' is not a PNG, JPEG, PPM or EXR image");
    }
    SECTION("a directory") {
        const std::string path = tmp("a_directory.png");
        fs::create_directories(path);
        CHECK_THAT(error_of([&] { pips::read_image(path); }), Catch::Contains(path));
    }
    SECTION("PNG truncated to half its bytes") {
        const std::string path = tmp("truncated.png");
        Image image(64, 64); // noise, so that the file is not tiny
        for (std::size_t i = 0; i < image.rgb.size(); ++i)
            image.rgb[i] = std::abs(std::sin(float(i) * 12.9898f));
        pips::write_png(image, path);
        truncate_to_half(path);
        const std::string message = error_of([&] { pips::read_image(path); });
        CHECK_THAT(message, Catch::StartsWith(path + ": cannot decode PNG image: "));
        CHECK(message.size() > (path + ": cannot decode PNG image: ").size());
    }
    SECTION("PNG truncated in its header") {
        const std::string path = tmp("truncated_header.png");
        pips::write_png(code_image(4, 4), path);
        put(path, get(path).substr(0, 20));
        CHECK(error_of([&] { pips::read_image(path); }) ==
              path + ": cannot decode PNG image: corrupt or truncated header");
    }
    SECTION("EXR truncated to half its bytes") {
        const std::string path = tmp("truncated.exr");
        Image image(64, 64);
        for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = std::sin(float(i));
        pips::write_exr(image, path);
        truncate_to_half(path);
        CHECK_THAT(error_of([&] { pips::read_image(path); }),
                   Catch::StartsWith(path + ": cannot read EXR image: "));
    }
    SECTION("EXR magic number then garbage") {
        const std::string path = tmp("garbage.exr");
        put(path, std::string("\x76\x2f\x31\x01", 4) + std::string(200, 'x'));
        CHECK_THAT(error_of([&] { pips::read_image(path); }),
                   Catch::StartsWith(path + ": cannot read EXR image: "));
    }
}

TEST_CASE("image_io: PPM errors say what was expected", "[image_io]") {
    const auto message = [](const std::string& name, const std::string& bytes) {
        const std::string path = tmp(name);
        put(path, bytes);
        return error_of([&] { pips::read_image(path); });
    };
    const auto p = [](const std::string& name) { return tmp(name) + ": "; };
    CHECK(message("bad_maxval.ppm", "P6\n2 1\nx\n") ==
          p("bad_maxval.ppm") + "expected maxval after height, found 'x'");
    CHECK(message("bad_width.ppm", "P6\n-2 1\n255\n") ==
          p("bad_width.ppm") + "expected width after 'P6', found '-2'");
    CHECK(message("bad_height.pgm", "P5 2 # comment\n") ==
          p("bad_height.pgm") + "expected height after width, found end of file");
    CHECK(message("zero_width.ppm", "P6 0 1 255\n") ==
          p("zero_width.ppm") + "width 0 is out of range 1..2147483647");
    CHECK(message("maxval_0.ppm", "P6 1 1 0\n\0\0\0") ==
          p("maxval_0.ppm") + "maxval 0 is out of range 1..65535");
    CHECK(message("maxval_big.ppm", "P6 1 1 65536\n") ==
          p("maxval_big.ppm") + "maxval 65536 is out of range 1..65535");
    CHECK(message("truncated.ppm", "P6\n2 2\n255\n" + std::string(11, 'a')) ==
          p("truncated.ppm") + "pixel data truncated: expected 12 bytes, found 11");
    CHECK(message("truncated16.ppm", "P6\n1 1\n256\n" + std::string(5, 'a')) ==
          p("truncated16.ppm") + "pixel data truncated: expected 6 bytes, found 5");
    CHECK(message("no_raster.ppm", "P6\n1 1\n255") ==
          p("no_raster.ppm") + "pixel data truncated: expected 3 bytes, found 0");
    CHECK(message("raw_over_maxval.pgm", "P5 1 1 100\n\xc8") ==
          p("raw_over_maxval.pgm") + "sample 200 exceeds maxval 100");
    CHECK(message("plain_garbage.ppm", "P3 1 1 255\n1 2 3x\n") ==
          p("plain_garbage.ppm") + "expected sample value, found '3x'");
    CHECK(message("plain_trailing.ppm", "P3 1 1 255\n1 2 3 4\n") ==
          p("plain_trailing.ppm") + "unexpected '4' after the last sample");
    CHECK(message("plain_over_maxval.pgm", "P2 1 1 255\n256\n") ==
          p("plain_over_maxval.pgm") + "sample 256 exceeds maxval 255");
    CHECK(message("plain_truncated.ppm", "P3 2 1 255\n1 2 3\n") ==
          p("plain_truncated.ppm") + "pixel data truncated: expected 6 samples, found 3");
    // A header promising far more than the file holds fails without allocating it.
    CHECK(message("plain_huge.ppm", "P3 100000 100000 255\n1 2 3\n") ==
          p("plain_huge.ppm") + "pixel data truncated: expected 30000000000 samples, found 3");
    CHECK(message("raw_huge.ppm", "P6 100000 100000 255\n123") ==
          p("raw_huge.ppm") + "pixel data truncated: expected 30000000000 bytes, found 3");
}

TEST_CASE("image_io: writing errors name the file and leave nothing behind", "[image_io]") {
    const Image image = code_image(3, 2);
    SECTION("non-existent directory") {
        for (const std::string ext : {".png", ".ppm", ".exr"}) {
            const std::string path = tmp("no_such_dir/out" + ext);
            CHECK(error_of([&] { pips::write_image(image, path); }) ==
                  "cannot write '" + path + "': No such file or directory");
        }
    }
    SECTION("unknown extension") {
        const std::string path = tmp("out.bmp");
        const std::string message = error_of([&] { pips::write_image(image, path); });
        CHECK_THAT(message, Catch::Contains(path));
        CHECK_THAT(message, Catch::Contains(".exr") && Catch::Contains(".png") &&
                                Catch::Contains(".ppm") && Catch::Contains("'.bmp'"));
        CHECK_FALSE(fs::exists(path));
        CHECK_THAT(error_of([&] { pips::write_image(image, tmp("no_extension")); }),
                   Catch::Contains(tmp("no_extension")));
    }
    SECTION("empty image, an existing file keeps its contents") {
        for (const std::string ext : {".png", ".ppm", ".exr"}) {
            const std::string path = tmp("empty_image" + ext);
            put(path, "previous");
            for (const Image& empty : {Image(), Image(0, 4), Image(4, 0)}) {
                CHECK_THAT(error_of([&] { pips::write_image(empty, path); }),
                           Catch::Contains(path) && Catch::Contains("empty"));
            }
            CHECK(get(path) == "previous");
            CHECK(leftovers(path).empty());
        }
    }
    SECTION("bad extra channels") {
        const std::string path = tmp("bad_channels.exr");
        put(path, "previous");
        Image reserved = image;
        reserved.add_channel("A");
        CHECK_THAT(error_of([&] { pips::write_exr(reserved, path); }), Catch::Contains(path));
        Image duplicate = image;
        duplicate.add_channel("depth");
        duplicate.add_channel("depth");
        CHECK_THAT(error_of([&] { pips::write_exr(duplicate, path); }), Catch::Contains(path));
        Image short_channel = image;
        short_channel.add_channel("depth").pop_back();
        CHECK_THAT(error_of([&] { pips::write_exr(short_channel, path); }), Catch::Contains(path));
        CHECK(get(path) == "previous");
        CHECK(leftovers(path).empty());
    }
}

TEST_CASE("image_io: a successful write replaces an existing file", "[image_io]") {
    const std::string path = tmp("replace.ppm");
    put(path, std::string(10000, 'z'));
    pips::write_ppm(code_image(2, 2), path);
    CHECK(get(path).size() == std::string("P6\n2 2\n255\n").size() + 12);
    check_codes(pips::read_image(path), 2, 2);
    CHECK(leftovers(path).empty());
}
