// core/bvh/build.h: the tree holds every primitive once, in single-kind bounded leaves, with
// conservative bounds, the same for any thread count, and survives degenerate input.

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
