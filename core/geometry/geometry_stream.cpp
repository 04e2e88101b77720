// Geometry's whole-stream entry points: packet by packet, the rays of packets that mix octants
// regrouped by octant (core/geometry/octants.h).

#include "core/geometry/geometry.h"
#include "core/geometry/octants.h"

namespace pips {

namespace {

/// The packet of W rays at i, its lanes before `last`, closest hits into hits.
void packet_hits(const Geometry& g, const RayStream& rays, std::size_t i, std::size_t last,
                 HitStream& hits, bvh::TraversalStats* stats) {
    hits.store(i, g.intersect<W>(rays.packet<W>(i),
                                 rays.active<W>(i) & first_lanes<W>(int(last - i)), stats));
}

/// The same for any hits, one byte per ray into out.
void packet_occluded(const Geometry& g, const RayStream& rays, std::size_t i, std::size_t last,
                     std::vector<std::uint8_t>& out, bvh::TraversalStats* stats) {
    const vbool<W> active = rays.active<W>(i) & first_lanes<W>(int(last - i));
    const std::uint32_t bits = movemask(g.occluded<W>(rays.packet<W>(i), active, stats));
    for (int l = 0; l < W; ++l) out[i + std::size_t(l)] = (bits >> l) & 1u;
}

} // namespace

void Geometry::intersect(const RayStream& rays, HitStream& hits, bvh::TraversalStats* stats) const {
    hits.resize(rays.padded_size());
    thread_local OctantBins bins;
    thread_local HitStream binned;
    if (!bins.bin(rays)) return intersect(rays, 0, rays.size(), hits, stats);
    for (std::size_t i = 0; i < rays.size(); i += W)
        if (!bins.mixed[i / W]) packet_hits(*this, rays, i, rays.size(), hits, stats);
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
    for (std::size_t i = 0; i < rays.size(); i += W)
        if (!bins.mixed[i / W]) packet_occluded(*this, rays, i, rays.size(), out, stats);
    binned.assign(bins.rays.padded_size(), 0);
    occluded(bins.rays, 0, bins.rays.size(), binned, stats);
    for (std::size_t j = 0; j < bins.source.size(); ++j)
        if (bins.source[j] != ~0u) out[bins.source[j]] = binned[j];
}

void Geometry::intersect(const RayStream& rays, std::size_t first, std::size_t last,
                         HitStream& hits, bvh::TraversalStats* stats) const {
    for (std::size_t i = first; i < std::min(last, rays.size()); i += W)
        packet_hits(*this, rays, i, last, hits, stats);
}

void Geometry::occluded(const RayStream& rays, std::size_t first, std::size_t last,
                        std::vector<std::uint8_t>& out, bvh::TraversalStats* stats) const {
    for (std::size_t i = first; i < std::min(last, rays.size()); i += W)
        packet_occluded(*this, rays, i, last, out, stats);
}

} // namespace pips
