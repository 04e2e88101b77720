#pragma once
// The four card suits as exact vector shapes (inside tests built from circles, lines and one
// curved rhombus), and the coverage masks they and the card fonts rasterise to.

#include <cmath>
#include <cstdint>
#include <vector>

namespace pips::scene {

enum class Suit : std::uint8_t { spades, hearts, diamonds, clubs };

/// Hearts and diamonds are printed red, spades and clubs black.
constexpr bool is_red(Suit s) {
    return s == Suit::hearts || s == Suit::diamonds;
}

/// How much of each pixel of a rectangle of the picture a shape covers, in [0, 1]: the picture's
/// pixel (x0 + i, y0 + j) has coverage alpha[j * width + i]. Pixel (x, y) spans [x, x + 1) x
/// [y, y + 1) in picture coordinates, y down.
struct CoverageMask {
    int x0 = 0, y0 = 0;
    int width = 0, height = 0;
    std::vector<float> alpha;

    float at(int i, int j) const {
        return alpha[std::size_t(j) * std::size_t(width) + std::size_t(i)];
    }
};

/// Whether the point (x, y) of the shape frame is inside suit s. The frame has y up and the
/// suit fills about [-1, 1] x [-0.95, 0.95], centred on the origin.
bool suit_contains(Suit s, float x, float y);

/// Rasterises a shape given by an inside test over the shape frame (y up) by n x n coverage
/// samples per pixel. The frame's origin sits at picture point (cx, cy) (y down), one frame
/// unit is `half_size` pixels, and the shape must lie within `extent` units of the origin on
/// each axis. rotated turns the shape by 180 degrees about its origin.
///
/// The sample positions are symmetric in each pixel, so with (cx, cy) on a 1/8-pixel grid
/// (snap_to_eighth) a shape rotated about a mirrored centre gives exactly the mirrored mask.
template <class Inside>
CoverageMask rasterise_shape(const Inside& inside, float cx, float cy, float half_size,
                             bool rotated, float extent = 1.0f, int n = 4) {
    CoverageMask m;
    const float reach = half_size * extent + 1.0f;
    m.x0 = int(std::floor(cx - reach));
    m.y0 = int(std::floor(cy - reach));
    m.width = int(std::ceil(cx + reach)) - m.x0;
    m.height = int(std::ceil(cy + reach)) - m.y0;
    m.alpha.assign(std::size_t(m.width) * std::size_t(m.height), 0.0f);
    const float inv = 1.0f / half_size;
    const float sign = rotated ? -1.0f : 1.0f;
    const float weight = 1.0f / float(n * n);
    std::vector<float> offsets(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) offsets[std::size_t(k)] = (float(k) + 0.5f) / float(n);
    for (int j = 0; j < m.height; ++j) {
        for (int i = 0; i < m.width; ++i) {
            int hits = 0;
            for (float oy : offsets) {
                // Picture offsets from the centre, exact for centres on the 1/8-pixel grid.
                const float fy = -(float(m.y0 + j) + oy - cy) * inv * sign;
                for (float ox : offsets) {
                    const float fx = (float(m.x0 + i) + ox - cx) * inv * sign;
                    hits += inside(fx, fy) ? 1 : 0;
                }
            }
            m.alpha[std::size_t(j) * std::size_t(m.width) + std::size_t(i)] = float(hits) * weight;
        }
    }
    return m;
}

/// Suit s at picture point (cx, cy), half_size pixels from the centre to the side of its box.
CoverageMask rasterise_suit(Suit s, float cx, float cy, float half_size, bool rotated);

/// v rounded to the nearest multiple of 1/8, so that sums and differences of such positions
/// and pixel sample offsets are exact in float.
inline float snap_to_eighth(float v) {
    return std::round(v * 8.0f) / 8.0f;
}

} // namespace pips::scene
