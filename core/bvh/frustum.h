#pragma once
// The bounding frustum of a coherent packet (one octant of directions) and its test against the
// eight children of a wide node: one 8-wide test for all the packet's rays.

#include <cmath>
#include <cstdint>

#include "core/bvh/node_test.h"
#include "core/bvh/wide.h"
#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips::bvh {

/// The packet's rays lie in a frustum: per axis, their origins span [omin, omax] and their
/// reciprocal directions [rmin, rmax], so a child box's slab distances over all rays are bounded
/// by the near plane's offset from the farthest origin and the far plane's from the nearest,
/// times both extreme reciprocals. Rounding is monotone, so the bounds hold for the rounded
/// per-lane distances too: a child that some lane's own box test accepts always passes the
/// frustum test. Embree's coherent packet path traverses with a frustum too.
struct Frustum {
    using F = vfloat<kWide>;
    bool neg[3]; ///< per axis, whether the packet's directions are negative (its octant)
    F near_org[3], far_org[3], rmin[3], rmax[3];
    F tmin;

    /// The frustum of the active lanes, which share one octant (rdir = safe_rcp(rays.dir)).
    /// With shared_origin (camera packets) every active lane has the origin of the first one,
    /// which then needs no reductions.
    template <int K>
    [[gnu::always_inline]] Frustum(const RayK<K>& rays, const Vec3v<K>& rdir,
                                   const vbool<K>& active, bool shared_origin) {
        const int first = std::countr_zero(movemask(active));
        const Vec3 lead = lane(rays.dir, first), lead_org = lane(rays.org, first);
        const vfloat<K> pinf(kInf), ninf(-kInf);
        for (int k = 0; k < 3; ++k) {
            neg[k] = std::signbit(lead[k]); // rdir's sign, as the octant test groups the lanes
            const float omin =
                shared_origin ? lead_org[k] : reduce_min(select(active, rays.org[k], pinf));
            const float omax =
                shared_origin ? lead_org[k] : reduce_max(select(active, rays.org[k], ninf));
            near_org[k] = F(neg[k] ? omin : omax);
            far_org[k] = F(neg[k] ? omax : omin);
            rmin[k] = F(reduce_min(select(active, rdir[k], pinf)));
            rmax[k] = F(reduce_max(select(active, rdir[k], ninf)));
        }
        tmin = F(reduce_min(select(active, rays.tmin, pinf)));
    }

    /// Widened to hold the rays of o too, whose octant is this one's (traverse_group.h).
    void widen(const Frustum& o) {
        for (int k = 0; k < 3; ++k) {
            near_org[k] =
                neg[k] ? min(near_org[k], o.near_org[k]) : max(near_org[k], o.near_org[k]);
            far_org[k] = neg[k] ? max(far_org[k], o.far_org[k]) : min(far_org[k], o.far_org[k]);
            rmin[k] = min(rmin[k], o.rmin[k]);
            rmax[k] = max(rmax[k], o.rmax[k]);
        }
        tmin = min(tmin, o.tmin);
    }

    /// Bit i set where child i may be hit by some ray before far_bound; `near` gets the bound on
    /// the entry distances, by which the children are visited.
    [[gnu::always_inline]] std::uint32_t hit_children(const WideNode& n, float far_bound,
                                                      F& near) const {
        const float* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
        const float* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
        F t_near = tmin, t_far(far_bound);
        for (int k = 0; k < 3; ++k) {
            const F a = load<kWide>(neg[k] ? hi[k] : lo[k]) - near_org[k];
            const F b = load<kWide>(neg[k] ? lo[k] : hi[k]) - far_org[k];
            t_near = max(t_near, min(a * rmin[k], a * rmax[k]));
            t_far = min(t_far, max(b * rmin[k], b * rmax[k]));
        }
        near = t_near;
        return movemask(t_near <= t_far * F(kSlabRobust));
    }
};

} // namespace pips::bvh
