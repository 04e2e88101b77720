#include "core/bvh/depth_bound.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace pips::bvh {

namespace {

/// Depth of a balanced tree over n leaves split in halves: 1 + ceil(log2 n).
int balanced_depth(std::uint32_t leaves) {
    return 1 + int(std::bit_width(leaves - 1));
}

} // namespace

void bound_depth(Tree& tree, int max_depth) {
    max_depth = std::max(max_depth, 34);
    const std::vector<Node>& in = tree.nodes;
    if (in.empty()) return;
    // Height and leaf count of every subtree, bottom-up (children come after their parent).
    std::vector<int> height(in.size(), 1);
    std::vector<std::uint32_t> leaves(in.size(), 1);
    for (std::size_t i = in.size(); i-- > 0;) {
        if (in[i].is_leaf()) continue;
        const std::uint32_t c = in[i].first;
        height[i] = 1 + std::max(height[c], height[c + 1]);
        leaves[i] = leaves[c] + leaves[c + 1];
    }
    tree.depth = height[0];
    if (height[0] <= max_depth) return;

    // Rebuild top-down, as build_tree's compaction lays nodes out: a node writes its slot and
    // allocates its children's pair. An item is a source node to copy (src >= 0), or a range of
    // `flat` (the leaves of a subtree being rebalanced) to split in halves.
    struct Item {
        std::int64_t src;
        std::uint32_t begin, end; ///< the range of flat, when src < 0
        std::uint32_t slot;
        int depth;
    };
    std::vector<Node> out(1);
    std::vector<Node> flat;
    std::vector<Item> stack = {{0, 0, 0, 0, 1}};
    std::vector<std::uint32_t> walk;
    int deepest = 0;
    auto push_pair = [&](Node node, const Item& it, Item left, Item right) {
        node.first = std::uint32_t(out.size());
        out.resize(out.size() + 2);
        out[it.slot] = node;
        left.slot = node.first, right.slot = node.first + 1;
        left.depth = right.depth = it.depth + 1;
        stack.push_back(right); // the left subtree is laid out first
        stack.push_back(left);
    };
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        deepest = std::max(deepest, it.depth);
        if (it.src < 0) {
            if (it.end - it.begin == 1) {
                out[it.slot] = flat[it.begin];
                continue;
            }
            AABB box = AABB::empty();
            for (std::uint32_t i = it.begin; i < it.end; ++i) box.extend(flat[i].bounds());
            const std::uint32_t mid = it.begin + (it.end - it.begin) / 2;
            push_pair(Node::inner(box, 0, box.largest_axis()), it, {-1, it.begin, mid, 0, 0},
                      {-1, mid, it.end, 0, 0});
            continue;
        }
        const auto v = std::size_t(it.src);
        const Node& node = in[v];
        if (node.is_leaf()) {
            out[it.slot] = node;
            continue;
        }
        const std::uint32_t c = node.first;
        const bool fits = it.depth - 1 + height[v] <= max_depth;
        const bool children_fit = it.depth + balanced_depth(leaves[c]) <= max_depth &&
                                  it.depth + balanced_depth(leaves[c + 1]) <= max_depth;
        if (fits || children_fit) {
            push_pair(node, it, {std::int64_t(c), 0, 0, 0, 0}, {std::int64_t(c + 1), 0, 0, 0, 0});
            continue;
        }
        // Too deep, and a child too large to fit even balanced: balance this subtree, which
        // fits (its parent checked). Its leaves in order, left subtree first.
        const auto begin = std::uint32_t(flat.size());
        walk.assign(1, std::uint32_t(v));
        while (!walk.empty()) {
            const std::uint32_t w = walk.back();
            walk.pop_back();
            if (in[w].is_leaf()) {
                flat.push_back(in[w]);
            } else {
                walk.push_back(in[w].first + 1);
                walk.push_back(in[w].first);
            }
        }
        stack.push_back({-1, begin, std::uint32_t(flat.size()), it.slot, it.depth});
    }
    tree.nodes = std::move(out);
    tree.depth = deepest;
}

} // namespace pips::bvh
