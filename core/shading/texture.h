#pragma once
// Texture: an image as float planes (SoA), sampled bilinearly at (s, t) with repeat or clamp per
// axis, for one lane (K = 1, the oracle) or a K-lane packet through masked gathers. The model,
// the coordinate convention and the NaN rule are in docs/textures.md.

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/image/image.h"
#include "simd/simd.h"

namespace pips {

/// What a texture file holds, which decides how its 8- and 16-bit samples are decoded and how
/// many planes it keeps. EXR files are linear whatever the kind.
enum class TextureKind {
    colour, ///< diffuse, ambient, specular maps: sRGB-decoded, three planes R, G, B
    scalar, ///< transparency and shininess maps: read linear, one plane (the red channel)
    bump    ///< bump (height) maps: as scalar, and the spread of their slopes (slope_spread)
};

/// Inventor Texture2 wrapS / wrapT: what a coordinate outside [0,1] means.
enum class TextureWrap {
    repeat, ///< the texture tiles: only s - floor(s) counts (Inventor's default)
    clamp   ///< the coordinate is clamped to [0,1]: the edge texels extend outward
};

/// The wrap of each axis.
struct TextureWraps {
    TextureWrap s = TextureWrap::repeat;
    TextureWrap t = TextureWrap::repeat;
};

/// An image as one float plane per channel: three (R, G, B) for colour maps, one for scalar
/// maps. Plane rows run bottom to top, so texel (x, y) is plane[y * width + x] with y = 0 the
/// bottom row of the picture, where t = 0 is (as in Open Inventor).
class Texture {
public:
    /// The planes of image, whose rows are top row first as every pips::Image is. colour keeps
    /// R, G, B; scalar keeps R only. The image must already be decoded as kind wants (the
    /// TextureCache reads it so). Throws pips::Error for an empty image or one too large for
    /// 32-bit texel indices (width * height >= 2^31).
    Texture(const Image& image, TextureKind kind);

    int width() const { return width_; }
    int height() const { return height_; }
    /// 3 for colour, 1 for scalar.
    int channels() const { return int(planes_.size()); }
    TextureKind kind() const { return kind_; }
    /// Channel c's plane (c clamped to the last channel, so a scalar map reads as grey).
    const float* plane(int c) const {
        return planes_[std::size_t(c < channels() ? c : channels() - 1)].data();
    }
    /// Texel (x, y) of channel c, y counted from the bottom row.
    float texel(int c, int x, int y) const {
        return plane(c)[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
    }

    /// The mip pyramid: level 0 is this texture, each next level half the size on each axis
    /// (rounded down, at least 1), every texel the mean of the 2 x 2 texels below it (an odd last
    /// row or column is left out), down to 1 x 1. For filtered lookups (docs/textures.md,
    /// "Filtering").
    int levels() const { return 1 + int(mips_.size()); }
    const Texture& level(int l) const { return l <= 0 ? *this : *mips_[std::size_t(l - 1)]; }

    /// Bump maps: how much the height's slope varies inside each texel of mip level l (l >= 1;
    /// null at level 0, where a texel is one bilinear patch, and for other kinds). Three
    /// planes: the covariance (ss, st, tt) of (dh/ds, dh/dt), in the units of sample_gradient,
    /// over the level-0 cells the texel covers; each cell's slope is the forward difference to
    /// its right and upper neighbours (wrapping). Filtering a bump map averages its slopes; this
    /// is what the average loses (docs/textures.md, "Filtering bump maps").
    const Texture* slope_spread(int l) const {
        return l >= 1 && std::size_t(l - 1) < spread_.size() ? spread_[std::size_t(l - 1)].get()
                                                             : nullptr;
    }

    /// The mean of channel c over the texture: the last mip level's one texel (means of 2 x 2
    /// texels all the way up, so an odd row or column left out at some level does not count).
    float mean(int c) const { return level(levels() - 1).texel(c, 0, 0); }

private:
    Texture(int width, int height, std::vector<std::vector<float>> planes, TextureKind kind);
    void build_mips();
    void build_slope_spread();

    int width_ = 0;
    int height_ = 0;
    TextureKind kind_ = TextureKind::colour;
    std::vector<std::vector<float>> planes_;
    std::vector<std::shared_ptr<const Texture>> mips_;
    std::vector<std::shared_ptr<const Texture>> spread_;
};

/// A sampled colour: one RGB triple per lane.
template <int K>
struct TextureRgb {
    vfloat<K> r, g, b;
};

/// A scalar map's bilinear height and its partial derivatives with respect to s and t.
template <int K>
struct TextureGradient {
    vfloat<K> value, ds, dt;
};

namespace detail {

inline float texture_floor(float v) {
    return std::floor(v);
}
template <class A>
inline xsimd::batch<float, A> texture_floor(const xsimd::batch<float, A>& v) {
    return xsimd::floor(v);
}

/// One axis of a bilinear footprint: the two texel columns (or rows) i0, i1 in [0, n) and the
/// weight f in [0, 1) of i1.
template <int K>
struct TexelPair {
    vint<K> i0, i1;
    vfloat<K> f;
};

/// The texels either side of coordinate c on an axis of n texels, texel centres at
/// (i + 0.5) / n. NaN and +-inf coordinates are taken as 0. The indices are in range for every
/// input, however large, so the gathers never read outside the plane.
template <int K>
inline TexelPair<K> texel_pair(vfloat<K> c, int n, TextureWrap wrap) {
    using F = vfloat<K>;
    using I = vint<K>;
    c = select(is_finite(c), c, F(0.0f));
    if (wrap == TextureWrap::repeat) {
        // In [0, 1]: 1 itself where a tiny negative c rounds up, which wraps to 0 below. Every
        // float of magnitude 2^23 and above is an integer, so huge coordinates land on 0.
        c = c - texture_floor(c);
    } else {
        c = min(max(c, F(0.0f)), F(1.0f));
    }
    // The continuous texel coordinate, in [-0.5, n - 0.5] up to rounding.
    const F u = fma(c, F(float(n)), F(-0.5f));
    const F fl = texture_floor(u);
    const F f = u - fl;
    I i0 = to_int(fl);
    const I zero(0), last(n - 1), count(n);
    if (wrap == TextureWrap::repeat) {
        // i0 is in [-1, n - 1], or n where float rounding of a huge n takes n - 0.5 up to n.
        i0 = select(float_mask(i0 < zero), i0 + count, i0);
        i0 = select(float_mask(i0 > last), i0 - count, i0);
        I i1 = i0 + I(1);
        i1 = select(float_mask(i1 > last), i1 - count, i1);
        return {i0, i1, f};
    }
    // Clamp: the neighbour of the unclamped i0, both clamped (equal in the outer half texels).
    I i1 = i0 + I(1);
    i0 = select(float_mask(i0 < zero), zero, i0);
    i0 = select(float_mask(i0 > last), last, i0);
    i1 = select(float_mask(i1 > last), last, i1);
    return {i0, i1, f};
}

/// The four texels around (s, t) as plane indices, and the weights of the right and top ones.
template <int K>
struct Footprint {
    vint<K> i00, i10, i01, i11; // (x0, y0), (x1, y0), (x0, y1), (x1, y1)
    vfloat<K> fx, fy;
};

template <int K>
inline Footprint<K> footprint(const Texture& tex, vfloat<K> s, vfloat<K> t, TextureWraps wrap) {
    const TexelPair<K> x = texel_pair<K>(s, tex.width(), wrap.s);
    const TexelPair<K> y = texel_pair<K>(t, tex.height(), wrap.t);
    const vint<K> w(tex.width());
    const vint<K> row0 = y.i0 * w, row1 = y.i1 * w;
    return {row0 + x.i0, row0 + x.i1, row1 + x.i0, row1 + x.i1, x.f, y.f};
}

/// The four texels of a footprint in one plane; inactive lanes read nothing and hold 0.
template <int K>
struct Corners {
    vfloat<K> t00, t10, t01, t11;
};

template <int K>
inline Corners<K> corners(const float* plane, const Footprint<K>& fp, vbool<K> active) {
    return {gather(plane, fp.i00, active), gather(plane, fp.i10, active),
            gather(plane, fp.i01, active), gather(plane, fp.i11, active)};
}

template <int K>
inline vfloat<K> bilinear(const Corners<K>& c, const Footprint<K>& fp) {
    const vfloat<K> bottom = fma(fp.fx, c.t10 - c.t00, c.t00);
    const vfloat<K> top = fma(fp.fx, c.t11 - c.t01, c.t01);
    return fma(fp.fy, top - bottom, bottom);
}

} // namespace detail

/// The colour of tex at (s, t): each channel interpolated bilinearly between the four nearest
/// texel centres, wrapped per axis. A scalar map reads as grey. NaN and +-inf coordinates are
/// taken as 0. Inactive lanes read no memory and return 0.
template <int K>
inline TextureRgb<K> sample_rgb(const Texture& tex, vfloat<K> s, vfloat<K> t, TextureWraps wrap,
                                vbool<K> active = vbool<K>(true)) {
    const detail::Footprint<K> fp = detail::footprint<K>(tex, s, t, wrap);
    return {detail::bilinear<K>(detail::corners<K>(tex.plane(0), fp, active), fp),
            detail::bilinear<K>(detail::corners<K>(tex.plane(1), fp, active), fp),
            detail::bilinear<K>(detail::corners<K>(tex.plane(2), fp, active), fp)};
}

/// The first channel of tex (a scalar map's value, a colour map's red) at (s, t), as
/// sample_rgb.
template <int K>
inline vfloat<K> sample_scalar(const Texture& tex, vfloat<K> s, vfloat<K> t, TextureWraps wrap,
                               vbool<K> active = vbool<K>(true)) {
    const detail::Footprint<K> fp = detail::footprint<K>(tex, s, t, wrap);
    return detail::bilinear<K>(detail::corners<K>(tex.plane(0), fp, active), fp);
}

/// sample_scalar together with its exact partial derivatives d/ds and d/dt: the slopes of the
/// bilinear patch (s, t) falls in, scaled by width and height (one texel spans 1 / width in s).
/// On a texel-centre line, where the patch changes, the derivative is the one of the patch
/// above (toward larger s or t). Clamped axes outside [0,1] and in the half texel at each edge
/// are flat: derivative 0. Inactive lanes return 0 in all three.
template <int K>
inline TextureGradient<K> sample_gradient(const Texture& tex, vfloat<K> s, vfloat<K> t,
                                          TextureWraps wrap, vbool<K> active = vbool<K>(true)) {
    const detail::Footprint<K> fp = detail::footprint<K>(tex, s, t, wrap);
    const detail::Corners<K> c = detail::corners<K>(tex.plane(0), fp, active);
    const vfloat<K> slope_bottom = c.t10 - c.t00, slope_top = c.t11 - c.t01;
    const vfloat<K> bottom = fma(fp.fx, slope_bottom, c.t00);
    const vfloat<K> top = fma(fp.fx, slope_top, c.t01);
    const vfloat<K> value = fma(fp.fy, top - bottom, bottom);
    const vfloat<K> ds =
        vfloat<K>(float(tex.width())) * fma(fp.fy, slope_top - slope_bottom, slope_bottom);
    const vfloat<K> dt = vfloat<K>(float(tex.height())) * (top - bottom);
    return {value, ds, dt};
}

} // namespace pips
