#pragma once
// CSG on packets: the span evaluator of csg.h for K rays at once, with fixed-capacity span lists
// per lane in SoA. Lanes whose lists would overflow are traced again by the scalar evaluator
// (csg::intersect1 / occluded1, the oracle), so a result is never silently truncated.

#include <cstdint>

#include "core/geometry/box.h"
#include "core/geometry/csg.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"

namespace pips::csg {

/// Spans (and surface hits) per lane per node of the packet evaluator.
inline constexpr int kSpanCapacity = 8;
/// Trees deeper than this are traced one lane at a time by the scalar evaluator: the packet
/// evaluator keeps two lists per level on the stack (about 9 KB per level at K = 16).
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

/// One boundary reference: code = leaf * 4 + end * 2 + flipped (end: 0 the leaf's entry, 1 its
/// exit; flipped: the normal is negated), prim the primitive within the leaf.
template <int K, int C>
struct List {
    vfloat<K> t0[C], t1[C];
    vint<K> c0[C], c1[C], p0[C], p1[C];
    vint<K> n = vint<K>(0);
    vfloat<K> pt[C];
    vint<K> pc[C], pp[C];
    vint<K> np = vint<K>(0);
    vbool<K> overflow = vfloat<K>(0.0f) > vfloat<K>(0.0f);
};

template <int K>
inline vbool<K> slot_is(const vint<K>& idx, int c) {
    return float_mask(idx == vint<K>(c));
}
template <int K, int C>
inline vfloat<K> fetch(const vfloat<K> (&a)[C], const vint<K>& idx) {
    vfloat<K> v(0.0f);
    for (int c = 0; c < C; ++c) v = select(slot_is<K>(idx, c), a[c], v);
    return v;
}
template <int K, int C>
inline vint<K> fetch(const vint<K> (&a)[C], const vint<K>& idx) {
    vint<K> v(0);
    for (int c = 0; c < C; ++c) v = select(slot_is<K>(idx, c), a[c], v);
    return v;
}
template <int K, int C, class V>
inline void put(V (&a)[C], const vint<K>& idx, const vbool<K>& m, const V& value) {
    for (int c = 0; c < C; ++c) a[c] = select(m & slot_is<K>(idx, c), value, a[c]);
}
template <int K>
inline vint<K> bump(const vint<K>& n, const vbool<K>& m) {
    return select(m, n + vint<K>(1), n);
}
/// m toggled in the lanes of t (xor spelled out for every mask kind).
template <int K>
inline vbool<K> flip_where(const vbool<K>& m, const vbool<K>& t) {
    return (m & !t) | (t & !m);
}
template <int K>
inline vbool<K> less(const vint<K>& a, const vint<K>& b) {
    return float_mask(a < b);
}

/// Appends a span to the lanes m; lanes already full overflow instead.
template <int K, int C>
inline void push_span(List<K, C>& l, const vbool<K>& m, const vfloat<K>& t0, const vint<K>& c0,
                      const vint<K>& p0, const vfloat<K>& t1, const vint<K>& c1,
                      const vint<K>& p1) {
    const vbool<K> full = float_mask(l.n == vint<K>(C));
    l.overflow = l.overflow | (m & full);
    const vbool<K> w = m & !full;
    put<K, C>(l.t0, l.n, w, t0), put<K, C>(l.c0, l.n, w, c0), put<K, C>(l.p0, l.n, w, p0);
    put<K, C>(l.t1, l.n, w, t1), put<K, C>(l.c1, l.n, w, c1), put<K, C>(l.p1, l.n, w, p1);
    l.n = bump<K>(l.n, w);
}
template <int K, int C>
inline void push_point(List<K, C>& l, const vbool<K>& m, const vfloat<K>& t, const vint<K>& code,
                       const vint<K>& prim) {
    const vbool<K> full = float_mask(l.np == vint<K>(C));
    l.overflow = l.overflow | (m & full);
    const vbool<K> w = m & !full;
    put<K, C>(l.pt, l.np, w, t), put<K, C>(l.pc, l.np, w, code), put<K, C>(l.pp, l.np, w, prim);
    l.np = bump<K>(l.np, w);
}

/// Whether t lies in one of each lane's half-open spans.
template <int K, int C>
inline vbool<K> inside(const List<K, C>& l, const vfloat<K>& t) {
    vbool<K> in = t > t; // all false, NaN-free
    for (int c = 0; c < C; ++c)
        in = in | (less<K>(vint<K>(c), l.n) & (l.t0[c] <= t) & (t < l.t1[c]));
    return in;
}

template <int K, int C>
inline void clear(List<K, C>& l) {
    l.n = vint<K>(0), l.np = vint<K>(0);
    l.overflow = vfloat<K>(0.0f) > vfloat<K>(0.0f);
}

template <int K, int C>
void leaf_list(const Leaf& leaf, std::int32_t index, const RayK<K>& ray, const vbool<K>& active,
               List<K, C>& out) {
    using F = vfloat<K>;
    using I = vint<K>;
    clear(out);
    const I entry(index * 4), exit(index * 4 + 2);
    if (leaf.kind != LeafKind::mesh && leaf.kind != LeafKind::surface) {
        RayK<K> o;
        o.org = transform_point<K>(leaf.world_to_object, ray.org);
        o.dir = transform_vector<K>(leaf.world_to_object, ray.dir);
        o.tmin = F(-kInf);
        o.tmax = F(kInf);
        ShapeSpan<K> s;
        if (leaf.kind == LeafKind::sphere)
            s = intersect_sphere<K>(o, {0, 0, 0}, leaf.radius);
        else if (leaf.kind == LeafKind::cylinder)
            s = intersect_cylinder<K>(o, leaf.radius, leaf.height);
        else
            s = intersect_box<K>(o, leaf.half_size);
        push_span(out, active & s.hit & (s.t0 < s.t1), s.t0, entry, I(0), s.t1, exit, I(0));
        return;
    }
    TriangleRay<K> tri(ray);
    tri.tmin = F(-kInf);
    tri.tmax = F(kInf);
    if (leaf.kind == LeafKind::surface) {
        for (std::size_t i = 0; i < leaf.triangles.size(); ++i) {
            const TriangleInput& t = leaf.triangles[i];
            const TriangleHit<K> h = intersect_triangle<K>(tri, active, t.v0, t.v1, t.v2);
            const vbool<K> m = h.hit & is_finite(h.t);
            if (any(m)) push_point(out, m, h.t, entry, I(std::int32_t(i)));
        }
        return;
    }
    // A closed mesh: crossings insertion-sorted by t (stable, so ties stay in triangle order),
    // then paired by the side they cross from, as leaf_spans does.
    constexpr int X = 2 * C;
    F xt[X], xs[X];
    I xp[X];
    for (int c = 0; c < X; ++c) xt[c] = F(0.0f), xs[c] = F(0.0f), xp[c] = I(0);
    I count(0);
    vbool<K> overflow = out.overflow;
    for (std::size_t i = 0; i < leaf.triangles.size(); ++i) {
        const TriangleInput& t = leaf.triangles[i];
        const TriangleHit<K> h = intersect_triangle<K>(tri, active, t.v0, t.v1, t.v2);
        vbool<K> m = h.hit & is_finite(h.t);
        if (none(m)) continue;
        const vbool<K> full = float_mask(count == I(X));
        overflow = overflow | (m & full);
        m = m & !full;
        const Vec3 ng = cross(t.v1 - t.v0, t.v2 - t.v0);
        const F s = dot(Vec3v<K>(ng), ray.dir); // as leaf_spans: dot(n, dir)
        vbool<K> placed = !m;
        for (int c = X - 1; c >= 0; --c) {
            const vbool<K> live = m & float_mask(I(c) <= count) & !placed;
            if (c > 0) {
                const vbool<K> shift = live & (xt[c - 1] > h.t);
                xt[c] = select(shift, xt[c - 1], xt[c]);
                xs[c] = select(shift, xs[c - 1], xs[c]);
                xp[c] = select(shift, xp[c - 1], xp[c]);
                const vbool<K> here = live & !shift;
                xt[c] = select(here, h.t, xt[c]);
                xs[c] = select(here, s, xs[c]);
                xp[c] = select(here, I(std::int32_t(i)), xp[c]);
                placed = placed | here;
            } else {
                xt[0] = select(live, h.t, xt[0]);
                xs[0] = select(live, s, xs[0]);
                xp[0] = select(live, I(std::int32_t(i)), xp[0]);
            }
        }
        count = bump<K>(count, m);
    }
    out.overflow = overflow;
    vbool<K> in = F(0.0f) > F(0.0f);
    F et(0.0f);
    I ep(0);
    for (int c = 0; c < X; ++c) {
        const vbool<K> live = less<K>(I(c), count);
        if (none(live)) break;
        const vbool<K> enter = live & (xs[c] < F(0.0f)) & !in;
        const vbool<K> leave = live & (xs[c] > F(0.0f)) & in;
        et = select(enter, xt[c], et);
        ep = select(enter, xp[c], ep);
        push_span(out, leave & (et < xt[c]), et, entry, ep, xt[c], exit, xp[c]);
        in = (in | enter) & !leave;
    }
}

template <int K, int C>
void combine(Op op, const List<K, C>& a, const List<K, C>& b, List<K, C>& out) {
    using F = vfloat<K>;
    using I = vint<K>;
    clear(out);
    out.overflow = a.overflow | b.overflow;
    const I na = a.n + a.n, nb = b.n + b.n;
    I ia(0), ib(0);
    const vbool<K> none_mask = F(0.0f) > F(0.0f);
    vbool<K> in_a = none_mask, in_b = none_mask, in = none_mask;
    F et(0.0f);
    I ec(0), ep(0);
    const F inf(kInf);
    for (;;) {
        const vbool<K> has_a = less<K>(ia, na), has_b = less<K>(ib, nb);
        if (none(has_a | has_b)) break;
        // The next event of each operand: slot i / 2, its exit when i is odd.
        const I sa = ia >> 1, sb = ib >> 1;
        const vbool<K> xa = float_mask((ia & I(1)) == I(1)), xb = float_mask((ib & I(1)) == I(1));
        const F ta = select(has_a, select(xa, fetch<K, C>(a.t1, sa), fetch<K, C>(a.t0, sa)), inf);
        const F tb = select(has_b, select(xb, fetch<K, C>(b.t1, sb), fetch<K, C>(b.t0, sb)), inf);
        const F t = min(ta, tb);
        const vbool<K> at_a = has_a & (ta == t), at_b = has_b & (tb == t);
        in_a = flip_where<K>(in_a, at_a);
        in_b = flip_where<K>(in_b, at_b);
        ia = bump<K>(ia, at_a);
        ib = bump<K>(ib, at_b);
        vbool<K> now;
        if (op == Op::unite)
            now = in_a | in_b;
        else if (op == Op::subtract)
            now = in_a & !in_b;
        else
            now = in_a & in_b;
        const vbool<K> change = (has_a | has_b) & ((now & !in) | (in & !now));
        if (none(change)) continue;
        // The left operand's boundary wins ties; the right one's flips under subtraction.
        const I ca = select(xa, fetch<K, C>(a.c1, sa), fetch<K, C>(a.c0, sa));
        const I pa = select(xa, fetch<K, C>(a.p1, sa), fetch<K, C>(a.p0, sa));
        I cb = select(xb, fetch<K, C>(b.c1, sb), fetch<K, C>(b.c0, sb));
        const I pb = select(xb, fetch<K, C>(b.p1, sb), fetch<K, C>(b.p0, sb));
        if (op == Op::subtract) cb = cb + I(1) - (cb & I(1)) - (cb & I(1));
        const I code = select(at_a, ca, cb), prim = select(at_a, pa, pb);
        const vbool<K> enter = change & now, leave = change & !now;
        et = select(enter, t, et);
        ec = select(enter, code, ec);
        ep = select(enter, prim, ep);
        push_span(out, leave, et, ec, ep, t, code, prim);
        in = now;
    }
    const bool keep_inside = op == Op::intersect;
    for (int c = 0; c < C; ++c) {
        const vbool<K> live = less<K>(I(c), a.np);
        if (none(live)) break;
        const vbool<K> ins = inside(b, a.pt[c]);
        push_point(out, live & (keep_inside ? ins : !ins), a.pt[c], a.pc[c], a.pp[c]);
    }
    if (op == Op::subtract) return;
    for (int c = 0; c < C; ++c) {
        const vbool<K> live = less<K>(I(c), b.np);
        if (none(live)) break;
        const vbool<K> ins = inside(a, b.pt[c]);
        push_point(out, live & (keep_inside ? ins : !ins), b.pt[c], b.pc[c], b.pp[c]);
    }
}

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

template <int K, int C>
void evaluate(const Tree& tree, std::int32_t node, const RayK<K>& ray, vbool<K> active,
              List<K, C>& out) {
    const Node& n = tree.nodes()[std::size_t(node)];
    active = active & segment_meets<K>(n.bounds, ray);
    if (none(active)) {
        clear(out);
        return;
    }
    if (n.op == Op::leaf) {
        leaf_list<K, C>(tree.leaves()[std::size_t(n.a)], n.a, ray, active, out);
        return;
    }
    List<K, C> a, b;
    evaluate<K, C>(tree, n.a, ray, active, a);
    const vbool<K> a_some = float_mask((a.n > vint<K>(0)) | (a.np > vint<K>(0))) | a.overflow;
    evaluate<K, C>(tree, n.b, ray, n.op == Op::unite ? active : (active & a_some), b);
    combine<K, C>(n.op, a, b, out);
}

/// The scalar normal of a boundary reference on one lane's ray.
inline Vec3 boundary_normal(const Tree& tree, std::int32_t code, std::int32_t prim,
                            const Ray& ray) {
    const Leaf& l = tree.leaves()[std::size_t(code >> 2)];
    Vec3 n;
    if (l.kind == LeafKind::mesh || l.kind == LeafKind::surface) {
        const TriangleInput& t = l.triangles[std::size_t(prim)];
        n = cross(t.v1 - t.v0, t.v2 - t.v0);
    } else {
        const Spans s = leaf_spans(l, code >> 2, ray);
        n = s.spans.empty() ? Vec3{0, 0, 0} : ((code & 2) ? s.spans[0].out.n : s.spans[0].in.n);
    }
    return (code & 1) ? -n : n;
}

} // namespace packet

/// Closest hit of K rays; inactive lanes are misses. C is the per-lane capacity (small values
/// are for testing the fallback).
template <int K, int C = kSpanCapacity>
CsgHitK<K> intersect(const Tree& tree, const RayK<K>& ray, const vbool<K>& active) {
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
    if (tree.depth() > kMaxPacketDepth) {
        packet::clear(l);
        l.overflow = live;
    } else {
        packet::evaluate<K, C>(tree, tree.root(), ray, live, l);
    }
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
    // Normals for the lanes that hit, and the overflowing lanes, one ray at a time.
    const std::uint32_t hits = movemask(h.hit), redo = movemask(h.scalar_fallback);
    if (!(hits | redo)) return h;
    Ray rays[K];
    split_rays<K>(ray, rays);
    alignas(64) float t[K], nx[K], ny[K], nz[K];
    alignas(64) std::int32_t lf[K], pr[K], cd[K];
    store(t, h.t), store(lf, h.leaf), store(pr, h.prim), store(cd, code);
    std::uint32_t hit_bits = hits;
    for (int i = 0; i < K; ++i) {
        nx[i] = ny[i] = nz[i] = 0.0f;
        if (hits >> i & 1) {
            const Vec3 n = normalize(packet::boundary_normal(tree, cd[i], pr[i], rays[i]));
            nx[i] = n.x, ny[i] = n.y, nz[i] = n.z;
        } else if (redo >> i & 1) {
            const CsgHit s = intersect1(tree, rays[i]);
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

/// Any hit of K rays in (tmin, tmax]; interior leaf boundaries never count.
template <int K, int C = kSpanCapacity>
vbool<K> occluded(const Tree& tree, const RayK<K>& ray, const vbool<K>& active) {
    const CsgHitK<K> h = intersect<K, C>(tree, ray, active);
    return h.hit;
}

} // namespace pips::csg
