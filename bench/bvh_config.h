#pragma once
// The BVH settings of every pips build pips_bench times or traces: bvh::Config's defaults, or
// with --spatial-splits=on|off the defaults with that option set, so that one binary measures
// both trees, each run against the Embree baseline of its own process.

#include "core/bvh/config.h"

namespace pips::bench {

bvh::Config& bvh_config();

} // namespace pips::bench
