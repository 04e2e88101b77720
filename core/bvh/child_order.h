#pragma once
// The order in which the traversal kernels visit the hit children of a wide node: nearest entry
// first, the others on the stack farthest first, so that they pop nearest first.

#include <bit>
#include <cstdint>
#include <utility>

#include "core/bvh/wide.h"

namespace pips::bvh {

/// A child waiting on a traversal stack: a wide node (meta == 0) or a leaf (its first primitive
/// and meta = count | kind << 8, as WideNode keeps them), with the distance at which the ray
/// enters its box.
struct ChildEntry {
    std::uint32_t child, meta;
    float near;
};

/// Inserts x into stack[base, sp) so that the entries from base on stay farthest first.
template <class Entry>
[[gnu::always_inline]] inline void push_by_distance(Entry* stack, int base, int& sp,
                                                    const Entry& x) {
    int k = sp++;
    while (k > base && stack[k - 1].near < x.near) stack[k] = stack[k - 1], --k;
    stack[k] = x;
}

/// One ray's next step from node n, whose hit children are the bits (at least one) with entry
/// distances dist: the nearest becomes cur (the node in hand, kept in registers), the others go
/// on the stack. The common cases, one or two children hit, need no sorting.
[[gnu::always_inline]] inline void take_nearest(const WideNode& n, std::uint32_t bits,
                                                const float dist[kWide], ChildEntry& cur,
                                                ChildEntry* stack, int& sp) {
    int c = std::countr_zero(bits);
    bits &= bits - 1;
    cur = {n.child[c], n.meta[c], dist[c]};
    if (!bits) return; // one child hit: go straight on
    c = std::countr_zero(bits);
    bits &= bits - 1;
    ChildEntry other{n.child[c], n.meta[c], dist[c]};
    if (other.near < cur.near) std::swap(other, cur);
    if (!bits) { // two: the nearer next, the other on the stack
        stack[sp++] = other;
        return;
    }
    // More: push all but the nearest, farthest first.
    const int base = sp;
    stack[sp++] = other;
    do {
        c = std::countr_zero(bits);
        bits &= bits - 1;
        ChildEntry x{n.child[c], n.meta[c], dist[c]};
        if (x.near < cur.near) std::swap(x, cur);
        push_by_distance(stack, base, sp, x);
    } while (bits);
}

} // namespace pips::bvh
