#include "core/geometry/octants.h"

#include <cmath>
#include <limits>

namespace pips {

bool OctantBins::bin(const RayStream& in) {
    const std::size_t n = in.size();
    std::size_t counts[8] = {};
    thread_local std::vector<std::uint8_t> octant;
    octant.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int o = int(std::signbit(in.dx[i])) | int(std::signbit(in.dy[i])) << 1 |
                      int(std::signbit(in.dz[i])) << 2;
        octant[i] = std::uint8_t(o);
        ++counts[o];
    }
    int used = 0;
    for (std::size_t c : counts) used += c > 0;
    if (used <= 1) return false;
    std::size_t start[8];
    std::size_t total = 0;
    for (int o = 0; o < 8; ++o) {
        start[o] = total;
        total += (counts[o] + W - 1) / W * W;
    }
    source.assign(total, ~0u);
    for (std::size_t i = 0; i < n; ++i) source[start[octant[i]]++] = std::uint32_t(i);
    rays.clear();
    rays.reserve(total);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const std::uint32_t i : source)
        rays.push(i == ~0u ? Ray{{nan, nan, nan}, {1, 1, 1}, 0.0f, 0.0f} : in.ray(i));
    return true;
}

} // namespace pips
