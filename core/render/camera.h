#pragma once
// A pinhole camera with Inventor's PerspectiveCamera parameters, generating K rays at a time.

#include <cmath>

#include "core/math/ray.h"
#include "core/math/vec3.h"

namespace pips {

struct Camera {
    Vec3 position{0, 0, 1};
    Vec3 forward{0, 0, -1};         ///< unit view direction
    Vec3 right{1, 0, 0};            ///< unit, perpendicular to forward
    Vec3 up{0, 1, 0};               ///< unit, completes the right-handed frame
    float height_angle = 0.785398f; ///< vertical field of view in radians (Inventor's default)

    /// Looking from eye at target with `up_hint` as the rough up direction.
    static Camera look_at(const Vec3& eye, const Vec3& target, const Vec3& up_hint,
                          float height_angle) {
        Camera c;
        c.position = eye;
        // Scaled first: |target - eye|^2 overflows for a camera 1e20 or more from its target
        // and underflows for one 1e-20 or less from it (the same bits otherwise).
        c.forward = normalize_scaled<1>(target - eye);
        c.right = normalize(cross(c.forward, up_hint));
        c.up = cross(c.right, c.forward);
        c.height_angle = height_angle;
        return c;
    }
};

/// Rays through image positions (x, y) in pixels, (0, 0) the top-left corner of the image and
/// (width, height) the bottom-right; directions are not normalised (t is in units of the
/// distance to the image plane at 1).
template <int K>
inline RayK<K> camera_rays(const Camera& c, int width, int height, const vfloat<K>& x,
                           const vfloat<K>& y) {
    const float half_h = std::tan(0.5f * c.height_angle);
    const float half_w = half_h * float(width) / float(height);
    const vfloat<K> sx = (x * vfloat<K>(2.0f / float(width)) - vfloat<K>(1.0f)) * vfloat<K>(half_w);
    const vfloat<K> sy =
        (vfloat<K>(1.0f) - y * vfloat<K>(2.0f / float(height))) * vfloat<K>(half_h);
    RayK<K> r;
    r.org = Vec3v<K>(c.position);
    r.dir = Vec3v<K>(c.forward) + Vec3v<K>(c.right) * sx + Vec3v<K>(c.up) * sy;
    r.tmin = vfloat<K>(0.0f);
    r.tmax = vfloat<K>(kInf);
    return r;
}

} // namespace pips
