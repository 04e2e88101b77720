#include "core/render/render_memory.h"

#include <algorithm>

namespace pips {

namespace {

// Bytes per pixel, from the data structures of core/render/adaptive.cpp and core/image: a cell is
// a colour, a position and two flags (24 bytes); at the pixel level the grid of the level above
// is still alive (a quarter more).
constexpr std::uint64_t kCell = 24;
constexpr std::uint64_t kPixelGrids = kCell + kCell / 4;
/// depth (1), offset (4), the double sums (24), samples per pixel (4), the active list, the
/// split flags and the next active list with its offsets (4 + 1 + 4 + 4).
constexpr std::uint64_t kPixelBookkeeping = 1 + 4 + 24 + 4 + 4 + 1 + 4 + 4;
/// The float RGB film, once as the sampler's result and once as the image written.
constexpr std::uint64_t kFilm = 2 * 12;
/// A sample in a batch: position (8), where it goes (a pointer, a pixel, a weight and the colour
/// it replaces: 40) and its colour (12).
constexpr std::uint64_t kBatchSample = 8 + 40 + 12;
constexpr std::uint64_t kChunkPixels = 256; ///< pixels per parallel task of a level below pixels

int log4(int n) {
    int k = 0;
    while ((1 << (2 * k)) < n) ++k;
    return k;
}

/// Extra float channels the AOV names add.
std::uint64_t aov_channels(const RenderSettings& s) {
    std::uint64_t n = 0;
    for (const std::string& a : s.aovs) n += a == "normal" || a == "albedo" ? 3 : 1;
    return n;
}

} // namespace

RenderMemory render_memory(const RenderSettings& s, int outputs, int threads) {
    const std::uint64_t pixels = std::uint64_t(std::max(s.sampling.width, 0)) *
                                 std::uint64_t(std::max(s.sampling.height, 0));
    const int dmin = log4(s.sampling.spp_min), dmax = log4(s.sampling.spp_max);
    std::uint64_t per_pixel = kPixelGrids + kPixelBookkeeping + kFilm;
    per_pixel += aov_channels(s) * 4;
    // Each output encodes the film: 8-bit RGB(A) for PNG and PPM, half RGB for EXR, plus the
    // encoder's own buffers; say 8 bytes a pixel for each.
    per_pixel += std::uint64_t(std::max(outputs, 1)) * 8;
    // Grids below pixels: depth e (4^e cells a pixel) is kept while a deeper one is built, for
    // e < dmax; the forced depths (e <= dmin) hold every pixel.
    std::uint64_t forced = 0, all = 0;
    for (int e = 1; e < dmax; ++e) {
        const std::uint64_t cells = std::uint64_t(1) << (2 * e);
        all += cells * kCell;
        if (e <= dmin) forced += cells * kCell;
    }
    // The batches of a level in flight: a chunk of pixels per thread, each pixel with the
    // samples of that level (at most all the pixels' samples).
    const auto batches = [&](int depth) {
        const std::uint64_t samples = std::uint64_t(1) << (2 * depth);
        return std::min(std::uint64_t(std::max(threads, 1)) * kChunkPixels, pixels) * samples *
               kBatchSample;
    };
    RenderMemory m;
    m.least = pixels * (per_pixel + forced) + batches(dmin);
    m.most = pixels * (per_pixel + all) + batches(dmax);
    return m;
}

std::string render_subject(const RenderSettings& s) {
    return "a " + std::to_string(s.sampling.width) + "x" + std::to_string(s.sampling.height) +
           " render " +
           (s.sampling.spp_min == s.sampling.spp_max
                ? "at " + std::to_string(s.sampling.spp_max) + " spp"
                : "up to " + std::to_string(s.sampling.spp_max) + " spp");
}

} // namespace pips
