#pragma once
// Vec3 (the scalar Vec3v<1> of simd/) and the scalar helpers geometry and shading need.

#include <cmath>

#include "simd/vec3v.h"

namespace pips {

/// Index of the largest component (0, 1 or 2); ties go to the lower index.
inline int max_dimension(const Vec3& v) {
    return v.x >= v.y ? (v.x >= v.z ? 0 : 2) : (v.y >= v.z ? 1 : 2);
}
inline float max_component(const Vec3& v) {
    return std::fmax(v.x, std::fmax(v.y, v.z));
}
inline float min_component(const Vec3& v) {
    return std::fmin(v.x, std::fmin(v.y, v.z));
}

/// Two unit vectors that make (t, b, n) a right-handed orthonormal basis for a unit n, without a
/// branch on a threshold: Duff et al., "Building an Orthonormal Basis, Revisited", JCGT 6(1) 2017.
inline void orthonormal_basis(const Vec3& n, Vec3& t, Vec3& b) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
    b = {c, sign + n.y * n.y * a, -n.y};
}

} // namespace pips
