#pragma once
// A die as a CSG tree, built inline by the seed's recipe: the fixture of the CSG benchmarks and
// tests (the scene's own die generator is scene/die.cpp). A cube minus a square prism along each
// of its 12 edges, plus 12 edge cylinders and 8 corner spheres (the rounded edges and corners),
// minus 21 pip spheres (1 to 6, opposite faces adding up to 7): 54 leaves.

#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry/csg.h"

namespace pips::csg {

struct TestDie {
    float size = 1.6f, edge_radius = 0.15f;
    float pip_radius = 0.13f, pip_depth = 0.05f, pip_spacing = 0.42f;
    /// balanced: - (+ (- cube prisms) (+ cylinders spheres)) pips with balanced unions of each
    /// group, as scene/die.cpp builds it (depth 9); chain: one operator per leaf in that order,
    /// ((cube - p1 - ... - p12) + c1 ... + s8) - pip1 ... - pip21 (depth 54), as a hand-written
    /// .csg file might list it.
    bool chain = false;
};

inline Tree make_test_die(const TestDie& o = {}) {
    const float h = 0.5f * o.size, re = o.edge_radius, rp = o.pip_radius;
    auto axis = [](int a, float v) {
        return Vec3{a == 0 ? v : 0.0f, a == 1 ? v : 0.0f, a == 2 ? v : 0.0f};
    };
    Tree t;
    const std::int32_t cube = t.box({Affine::identity(), {o.size, o.size, o.size}});
    struct Edge {
        int a;
        float s1, s2;
    };
    std::vector<Edge> edges;
    for (int a = 0; a < 3; ++a)
        for (float s1 : {-1.0f, 1.0f})
            for (float s2 : {-1.0f, 1.0f}) edges.push_back({a, s1, s2});
    std::vector<std::int32_t> prisms, rounds, pips;
    const float margin = 0.05f * o.size;
    for (const Edge& e : edges) {
        const int b = (e.a + 1) % 3, c = (e.a + 2) % 3;
        const float off = h - re + 0.5f * (re + margin);
        const Vec3 size =
            axis(e.a, o.size + 2 * margin) + axis(b, re + margin) + axis(c, re + margin);
        prisms.push_back(
            t.box({Affine::translate(axis(b, e.s1 * off) + axis(c, e.s2 * off)), size}));
    }
    for (const Edge& e : edges) {
        const int b = (e.a + 1) % 3, c = (e.a + 2) % 3;
        Affine turn; // object y along the edge
        turn.cy = axis(e.a, 1);
        turn.cz = axis(b, 1);
        turn.cx = axis(c, 1);
        turn.p = axis(b, e.s1 * (h - re)) + axis(c, e.s2 * (h - re));
        rounds.push_back(t.cylinder({turn, re, o.size - 2 * re}));
    }
    for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f})
            for (float sz : {-1.0f, 1.0f})
                rounds.push_back(t.sphere({Affine::translate(Vec3{sx, sy, sz} * (h - re)), re}));
    // Face value -> axis and sign: +z 1, +x 2, +y 3, -y 4, -x 5, -z 6.
    constexpr int kAxis[7] = {0, 2, 0, 1, 1, 0, 2};
    constexpr float kSign[7] = {0, 1, 1, 1, -1, -1, -1};
    for (int value = 1; value <= 6; ++value) {
        std::vector<std::pair<int, int>> at;
        switch (value) {
        case 1:
            at = {{0, 0}};
            break;
        case 2:
            at = {{-1, -1}, {1, 1}};
            break;
        case 3:
            at = {{-1, -1}, {0, 0}, {1, 1}};
            break;
        case 4:
            at = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
            break;
        case 5:
            at = {{-1, -1}, {1, -1}, {0, 0}, {-1, 1}, {1, 1}};
            break;
        default:
            at = {{-1, -1}, {-1, 0}, {-1, 1}, {1, -1}, {1, 0}, {1, 1}};
            break;
        }
        const int a = kAxis[value], b = (a + 1) % 3, c = (a + 2) % 3;
        for (const auto& [u, v] : at) {
            const Vec3 centre = axis(a, kSign[value] * (h + rp - o.pip_depth)) +
                                axis(b, float(u) * o.pip_spacing) +
                                axis(c, float(v) * o.pip_spacing);
            pips.push_back(t.sphere({Affine::translate(centre), rp}));
        }
    }
    if (o.chain) {
        std::int32_t n = cube;
        for (std::int32_t p : prisms) n = t.subtract(n, p);
        for (std::int32_t r : rounds) n = t.unite(n, r);
        for (std::int32_t p : pips) n = t.subtract(n, p);
        t.set_root(n);
        return t;
    }
    // Balanced unions of [lo, hi) of a group.
    auto unite = [&t](const std::vector<std::int32_t>& g, std::size_t lo, std::size_t hi,
                      auto& self) -> std::int32_t {
        if (hi - lo == 1) return g[lo];
        const std::size_t mid = lo + (hi - lo) / 2;
        const std::int32_t l = self(g, lo, mid, self);
        return t.unite(l, self(g, mid, hi, self));
    };
    const std::int32_t cut = t.subtract(cube, unite(prisms, 0, prisms.size(), unite));
    const std::int32_t body = t.unite(cut, unite(rounds, 0, rounds.size(), unite));
    t.set_root(t.subtract(body, unite(pips, 0, pips.size(), unite)));
    return t;
}

} // namespace pips::csg
