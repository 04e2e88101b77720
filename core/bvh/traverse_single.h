#pragma once
// One ray through the 8-wide tree: the pop loop, with the leaf test passed in.

#include <cstdint>

#include "core/bvh/child_order.h"
#include "core/bvh/node.h"
#include "core/bvh/node_test.h"
#include "core/bvh/stats.h"
#include "core/bvh/wide.h"
#include "core/math/ray.h"
#include "simd/simd.h"

namespace pips::bvh {

/// Closest hit (or, kAny, any hit) of `ray` in the wide tree `nodes` (not empty). The ray tests
/// all children of a node at once, goes on to the nearest hit one and skips stacked entries that
/// start beyond the closest hit so far. leaf(first, count, kind) tests a leaf's primitives and
/// returns whether it hit one, shrinking ray.tmax to a closest hit (the ray is the caller's, read
/// again after every leaf). Returns whether anything was hit; kCount adds the work to *stats.
template <bool kAny, bool kCount, class LeafFn>
[[gnu::always_inline]] inline bool traverse_single(const WideNode* nodes, Ray& ray, LeafFn&& leaf,
                                                   TraversalStats* stats) {
    const WideRay wray(ray);
    // Each visited level pushes at most seven children, and trees are at most kMaxDepth deep.
    ChildEntry stack[kMaxDepth * kWide];
    int sp = 0;
    bool found = false;
    ChildEntry cur{0, 0, ray.tmin};
    for (;;) {
        if (cur.meta != 0) {
            const int count = int(cur.meta & 0xffu);
            if constexpr (kCount) stats->prim_tests += std::uint64_t(count);
            if (leaf(cur.child, count, (cur.meta >> 8) & 0xffu)) {
                if constexpr (kAny) return true;
                found = true;
            }
        } else {
            const WideNode& n = nodes[cur.child];
            if constexpr (kCount) stats->node_visits += 1;
            vfloat<kWide> near;
            if (const std::uint32_t bits = wray.hit_children(n, ray.tmax, near)) {
                alignas(32) float dist[kWide];
                store(dist, near);
                // Closest hits ask for the hit inner children's lines now, so that the misses
                // of the nodes they will visit overlap (incoherent rays on the card piles:
                // 1.07-1.10x; leaves' triangles prefetched too: no gain). Any hits often stop
                // before they get there: 0.90-0.95x with the prefetch, so they go without.
                if constexpr (!kAny) {
                    for (std::uint32_t b = bits; b; b &= b - 1) {
                        const int c = std::countr_zero(b);
                        if (n.meta[c] == 0) prefetch_node(nodes + n.child[c]);
                    }
                }
                take_nearest(bits, cur, stack, sp, [&](int c) {
                    return ChildEntry{n.child[c], n.meta[c], dist[c]};
                });
                continue;
            }
        }
        // Pop the next entry that may still be nearer than the closest hit.
        do {
            if (sp == 0) return found;
            cur = stack[--sp];
        } while (cur.near > ray.tmax);
    }
}

} // namespace pips::bvh
