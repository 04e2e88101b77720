#pragma once
// RayK<K>: K rays in SoA with their valid intervals [tmin, tmax]; Ray is the single ray.

#include "simd/vec3v.h"

namespace pips {

template <int K>
struct RayK {
    Vec3v<K> org;
    Vec3v<K> dir;
    vfloat<K> tmin;
    vfloat<K> tmax;

    Vec3v<K> at(const vfloat<K>& t) const {
        return {fma(dir.x, t, org.x), fma(dir.y, t, org.y), fma(dir.z, t, org.z)};
    }
};

using Ray = RayK<1>;

} // namespace pips
