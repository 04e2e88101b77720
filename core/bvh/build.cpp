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

inline std::uint32_t block_count(std::uint32_t n) {
    return (n + kBlock - 1) / kBlock;
}

struct Builder {
    const Config& config;
    int bins, max_leaf, min_leaf;
    /// Two buffers of Refs: large nodes partition from one into the other (a stable, parallel
    /// scatter), small nodes in place. Every node knows which buffer holds its range.
    Ref* buffer[2];
    /// Node slots: a subtree over n primitives owns 2n - 2 slots for its descendants, so the
    /// slot of every node is fixed by the split counts alone, whatever ran where. Unused slots
    /// (below leaves) are dropped when the tree is compacted.
    Node* slots;
    PrimRef* out; ///< the leaf order, written by the leaves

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

    Result build(int which, std::uint32_t begin, std::uint32_t end, const Info& info,
                 std::uint32_t slot, std::uint32_t desc, int depth) {
        const std::uint32_t n = end - begin;
        const bool single_kind = info.single_kind();
        if (n == 1 || (single_kind && n <= std::uint32_t(min_leaf)))
            return leaf(which, begin, end, info, slot, depth);

        Info left, right;
        std::uint32_t mid = 0;
        int axis = 0;
        bool found = false;
        if (depth < kMedianDepth)
            found = sah_split(which, begin, end, info, left, right, mid, axis);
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
        }
        slots[slot] = Node::inner(to_aabb(info.lo, info.hi), desc, axis);
        const std::uint32_t right_desc = desc + 2 * (mid - begin);
        Result l, r;
        if (n > std::uint32_t(config.parallel_threshold)) {
            tbb::parallel_invoke(
                [&] { l = build(which, begin, mid, left, desc, desc + 2, depth + 1); },
                [&] { r = build(which, mid, end, right, desc + 1, right_desc, depth + 1); });
        } else {
            l = build(which, begin, mid, left, desc, desc + 2, depth + 1);
            r = build(which, mid, end, right, desc + 1, right_desc, depth + 1);
        }
        return {std::max(l.depth, r.depth), 1 + l.nodes + r.nodes};
    }

    /// Finds the cheapest binned split and partitions by it; false when a leaf is cheaper (and
    /// allowed) or when the centroids do not spread (then the caller splits by kind or at the
    /// median). A large node's partition moves its range to the other buffer (`which` flips).
    /// Kept out of line so that the bins are not on the stack of every level of the recursion.
    [[gnu::noinline]] bool sah_split(int& which, std::uint32_t begin, std::uint32_t end,
                                     const Info& info, Info& left, Info& right, std::uint32_t& mid,
                                     int& axis) {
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
        const float split_cost = config.traversal_cost + (area > 0.0f ? s.cost / area : float(n));
        if (info.single_kind() && n <= std::uint32_t(max_leaf) && float(n) <= split_cost)
            return false;
        axis = s.axis;
        mid = begin + s.left_count;
        if (parallel) {
            partition_parallel(refs, buffer[1 - which] + begin, n, map, s, block_bins, left, right);
            which = 1 - which;
        } else {
            partition(refs, n, map, s, left, right);
        }
        left.lo = s.llo, left.hi = s.lhi, right.lo = s.rlo, right.hi = s.rhi;
        return true;
    }

    /// Stable scatter of src[0, n) into dst: each block's share of either side is known from its
    /// own bins, so every block writes its own slice.
    static void partition_parallel(const Ref* src, Ref* dst, std::uint32_t n, const BinMap& map,
                                   const Split& s, const std::vector<Bins>& block_bins, Info& left,
                                   Info& right) {
        const std::size_t blocks = block_bins.size();
        std::vector<std::uint32_t> left_at(blocks), right_at(blocks);
        std::uint32_t l = 0, r = s.left_count;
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
/// is visited: sibling pairs adjacent, a subtree's pairs after its parent's.
void compact(const Node* slots, std::uint32_t count, Tree& tree) {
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
        }
        tree.nodes[it.index] = node;
    }
}

} // namespace

Tree build_tree(std::vector<PrimRef> refs, const Config& config) {
    std::erase_if(refs, [](const PrimRef& r) {
        return r.bounds.is_empty() || !std::isfinite(r.bounds.lo.x + r.bounds.lo.y + r.bounds.lo.z +
                                                     r.bounds.hi.x + r.bounds.hi.y + r.bounds.hi.z);
    });
    Tree tree;
    if (refs.empty()) return tree;
    const auto n = std::uint32_t(refs.size());

    Buffer<Ref> work(n);
    std::optional<Buffer<Ref>> scratch;
    if (n > kParallelSize) scratch.emplace(n);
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
    Buffer<Node> slots(2 * std::size_t(n) - 1);
    Builder builder{config,
                    std::clamp(config.bins, 2, kMaxBins),
                    std::clamp(config.max_leaf_size, 1, 255),
                    std::max(1, config.min_leaf_size),
                    {work.get(), scratch ? scratch->get() : nullptr},
                    slots.get(),
                    refs.data()};
    const Builder::Result result = builder.build(0, 0, n, root, 0, 1, 1);
    tree.order = std::move(refs);
    tree.depth = result.depth;
    compact(slots.get(), result.nodes, tree);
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
