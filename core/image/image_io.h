#pragma once
// Reading and writing images: OpenEXR, PNG and binary PPM out; PNG, JPEG, PPM/PGM and OpenEXR in.

#include <cstdint>
#include <string>

#include "core/image/image.h"

namespace pips {

/// How 8- and 16-bit samples become linear floats on reading. EXR data is always linear.
enum class Encoding {
    srgb,  ///< decode the sRGB curve (what PNG, JPEG and PPM files almost always hold)
    linear ///< code / maximum code, for data such as normal maps or masks
};

// Every writer rejects an empty image (0 width or height) and goes through write_atomically, so a
// failure never leaves a partial file at path (an existing file there stays as it was). Failures
// are pips::Error naming path.

/// OpenEXR, ZIP-compressed scanlines: R, G, B as HALF, each extra channel as FLOAT under its own
/// name. Extra channel names must be non-empty, unique and none of R, G, B, A, Y, RY, BY (which
/// readers take for colour).
void write_exr(const Image& image, const std::string& path);

/// 8-bit RGB PNG, sRGB-encoded with to_srgb8 (clamped to [0,1]), or with `Encoding::linear` the
/// nearest code to value * 255 (for data such as height maps, which readers take as linear).
/// Extra channels are not stored.
void write_png(const Image& image, const std::string& path, Encoding encoding = Encoding::srgb);

/// Binary PPM (P6, maxval 255), sRGB-encoded with to_srgb8. Extra channels are not stored.
void write_ppm(const Image& image, const std::string& path);

/// write_exr, write_png or write_ppm chosen by the extension of path: .exr, .png or .ppm, in any
/// letter case.
void write_image(const Image& image, const std::string& path);

/// Reads a PNG (8 or 16 bits), JPEG, PPM/PGM (P6, P3, P5, P2; maxval up to 65535; grey expanded to
/// RGB) or OpenEXR file, recognised by its first bytes whatever its name. 8- and 16-bit samples are
/// decoded as encoding says; alpha is dropped (not composited).
///
/// EXR: the image is the data window (the display window is ignored); R, G, B, or Y for a
/// luminance-only file, are read through half precision (Imf::RgbaInputFile converts); every other
/// full-resolution channel comes back as an extra channel, as float, in the alphabetical order
/// OpenEXR keeps them in. PPM/PGM: comments are allowed wherever whitespace is; a binary file may
/// go on after the pixel block (Netpbm allows several images in a file; the first is read), but a
/// plain one may not.
///
/// Throws pips::Error naming path if the file cannot be read, is of none of these formats, or is
/// truncated or malformed; never returns a partial image.
Image read_image(const std::string& path, Encoding encoding = Encoding::srgb);

/// Width times height of the image in `path`, read from its header only (for memory estimates
/// before the image is decoded); 0 when the file is not a readable PNG, JPEG, PPM or EXR image
/// (read_image then says why).
std::uint64_t image_pixels(const std::string& path);

} // namespace pips
