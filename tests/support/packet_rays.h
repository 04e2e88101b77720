#pragma once
// Packets of test rays from per-lane arrays: origins o[axis][lane], directions d[axis][lane].

#include "core/math/ray.h"

namespace pips::test {

template <int K>
RayK<K> packet_rays(const float (&o)[3][16], const float (&d)[3][16]) {
    return {{load<K>(o[0]), load<K>(o[1]), load<K>(o[2])},
            {load<K>(d[0]), load<K>(d[1]), load<K>(d[2])},
            vfloat<K>(0.0f),
            vfloat<K>(kInf)};
}

/// Lane l of the same arrays as a single ray, [0, inf).
inline Ray lane_ray(const float (&o)[3][16], const float (&d)[3][16], int l) {
    return {{o[0][l], o[1][l], o[2][l]}, {d[0][l], d[1][l], d[2][l]}, 0.0f, kInf};
}

} // namespace pips::test
