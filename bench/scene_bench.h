#pragma once
// What bench/scene_bench.cpp offers besides its benchmarks.

#include <string>

namespace pips::bench {

/// pips_bench --count SCENE SET: traces the recorded SET rays (camera or shadow) of seed scene
/// SCENE once through each kernel, checked first as the benchmarks are, each kernel inside a
/// function of its own (counted_pips1, counted_pipsK, counted_embree1, counted_embree16) so that
///   valgrind --tool=callgrind --toggle-collect='*counted_*' pips_bench --count SCENE SET
/// counts each kernel's instructions alone (scripts/kernel_counts). Prints the number of rays
/// ("rays N") and returns 0, or prints what went wrong and returns 1.
int count_scene_rays(const std::string& scene, const std::string& set);

} // namespace pips::bench
