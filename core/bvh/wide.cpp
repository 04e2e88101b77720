#include "core/bvh/wide.h"

namespace pips::bvh {

namespace {

/// An unused slot: the inverted box lo = +inf, hi = -inf. The wide kernels (one ray and the
/// packets' frustum) take each axis's near plane by the sign of the direction, lo for a positive
/// one, so its entry distance is +inf and its exit -inf on every axis, whatever the signs, and
/// no ray enters it, not even one with tmax = +inf. (A box at +inf on every axis would not do:
/// for a ray with no negative component (+0 counts as positive) its entry and exit are both +inf,
/// and +inf <= +inf lets an unbounded ray that hits nothing else into the slot.)
void set_empty(WideNode& w, int i) {
    w.lo_x[i] = w.lo_y[i] = w.lo_z[i] = kInf;
    w.hi_x[i] = w.hi_y[i] = w.hi_z[i] = -kInf;
    w.child[i] = 0;
    w.meta[i] = 1; // a leaf of one primitive that no ray reaches (empty box)
}

void set_box(WideNode& w, int i, const Node& n) {
    w.lo_x[i] = n.lo[0], w.lo_y[i] = n.lo[1], w.lo_z[i] = n.lo[2];
    w.hi_x[i] = n.hi[0], w.hi_y[i] = n.hi[1], w.hi_z[i] = n.hi[2];
}

} // namespace

std::vector<WideNode> collapse_wide(const std::vector<Node>& nodes) {
    std::vector<WideNode> wide;
    if (nodes.empty()) return wide;
    // Work list of (binary node, wide slot to fill): wide node i is made from binary node src[i].
    std::vector<std::uint32_t> src = {0};
    wide.emplace_back();
    for (std::size_t w = 0; w < wide.size(); ++w) {
        std::uint32_t open[kWide];
        int n = 0;
        const Node& root = nodes[src[w]];
        if (root.is_leaf()) {
            open[n++] = src[w];
        } else {
            open[n++] = root.first;
            open[n++] = root.first + 1;
            // Open the largest inner child until there are eight.
            while (n < kWide) {
                int best = -1;
                float best_area = -1.0f;
                for (int i = 0; i < n; ++i) {
                    const Node& c = nodes[open[i]];
                    if (c.is_leaf()) continue;
                    const float a = c.bounds().half_area();
                    if (a > best_area) best_area = a, best = i;
                }
                if (best < 0) break;
                const std::uint32_t first = nodes[open[best]].first;
                open[best] = first;
                open[n++] = first + 1;
            }
        }
        WideNode node;
        for (int i = 0; i < kWide; ++i) {
            if (i >= n) {
                set_empty(node, i);
                continue;
            }
            const Node& c = nodes[open[i]];
            set_box(node, i, c);
            if (c.is_leaf()) {
                node.child[i] = c.first;
                node.meta[i] = c.meta;
            } else {
                node.child[i] = std::uint32_t(src.size()); // the index it will get
                node.meta[i] = 0;
                src.push_back(open[i]);
            }
        }
        wide[w] = node;
        while (wide.size() < src.size()) wide.emplace_back();
    }
    return wide;
}

} // namespace pips::bvh
