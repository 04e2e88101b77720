#pragma once
// The ray sets of the trace benchmarks: coherent camera rays, shadow rays from their hits to a
// point light, and incoherent rays, each a RayStream traced by every kernel alike.

#include <cstddef>
#include <cstdint>

#include "core/geometry/geometry.h"
#include "core/math/aabb.h"
#include "core/render/camera.h"

namespace pips::bench {

inline constexpr int kPrimaryWidth = 1024;
inline constexpr int kPrimaryHeight = 768;
/// 2^20 incoherent rays: about as many as the 786,432 primary rays, so each set takes a similar
/// time per pass, and far more than the caches hold.
inline constexpr std::size_t kIncoherentCount = std::size_t(1) << 20;
inline constexpr std::uint64_t kIncoherentSeed = 0x5eed'ca7d'2024ull;

/// One ray through the centre of every pixel of a width x height image (both multiples of 4),
/// ordered in 4x4 pixel blocks, row by row within a block and block rows top to bottom: every run
/// of 16 rays is one block and every run of 8 a 4x2 half, so packets are coherent at K = 8 and 16.
/// Directions are not normalised (camera_rays); tmin 0, tmax inf. Throws pips::Error for sizes
/// that are not positive multiples of 4.
RayStream primary_rays(const Camera& camera, int width, int height);

struct Pixel {
    int x, y;
};
/// The pixel primary ray i goes through, for an image width pixels wide.
Pixel primary_pixel(std::size_t i, int width);

/// One shadow ray per primary ray that hit (so hits.prim >= 0), in the primary rays' order: from
/// the hit point, interpolated from the triangle's vertices by its barycentrics and moved off the
/// surface by offset_ray_origin toward the side the primary ray came from, to the light; the
/// direction is light - origin and the interval (0, 1]: up to the light, which nothing covers.
/// hits are closest hits of primary on the triangles of input (prim indexes input.triangles).
RayStream shadow_rays(const RayStream& primary, const HitStream& hits, const GeometryInput& input,
                      const Vec3& light);

/// count rays with origins uniform in bounds and unit directions uniform on the sphere, from
/// SplitMix64 seeded with seed (Steele, Lea and Flood, "Fast Splittable Pseudorandom Number
/// Generators", OOPSLA 2014) and no std:: distribution, whose output the standard leaves to the
/// library: the same rays on every platform. tmin 0, tmax inf.
RayStream incoherent_rays(const AABB& bounds, std::size_t count, std::uint64_t seed);

} // namespace pips::bench
