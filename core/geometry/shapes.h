#pragma once
// The input primitives of a Geometry, as Open Inventor defines them.

#include "core/math/affine.h"
#include "core/math/triangle_input.h"
#include "core/math/vec3.h"

namespace pips {

/// The triangle's geometric normal along (v1 - v0) x (v2 - v0), not normalised, with the edges
/// in units of a power of two near their largest component: the same direction bit for bit as
/// the plain cross product for ordinary triangles, and neither inf (edges of 1e20, whose cross
/// product overflows) nor zero (edges of 1e-30, whose cross product underflows) for extreme ones.
inline Vec3 triangle_normal(const TriangleInput& t) {
    return cross_direction(t.v1 - t.v0, t.v2 - t.v0);
}

/// SoSphere: radius about the origin, placed by object_to_world.
struct SphereInput {
    Affine object_to_world;
    float radius = 1.0f;
};

/// SoCylinder: radius, height along y centred on the origin, side and both caps.
struct CylinderInput {
    Affine object_to_world;
    float radius = 1.0f;
    float height = 2.0f;
};

/// SoCube: width (x), height (y), depth (z) centred on the origin.
struct BoxInput {
    Affine object_to_world;
    Vec3 size{2, 2, 2};
};

} // namespace pips
