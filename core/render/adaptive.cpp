#include "core/render/adaptive.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "core/error.h"
#include "core/io/large_array.h"
#include "core/io/memory.h"
#include "core/render/sample_hash.h"

namespace pips {

namespace {

constexpr int kMaxDepth = 5; ///< 4^5 = 1024 samples per pixel: regions of 1/32 pixel
constexpr int kBlock = 4;    ///< samples are batched in 4x4 blocks of cells
/// Samples of a batch below pixel size: shaded here, and for RemoteShade (fewer, larger
/// messages). 256 rather than 1024: a level's last batch keeps one thread busy while the other
/// waits, and a batch's streams stay in cache; default renders of the four card scenes at
/// 320x240 with 2 threads took 0.96-0.97x the time (same images), --spp 16 0.98-0.99x, and 128
/// gained nothing more (docs/benchmarks.md, "The adaptive sampler's batches").
constexpr std::size_t kShadeBatch = 256;
constexpr std::size_t kRemoteBatch = 2048;
/// Most new samples below pixel size held at once (a slab): about 80 bytes each.
constexpr std::size_t kSlab = std::size_t(1) << 18;

/// A region's sample: where it is and what it saw. `region` marks the cells of a pixel's grid
/// that are regions of the grid's depth (the others repeat a coarser region); `split` is the
/// level's decision.
struct Cell {
    Vec3 colour;
    Vec3 plain; ///< Shaded::plain
    float x, y;
    bool region;
    bool split;
};
static_assert(std::is_trivially_default_constructible_v<Cell>,
              "the grids below pixels are allocated without initializing them");

int log4_of(int n) {
    for (int k = 0, p = 1; k <= kMaxDepth; ++k, p *= 4)
        if (p == n) return k;
    return -1;
}

int ceil_log2(int n) {
    int k = 0;
    while ((1 << k) < n) ++k;
    return k;
}

/// lo + u * extent, kept inside [lo, lo + extent) where rounding would reach the far end.
float jitter(float lo, float extent, float u) {
    const float end = lo + extent;
    const float p = lo + u * extent;
    return p < end ? p : std::nextafter(end, lo);
}

/// Whether the colours differ by Mitchell's contrast above the threshold in some channel.
bool diverges(const Vec3* colours, int n, const Vec3& threshold) {
    for (int k = 0; k < 3; ++k) {
        float lo = colours[0][k], hi = colours[0][k];
        for (int i = 1; i < n; ++i)
            lo = std::min(lo, colours[i][k]), hi = std::max(hi, colours[i][k]);
        const float sum = hi + lo;
        if (sum > 0.0f && (hi - lo) > threshold[k] * sum) return true;
    }
    return false;
}

/// Whether the colours differ by more than `limit` in some channel.
bool differs(const Vec3* colours, int n, float limit) {
    for (int k = 0; k < 3; ++k) {
        float lo = colours[0][k], hi = colours[0][k];
        for (int i = 1; i < n; ++i)
            lo = std::min(lo, colours[i][k]), hi = std::max(hi, colours[i][k]);
        if (hi - lo > limit) return true;
    }
    return false;
}

void store(Cell& c, const Shaded& s) {
    c.colour = s.colour, c.plain = s.plain;
}

/// Where a sample below pixel size goes: its cell (or nowhere: the last depth keeps no cells)
/// and how it changes its pixel's area-weighted sum (the depth's share of a pixel times the
/// difference from the colour of the region it replaces).
struct Target {
    Cell* cell;
    std::uint32_t pixel; ///< below 2^32 (check_adaptive_settings)
    Vec3 replaced;       ///< the colour the sample's region had before the split
};

/// A batch of samples down to pixel size: positions, and the cell each colour goes to (the
/// pixel sums start from the pixel level's cells).
struct Batch {
    std::vector<float> x, y;
    std::vector<Cell*> cell;
    std::vector<Shaded> colour;

    void add(Cell& c) { x.push_back(c.x), y.push_back(c.y), cell.push_back(&c); }
    void apply() {
        for (std::size_t i = 0; i < cell.size(); ++i) store(*cell[i], colour[i]);
    }
};

/// Has the batch shaded, here or (when remote takes it) elsewhere, then applies its colours and
/// calls after(samples). A batch taken by remote is applied when it comes back; the level's
/// drain waits for that.
void finish_batch(std::unique_ptr<Batch> batch, const ShadeSamples& shade,
                  const RemoteShade* remote, float cell,
                  const std::function<void(std::size_t)>& after) {
    Batch& b = *batch;
    const std::size_t n = b.x.size();
    b.colour.resize(n);
    if (n > 0 && remote && remote->offer) {
        Batch* raw = batch.get();
        if (remote->offer(raw->x.data(), raw->y.data(), n, cell, raw->colour.data(),
                          [raw, after](bool ok) {
                              const std::unique_ptr<Batch> own(raw);
                              if (!ok) return;
                              own->apply();
                              after(own->x.size());
                          })) {
            (void)batch.release(); // the done callback owns it now
            return;
        }
    }
    if (n > 0) shade(b.x.data(), b.y.data(), n, cell, b.colour.data());
    b.apply();
    after(n);
}

/// A level's new samples below pixel size, a slab of split pixels at a time: positions, targets
/// and colours in the order the pixels' sums add them, and `order`, the same samples sorted by
/// their cells' Morton keys, which the shading batches follow.
struct Slab {
    LargeArray<float> x, y;
    LargeArray<Target> target;
    LargeArray<std::uint64_t> key;
    LargeArray<std::uint32_t> order;
    LargeArray<Shaded> colour;

    /// Room for n samples, uninitialized (every slab reuses it).
    explicit Slab(std::size_t n) : x(n), y(n), target(n), key(n), order(n), colour(n) {}
    /// Stores samples [first, last)'s colours in their cells and adds them to their pixel's sum
    /// (Batch::apply).
    /// weight: a sample's share of its pixel's area.
    void apply(std::size_t first, std::size_t last, double weight, double* sums,
               std::uint32_t* counts) const {
        for (std::size_t i = first; i < last; ++i) {
            const Target& t = target[i];
            if (t.cell) store(*t.cell, colour[i]);
            for (int k = 0; k < 3; ++k)
                sums[3 * std::size_t(t.pixel) + std::size_t(k)] +=
                    weight * (double(colour[i].colour[k]) - double(t.replaced[k]));
            ++counts[t.pixel];
        }
    }
};

/// The samples slab.order[first .. last) shaded as one batch, here or (when remote takes it)
/// elsewhere, their colours put in place, then after(samples).
void shade_sorted(Slab& slab, std::size_t first, std::size_t last, const ShadeSamples& shade,
                  const RemoteShade* remote, float cell,
                  const std::function<void(std::size_t)>& after) {
    struct Sorted {
        std::vector<float> x, y;
        std::vector<Shaded> colour;
    };
    auto batch = std::make_unique<Sorted>();
    const std::size_t n = last - first;
    batch->x.resize(n), batch->y.resize(n), batch->colour.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        const std::uint32_t i = slab.order[first + j];
        batch->x[j] = slab.x[i], batch->y[j] = slab.y[i];
    }
    const auto put = [&slab, first](const Sorted& b) {
        for (std::size_t j = 0; j < b.colour.size(); ++j)
            slab.colour[slab.order[first + j]] = b.colour[j];
    };
    if (remote && remote->offer) {
        Sorted* raw = batch.get();
        if (remote->offer(raw->x.data(), raw->y.data(), n, cell, raw->colour.data(),
                          [raw, put, after](bool ok) {
                              const std::unique_ptr<Sorted> own(raw);
                              if (!ok) return;
                              put(*own);
                              after(own->x.size());
                          })) {
            (void)batch.release(); // the done callback owns it now
            return;
        }
    }
    shade(batch->x.data(), batch->y.data(), n, cell, batch->colour.data());
    put(*batch);
    after(n);
}

/// The cells of a pixel's next grid (twice as fine per side), each repeating the region of the
/// grid above that covers it, split only where that region is a region and split.
void copy_down(const Cell* g, Cell* out, int side) {
    const int cside = 2 * side;
    for (int sy = 0; sy < side; ++sy)
        for (int sx = 0; sx < side; ++sx) {
            const Cell& parent = g[sy * side + sx];
            for (int q = 0; q < 4; ++q) {
                Cell& c = out[(2 * sy + (q >> 1)) * cside + 2 * sx + (q & 1)];
                c = parent;
                c.split = false;
                c.region = parent.region && parent.split;
            }
        }
}

/// Interleaves the bits of x and y (each below 2^32): neighbours on the image stay near in the
/// order of the keys.
std::uint64_t morton(std::uint64_t x, std::uint64_t y) {
    const auto spread = [](std::uint64_t v) {
        v &= 0xffffffffull;
        v = (v | (v << 16)) & 0x0000ffff0000ffffull;
        v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
        v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
        v = (v | (v << 2)) & 0x3333333333333333ull;
        v = (v | (v << 1)) & 0x5555555555555555ull;
        return v;
    };
    return spread(x) | spread(y) << 1;
}

/// Waits for the batches remote took, also when leaving render_adaptive by an exception (their
/// done callbacks write into the level's grids).
struct DrainGuard {
    const RemoteShade* remote;
    void drain() const {
        if (remote && remote->drain) remote->drain();
    }
    ~DrainGuard() {
        if (std::uncaught_exceptions() == 0) return;
        try {
            drain();
        } catch (...) {
            // the exception already on its way is the one to report
        }
    }
};

/// Runs body(cx, cy) for every cell of a gw x gh grid, in parallel over tiles and within a tile
/// in 4x4 blocks, then finish(batch) once per tile.
template <class Body, class Finish>
void for_cells(int gw, int gh, int tile_size, Body&& body, Finish&& finish) {
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, gh, tile_size, 0, gw, tile_size),
        [&](const tbb::blocked_range2d<int>& tile) {
            auto batch = std::make_unique<Batch>();
            for (int by = tile.rows().begin(); by < tile.rows().end(); by += kBlock)
                for (int bx = tile.cols().begin(); bx < tile.cols().end(); bx += kBlock)
                    for (int cy = by; cy < std::min(by + kBlock, tile.rows().end()); ++cy)
                        for (int cx = bx; cx < std::min(bx + kBlock, tile.cols().end()); ++cx)
                            body(cx, cy, *batch);
            finish(std::move(batch));
        },
        tbb::simple_partitioner());
}

} // namespace

void check_adaptive_settings(const AdaptiveSettings& s) {
    if (s.width < 1 || s.height < 1)
        throw Error("image size must be at least 1x1, got " + std::to_string(s.width) + "x" +
                    std::to_string(s.height));
    // Pixel indices are 32-bit (the active lists, offsets and sample targets).
    if (std::uint64_t(s.width) * std::uint64_t(s.height) > 0xffffffffull)
        throw Error("an image of " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                    " exceeds 2^32 pixels");
    if (log4_of(s.spp_min) < 0)
        throw Error("minimum samples per pixel must be 1, 4, 16, 64, 256 or 1024, got " +
                    std::to_string(s.spp_min));
    if (log4_of(s.spp_max) < 0)
        throw Error("maximum samples per pixel must be 1, 4, 16, 64, 256 or 1024, got " +
                    std::to_string(s.spp_max));
    if (s.spp_min > s.spp_max)
        throw Error("minimum samples per pixel (" + std::to_string(s.spp_min) +
                    ") exceeds the maximum (" + std::to_string(s.spp_max) + ")");
    if (s.tile < 4) throw Error("tile size must be at least 4, got " + std::to_string(s.tile));
    if (!(s.tolerance > 0.0f && std::isfinite(s.tolerance))) {
        char got[32];
        std::snprintf(got, sizeof got, "%g", double(s.tolerance));
        throw Error(std::string("the error tolerance must be finite and above 0, got ") + got);
    }
    for (int k = 0; k < 3; ++k)
        if (!(s.contrast[k] > 0.0f && s.contrast[k] <= 1.0f)) {
            char got[32];
            std::snprintf(got, sizeof got, "%g", double(s.contrast[k]));
            throw Error(std::string("contrast thresholds must lie in (0, 1], got ") + got +
                        " for " + "RGB"[k]);
        }
}

AdaptiveResult render_adaptive(const AdaptiveSettings& s, const ShadeSamples& shade,
                               const LevelImage& on_level, const SampleProgress& progress,
                               const RemoteShade* remote) {
    const DrainGuard guard{remote};
    check_adaptive_settings(s);
    const int W = s.width, H = s.height;
    const int P = ceil_log2(std::max(W, H)); // the pixel level; the root is 2^P pixels wide
    const int dmin = log4_of(s.spp_min), dmax = log4_of(s.spp_max);
    const int levels = P + dmax + 1;
    AdaptiveResult result;
    result.levels = levels;
    std::atomic<std::uint64_t> shaded{0};
    // The progress estimate (SamplingProgress::expected): through pixel size every cell of the
    // pixel level holds one sample, so W * H; below it, per depth, 3 new samples per region that
    // splits (the child its sample fell in keeps it).
    const std::uint64_t pixel_count = std::uint64_t(W) * std::uint64_t(H);
    std::atomic<std::uint64_t> expected{0};
    const auto estimate = [&](int decided, std::uint64_t shaded_through, double splits,
                              double share) {
        // decided: the last depth whose splits are known (splits of them, `share` of its
        // regions), -1 for none; shaded_through: the samples through that depth.
        double total = double(shaded_through);
        for (int d = decided + 1; d < dmax; ++d) {
            const double regions = d == 0 ? double(pixel_count) : 4.0 * splits;
            splits = regions * (d < dmin ? 1.0 : share);
            total += 3.0 * splits;
        }
        expected = std::uint64_t(total);
    };
    estimate(-1, pixel_count, 0.0, 0.25);
    const auto report = [&](int level, std::uint64_t n) {
        const std::uint64_t done = shaded += n;
        if (progress) progress({level, levels, done, expected.load(), 0, 0.0});
    };

    // ---- down to pixels: every region splits ----
    // Each level's grid is written whole (a cell repeats its parent or gets its own sample),
    // so it is allocated uninitialized.
    LargeArray<Cell> grid(1);
    int gw = 1;
    {
        const float u = hash_uniform(s.seed, 0, 0, 0), v = hash_uniform(s.seed, 0, 0, 1);
        grid[0].x = jitter(0.0f, float(W), u);
        grid[0].y = jitter(0.0f, float(H), v);
        auto b = std::make_unique<Batch>();
        b->add(grid[0]);
        finish_batch(std::move(b), shade, nullptr, float(1 << P), [](std::size_t) {});
        report(0, 1);
    }
    auto coarse_preview = [&](int level, const LargeArray<Cell>& g, int w, int cell) {
        if (!on_level) return;
        Image img(W, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const Vec3& c =
                    g[std::size_t(y / cell) * std::size_t(w) + std::size_t(x / cell)].colour;
                float* p = img.pixel(x, y);
                p[0] = c.x, p[1] = c.y, p[2] = c.z;
            }
        on_level(level, levels, img);
    };
    coarse_preview(0, grid, 1, 1 << P);
    for (int level = 1; level <= P; ++level) {
        const int cell = 1 << (P - level); // pixels per side of a cell at this level
        const int nw = (W + cell - 1) / cell, nh = (H + cell - 1) / cell;
        LargeArray<Cell> next(std::size_t(nw) * std::size_t(nh));
        for_cells(
            nw, nh, s.tile,
            [&](int cx, int cy, Batch& batch) {
                const Cell& parent =
                    grid[std::size_t(cy / 2) * std::size_t(gw) + std::size_t(cx / 2)];
                Cell& c = next[std::size_t(cy) * std::size_t(nw) + std::size_t(cx)];
                if (int(parent.x) / cell == cx && int(parent.y) / cell == cy) {
                    c = parent;
                    return;
                }
                const float x0 = float(cx * cell), y0 = float(cy * cell);
                c.x = jitter(x0, float(std::min(cell, W - cx * cell)),
                             hash_uniform(s.seed, std::uint64_t(level),
                                          std::uint64_t(cy) << 32 | std::uint64_t(cx), 0));
                c.y = jitter(y0, float(std::min(cell, H - cy * cell)),
                             hash_uniform(s.seed, std::uint64_t(level),
                                          std::uint64_t(cy) << 32 | std::uint64_t(cx), 1));
                batch.add(c);
            },
            [&](std::unique_ptr<Batch> batch) {
                finish_batch(std::move(batch), shade, remote, float(cell),
                             [&, level](std::size_t n) { report(level, n); });
            });
        guard.drain();
        grid = std::move(next);
        gw = nw;
        coarse_preview(level, grid, gw, cell);
    }

    // ---- below pixels: split where the contrast says so ----
    // grid is now the pixel level: one region per pixel. Each pixel keeps its finest grid of
    // cells (4^depth of them, depth < dmax) in the arena of that depth.
    const std::size_t pixels = std::size_t(W) * std::size_t(H);
    for (Cell& c : grid) c.region = true, c.split = false;
    // arena[0] is the pixel grid; deeper arenas are written whole by the split pass before
    // anything reads them, so they are allocated uninitialized.
    LargeArray<Cell> deeper[kMaxDepth + 1];
    Cell* arena[kMaxDepth + 1] = {grid.data()};
    std::vector<std::uint8_t> depth(pixels, 0);
    std::vector<std::uint32_t> offset(pixels);
    for (std::size_t p = 0; p < pixels; ++p) offset[p] = std::uint32_t(p);
    LargeArray<double> sum(pixels * 3);
    for (std::size_t p = 0; p < pixels; ++p)
        for (int k = 0; k < 3; ++k) sum[3 * p + std::size_t(k)] = grid[p].colour[k];
    result.samples_in_pixel.assign(pixels, 1);

    // Depth-d cell (gx, gy) of the whole image: the finest region covering it.
    // (Asked at depth 0 only while deciding depth 0, when every pixel is still one region in
    // place: its own cell of the pixel grid.)
    auto cell_at = [&](int d, int gx, int gy) -> const Cell& {
        if (d == 0) return arena[0][std::size_t(gy) * std::size_t(W) + std::size_t(gx)];
        const std::size_t p = std::size_t(gy >> d) * std::size_t(W) + std::size_t(gx >> d);
        const int dp = depth[p];
        const int shift = d - dp, side = 1 << dp;
        const int sx = (gx & ((1 << d) - 1)) >> shift, sy = (gy & ((1 << d) - 1)) >> shift;
        return arena[dp][offset[p] + std::size_t(sy * side + sx)];
    };
    auto preview_fine = [&](int level) {
        if (!on_level) return;
        Image img(W, H);
        for (std::size_t p = 0; p < pixels; ++p)
            for (int k = 0; k < 3; ++k)
                img.rgb[3 * p + std::size_t(k)] = float(sum[3 * p + std::size_t(k)]);
        on_level(level, levels, img);
    };

    // The pixels that have regions of the current depth, in 4x4 blocks (so that a run of them
    // makes coherent batches); at depth 0 all of them.
    std::vector<std::uint32_t> active;
    active.reserve(pixels);
    for (int by = 0; by < H; by += kBlock)
        for (int bx = 0; bx < W; bx += kBlock)
            for (int y = by; y < std::min(by + kBlock, H); ++y)
                for (int x = bx; x < std::min(bx + kBlock, W); ++x)
                    active.push_back(
                        std::uint32_t(std::size_t(y) * std::size_t(W) + std::size_t(x)));
    constexpr std::size_t kChunk = 256; // pixels per parallel task
    double last_splits = 0.0;           // regions the last depth split (for the estimate)
    // The slab buffers, reused by every slab of every depth (grown when a slab needs more):
    // memory touched once costs its page faults once.
    Slab slab(0);
    for (int d = 0; d < dmax; ++d) { // every level, so the preview sees each
        const int side = 1 << d;
        const bool forced = d < dmin;
        const int level = P + d + 1;
        const bool mitchell = s.refine == RefineRule::mitchell;
        // error: a region of depth d covers 4^-d of its pixel.
        const float limit = s.tolerance * float(1 << (2 * d));
        // Decide, for every region of depth d, from the finished samples of depth d.
        std::vector<std::uint8_t> splits(active.size(), 0);
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, active.size(), kChunk), [&](const auto& r) {
                for (std::size_t a = r.begin(); a != r.end(); ++a) {
                    const std::size_t p = active[a];
                    const int px = int(p % std::size_t(W)), py = int(p / std::size_t(W));
                    Cell* g = &arena[d][offset[p]];
                    bool any = false;
                    for (int sy = 0; sy < side; ++sy)
                        for (int sx = 0; sx < side; ++sx) {
                            Cell& c = g[sy * side + sx];
                            if (!c.region) continue;
                            if (forced) {
                                c.split = any = true;
                                continue;
                            }
                            Vec3 around[9];
                            int n = 0;
                            const int gx = px * side + sx, gy = py * side + sy;
                            for (int oy = -1; oy <= 1; ++oy)
                                for (int ox = -1; ox <= 1; ++ox) {
                                    const int x = gx + ox, y = gy + oy;
                                    if (x < 0 || y < 0 || x >= W * side || y >= H * side) continue;
                                    const Cell& o = cell_at(d, x, y);
                                    around[n++] = mitchell ? o.colour : o.plain;
                                }
                            c.split = mitchell ? diverges(around, n, s.contrast)
                                               : differs(around, n, limit);
                            any |= c.split;
                        }
                    splits[a] = any;
                }
            });
        // The pixels that split, and their next depth's grids (none at the last depth: nothing
        // reads them).
        const bool keep = d + 1 < dmax;
        const std::size_t child_cells = std::size_t(4) << (2 * d);
        std::vector<std::uint32_t> next;
        for (std::size_t a = 0; a < active.size(); ++a)
            if (splits[a]) next.push_back(active[a]);
        std::vector<std::uint32_t> next_offset(next.size());
        for (std::size_t i = 0; i < next.size(); ++i)
            next_offset[i] = std::uint32_t(i * child_cells);
        if (keep) {
            // The one allocation whose size the scene decides: checked, so that a refinement too
            // deep for the machine ends with what it needed rather than the OOM killer.
            require_memory("refining " + std::to_string(next.size()) + " pixels to " +
                               std::to_string(child_cells) + " samples each",
                           next.size() * child_cells * sizeof(Cell));
            deeper[d + 1] = LargeArray<Cell>(next.size() * child_cells);
            arena[d + 1] = deeper[d + 1].data();
        }
        const int cside = 2 * side;
        const float csize = 1.0f / float(cside);           // pixels per side of a child cell
        const double weight = 1.0 / double(cside * cside); // a child's share of its pixel
        // Calls sink(x, y, target, key) for each new sample of split pixel next[i], in the
        // order its sums add them; key is the sample's cell on the whole image's grid of this
        // depth, in Morton order.
        const auto new_samples = [&](std::size_t i, auto&& sink) {
            const std::size_t p = next[i];
            const int px = int(p % std::size_t(W)), py = int(p / std::size_t(W));
            const Cell* g = &arena[d][offset[p]];
            Cell* out = keep ? &arena[d + 1][next_offset[i]] : nullptr;
            for (int sy = 0; sy < side; ++sy)
                for (int sx = 0; sx < side; ++sx) {
                    const Cell& parent = g[sy * side + sx];
                    const bool split = parent.region && parent.split;
                    for (int q = 0; q < 4; ++q) {
                        const int cx = 2 * sx + (q & 1), cy = 2 * sy + (q >> 1);
                        Cell* c = keep ? &out[cy * cside + cx] : nullptr;
                        if (!split) continue;
                        // The child the parent's sample fell in keeps it.
                        if (int((parent.x - float(px)) * float(cside)) == cx &&
                            int((parent.y - float(py)) * float(cside)) == cy)
                            continue;
                        const std::uint64_t gx =
                            std::uint64_t(px) * std::uint64_t(cside) + std::uint64_t(cx);
                        const std::uint64_t gy =
                            std::uint64_t(py) * std::uint64_t(cside) + std::uint64_t(cy);
                        const std::uint64_t cell_key = gy << 32 | gx;
                        const float x =
                            jitter(float(px) + float(cx) * csize, csize,
                                   hash_uniform(s.seed, std::uint64_t(level), cell_key, 0));
                        const float y =
                            jitter(float(py) + float(cy) * csize, csize,
                                   hash_uniform(s.seed, std::uint64_t(level), cell_key, 1));
                        sink(x, y, Target{c, std::uint32_t(p), parent.colour}, morton(gx, gy));
                    }
                }
        };
        // The next depth's grids: each child repeats its parent until its own sample arrives.
        if (keep)
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(0, next.size(), kChunk), [&](const auto& r) {
                    for (std::size_t i = r.begin(); i != r.end(); ++i)
                        copy_down(&arena[d][offset[next[i]]], &arena[d + 1][next_offset[i]], side);
                });
        // The level's samples go in slabs of whole pixels (bounding the memory they take),
        // shaded in batches of neighbours on the image (Morton order across the slab) so that
        // a batch makes coherent packets however sparse the split pixels are, then added to
        // their pixels' sums pixel by pixel, each in its own order: the image does not depend
        // on batches, threads or ranks.
        std::vector<std::uint32_t> count(next.size());
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, next.size(), kChunk), [&](const auto& r) {
                for (std::size_t i = r.begin(); i != r.end(); ++i) {
                    std::uint32_t k = 0;
                    new_samples(i, [&](float, float, const Target&, std::uint64_t) { ++k; });
                    count[i] = k;
                }
            });
        {
            std::uint64_t level_samples = 0;
            for (const std::uint32_t k : count) level_samples += k;
            const double splits = double(level_samples) / 3.0;
            const double regions = d == 0 ? double(pixel_count) : 4.0 * last_splits;
            estimate(d, shaded.load() + level_samples, splits,
                     regions > 0.0 ? splits / regions : 0.0);
            last_splits = splits;
        }
        const auto shade_slab = [&](std::size_t begin, std::size_t end, std::size_t total) {
            std::vector<std::size_t> first(end - begin + 1, 0);
            for (std::size_t i = begin; i < end; ++i)
                first[i - begin + 1] = first[i - begin] + count[i];
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(begin, end, kChunk), [&](const auto& r) {
                    for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        std::size_t k = first[i - begin];
                        new_samples(i, [&](float x, float y, const Target& t, std::uint64_t key) {
                            if (t.cell) t.cell->x = x, t.cell->y = y;
                            slab.x[k] = x, slab.y[k] = y, slab.target[k] = t, slab.key[k] = key;
                            slab.order[k] = std::uint32_t(k);
                            ++k;
                        });
                    }
                });
            // Keys are distinct (one new sample per cell), so the order is the same every run.
            tbb::parallel_sort(
                slab.order.begin(), slab.order.begin() + total,
                [&](std::uint32_t a, std::uint32_t b) { return slab.key[a] < slab.key[b]; });
            const std::size_t batch = remote ? kRemoteBatch : kShadeBatch;
            const std::size_t batches = (total + batch - 1) / batch;
            tbb::parallel_for(
                tbb::blocked_range<std::size_t>(0, batches, 1),
                [&](const auto& r) {
                    for (std::size_t b = r.begin(); b != r.end(); ++b)
                        shade_sorted(slab, b * batch, std::min(total, (b + 1) * batch), shade,
                                     remote, csize,
                                     [&, level](std::size_t n) { report(level, n); });
                },
                tbb::simple_partitioner());
            guard.drain();
            tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, kChunk),
                              [&](const auto& r) {
                                  for (std::size_t i = r.begin(); i != r.end(); ++i)
                                      slab.apply(first[i - begin], first[i - begin + 1], weight,
                                                 sum.data(), result.samples_in_pixel.data());
                              });
        };
        for (std::size_t slab_begin = 0; slab_begin < next.size();) {
            std::size_t slab_end = slab_begin, total = 0;
            while (slab_end < next.size() && (total == 0 || total + count[slab_end] <= kSlab))
                total += count[slab_end++];
            if (slab.x.size() < total) {
                slab = Slab(0); // the old buffers go first
                slab = Slab(total);
            }
            shade_slab(slab_begin, slab_end, total);
            slab_begin = slab_end;
        }
        if (keep)
            for (std::size_t i = 0; i < next.size(); ++i)
                depth[next[i]] = std::uint8_t(d + 1), offset[next[i]] = next_offset[i];
        active = std::move(next);
        preview_fine(level);
    }
    result.samples = shaded;
    result.image = Image(W, H);
    for (std::size_t i = 0; i < pixels * 3; ++i) result.image.rgb[i] = float(sum[i]);
    return result;
}

} // namespace pips
