#pragma once
// The trace suite on meshes of the user's (bench/trace_bench.cpp).

#include <string>

namespace pips::bench {

/// Reads the mesh (load_mesh_scene) and registers mesh/<stem>/<rays>/<kernel> for its primary,
/// shadow and incoherent rays and every kernel, as trace/ does for the card piles. Throws
/// pips::Error for a file that cannot be benchmarked, or a second mesh of the same stem.
void register_mesh_benchmarks(const std::string& path);

} // namespace pips::bench
