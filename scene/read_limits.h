#pragma once
// Bounds on what a scene file may make the reader do, so that no input crashes it (stack depth)
// or hangs it (USE chains that double at every level). Reaching one is an error naming it.

#include <cstddef>

namespace pips::scene {

struct ReadLimits {
    /// Nesting of nodes in the .iv file, and of USE instances inside each other while the scene
    /// is built; also the depth of a .csg tree after the trees it names are inlined.
    int max_depth = 1000;
    /// Node instances visited while building the scene (each USE visits its node again).
    std::size_t max_node_visits = std::size_t(1) << 24;
    /// Triangles of all meshes together (a USE of a mesh copies it). 2^27 triangles take about
    /// 8 GiB in a Description.
    std::size_t max_triangles = std::size_t(1) << 27;
};

} // namespace pips::scene
