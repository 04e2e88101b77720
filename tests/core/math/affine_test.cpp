// core/math/affine.h: composition, inverse, and normals under non-uniform scale.

#include <cmath>
#include <random>

#include "core/math/affine.h"
#include "tests/support/float_cases.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

/// Translation up to 100, any rotation, scales from 1e-3 to 1e3; min_scale reports the smallest.
Affine random_affine(std::mt19937& rng, float* min_scale = nullptr) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<float> log_scale(-3.0f, 3.0f);
    const Vec3 s{std::pow(10.0f, log_scale(rng)), std::pow(10.0f, log_scale(rng)),
                 std::pow(10.0f, log_scale(rng))};
    if (min_scale) *min_scale = min_component(s);
    const Vec3 axis{u(rng), u(rng), u(rng) + 1e-3f};
    return Affine::translate({u(rng) * 100, u(rng) * 100, u(rng) * 100}) *
           Affine::rotate(axis, u(rng) * 3.14159f) * Affine::scale(s);
}

double distance(const Vec3& a, const Vec3& b) {
    return double(length(a - b));
}

} // namespace

TEST_CASE("basic transforms have the textbook values", "[math][affine]") {
    const Affine r = Affine::rotate({0, 0, 1}, 3.14159265f / 2);
    CHECK(distance(r.linear({1, 0, 0}), {0, 1, 0}) < 1e-6);
    CHECK(distance(r.linear({0, 1, 0}), {-1, 0, 0}) < 1e-6);
    const Affine t = Affine::translate({1, 2, 3});
    CHECK(distance(t.point({1, 1, 1}), {2, 3, 4}) == 0.0);
    CHECK(distance(t.linear({1, 1, 1}), {1, 1, 1}) == 0.0);
    // Order: (t * s)(x) = t(s(x)).
    const Affine ts = t * Affine::scale({2, 2, 2});
    CHECK(distance(ts.point({1, 0, 0}), {3, 2, 3}) == 0.0);
    CHECK(Affine::scale({2, 3, 4}).determinant() == 24.0f);
    const float rows[12] = {1, 0, 0, 5, 0, 2, 0, 6, 0, 0, 3, 7};
    CHECK(distance(Affine::from_rows(rows).point({1, 1, 1}), {6, 8, 10}) == 0.0);
}

TEST_CASE("inverse undoes random transforms with scales from 1e-3 to 1e3", "[math][affine]") {
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f);
    for (int i = 0; i < 500; ++i) {
        float s_min = 0;
        const Affine m = random_affine(rng, &s_min);
        const Affine inv = m.inverse();
        const Vec3 x{u(rng), u(rng), u(rng)};
        const Vec3 y = m.point(x);
        const Vec3 back = inv.point(y);
        // Rounding in y is about eps (|y| + |p|); the inverse magnifies it by 1 / min scale.
        const double eps = 1.2e-7;
        const double bound = 16 * eps * (double(length(y)) + double(length(m.p))) / s_min +
                             16 * eps * double(length(x));
        INFO("iteration " << i << " min scale " << s_min);
        CHECK(distance(back, x) < bound);
        const Affine id = inv * m;
        for (const Vec3& e : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
            CHECK(distance(id.linear(e), e) < 16 * eps * 1e3 / s_min);
        }
    }
    const Affine singular = Affine::scale({1, 0, 1});
    CHECK(singular.determinant() == 0.0f);
    CHECK_FALSE(std::isfinite(singular.inverse().cx.x));
}

TEST_CASE("transform_normal keeps normals perpendicular under non-uniform scale",
          "[math][affine]") {
    std::mt19937 rng(43);
    std::normal_distribution<float> g;
    for (int i = 0; i < 500; ++i) {
        const Affine m = random_affine(rng);
        const Affine inv = m.inverse();
        const Vec3 n = normalize(Vec3{g(rng), g(rng), g(rng)});
        Vec3 t, b;
        orthonormal_basis(n, t, b);
        const Vec3 nw = normalize(transform_normal<1>(inv, n));
        CHECK(std::fabs(dot(nw, normalize(m.linear(t)))) < 1e-3f);
        CHECK(std::fabs(dot(nw, normalize(m.linear(b)))) < 1e-3f);
    }
    // The classic case: a 45-degree normal under scale (2, 1, 1) tilts toward y, not x.
    const Affine s = Affine::scale({2, 1, 1});
    const Vec3 nw = normalize(transform_normal<1>(s.inverse(), normalize(Vec3{1, 1, 0})));
    CHECK(nw.y > nw.x);
    CHECK(std::fabs(dot(nw, s.linear(Vec3{1, -1, 0}))) < 1e-6f);
}

TEST_CASE("packet transforms equal the scalar ones bit for bit", "[math][affine]") {
    std::mt19937 rng(44);
    const Affine m = random_affine(rng);
    const auto xs = pips::test::random_floats(3 * W, 45, -10, 10);
    const Vec3v<W> v{load_unaligned<W>(&xs[0]), load_unaligned<W>(&xs[W]),
                     load_unaligned<W>(&xs[2 * W])};
    const auto p = transform_point<W>(m, v), d = transform_vector<W>(m, v),
               n = transform_normal<W>(m, v);
    for (int l = 0; l < W; ++l) {
        const Vec3 s{xs[l], xs[W + l], xs[2 * W + l]};
        const Vec3 ps = m.point(s), ds = m.linear(s), ns = transform_normal<1>(m, s);
        CHECK((lane(p, l).x == ps.x && lane(p, l).y == ps.y && lane(p, l).z == ps.z));
        CHECK((lane(d, l).x == ds.x && lane(d, l).y == ds.y && lane(d, l).z == ds.z));
        CHECK((lane(n, l).x == ns.x && lane(n, l).y == ns.y && lane(n, l).z == ns.z));
    }
}
