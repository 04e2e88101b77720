// core/bvh/depth_bound.h: a tree deeper than the traversal stacks is brought within kMaxDepth,
// keeping every leaf, and the kernels (traverse_single.h, traverse_packet.h) then find the same
// hits in it as brute force; trees within the bound are left as they are.

#include <cmath>
#include <cstring>
#include <random>
#include <set>

#include "core/bvh/depth_bound.h"
#include "core/bvh/traverse_packet.h"
#include "core/bvh/traverse_single.h"
#include "core/bvh/wide.h"
#include "core/geometry/triangle.h"
#include "tests/support/brute_force.h"
#include "tests/support/widths.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::bvh;

namespace {

/// Triangle k of n: a right triangle of legs 2 (n - k) / n at height z = (n - k) / n, so that
/// each one's box holds the boxes of all after it (nested, shrinking linearly).
GeometryInput nested_triangles(int n) {
    GeometryInput in;
    for (int k = 0; k < n; ++k) {
        const float h = float(n - k) / float(n);
        in.triangles.push_back({{0, 0, h}, {2 * h, 0, h}, {0, 2 * h, h}});
    }
    return in;
}

/// The tree no SAH builder makes but a degenerate one could: a caterpillar whose inner node k has
/// the leaf of triangle k and inner node k + 1 as children, n deep. Laid out as build_tree lays
/// trees out: node 2k + 1 is leaf k, node 2k + 2 its sibling.
Tree caterpillar(const GeometryInput& in) {
    const auto n = std::uint32_t(in.triangles.size());
    Tree tree;
    for (std::uint32_t k = 0; k < n; ++k) {
        const TriangleInput& t = in.triangles[k];
        AABB b = AABB::of_point(t.v0);
        b.extend(t.v1).extend(t.v2);
        tree.order.push_back({b, 0, k});
    }
    tree.nodes.resize(2 * n - 1);
    AABB below = tree.order[n - 1].bounds;
    tree.nodes[2 * (n - 1)] = Node::leaf(below, n - 1, 1, 0);
    for (std::uint32_t k = n - 1; k-- > 0;) {
        tree.nodes[2 * k + 1] = Node::leaf(tree.order[k].bounds, k, 1, 0);
        below.extend(tree.order[k].bounds);
        tree.nodes[2 * k] = Node::inner(below, 2 * k + 1, 0);
    }
    tree.depth = int(n);
    return tree;
}

/// Walks the tree: its depth, and its leaves as (first, count) with each in its parents' bounds.
int check_shape(const Tree& tree, std::multiset<std::pair<std::uint32_t, int>>& leaves) {
    std::vector<std::pair<std::uint32_t, int>> stack = {{0, 1}};
    int depth = 0;
    while (!stack.empty()) {
        const auto [index, level] = stack.back();
        stack.pop_back();
        depth = std::max(depth, level);
        const Node& node = tree.nodes[index];
        if (node.is_leaf()) {
            leaves.insert({node.first, node.count()});
            continue;
        }
        for (std::uint32_t c : {node.first, node.first + 1}) {
            REQUIRE(c > index); // children after their parent
            CHECK(node.bounds().contains(tree.nodes[c].bounds().lo));
            CHECK(node.bounds().contains(tree.nodes[c].bounds().hi));
            stack.push_back({c, level + 1});
        }
    }
    return depth;
}

std::multiset<std::pair<std::uint32_t, int>> leaves_of(const Tree& tree) {
    std::multiset<std::pair<std::uint32_t, int>> leaves;
    for (const Node& node : tree.nodes)
        if (node.is_leaf()) leaves.insert({node.first, node.count()});
    return leaves;
}

/// Rays from above the pile, down and slightly sideways (one octant: +x, +y, -z), from origins
/// spread over the triangles.
std::vector<Ray> down_rays(std::uint32_t seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> o(-0.2f, 1.2f), d(0.0f, 0.3f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i)
        rays.push_back({{o(rng), o(rng), 3.0f}, {d(rng), d(rng), -1.0f}, 0.0f, kInf});
    return rays;
}

} // namespace

TEST_CASE("trees within the depth bound are left as they are", "[bvh][depth]") {
    Tree tree = caterpillar(nested_triangles(100));
    const Tree before = tree;
    bound_depth(tree);
    CHECK(tree.depth == 100);
    REQUIRE(tree.nodes.size() == before.nodes.size());
    CHECK(std::memcmp(tree.nodes.data(), before.nodes.data(), tree.nodes.size() * sizeof(Node)) ==
          0);
}

TEST_CASE("a tree deeper than the traversal stacks is brought within the bound, keeping its leaves",
          "[bvh][depth]") {
    for (int bound : {kMaxDepth, 40}) {
        Tree tree = caterpillar(nested_triangles(3000));
        const auto leaves = leaves_of(tree);
        bound_depth(tree, bound);
        INFO("bound " << bound);
        std::multiset<std::pair<std::uint32_t, int>> seen;
        const int depth = check_shape(tree, seen);
        CHECK(depth == tree.depth);
        CHECK(depth <= bound);
        CHECK(depth > bound - 13); // the top of the caterpillar is kept, not all rebalanced
        CHECK(seen == leaves);
        CHECK(tree.nodes.size() == 2 * 3000 - 1);
    }
}

TEMPLATE_LIST_TEST_CASE("the kernels find brute force's hits in a bounded degenerate tree",
                        "[bvh][depth][traversal]", test::PacketWidths) {
    constexpr int K = TestType::value;
    const GeometryInput in = nested_triangles(2000);
    Tree tree = caterpillar(in);
    bound_depth(tree);
    REQUIRE(tree.depth <= kMaxDepth);
    const std::vector<WideNode> wide = collapse_wide(tree.nodes);
    // Leaves of the tree hold input triangles through tree.order; hits report the input index.
    auto test_leaf = [&](std::uint32_t first, int count, const Ray& ray, Hit& hit) {
        bool found = false;
        for (int j = 0; j < count; ++j) {
            const std::uint32_t id = tree.order[first + std::uint32_t(j)].index;
            const TriangleInput& t = in.triangles[id];
            TriangleRay<1> tri(ray);
            tri.tmax = hit.t;
            const TriangleHit<1> h = intersect_triangle<1>(tri, true, t.v0, t.v1, t.v2);
            if (!h.hit) continue;
            hit.t = h.t, hit.prim = std::int32_t(id);
            found = true;
        }
        return found;
    };
    const std::vector<Ray> rays = down_rays(7, 4000);
    int hits = 0;
    for (const Ray& r : rays) {
        const Hit want = test::brute_force_hit(in, r);
        Ray ray = r;
        Hit got;
        got.t = kInf, got.prim = -1;
        traverse_single<false, false>(
            wide.data(), ray,
            [&](std::uint32_t first, int count, std::uint32_t) {
                const bool found = test_leaf(first, count, ray, got);
                ray.tmax = got.t;
                return found;
            },
            nullptr);
        CHECK(got.prim == want.prim);
        CHECK(got.t == want.t);
        hits += want.prim >= 0;
        Ray any = r;
        CHECK(traverse_single<true, false>(
                  wide.data(), any,
                  [&](std::uint32_t first, int count, std::uint32_t) {
                      Hit h;
                      h.t = any.tmax;
                      return test_leaf(first, count, any, h);
                  },
                  nullptr) == (want.prim >= 0));
    }
    CHECK(hits > 1000);
    // Packets of K of the same rays, tested lane by lane at the leaves.
    for (std::size_t i = 0; i + K <= rays.size(); i += K) {
        alignas(64) float o[3][K], d[3][K];
        for (int l = 0; l < K; ++l)
            for (int k = 0; k < 3; ++k) o[k][l] = rays[i + l].org[k], d[k][l] = rays[i + l].dir[k];
        const RayK<K> packet{{load<K>(o[0]), load<K>(o[1]), load<K>(o[2])},
                             {load<K>(d[0]), load<K>(d[1]), load<K>(d[2])},
                             vfloat<K>(0.0f),
                             vfloat<K>(kInf)};
        alignas(64) float best[K];
        alignas(64) std::int32_t prim[K];
        for (int l = 0; l < K; ++l) best[l] = kInf, prim[l] = -1;
        traverse_packet<K, false, false>(
            wide.data(), packet, first_lanes<K>(K), false,
            [&](std::uint32_t first, int count, std::uint32_t, const vbool<K>& live, vbool<K>&,
                vfloat<K>& tmax) {
                bool found = false;
                for (std::uint32_t bits = movemask(live); bits; bits &= bits - 1) {
                    const int l = std::countr_zero(bits);
                    Hit h;
                    h.t = best[l], h.prim = prim[l];
                    if (test_leaf(first, count, rays[i + std::size_t(l)], h))
                        best[l] = h.t, prim[l] = h.prim, found = true;
                }
                tmax = load<K>(best);
                return found;
            },
            nullptr);
        for (int l = 0; l < K; ++l) {
            const Hit want = test::brute_force_hit(in, rays[i + std::size_t(l)]);
            CHECK(prim[l] == want.prim);
            CHECK(best[l] == want.t);
        }
    }
}

TEST_CASE("degenerate inputs build trees within the bound whose hits equal brute force",
          "[bvh][depth][geometry]") {
    // Nested by halves: triangle k of size and height 2^-(k mod 100), each size ten times. The
    // centroids pile up geometrically, so binned SAH peels a few off per level.
    GeometryInput halves;
    for (int k = 0; k < 1000; ++k) {
        const float h = std::ldexp(1.0f, -(k % 100));
        halves.triangles.push_back({{0, 0, h}, {2 * h, 0, h}, {0, 2 * h, h}});
    }
    // One triangle a thousand times over: no split separates them.
    GeometryInput same;
    for (int k = 0; k < 1000; ++k) same.triangles.push_back({{0, 0, 1}, {2, 0, 1}, {0, 2, 1}});
    for (const GeometryInput* in : {&halves, &same}) {
        Config config;
        config.max_leaf_size = 1;
        BuildReport report;
        const Geometry g = Geometry::build(*in, config, &report);
        INFO((in == &halves ? "nested by halves" : "identical") << ", depth " << report.depth);
        CHECK(report.depth <= kMaxDepth);
        CHECK(report.depth > 10);
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> e(-24.0f, 1.0f);
        int hits = 0;
        for (int i = 0; i < 3000; ++i) {
            // From just above some scale: the hit is the highest triangle below, deep in the tree.
            const Ray r{{std::exp2(e(rng)), std::exp2(e(rng)), 1.5f * std::exp2(e(rng))},
                        {0.0f, 0.0f, -1.0f},
                        0.0f,
                        kInf};
            const Hit want = test::brute_force_hit(*in, r), got = g.intersect1(r);
            CHECK(got.t == want.t);
            CHECK((got.prim >= 0) == (want.prim >= 0));
            CHECK(g.occluded1(r) == (want.prim >= 0));
            hits += want.prim >= 0;
        }
        CHECK(hits > 100);
    }
}
