#include "core/bvh/build.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <optional>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "core/bvh/clip.h"
#include "simd/width.h"

namespace pips::bvh {

namespace {

constexpr int kMedianDepth = 100;
constexpr int kMaxBins = 64;
/// Nodes with more primitives than this bin and partition in parallel. The work is cut into
/// blocks of kBlock primitives whatever the thread count, and block results merge in block
/// order, so the tree does not depend on the scheduling.
constexpr std::uint32_t kParallelSize = 1u << 16;
constexpr std::uint32_t kBlock = 1u << 14;
/// Nodes up to this size bin without clearing the bins first (Bins::add_sparse).
constexpr std::uint32_t kSparseSize = 64;
/// Spatial splits (Stich et al. 2009) are tried where the best object split's children overlap
/// by this fraction of the node's half area (Embree's SPATIAL_ASPLIT_OVERLAP_THRESHOLD, 0.1,
/// kernels/builders/heuristic_spatial_array.h) and by Stich et al.'s alpha = 1e-5 of the root's,
/// so that deep, small nodes do not spend the budget. Spatial bins per axis: Embree's 16.
constexpr float kOverlapOfNode = 0.1f;
constexpr float kOverlapOfRoot = 1e-5f;
constexpr int kSpatialBins = 16;
constexpr std::uint32_t kTriangleBit = 1u << kTriangleKind;

/// One box is one 4-lane row per corner (x, y, z and a spare lane), the width of an SSE register.
using F4 = xsimd::batch<float, xsimd::sse4_2>;
using I4 = xsimd::batch<std::int32_t, xsimd::sse4_2>;

/// A primitive in the builder's working form, 32 bytes: the box corners in lanes 0-2 of two rows,
/// the input index and the kind bit-cast into the spare lanes. Binning and partitioning stream
/// over these, so they are half the size of a PrimRef and load as two aligned rows.
struct alignas(16) Ref {
    float lo[4];
    float hi[4];
};

/// Rows loaded with the spare lane zeroed: it holds integer bits, which as floats are mostly
/// denormals, and denormal arithmetic is slow.
inline F4 load_row(const float* p) {
    const xsimd::batch_bool<float, xsimd::sse4_2> xyz{true, true, true, false};
    return xsimd::select(xyz, F4::load_aligned(p), F4(0.0f));
}
inline F4 empty_lo() {
    return F4(kInf);
}
inline F4 empty_hi() {
    return F4(-kInf);
}
inline AABB to_aabb(const F4& lo, const F4& hi) {
    alignas(16) float l[4], h[4];
    lo.store_aligned(l);
    hi.store_aligned(h);
    return {{l[0], l[1], l[2]}, {h[0], h[1], h[2]}};
}
/// AABB::half_area of a box known to be non-empty, with the same rounding.
inline float half_area(const F4& lo, const F4& hi) {
    alignas(16) float d[4];
    (hi - lo).store_aligned(d);
    return d[0] * d[1] + d[1] * d[2] + d[2] * d[0];
}

/// What a node knows of its primitives before it is split: their bounds, the bounds of their
/// centroids (which place the bins) and the set of kinds present (bit k for kind k). The parent's
/// partition fills it in, so no node makes a pass of its own to find it.
struct Info {
    F4 lo = empty_lo(), hi = empty_hi();
    F4 clo = empty_lo(), chi = empty_hi();
    std::uint32_t kinds = 0;

    void add(const F4& l, const F4& h, const F4& c, std::uint32_t kind_bit) {
        lo = xsimd::min(lo, l), hi = xsimd::max(hi, h);
        clo = xsimd::min(clo, c), chi = xsimd::max(chi, c);
        kinds |= kind_bit;
    }
    void add_centroid(const F4& c, std::uint32_t kind_bit) {
        clo = xsimd::min(clo, c), chi = xsimd::max(chi, c);
        kinds |= kind_bit;
    }
    void merge(const Info& o) {
        lo = xsimd::min(lo, o.lo), hi = xsimd::max(hi, o.hi);
        clo = xsimd::min(clo, o.clo), chi = xsimd::max(chi, o.chi);
        kinds |= o.kinds;
    }
    bool single_kind() const { return std::has_single_bit(kinds); }
};

inline std::uint32_t kind_bit(const Ref& r) {
    return 1u << (std::bit_cast<std::uint32_t>(r.hi[3]) & 31u);
}
inline std::uint32_t index_of(const Ref& r) {
    return std::bit_cast<std::uint32_t>(r.lo[3]);
}
inline AABB box_of(const Ref& r) {
    return {{r.lo[0], r.lo[1], r.lo[2]}, {r.hi[0], r.hi[1], r.hi[2]}};
}
/// r with its box replaced by b (index and kind kept).
inline Ref with_box(Ref r, const AABB& b) {
    for (int k = 0; k < 3; ++k) r.lo[k] = b.lo[k], r.hi[k] = b.hi[k];
    return r;
}
/// AABB::centroid, lane for lane.
inline F4 centroid(const F4& lo, const F4& hi) {
    return (lo + hi) * F4(0.5f);
}

/// Maps centroids to bins on all three axes at once: bin = clamp(int((c - lo) * scale)), with
/// scale 0 on the spare lane and on axes where the centroids do not spread.
struct BinMap {
    F4 origin, scale;
    I4 last;
    float scale_of[3];

    /// The spare lane of every centroid is 0 (load_row), so is that of origin and of each index.
    BinMap(const Info& info, int bins) : origin(info.clo), last(bins - 1) {
        const AABB c = to_aabb(info.clo, info.chi);
        const Vec3 extent = c.diagonal();
        alignas(16) float s[4] = {0, 0, 0, 0};
        for (int k = 0; k < 3; ++k)
            s[k] = extent[k] > 0.0f ? float(bins) * (1.0f - 1e-6f) / extent[k] : 0.0f;
        scale = F4::load_aligned(s);
        std::copy(s, s + 3, scale_of);
    }
    I4 bin(const F4& c) const {
        return xsimd::max(xsimd::min(xsimd::to_int((c - origin) * scale), last), I4(0));
    }
};

/// Per-axis bins of a binned SAH split: bounds as rows, counts apart, and which bins are used.
struct Bins {
    F4 lo[3][kMaxBins], hi[3][kMaxBins];
    std::uint32_t count[3][kMaxBins];
    std::uint64_t used[3]; ///< bit i: bin i holds a primitive (valid after add or add_sparse)

    void clear(int bins) {
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < bins; ++i) {
                lo[k][i] = empty_lo(), hi[k][i] = empty_hi();
                count[k][i] = 0;
            }
    }
    /// Bins refs[0, n) into cleared bins.
    void add(const Ref* refs, std::uint32_t n, const BinMap& map, int bins) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const F4 l = load_row(refs[i].lo), h = load_row(refs[i].hi);
            alignas(16) std::int32_t b[4];
            map.bin(centroid(l, h)).store_aligned(b);
            for (int k = 0; k < 3; ++k) {
                lo[k][b[k]] = xsimd::min(lo[k][b[k]], l);
                hi[k][b[k]] = xsimd::max(hi[k][b[k]], h);
                ++count[k][b[k]];
            }
        }
        for (int k = 0; k < 3; ++k) {
            used[k] = 0;
            for (int i = 0; i < bins; ++i) used[k] |= std::uint64_t(count[k][i] != 0) << i;
        }
    }
    /// The same for a node with few primitives, without clearing: a bin starts at its first
    /// primitive. Most nodes are small, and for them clearing every bin costs more than binning.
    void add_sparse(const Ref* refs, std::uint32_t n, const BinMap& map) {
        used[0] = used[1] = used[2] = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            const F4 l = load_row(refs[i].lo), h = load_row(refs[i].hi);
            alignas(16) std::int32_t b[4];
            map.bin(centroid(l, h)).store_aligned(b);
            for (int k = 0; k < 3; ++k) {
                const std::uint64_t bit = std::uint64_t(1) << b[k];
                if (used[k] & bit) {
                    lo[k][b[k]] = xsimd::min(lo[k][b[k]], l);
                    hi[k][b[k]] = xsimd::max(hi[k][b[k]], h);
                    ++count[k][b[k]];
                } else {
                    lo[k][b[k]] = l, hi[k][b[k]] = h, count[k][b[k]] = 1;
                    used[k] |= bit;
                }
            }
        }
    }
    void merge(const Bins& o, int bins) {
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < bins; ++i) {
                lo[k][i] = xsimd::min(lo[k][i], o.lo[k][i]);
                hi[k][i] = xsimd::max(hi[k][i], o.hi[k][i]);
                count[k][i] += o.count[k][i];
            }
    }
};

/// The cheapest binned split of a node: primitives in bins 0..bin of axis go left.
struct Split {
    int axis = -1, bin = 0;
    float cost = kInf;            ///< sum over both sides of half area times count
    std::uint32_t left_count = 0; ///< primitives that go left
    F4 llo = empty_lo(), lhi = empty_hi(), rlo = empty_lo(), rhi = empty_hi();
};

/// The sweep of Wald 2007 over the used bins only: a split between two used bins costs the same
/// wherever the empty bins between them are cut, and the first such cut (the lowest bin index,
/// as a sweep over all bins would pick) is the used bin on the left.
Split best_split(const Bins& b, const BinMap& map) {
    Split s;
    for (int k = 0; k < 3; ++k) {
        if (map.scale_of[k] == 0.0f) continue;
        int bin[kMaxBins];
        int m = 0;
        for (std::uint64_t u = b.used[k]; u; u &= u - 1) bin[m++] = std::countr_zero(u);
        if (m < 2) continue;
        float right_cost[kMaxBins];
        F4 lo = empty_lo(), hi = empty_hi();
        std::uint32_t count = 0;
        for (int j = m - 1; j > 0; --j) {
            lo = xsimd::min(lo, b.lo[k][bin[j]]), hi = xsimd::max(hi, b.hi[k][bin[j]]);
            count += b.count[k][bin[j]];
            right_cost[j] = half_area(lo, hi) * float(count);
        }
        lo = empty_lo(), hi = empty_hi();
        count = 0;
        for (int j = 0; j < m - 1; ++j) {
            lo = xsimd::min(lo, b.lo[k][bin[j]]), hi = xsimd::max(hi, b.hi[k][bin[j]]);
            count += b.count[k][bin[j]];
            const float cost = half_area(lo, hi) * float(count) + right_cost[j + 1];
            if (cost < s.cost) s.cost = cost, s.axis = k, s.bin = bin[j];
        }
    }
    if (s.axis < 0) return s;
    for (std::uint64_t u = b.used[s.axis]; u; u &= u - 1) {
        const int i = std::countr_zero(u);
        if (i <= s.bin) {
            s.llo = xsimd::min(s.llo, b.lo[s.axis][i]), s.lhi = xsimd::max(s.lhi, b.hi[s.axis][i]);
            s.left_count += b.count[s.axis][i];
        } else {
            s.rlo = xsimd::min(s.rlo, b.lo[s.axis][i]), s.rhi = xsimd::max(s.rhi, b.hi[s.axis][i]);
        }
    }
    return s;
}

/// The same bin computation as Bins::add, so the partition agrees with the counts exactly.
inline bool goes_left(const BinMap& map, const Split& s, const F4& c) {
    alignas(16) std::int32_t b[4];
    map.bin(c).store_aligned(b);
    return b[s.axis] <= s.bin;
}

/// In-place partition of refs[0, n) by the split; left and right receive the centroid bounds and
/// kinds of each side (their bounds come from the bins).
std::uint32_t partition(Ref* refs, std::uint32_t n, const BinMap& map, const Split& s, Info& left,
                        Info& right) {
    std::uint32_t i = 0, j = n;
    for (;;) {
        for (; i < j; ++i) {
            const F4 c = centroid(load_row(refs[i].lo), load_row(refs[i].hi));
            if (!goes_left(map, s, c)) break;
            left.add_centroid(c, kind_bit(refs[i]));
        }
        for (; i < j; --j) {
            const F4 c = centroid(load_row(refs[j - 1].lo), load_row(refs[j - 1].hi));
            if (goes_left(map, s, c)) break;
            right.add_centroid(c, kind_bit(refs[j - 1]));
        }
        if (i >= j) return i;
        // refs[i] goes right and refs[j - 1] left: swap them and account for both.
        std::swap(refs[i], refs[j - 1]);
        left.add_centroid(centroid(load_row(refs[i].lo), load_row(refs[i].hi)), kind_bit(refs[i]));
        right.add_centroid(centroid(load_row(refs[j - 1].lo), load_row(refs[j - 1].hi)),
                           kind_bit(refs[j - 1]));
        ++i, --j;
    }
}

Info info_of(const Ref* refs, std::uint32_t n) {
    Info info;
    for (std::uint32_t i = 0; i < n; ++i) {
        const F4 l = load_row(refs[i].lo), h = load_row(refs[i].hi);
        info.add(l, h, centroid(l, h), kind_bit(refs[i]));
    }
    return info;
}

/// Asks for transparent huge pages on the 2 MiB-aligned part of a buffer about to be filled.
/// The build touches every page of its buffers once, and a 4 KiB page fault is slow (under a
/// hypervisor it was a quarter of the build).
void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t(1) << 21;
    const std::uintptr_t first = (std::uintptr_t(data) + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t last = (std::uintptr_t(data) + bytes) & ~(kHuge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
    (void)data, (void)bytes;
#endif
}

/// An uninitialised array of trivially copyable T, on huge pages where possible.
template <class T>
struct Buffer {
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data;

    explicit Buffer(std::size_t n) {
        constexpr std::size_t kHuge = std::size_t(1) << 21;
        const std::size_t bytes = (n * sizeof(T) + kHuge - 1) & ~(kHuge - 1);
        data.reset(static_cast<T*>(std::aligned_alloc(kHuge, bytes)));
        if (!data) throw std::bad_alloc();
        advise_huge_pages(data.get(), bytes);
    }
    T* get() const { return data.get(); }
};

/// split_triangle of core/bvh/clip.h in SSE rows, for the binning's many cuts: the bounds of
/// triangle v on each side of x[axis] = pos, cut to the reference's box (lo, hi). The vertices'
/// coordinates are below 1e30 in magnitude (the caller's check), so the edges' differences stay
/// finite in float. The box is taken by value: the caller passes its outputs' old values.
inline void split_rows(const F4 v[3], int axis, float pos, const F4 lo, const F4 hi, F4& llo,
                       F4& lhi, F4& rlo, F4& rhi) {
    llo = rlo = empty_lo(), lhi = rhi = empty_hi();
    alignas(16) float c[3][4];
    for (int i = 0; i < 3; ++i) v[i].store_aligned(c[i]);
    const F4 plane(pos);
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const float p = c[i][axis], q = c[j][axis];
        if (p <= pos) llo = xsimd::min(llo, v[i]), lhi = xsimd::max(lhi, v[i]);
        if (p >= pos) rlo = xsimd::min(rlo, v[i]), rhi = xsimd::max(rhi, v[i]);
        if ((p < pos && q > pos) || (p > pos && q < pos)) {
            const F4 x = v[i] + (v[j] - v[i]) * F4((pos - p) / (q - p));
            llo = xsimd::min(llo, x), lhi = xsimd::max(lhi, x);
            rlo = xsimd::min(rlo, x), rhi = xsimd::max(rhi, x);
        }
    }
    alignas(16) float at_axis[4] = {0, 0, 0, 0};
    at_axis[axis] = 1.0f;
    const auto on_axis = F4::load_aligned(at_axis) != F4(0.0f);
    llo = xsimd::max(llo, lo), lhi = xsimd::min(lhi, xsimd::select(on_axis, plane, hi));
    rlo = xsimd::max(rlo, xsimd::select(on_axis, plane, lo)), rhi = xsimd::min(rhi, hi);
}

/// The cheapest spatial split of a node: triangles crossing the plane x[axis] = pos are cut in
/// two, the other references go by their centroid.
struct SpatialSplit {
    int axis = -1;
    float pos = 0.0f;
    float cost = kInf; ///< sum over both sides of half area times count, as Split::cost
    std::uint32_t left = 0, right = 0; ///< references on each side, crossing ones counted twice
};

/// Spatial binning (Stich et al. 2009, section 4): kSpatialBins equal slabs of the node's
/// bounds per axis. A triangle whose box spans several slabs is cut at each slab boundary it
/// crosses (split_triangle), each piece's bounds going to its slab; it enters the count of its
/// first slab and leaves from its last, so a plane's left count is the entries before it and its
/// right count the exits after it. Other kinds are never cut: they bin whole by centroid.
SpatialSplit spatial_find(const Ref* refs, std::uint32_t n, const Info& info,
                          std::span<const TriangleInput> triangles) {
    const AABB node = to_aabb(info.lo, info.hi);
    // Bin bounds as rows and bin indices of all three axes at once, as the object binning does:
    // most references lie in one slab per axis and cost one min and one max, only those that
    // cross a boundary are cut.
    F4 lo[3][kSpatialBins], hi[3][kSpatialBins];
    std::uint32_t enter[3][kSpatialBins] = {}, leave[3][kSpatialBins] = {};
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < kSpatialBins; ++j) lo[k][j] = empty_lo(), hi[k][j] = empty_hi();
    alignas(16) float o[4] = {node.lo.x, node.lo.y, node.lo.z, 0.0f}, sc[4] = {0, 0, 0, 0};
    float scale[3];
    for (int k = 0; k < 3; ++k) {
        const float extent = node.hi[k] - node.lo[k];
        scale[k] = sc[k] = extent > 0.0f ? float(kSpatialBins) * (1.0f - 1e-6f) / extent : 0.0f;
    }
    const F4 origin = F4::load_aligned(o), scale4 = F4::load_aligned(sc);
    const I4 last_bin(kSpatialBins - 1);
    auto bins_of = [&](const F4& x, std::int32_t* b) {
        xsimd::max(xsimd::min(xsimd::to_int((x - origin) * scale4), last_bin), I4(0))
            .store_aligned(b);
    };
    auto plane = [&](int k, int b) {
        return node.lo[k] + (node.hi[k] - node.lo[k]) * (float(b) / float(kSpatialBins));
    };
    auto add = [&](int k, int b, const F4& l, const F4& h) {
        lo[k][b] = xsimd::min(lo[k][b], l), hi[k][b] = xsimd::max(hi[k][b], h);
    };
    auto row = [](const Vec3& p) {
        alignas(16) const float r[4] = {p.x, p.y, p.z, 0.0f};
        return F4::load_aligned(r);
    };
    // Boxes reaching past 1e30 take the double-precision cut (clip.h).
    auto huge = [](const F4& l, const F4& h) {
        return xsimd::any(xsimd::max(xsimd::abs(l), xsimd::abs(h)) > F4(1e30f));
    };
    for (std::uint32_t i = 0; i < n; ++i) {
        const Ref& r = refs[i];
        const F4 l = load_row(r.lo), h = load_row(r.hi);
        alignas(16) std::int32_t first[4], last[4];
        bins_of(l, first), bins_of(h, last);
        const bool splittable = kind_bit(r) == kTriangleBit && index_of(r) < triangles.size();
        if (!splittable) bins_of(centroid(l, h), first);
        for (int k = 0; k < 3; ++k) {
            if (scale[k] == 0.0f) continue;
            if (!splittable || first[k] == last[k]) {
                add(k, first[k], l, h);
                ++enter[k][first[k]], ++leave[k][first[k]];
                continue;
            }
            const TriangleInput& t = triangles[index_of(r)];
            if (!huge(l, h)) {
                alignas(16) const float vf[3][4] = {{t.v0.x, t.v0.y, t.v0.z, 0.0f},
                                                    {t.v1.x, t.v1.y, t.v1.z, 0.0f},
                                                    {t.v2.x, t.v2.y, t.v2.z, 0.0f}};
                const F4 v[3] = {F4::load_aligned(vf[0]), F4::load_aligned(vf[1]),
                                 F4::load_aligned(vf[2])};
                F4 rest_lo = l, rest_hi = h;
                for (int j = first[k]; j < last[k]; ++j) {
                    F4 plo, phi;
                    split_rows(v, k, plane(k, j + 1), rest_lo, rest_hi, plo, phi, rest_lo, rest_hi);
                    add(k, j, plo, phi); // an empty piece (lo > hi) changes no bin
                }
                add(k, last[k], rest_lo, rest_hi);
            } else {
                AABB rest = box_of(r);
                for (int j = first[k]; j < last[k]; ++j) {
                    const AABB cut = rest;
                    AABB piece;
                    split_triangle(t.v0, t.v1, t.v2, k, plane(k, j + 1), cut, piece, rest);
                    if (!piece.is_empty()) add(k, j, row(piece.lo), row(piece.hi));
                }
                if (!rest.is_empty()) add(k, last[k], row(rest.lo), row(rest.hi));
            }
            ++enter[k][first[k]], ++leave[k][last[k]];
        }
    }
    SpatialSplit best;
    for (int k = 0; k < 3; ++k) {
        if (scale[k] == 0.0f) continue;
        float right_area[kSpatialBins];
        std::uint32_t right_count[kSpatialBins];
        F4 acc_lo = empty_lo(), acc_hi = empty_hi();
        std::uint32_t count = 0;
        for (int j = kSpatialBins - 1; j > 0; --j) {
            acc_lo = xsimd::min(acc_lo, lo[k][j]), acc_hi = xsimd::max(acc_hi, hi[k][j]);
            count += leave[k][j];
            right_area[j] = count ? half_area(acc_lo, acc_hi) : 0.0f, right_count[j] = count;
        }
        acc_lo = empty_lo(), acc_hi = empty_hi();
        count = 0;
        for (int j = 1; j < kSpatialBins; ++j) {
            acc_lo = xsimd::min(acc_lo, lo[k][j - 1]), acc_hi = xsimd::max(acc_hi, hi[k][j - 1]);
            count += enter[k][j - 1];
            if (count == 0 || right_count[j] == 0) continue;
            const float cost =
                half_area(acc_lo, acc_hi) * float(count) + right_area[j] * float(right_count[j]);
            if (cost < best.cost) {
                best.axis = k, best.pos = plane(k, j), best.cost = cost;
                best.left = count, best.right = right_count[j];
            }
        }
    }
    return best;
}

inline std::uint32_t block_count(std::uint32_t n) {
    return (n + kBlock - 1) / kBlock;
}

struct Builder {
    const Config& config;
    int bins, max_leaf, min_leaf;
    /// Two buffers of Refs: large nodes partition from one into the other (a stable, parallel
    /// scatter), small nodes in place. Every node knows which buffer holds its range.
    Ref* buffer[2];
    /// Node slots: a subtree whose range may grow to c references (below) owns 2c - 2 slots for
    /// its descendants, so the slot of every node is fixed by the split counts alone, whatever
    /// ran where. Unused slots (below leaves) are dropped when the tree is compacted.
    Node* slots;
    PrimRef* out; ///< the leaf order, written by the leaves at their range's positions
    /// Spatial splits: the triangles the references cut, and the root's half area. Every node
    /// owns its range [begin, end) and room up to `cap` for the duplicates its subtree makes
    /// (cap = end everywhere without spatial splits). A split shares the room left between the
    /// children in proportion to their counts, as Embree does (setExtentedRanges in
    /// kernels/builders/heuristic_spatial_array.h).
    std::span<const TriangleInput> triangles;
    bool spatial = false;
    double root_area = 0.0; ///< in double: a scene of huge coordinates overflows float's

    struct Result {
        int depth;
        std::uint32_t nodes;
    };

    Result leaf(int which, std::uint32_t begin, std::uint32_t end, const Info& info,
                std::uint32_t slot, int depth) {
        const Ref* refs = buffer[which];
        for (std::uint32_t i = begin; i < end; ++i) {
            const Ref& r = refs[i];
            PrimRef& p = out[i];
            p.bounds = {{r.lo[0], r.lo[1], r.lo[2]}, {r.hi[0], r.hi[1], r.hi[2]}};
            p.index = std::bit_cast<std::uint32_t>(r.lo[3]);
            p.kind = std::bit_cast<std::uint32_t>(r.hi[3]);
            p.centroid = p.bounds.centroid();
        }
        slots[slot] = Node::leaf(to_aabb(info.lo, info.hi), begin, int(end - begin),
                                 std::uint32_t(std::countr_zero(info.kinds)));
        return {depth, 1};
    }

    /// The room a node's children get: of the spare room after its references (which end at
    /// `end`), the left child's share by its count; the right range moves up by that share.
    /// Moves only the head of the right range when that is shorter (Embree's
    /// moveExtentedRange): references within a range have no order.
    static std::uint32_t left_room(std::uint32_t begin, std::uint32_t mid, std::uint32_t end,
                                   std::uint32_t cap) {
        if (cap <= end) return 0;
        const std::uint64_t spare = cap - end, nl = mid - begin, n = end - begin;
        return std::uint32_t(spare * nl / n);
    }
    static void move_right(Ref* refs, std::uint32_t mid, std::uint32_t end, std::uint32_t room) {
        if (room == 0) return;
        const std::uint32_t nr = end - mid;
        if (room < nr)
            std::copy(refs + mid, refs + mid + room, refs + end);
        else
            std::copy_backward(refs + mid, refs + end, refs + end + room);
    }

    Result build(int which, std::uint32_t begin, std::uint32_t end, std::uint32_t cap,
                 const Info& info, std::uint32_t slot, std::uint32_t desc, int depth) {
        const std::uint32_t n = end - begin;
        const bool single_kind = info.single_kind();
        if (n == 1 || (single_kind && n <= std::uint32_t(min_leaf)))
            return leaf(which, begin, end, info, slot, depth);

        Info left, right;
        std::uint32_t mid = 0;
        // The right child's range [right_begin, right_end): after mid, past the left child's
        // room, and longer than end - mid by the duplicates of a spatial split.
        std::uint32_t right_begin = 0, right_end = 0;
        int axis = 0;
        bool found = false;
        if (depth < kMedianDepth)
            found = sah_split(which, begin, end, cap, info, left, right, mid, right_begin,
                              right_end, axis, spatial);
        if (!found) {
            if (single_kind && n <= std::uint32_t(max_leaf))
                return leaf(which, begin, end, info, slot, depth);
            Ref* refs = buffer[which];
            if (!single_kind) {
                // Leaves hold one kind: separate the first kind from the rest.
                const std::uint32_t k = kind_bit(refs[begin]);
                mid = std::uint32_t(
                    std::stable_partition(refs + begin, refs + end,
                                          [k](const Ref& r) { return kind_bit(r) == k; }) -
                    refs);
            } else {
                mid = begin + n / 2;
                axis = to_aabb(info.clo, info.chi).largest_axis();
                std::nth_element(
                    refs + begin, refs + mid, refs + end, [axis](const Ref& a, const Ref& b) {
                        return (a.lo[axis] + a.hi[axis]) * 0.5f < (b.lo[axis] + b.hi[axis]) * 0.5f;
                    });
            }
            left = info_of(refs + begin, mid - begin);
            right = info_of(refs + mid, end - mid);
            const std::uint32_t room = left_room(begin, mid, end, cap);
            move_right(refs, mid, end, room);
            right_begin = mid + room, right_end = end + room;
        }
        slots[slot] = Node::inner(to_aabb(info.lo, info.hi), desc, axis);
        const std::uint32_t right_desc = desc + 2 * (right_begin - begin);
        Result l, r;
        auto build_left = [&] {
            l = build(which, begin, mid, right_begin, left, desc, desc + 2, depth + 1);
        };
        auto build_right = [&] {
            r = build(which, right_begin, right_end, cap, right, desc + 1, right_desc, depth + 1);
        };
        if (n > std::uint32_t(config.parallel_threshold)) {
            tbb::parallel_invoke(build_left, build_right);
        } else {
            build_left();
            build_right();
        }
        return {std::max(l.depth, r.depth), 1 + l.nodes + r.nodes};
    }

    /// Finds the cheapest binned split and partitions by it; false when a leaf is cheaper (and
    /// allowed) or when the centroids do not spread (then the caller splits by kind or at the
    /// median). A large node's partition moves its range to the other buffer (`which` flips).
    /// Kept out of line so that the bins are not on the stack of every level of the recursion.
    /// With try_spatial (and room left), a spatial split is tried where the object split's
    /// children overlap, and taken when its SAH is lower (Stich et al. 2009, section 4).
    [[gnu::noinline]] bool sah_split(int& which, std::uint32_t begin, std::uint32_t end,
                                     std::uint32_t cap, const Info& info, Info& left, Info& right,
                                     std::uint32_t& mid, std::uint32_t& right_begin,
                                     std::uint32_t& right_end, int& axis, bool try_spatial) {
        const std::uint32_t n = end - begin;
        const BinMap map(info, bins);
        Ref* refs = buffer[which] + begin;
        const bool parallel = n > kParallelSize;
        std::vector<Bins> block_bins;
        Bins total;
        if (parallel) {
            total.clear(bins);
            block_bins.resize(block_count(n));
            tbb::parallel_for(
                std::uint32_t(0), std::uint32_t(block_bins.size()), [&](std::uint32_t b) {
                    const std::uint32_t first = b * kBlock;
                    block_bins[b].clear(bins);
                    block_bins[b].add(refs + first, std::min(kBlock, n - first), map, bins);
                });
            for (const Bins& b : block_bins) total.merge(b, bins);
            for (int k = 0; k < 3; ++k) {
                total.used[k] = 0;
                for (int i = 0; i < bins; ++i)
                    total.used[k] |= std::uint64_t(total.count[k][i] != 0) << i;
            }
        } else if (n <= kSparseSize) {
            total.add_sparse(refs, n, map);
        } else {
            total.clear(bins);
            total.add(refs, n, map, bins);
        }
        const Split s = best_split(total, map);
        if (s.axis < 0) return false;
        const float area = half_area(info.lo, info.hi);
        SpatialSplit spatial_split;
        if (try_spatial && !parallel && cap > end && (info.kinds & kTriangleBit)) {
            const float overlap =
                to_aabb(s.llo, s.lhi).intersect(to_aabb(s.rlo, s.rhi)).half_area();
            // A node whose float area overflows to inf tries none (overlap < 0.1 * inf).
            if (overlap >= kOverlapOfNode * area && overlap >= kOverlapOfRoot * root_area) {
                const SpatialSplit found = spatial_find(refs, n, info, triangles);
                if (found.cost < s.cost && found.left + found.right - n <= cap - end)
                    spatial_split = found;
            }
        }
        const float best_cost = std::min(s.cost, spatial_split.cost);
        const float split_cost =
            config.traversal_cost + (area > 0.0f ? best_cost / area : float(n));
        if (info.single_kind() && n <= std::uint32_t(max_leaf) && float(n) <= split_cost)
            return false;
        if (spatial_split.axis >= 0) {
            if (spatial_partition(which, begin, end, cap, spatial_split, left, right, mid,
                                  right_begin, right_end)) {
                axis = spatial_split.axis;
                return true;
            }
            // Clipping put every reference on one side: split by objects, over the clipped
            // (tighter, so still conservative) boxes the attempt left behind.
            const Info clipped = info_of(buffer[which] + begin, n);
            return sah_split(which, begin, end, cap, clipped, left, right, mid, right_begin,
                             right_end, axis, false);
        }
        axis = s.axis;
        mid = begin + s.left_count;
        const std::uint32_t room = left_room(begin, mid, end, cap);
        if (parallel) {
            partition_parallel(refs, buffer[1 - which] + begin, n, map, s, block_bins, room, left,
                               right);
            which = 1 - which;
        } else {
            partition(refs, n, map, s, left, right);
            move_right(buffer[which], mid, end, room);
        }
        right_begin = mid + room, right_end = end + room;
        left.lo = s.llo, left.hi = s.lhi, right.lo = s.rlo, right.hi = s.rhi;
        return true;
    }

    /// Applies a spatial split to [begin, end): each triangle crossing the plane becomes its
    /// part on the left (in place) and its part on the right (appended), each with the bounds of
    /// the triangle clipped to the reference's box cut by the plane (clip_triangle), while room
    /// is left; the rest go by centroid. False, with the references all kept (maybe with tighter
    /// boxes), when one side would be empty.
    bool spatial_partition(int which, std::uint32_t begin, std::uint32_t end, std::uint32_t cap,
                           const SpatialSplit& split, Info& left, Info& right, std::uint32_t& mid,
                           std::uint32_t& right_begin, std::uint32_t& right_end) {
        Ref* refs = buffer[which];
        const int k = split.axis;
        const float pos = split.pos;
        std::vector<Ref> right_refs;
        right_refs.reserve(split.right);
        std::uint32_t room = cap - end;
        std::uint32_t w = begin;
        for (std::uint32_t i = begin; i < end; ++i) {
            const Ref r = refs[i];
            if (kind_bit(r) == kTriangleBit && r.lo[k] < pos && r.hi[k] > pos &&
                index_of(r) < triangles.size()) {
                const TriangleInput& t = triangles[index_of(r)];
                AABB lbox = box_of(r), rbox = lbox;
                lbox.hi[k] = pos, rbox.lo[k] = pos;
                const AABB l = clip_triangle(t.v0, t.v1, t.v2, lbox);
                const AABB rr = clip_triangle(t.v0, t.v1, t.v2, rbox);
                const bool in_left = !l.is_empty(), in_right = !rr.is_empty();
                if (in_left && in_right && room > 0) {
                    refs[w++] = with_box(r, l);
                    right_refs.push_back(with_box(r, rr));
                    --room;
                    continue;
                }
                if (in_left != in_right) {
                    if (in_left)
                        refs[w++] = with_box(r, l);
                    else
                        right_refs.push_back(with_box(r, rr));
                    continue;
                }
            }
            if (0.5f * (r.lo[k] + r.hi[k]) < pos)
                refs[w++] = r;
            else
                right_refs.push_back(r);
        }
        std::copy(right_refs.begin(), right_refs.end(), refs + w);
        if (w == begin || right_refs.empty()) return false;
        mid = w;
        const std::uint32_t grown = w + std::uint32_t(right_refs.size());
        left = info_of(refs + begin, mid - begin);
        right = info_of(refs + mid, grown - mid);
        const std::uint32_t share = left_room(begin, mid, grown, cap);
        move_right(refs, mid, grown, share);
        right_begin = mid + share, right_end = grown + share;
        return true;
    }

    /// Stable scatter of src[0, n) into dst: each block's share of either side is known from its
    /// own bins, so every block writes its own slice.
    /// The right side starts `room` after the left one ends (the left child's room).
    static void partition_parallel(const Ref* src, Ref* dst, std::uint32_t n, const BinMap& map,
                                   const Split& s, const std::vector<Bins>& block_bins,
                                   std::uint32_t room, Info& left, Info& right) {
        const std::size_t blocks = block_bins.size();
        std::vector<std::uint32_t> left_at(blocks), right_at(blocks);
        std::uint32_t l = 0, r = s.left_count + room;
        for (std::size_t b = 0; b < blocks; ++b) {
            std::uint32_t in_left = 0;
            for (int i = 0; i <= s.bin; ++i) in_left += block_bins[b].count[s.axis][i];
            left_at[b] = l, right_at[b] = r;
            l += in_left;
            r += std::min(kBlock, n - std::uint32_t(b) * kBlock) - in_left;
        }
        std::vector<Info> lefts(blocks), rights(blocks);
        tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
            const std::uint32_t first = std::uint32_t(b) * kBlock;
            const std::uint32_t last = std::min(n, first + kBlock);
            std::uint32_t li = left_at[b], ri = right_at[b];
            for (std::uint32_t i = first; i < last; ++i) {
                const F4 c = centroid(load_row(src[i].lo), load_row(src[i].hi));
                if (goes_left(map, s, c)) {
                    lefts[b].add_centroid(c, kind_bit(src[i]));
                    dst[li++] = src[i];
                } else {
                    rights[b].add_centroid(c, kind_bit(src[i]));
                    dst[ri++] = src[i];
                }
            }
        });
        for (std::size_t b = 0; b < blocks; ++b) left.merge(lefts[b]), right.merge(rights[b]);
    }
};

/// Copies the used slots into tree.nodes in depth-first order, children allocated as a parent
/// is visited: sibling pairs adjacent, a subtree's pairs after its parent's. With `leaf_refs`
/// (the leaves' positions have gaps, the room spatial splits did not use), the leaves'
/// references are also copied into tree.order in that order and the leaves pointed at them.
void compact(const Node* slots, std::uint32_t count, Tree& tree,
             const PrimRef* leaf_refs = nullptr) {
    tree.nodes.reserve(count);
    advise_huge_pages(tree.nodes.data(), count * sizeof(Node));
    tree.nodes.resize(count);
    std::uint32_t next = 1;
    struct Item {
        std::uint32_t slot, index;
    };
    std::vector<Item> stack = {{0, 0}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        Node node = slots[it.slot];
        if (!node.is_leaf()) {
            const std::uint32_t child_slot = node.first;
            node.first = next;
            next += 2;
            // Right pushed first: the left subtree is laid out before the right one.
            stack.push_back({child_slot + 1, node.first + 1});
            stack.push_back({child_slot, node.first});
        } else if (leaf_refs) {
            const PrimRef* first = leaf_refs + node.first;
            node.first = std::uint32_t(tree.order.size());
            tree.order.insert(tree.order.end(), first, first + node.count());
        }
        tree.nodes[it.index] = node;
    }
}

double root_half_area(const AABB& b) {
    const double x = double(b.hi.x) - b.lo.x, y = double(b.hi.y) - b.lo.y,
                 z = double(b.hi.z) - b.lo.z;
    return x * y + y * z + z * x;
}

} // namespace

Tree build_tree(std::vector<PrimRef> refs, const Config& config,
                std::span<const TriangleInput> triangles) {
    std::erase_if(refs, [](const PrimRef& r) {
        return r.bounds.is_empty() || !std::isfinite(r.bounds.lo.x + r.bounds.lo.y + r.bounds.lo.z +
                                                     r.bounds.hi.x + r.bounds.hi.y + r.bounds.hi.z);
    });
    Tree tree;
    if (refs.empty()) return tree;
    const auto n = std::uint32_t(refs.size());
    // Room for the duplicates of spatial splits: at most the budget's share of n more.
    const bool spatial = config.spatial_splits && !triangles.empty();
    const double budget = spatial ? std::clamp(double(config.spatial_split_budget), 0.0, 4.0) : 0;
    const auto cap = std::uint32_t(
        std::min(double(n) + std::floor(budget * double(n)), double(std::uint32_t(1) << 31)));

    Buffer<Ref> work(cap);
    std::optional<Buffer<Ref>> scratch;
    if (n > kParallelSize) scratch.emplace(cap);
    std::vector<Info> block_info(block_count(n));
    tbb::parallel_for(std::uint32_t(0), std::uint32_t(block_info.size()), [&](std::uint32_t b) {
        const std::uint32_t first = b * kBlock, last = std::min(n, first + kBlock);
        for (std::uint32_t i = first; i < last; ++i) {
            const PrimRef& p = refs[i];
            work.get()[i] = {
                {p.bounds.lo.x, p.bounds.lo.y, p.bounds.lo.z, std::bit_cast<float>(p.index)},
                {p.bounds.hi.x, p.bounds.hi.y, p.bounds.hi.z,
                 std::bit_cast<float>(std::uint32_t(p.kind))}};
        }
        block_info[b] = info_of(work.get() + first, last - first);
    });
    Info root;
    for (const Info& b : block_info) root.merge(b);

    // Leaves hold at most 255 primitives (8 bits of meta): enforced through max_leaf_size.
    Buffer<Node> slots(2 * std::size_t(cap) - 1);
    // Without room every position holds a reference and the leaves write the input's vector.
    std::optional<Buffer<PrimRef>> leaf_refs;
    if (cap > n) leaf_refs.emplace(cap);
    Builder builder{config,
                    std::clamp(config.bins, 2, kMaxBins),
                    std::clamp(config.max_leaf_size, 1, 255),
                    std::max(1, config.min_leaf_size),
                    {work.get(), scratch ? scratch->get() : nullptr},
                    slots.get(),
                    leaf_refs ? leaf_refs->get() : refs.data(),
                    triangles,
                    cap > n,
                    root_half_area(to_aabb(root.lo, root.hi))};
    const Builder::Result result = builder.build(0, 0, n, cap, root, 0, 1, 1);
    tree.primitives = n;
    tree.depth = result.depth;
    if (cap > n) {
        refs = {};
        tree.order.reserve(cap);
        compact(slots.get(), result.nodes, tree, leaf_refs->get());
    } else {
        tree.order = std::move(refs);
        compact(slots.get(), result.nodes, tree);
    }
    return tree;
}

double sah_cost(const Tree& tree, const Config& config) {
    if (tree.nodes.empty()) return 0.0;
    const double root = tree.nodes[0].bounds().half_area();
    if (!(root > 0.0)) return double(tree.nodes[0].is_leaf() ? tree.nodes[0].count() : 0);
    double cost = 0.0;
    for (const Node& n : tree.nodes) {
        const double a = n.bounds().half_area() / root;
        cost += n.is_leaf() ? a * n.count() : a * config.traversal_cost;
    }
    return cost;
}

} // namespace pips::bvh
