#pragma once
// Up to P coherent packets of K rays through the 8-wide tree together: one frustum for all of
// them, the pop loop of traverse_packet.h with a box test per packet.

#include <algorithm>
#include <bit>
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

/// Closest hits (or, kAny, any hits) of packets rays[0, n) (n <= P, each with some active lane,
/// all in one octant of directions) in the wide tree `nodes` (not empty). As traverse_packet,
/// but the inner nodes are tested with one frustum around all n packets, and the children
/// ordered once for them: a node's 8-wide test and the sort of its children are paid once per
/// P * K rays instead of once per K. Each popped entry is tested lane by lane for the packets
/// that reached its parent (a packet that misses a box misses everything inside it), and
/// dropped when none reaches it; only the packets that reach a leaf test its primitives.
///
/// leaf(p, first, count, kind, live, active, tmax) is traverse_packet's leaf test for packet
/// p. active[p] is in/out as there (any hits take the occluded lanes out). kCount adds the work
/// to *stats packet by packet, as traverse_packet counts it.
template <int K, int P, bool kAny, bool kCount, class LeafFn>
[[gnu::always_inline]] inline void
traverse_group(const WideNode* nodes, const RayK<K>* rays, vbool<K>* active, int n,
               const bool* shared_origin, LeafFn&& leaf, TraversalStats* stats) {
    static_assert(P >= 1 && P < 32);
    Vec3v<K> rdir[P];
    vfloat<K> tmax[P];
    const vfloat<K> ninf(-kInf);
    for (int p = 0; p < n; ++p) rdir[p] = safe_rcp<K>(rays[p].dir), tmax[p] = rays[p].tmax;
    // The group's frustum: around every packet's.
    Frustum frustum(rays[0], rdir[0], active[0], shared_origin[0]);
    for (int p = 1; p < n; ++p)
        frustum.widen(Frustum(rays[p], rdir[p], active[p], shared_origin[p]));
    // The packets with active lanes; each packet's bound of its closest hits so far, and the
    // group's (the largest).
    std::uint32_t running = (1u << n) - 1u;
    float far[P];
    for (int p = 0; p < n; ++p) far[p] = reduce_max(select(active[p], tmax[p], ninf));
    const auto bound = [&] {
        float b = -kInf;
        for (std::uint32_t bits = running; bits; bits &= bits - 1)
            b = std::max(b, far[std::countr_zero(bits)]);
        return b;
    };
    float far_bound = bound();
    struct Entry {
        std::uint32_t child, meta;
        float near;
        std::uint32_t box;     ///< the entry's box: its parent's wide index times 8 plus its slot
        std::uint32_t packets; ///< the packets that reached its parent
    };
    // Each visited level pushes at most seven children; trees are at most kMaxDepth deep.
    Entry stack[kMaxDepth * kWide];
    int sp = 0;
    Entry e{0, 0, -kInf, 0, running};
    vbool<K> live[P];
    for (;;) {
        if (e.near <= far_bound) {
            // The packets that reach the entry's box, each lane tested against its own closest
            // hit so far; the root (node 0, no parent box) is taken as it is.
            std::uint32_t reached = 0;
            if (e.child == 0 && e.meta == 0) {
                for (int p = 0; p < n; ++p) live[p] = active[p];
                reached = running;
            } else {
                const WideNode& parent = nodes[e.box >> 3];
                const int c = int(e.box & 7u);
                const float clo[3] = {parent.lo_x[c], parent.lo_y[c], parent.lo_z[c]};
                const float chi[3] = {parent.hi_x[c], parent.hi_y[c], parent.hi_z[c]};
                for (std::uint32_t bits = e.packets & running; bits; bits &= bits - 1) {
                    const int p = std::countr_zero(bits);
                    live[p] = active[p] &
                              box_hit<K>(clo, chi, rays[p].org, rdir[p], rays[p].tmin, tmax[p]);
                    if (any(live[p])) reached |= 1u << p;
                }
            }
            if (!reached) {
                // no packet reaches it: nor any of what lies inside
            } else if (e.meta != 0) {
                const int count = int(e.meta & 0xffu);
                bool shrank = false;
                for (std::uint32_t bits = reached; bits; bits &= bits - 1) {
                    const int p = std::countr_zero(bits);
                    if constexpr (kCount) {
                        stats->packet_steps += 1;
                        stats->active_lanes += std::uint64_t(pips::count(live[p]));
                        stats->prim_tests +=
                            std::uint64_t(count) * std::uint64_t(pips::count(live[p]));
                    }
                    if (leaf(p, e.child, count, (e.meta >> 8) & 0xffu, live[p], active[p],
                             tmax[p])) {
                        if constexpr (kAny) {
                            running &= ~(1u << p); // no lane of p left
                        } else {
                            far[p] = reduce_max(select(active[p], tmax[p], ninf));
                            shrank = true;
                        }
                    }
                }
                if constexpr (kAny) {
                    if (!running) return;
                } else if (shrank) {
                    far_bound = bound();
                }
            } else {
                const WideNode& node = nodes[e.child];
                if constexpr (kCount) {
                    for (std::uint32_t bits = reached; bits; bits &= bits - 1) {
                        const int p = std::countr_zero(bits);
                        stats->packet_steps += 1;
                        stats->node_visits += std::uint64_t(pips::count(active[p]));
                        stats->active_lanes += std::uint64_t(pips::count(active[p]));
                    }
                }
                vfloat<kWide> near;
                if (const std::uint32_t bits = frustum.hit_children(node, far_bound, near)) {
                    alignas(32) float dist[kWide];
                    store(dist, near);
                    const std::uint32_t boxes = e.child * 8u; // e is overwritten below
                    const auto make = [&](int c) {
                        return Entry{node.child[c], node.meta[c], dist[c], boxes + std::uint32_t(c),
                                     reached};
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
