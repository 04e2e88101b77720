#pragma once
// The span lists of the packet CSG evaluator (csg_packet.h): per lane a fixed number of spans and
// surface hits in SoA, the K-wide leaf kernels that fill them and the operator sweep that
// combines two of them, lane by lane as csg::combine does for one ray.

#include <cstdint>

#include "core/geometry/box.h"
#include "core/geometry/csg.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"

namespace pips::csg {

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
    /// At least the largest n (np) of any lane: the slots that sweeps, fetches and writes visit,
    /// so that a list of one span costs one slot, not C.
    int slots = 0, pslots = 0;
};

template <int K>
inline vbool<K> slot_is(const vint<K>& idx, int c) {
    return float_mask(idx == vint<K>(c));
}
/// Slot idx of each lane, for lanes with idx < used (used <= C: the slots any lane fills).
template <int K, int C>
inline vfloat<K> fetch(const vfloat<K> (&a)[C], const vint<K>& idx, int used = C) {
    vfloat<K> v(0.0f);
    for (int c = 0; c < used; ++c) v = select(slot_is<K>(idx, c), a[c], v);
    return v;
}
template <int K, int C>
inline vint<K> fetch(const vint<K> (&a)[C], const vint<K>& idx, int used = C) {
    vint<K> v(0);
    for (int c = 0; c < used; ++c) v = select(slot_is<K>(idx, c), a[c], v);
    return v;
}
/// Writes value to slot idx of the lanes m; every such idx is below used.
template <int K, int C, class V>
inline void put(V (&a)[C], const vint<K>& idx, const vbool<K>& m, const V& value, int used = C) {
    for (int c = 0; c < used; ++c) a[c] = select(m & slot_is<K>(idx, c), value, a[c]);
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
/// Whether the span [t0, t1) has a point in the ray's segment (tmin, tmax]. The lists keep only
/// such spans (and surface hits in it): one that ends by tmin or starts past tmax changes no
/// state in the segment and no boundary there, so every node's boundaries in (tmin, tmax], and
/// the closest one, are the same with or without it; without it the sweeps are shorter.
template <int K>
inline vbool<K> meets_segment(const vfloat<K>& t0, const vfloat<K>& t1, const RayK<K>& ray) {
    return (t1 > ray.tmin) & (t0 <= ray.tmax);
}

/// Appends a span to the lanes m; lanes already full overflow instead.
template <int K, int C>
inline void push_span(List<K, C>& l, const vbool<K>& m, const vfloat<K>& t0, const vint<K>& c0,
                      const vint<K>& p0, const vfloat<K>& t1, const vint<K>& c1,
                      const vint<K>& p1) {
    const vbool<K> full = float_mask(l.n == vint<K>(C));
    l.overflow = l.overflow | (m & full);
    const vbool<K> w = m & !full;
    if (none(w)) return;
    // The lanes written have n <= slots < C: slot `slots` is the last one they can reach.
    const int u = l.slots < C ? l.slots + 1 : C;
    put<K, C>(l.t0, l.n, w, t0, u), put<K, C>(l.c0, l.n, w, c0, u), put<K, C>(l.p0, l.n, w, p0, u);
    put<K, C>(l.t1, l.n, w, t1, u), put<K, C>(l.c1, l.n, w, c1, u), put<K, C>(l.p1, l.n, w, p1, u);
    l.n = bump<K>(l.n, w);
    l.slots = u;
}
template <int K, int C>
inline void push_point(List<K, C>& l, const vbool<K>& m, const vfloat<K>& t, const vint<K>& code,
                       const vint<K>& prim) {
    const vbool<K> full = float_mask(l.np == vint<K>(C));
    l.overflow = l.overflow | (m & full);
    const vbool<K> w = m & !full;
    if (none(w)) return;
    const int u = l.pslots < C ? l.pslots + 1 : C;
    put<K, C>(l.pt, l.np, w, t, u), put<K, C>(l.pc, l.np, w, code, u);
    put<K, C>(l.pp, l.np, w, prim, u);
    l.np = bump<K>(l.np, w);
    l.pslots = u;
}

/// Whether t lies in one of each lane's half-open spans.
template <int K, int C>
inline vbool<K> inside(const List<K, C>& l, const vfloat<K>& t) {
    vbool<K> in = vfloat<K>(0.0f) > vfloat<K>(0.0f);
    for (int c = 0; c < l.slots; ++c) {
        const vbool<K> slot = less<K>(vint<K>(c), l.n);
        in = in | (slot & (l.t0[c] <= t) & (t < l.t1[c]));
    }
    return in;
}

template <int K, int C>
inline void clear(List<K, C>& l) {
    l.n = vint<K>(0), l.np = vint<K>(0);
    l.overflow = vfloat<K>(0.0f) > vfloat<K>(0.0f);
    l.slots = 0, l.pslots = 0;
}

/// analytic_span for K rays: an analytic leaf's span along each whole line, in object space.
template <int K>
ShapeSpan<K> analytic_span_k(const Leaf& leaf, const RayK<K>& ray) {
    using F = vfloat<K>;
    RayK<K> o;
    o.org = transform_point<K>(leaf.world_to_object, ray.org);
    o.dir = transform_vector<K>(leaf.world_to_object, ray.dir);
    o.tmin = F(-kInf);
    o.tmax = F(kInf);
    if (leaf.kind == LeafKind::sphere) return intersect_sphere<K>(o, {0, 0, 0}, leaf.radius);
    if (leaf.kind == LeafKind::cylinder) return intersect_cylinder<K>(o, leaf.radius, leaf.height);
    return intersect_box<K>(o, leaf.half_size);
}

template <int K, int C>
void leaf_list(const Leaf& leaf, std::int32_t index, const RayK<K>& ray, const vbool<K>& active,
               List<K, C>& out) {
    using F = vfloat<K>;
    using I = vint<K>;
    clear(out);
    const I entry(index * 4), exit(index * 4 + 2);
    if (leaf.kind != LeafKind::mesh && leaf.kind != LeafKind::surface) {
        // One span at most, into an empty list: slot 0 is written directly.
        const ShapeSpan<K> s = analytic_span_k<K>(leaf, ray);
        const vbool<K> m = active & s.hit & (s.t0 < s.t1) & meets_segment<K>(s.t0, s.t1, ray);
        if (none(m)) return;
        out.t0[0] = s.t0, out.c0[0] = entry, out.p0[0] = I(0);
        out.t1[0] = s.t1, out.c1[0] = exit, out.p1[0] = I(0);
        out.n = select(m, I(1), I(0));
        out.slots = 1;
        return;
    }
    TriangleRay<K> tri(ray);
    tri.tmin = F(-kInf);
    tri.tmax = F(kInf);
    if (leaf.kind == LeafKind::surface) {
        for (std::size_t i = 0; i < leaf.triangles.size(); ++i) {
            const TriangleInput& t = leaf.triangles[i];
            const TriangleHit<K> h = intersect_triangle<K>(tri, active, t.v0, t.v1, t.v2);
            const vbool<K> m = h.hit & is_finite(h.t) & (h.t > ray.tmin) & (h.t <= ray.tmax);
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
        const Vec3 ng = triangle_normal(t);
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
        push_span(out, leave & (et < xt[c]) & meets_segment<K>(et, xt[c], ray), et, entry, ep,
                  xt[c], exit, xp[c]);
        in = (in | enter) & !leave;
    }
}

/// A union group (Tree::union_group) for the lanes `lanes[j]` of its leaf j, as the unions'
/// sweeps would combine it: each leaf's span (one at most, none of them surface hits) inserted
/// by entry in leaf order (stable, so ties keep that order), then overlapping or touching spans
/// merged per lane. A merged span enters where its first entry does (the leftmost of equal
/// entries: a union's left operand wins ties) and leaves at the latest exit, the leftmost of
/// equal ones. Lanes whose spans, before merging, would not fit overflow.
template <int K, int C, class Lanes>
void group_list(const Tree& tree, const std::int32_t* group, int size, const RayK<K>& ray,
                Lanes&& lanes, List<K, C>& out) {
    using F = vfloat<K>;
    using I = vint<K>;
    clear(out);
    F t0[C], t1[C];
    I c0[C], c1[C], rank[C];
    for (int c = 0; c < C; ++c) t0[c] = t1[c] = F(0.0f), c0[c] = c1[c] = rank[c] = I(0);
    I count(0);
    int used = 0; // slots any lane filled
    vbool<K> overflow = out.overflow;
    for (int j = 0; j < size; ++j) {
        const Node& node = tree.nodes()[std::size_t(group[j])];
        const vbool<K> on = lanes(group[j]);
        if (none(on)) continue;
        const ShapeSpan<K> span = analytic_span_k<K>(tree.leaves()[std::size_t(node.a)], ray);
        const F s0 = span.t0, s1 = span.t1;
        vbool<K> m = on & span.hit & (s0 < s1) & meets_segment<K>(s0, s1, ray);
        if (none(m)) continue;
        const vbool<K> full = float_mask(count == I(C));
        overflow = overflow | (m & full);
        m = m & !full;
        if (none(m)) continue;
        const I entry(node.a * 4), exit(node.a * 4 + 2), r(j);
        // Insertion from the end: a slot moves up while its entry lies beyond the new one.
        const int top = used < C ? used : C - 1;
        vbool<K> placed = !m;
        for (int c = top; c >= 0; --c) {
            const vbool<K> live = m & float_mask(I(c) <= count) & !placed;
            const vbool<K> shift = c > 0 ? live & (t0[c - 1] > s0) : live & !live;
            if (c > 0) {
                t0[c] = select(shift, t0[c - 1], t0[c]), t1[c] = select(shift, t1[c - 1], t1[c]);
                c0[c] = select(shift, c0[c - 1], c0[c]), c1[c] = select(shift, c1[c - 1], c1[c]);
                rank[c] = select(shift, rank[c - 1], rank[c]);
            }
            const vbool<K> here = live & !shift;
            t0[c] = select(here, s0, t0[c]), t1[c] = select(here, s1, t1[c]);
            c0[c] = select(here, entry, c0[c]), c1[c] = select(here, exit, c1[c]);
            rank[c] = select(here, r, rank[c]);
            placed = placed | here;
        }
        count = bump<K>(count, m);
        used = top + 1;
    }
    out.overflow = overflow;
    const vbool<K> no = F(0.0f) > F(0.0f);
    vbool<K> open = no;
    F e0(0.0f), e1(0.0f);
    I ec0(0), ec1(0), er(0);
    const I zero(0);
    for (int c = 0; c < used; ++c) {
        const vbool<K> live = less<K>(I(c), count);
        const vbool<K> joins = live & open & (t0[c] <= e1);
        const vbool<K> later = joins & ((t1[c] > e1) | ((t1[c] == e1) & less<K>(rank[c], er)));
        e1 = select(later, t1[c], e1), ec1 = select(later, c1[c], ec1);
        er = select(later, rank[c], er);
        const vbool<K> ends = live & open & !joins;
        push_span(out, ends, e0, ec0, zero, e1, ec1, zero);
        const vbool<K> starts = live & !joins;
        e0 = select(starts, t0[c], e0), ec0 = select(starts, c0[c], ec0);
        e1 = select(starts, t1[c], e1), ec1 = select(starts, c1[c], ec1);
        er = select(starts, rank[c], er);
        open = open | starts;
    }
    push_span(out, open, e0, ec0, zero, e1, ec1, zero);
}

/// Whether no lane of the list has a span, a surface hit or an overflow.
template <int K, int C>
inline bool is_empty(const List<K, C>& l) {
    return none(float_mask((l.n > vint<K>(0)) | (l.np > vint<K>(0))) | l.overflow);
}

/// out = l, over the slots in use.
template <int K, int C>
inline void copy(const List<K, C>& l, List<K, C>& out) {
    for (int c = 0; c < l.slots; ++c) {
        out.t0[c] = l.t0[c], out.c0[c] = l.c0[c], out.p0[c] = l.p0[c];
        out.t1[c] = l.t1[c], out.c1[c] = l.c1[c], out.p1[c] = l.p1[c];
    }
    for (int c = 0; c < l.pslots; ++c)
        out.pt[c] = l.pt[c], out.pc[c] = l.pc[c], out.pp[c] = l.pp[c];
    out.n = l.n, out.np = l.np, out.overflow = l.overflow;
    out.slots = l.slots, out.pslots = l.pslots;
}

/// combine() when an operand is empty in every lane, without the sweep: a union or difference
/// is then the other operand (or nothing, for a difference from nothing), spans, codes and
/// surface hits in the same order, and an intersection is nothing. The operands' spans already
/// meet the segment, so the sweep would drop none of them. Returns false when both have lanes.
template <int K, int C>
bool combine_trivial(Op op, const List<K, C>& a, const List<K, C>& b, List<K, C>& out) {
    const bool a_empty = is_empty(a), b_empty = is_empty(b);
    if (!a_empty && !b_empty) return false;
    if (op == Op::intersect || (a_empty && op == Op::subtract) || (a_empty && b_empty)) {
        clear(out);
        out.overflow = a.overflow | b.overflow; // as combine: an overflowing operand taints
    } else {
        copy(a_empty ? b : a, out);
    }
    return true;
}

/// One event of the sweep that merges two operands' boundaries (combine, combine_any): the
/// nearer next boundary of each lane among has_a / has_b (slot i / 2 of an operand, its exit when
/// i is odd), which operands it belongs to (at_a, at_b; both on a tie), the operands' in/out
/// states and indices moved past it, and the combined state `now` after it. Returns its t.
template <int K, int C>
inline vfloat<K> merge_step(Op op, const List<K, C>& a, const List<K, C>& b, int ua, int ub,
                            const vbool<K>& has_a, const vbool<K>& has_b, vint<K>& ia, vint<K>& ib,
                            vbool<K>& in_a, vbool<K>& in_b, vbool<K>& at_a, vbool<K>& at_b,
                            vbool<K>& now) {
    using F = vfloat<K>;
    using I = vint<K>;
    const F inf(kInf);
    const I sa = ia >> 1, sb = ib >> 1;
    const vbool<K> xa = float_mask((ia & I(1)) == I(1)), xb = float_mask((ib & I(1)) == I(1));
    const F ta =
        select(has_a, select(xa, fetch<K, C>(a.t1, sa, ua), fetch<K, C>(a.t0, sa, ua)), inf);
    const F tb =
        select(has_b, select(xb, fetch<K, C>(b.t1, sb, ub), fetch<K, C>(b.t0, sb, ub)), inf);
    const F t = min(ta, tb);
    at_a = has_a & (ta == t), at_b = has_b & (tb == t);
    in_a = flip_where<K>(in_a, at_a);
    in_b = flip_where<K>(in_b, at_b);
    ia = bump<K>(ia, at_a);
    ib = bump<K>(ib, at_b);
    if (op == Op::unite)
        now = in_a | in_b;
    else if (op == Op::subtract)
        now = in_a & !in_b;
    else
        now = in_a & in_b;
    return t;
}

template <int K, int C>
void combine(Op op, const List<K, C>& a, const List<K, C>& b, const RayK<K>& ray, List<K, C>& out) {
    using F = vfloat<K>;
    using I = vint<K>;
    clear(out);
    out.overflow = a.overflow | b.overflow;
    const I na = a.n + a.n, nb = b.n + b.n;
    const int ua = a.slots, ub = b.slots;
    I ia(0), ib(0);
    const vbool<K> none_mask = F(0.0f) > F(0.0f);
    vbool<K> in_a = none_mask, in_b = none_mask, in = none_mask;
    F et(0.0f);
    I ec(0), ep(0);
    for (;;) {
        const vbool<K> has_a = less<K>(ia, na), has_b = less<K>(ib, nb);
        if (none(has_a | has_b)) break;
        const I sa = ia >> 1, sb = ib >> 1; // the event's slots, before merge_step moves on
        const vbool<K> xa = float_mask((ia & I(1)) == I(1)), xb = float_mask((ib & I(1)) == I(1));
        vbool<K> at_a, at_b, now;
        const F t =
            merge_step<K, C>(op, a, b, ua, ub, has_a, has_b, ia, ib, in_a, in_b, at_a, at_b, now);
        const vbool<K> change = (has_a | has_b) & ((now & !in) | (in & !now));
        if (none(change)) continue;
        // The left operand's boundary wins ties; the right one's flips under subtraction.
        const I ca = select(xa, fetch<K, C>(a.c1, sa, ua), fetch<K, C>(a.c0, sa, ua));
        const I pa = select(xa, fetch<K, C>(a.p1, sa, ua), fetch<K, C>(a.p0, sa, ua));
        I cb = select(xb, fetch<K, C>(b.c1, sb, ub), fetch<K, C>(b.c0, sb, ub));
        const I pb = select(xb, fetch<K, C>(b.p1, sb, ub), fetch<K, C>(b.p0, sb, ub));
        if (op == Op::subtract) cb = cb + I(1) - (cb & I(1)) - (cb & I(1));
        const I code = select(at_a, ca, cb), prim = select(at_a, pa, pb);
        const vbool<K> enter = change & now, leave = change & !now;
        et = select(enter, t, et);
        ec = select(enter, code, ec);
        ep = select(enter, prim, ep);
        push_span(out, leave & meets_segment<K>(et, t, ray), et, ec, ep, t, code, prim);
        in = now;
    }
    const bool keep_inside = op == Op::intersect;
    for (int c = 0; c < a.pslots; ++c) {
        const vbool<K> live = less<K>(I(c), a.np);
        if (none(live)) break;
        const vbool<K> ins = inside(b, a.pt[c]);
        push_point(out, live & (keep_inside ? ins : !ins), a.pt[c], a.pc[c], a.pp[c]);
    }
    if (op == Op::subtract) return;
    for (int c = 0; c < b.pslots; ++c) {
        const vbool<K> live = less<K>(I(c), b.np);
        if (none(live)) break;
        const vbool<K> ins = inside(a, b.pt[c]);
        push_point(out, live & (keep_inside ? ins : !ins), b.pt[c], b.pc[c], b.pp[c]);
    }
}

} // namespace packet

} // namespace pips::csg
