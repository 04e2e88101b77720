#include "core/shading/texture.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.h"

namespace pips {

Texture::Texture(const Image& image, TextureKind kind)
    : width_(image.width), height_(image.height), kind_(kind) {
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
    if (kind == TextureKind::bump) build_slope_spread();
}

Texture::Texture(int width, int height, std::vector<std::vector<float>> planes, TextureKind kind)
    : width_(width), height_(height), kind_(kind), planes_(std::move(planes)) {}

namespace {

/// One plane of w x h values halved to the next mip level's max(1, w / 2) x max(1, h / 2):
/// each value the mean of the 2 x 2 below it, or of what an odd (or size 1) axis leaves.
template <class T>
std::vector<T> halve(const std::vector<T>& src, int w, int h) {
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    std::vector<T> out(std::size_t(nw) * std::size_t(nh));
    const auto at = [&](int x, int y) {
        return src[std::size_t(y) * std::size_t(w) + std::size_t(x)];
    };
    for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x) {
            const int x0 = 2 * x, y0 = 2 * y;
            const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
            out[std::size_t(y) * std::size_t(nw) + std::size_t(x)] =
                T(0.25) * (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1));
        }
    return out;
}

} // namespace

void Texture::build_mips() {
    const Texture* below = this;
    while (below->width_ > 1 || below->height_ > 1) {
        const int w = std::max(1, below->width_ / 2), h = std::max(1, below->height_ / 2);
        std::vector<std::vector<float>> planes;
        for (const std::vector<float>& src : below->planes_)
            planes.push_back(halve(src, below->width_, below->height_));
        mips_.push_back(
            std::shared_ptr<const Texture>(new Texture(w, h, std::move(planes), kind_)));
        below = mips_.back().get();
    }
}

void Texture::build_slope_spread() {
    // Per cell of the level being built: the mean slope (s, t) and the mean of its products
    // (ss, st, tt), each halved as build_mips halves the heights; the spread is their
    // covariance.
    enum { ms, mt, mss, mst, mtt, moments };
    int w = width_, h = height_;
    std::vector<std::vector<double>> m(moments,
                                       std::vector<double>(std::size_t(w) * std::size_t(h)));
    const std::vector<float>& height = planes_[0];
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
            const std::size_t right = std::size_t(y) * std::size_t(w) + std::size_t((x + 1) % w);
            const std::size_t up = std::size_t((y + 1) % h) * std::size_t(w) + std::size_t(x);
            const double ds = double(w) * (double(height[right]) - double(height[i]));
            const double dt = double(h) * (double(height[up]) - double(height[i]));
            m[ms][i] = ds, m[mt][i] = dt, m[mss][i] = ds * ds, m[mst][i] = ds * dt,
            m[mtt][i] = dt * dt;
        }
    while (w > 1 || h > 1) {
        for (std::vector<double>& plane : m) plane = halve(plane, w, h);
        w = std::max(1, w / 2), h = std::max(1, h / 2);
        const std::size_t n = std::size_t(w) * std::size_t(h);
        std::vector<std::vector<float>> planes(3, std::vector<float>(n));
        for (std::size_t i = 0; i < n; ++i) {
            planes[0][i] = float(std::max(0.0, m[mss][i] - m[ms][i] * m[ms][i]));
            planes[1][i] = float(m[mst][i] - m[ms][i] * m[mt][i]);
            planes[2][i] = float(std::max(0.0, m[mtt][i] - m[mt][i] * m[mt][i]));
        }
        spread_.push_back(std::shared_ptr<const Texture>(
            new Texture(w, h, std::move(planes), TextureKind::colour)));
    }
}

} // namespace pips
