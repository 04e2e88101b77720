#pragma once
// The input primitives of a Geometry, as Open Inventor defines them.

#include "core/math/affine.h"

namespace pips {

struct TriangleInput {
    Vec3 v0, v1, v2;
};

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
