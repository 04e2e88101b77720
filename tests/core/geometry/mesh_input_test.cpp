// core/geometry/mesh_input.h: indexed meshes appended as triangles, and their hits reported by
// input index.

#include <cstdint>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/geometry/mesh_input.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

// A unit square in z = 0 as four vertices and two triangles.
const float kSquare[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::uint32_t kSquareIndices[] = {0, 1, 2, 0, 2, 3};

} // namespace

TEST_CASE("an indexed mesh is appended corner by corner after what was there", "[geometry]") {
    std::vector<TriangleInput> triangles(3); // three already there
    const std::size_t first = append_triangle_mesh(triangles, kSquare, 4, kSquareIndices, 2);
    CHECK(first == 3);
    REQUIRE(triangles.size() == 5);
    CHECK(triangles[3].v1.x == 1.0f);
    CHECK(triangles[3].v2.y == 1.0f);
    CHECK(triangles[4].v2.x == 0.0f);
    CHECK(triangles[4].v2.y == 1.0f);
}

TEST_CASE("an index past the vertices names the triangle and appends nothing", "[geometry]") {
    std::vector<TriangleInput> triangles;
    const std::uint32_t bad[] = {0, 1, 2, 0, 2, 4};
    try {
        append_triangle_mesh(triangles, kSquare, 4, bad, 2);
        FAIL("no error");
    } catch (const Error& e) {
        CHECK(std::string(e.what()) == "triangle 1 names vertex 4 of 4");
    }
    CHECK(triangles.empty());
}

TEST_CASE("a hit on an appended mesh reports first plus the mesh's own index", "[geometry]") {
    GeometryInput in;
    in.triangles.push_back({{5, 5, 0}, {6, 5, 0}, {5, 6, 0}});
    const std::size_t first = append_triangle_mesh(in.triangles, kSquare, 4, kSquareIndices, 2);
    const Geometry g = Geometry::build(in);
    // (0.25, 0.75) lies above the diagonal: the mesh's triangle 1, weights of v1 and v2.
    const Hit h = g.intersect1(Ray{{0.25f, 0.75f, 1}, {0, 0, -1}, 0.0f, kInf});
    CHECK(h.prim == int(first) + 1);
    CHECK(h.t == Approx(1.0f));
    CHECK(h.u == Approx(0.25f));
    CHECK(h.v == Approx(0.5f));
}
