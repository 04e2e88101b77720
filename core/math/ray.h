#pragma once
// RayK<K>: K rays in SoA with their valid intervals [tmin, tmax]; Ray is the single ray.

#include "simd/vec3v.h"

namespace pips {

template <int K>
struct RayK;

/// Lanes whose ray can be traced: finite origin, direction and tmin, a tmax that is not NaN,
/// and a non-zero direction. Kernels treat the others as misses.
template <int K>
vbool<K> finite_rays(const RayK<K>& r);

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

/// The K rays of a packet as single rays, each component stored once (lane() per ray would
/// store the whole packet again for every ray).
template <int K>
inline void split_rays(const RayK<K>& p, Ray out[K]) {
    alignas(64) float c[8][K];
    store(c[0], p.org.x), store(c[1], p.org.y), store(c[2], p.org.z);
    store(c[3], p.dir.x), store(c[4], p.dir.y), store(c[5], p.dir.z);
    store(c[6], p.tmin), store(c[7], p.tmax);
    for (int l = 0; l < K; ++l)
        out[l] = {{c[0][l], c[1][l], c[2][l]}, {c[3][l], c[4][l], c[5][l]}, c[6][l], c[7][l]};
}

template <int K>
vbool<K> finite_rays(const RayK<K>& r) {
    const vfloat<K> sum = r.org.x + r.org.y + r.org.z + r.dir.x + r.dir.y + r.dir.z + r.tmin;
    const vbool<K> nonzero = (abs(r.dir.x) > vfloat<K>(0.0f)) | (abs(r.dir.y) > vfloat<K>(0.0f)) |
                             (abs(r.dir.z) > vfloat<K>(0.0f));
    return is_finite(sum) & nonzero & !is_nan(r.tmax);
}

} // namespace pips
