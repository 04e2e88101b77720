#include "bench/trace_check.h"

#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace pips::bench {

const char* name_of(Kernel kernel) {
    switch (kernel) {
    case Kernel::pips1:
        return "pips1";
    case Kernel::pipsK:
        return "pipsK";
    case Kernel::embree1:
        return "embree1";
    case Kernel::embree16:
        return "embree16";
    }
    return "";
}

AABB triangle_bounds(const GeometryInput& input) {
    AABB b;
    for (const TriangleInput& t : input.triangles) b.extend(t.v0).extend(t.v1).extend(t.v2);
    return b;
}

bool bounds_match(const AABB& built, const AABB& input) {
    const float slack = 1e-5f * max_component(input.diagonal());
    for (int a = 0; a < 3; ++a)
        if (built.lo[a] > input.lo[a] || built.hi[a] < input.hi[a] ||
            built.lo[a] < input.lo[a] - slack || built.hi[a] > input.hi[a] + slack)
            return false;
    return true;
}

std::unique_ptr<Results> reference_results(const Geometry& geometry, const RayStream& rays,
                                           bool any, const std::uint8_t* live) {
    auto out = std::make_unique<Results>(rays.padded_size());
    // Each ray is independent, so the result does not depend on the split.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            if (live && !live[i]) continue;
            if (any)
                out->occluded[i] = geometry.occluded1(rays.ray(i));
            else
                out->hits.store(i, geometry.intersect1(rays.ray(i)));
        }
    });
    return out;
}

namespace {

bool hit_at(const Results& r, std::size_t i, bool any) {
    return any ? r.occluded[i] != 0 : r.hits.prim[i] >= 0;
}

} // namespace

Verdict compare(const Results& got, const Results& ref, std::size_t count, bool any,
                bool watertight, const std::uint8_t* live) {
    constexpr double kTolerance = 1e-4;
    Verdict v;
    double both = 0, sum_t = 0, ref_sum_t = 0, rays = 0;
    for (std::size_t i = 0; i < count; ++i) {
        if (live && !live[i]) continue;
        ++rays;
        const bool g = hit_at(got, i, any), r = hit_at(ref, i, any);
        v.hits += g, v.reference_hits += r, v.hit_mismatches += g != r;
        if (any || !g || !r) continue;
        ++both;
        sum_t += got.hits.t[i], ref_sum_t += ref.hits.t[i];
        v.prim_mismatches +=
            got.hits.prim[i] != ref.hits.prim[i] || got.hits.kind[i] != ref.hits.kind[i];
    }
    auto fail = [&](const std::string& what) {
        v.error = what + " (hits " + std::to_string(std::int64_t(v.hits)) + ", reference " +
                  std::to_string(std::int64_t(v.reference_hits)) + ")";
    };
    if (watertight) {
        if (v.hits != v.reference_hits)
            fail("hit count differs from the scalar reference");
        else if (v.hit_mismatches + v.prim_mismatches > kTolerance * rays)
            fail("more than 0.01% of the rays differ from the scalar reference");
    } else if (std::abs(v.hits - v.reference_hits) > kTolerance * v.reference_hits) {
        fail("hit count differs from the scalar reference by more than 0.01%");
    }
    if (v.error.empty() && std::abs(sum_t - ref_sum_t) > kTolerance * std::abs(ref_sum_t))
        fail("sum of hit distances differs from the scalar reference by more than 1e-4: " +
             std::to_string(sum_t) + " against " + std::to_string(ref_sum_t));
    return v;
}

} // namespace pips::bench
