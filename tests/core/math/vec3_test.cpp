// core/math/vec3.h: the scalar helpers.

#include <cmath>
#include <random>

#include "core/math/vec3.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("max_dimension and components", "[math][vec3]") {
    CHECK(max_dimension(Vec3{1, 2, 3}) == 2);
    CHECK(max_dimension(Vec3{3, 2, 1}) == 0);
    CHECK(max_dimension(Vec3{1, 5, -3}) == 1);
    CHECK(max_dimension(Vec3{2, 2, 2}) == 0);
    CHECK(max_component(Vec3{-1, 4, 2}) == 4.0f);
    CHECK(min_component(Vec3{-1, 4, 2}) == -1.0f);
}

TEST_CASE("orthonormal_basis is orthonormal and right-handed for every direction", "[math][vec3]") {
    std::mt19937 rng(41);
    std::normal_distribution<float> g;
    std::vector<Vec3> normals = {{0, 0, 1},
                                 {0, 0, -1},
                                 {1, 0, 0},
                                 {0, -1, 0},
                                 normalize(Vec3{1e-7f, 0, -1}),
                                 normalize(Vec3{0, 1e-7f, 1})};
    for (int i = 0; i < 2000; ++i) normals.push_back(normalize(Vec3{g(rng), g(rng), g(rng)}));
    for (const Vec3& n : normals) {
        Vec3 t, b;
        orthonormal_basis(n, t, b);
        INFO("n = " << n.x << " " << n.y << " " << n.z);
        CHECK(std::fabs(length(t) - 1.0f) < 1e-5f);
        CHECK(std::fabs(length(b) - 1.0f) < 1e-5f);
        CHECK(std::fabs(dot(t, b)) < 1e-5f);
        CHECK(std::fabs(dot(t, n)) < 1e-5f);
        CHECK(std::fabs(dot(b, n)) < 1e-5f);
        CHECK(dot(cross(t, b), n) > 0.9999f);
    }
}
