#pragma once
// TriangleInput: a triangle as its three vertices, as scenes give it and the BVH builder's
// spatial splits clip it (core/bvh/ sees it here, not through core/geometry/).

#include "core/math/vec3.h"

namespace pips {

struct TriangleInput {
    Vec3 v0, v1, v2;
};

} // namespace pips
