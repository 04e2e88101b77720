#include "core/bvh/build.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <tbb/parallel_invoke.h>

namespace pips::bvh {

namespace {

constexpr int kMedianDepth = 100;
constexpr int kMaxBins = 64;

struct BuildNode {
    AABB bounds;
    int axis = 0;
    std::uint32_t begin = 0, end = 0; // range in refs (leaves)
    std::unique_ptr<BuildNode> left, right;
    bool is_leaf() const { return !left; }
};

struct Builder {
    const Config& config;
    std::vector<PrimRef>& refs;

    std::unique_ptr<BuildNode> build(std::uint32_t begin, std::uint32_t end, int depth) {
        auto node = std::make_unique<BuildNode>();
        node->begin = begin;
        node->end = end;
        AABB centroids;
        bool single_kind = true;
        for (std::uint32_t i = begin; i < end; ++i) {
            node->bounds.extend(refs[i].bounds);
            centroids.extend(refs[i].bounds.centroid());
            single_kind &= refs[i].kind == refs[begin].kind;
        }
        const std::uint32_t n = end - begin;
        const int max_leaf = std::clamp(config.max_leaf_size, 1, 255);
        if (n == 1 || (single_kind && n <= std::uint32_t(std::max(1, config.min_leaf_size))))
            return node;

        std::uint32_t mid = 0;
        bool found = false;
        if (depth < kMedianDepth) found = sah_split(*node, centroids, single_kind, max_leaf, mid);
        if (!found) {
            if (single_kind && n <= std::uint32_t(max_leaf)) return node;
            if (!single_kind) {
                // Leaves hold one kind: separate the first kind from the rest.
                const PrimKind k = refs[begin].kind;
                mid = std::uint32_t(
                    std::stable_partition(refs.begin() + begin, refs.begin() + end,
                                          [k](const PrimRef& r) { return r.kind == k; }) -
                    refs.begin());
            } else {
                mid = begin + n / 2;
                node->axis = centroids.largest_axis();
                const int axis = node->axis;
                std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                                 [axis](const PrimRef& a, const PrimRef& b) {
                                     return a.bounds.centroid()[axis] < b.bounds.centroid()[axis];
                                 });
            }
        }
        if (n > std::uint32_t(config.parallel_threshold)) {
            tbb::parallel_invoke([&] { node->left = build(begin, mid, depth + 1); },
                                 [&] { node->right = build(mid, end, depth + 1); });
        } else {
            node->left = build(begin, mid, depth + 1);
            node->right = build(mid, end, depth + 1);
        }
        return node;
    }

    /// Finds the cheapest binned split; false when a leaf is cheaper (and allowed) or when the
    /// centroids do not spread (then the caller splits by kind or at the median).
    bool sah_split(BuildNode& node, const AABB& centroids, bool single_kind, int max_leaf,
                   std::uint32_t& mid) {
        const std::uint32_t begin = node.begin, end = node.end, n = end - begin;
        const int bins = std::clamp(config.bins, 2, kMaxBins);
        struct Bin {
            AABB bounds;
            std::uint32_t count = 0;
        };
        Bin bin[3][kMaxBins];
        const Vec3 extent = centroids.diagonal();
        float scale[3];
        for (int k = 0; k < 3; ++k)
            scale[k] = extent[k] > 0.0f ? float(bins) * (1.0f - 1e-6f) / extent[k] : 0.0f;
        auto bin_of = [&](const PrimRef& r, int k) {
            const float c = r.bounds.centroid()[k];
            return std::clamp(int((c - centroids.lo[k]) * scale[k]), 0, bins - 1);
        };
        for (std::uint32_t i = begin; i < end; ++i) {
            for (int k = 0; k < 3; ++k) {
                if (scale[k] == 0.0f) continue;
                Bin& b = bin[k][bin_of(refs[i], k)];
                b.bounds.extend(refs[i].bounds);
                ++b.count;
            }
        }
        float best_cost = kInf;
        int best_axis = -1, best_bin = 0;
        for (int k = 0; k < 3; ++k) {
            if (scale[k] == 0.0f) continue;
            float right_cost[kMaxBins];
            AABB acc;
            std::uint32_t count = 0;
            for (int i = bins - 1; i > 0; --i) {
                acc.extend(bin[k][i].bounds);
                count += bin[k][i].count;
                right_cost[i] = acc.half_area() * float(count);
            }
            acc = AABB();
            count = 0;
            for (int i = 0; i < bins - 1; ++i) {
                acc.extend(bin[k][i].bounds);
                count += bin[k][i].count;
                if (count == 0 || count == n) continue;
                const float cost = acc.half_area() * float(count) + right_cost[i + 1];
                if (cost < best_cost) best_cost = cost, best_axis = k, best_bin = i;
            }
        }
        if (best_axis < 0) return false;
        const float area = node.bounds.half_area();
        const float split_cost =
            config.traversal_cost + (area > 0.0f ? best_cost / area : float(n));
        if (single_kind && n <= std::uint32_t(max_leaf) && float(n) <= split_cost) return false;
        node.axis = best_axis;
        mid = std::uint32_t(
            std::partition(refs.begin() + begin, refs.begin() + end,
                           [&](const PrimRef& r) { return bin_of(r, best_axis) <= best_bin; }) -
            refs.begin());
        return mid > begin && mid < end;
    }
};

void flatten(const BuildNode& b, std::uint32_t index, int depth, Tree& tree) {
    tree.depth = std::max(tree.depth, depth);
    if (b.is_leaf()) {
        tree.nodes[index] =
            Node::leaf(b.bounds, b.begin, int(b.end - b.begin), tree.order[b.begin].kind);
        return;
    }
    const auto first = std::uint32_t(tree.nodes.size());
    tree.nodes.resize(tree.nodes.size() + 2);
    tree.nodes[index] = Node::inner(b.bounds, first, b.axis);
    flatten(*b.left, first, depth + 1, tree);
    flatten(*b.right, first + 1, depth + 1, tree);
}

} // namespace

Tree build_tree(std::vector<PrimRef> refs, const Config& config) {
    std::erase_if(refs, [](const PrimRef& r) {
        return r.bounds.is_empty() || !std::isfinite(r.bounds.lo.x + r.bounds.lo.y + r.bounds.lo.z +
                                                     r.bounds.hi.x + r.bounds.hi.y + r.bounds.hi.z);
    });
    Tree tree;
    if (refs.empty()) return tree;
    // Leaves hold at most 255 primitives (8 bits of meta): enforced through max_leaf_size.
    Builder builder{config, refs};
    const auto root = builder.build(0, std::uint32_t(refs.size()), 1);
    tree.order = std::move(refs);
    tree.nodes.reserve(2 * tree.order.size());
    tree.nodes.resize(1);
    flatten(*root, 0, 1, tree);
    return tree;
}

double sah_cost(const Tree& tree, const Config& config) {
    if (tree.nodes.empty()) return 0.0;
    const double root = tree.nodes[0].bounds().half_area();
    if (!(root > 0.0)) return double(tree.nodes[0].is_leaf() ? tree.nodes[0].count() : 0);
    double cost = 0.0;
    for (const Node& n : tree.nodes) {
        const double a = n.bounds().half_area() / root;
        cost += n.is_leaf() ? a * n.count() : a * config.traversal_cost;
    }
    return cost;
}

} // namespace pips::bvh
