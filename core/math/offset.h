#pragma once
// Spawned-ray origins that cannot re-hit the surface they leave.

#include <cmath>
#include <limits>

#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips {

/// The step near the origin of Wächter and Binder (below), for scenes of about unit size.
inline constexpr float kOffsetFloatScale = 1.0f / 65536.0f;

/// Moves the hit point p off its surface along the geometric normal n (pointing to the side the
/// new ray leaves by): by a fixed number of ulps of each coordinate, so the step scales with the
/// magnitude of p, and by a small absolute step near the origin where ulps vanish. Constants and
/// method from Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
/// Ray Tracing Gems (2019), ch. 6: |p| below 1/32 is moved by n / 65536, elsewhere each
/// component by 256 n ulps in integer space. No epsilon depends on the scene's scale.
/// `origin_step` replaces the n / 65536 near the origin (offset_hit_point makes it smaller for
/// scenes that are small themselves).
template <int K>
inline Vec3v<K> offset_ray_origin(const Vec3v<K>& p, const Vec3v<K>& n,
                                  const vfloat<K>& origin_step = vfloat<K>(kOffsetFloatScale)) {
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kIntScale = 256.0f;
    constexpr float kMaxStep = 65536.0f; // ulps: far below the int range and the float exponent
    Vec3v<K> out;
    for (int i = 0; i < 3; ++i) {
        const vfloat<K> zero(0.0f);
        // A NaN or infinite normal or point (a degenerate hit) moves nothing, instead of
        // converting a non-finite float to int or stepping a NaN's bits past INT_MAX, both
        // undefined. |256 n| <= 256 for a unit n: every normal that is meant passes.
        const vfloat<K> scaled = vfloat<K>(kIntScale) * n[i];
        const vbool<K> normal_ok = abs(scaled) <= vfloat<K>(kMaxStep);
        const vbool<K> point_ok = abs(p[i]) <= vfloat<K>(std::numeric_limits<float>::max());
        const vbool<K> steps = normal_ok & point_ok;
        const vint<K> of_i = to_int(select(steps, scaled, zero));
        const vint<K> step = select(p[i] < zero, vint<K>(0) - of_i, of_i);
        const vfloat<K> p_i = int_as_float(float_as_int(p[i]) + step);
        out[i] = select(abs(p[i]) < vfloat<K>(kOrigin), fma(origin_step, n[i], p[i]), p_i);
    }
    return out;
}

/// The hit point at parameter t of a ray moved off its surface along the unit normal n. The
/// point o + t d computed in float is off the true surface by rounding of the sum and of t,
/// which grows with |o| and |t d|, not with the point's own coordinates (a camera 16 units away
/// from a surface near the origin puts it 1e-6 off, more than the ulp steps of
/// offset_ray_origin). So the point is first moved along n by a bound on that error,
/// kPointError * (max|o| + t max|d|), about 30 ulps of the larger magnitude, then offset as
/// offset_ray_origin does. Wächter and Binder (op. cit.) assume a hit point recomputed from
/// barycentrics; this is the equivalent for the o + t d form the shaders use.
inline Vec3 offset_hit_point(const Ray& ray, float t, const Vec3& n) {
    constexpr float kPointError = 32.0f / 16777216.0f; // 32 units of 2^-24
    const auto big = [](const Vec3& v) {
        return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
    };
    const float error = kPointError * (big(ray.org) + std::fabs(t) * big(ray.dir));
    // The fixed step near the origin, 2^-16, assumes a scene of about unit size: in one 1e-30
    // across it would throw the point out of the scene (shadow rays then start beyond the
    // light). It is capped at 2^8 times the error bound, 2^-11 of the ray's magnitude, which
    // leaves it 2^-16 (and every bit the same) for every ray whose origin or length reaches
    // 1/32: one compare on the common path.
    const float origin_step = std::fmin(kOffsetFloatScale, 256.0f * error);
    return offset_ray_origin<1>(ray.at(t) + n * error, n, origin_step);
}

} // namespace pips
