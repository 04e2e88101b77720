#pragma once
// A coherent packet of K rays through the 8-wide tree: the pop loop, with the leaf test passed in.

#include <cstdint>

#include "core/bvh/child_order.h"
#include "core/bvh/frustum.h"
#include "core/bvh/node.h"
#include "core/bvh/node_test.h"
#include "core/bvh/stats.h"
#include "core/bvh/wide.h"
#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips::bvh {

/// Closest hits (or, kAny, any hits) of the active rays, which share one octant, in the wide tree
/// `nodes` (not empty). Inner nodes are tested with the packet's frustum (frustum.h), eight
/// children at once, and visited by the frustum's entry distance. Each entry popped (a child the
/// frustum accepted) is tested lane by lane against its own box and the lanes' closest hits so
/// far: one that no lane reaches is dropped with everything below it, and only the lanes that
/// reach a leaf test its primitives. The frustum of a wide packet is much looser than its rays:
/// on the recorded rays of the card scenes a quarter (houseofcards camera) to two thirds (spread
/// camera) of the inner nodes the frustum accepted were reached by no lane. Testing at the pop,
/// once per entry visited, gained 1.02-1.10x on camera and up to 1.22x on shadow rays (AVX-512);
/// testing every accepted child when pushed had cost more than it saved (0.8x on the card pile's
/// camera rays). Closest hits visit children nearest first; any hits push
/// them in slot order, unsorted, as Embree's occlusion kernels do (the recorded shadow rays of
/// the card scenes, AVX-512: 1.02-1.07x the rays per second of the sorted order; nearest child
/// on top, unsorted below it, lost half of that). The child to visit next stays in hand rather
/// than going through the stack: 1.00-1.05x camera and 1.02-1.05x shadow rays per second on the
/// recorded rays, AVX-512 and the 8-wide build alike.
///
/// leaf(first, count, kind, live, active, tmax) tests a leaf's primitives for the `live` lanes.
/// Closest hit: it shrinks tmax per lane and returns whether some lane hit. Any hit: it takes
/// the occluded lanes out of `active` and returns true when none is left. kCount adds the work
/// to *stats (node and leaf visits are the packet steps, the lanes live at each the active lanes;
/// an entry no lane reaches is no step).
template <int K, bool kAny, bool kCount, class LeafFn>
[[gnu::always_inline]] inline void traverse_packet(const WideNode* nodes, const RayK<K>& rays,
                                                   vbool<K> active, bool shared_origin,
                                                   LeafFn&& leaf, TraversalStats* stats) {
    const Vec3v<K> rdir = safe_rcp<K>(rays.dir);
    vfloat<K> tmax = rays.tmax;
    const Frustum frustum(rays, rdir, active, shared_origin);
    const vfloat<K> ninf(-kInf);
    float far_bound = reduce_max(select(active, tmax, ninf));
    struct Entry {
        std::uint32_t child, meta;
        float near;
        std::uint32_t box; ///< a leaf's box: its parent's wide index times 8 plus its slot
    };
    // Each visited level pushes at most seven children; trees are at most kMaxDepth deep.
    Entry stack[kMaxDepth * kWide];
    int sp = 0;
    // The entry in hand: the root, then the child a node's test picks to visit next (it never
    // goes through the stack), else the top of the stack.
    Entry e{0, 0, -kInf, 0};
    for (;;) {
        if (e.near <= far_bound) {
            // The lanes whose own box test accepts the entry, tested when it is popped rather
            // than when it was pushed: with the closest hits found since, against a shorter
            // tmax, and not at all for an entry the frustum's far bound has culled by then. The
            // root (node 0, no parent box) is taken as it is.
            vbool<K> live = active;
            if (e.child != 0 || e.meta != 0) {
                const WideNode& parent = nodes[e.box >> 3];
                const int c = int(e.box & 7u);
                const float clo[3] = {parent.lo_x[c], parent.lo_y[c], parent.lo_z[c]};
                const float chi[3] = {parent.hi_x[c], parent.hi_y[c], parent.hi_z[c]};
                live = active & box_hit<K>(clo, chi, rays.org, rdir, rays.tmin, tmax);
            }
            if (none(live)) {
                // no lane reaches it: nor any of what lies inside
            } else if (e.meta != 0) {
                const int count = int(e.meta & 0xffu);
                if constexpr (kCount) {
                    stats->packet_steps += 1;
                    stats->active_lanes += std::uint64_t(pips::count(live));
                    stats->prim_tests += std::uint64_t(count) * std::uint64_t(pips::count(live));
                }
                if (leaf(e.child, count, (e.meta >> 8) & 0xffu, live, active, tmax)) {
                    // Any hit: no lane left. Closest hit: the bound tightens only after a hit.
                    if constexpr (kAny)
                        return;
                    else
                        far_bound = reduce_max(select(active, tmax, ninf));
                }
            } else {
                const WideNode& n = nodes[e.child];
                if constexpr (kCount) {
                    stats->packet_steps += 1;
                    stats->node_visits += std::uint64_t(pips::count(active));
                    stats->active_lanes += std::uint64_t(pips::count(active));
                }
                vfloat<kWide> near;
                if (const std::uint32_t bits = frustum.hit_children(n, far_bound, near)) {
                    alignas(32) float dist[kWide];
                    store(dist, near);
                    const std::uint32_t boxes = e.child * 8u; // e is overwritten below
                    const auto make = [&](int c) {
                        return Entry{n.child[c], n.meta[c], dist[c], boxes + std::uint32_t(c)};
                    };
                    take_children<kAny>(bits, e, stack, sp, make);
                    continue;
                }
            }
        }
        if (sp == 0) return;
        e = stack[--sp];
    }
}

} // namespace pips::bvh
