#pragma once
// Traversal counters. The kernels count into them when given a pointer to one (in any build):
// the counting is a compile-time branch of each traversal, so the kernels called without one
// count nothing and cost nothing for it.

#include <cstdint>

namespace pips::bvh {

struct TraversalStats {
    std::uint64_t rays = 0;         ///< rays (lanes) traced
    std::uint64_t node_visits = 0;  ///< node tests, counted per ray (lane)
    std::uint64_t prim_tests = 0;   ///< primitive tests, counted per ray (lane)
    std::uint64_t packet_steps = 0; ///< packet node and leaf visits
    std::uint64_t active_lanes = 0; ///< sum of active lanes over packet steps

    TraversalStats& operator+=(const TraversalStats& o) {
        rays += o.rays, node_visits += o.node_visits, prim_tests += o.prim_tests;
        packet_steps += o.packet_steps, active_lanes += o.active_lanes;
        return *this;
    }
};

} // namespace pips::bvh
