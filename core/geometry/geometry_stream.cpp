// Geometry's whole-stream entry points: runs of kGroup packets traced together (intersect_group,
// occluded_group), the rays of packets that mix octants regrouped by octant first
// (core/geometry/octants.h).

#include "core/geometry/geometry.h"
#include "core/geometry/octants.h"

namespace pips {

namespace {

/// The packets of W rays at [first, last) of a stream (first a multiple of W), their lanes
/// before `last`, in runs of up to kGroup packets traced together, skipping the packets for
/// which skip(i) holds; trace(rays, active, n, at) traces one run whose packets start at at[].
template <class Skip, class Trace>
void in_groups(const RayStream& rays, std::size_t first, std::size_t last, Skip&& skip,
               Trace&& trace) {
    RayK<W> group[kGroup];
    vbool<W> active[kGroup];
    std::size_t at[kGroup];
    int n = 0;
    for (std::size_t i = first; i < std::min(last, rays.size()); i += W) {
        if (skip(i)) continue;
        group[n] = rays.packet<W>(i);
        active[n] = rays.active<W>(i) & first_lanes<W>(int(last - i));
        at[n++] = i;
        if (n == kGroup) trace(group, active, n, at), n = 0;
    }
    if (n) trace(group, active, n, at);
}

void hits_in_groups(const Geometry& g, const RayStream& rays, std::size_t first, std::size_t last,
                    HitStream& hits, bvh::TraversalStats* stats,
                    const std::vector<std::uint8_t>* skip) {
    in_groups(
        rays, first, last, [&](std::size_t i) { return skip && (*skip)[i / W]; },
        [&](const RayK<W>* group, const vbool<W>* active, int n, const std::size_t* at) {
            HitK<W> out[kGroup];
            g.intersect_group(group, active, n, out, stats);
            for (int p = 0; p < n; ++p) hits.store(at[p], out[p]);
        });
}

void occluded_in_groups(const Geometry& g, const RayStream& rays, std::size_t first,
                        std::size_t last, std::vector<std::uint8_t>& out,
                        bvh::TraversalStats* stats, const std::vector<std::uint8_t>* skip) {
    in_groups(
        rays, first, last, [&](std::size_t i) { return skip && (*skip)[i / W]; },
        [&](const RayK<W>* group, const vbool<W>* active, int n, const std::size_t* at) {
            vbool<W> occluded[kGroup];
            g.occluded_group(group, active, n, occluded, stats);
            for (int p = 0; p < n; ++p) {
                const std::uint32_t bits = movemask(occluded[p]);
                for (int l = 0; l < W; ++l) out[at[p] + std::size_t(l)] = (bits >> l) & 1u;
            }
        });
}

} // namespace

void Geometry::intersect(const RayStream& rays, HitStream& hits, bvh::TraversalStats* stats) const {
    hits.resize(rays.padded_size());
    thread_local OctantBins bins;
    thread_local HitStream binned;
    if (!bins.bin(rays)) return intersect(rays, 0, rays.size(), hits, stats);
    hits_in_groups(*this, rays, 0, rays.size(), hits, stats, &bins.mixed);
    binned.resize(bins.rays.padded_size());
    intersect(bins.rays, 0, bins.rays.size(), binned, stats);
    for (std::size_t j = 0; j < bins.source.size(); ++j) {
        const std::uint32_t i = bins.source[j];
        if (i == ~0u) continue;
        hits.t[i] = binned.t[j], hits.u[i] = binned.u[j], hits.v[i] = binned.v[j];
        hits.ngx[i] = binned.ngx[j], hits.ngy[i] = binned.ngy[j], hits.ngz[i] = binned.ngz[j];
        hits.prim[i] = binned.prim[j], hits.kind[i] = binned.kind[j];
    }
}

void Geometry::occluded(const RayStream& rays, std::vector<std::uint8_t>& out,
                        bvh::TraversalStats* stats) const {
    out.assign(rays.padded_size(), 0);
    thread_local OctantBins bins;
    thread_local std::vector<std::uint8_t> binned;
    if (!bins.bin(rays)) return occluded(rays, 0, rays.size(), out, stats);
    occluded_in_groups(*this, rays, 0, rays.size(), out, stats, &bins.mixed);
    binned.assign(bins.rays.padded_size(), 0);
    occluded(bins.rays, 0, bins.rays.size(), binned, stats);
    for (std::size_t j = 0; j < bins.source.size(); ++j)
        if (bins.source[j] != ~0u) out[bins.source[j]] = binned[j];
}

void Geometry::intersect(const RayStream& rays, std::size_t first, std::size_t last,
                         HitStream& hits, bvh::TraversalStats* stats) const {
    hits_in_groups(*this, rays, first, last, hits, stats, nullptr);
}

void Geometry::occluded(const RayStream& rays, std::size_t first, std::size_t last,
                        std::vector<std::uint8_t>& out, bvh::TraversalStats* stats) const {
    occluded_in_groups(*this, rays, first, last, out, stats, nullptr);
}

} // namespace pips
