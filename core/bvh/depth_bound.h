#pragma once
// The guard that keeps a tree within the traversal stacks' depth (kMaxDepth).

#include "core/bvh/build.h"

namespace pips::bvh {

/// Makes tree at most max_depth nodes deep (the root alone: 1), and sets tree.depth to its depth.
/// A tree within the bound is left as it is. Otherwise every node whose subtree still fits below
/// its depth is kept, and the topmost subtrees that would reach deeper are replaced by balanced
/// trees over their leaves, in their order (a balanced tree over L leaves is 1 + ceil(log2 L)
/// deep, at most 33): the leaves, and so tree.order, are unchanged. The nodes must be laid out as
/// build_tree lays them out: children after their parent, siblings adjacent. max_depth is at
/// least 34, so the root can always be rebalanced.
void bound_depth(Tree& tree, int max_depth = kMaxDepth);

} // namespace pips::bvh
