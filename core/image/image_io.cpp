#include "core/image/image_io.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <half.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "core/error.h"
#include "core/image/srgb.h"
#include "core/io/atomic_file.h"

namespace pips {

namespace {

using Bytes = std::vector<unsigned char>;

// ---------------------------------------------------------------------------------------------
// Files

Bytes read_file(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         &std::fclose);
    if (!file) throw Error("cannot open '" + path + "': " + std::strerror(errno));
    Bytes bytes;
    unsigned char buffer[1 << 16];
    for (;;) {
        const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
        bytes.insert(bytes.end(), buffer, buffer + n);
        if (n < sizeof buffer) break;
    }
    // fopen succeeds on a directory; the read then fails with EISDIR.
    if (std::ferror(file.get())) throw Error("cannot read '" + path + "': " + std::strerror(errno));
    return bytes;
}

// stdio instead of a stream so that the error names its cause (ENOSPC, EIO...).
void write_file(const std::string& temp_path, const void* data, std::size_t size,
                const std::string& path) {
    std::FILE* file = std::fopen(temp_path.c_str(), "wb");
    if (!file) throw Error("cannot write '" + path + "': " + std::strerror(errno));
    const bool written = std::fwrite(data, 1, size, file) == size;
    const int write_error = errno;
    const bool closed = std::fclose(file) == 0;
    if (!written) throw Error("cannot write '" + path + "': " + std::strerror(write_error));
    if (!closed) throw Error("cannot write '" + path + "': " + std::strerror(errno));
}

void check_writable(const Image& image, const std::string& path) {
    if (image.width <= 0 || image.height <= 0)
        throw Error("cannot write '" + path + "': the image is empty (" +
                    std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
    if (image.rgb.size() != image.pixel_count() * 3)
        throw Error("cannot write '" + path + "': the image has " +
                    std::to_string(image.rgb.size()) + " RGB values instead of " +
                    std::to_string(image.pixel_count() * 3));
}

std::vector<std::uint8_t> to_srgb8_bytes(const Image& image) {
    std::vector<std::uint8_t> bytes(image.rgb.size());
    std::transform(image.rgb.begin(), image.rgb.end(), bytes.begin(), to_srgb8);
    return bytes;
}

// ---------------------------------------------------------------------------------------------
// Samples

// Float for every code 0..maxval, so that decoding is a lookup and maxval 255 in sRGB gives
// exactly srgb8_to_linear.
std::vector<float> decode_table(int maxval, Encoding encoding) {
    std::vector<float> table(std::size_t(maxval) + 1);
    for (int i = 0; i <= maxval; ++i) {
        const float v = float(i) / float(maxval);
        if (encoding == Encoding::linear)
            table[std::size_t(i)] = v;
        else if (maxval == 255)
            table[std::size_t(i)] = srgb8_to_linear(std::uint8_t(i));
        else
            table[std::size_t(i)] = srgb_to_linear(v);
    }
    return table;
}

// ---------------------------------------------------------------------------------------------
// PNG and JPEG, through stb_image

Image read_stb(const std::string& path, const Bytes& bytes, bool png, Encoding encoding) {
    const std::string what = path + ": cannot decode " + (png ? "PNG" : "JPEG") + " image: ";
    if (bytes.size() > std::size_t(INT_MAX)) throw Error(what + "file too large for stb_image");
    const auto* data = bytes.data();
    const int size = int(bytes.size());
    int width = 0, height = 0, components = 0;
    // After a header it cannot parse, stb_image goes on to try every other format, so its failure
    // reason would then be about some other format's signature.
    if (!stbi_info_from_memory(data, size, &width, &height, &components))
        throw Error(what + "corrupt or truncated header");
    const auto fail = [&] {
        const char* reason = stbi_failure_reason();
        return Error(what + (reason ? reason : "unknown error"));
    };
    Image image;
    if (png && stbi_is_16_bit_from_memory(data, size)) {
        std::unique_ptr<stbi_us, void (*)(void*)> pixels(
            stbi_load_16_from_memory(data, size, &width, &height, &components, 3),
            &stbi_image_free);
        if (!pixels) throw fail();
        const std::vector<float> table = decode_table(65535, encoding);
        image = Image(width, height);
        for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = table[pixels.get()[i]];
    } else {
        std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
            stbi_load_from_memory(data, size, &width, &height, &components, 3), &stbi_image_free);
        if (!pixels) throw fail();
        const std::vector<float> table = decode_table(255, encoding);
        image = Image(width, height);
        for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = table[pixels.get()[i]];
    }
    return image;
}

// ---------------------------------------------------------------------------------------------
// PPM and PGM, after the Netpbm specifications (netpbm.sourceforge.net/doc/ppm.html, pgm.html)

// Netpbm's whitespace: the C locale's isspace, whatever the current locale.
bool is_space(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

class PnmReader {
public:
    PnmReader(const std::string& path, const Bytes& bytes) : path_(path), bytes_(bytes) {}

    Image read(Encoding encoding) {
        const char kind = char(bytes_[1]);
        pos_ = 2;
        const std::string magic = std::string("'P") + kind + "'";
        const int width = header_number("width", magic.c_str(), INT_MAX);
        const int height = header_number("height", "width", INT_MAX);
        const int maxval = header_number("maxval", "height", 65535);
        const bool plain = kind == '2' || kind == '3';
        const int channels = kind == '3' || kind == '6' ? 3 : 1;
        const std::uint64_t samples = std::uint64_t(width) * std::uint64_t(height) * channels;
        const std::vector<float> table = decode_table(maxval, encoding);
        return plain ? read_plain(width, height, channels, samples, maxval, table)
                     : read_raw(width, height, channels, samples, maxval, table);
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }

    static std::string quote(std::string_view token) {
        if (token.empty()) return "end of file";
        // Appending rather than "'" + std::string(...): GCC 12 warns falsely (-Wrestrict) on the
        // operator+ that inserts at the front.
        std::string quoted(1, '\'');
        quoted.append(token.substr(0, 20));
        quoted.append(token.size() > 20 ? "...'" : "'");
        return quoted;
    }

    // The next run of characters other than whitespace and comments ('#' to the end of the line);
    // empty at the end of the file.
    std::string_view token() {
        for (;;) {
            while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
            if (pos_ >= bytes_.size() || bytes_[pos_] != '#') break;
            while (pos_ < bytes_.size() && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && bytes_[pos_] != '#') ++pos_;
        return {reinterpret_cast<const char*>(bytes_.data()) + start, pos_ - start};
    }

    // Decimal digits only, saturating just above max so that huge numbers cannot overflow.
    static bool parse_number(std::string_view token, long max, long& value) {
        if (token.empty()) return false;
        value = 0;
        for (const char c : token) {
            if (c < '0' || c > '9') return false;
            value = std::min(value * 10 + (c - '0'), max + 1);
        }
        return true;
    }

    int header_number(const char* what, const char* after, long max) {
        const std::string_view t = token();
        long value = 0;
        if (!parse_number(t, max, value))
            fail(std::string("expected ") + what + " after " + after + ", found " + quote(t));
        if (value < 1 || value > max)
            fail(std::string(what) + " " + std::string(t.substr(0, 20)) + " is out of range 1.." +
                 std::to_string(max));
        return int(value);
    }

    [[noreturn]] void truncated(std::uint64_t expected, std::uint64_t found,
                                const char* unit) const {
        fail("pixel data truncated: expected " + std::to_string(expected) + " " + unit +
             ", found " + std::to_string(found));
    }

    static void store(Image& image, std::uint64_t i, int channels, float value) {
        if (channels == 3) {
            image.rgb[i] = value;
        } else {
            float* p = image.rgb.data() + i * 3;
            p[0] = p[1] = p[2] = value;
        }
    }

    Image read_raw(int width, int height, int channels, std::uint64_t samples, int maxval,
                   const std::vector<float>& table) {
        // Exactly one whitespace character separates maxval from the raster.
        if (pos_ >= bytes_.size()) truncated(samples * (maxval > 255 ? 2 : 1), 0, "bytes");
        if (!is_space(bytes_[pos_]))
            fail("expected a single whitespace character after maxval, found " +
                 quote(std::string_view(reinterpret_cast<const char*>(&bytes_[pos_]), 1)));
        ++pos_;
        const int sample_bytes = maxval > 255 ? 2 : 1;
        const std::uint64_t needed = samples * std::uint64_t(sample_bytes);
        const std::uint64_t available = bytes_.size() - pos_;
        if (available < needed) truncated(needed, available, "bytes");
        Image image(width, height);
        const unsigned char* p = bytes_.data() + pos_;
        for (std::uint64_t i = 0; i < samples; ++i) {
            // 16-bit samples are big-endian.
            const int v = sample_bytes == 2 ? (p[2 * i] << 8) | p[2 * i + 1] : p[i];
            if (v > maxval)
                fail("sample " + std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
            store(image, i, channels, table[std::size_t(v)]);
        }
        return image;
    }

    Image read_plain(int width, int height, int channels, std::uint64_t samples, int maxval,
                     const std::vector<float>& table) {
        // Every sample takes at least one byte: without this check a bogus header could make us
        // allocate far more than the file could ever fill.
        if (samples > bytes_.size() - pos_) {
            std::uint64_t found = 0;
            while (!token().empty()) ++found;
            truncated(samples, found, "samples");
        }
        Image image(width, height);
        for (std::uint64_t i = 0; i < samples; ++i) {
            const std::string_view t = token();
            if (t.empty()) truncated(samples, i, "samples");
            long v = 0;
            if (!parse_number(t, maxval, v)) fail("expected sample value, found " + quote(t));
            if (v > maxval)
                fail("sample " + std::string(t.substr(0, 20)) + " exceeds maxval " +
                     std::to_string(maxval));
            store(image, i, channels, table[std::size_t(v)]);
        }
        const std::string_view rest = token();
        if (!rest.empty()) fail("unexpected " + quote(rest) + " after the last sample");
        return image;
    }

    const std::string& path_;
    const Bytes& bytes_;
    std::size_t pos_ = 0;
};

// ---------------------------------------------------------------------------------------------
// OpenEXR

// Lets OpenEXR read the bytes already in memory: the file is opened once, and what is decoded is
// exactly what the format was detected from.
class MemoryIStream : public Imf::IStream {
public:
    MemoryIStream(const Bytes& bytes, const std::string& path)
        : Imf::IStream(path.c_str()), bytes_(bytes) {}

    bool read(char c[], int n) override {
        if (n < 0 || pos_ > bytes_.size() || bytes_.size() - pos_ < std::uint64_t(n))
            throw Iex::InputExc("early end of file");
        std::memcpy(c, bytes_.data() + pos_, std::size_t(n));
        pos_ += std::uint64_t(n);
        return pos_ < bytes_.size();
    }
    std::uint64_t tellg() override { return pos_; }
    void seekg(std::uint64_t pos) override { pos_ = pos; }

private:
    const Bytes& bytes_;
    std::uint64_t pos_ = 0;
};

// Collects the file in memory, so that the end of the file, written by OutputFile's destructor
// (which swallows errors), cannot fail unnoticed: the bytes reach disk through write_file.
class MemoryOStream : public Imf::OStream {
public:
    explicit MemoryOStream(const std::string& path) : Imf::OStream(path.c_str()) {}

    void write(const char c[], int n) override {
        if (bytes_.size() < pos_ + std::size_t(n)) bytes_.resize(pos_ + std::size_t(n));
        std::memcpy(bytes_.data() + pos_, c, std::size_t(n));
        pos_ += std::size_t(n);
    }
    std::uint64_t tellp() override { return pos_; }
    void seekp(std::uint64_t pos) override { pos_ = std::size_t(pos); }

    Bytes take() { return std::move(bytes_); }

private:
    Bytes bytes_;
    std::size_t pos_ = 0;
};

// The names Imf::RgbaInputFile reads as colour: never extra channels.
bool is_colour_channel(std::string_view name) {
    return name == "R" || name == "G" || name == "B" || name == "A" || name == "Y" ||
           name == "RY" || name == "BY";
}

// OpenEXR addresses a pixel (x, y) of the data window at base + x * xStride + y * yStride, so base
// is where pixel (0, 0) would be, possibly outside the buffer. Integer arithmetic, because a
// pointer out of its array's bounds is undefined.
template <class T>
T* exr_base(T* data, const Imath::Box2i& window, std::int64_t width) {
    const std::int64_t offset = std::int64_t(window.min.x) + std::int64_t(window.min.y) * width;
    return reinterpret_cast<T*>(reinterpret_cast<std::uintptr_t>(data) -
                                std::uintptr_t(offset * std::int64_t(sizeof(T))));
}

void read_extra_channels(const Bytes& bytes, const std::string& path, Image& image) {
    MemoryIStream stream(bytes, path);
    Imf::InputFile file(stream);
    const Imath::Box2i window = file.header().dataWindow();
    const Imf::ChannelList& list = file.header().channels();
    // All channels first: image.channels must not grow once slices point into it.
    for (auto it = list.begin(); it != list.end(); ++it) {
        if (is_colour_channel(it.name())) continue;
        if (it.channel().xSampling != 1 || it.channel().ySampling != 1) continue;
        image.add_channel(it.name());
    }
    if (image.channels.empty()) return;
    Imf::FrameBuffer frame_buffer;
    for (Image::Channel& channel : image.channels) {
        frame_buffer.insert(channel.name,
                            Imf::Slice(Imf::FLOAT,
                                       reinterpret_cast<char*>(
                                           exr_base(channel.values.data(), window, image.width)),
                                       sizeof(float), sizeof(float) * std::size_t(image.width)));
    }
    file.setFrameBuffer(frame_buffer);
    file.readPixels(window.min.y, window.max.y);
}

Image read_exr(const std::string& path, const Bytes& bytes) {
    try {
        MemoryIStream stream(bytes, path);
        Imf::RgbaInputFile file(stream);
        const Imath::Box2i window = file.dataWindow();
        const std::int64_t width = std::int64_t(window.max.x) - window.min.x + 1;
        const std::int64_t height = std::int64_t(window.max.y) - window.min.y + 1;
        if (width < 1 || height < 1 || width > INT_MAX || height > INT_MAX)
            throw Error(path + ": EXR data window is empty or too large");
        if (!(file.channels() & (Imf::WRITE_RGB | Imf::WRITE_Y)))
            throw Error(path + ": EXR image has none of the channels R, G, B and Y");
        std::vector<Imf::Rgba> pixels(std::size_t(width) * std::size_t(height));
        file.setFrameBuffer(exr_base(pixels.data(), window, width), 1, std::size_t(width));
        file.readPixels(window.min.y, window.max.y);
        Image image(static_cast<int>(width), static_cast<int>(height));
        for (std::size_t i = 0; i < pixels.size(); ++i) {
            image.rgb[3 * i] = float(pixels[i].r);
            image.rgb[3 * i + 1] = float(pixels[i].g);
            image.rgb[3 * i + 2] = float(pixels[i].b);
        }
        read_extra_channels(bytes, path, image);
        return image;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        // Iex::BaseExc derives from std::exception; so do bad_alloc and length_error from a
        // header announcing an absurd size.
        throw Error(path + ": cannot read EXR image: " + e.what());
    }
}

// ---------------------------------------------------------------------------------------------
// Format detection

enum class Format { png, jpeg, pnm, exr, unknown };

Format detect(const Bytes& b) {
    const auto starts_with = [&](std::initializer_list<unsigned char> magic) {
        return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
    };
    if (starts_with({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'})) return Format::png;
    if (starts_with({0xff, 0xd8, 0xff})) return Format::jpeg;
    if (starts_with({0x76, 0x2f, 0x31, 0x01})) return Format::exr;
    // P2, P3, P5, P6, then whitespace or a comment: PBM (P1, P4) and PAM (P7) are not read.
    if (b.size() >= 3 && b[0] == 'P' &&
        (b[1] == '2' || b[1] == '3' || b[1] == '5' || b[1] == '6') &&
        (is_space(b[2]) || b[2] == '#'))
        return Format::pnm;
    return Format::unknown;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Writers

void write_exr(const Image& image, const std::string& path) {
    check_writable(image, path);
    for (std::size_t i = 0; i < image.channels.size(); ++i) {
        const Image::Channel& channel = image.channels[i];
        const auto fail = [&](const std::string& what) {
            throw Error("cannot write '" + path + "': " + what);
        };
        if (channel.name.empty()) fail("an extra channel has an empty name");
        if (is_colour_channel(channel.name))
            fail("extra channel name '" + channel.name + "' is reserved for colour");
        for (std::size_t j = 0; j < i; ++j)
            if (image.channels[j].name == channel.name)
                fail("two extra channels are named '" + channel.name + "'");
        if (channel.values.size() != image.pixel_count())
            fail("extra channel '" + channel.name + "' has " +
                 std::to_string(channel.values.size()) + " values instead of " +
                 std::to_string(image.pixel_count()));
    }
    Bytes bytes;
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        std::vector<half> rgb(image.rgb.begin(), image.rgb.end());
        Imf::FrameBuffer frame_buffer;
        const std::size_t x_stride = 3 * sizeof(half);
        const std::size_t y_stride = x_stride * std::size_t(image.width);
        const char* names[] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) {
            header.channels().insert(names[c], Imf::Channel(Imf::HALF));
            frame_buffer.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(&rgb[c]),
                                                     x_stride, y_stride));
        }
        for (const Image::Channel& channel : image.channels) {
            header.channels().insert(channel.name, Imf::Channel(Imf::FLOAT));
            // OutputFile only reads through the slice; Slice just has no const variant.
            frame_buffer.insert(
                channel.name,
                Imf::Slice(Imf::FLOAT,
                           reinterpret_cast<char*>(const_cast<float*>(channel.values.data())),
                           sizeof(float), sizeof(float) * std::size_t(image.width)));
        }
        MemoryOStream stream(path);
        {
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(frame_buffer);
            file.writePixels(image.height);
        }
        bytes = stream.take();
    } catch (const std::exception& e) {
        throw Error("cannot write '" + path + "': " + e.what());
    }
    write_atomically(
        path, [&](const std::string& temp) { write_file(temp, bytes.data(), bytes.size(), path); });
}

void write_png(const Image& image, const std::string& path, Encoding encoding) {
    check_writable(image, path);
    // stb_image_write computes the filtered image size, (3 * width + 1) * height, in int.
    if ((3 * std::int64_t(image.width) + 1) * image.height > INT_MAX)
        throw Error("cannot write '" + path + "': " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " is too large for PNG");
    std::vector<std::uint8_t> pixels;
    if (encoding == Encoding::linear) {
        pixels.resize(image.rgb.size());
        std::transform(image.rgb.begin(), image.rgb.end(), pixels.begin(), [](float v) {
            if (!(v > 0.0f)) return std::uint8_t(0); // also catches NaN
            return v >= 1.0f ? std::uint8_t(255) : std::uint8_t(v * 255.0f + 0.5f);
        });
    } else {
        pixels = to_srgb8_bytes(image);
    }
    Bytes bytes;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<Bytes*>(context);
        const auto* p = static_cast<const unsigned char*>(data);
        out->insert(out->end(), p, p + size);
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, pixels.data(),
                                3 * image.width))
        throw Error("cannot write '" + path + "': PNG encoding failed");
    write_atomically(
        path, [&](const std::string& temp) { write_file(temp, bytes.data(), bytes.size(), path); });
}

void write_ppm(const Image& image, const std::string& path) {
    check_writable(image, path);
    const std::string header =
        "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
    Bytes bytes(header.begin(), header.end());
    const std::vector<std::uint8_t> pixels = to_srgb8_bytes(image);
    bytes.insert(bytes.end(), pixels.begin(), pixels.end());
    write_atomically(
        path, [&](const std::string& temp) { write_file(temp, bytes.data(), bytes.size(), path); });
}

void write_image(const Image& image, const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    for (char& c : extension)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    if (extension == ".exr") return write_exr(image, path);
    if (extension == ".png") return write_png(image, path);
    if (extension == ".ppm") return write_ppm(image, path);
    throw Error("cannot write '" + path + "': " +
                (extension.empty() ? std::string("no extension")
                                   : "unknown extension '" + extension + "'") +
                " (expected .exr, .png or .ppm)");
}

// ---------------------------------------------------------------------------------------------
// Reader

Image read_image(const std::string& path, Encoding encoding) {
    const Bytes bytes = read_file(path);
    switch (detect(bytes)) {
    case Format::png:
        return read_stb(path, bytes, true, encoding);
    case Format::jpeg:
        return read_stb(path, bytes, false, encoding);
    case Format::pnm:
        return PnmReader(path, bytes).read(encoding);
    case Format::exr:
        return read_exr(path, bytes);
    case Format::unknown:
        break;
    }
    throw Error("'" + path + "' is not a PNG, JPEG, PPM or EXR image");
}

std::uint64_t image_pixels(const std::string& path) {
    int w = 0, h = 0, components = 0;
    if (stbi_info(path.c_str(), &w, &h, &components) && w > 0 && h > 0)
        return std::uint64_t(w) * std::uint64_t(h);
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        return std::uint64_t(window.max.x - window.min.x + 1) *
               std::uint64_t(window.max.y - window.min.y + 1);
    } catch (...) {
        return 0; // not an EXR file either, or a broken one: read_image reports it
    }
}

} // namespace pips
