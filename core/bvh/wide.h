#pragma once
// The 8-wide tree single rays traverse: the binary tree collapsed so one ray tests eight child
// boxes with one set of SIMD instructions.

#include <cstdint>
#include <vector>

#include "core/bvh/node.h"

namespace pips::bvh {

inline constexpr int kWide = 8;

/// Child boxes in SoA; child[i] is a wide node index where meta[i] == 0, else a leaf: its first
/// primitive, with meta[i] = count | kind << 8 as in Node. Unused slots have the inverted box
/// lo = +inf, hi = -inf, which no finite ray enters when its near plane per axis is chosen by the
/// direction's sign, as the wide kernels do (a test of min and max slab distances would accept it).
struct alignas(64) WideNode {
    float lo_x[kWide], lo_y[kWide], lo_z[kWide];
    float hi_x[kWide], hi_y[kWide], hi_z[kWide];
    std::uint32_t child[kWide];
    std::uint32_t meta[kWide];
};
static_assert(sizeof(WideNode) == 256, "four cache lines");

/// Asks for the four cache lines of a node ahead of its test (incoherent rays wait on memory).
[[gnu::always_inline]] inline void prefetch_node(const WideNode* n) {
    const char* p = reinterpret_cast<const char*>(n);
    __builtin_prefetch(p), __builtin_prefetch(p + 64), __builtin_prefetch(p + 128),
        __builtin_prefetch(p + 192);
}

/// Collapses the binary tree top-down: each wide node takes its binary node's children and keeps
/// opening the inner child of largest surface area until it has eight (Wald, Benthin and
/// Boulos, "Getting Rid of Packets", IRT 2008, build their multi-branching BVHs this way).
/// Deterministic. The root of the result is wide node 0; an empty tree gives no nodes, and a
/// tree that is one leaf gives one wide node holding it.
std::vector<WideNode> collapse_wide(const std::vector<Node>& nodes);

} // namespace pips::bvh
