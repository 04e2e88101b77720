#pragma once
// Mirror reflection and Snell refraction of a direction at a surface.

#include <cmath>

#include "core/math/vec3.h"

namespace pips {

/// d mirrored about the plane with normal n (any lengths; the result has d's length when n is
/// a unit vector).
inline Vec3 reflect(const Vec3& d, const Vec3& n) {
    return d - n * (2.0f * dot(d, n));
}

/// Snell's law: the unit direction t of a unit direction d refracted at a surface whose unit
/// normal n faces against d (dot(d, n) <= 0), with eta = n_from / n_to (the index of the side d
/// comes from over that of the side it goes into). Returns false on total internal reflection
/// (eta sin(theta_i) > 1), when t is left unchanged.
inline bool refract(const Vec3& d, const Vec3& n, float eta, Vec3& t) {
    const float cos_i = -dot(n, d);
    const float k = 1.0f - eta * eta * (1.0f - cos_i * cos_i);
    if (k < 0.0f) return false;
    t = d * eta + n * (eta * cos_i - std::sqrt(k));
    return true;
}

} // namespace pips
