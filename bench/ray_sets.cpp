#include "bench/ray_sets.h"

#include <string>

#include "core/error.h"
#include "core/math/offset.h"

namespace pips::bench {

namespace {

constexpr int kBlock = 4; ///< pixels per side of the blocks primary rays are ordered in

/// SplitMix64 (Steele, Lea and Flood 2014): a 64-bit state stepped by the golden gamma and mixed.
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1): the top 24 bits, which a float holds exactly.
    float uniform() { return float(next() >> 40) * 0x1.0p-24f; }

private:
    std::uint64_t state_;
};

} // namespace

RayStream primary_rays(const Camera& camera, int width, int height) {
    if (width < kBlock || height < kBlock || width % kBlock != 0 || height % kBlock != 0)
        throw Error("primary_rays: image size must be positive multiples of 4, got " +
                    std::to_string(width) + " x " + std::to_string(height));
    RayStream rays;
    const std::size_t n = std::size_t(width) * std::size_t(height);
    for (std::size_t i = 0; i < n; ++i) {
        const Pixel p = primary_pixel(i, width);
        rays.push(camera_rays<1>(camera, width, height, float(p.x) + 0.5f, float(p.y) + 0.5f));
    }
    return rays;
}

Pixel primary_pixel(std::size_t i, int width) {
    const std::size_t per_block = kBlock * kBlock;
    const std::size_t block = i / per_block, in_block = i % per_block;
    const std::size_t blocks_per_row = std::size_t(width / kBlock);
    return {int((block % blocks_per_row) * kBlock + in_block % kBlock),
            int((block / blocks_per_row) * kBlock + in_block / kBlock)};
}

RayStream shadow_rays(const RayStream& primary, const HitStream& hits, const GeometryInput& input,
                      const Vec3& light) {
    RayStream rays;
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (hits.prim[i] < 0) continue;
        const TriangleInput& tri = input.triangles[std::size_t(hits.prim[i])];
        const float u = hits.u[i], v = hits.v[i];
        // As shading will: each coordinate's error relative to that coordinate, the premise of
        // offset_ray_origin (docs/simd.md).
        const Vec3 p = tri.v0 * (1.0f - u - v) + tri.v1 * u + tri.v2 * v;
        Vec3 n{hits.ngx[i], hits.ngy[i], hits.ngz[i]};
        if (dot(n, primary.ray(i).dir) > 0.0f) n = -n; // toward the camera
        const Vec3 org = offset_ray_origin<1>(p, n);
        rays.push({org, light - org, 0.0f, 1.0f});
    }
    return rays;
}

RayStream incoherent_rays(const AABB& bounds, std::size_t count, std::uint64_t seed) {
    SplitMix64 rng(seed);
    const Vec3 extent = bounds.diagonal();
    RayStream rays;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 org{fma(extent.x, rng.uniform(), bounds.lo.x),
                       fma(extent.y, rng.uniform(), bounds.lo.y),
                       fma(extent.z, rng.uniform(), bounds.lo.z)};
        // A point uniform in the unit ball, by rejection from the cube, projected to the sphere:
        // only IEEE operations (no sin or cos, whose last bit differs between libraries).
        Vec3 d;
        float r2;
        do {
            d = {2.0f * rng.uniform() - 1.0f, 2.0f * rng.uniform() - 1.0f,
                 2.0f * rng.uniform() - 1.0f};
            r2 = dot(d, d);
        } while (r2 > 1.0f || r2 < 1e-6f);
        rays.push({org, d / sqrt(r2), 0.0f, kInf});
    }
    return rays;
}

} // namespace pips::bench
