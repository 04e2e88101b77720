#pragma once
// What a BVH build reports: quality and shape of the tree, and its cost.

#include <cstddef>

namespace pips::bvh {

struct BuildReport {
    double sah_cost = 0.0; ///< expected cost per ray, in primitive tests, of the final tree
    std::size_t nodes = 0; ///< inner nodes plus leaves
    std::size_t leaves = 0;
    int depth = 0;              ///< longest root-to-leaf path (root alone: 1)
    double mean_leaf_size = 0;  ///< references per leaf
    std::size_t primitives = 0; ///< input primitives in the tree (those with non-empty bounds)
    /// Leaf entries: primitives plus the duplicates spatial splits made (Config::spatial_splits).
    std::size_t references = 0;
    std::size_t duplicates = 0; ///< references - primitives
    double build_ms = 0.0;      ///< wall time of the whole build (tree, layout, SoA arrays)
};

} // namespace pips::bvh
