#pragma once
// CSG on packets: the span evaluator of csg.h for K rays at once, with fixed-capacity span lists
// per lane in SoA. Lanes whose lists would overflow are traced again by the scalar evaluator
// (csg::intersect1 / occluded1, the oracle), so a result is never silently truncated.

#include <bit>
#include <cstdint>
#include <memory>

#include "core/geometry/csg.h"
#include "core/geometry/csg_list.h"

namespace pips::csg {

/// Spans (and surface hits) per lane per node of the packet evaluator.
inline constexpr int kSpanCapacity = 8;
/// Lanes that need operator sweeps nested deeper than this are traced by the scalar evaluator:
/// the packet evaluator keeps two lists per nested sweep on the stack (about 9 KB each at
/// K = 16). Nodes whose result is one operand's (settle) cost no nesting.
inline constexpr int kMaxPacketDepth = 48;

template <int K>
struct CsgHitK {
    vbool<K> hit;
    vfloat<K> t;
    Vec3v<K> n;               ///< unit, out of the constructed volume
    vint<K> leaf, prim;       ///< as Boundary
    vbool<K> scalar_fallback; ///< lanes that overflowed and were traced by intersect1
};

namespace packet {

/// The lanes whose segment [tmin, tmax] meets the box (as the scalar skip test, lane by lane).
template <int K>
vbool<K> segment_meets(const AABB& b, const RayK<K>& ray) {
    using F = vfloat<K>;
    vbool<K> ok = !(F(0.0f) > F(0.0f));
    if (b.is_empty()) return !ok;
    F t0 = ray.tmin, t1 = ray.tmax;
    for (int k = 0; k < 3; ++k) {
        const F o = ray.org[k], d = ray.dir[k];
        const vbool<K> flat = d == F(0.0f);
        ok = ok & !(flat & ((o < F(b.lo[k])) | (o > F(b.hi[k]))));
        const F a = (F(b.lo[k]) - o) / d, c = (F(b.hi[k]) - o) / d;
        F lo = min(a, c), hi = max(a, c);
        lo = lo - abs(lo) * F(4e-7f);
        hi = hi + abs(hi) * F(4e-7f);
        t0 = select(flat, t0, max(t0, lo));
        t1 = select(flat, t1, min(t1, hi));
    }
    return ok & (t0 <= t1);
}

/// What one packet evaluation needs besides the node: the rays, how subtrees are culled (reach
/// holds each node's reachable lanes under Culling::leaf_bounds; null: node bounds) and counters.
template <int K>
struct Walk {
    const Tree& tree;
    const RayK<K>& ray;
    const std::uint32_t* reach;
    EvalCounters* counters;

    vbool<K> reach_of(std::int32_t node, const vbool<K>& active) const {
        return active & (reach ? lane_mask<K>(reach[node])
                               : segment_meets<K>(tree.nodes()[std::size_t(node)].bounds, ray));
    }
};

/// The lanes of every node that the lanes' segments reach under Culling::leaf_bounds, as
/// scalar reachable1 decides it for one ray: leaf boxes slab-tested, then one pass over the
/// nodes in the order they were made (operands first).
template <int K>
void reachable(const Tree& tree, const RayK<K>& ray, std::uint32_t active, std::uint32_t* reach) {
    using F = vfloat<K>;
    // The leaf boxes are slab-tested with the direction's reciprocals (one division per axis,
    // not six per box) and twice segment_meets' widening, to cover the extra rounding of the
    // product: never a box that segment_meets would meet is missed. Lanes whose direction has a
    // component so small that its reciprocal overflows send the packet to segment_meets.
    F inv[3];
    vbool<K> flat[3], exact = F(0.0f) == F(0.0f);
    for (int k = 0; k < 3; ++k) {
        flat[k] = ray.dir[k] == F(0.0f);
        inv[k] = F(1.0f) / ray.dir[k];
        exact = exact & (flat[k] | is_finite(inv[k]));
    }
    const bool fast = all(exact);
    auto leaf_meets = [&](const AABB& b) -> vbool<K> {
        if (!fast) return segment_meets<K>(b, ray);
        vbool<K> ok = F(0.0f) == F(0.0f);
        F t0 = ray.tmin, t1 = ray.tmax;
        for (int k = 0; k < 3; ++k) {
            const F o = ray.org[k], lo(b.lo[k]), hi(b.hi[k]);
            ok = ok & !(flat[k] & ((o < lo) | (o > hi)));
            const F a = (lo - o) * inv[k], c = (hi - o) * inv[k];
            F near = min(a, c), far = max(a, c);
            near = near - abs(near) * F(8e-7f);
            far = far + abs(far) * F(8e-7f);
            t0 = select(flat[k], t0, max(near, t0));
            t1 = select(flat[k], t1, min(far, t1));
        }
        return ok & (t0 <= t1);
    };
    // First the whole packet against W leaves at a time, by interval arithmetic over the
    // active lanes' origins and reciprocals (an empty result means no lane meets the box); only
    // the leaves that pass are tested lane by lane. Needs finite reciprocals on every lane.
    const std::size_t nl = tree.leaves().size(), groups = (nl + W - 1) / W;
    std::uint32_t pass_small[16];
    std::unique_ptr<std::uint32_t[]> pass_big;
    std::uint32_t* pass =
        groups <= 16 ? pass_small : (pass_big.reset(new std::uint32_t[groups]), pass_big.get());
    const vbool<K> on = lane_mask<K>(active);
    bool beam = fast;
    for (int k = 0; k < 3; ++k) beam = beam && none(on & flat[k]);
    if (beam) {
        using L = vfloat<W>;
        float omin[3], omax[3], imin[3], imax[3];
        for (int k = 0; k < 3; ++k) {
            omin[k] = reduce_min(select(on, ray.org[k], F(kInf)));
            omax[k] = reduce_max(select(on, ray.org[k], F(-kInf)));
            imin[k] = reduce_min(select(on, inv[k], F(kInf)));
            imax[k] = reduce_max(select(on, inv[k], F(-kInf)));
        }
        const float tmin = reduce_min(select(on, ray.tmin, F(kInf)));
        const float tmax = reduce_max(select(on, ray.tmax, F(-kInf)));
        for (std::size_t g = 0; g < groups; ++g) {
            L enter(tmin), leave(tmax);
            vbool<W> ok = L(0.0f) == L(0.0f);
            for (int k = 0; k < 3; ++k) {
                const L lo = load_unaligned<W>(tree.leaf_box(k) + g * W);
                const L hi = load_unaligned<W>(tree.leaf_box(k + 3) + g * W);
                ok = ok & (lo <= hi);
                const L d[4] = {lo - L(omax[k]), lo - L(omin[k]), hi - L(omax[k]), hi - L(omin[k])};
                L near(kInf), far(-kInf);
                for (const L& x : d) {
                    const L p = x * L(imin[k]), q = x * L(imax[k]);
                    near = min(near, min(p, q));
                    far = max(far, max(p, q));
                }
                enter = max(enter, near - abs(near) * L(8e-7f));
                leave = min(leave, far + abs(far) * L(8e-7f));
            }
            pass[g] = movemask(ok & (enter <= leave));
        }
    } else {
        for (std::size_t g = 0; g < groups; ++g) pass[g] = ~0u;
    }
    const std::vector<Node>& nodes = tree.nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Node& n = nodes[i];
        switch (n.op) {
        case Op::leaf: {
            const std::size_t l = std::size_t(n.a);
            reach[i] = ((pass[l / W] >> (l % W)) & 1u) && !n.bounds.is_empty()
                           ? active & movemask(leaf_meets(n.bounds))
                           : 0u;
            break;
        }
        case Op::unite:
            reach[i] = reach[n.a] | reach[n.b];
            break;
        case Op::subtract:
            reach[i] = reach[n.a];
            break;
        default: {
            const std::uint32_t both = reach[n.a] & reach[n.b];
            reach[i] = both ? both & movemask(segment_meets<K>(n.bounds, ray)) : 0u;
            break;
        }
        }
    }
}

/// Walks down from node while its result is one operand's for every active lane: a difference
/// or union whose right operand no lane reaches is its left operand, a union whose left operand
/// no lane reaches its right one. Returns the node that needs evaluating (-1: none, no lane
/// reaches anything), with active narrowed to the lanes that reach it and, for a union, ra / rb
/// the lanes reaching each operand (for a difference rb only). tested: active already holds
/// only lanes that reach node.
template <int K>
std::int32_t settle(const Walk<K>& w, std::int32_t node, vbool<K>& active, bool tested,
                    vbool<K>& ra, vbool<K>& rb) {
    for (;;) {
        const Node& n = w.tree.nodes()[std::size_t(node)];
        if (!tested) active = w.reach_of(node, active);
        if (none(active)) return -1;
        if (n.op == Op::leaf || n.op == Op::intersect) return node;
        rb = w.reach_of(n.b, active);
        if (none(rb)) {
            node = n.a, tested = false;
            continue;
        }
        if (n.op == Op::unite) {
            ra = w.reach_of(n.a, active);
            if (none(ra)) {
                node = n.b, active = rb, tested = true;
                continue;
            }
        }
        return node;
    }
}

template <int K, int C>
void evaluate(const Walk<K>& w, std::int32_t node, vbool<K> active, bool tested, List<K, C>& out,
              int level);

/// Both operands of operator node n for the lanes active (ra, rb from settle). The right
/// operand of a difference or intersection only for lanes whose left one is not empty.
template <int K, int C>
void evaluate_operands(const Walk<K>& w, const Node& n, const vbool<K>& active, const vbool<K>& ra,
                       const vbool<K>& rb, List<K, C>& a, List<K, C>& b, int level) {
    if (n.op == Op::unite) {
        evaluate<K, C>(w, n.a, ra, true, a, level);
        evaluate<K, C>(w, n.b, rb, true, b, level);
        return;
    }
    evaluate<K, C>(w, n.a, active, false, a, level);
    const vbool<K> a_some = float_mask((a.n > vint<K>(0)) | (a.np > vint<K>(0))) | a.overflow;
    if (n.op == Op::subtract)
        evaluate<K, C>(w, n.b, rb & a_some, true, b, level);
    else
        evaluate<K, C>(w, n.b, active & a_some, false, b, level);
}

template <int K>
void count_leaf(const Walk<K>& w, const vbool<K>& active) {
    if (!w.counters) return;
    w.counters->leaf_tests += std::uint64_t(count(active));
    ++w.counters->packet_leaf_tests;
}

/// A union group (Tree::union_group) in one pass over its leaves, under Culling::leaf_bounds:
/// there each leaf's lanes are the same with or without the unions above it (a union reaches
/// the lanes of either operand), so the group evaluates every leaf for exactly the lanes that
/// the unions' sweeps would, and merges their spans as the sweeps do. Returns false for other
/// nodes (and under node bounds).
template <int K, int C>
bool group_of(const Walk<K>& w, std::int32_t node, const vbool<K>& active, List<K, C>& out) {
    int size;
    const std::int32_t* group = w.tree.union_group(node, size);
    if (!group || !w.reach) return false;
    const auto lanes = [&](std::int32_t leaf_node) {
        const vbool<K> on = w.reach_of(leaf_node, active);
        if (any(on)) count_leaf<K>(w, on);
        return on;
    };
    group_list<K, C>(w.tree, group, size, w.ray, lanes, out);
    if (w.counters) ++w.counters->combines;
    return true;
}

/// The spans of node for the lanes active. Nested operator sweeps deeper than kMaxPacketDepth
/// mark their lanes as overflowing (they are traced again by the scalar evaluator).
template <int K, int C>
void evaluate(const Walk<K>& w, std::int32_t node, vbool<K> active, bool tested, List<K, C>& out,
              int level) {
    vbool<K> ra = active, rb = active;
    node = settle<K>(w, node, active, tested, ra, rb);
    if (node < 0) {
        clear(out);
        return;
    }
    const Node& n = w.tree.nodes()[std::size_t(node)];
    if (n.op == Op::leaf) {
        count_leaf<K>(w, active);
        leaf_list<K, C>(w.tree.leaves()[std::size_t(n.a)], n.a, w.ray, active, out);
        return;
    }
    if (group_of<K, C>(w, node, active, out)) return;
    if (level >= kMaxPacketDepth) {
        clear(out);
        out.overflow = active;
        return;
    }
    List<K, C> a, b;
    evaluate_operands<K, C>(w, n, active, ra, rb, a, b, level + 1);
    if (w.counters) ++w.counters->combines;
    if (!combine_trivial<K, C>(n.op, a, b, out)) combine<K, C>(n.op, a, b, w.ray, out);
}

/// Whether a list has a span end or surface hit in (tmin, tmax].
template <int K, int C>
vbool<K> any_in(const List<K, C>& l, const vfloat<K>& tmin, const vfloat<K>& tmax) {
    vbool<K> hit = tmin > tmin;
    for (int c = 0; c < C; ++c) {
        const vbool<K> slot = less<K>(vint<K>(c), l.n);
        if (none(slot)) break;
        hit = hit | (slot & (((l.t0[c] > tmin) & (l.t0[c] <= tmax)) |
                             ((l.t1[c] > tmin) & (l.t1[c] <= tmax))));
    }
    for (int c = 0; c < C; ++c) {
        const vbool<K> slot = less<K>(vint<K>(c), l.np);
        if (none(slot)) break;
        hit = hit | (slot & (l.pt[c] > tmin) & (l.pt[c] <= tmax));
    }
    return hit;
}

/// The sweep of combine() for the root of an any-hit query: it writes no list, only whether
/// the combined state changes at some t in (tmin, tmax] (or a surface hit survives there), and
/// a lane stops at its first such change or once its events pass tmax.
template <int K, int C>
vbool<K> combine_any(Op op, const List<K, C>& a, const List<K, C>& b, const vfloat<K>& tmin,
                     const vfloat<K>& tmax) {
    using F = vfloat<K>;
    using I = vint<K>;
    const I na = a.n + a.n, nb = b.n + b.n;
    const int ua = a.slots, ub = b.slots;
    I ia(0), ib(0);
    const vbool<K> none_mask = F(0.0f) > F(0.0f);
    vbool<K> in_a = none_mask, in_b = none_mask, in = none_mask, hit = none_mask, done = none_mask;
    for (;;) {
        const vbool<K> has_a = less<K>(ia, na) & !done, has_b = less<K>(ib, nb) & !done;
        const vbool<K> has = has_a | has_b;
        if (none(has)) break;
        vbool<K> at_a, at_b, now;
        const F t =
            merge_step<K, C>(op, a, b, ua, ub, has_a, has_b, ia, ib, in_a, in_b, at_a, at_b, now);
        const vbool<K> change = has & ((now & !in) | (in & !now));
        hit = hit | (change & (t > tmin) & (t <= tmax));
        done = hit | (has & (t > tmax));
        in = now;
    }
    const bool keep_inside = op == Op::intersect;
    for (int c = 0; c < C; ++c) {
        const vbool<K> live = less<K>(vint<K>(c), a.np) & !hit;
        if (none(live)) break;
        const vbool<K> ins = inside(b, a.pt[c]);
        hit = hit | (live & (keep_inside ? ins : !ins) & (a.pt[c] > tmin) & (a.pt[c] <= tmax));
    }
    if (op == Op::subtract) return hit;
    for (int c = 0; c < C; ++c) {
        const vbool<K> live = less<K>(vint<K>(c), b.np) & !hit;
        if (none(live)) break;
        const vbool<K> ins = inside(a, b.pt[c]);
        hit = hit | (live & (keep_inside ? ins : !ins) & (b.pt[c] > tmin) & (b.pt[c] <= tmax));
    }
    return hit;
}

/// Whether the tree's volume has a boundary in each lane's (tmin, tmax]; lanes whose lists
/// overflow are added to overflow (their answer is not to be trusted).
template <int K, int C>
vbool<K> evaluate_any(const Walk<K>& w, std::int32_t node, vbool<K> active, vbool<K>& overflow) {
    vbool<K> ra = active, rb = active;
    node = settle<K>(w, node, active, false, ra, rb);
    if (node < 0) return active & !active;
    const Node& n = w.tree.nodes()[std::size_t(node)];
    List<K, C> a, b;
    if (n.op == Op::leaf) {
        count_leaf<K>(w, active);
        leaf_list<K, C>(w.tree.leaves()[std::size_t(n.a)], n.a, w.ray, active, a);
        overflow = overflow | a.overflow;
        return any_in<K, C>(a, w.ray.tmin, w.ray.tmax);
    }
    evaluate_operands<K, C>(w, n, active, ra, rb, a, b, 1);
    overflow = overflow | a.overflow | b.overflow;
    if (w.counters) ++w.counters->combines;
    return combine_any<K, C>(n.op, a, b, w.ray.tmin, w.ray.tmax);
}

/// Node lane bits on the stack for small trees.
struct ReachBuffer {
    std::uint32_t small[256];
    std::unique_ptr<std::uint32_t[]> big;

    std::uint32_t* get(std::size_t n) {
        if (n <= 256) return small;
        big.reset(new std::uint32_t[n]);
        return big.get();
    }
};

/// The scalar normal of a boundary reference on one lane's ray.
inline Vec3 boundary_normal(const Tree& tree, std::int32_t code, std::int32_t prim,
                            const Ray& ray) {
    const Leaf& l = tree.leaves()[std::size_t(code >> 2)];
    Vec3 n;
    if (l.kind == LeafKind::mesh || l.kind == LeafKind::surface) {
        const TriangleInput& t = l.triangles[std::size_t(prim)];
        n = triangle_normal(t);
    } else {
        n = analytic_normal(l, ray, (code & 2) != 0);
    }
    return (code & 1) ? -n : n;
}

/// The reachable lanes of every node (in buffer) under Culling::leaf_bounds, or null for
/// Culling::node_bounds: what a Walk of the lanes live needs.
template <int K>
std::uint32_t* reach_of(const Tree& tree, const RayK<K>& ray, const vbool<K>& live,
                        ReachBuffer& buffer) {
    if (tree.culling() != Culling::leaf_bounds) return nullptr;
    const std::uint32_t bits = movemask(live & segment_meets<K>(tree.bounds(), ray));
    std::uint32_t* reach = buffer.get(tree.nodes().size());
    if (bits)
        reachable<K>(tree, ray, bits, reach);
    else
        reach[tree.root()] = 0;
    return reach;
}

/// The product of pass(leaf, prim) over the boundaries of one lane's spans and surface hits
/// that lie in (tmin, tmax]; each array holds K lanes per slot.
template <int K, class Pass>
Vec3 lane_passes(const float* t, const std::int32_t* code, const std::int32_t* prim, int n,
                 int lane, float tmin, float tmax, Pass& pass) {
    Vec3 through{1, 1, 1};
    for (int c = 0; c < n; ++c) {
        const std::size_t j = std::size_t(c) * K + std::size_t(lane);
        if (t[j] > tmin && t[j] <= tmax) through = through * pass(code[j] >> 2, prim[j]);
    }
    return through;
}

} // namespace packet

/// Closest hit of K rays; inactive lanes are misses. C is the per-lane capacity (small values
/// are for testing the fallback).
template <int K, int C = kSpanCapacity>
CsgHitK<K> intersect(const Tree& tree, const RayK<K>& ray, const vbool<K>& active,
                     EvalCounters* counters = nullptr) {
    using F = vfloat<K>;
    using I = vint<K>;
    CsgHitK<K> h;
    h.hit = F(0.0f) > F(0.0f);
    h.scalar_fallback = h.hit;
    h.t = F(kInf);
    h.n = {F(0.0f), F(0.0f), F(0.0f)};
    h.leaf = I(-1), h.prim = I(-1);
    const vbool<K> live = active & finite_rays<K>(ray);
    if (tree.nodes().empty() || none(live)) return h;
    packet::List<K, C> l;
    packet::ReachBuffer buffer;
    const packet::Walk<K> walk{tree, ray, packet::reach_of<K>(tree, ray, live, buffer), counters};
    packet::evaluate<K, C>(walk, tree.root(), live, false, l, 0);
    // First span boundary in (tmin, tmax], then surface hits: lower (leaf, prim) wins ties.
    I code(-1), prim(-1);
    vbool<K> found = h.hit;
    for (int c = 0; c < C; ++c) {
        const vbool<K> slot = live & packet::less<K>(I(c), l.n);
        if (none(slot)) break;
        for (int e = 0; e < 2; ++e) {
            const F t = e ? l.t1[c] : l.t0[c];
            const vbool<K> take = slot & (t > ray.tmin) & (t <= ray.tmax) & (t < h.t);
            h.t = select(take, t, h.t);
            code = select(take, e ? l.c1[c] : l.c0[c], code);
            prim = select(take, e ? l.p1[c] : l.p0[c], prim);
            found = found | take;
        }
    }
    vbool<K> point = h.hit;
    for (int c = 0; c < C; ++c) {
        const vbool<K> slot = live & packet::less<K>(I(c), l.np);
        if (none(slot)) break;
        const F t = l.pt[c];
        const I leaf = l.pc[c] >> 2, best = code >> 2;
        const vbool<K> tie = point & (t == h.t) &
                             (packet::less<K>(leaf, best) |
                              (float_mask(leaf == best) & packet::less<K>(l.pp[c], prim)));
        const vbool<K> take = slot & (t > ray.tmin) & (t <= ray.tmax) & ((t < h.t) | tie);
        h.t = select(take, t, h.t);
        code = select(take, l.pc[c], code);
        prim = select(take, l.pp[c], prim);
        found = found | take;
        point = point | take;
    }
    h.hit = found & !l.overflow;
    h.leaf = select(h.hit, code >> 2, I(-1));
    h.prim = select(h.hit, prim, I(-1));
    h.t = select(h.hit, h.t, F(kInf));
    h.scalar_fallback = live & l.overflow;
    const std::uint32_t hits = movemask(h.hit), redo = movemask(h.scalar_fallback);
    if (!(hits | redo)) return h;
    // Normals of analytic leaves K lanes at a time, one hit leaf after another (the scalar
    // leaf kernel's numbers lane by lane); triangles' and overflowing lanes one ray at a time.
    alignas(64) std::int32_t cd[K];
    store(cd, code);
    std::uint32_t unresolved = hits, one_by_one = redo;
    Vec3v<K> normal{F(0.0f), F(0.0f), F(0.0f)};
    while (unresolved) {
        const std::int32_t leaf = cd[std::countr_zero(unresolved)] >> 2;
        const std::uint32_t same = unresolved & movemask(float_mask((code >> 2) == I(leaf)));
        unresolved &= ~same;
        const Leaf& l = tree.leaves()[std::size_t(leaf)];
        if (l.kind == LeafKind::mesh || l.kind == LeafKind::surface) {
            one_by_one |= same;
            continue;
        }
        const ShapeSpan<K> s = packet::analytic_span_k<K>(l, ray);
        const vbool<K> exit = float_mask((code & I(2)) == I(2));
        const vbool<K> flip = float_mask((code & I(1)) == I(1));
        Vec3v<K> m = transform_normal<K>(l.world_to_object, select(exit, s.n1, s.n0));
        m = select(flip, -m, m);
        normal = select(lane_mask<K>(same), normalize_scaled(m), normal);
    }
    h.n = normal;
    if (!one_by_one) return h;
    Ray rays[K];
    split_rays<K>(ray, rays);
    alignas(64) float t[K], nx[K], ny[K], nz[K];
    alignas(64) std::int32_t lf[K], pr[K];
    store(t, h.t), store(lf, h.leaf), store(pr, h.prim);
    store(nx, normal.x), store(ny, normal.y), store(nz, normal.z);
    std::uint32_t hit_bits = hits;
    for (int i = 0; i < K; ++i) {
        if (!(one_by_one >> i & 1)) continue;
        if (hits >> i & 1) {
            const Vec3 n = normalize_scaled(packet::boundary_normal(tree, cd[i], pr[i], rays[i]));
            nx[i] = n.x, ny[i] = n.y, nz[i] = n.z;
        } else if (redo >> i & 1) {
            const CsgHit s = intersect1(tree, rays[i], counters);
            if (s.hit) {
                t[i] = s.at.t, lf[i] = s.at.leaf, pr[i] = s.at.prim;
                nx[i] = s.at.n.x, ny[i] = s.at.n.y, nz[i] = s.at.n.z;
                hit_bits |= 1u << i;
            }
        }
    }
    h.hit = lane_mask<K>(hit_bits);
    h.t = load<K>(t), h.leaf = load<K>(lf), h.prim = load<K>(pr);
    h.n = {load<K>(nx), load<K>(ny), load<K>(nz)};
    return h;
}

/// Any hit of K rays in (tmin, tmax]; interior leaf boundaries never count. The operands of
/// the topmost sweep are evaluated in full; that sweep stops per lane at the first change of
/// the combined state in the interval, and no normal is computed.
template <int K, int C = kSpanCapacity>
vbool<K> occluded(const Tree& tree, const RayK<K>& ray, const vbool<K>& active,
                  EvalCounters* counters = nullptr) {
    const vbool<K> live = active & finite_rays<K>(ray);
    if (tree.nodes().empty() || none(live)) return live & !live;
    packet::ReachBuffer buffer;
    const packet::Walk<K> walk{tree, ray, packet::reach_of<K>(tree, ray, live, buffer), counters};
    vbool<K> overflow = live & !live;
    vbool<K> hit = live & packet::evaluate_any<K, C>(walk, tree.root(), live, overflow);
    const std::uint32_t redo = movemask(live & overflow);
    if (!redo) return hit;
    std::uint32_t bits = movemask(hit & !overflow);
    Ray rays[K];
    split_rays<K>(ray, rays);
    for (int i = 0; i < K; ++i)
        if ((redo >> i & 1) && occluded1(tree, rays[i], counters)) bits |= 1u << i;
    return lane_mask<K>(bits);
}

/// What the tree lets through along each lane's segment (tmin, tmax] toward a light: the
/// product of pass(leaf, prim) (a Vec3: 0 for an opaque surface) over every boundary of the
/// constructed volume and every surviving surface hit in the segment, all from one evaluation;
/// (1, 1, 1) where there is none, and for inactive lanes. A shadow ray then crosses the tree
/// once, instead of once per surface. Lanes whose lists overflow are evaluated by the scalar
/// evaluator (the oracle), as in intersect.
template <int K, int C = kSpanCapacity, class Pass>
Vec3v<K> transmit(const Tree& tree, const RayK<K>& ray, const vbool<K>& active, Pass&& pass,
                  EvalCounters* counters = nullptr) {
    Vec3v<K> through(Vec3{1, 1, 1});
    const vbool<K> live = active & finite_rays<K>(ray);
    if (tree.nodes().empty() || none(live)) return through;
    packet::ReachBuffer buffer;
    const packet::Walk<K> walk{tree, ray, packet::reach_of<K>(tree, ray, live, buffer), counters};
    packet::List<K, C> l;
    packet::evaluate<K, C>(walk, tree.root(), live, false, l, 0);
    const std::uint32_t redo = movemask(live & l.overflow);
    const std::uint32_t lanes =
        movemask(live & !l.overflow &
                 (packet::less<K>(vint<K>(0), l.n) | packet::less<K>(vint<K>(0), l.np)));
    if (!(lanes | redo)) return through;
    // The boundaries lane by lane: a segment crosses few of them (a die: 2 to 6).
    alignas(64) float t[2 * C * K], pt[C * K], tmin[K], tmax[K];
    alignas(64) std::int32_t code[2 * C * K], prim[2 * C * K], pcode[C * K], pprim[C * K];
    alignas(64) std::int32_t n[K], np[K];
    for (int c = 0; c < l.slots; ++c) {
        store(t + 2 * c * K, l.t0[c]), store(t + (2 * c + 1) * K, l.t1[c]);
        store(code + 2 * c * K, l.c0[c]), store(code + (2 * c + 1) * K, l.c1[c]);
        store(prim + 2 * c * K, l.p0[c]), store(prim + (2 * c + 1) * K, l.p1[c]);
    }
    for (int c = 0; c < l.pslots; ++c)
        store(pt + c * K, l.pt[c]), store(pcode + c * K, l.pc[c]), store(pprim + c * K, l.pp[c]);
    store(n, l.n), store(np, l.np), store(tmin, ray.tmin), store(tmax, ray.tmax);
    alignas(64) float x[K], y[K], z[K];
    store(x, through.x), store(y, through.y), store(z, through.z);
    for (std::uint32_t bits = lanes; bits; bits &= bits - 1) {
        const int i = std::countr_zero(bits);
        const Vec3 f = packet::lane_passes<K>(t, code, prim, 2 * n[i], i, tmin[i], tmax[i], pass) *
                       packet::lane_passes<K>(pt, pcode, pprim, np[i], i, tmin[i], tmax[i], pass);
        x[i] = f.x, y[i] = f.y, z[i] = f.z;
    }
    if (redo) {
        Ray rays[K];
        split_rays<K>(ray, rays);
        for (std::uint32_t bits = redo; bits; bits &= bits - 1) {
            const int i = std::countr_zero(bits);
            const Spans s = evaluate(tree, tree.root(), rays[i]);
            Vec3 f{1, 1, 1};
            const auto cross = [&](const Boundary& b) {
                if (b.t > rays[i].tmin && b.t <= rays[i].tmax) f = f * pass(b.leaf, b.prim);
            };
            for (const Span& span : s.spans) cross(span.in), cross(span.out);
            for (const Boundary& b : s.points) cross(b);
            x[i] = f.x, y[i] = f.y, z[i] = f.z;
        }
    }
    return {load<K>(x), load<K>(y), load<K>(z)};
}

} // namespace pips::csg
