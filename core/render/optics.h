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

/// Schlick's approximation of the Fresnel reflectance of an unpolarised ray meeting the boundary
/// between indices n_from and n_to at cos_i = cos(incidence) (Schlick, Computer Graphics Forum
/// 1994): R0 + (1 - R0) (1 - cos)^5 with R0 = ((n_from - n_to) / (n_from + n_to))^2; going into
/// the denser side the cosine is the incident one, coming out of it the transmitted one.
inline float schlick(float cos_i, float n_from, float n_to) {
    const float r = (n_from - n_to) / (n_from + n_to);
    const float r0 = r * r;
    float c = cos_i;
    if (n_from > n_to) {
        const float eta = n_from / n_to;
        const float sin2_t = eta * eta * (1.0f - cos_i * cos_i);
        if (sin2_t >= 1.0f) return 1.0f; // total internal reflection
        c = std::sqrt(1.0f - sin2_t);
    }
    const float m = 1.0f - c;
    return r0 + (1.0f - r0) * (m * m) * (m * m) * m;
}

} // namespace pips
