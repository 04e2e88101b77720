#pragma once
// The BVH node: a binary tree whose sibling pairs are adjacent, 32 bytes a node.

#include <cstdint>

#include "core/math/aabb.h"

namespace pips::bvh {

/// The deepest tree the traversal kernels take: their stacks are sized for it, and Geometry::build
/// brings every tree within it (core/bvh/depth_bound.h).
inline constexpr int kMaxDepth = 128;

/// An inner node's children are nodes[first] and nodes[first + 1]; `first` of a leaf is the
/// index of its first primitive in its kind's arrays. meta holds, for a leaf, the primitive count
/// (1..255) in bits 0-7 and the kind in bits 8-15 (a tag below 32 that the tree only keeps apart:
/// leaves hold one kind; the geometry gives it meaning, PrimKind); for an inner node 0 in bits 0-7
/// and the split axis in bits 16-17 (left child below, right above).
struct alignas(32) Node {
    float lo[3];
    std::uint32_t first;
    float hi[3];
    std::uint32_t meta;

    bool is_leaf() const { return (meta & 0xffu) != 0; }
    int count() const { return int(meta & 0xffu); }
    std::uint32_t kind() const { return (meta >> 8) & 0xffu; }
    int axis() const { return int((meta >> 16) & 3u); }
    AABB bounds() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }

    static Node leaf(const AABB& b, std::uint32_t first, int count, std::uint32_t kind) {
        return {{b.lo.x, b.lo.y, b.lo.z},
                first,
                {b.hi.x, b.hi.y, b.hi.z},
                std::uint32_t(count) | (kind << 8)};
    }
    static Node inner(const AABB& b, std::uint32_t first_child, int axis) {
        return {{b.lo.x, b.lo.y, b.lo.z},
                first_child,
                {b.hi.x, b.hi.y, b.hi.z},
                std::uint32_t(axis) << 16};
    }
};
static_assert(sizeof(Node) == 32, "two nodes per 64-byte cache line");

} // namespace pips::bvh
