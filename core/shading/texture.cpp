#include "core/shading/texture.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.h"

namespace pips {

Texture::Texture(const Image& image, TextureKind kind)
    : width_(image.width), height_(image.height) {
    if (width_ <= 0 || height_ <= 0)
        throw Error("texture: empty image (" + std::to_string(width_) + " x " +
                    std::to_string(height_) + ")");
    const std::size_t n = image.pixel_count();
    if (n > std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw Error("texture: " + std::to_string(width_) + " x " + std::to_string(height_) +
                    " texels are more than 32-bit texel indices address");
    const int channels = kind == TextureKind::colour ? 3 : 1;
    planes_.assign(std::size_t(channels), std::vector<float>(n));
    for (int y = 0; y < height_; ++y) {
        // Plane row y is the picture's row height - 1 - y: t = 0 at the bottom.
        const float* src = image.pixel(0, height_ - 1 - y);
        const std::size_t row = std::size_t(y) * std::size_t(width_);
        for (int x = 0; x < width_; ++x)
            for (int c = 0; c < channels; ++c)
                planes_[std::size_t(c)][row + std::size_t(x)] =
                    src[std::size_t(x) * 3 + std::size_t(c)];
    }
}

} // namespace pips
