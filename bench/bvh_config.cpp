#include "bench/bvh_config.h"

namespace pips::bench {

bvh::Config& bvh_config() {
    static bvh::Config config;
    return config;
}

} // namespace pips::bench
