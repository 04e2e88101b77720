#include "core/geometry/csg.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/geometry/box.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"

namespace pips::csg {

namespace {

/// Bounds of a leaf, padded by a relative amount so that the skip test below stays
/// conservative for boundaries that rounding puts just outside them.
AABB padded(AABB b) {
    if (b.is_empty()) return b;
    const Vec3 pad = (abs(b.lo) + abs(b.hi)) * 1e-6f + Vec3{1e-30f, 1e-30f, 1e-30f};
    return {b.lo - pad, b.hi + pad};
}

AABB triangle_bounds(const std::vector<TriangleInput>& tris) {
    AABB b;
    for (const TriangleInput& t : tris) b.extend(t.v0).extend(t.v1).extend(t.v2);
    return padded(b);
}

/// Whether the segment [ray.tmin, ray.tmax] of the line meets the box (widened slab test).
bool segment_meets(const AABB& b, const Ray& ray) {
    if (b.is_empty()) return false;
    float t0 = ray.tmin, t1 = ray.tmax;
    for (int k = 0; k < 3; ++k) {
        const float o = ray.org[k], d = ray.dir[k];
        if (d == 0.0f) {
            if (o < b.lo[k] || o > b.hi[k]) return false;
            continue;
        }
        float a = (b.lo[k] - o) / d, c = (b.hi[k] - o) / d;
        if (a > c) std::swap(a, c);
        // Each quotient is rounded once; widen by a few ulp so touching boxes are met.
        a -= std::fabs(a) * 4e-7f;
        c += std::fabs(c) * 4e-7f;
        t0 = std::max(t0, a);
        t1 = std::min(t1, c);
    }
    return t0 <= t1;
}

bool apply(Op op, bool a, bool b) {
    switch (op) {
    case Op::unite:
        return a || b;
    case Op::subtract:
        return a && !b;
    default:
        return a && b;
    }
}

} // namespace

ShapeSpan<1> analytic_span(const Leaf& leaf, const Ray& ray) {
    Ray o;
    o.org = transform_point<1>(leaf.world_to_object, ray.org);
    o.dir = transform_vector<1>(leaf.world_to_object, ray.dir);
    o.tmin = -kInf;
    o.tmax = kInf;
    ShapeSpan<1> s;
    switch (leaf.kind) {
    case LeafKind::sphere:
        s = intersect_sphere<1>(o, {0, 0, 0}, leaf.radius);
        break;
    case LeafKind::cylinder:
        s = intersect_cylinder<1>(o, leaf.radius, leaf.height);
        break;
    default:
        s = intersect_box<1>(o, leaf.half_size);
        break;
    }
    return s;
}

Vec3 analytic_normal(const Leaf& leaf, const Ray& ray, bool exit) {
    const ShapeSpan<1> s = analytic_span(leaf, ray);
    if (!(s.hit && s.t0 < s.t1)) return {0, 0, 0};
    return transform_normal<1>(leaf.world_to_object, exit ? s.n1 : s.n0);
}

namespace {

Spans analytic_spans(const Leaf& leaf, std::int32_t index, const Ray& ray) {
    const ShapeSpan<1> s = analytic_span(leaf, ray);
    Spans out;
    // Half-open spans: a tangent touch (t0 == t1) encloses nothing.
    if (s.hit && s.t0 < s.t1) {
        Span span;
        span.in = {s.t0, transform_normal<1>(leaf.world_to_object, s.n0), index, 0};
        span.out = {s.t1, transform_normal<1>(leaf.world_to_object, s.n1), index, 0};
        out.spans.push_back(span);
    }
    return out;
}

/// Every crossing of the line with the leaf's triangles, sorted by t (then by triangle).
std::vector<Boundary> crossings(const Leaf& leaf, std::int32_t index, const Ray& ray) {
    TriangleRay<1> tri(ray);
    tri.tmin = -kInf;
    tri.tmax = kInf;
    std::vector<Boundary> out;
    for (std::size_t i = 0; i < leaf.triangles.size(); ++i) {
        const TriangleInput& t = leaf.triangles[i];
        const TriangleHit<1> h = intersect_triangle<1>(tri, true, t.v0, t.v1, t.v2);
        if (!h.hit || !std::isfinite(h.t)) continue;
        out.push_back({h.t, triangle_normal(t), index, std::int32_t(i)});
    }
    std::sort(out.begin(), out.end(), [](const Boundary& a, const Boundary& b) {
        return a.t < b.t || (a.t == b.t && a.prim < b.prim);
    });
    return out;
}

void merge_points(const std::vector<Boundary>& a, const std::vector<Boundary>& b,
                  std::vector<Boundary>& out) {
    out.resize(a.size() + b.size());
    std::merge(a.begin(), a.end(), b.begin(), b.end(), out.begin(),
               [](const Boundary& x, const Boundary& y) { return x.t < y.t; });
}

} // namespace

std::int32_t Tree::add_leaf(Leaf leaf) {
    static constexpr PrimKind kSource[] = {PrimKind::sphere, PrimKind::cylinder, PrimKind::box,
                                           PrimKind::triangle, PrimKind::triangle};
    leaf.source_kind = kSource[int(leaf.kind)];
    // The SoA copy of the leaves' boxes grows 16 entries at a time; unused entries stay empty
    // boxes (lo > hi), which the sweep rejects.
    const std::size_t i = leaves_.size();
    if (i % 16 == 0)
        for (int f = 0; f < 6; ++f) leaf_box_[f].resize(i + 16, f < 3 ? kInf : -kInf);
    for (int k = 0; k < 3; ++k) {
        leaf_box_[k][i] = leaf.bounds.lo[k];
        leaf_box_[k + 3][i] = leaf.bounds.hi[k];
    }
    leaves_.push_back(std::move(leaf));
    Node n;
    n.op = Op::leaf;
    n.a = std::int32_t(leaves_.size()) - 1;
    n.bounds = leaves_.back().bounds;
    nodes_.push_back(n);
    const LeafKind kind = leaves_.back().kind;
    const bool analytic = kind != LeafKind::mesh && kind != LeafKind::surface;
    groups_.push_back({std::uint32_t(group_nodes_.size()), analytic ? 1 : 0});
    if (analytic) group_nodes_.push_back(std::int32_t(nodes_.size()) - 1);
    return std::int32_t(nodes_.size()) - 1;
}

std::int32_t Tree::sphere(const SphereInput& s) {
    Leaf l;
    l.kind = LeafKind::sphere;
    l.world_to_object = s.object_to_world.inverse();
    l.radius = s.radius;
    const Vec3 r{s.radius, s.radius, s.radius};
    l.bounds = padded(transform_bounds(s.object_to_world, {-r, r}));
    return add_leaf(std::move(l));
}

std::int32_t Tree::cylinder(const CylinderInput& c) {
    Leaf l;
    l.kind = LeafKind::cylinder;
    l.world_to_object = c.object_to_world.inverse();
    l.radius = c.radius;
    l.height = c.height;
    const Vec3 h{c.radius, 0.5f * c.height, c.radius};
    l.bounds = padded(transform_bounds(c.object_to_world, {-h, h}));
    return add_leaf(std::move(l));
}

std::int32_t Tree::box(const BoxInput& b) {
    Leaf l;
    l.kind = LeafKind::box;
    l.world_to_object = b.object_to_world.inverse();
    l.half_size = b.size * 0.5f;
    l.bounds = padded(transform_bounds(b.object_to_world, {-l.half_size, l.half_size}));
    return add_leaf(std::move(l));
}

std::int32_t Tree::mesh(std::vector<TriangleInput> closed_outward) {
    Leaf l;
    l.kind = LeafKind::mesh;
    l.bounds = triangle_bounds(closed_outward);
    l.triangles = std::move(closed_outward);
    return add_leaf(std::move(l));
}

std::int32_t Tree::surface(std::vector<TriangleInput> triangles) {
    Leaf l;
    l.kind = LeafKind::surface;
    l.bounds = triangle_bounds(triangles);
    l.triangles = std::move(triangles);
    return add_leaf(std::move(l));
}

void Tree::set_source(std::int32_t leaf_node, PrimKind kind, std::int32_t prim) {
    Leaf& l = leaves_[std::size_t(nodes_[std::size_t(leaf_node)].a)];
    l.source_kind = kind;
    l.source_prim = prim;
}

std::int32_t Tree::add_op(Op op, std::int32_t a, std::int32_t b) {
    Node n;
    n.op = op;
    n.a = a;
    n.b = b;
    n.depth = 1 + std::max(nodes_[std::size_t(a)].depth, nodes_[std::size_t(b)].depth);
    const AABB& ba = nodes_[std::size_t(a)].bounds;
    const AABB& bb = nodes_[std::size_t(b)].bounds;
    switch (op) {
    case Op::unite:
        n.bounds = ba;
        n.bounds.extend(bb);
        break;
    case Op::subtract:
        n.bounds = ba;
        break;
    default:
        n.bounds = ba.intersect(bb);
        break;
    }
    nodes_.push_back(n);
    // A union of two groupable operands is a group: a's leaves, then b's.
    const Group ga = groups_[std::size_t(a)], gb = groups_[std::size_t(b)];
    Group g;
    if (op == Op::unite && ga.size > 0 && gb.size > 0 && ga.size + gb.size <= kMaxGroup) {
        g = {std::uint32_t(group_nodes_.size()), ga.size + gb.size};
        group_nodes_.reserve(group_nodes_.size() + std::size_t(g.size));
        for (std::int32_t i = 0; i < ga.size; ++i)
            group_nodes_.push_back(group_nodes_[ga.first + i]);
        for (std::int32_t i = 0; i < gb.size; ++i)
            group_nodes_.push_back(group_nodes_[gb.first + i]);
    }
    groups_.push_back(g);
    return std::int32_t(nodes_.size()) - 1;
}

std::int32_t Tree::unite(std::int32_t a, std::int32_t b) {
    return add_op(Op::unite, a, b);
}
std::int32_t Tree::subtract(std::int32_t a, std::int32_t b) {
    return add_op(Op::subtract, a, b);
}
std::int32_t Tree::intersect(std::int32_t a, std::int32_t b) {
    return add_op(Op::intersect, a, b);
}

Spans leaf_spans(const Leaf& leaf, std::int32_t index, const Ray& ray) {
    if (leaf.kind != LeafKind::mesh && leaf.kind != LeafKind::surface)
        return analytic_spans(leaf, index, ray);
    Spans out;
    std::vector<Boundary> c = crossings(leaf, index, ray);
    if (leaf.kind == LeafKind::surface) {
        out.points = std::move(c);
        return out;
    }
    // A closed outward mesh: a crossing against its normal enters, along it leaves. Entries while
    // inside and exits while outside are the second hit of a ray through a shared edge or
    // vertex, and are skipped; crossings in the triangle's plane (dot 0) decide nothing.
    bool in = false;
    Span span;
    for (const Boundary& x : c) {
        const float side = dot(x.n, ray.dir);
        if (side < 0.0f && !in) {
            span.in = x;
            in = true;
        } else if (side > 0.0f && in) {
            span.out = x;
            in = false;
            if (span.in.t < span.out.t) out.spans.push_back(span);
        }
    }
    return out;
}

bool inside(const std::vector<Span>& spans, float t) {
    // Spans are sorted: the first whose exit lies beyond t is the only candidate.
    const auto it = std::upper_bound(spans.begin(), spans.end(), t,
                                     [](float v, const Span& s) { return v < s.out.t; });
    return it != spans.end() && it->in.t <= t;
}

Spans combine(Op op, const Spans& a, const Spans& b) {
    Spans out;
    const std::size_t na = 2 * a.spans.size(), nb = 2 * b.spans.size();
    auto event = [](const Spans& s, std::size_t e) -> const Boundary& {
        return (e & 1) ? s.spans[e / 2].out : s.spans[e / 2].in;
    };
    std::size_t ea = 0, eb = 0;
    bool in_a = false, in_b = false, in = false;
    Span current;
    while (ea < na || eb < nb) {
        const float ta = ea < na ? event(a, ea).t : kInf;
        const float tb = eb < nb ? event(b, eb).t : kInf;
        const float t = std::min(ta, tb);
        // Every event at t is applied before the state is read: the half-open rule.
        const bool at_a = ea < na && ta == t, at_b = eb < nb && tb == t;
        const Boundary* ba = at_a ? &event(a, ea) : nullptr;
        const Boundary* bb = at_b ? &event(b, eb) : nullptr;
        if (at_a) in_a = !in_a, ++ea;
        if (at_b) in_b = !in_b, ++eb;
        const bool now = apply(op, in_a, in_b);
        if (now == in) continue;
        // On a coincident face the left operand's surface is reported.
        Boundary x = ba ? *ba : *bb;
        if (!ba && op == Op::subtract) x.n = -x.n;
        if (now) {
            current.in = x;
        } else {
            current.out = x;
            out.spans.push_back(current);
        }
        in = now;
    }
    // Surface hits.
    std::vector<Boundary> pa, pb;
    const bool keep_inside = op == Op::intersect;
    for (const Boundary& p : a.points)
        if (inside(b.spans, p.t) == keep_inside) pa.push_back(p);
    if (op != Op::subtract)
        for (const Boundary& p : b.points)
            if (inside(a.spans, p.t) == keep_inside) pb.push_back(p);
    merge_points(pa, pb, out.points);
    return out;
}

Spans evaluate(const Tree& tree, std::int32_t node, const Ray& ray) {
    const Node& n = tree.nodes()[std::size_t(node)];
    if (!segment_meets(n.bounds, ray)) return {};
    if (n.op == Op::leaf) return leaf_spans(tree.leaves()[std::size_t(n.a)], n.a, ray);
    Spans a = evaluate(tree, n.a, ray);
    const bool a_empty = a.spans.empty() && a.points.empty();
    if (a_empty && n.op != Op::unite) return {};
    Spans b = evaluate(tree, n.b, ray);
    if (b.spans.empty() && b.points.empty() && n.op != Op::intersect) return a;
    return combine(n.op, a, b);
}

void reachable1(const Tree& tree, const Ray& ray, std::uint8_t* reach) {
    using F = vfloat<W>;
    const std::size_t nl = tree.leaves().size();
    // The leaf sweep: W leaves' boxes at a time against the one segment, the same quotients and
    // widening as segment_meets (a quotient that is NaN leaves the interval as it was).
    std::uint32_t met_small[64];
    std::unique_ptr<std::uint32_t[]> met_big;
    const std::size_t groups = (nl + W - 1) / W;
    std::uint32_t* met =
        groups <= 64 ? met_small : (met_big.reset(new std::uint32_t[groups]), met_big.get());
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t first = g * W;
        F t0(ray.tmin), t1(ray.tmax);
        vbool<W> ok = F(0.0f) == F(0.0f);
        for (int k = 0; k < 3; ++k) {
            const F lo = load_unaligned<W>(tree.leaf_box(k) + first);
            const F hi = load_unaligned<W>(tree.leaf_box(k + 3) + first);
            const float o = ray.org[k], d = ray.dir[k];
            ok = ok & (lo <= hi);
            if (d == 0.0f) {
                ok = ok & (lo <= F(o)) & (F(o) <= hi);
                continue;
            }
            const F a = (lo - F(o)) / F(d), c = (hi - F(o)) / F(d);
            F near = min(a, c), far = max(a, c);
            near = near - abs(near) * F(4e-7f);
            far = far + abs(far) * F(4e-7f);
            t0 = select(near > t0, near, t0);
            t1 = select(far < t1, far, t1);
        }
        met[g] = movemask(ok & (t0 <= t1));
    }
    const std::vector<Node>& nodes = tree.nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const Node& n = nodes[i];
        switch (n.op) {
        case Op::leaf:
            reach[i] = std::uint8_t((met[std::size_t(n.a) / W] >> (std::size_t(n.a) % W)) & 1u);
            break;
        case Op::unite:
            reach[i] = reach[n.a] | reach[n.b];
            break;
        case Op::subtract:
            reach[i] = reach[n.a];
            break;
        default:
            reach[i] = (reach[n.a] & reach[n.b]) && segment_meets(n.bounds, ray);
            break;
        }
    }
}

namespace {

/// evaluate() over the reachable nodes only: a difference or union whose right operand is out
/// of reach is its left operand, a union whose left operand is out of reach its right one.
Spans evaluate_reachable(const Tree& tree, std::int32_t node, const Ray& ray,
                         const std::uint8_t* reach, EvalCounters* counters) {
    for (;;) {
        const Node& n = tree.nodes()[std::size_t(node)];
        if (!reach[node]) return {};
        if (n.op == Op::leaf) {
            if (counters) ++counters->leaf_tests;
            return leaf_spans(tree.leaves()[std::size_t(n.a)], n.a, ray);
        }
        if (n.op != Op::intersect && !reach[n.b]) {
            node = n.a;
            continue;
        }
        if (n.op == Op::unite && !reach[n.a]) {
            node = n.b;
            continue;
        }
        break;
    }
    const Node& n = tree.nodes()[std::size_t(node)];
    Spans a = evaluate_reachable(tree, n.a, ray, reach, counters);
    const bool a_empty = a.spans.empty() && a.points.empty();
    if (a_empty && n.op != Op::unite) return {};
    Spans b = evaluate_reachable(tree, n.b, ray, reach, counters);
    if (b.spans.empty() && b.points.empty() && n.op != Op::intersect) return a;
    if (a_empty) return b; // a union with nothing
    if (counters) ++counters->combines;
    return combine(n.op, a, b);
}

/// The node-bounds evaluator of evaluate(), counting.
Spans evaluate_counted(const Tree& tree, std::int32_t node, const Ray& ray,
                       EvalCounters& counters) {
    const Node& n = tree.nodes()[std::size_t(node)];
    if (!segment_meets(n.bounds, ray)) return {};
    if (n.op == Op::leaf) {
        ++counters.leaf_tests;
        return leaf_spans(tree.leaves()[std::size_t(n.a)], n.a, ray);
    }
    Spans a = evaluate_counted(tree, n.a, ray, counters);
    const bool a_empty = a.spans.empty() && a.points.empty();
    if (a_empty && n.op != Op::unite) return {};
    Spans b = evaluate_counted(tree, n.b, ray, counters);
    if (b.spans.empty() && b.points.empty() && n.op != Op::intersect) return a;
    ++counters.combines;
    return combine(n.op, a, b);
}

/// The root's spans by the tree's culling mode.
Spans evaluate_root(const Tree& tree, const Ray& ray, EvalCounters* counters) {
    if (tree.culling() == Culling::node_bounds)
        return counters ? evaluate_counted(tree, tree.root(), ray, *counters)
                        : evaluate(tree, tree.root(), ray);
    // The root's box first: a ray that misses the whole tree needs no sweep.
    if (!segment_meets(tree.bounds(), ray)) return {};
    std::uint8_t small[512];
    std::unique_ptr<std::uint8_t[]> big;
    const std::size_t nn = tree.nodes().size();
    std::uint8_t* reach = nn <= 512 ? small : (big.reset(new std::uint8_t[nn]), big.get());
    reachable1(tree, ray, reach);
    return evaluate_reachable(tree, tree.root(), ray, reach, counters);
}

} // namespace

CsgHit first_boundary(const Spans& s, float tmin, float tmax) {
    CsgHit h;
    h.at.t = kInf;
    auto consider = [&](const Boundary& b) {
        if (b.t > tmin && b.t <= tmax && b.t < h.at.t) {
            h.at = b;
            h.hit = true;
        }
    };
    for (const Span& span : s.spans) {
        if (span.in.t > tmax) break;
        consider(span.in);
        consider(span.out);
    }
    // Surface hits lose ties to span boundaries, and among themselves the lowest (leaf, prim)
    // wins (the packet evaluator keeps them unsorted and applies the same rule).
    bool point = false;
    for (const Boundary& p : s.points) {
        if (!(p.t > tmin && p.t <= tmax)) continue;
        const bool better =
            p.t < h.at.t || (point && p.t == h.at.t &&
                             (p.leaf < h.at.leaf || (p.leaf == h.at.leaf && p.prim < h.at.prim)));
        if (better) h.at = p, h.hit = true, point = true;
    }
    return h;
}

CsgHit intersect1(const Tree& tree, const Ray& ray, EvalCounters* counters) {
    if (tree.nodes().empty() || !finite_rays<1>(ray)) return {};
    CsgHit h = first_boundary(evaluate_root(tree, ray, counters), ray.tmin, ray.tmax);
    if (h.hit) h.at.n = normalize_scaled(h.at.n);
    return h;
}

bool occluded1(const Tree& tree, const Ray& ray, EvalCounters* counters) {
    if (tree.nodes().empty() || !finite_rays<1>(ray)) return false;
    return first_boundary(evaluate_root(tree, ray, counters), ray.tmin, ray.tmax).hit;
}

bool contains(const Tree& tree, std::int32_t node, const Vec3& p) {
    const Node& n = tree.nodes()[std::size_t(node)];
    if (n.op != Op::leaf) return apply(n.op, contains(tree, n.a, p), contains(tree, n.b, p));
    const Leaf& l = tree.leaves()[std::size_t(n.a)];
    const Vec3 q = l.world_to_object.point(p);
    switch (l.kind) {
    case LeafKind::sphere:
        return dot(q, q) <= l.radius * l.radius;
    case LeafKind::cylinder:
        return q.x * q.x + q.z * q.z <= l.radius * l.radius && std::fabs(q.y) <= 0.5f * l.height;
    case LeafKind::box:
        return std::fabs(q.x) <= l.half_size.x && std::fabs(q.y) <= l.half_size.y &&
               std::fabs(q.z) <= l.half_size.z;
    case LeafKind::mesh: {
        // Parity along a fixed skew direction.
        const Ray r{p, {0.5773f, 0.5774f, 0.5775f}, 0.0f, kInf};
        return inside(leaf_spans(l, n.a, r).spans, 0.0f);
    }
    default:
        return false;
    }
}

} // namespace pips::csg
