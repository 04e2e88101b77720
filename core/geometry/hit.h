#pragma once
// What traversal reports: the closest hit of each ray, scalar (Hit) or for a packet (HitK<K>).

#include <cstdint>

#include "simd/simd.h"

namespace pips {

/// The primitive kinds a BVH leaf can hold, one kind per leaf.
/// csg is a BVH leaf of CSG trees (core/geometry/csg.h); a hit on a tree reports the source the
/// hit leaf was given (csg::Leaf::source_kind/prim): the scene sets it to csg and an index into
/// World::csg_material.
enum class PrimKind : std::int32_t { triangle = 0, sphere = 1, cylinder = 2, box = 3, csg = 4 };

/// prim is the index of the primitive in its kind's input list (see Geometry); -1 for a miss.
/// t is the ray parameter (in units of the ray's direction as given, not normalised); for
/// triangles (u, v) are the barycentric weights of v1 and v2; ng is the unit geometric normal,
/// facing out of the primitive (for triangles: along (v1 - v0) x (v2 - v0)), not toward the ray.
template <int K>
struct HitK {
    vfloat<K> t;
    vfloat<K> u, v;
    vint<K> prim;
    vint<K> kind;
    Vec3v<K> ng;
};

using Hit = HitK<1>;

} // namespace pips
