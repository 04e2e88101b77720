// core/bvh/build.h: the tree holds every primitive once, in single-kind bounded leaves, with
// conservative bounds, the same for any thread count, and survives degenerate input.

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>

#include <tbb/global_control.h>

#include "core/bvh/build.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::bvh;

namespace {

std::vector<PrimRef> random_refs(std::uint32_t seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f), s(0.005f, 0.05f);
    std::vector<PrimRef> refs;
    for (int i = 0; i < n; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const Vec3 e{s(rng), s(rng), s(rng)};
        refs.push_back(
            {{c - e, c + e}, std::uint32_t(i % 7 == 0 ? 1 + i % 3 : 0), std::uint32_t(i)});
    }
    return refs;
}

void check_tree(const Tree& tree, const std::vector<PrimRef>& refs, const Config& config) {
    REQUIRE_FALSE(tree.nodes.empty());
    std::multiset<std::pair<int, std::uint32_t>> seen;
    // Walk from the root, checking that children lie in their parent's bounds.
    std::vector<std::pair<std::uint32_t, int>> stack = {{0, 1}};
    int depth = 0;
    while (!stack.empty()) {
        const auto [index, level] = stack.back();
        stack.pop_back();
        depth = std::max(depth, level);
        const Node& n = tree.nodes[index];
        if (n.is_leaf()) {
            CHECK(n.count() <= config.max_leaf_size);
            for (int j = 0; j < n.count(); ++j) {
                const PrimRef& r = tree.order[n.first + std::uint32_t(j)];
                CHECK(r.kind == n.kind());
                CHECK(n.bounds().contains(r.bounds.lo));
                CHECK(n.bounds().contains(r.bounds.hi));
                seen.insert({int(r.kind), r.index});
            }
            continue;
        }
        for (std::uint32_t c : {n.first, n.first + 1}) {
            CHECK(n.bounds().contains(tree.nodes[c].bounds().lo));
            CHECK(n.bounds().contains(tree.nodes[c].bounds().hi));
            stack.push_back({c, level + 1});
        }
    }
    CHECK(depth == tree.depth);
    CHECK(depth <= kMaxDepth);
    std::multiset<std::pair<int, std::uint32_t>> expected;
    for (const PrimRef& r : refs) expected.insert({int(r.kind), r.index});
    CHECK(seen == expected);
}

} // namespace

TEST_CASE("every primitive lands in exactly one single-kind leaf", "[bvh][build]") {
    for (int leaf : {1, 4, 8}) {
        Config config;
        config.max_leaf_size = leaf;
        const auto refs = random_refs(std::uint32_t(leaf), 20000);
        const Tree tree = build_tree(refs, config);
        INFO("max leaf " << leaf);
        check_tree(tree, refs, config);
        // Far below testing every primitive (20000), and not below one test.
        CHECK(sah_cost(tree, config) < 0.02 * double(refs.size()));
        CHECK(sah_cost(tree, config) > 1.0);
    }
}

TEST_CASE("the tree is the same for 1 and 2 threads", "[bvh][build]") {
    Config config;
    config.parallel_threshold = 256;
    // Above 65,536 primitives the builder bins and partitions in parallel blocks.
    const auto refs = random_refs(3, 150000);
    Tree one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = build_tree(refs, config);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = build_tree(refs, config);
    }
    REQUIRE(one.nodes.size() == two.nodes.size());
    CHECK(std::memcmp(one.nodes.data(), two.nodes.data(), one.nodes.size() * sizeof(Node)) == 0);
    for (std::size_t i = 0; i < one.order.size(); ++i)
        CHECK(one.order[i].index == two.order[i].index);
}

TEST_CASE("degenerate input: empty, one, identical, and NaN bounds", "[bvh][build]") {
    Config config;
    CHECK(build_tree({}, config).nodes.empty());
    const std::vector<PrimRef> one = {{{{0, 0, 0}, {1, 1, 1}}, 0u, 0}};
    const Tree t1 = build_tree(one, config);
    REQUIRE(t1.nodes.size() == 1);
    CHECK(t1.nodes[0].is_leaf());
    // 5000 copies of one box: no SAH split exists; median splits keep the depth bounded.
    std::vector<PrimRef> same;
    for (std::uint32_t i = 0; i < 5000; ++i) same.push_back({{{0, 0, 0}, {1, 1, 1}}, 1u, i});
    const Tree ts = build_tree(same, config);
    check_tree(ts, same, config);
    CHECK(ts.depth < 20);
    // NaN and empty bounds are dropped.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<PrimRef> bad = random_refs(4, 100);
    bad.push_back({{{nan, 0, 0}, {1, 1, 1}}, 0u, 1000});
    bad.push_back({AABB::empty(), 0u, 1001});
    const Tree tb = build_tree(bad, config);
    bad.resize(100);
    check_tree(tb, bad, config);
}

namespace {

/// Small triangles in [-1, 1]^3, one in twenty of them a long, thin sliver across the cube
/// instead (what spatial splits are for: their boxes overlap everything), and one triangle
/// spanning the whole scene.
std::vector<TriangleInput> sliver_triangles(std::uint32_t seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.01f, 0.05f);
    std::vector<TriangleInput> tris;
    for (int i = 0; i < n; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        const Vec3 e{w(rng), w(rng), w(rng)}, f{w(rng), -w(rng), w(rng)};
        if (i % 20 == 0)
            tris.push_back({a, b, b + e});
        else
            tris.push_back({a, a + e, a + f});
    }
    tris.push_back({{-1, -1, -1}, {1, -1, 1}, {0, 1, 0}});
    return tris;
}

std::vector<PrimRef> refs_of(const std::vector<TriangleInput>& tris) {
    std::vector<PrimRef> refs;
    for (std::size_t i = 0; i < tris.size(); ++i) {
        AABB b = AABB::of_point(tris[i].v0);
        b.extend(tris[i].v1).extend(tris[i].v2);
        refs.push_back({b, kTriangleKind, std::uint32_t(i)});
    }
    return refs;
}

/// The references of each triangle: inside their leaves' bounds and the triangle's own, with
/// every sampled point of the triangle in one of them; every triangle present; at most the
/// budget's duplicates.
void check_spatial_tree(const Tree& tree, const std::vector<TriangleInput>& tris,
                        const Config& config) {
    REQUIRE_FALSE(tree.nodes.empty());
    CHECK(tree.primitives == tris.size());
    CHECK(tree.order.size() <=
          tris.size() + std::size_t(std::floor(config.spatial_split_budget * tris.size())));
    std::vector<std::vector<AABB>> pieces(tris.size());
    std::vector<std::uint32_t> stack = {0};
    std::size_t in_leaves = 0;
    while (!stack.empty()) {
        const Node& n = tree.nodes[stack.back()];
        stack.pop_back();
        if (!n.is_leaf()) {
            for (std::uint32_t c : {n.first, n.first + 1}) {
                CHECK(n.bounds().contains(tree.nodes[c].bounds().lo));
                CHECK(n.bounds().contains(tree.nodes[c].bounds().hi));
                stack.push_back(c);
            }
            continue;
        }
        CHECK(n.count() <= config.max_leaf_size);
        for (int j = 0; j < n.count(); ++j) {
            const PrimRef& r = tree.order[n.first + std::uint32_t(j)];
            ++in_leaves;
            REQUIRE(r.index < tris.size());
            const TriangleInput& t = tris[r.index];
            AABB tb = AABB::of_point(t.v0);
            tb.extend(t.v1).extend(t.v2);
            CHECK(n.bounds().contains(r.bounds.lo));
            CHECK(n.bounds().contains(r.bounds.hi));
            CHECK(tb.contains(r.bounds.lo));
            CHECK(tb.contains(r.bounds.hi));
            pieces[r.index].push_back(r.bounds);
        }
    }
    CHECK(in_leaves == tree.order.size());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    int uncovered = 0;
    for (std::size_t i = 0; i < tris.size(); ++i) {
        REQUIRE_FALSE(pieces[i].empty());
        const TriangleInput& t = tris[i];
        for (int k = 0; k < 50; ++k) {
            double s = u(rng), v = u(rng);
            if (s + v > 1.0) s = 1.0 - s, v = 1.0 - v;
            Vec3 p;
            for (int a = 0; a < 3; ++a)
                p[a] = float(double(t.v0[a]) + (double(t.v1[a]) - t.v0[a]) * s +
                             (double(t.v2[a]) - t.v0[a]) * v);
            bool covered = false;
            for (const AABB& b : pieces[i]) covered = covered || b.contains(p);
            uncovered += !covered;
        }
    }
    CHECK(uncovered == 0);
}

} // namespace

TEST_CASE("spatial splits: references cover their triangles, within the budget",
          "[bvh][build][spatial]") {
    const std::vector<TriangleInput> tris = sliver_triangles(7, 3000);
    const std::vector<PrimRef> refs = refs_of(tris);
    Config config;
    config.spatial_splits = true;
    const Tree tree = build_tree(refs, config, tris);
    check_spatial_tree(tree, tris, config);
    INFO(tree.order.size() - tree.primitives << " duplicates");
    CHECK(tree.order.size() > tree.primitives);
    // Spatial splits are only taken where they lower the SAH, so the tree's cost is lower.
    Config off = config;
    off.spatial_splits = false;
    const Tree plain = build_tree(refs, off, tris);
    CHECK(plain.order.size() == plain.primitives);
    CHECK(sah_cost(tree, config) < sah_cost(plain, off));
    // Without the triangles (or with the option off) the build is the object-split one.
    const Tree no_tris = build_tree(refs, config);
    REQUIRE(no_tris.nodes.size() == plain.nodes.size());
    for (std::size_t i = 0; i < plain.nodes.size(); ++i)
        CHECK(std::memcmp(&plain.nodes[i], &no_tris.nodes[i], sizeof(Node)) == 0);
}

TEST_CASE("spatial splits never make more duplicates than the budget", "[bvh][build][spatial]") {
    const std::vector<TriangleInput> tris = sliver_triangles(11, 2000);
    const std::vector<PrimRef> refs = refs_of(tris);
    for (const float budget : {0.0f, 0.01f, 0.05f, 0.2f, 1.0f}) {
        Config config;
        config.spatial_splits = true;
        config.spatial_split_budget = budget;
        config.max_leaf_size = 4;
        const Tree tree = build_tree(refs, config, tris);
        INFO("budget " << budget << ": " << tree.order.size() << " references");
        check_spatial_tree(tree, tris, config);
        if (budget == 0.0f) CHECK(tree.order.size() == tris.size());
        if (budget >= 0.05f) CHECK(tree.order.size() > tris.size());
    }
}

TEST_CASE("spatial splits: the same tree for 1 and 2 threads, with mixed kinds",
          "[bvh][build][spatial]") {
    // Enough triangles for parallel subtrees and the parallel partition (above 2^16).
    std::vector<TriangleInput> tris = sliver_triangles(13, 90000);
    std::vector<PrimRef> refs = refs_of(tris);
    // Shapes are never split: they go by centroid and stay one reference each.
    for (std::uint32_t i = 0; i < 50; ++i)
        refs.push_back({{{-1.0f + 0.04f * float(i), -1, -1}, {-0.9f + 0.04f * float(i), 1, 1}},
                        std::uint32_t(1 + i % 3), // shape kinds: never split
                        i});
    Config config;
    config.spatial_splits = true;
    Tree one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = build_tree(refs, config, tris);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = build_tree(refs, config, tris);
    }
    REQUIRE(one.nodes.size() == two.nodes.size());
    REQUIRE(one.order.size() == two.order.size());
    CHECK(one.order.size() > one.primitives);
    CHECK(one.order.size() <= refs.size() + refs.size() / 5);
    for (std::size_t i = 0; i < one.nodes.size(); ++i)
        CHECK(std::memcmp(&one.nodes[i], &two.nodes[i], sizeof(Node)) == 0);
    std::size_t shape_refs = 0;
    for (std::size_t i = 0; i < one.order.size(); ++i) {
        CHECK(one.order[i].index == two.order[i].index);
        CHECK(one.order[i].bounds.lo.x == two.order[i].bounds.lo.x);
        shape_refs += one.order[i].kind != kTriangleKind;
    }
    CHECK(shape_refs == 50);
}
