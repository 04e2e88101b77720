#pragma once
// The Embree 3 baseline of the trace and build benchmarks: the same triangles in an Embree scene
// and Embree's single-ray and 16-ray kernels over the same RayStreams, writing what pips writes.
// Compiled only where CMake found Embree (PIPS_HAVE_EMBREE); elsewhere this header is empty and
// the Embree benchmarks are not registered.

#if defined(PIPS_HAVE_EMBREE)

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "core/geometry/geometry.h"
#include "core/geometry/ray_stream.h"
#include "core/geometry/shapes.h"
#include "core/math/aabb.h"

namespace pips::bench {

/// The process's Embree device with its default configuration (all hardware threads for
/// builds), created on first use. Throws pips::Error if Embree cannot create one.
RTCDevice embree_device();

/// One line on the Embree version and the settings this baseline uses, for the benchmark context.
std::string embree_summary();

/// Tells Embree which of its packet paths to take: its frustum traversal for coherent packets
/// (RTC_INTERSECT_CONTEXT_FLAG_COHERENT), its hybrid packet/single-ray traversal otherwise.
enum class Coherence { coherent, incoherent };

/// One triangle geometry (RTC_GEOMETRY_TYPE_TRIANGLE) holding a copy of the triangles, vertex i
/// of triangle k at 3k + i of a float3 buffer indexed by a uint3 buffer, so Embree's primID is
/// the index into the input as pips' prim is. Scene and geometry build quality HIGH (which "for
/// certain geometry types enables a spatial split BVH", rtcSetSceneBuildQuality(3)); scene flags
/// none, so not RTC_SCENE_FLAG_ROBUST: Embree's fast,
/// not watertight, triangle test, which is Embree's default.
class EmbreeScene {
public:
    /// Creates, fills and commits the scene: what the build benchmark times. Throws pips::Error
    /// with Embree's error code if any step fails.
    explicit EmbreeScene(const std::vector<TriangleInput>& triangles);
    /// A whole scene: its triangles as above (geometry 0), and every other primitive (sphere,
    /// cylinder, box, CSG tree) as one primitive of an Embree user geometry (geometry 1) whose
    /// callbacks trace a pips Geometry of that primitive alone: pips' own shape and CSG code on
    /// both sides, so a comparison measures the BVHs and the triangle tests. User-geometry hits
    /// report the primitive's kind and its index in its kind's input list, as pips does for
    /// shapes (for a CSG tree: the tree's index, not the leaf's source).
    explicit EmbreeScene(const GeometryInput& input);
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;
    ~EmbreeScene();

    AABB bounds() const;

    // Rays first .. last - 1 of the stream (first and last multiples of 16; last at most the
    // padded size). Closest hits go to hits as pips stores them, except that ng is Embree's
    // unnormalised Ng (which points along (v1 - v0) x (v2 - v0), as pips' does): t is the hit
    // distance, or tmax for a miss, with prim -1. Any-hit results go to occluded as 0 or 1.
    // Where live is given, only rays with live[i] != 0 are traced (the others are left as they
    // are, and masked invalid in 16-ray packets).

    void intersect1(const RayStream& rays, std::size_t first, std::size_t last, HitStream& hits,
                    Coherence coherence, const std::uint8_t* live = nullptr) const;
    /// rtcIntersect16 per 16 consecutive rays; padding rays are masked invalid.
    void intersect16(const RayStream& rays, std::size_t first, std::size_t last, HitStream& hits,
                     Coherence coherence, const std::uint8_t* live = nullptr) const;
    void occluded1(const RayStream& rays, std::size_t first, std::size_t last,
                   std::vector<std::uint8_t>& occluded, Coherence coherence,
                   const std::uint8_t* live = nullptr) const;
    void occluded16(const RayStream& rays, std::size_t first, std::size_t last,
                    std::vector<std::uint8_t>& occluded, Coherence coherence,
                    const std::uint8_t* live = nullptr) const;

private:
    void add_triangles(const std::vector<TriangleInput>& triangles);
    void add_shapes(const GeometryInput& input);
    void commit();
    /// A hit's pips ids: triangles as given, user-geometry hits their shape's kind and index.
    void store_ids(HitStream& hits, std::size_t i, unsigned geom_id, unsigned prim_id) const;

    RTCScene scene_ = nullptr;
    /// The non-triangle primitives behind the user geometry, each a Geometry of its own.
    std::vector<Geometry> shapes_;
};

} // namespace pips::bench

#endif // PIPS_HAVE_EMBREE
