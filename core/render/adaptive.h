#pragma once
// Adaptive stochastic super- and subsampling, as the CS348b raytracer did it after Mitchell
// ("Generating Antialiased Images at Low Sampling Densities", SIGGRAPH 1987).
//
// Regions form a quadtree over the image. The root is the whole image (a square of 2^P pixels
// on a side that covers it); each region holds one jittered sample. A region splits 2x2 and the
// three children without its sample get one new sample each, so a region's sample is kept by
// the child it fell in. Down to pixel size every region splits (subsampling: the coarse levels
// are a quick look at the layout, and cost nothing, since their samples are kept); below it a
// region splits, down to the maximum samples per pixel, when its sample and those of the eight
// regions around it at its level differ by
//   - error (the default): more than tolerance * 4^depth in some colour channel, that is, the
//     region's share of its pixel's area (4^-depth) times the difference exceeds the tolerance:
//     how far one sample for the region could leave its pixel off, in the units of the image
//     (linear RGB), which is what an image's RMSE counts. It compares the shader's plain
//     colours (Shaded::plain), in which a texture's pattern counts for less;
//   - mitchell (the seed's rule): Mitchell's contrast (max - min) / (max + min) above a
//     threshold in some channel, whatever the region's size. Being relative, it refines faint
//     differences in the dark as much as strong ones in the light, and a sub-pixel region as
//     readily as a pixel.
// A pixel is the area-weighted average of its regions.
//
// Levels run one after another over the whole image, and a level's decisions read only samples
// of finished levels, so refinement does not depend on tiles or threads. Sample positions come
// from a hash of (seed, level, cell, dimension): the same image, bit for bit, for any thread
// count. Below pixel size a level's new samples are shaded in batches of neighbours on the image
// (Morton order over the level's cells, so that a batch makes coherent packets however sparse
// the split pixels lie) and added to their pixels afterwards, each pixel's in its own order.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/image/image.h"
#include "core/math/vec3.h"

namespace pips {

/// How a region below pixel size decides to split (see the file comment).
enum class RefineRule {
    /// The CS348b raytracer's rule after Mitchell: the contrast (max - min) / (max + min) of
    /// the region's sample and its eight neighbours' above a threshold in some channel.
    mitchell,
    /// What the region can still be wrong by in its pixel: its share of the pixel's area times
    /// the largest difference (max - min, any channel) among its sample and its eight
    /// neighbours', above a tolerance.
    error,
};

struct AdaptiveSettings {
    int width = 640;
    int height = 480;
    int spp_min = 1;  ///< samples every pixel gets: 1, 4, 16, 64, 256 or 1024
    int spp_max = 64; ///< samples no pixel exceeds: a power of 4 from spp_min up to 1024
    RefineRule refine = RefineRule::error;
    Vec3 contrast{0.4f, 0.3f, 0.6f}; ///< mitchell: split thresholds per channel, each in (0, 1]
    float tolerance = 0.04f;         ///< error: split threshold, finite and above 0
    std::uint64_t seed = 0;
    int tile = 16; ///< cells per side of a parallel task (the image does not depend on it)
};

/// Throws pips::Error naming the first bad setting: a size below 1x1, spp_min or spp_max not a
/// power of 4 in [1, 1024], spp_min > spp_max, a contrast threshold outside (0, 1], a tolerance
/// not finite and above 0, a tile below 4.
void check_adaptive_settings(const AdaptiveSettings& settings);

/// What shading a sample gives the sampler: its colour, and what the error rule compares.
struct Shaded {
    Vec3 colour;
    /// What the error rule compares (RefineRule::error): the colour with what texture maps
    /// add to it toned down, so that neighbours that differ only by a texture's pattern, which
    /// filtered lookups already average over each sample's region, differ less here. A shader
    /// without textures: the colour.
    Vec3 plain;
};

/// Shades n samples at image positions (x[i], y[i]) (pixels; (0, 0) the top-left corner) into
/// out[i]. Called from several threads at once on disjoint batches, each ordered so that
/// consecutive samples are neighbours on the image (4x4 blocks of cells down to pixel size,
/// Morton order below) and make coherent camera packets. For a deterministic image
/// the colour must depend on the position (and cell) only. `cell` is the side, in pixels, of
/// the regions the batch's samples are taken for (one per region; all of a batch share it): the
/// shader may filter what a sample sees over that much of the image (texture level of detail).
using ShadeSamples =
    std::function<void(const float* x, const float* y, std::size_t n, float cell, Shaded* out)>;

/// Shading batches somewhere else, later (an MPI job's rank 0 hands them to other ranks:
/// core/mpi/batch_farm.h). offer(x, y, n, cell, out, done) returns false to leave the batch to
/// ShadeSamples, here and now, or true when it has taken it: it then fills out[0 .. n) and calls
/// done(true) once, from any thread, or done(false) when the batch failed; until then x, y and
/// out stay valid and untouched. drain() returns once every taken batch's done has returned, and
/// throws pips::Error when one failed. The sampler drains at the end of every level, so a level's
/// decisions still read finished samples only, and the image is the same whoever shades.
struct RemoteShade {
    std::function<bool(const float* x, const float* y, std::size_t n, float cell, Shaded* out,
                       std::function<void(bool ok)> done)>
        offer;
    std::function<void()> drain;
};

/// Called after each refinement level (0 .. levels - 1) with the image so far: the progressive
/// preview, coarse to fine.
using LevelImage = std::function<void(int level, int levels, const Image& image)>;

/// Where a render stands, after a batch of samples: for progress reports.
struct SamplingProgress {
    int level = 0; ///< the level being refined, 0 .. levels - 1
    int levels = 0;
    std::uint64_t samples = 0; ///< shaded so far, in all
    /// The samples the whole render will have shaded: exact through the levels decided so far,
    /// and for the levels still to decide, as if each split the same share of its regions as
    /// the last one decided did (before any is, a quarter). Exact at the last level.
    std::uint64_t expected = 0;
    std::uint64_t rays = 0; ///< rays traced so far (filled by the renderer; the sampler's 0)
    /// Seconds since the render began, on the clock of RenderReport::seconds (filled by the
    /// renderer; the sampler's 0).
    double seconds = 0.0;
};

/// Called after each batch of samples, from the thread that shaded it (so possibly from several
/// at once; for a batch shaded remotely, the thread that called its done).
using SampleProgress = std::function<void(const SamplingProgress&)>;

struct AdaptiveResult {
    Image image;                                 ///< RGB, area-weighted regions
    std::vector<std::uint32_t> samples_in_pixel; ///< regions (so samples) per pixel, row-major
    std::uint64_t samples = 0;                   ///< samples shaded in all
    int levels = 0;                              ///< refinement levels run
};

AdaptiveResult render_adaptive(const AdaptiveSettings& settings, const ShadeSamples& shade,
                               const LevelImage& on_level = {}, const SampleProgress& progress = {},
                               const RemoteShade* remote = nullptr);

} // namespace pips
