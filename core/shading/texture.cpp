#include "core/shading/texture.h"

#include <algorithm>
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
    build_mips();
}

Texture::Texture(int width, int height, std::vector<std::vector<float>> planes)
    : width_(width), height_(height), planes_(std::move(planes)) {}

void Texture::build_mips() {
    const Texture* below = this;
    while (below->width_ > 1 || below->height_ > 1) {
        const int w = std::max(1, below->width_ / 2), h = std::max(1, below->height_ / 2);
        std::vector<std::vector<float>> planes(planes_.size(),
                                               std::vector<float>(std::size_t(w) * std::size_t(h)));
        for (std::size_t c = 0; c < planes_.size(); ++c) {
            const std::vector<float>& src = below->planes_[c];
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    // The texels of the level below this one covers: 2 x 2, or what an odd (or
                    // size 1) axis leaves.
                    const int x0 = 2 * x, y0 = 2 * y;
                    const int x1 = std::min(x0 + 1, below->width_ - 1);
                    const int y1 = std::min(y0 + 1, below->height_ - 1);
                    const auto at = [&](int xx, int yy) {
                        return src[std::size_t(yy) * std::size_t(below->width_) + std::size_t(xx)];
                    };
                    planes[c][std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                        0.25f * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
                }
        }
        mips_.push_back(std::shared_ptr<const Texture>(new Texture(w, h, std::move(planes))));
        below = mips_.back().get();
    }
}

} // namespace pips
