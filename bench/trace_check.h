#pragma once
// What the trace benchmarks share: a kernel's results over a ray set, pips' scalar reference for
// them, and the comparison that decides whether a kernel may be timed.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/bvh/stats.h"
#include "core/geometry/geometry.h"
#include "core/math/aabb.h"

namespace pips::bench {

/// The kernels every trace benchmark times: pips' single-ray and packet kernels, Embree's 1- and
/// 16-ray ones.
enum class Kernel { pips1, pipsK, embree1, embree16 };
const char* name_of(Kernel kernel);
inline bool is_embree(Kernel kernel) {
    return kernel == Kernel::embree1 || kernel == Kernel::embree16;
}
/// The kernels this build can time: Embree's only where CMake found it (PIPS_HAVE_EMBREE).
#if defined(PIPS_HAVE_EMBREE)
inline constexpr Kernel kKernels[] = {Kernel::pips1, Kernel::pipsK, Kernel::embree1,
                                      Kernel::embree16};
#else
inline constexpr Kernel kKernels[] = {Kernel::pips1, Kernel::pipsK};
#endif

/// What a kernel writes: closest hits, or one occlusion byte per ray.
struct Results {
    HitStream hits;
    std::vector<std::uint8_t> occluded;

    explicit Results(std::size_t padded) : occluded(padded, 0) { hits.resize(padded); }
};

/// A kernel's results against the reference.
struct Verdict {
    std::string error; ///< empty when the kernel may be timed
    double hits = 0, reference_hits = 0;
    double hit_mismatches = 0;  ///< rays that one hits and the other misses (or occlusion differs)
    double prim_mismatches = 0; ///< rays both hit, on different primitives
    bvh::TraversalStats stats;  ///< of the checking pass (pips kernels)
};

/// The scalar reference (Geometry::intersect1, or occluded1 for any hit) over rays 0 .. size - 1
/// of the stream, in parallel; where live is given, only the rays with live[i] != 0.
std::unique_ptr<Results> reference_results(const Geometry& geometry, const RayStream& rays,
                                           bool any, const std::uint8_t* live = nullptr);

/// Compares got with ref over the first count rays (those with live[i] != 0 where live is
/// given). watertight kernels (pips') must find exactly the reference's hit count and differ on
/// at most 0.01% of the rays; others (Embree's) must come within 0.01% of the hit count. Both
/// must match the sum of hit distances over rays both hit to a relative 1e-4.
Verdict compare(const Results& got, const Results& ref, std::size_t count, bool any,
                bool watertight, const std::uint8_t* live = nullptr);

/// The bounds of the input's triangles.
AABB triangle_bounds(const GeometryInput& input);
/// Whether built holds the input's bounds and is no larger than them by more than 1e-5 of their
/// extent on any side (builders may round outward).
bool bounds_match(const AABB& built, const AABB& input);

} // namespace pips::bench
