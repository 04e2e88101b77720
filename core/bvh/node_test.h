#pragma once
// The ray/box slab tests the traversal kernels run: one box against K rays, and one ray against
// the eight child boxes of a wide node.

#include <cmath>
#include <cstdint>

#include "core/bvh/wide.h"
#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips::bvh {

/// pbrt-v4's conservative slab factor 1 + 2 gamma(3): the box test rounds (lo - org) * rdir
/// twice, and tfar is widened by that bound so a ray never misses a box it touches.
inline constexpr float kSlabRobust = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
/// Directions smaller than this are replaced by it (keeping the sign) before 1 / d, so that
/// (lo - org) * rdir is never 0 * inf (a slab distance may overflow to inf, with the sign that
/// keeps the box test right). The smallest normal float, not 1e-30: shadow rays in a scene
/// 1e-30 across have components of 1e-31, which a larger floor bent enough to miss boxes.
inline constexpr float kMinDirection = 0x1p-126f;

/// 1 / d per component, with |d| raised to kMinDirection first; the sign is d's (-0 gives -inf).
template <int K>
Vec3v<K> safe_rcp(const Vec3v<K>& d) {
    Vec3v<K> r;
    for (int k = 0; k < 3; ++k) {
        const vbool<K> small = abs(d[k]) < vfloat<K>(kMinDirection);
        const vfloat<K> safe = select(small, copysign(vfloat<K>(kMinDirection), d[k]), d[k]);
        r[k] = vfloat<K>(1.0f) / safe;
    }
    return r;
}

/// The same for one ray, in scalar code.
inline Vec3 safe_rcp1(const Vec3& dir) {
    auto safe = [](float d) {
        return std::fabs(d) < kMinDirection ? std::copysign(kMinDirection, d) : d;
    };
    return {1.0f / safe(dir.x), 1.0f / safe(dir.y), 1.0f / safe(dir.z)};
}

/// The lanes whose ray meets the box [lo, hi] inside [tmin, tmax] (rdir from safe_rcp).
template <int K>
[[gnu::always_inline]] inline vbool<K> box_hit(const float lo[3], const float hi[3],
                                               const Vec3v<K>& org, const Vec3v<K>& rdir,
                                               const vfloat<K>& tmin, const vfloat<K>& tmax) {
    using F = vfloat<K>;
    const F t0x = (F(lo[0]) - org.x) * rdir.x, t1x = (F(hi[0]) - org.x) * rdir.x;
    const F t0y = (F(lo[1]) - org.y) * rdir.y, t1y = (F(hi[1]) - org.y) * rdir.y;
    const F t0z = (F(lo[2]) - org.z) * rdir.z, t1z = (F(hi[2]) - org.z) * rdir.z;
    const F near = max(max(min(t0x, t1x), min(t0y, t1y)), max(min(t0z, t1z), tmin));
    const F far = min(min(max(t0x, t1x), max(t0y, t1y)), min(max(t0z, t1z), tmax));
    return near <= far * F(kSlabRobust);
}

/// One ray set up for the test against a wide node's eight children: its origin and reciprocal
/// direction broadcast to eight lanes, and per axis the plane it meets first (lo for a positive
/// component), so no per-child min/max of the two slab distances is needed.
struct WideRay {
    using F = vfloat<kWide>;
    F ox, oy, oz, rx, ry, rz, tmin;
    /// Offsets (in floats) of each axis's near and far plane array in a WideNode, whose planes
    /// are lo_x, lo_y, lo_z, hi_x, hi_y, hi_z at 0, 8, ..., 40.
    int near_x, far_x, near_y, far_y, near_z, far_z;

    explicit WideRay(const Ray& ray) {
        const Vec3 rdir = safe_rcp1(ray.dir);
        ox = F(ray.org.x), oy = F(ray.org.y), oz = F(ray.org.z);
        rx = F(rdir.x), ry = F(rdir.y), rz = F(rdir.z);
        tmin = F(ray.tmin);
        constexpr int kLo = 0, kHi = 3 * kWide;
        // The sign is rdir's: a direction of -0 has a negative reciprocal (safe_rcp1).
        const bool nx = std::signbit(ray.dir.x), ny = std::signbit(ray.dir.y),
                   nz = std::signbit(ray.dir.z);
        near_x = nx ? kHi : kLo, far_x = nx ? kLo : kHi;
        near_y = (ny ? kHi : kLo) + kWide, far_y = (ny ? kLo : kHi) + kWide;
        near_z = (nz ? kHi : kLo) + 2 * kWide, far_z = (nz ? kLo : kHi) + 2 * kWide;
    }

    /// Bit i set where the ray meets child i inside [tmin, tmax]; `near` gets the entry
    /// distances (meaningful for those children).
    [[gnu::always_inline]] std::uint32_t hit_children(const WideNode& n, float tmax,
                                                      F& near) const {
        const float* planes = reinterpret_cast<const float*>(&n);
        near = max(
            max((load<kWide>(planes + near_x) - ox) * rx, (load<kWide>(planes + near_y) - oy) * ry),
            max((load<kWide>(planes + near_z) - oz) * rz, tmin));
        const F far = min(
            min((load<kWide>(planes + far_x) - ox) * rx, (load<kWide>(planes + far_y) - oy) * ry),
            min((load<kWide>(planes + far_z) - oz) * rz, F(tmax)));
        return movemask(near <= far * F(kSlabRobust));
    }
};

} // namespace pips::bvh
