#pragma once
// Spawned-ray origins that cannot re-hit the surface they leave.

#include <cmath>

#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips {

/// Moves the hit point p off its surface along the geometric normal n (pointing to the side the
/// new ray leaves by): by a fixed number of ulps of each coordinate, so the step scales with the
/// magnitude of p, and by a small absolute step near the origin where ulps vanish. Constants and
/// method from Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
/// Ray Tracing Gems (2019), ch. 6: |p| below 1/32 is moved by n / 65536, elsewhere each
/// component by 256 n ulps in integer space. No epsilon depends on the scene's scale.
template <int K>
inline Vec3v<K> offset_ray_origin(const Vec3v<K>& p, const Vec3v<K>& n) {
    constexpr float kOrigin = 1.0f / 32.0f;
    constexpr float kFloatScale = 1.0f / 65536.0f;
    constexpr float kIntScale = 256.0f;
    Vec3v<K> out;
    for (int i = 0; i < 3; ++i) {
        const vint<K> of_i = to_int(vfloat<K>(kIntScale) * n[i]);
        const vfloat<K> zero(0.0f);
        const vint<K> step = select(p[i] < zero, vint<K>(0) - of_i, of_i);
        const vfloat<K> p_i = int_as_float(float_as_int(p[i]) + step);
        out[i] =
            select(abs(p[i]) < vfloat<K>(kOrigin), fma(vfloat<K>(kFloatScale), n[i], p[i]), p_i);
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
    return offset_ray_origin<1>(ray.at(t) + n * error, n);
}

} // namespace pips
