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

/// The next step from a node whose hit children are the bits (at least one), make(c) being the
/// stack entry of slot c (an entry has a `near` distance): the nearest becomes cur (the entry in
/// hand, kept in registers), the others go on the stack farthest first, so that they pop nearest
/// first; of equal distances the earlier slot goes first. The common cases, one or two children
/// hit, need no sorting. The single-ray and packet kernels' closest hits both step so.
template <class Entry, class Make>
[[gnu::always_inline]] inline void take_nearest(std::uint32_t bits, Entry& cur, Entry* stack,
                                                int& sp, Make&& make) {
    cur = make(std::countr_zero(bits));
    bits &= bits - 1;
    if (!bits) return; // one child hit: go straight on
    Entry other = make(std::countr_zero(bits));
    bits &= bits - 1;
    if (other.near < cur.near) std::swap(other, cur);
    if (!bits) { // two: the nearer next, the other on the stack
        stack[sp++] = other;
        return;
    }
    // More: push all but the nearest, farthest first.
    const int base = sp;
    stack[sp++] = other;
    do {
        Entry x = make(std::countr_zero(bits));
        bits &= bits - 1;
        if (x.near < cur.near) std::swap(x, cur);
        push_by_distance(stack, base, sp, x);
    } while (bits);
}

/// take_nearest for any hits, which need no order (as Embree's occlusion kernels): the last hit
/// slot in hand, the others pushed in slot order.
template <class Entry, class Make>
[[gnu::always_inline]] inline void take_in_slot_order(std::uint32_t bits, Entry& cur, Entry* stack,
                                                      int& sp, Make&& make) {
    const int last = 31 - std::countl_zero(bits);
    for (bits &= ~(1u << last); bits; bits &= bits - 1) stack[sp++] = make(std::countr_zero(bits));
    cur = make(last);
}

/// The packet kernels' step into a node's hit children: nearest first for closest hits, in slot
/// order for any hits.
template <bool kAny, class Entry, class Make>
[[gnu::always_inline]] inline void take_children(std::uint32_t bits, Entry& cur, Entry* stack,
                                                 int& sp, Make&& make) {
    if constexpr (kAny)
        take_in_slot_order(bits, cur, stack, sp, make);
    else
        take_nearest(bits, cur, stack, sp, make);
}

} // namespace pips::bvh
