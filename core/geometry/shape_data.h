#pragma once
// What Geometry keeps of a sphere, cylinder or box for its leaf tests, and the span of K rays
// through one.

#include <cstdint>

#include "core/geometry/box.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/hit.h"
#include "core/geometry/shape_span.h"
#include "core/geometry/sphere.h"
#include "core/math/affine.h"

namespace pips {

/// A shape in its own frame: spheres at the origin, cylinders and boxes centred on it.
struct ShapeData {
    Affine world_to_object;
    float radius = 0, height = 0;
    Vec3 half_size{0, 0, 0};
};

/// The index of a shape kind's arrays: sphere 0, cylinder 1, box 2.
inline int shape_slot(PrimKind k) {
    return int(k) - 1;
}

/// The object-space span of shape s, of `kind`, for K rays.
template <int K>
ShapeSpan<K> shape_span(const ShapeData& s, PrimKind kind, const RayK<K>& ray) {
    RayK<K> o;
    o.org = transform_point<K>(s.world_to_object, ray.org);
    o.dir = transform_vector<K>(s.world_to_object, ray.dir);
    o.tmin = ray.tmin;
    o.tmax = ray.tmax;
    switch (kind) {
    case PrimKind::sphere:
        return intersect_sphere<K>(o, {0, 0, 0}, s.radius);
    case PrimKind::cylinder:
        return intersect_cylinder<K>(o, s.radius, s.height);
    default:
        return intersect_box<K>(o, s.half_size);
    }
}

} // namespace pips
