#pragma once
// What a light sends toward a shading point: the shadow ray to test and the light's intensity
// along it.

#include <algorithm>
#include <cmath>

#include "core/math/ray.h"
#include "core/world.h"

namespace pips {

/// The shadow ray from origin toward the light: to its position over (0, 1] for point and spot
/// lights, along -direction to infinity for directional ones.
inline Ray shadow_ray(const Light& light, const Vec3& origin) {
    if (light.kind == Light::Kind::directional) return {origin, -light.direction, 0.0f, kInf};
    return {origin, light.position - origin, 0.0f, 1.0f};
}

/// Lambert plus Phong (exponent 128 x shininess, at least 1) of light `arriving` along the unit
/// direction l at a point with unit normal n seen from the unit direction view; shadows aside.
inline Vec3 phong(const Material& m, const Vec3& n, const Vec3& l, const Vec3& view,
                  const Vec3& arriving) {
    Vec3 seen = m.diffuse * arriving * dot(n, l);
    const float n_dot_h = dot(n, normalize(l + view));
    if (max_component(m.specular) > 0.0f && n_dot_h > 0.0f)
        seen += m.specular * arriving * std::pow(n_dot_h, std::max(1.0f, 128.0f * m.shininess));
    return seen;
}

/// The same for K lanes, one light direction each (the normal and view may differ too);
/// within a few ulp of the scalar phong (the packet pow is not std::pow), zero where the half
/// vector faces away from the normal as there.
template <int K>
requires(K > 1) inline Vec3v<K> phong(const Material& m, const Vec3v<K>& n, const Vec3v<K>& l,
                                      const Vec3v<K>& view, const Vec3& arriving) {
    Vec3v<K> seen = Vec3v<K>(m.diffuse * arriving) * dot(n, l);
    if (max_component(m.specular) <= 0.0f) return seen;
    const vfloat<K> n_dot_h = dot(n, normalize(l + view));
    const vbool<K> facing = n_dot_h > vfloat<K>(0.0f);
    if (none(facing)) return seen;
    // A positive base in every lane, so that pow sees no NaN; the facing mask drops the rest.
    const vfloat<K> lobe = pow(select(facing, n_dot_h, vfloat<K>(1.0f)),
                               vfloat<K>(std::max(1.0f, 128.0f * m.shininess)));
    return seen + Vec3v<K>(m.specular * arriving) * select(facing, lobe, vfloat<K>(0.0f));
}

/// The point of an area light at (s, t) in [0, 1]^2.
inline Vec3 area_point(const Light& light, float s, float t) {
    return light.position + light.edge_u * s + light.edge_v * t;
}

/// The intensity arriving along the unit direction `to_light` (from the point toward the
/// light): constant for point and directional lights; for a spot light zero beyond the cut-off
/// angle and inside it cos^(128 dropOffRate) of the angle from the axis, as OpenGL's spot
/// exponent (Inventor's SoSpotLight maps dropOffRate onto it).
inline Vec3 light_arriving(const Light& light, const Vec3& to_light) {
    if (light.kind != Light::Kind::spot) return light.intensity;
    const float c = -dot(to_light, light.direction);
    if (c < std::cos(light.cut_off_angle) || c <= 0.0f) return {0, 0, 0};
    return light.drop_off_rate > 0.0f ? light.intensity * std::pow(c, 128.0f * light.drop_off_rate)
                                      : light.intensity;
}

} // namespace pips
