#pragma once
// Traversal counters. They cost nothing unless PIPS_STATS is defined: the kernels increment
// them through PIPS_STAT, which compiles to nothing in release kernels.

#include <cstdint>

namespace pips::bvh {

struct TraversalStats {
    std::uint64_t rays = 0;         ///< rays (lanes) traced
    std::uint64_t node_visits = 0;  ///< node tests, counted per ray (lane)
    std::uint64_t prim_tests = 0;   ///< primitive tests, counted per ray (lane)
    std::uint64_t packet_steps = 0; ///< packet node tests
    std::uint64_t active_lanes = 0; ///< sum of active lanes over packet steps

    TraversalStats& operator+=(const TraversalStats& o) {
        rays += o.rays, node_visits += o.node_visits, prim_tests += o.prim_tests;
        packet_steps += o.packet_steps, active_lanes += o.active_lanes;
        return *this;
    }
};

} // namespace pips::bvh

#if defined(PIPS_STATS)
#define PIPS_STAT(stats, field, n)                                                                 \
    do {                                                                                           \
        if (stats) (stats)->field += (n);                                                          \
    } while (0)
#else
#define PIPS_STAT(stats, field, n)                                                                 \
    do {                                                                                           \
        (void)sizeof(stats);                                                                       \
    } while (0)
#endif
