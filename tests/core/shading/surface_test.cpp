// core/shading/surface.h: per-triangle dP/ds, dP/dt; Inventor's default texture coordinates of
// spheres, cylinders and cubes at known points; the derivatives against finite differences of
// the mapping; smooth normals and CSG triangles' barycentrics.

#include <cmath>

#include "core/shading/surface.h"

#include "catch2/catch.hpp"

using namespace pips;

namespace {

ShapeShading shape(ShapeShading::Kind kind, const Affine& to_world = Affine::identity()) {
    ShapeShading s;
    s.kind = kind;
    s.to_world = to_world;
    s.to_object = to_world.inverse();
    return s;
}

void check_near(const Vec3& a, const Vec3& b, float eps) {
    CHECK(a.x == Approx(b.x).margin(eps));
    CHECK(a.y == Approx(b.y).margin(eps));
    CHECK(a.z == Approx(b.z).margin(eps));
}

/// Moving the point by h along dP/ds changes s by h and t by about nothing, and the same for t.
void check_derivatives(const ShapeShading& sh, const Vec3& p, const Vec3& ng) {
    const SurfacePoint a = shape_surface(sh, p, ng);
    const float h = 1e-3f;
    const SurfacePoint bs = shape_surface(sh, p + a.dpds * h, ng);
    const SurfacePoint bt = shape_surface(sh, p + a.dpdt * h, ng);
    CHECK((bs.s - a.s) / h == Approx(1.0f).margin(0.02));
    CHECK((bs.t - a.t) / h == Approx(0.0f).margin(0.02));
    CHECK((bt.t - a.t) / h == Approx(1.0f).margin(0.02));
    CHECK((bt.s - a.s) / h == Approx(0.0f).margin(0.02));
}

} // namespace

TEST_CASE("a triangle's dP/ds and dP/dt reproduce its edges", "[shading][surface]") {
    const Vec3 p0{1, 2, 3}, p1{3, 2, 3}, p2{1, 2, 7};
    const Vec3 z{0, 0, 0};
    // s along p0->p1 (length 2 per unit s), t along p0->p2 (4 per unit t), scaled by 0.5.
    const TriangleShading sh = triangle_shading(p0, p1, p2, z, z, z, 0, 0, 0.5f, 0, 0, 0.5f);
    check_near(sh.dpds, {4, 0, 0}, 1e-5f);
    check_near(sh.dpdt, {0, 0, 8}, 1e-5f);
    // The solve holds for a sheared mapping too: e1 = dpds ds1 + dpdt dt1.
    const TriangleShading sk =
        triangle_shading(p0, p1, p2, z, z, z, 0.1f, 0.2f, 0.7f, 0.3f, 0.2f, 0.9f);
    check_near(sk.dpds * 0.6f + sk.dpdt * 0.1f, p1 - p0, 1e-4f);
    check_near(sk.dpds * 0.1f + sk.dpdt * 0.7f, p2 - p0, 1e-4f);
    // Collinear texture coordinates: no derivatives rather than huge ones.
    const TriangleShading deg = triangle_shading(p0, p1, p2, z, z, z, 0, 0, 1, 1, 2, 2);
    CHECK(deg.dpds.x == 0.0f);
    CHECK(deg.dpdt.z == 0.0f);
}

TEST_CASE("sphere default mapping: seam at the back, s counter-clockwise seen from +y",
          "[shading][surface]") {
    ShapeShading sh = shape(ShapeShading::Kind::sphere);
    sh.radius = 2.0f;
    const auto at = [&](const Vec3& p) { return shape_surface(sh, p, normalize(p)); };
    CHECK(at({0, 0, 2}).s == Approx(0.5f));   // front
    CHECK(at({0, 0, 2}).t == Approx(0.5f));   // equator
    CHECK(at({-2, 0, 0}).s == Approx(0.25f)); // left
    CHECK(at({2, 0, 0}).s == Approx(0.75f));  // right
    CHECK(at({0, 2, 0}).t == Approx(1.0f));   // north pole
    CHECK(at({0, -2, 0}).t == Approx(0.0f));
    const Vec3 p = normalize(Vec3{0.3f, 0.5f, 0.8f}) * 2.0f;
    check_derivatives(sh, p, normalize(p));
    // Placed and with a texture transform (s' = 2s + 0.1, t' = t - 0.2): still consistent.
    ShapeShading placed = shape(ShapeShading::Kind::sphere,
                                Affine::translate({5, -1, 2}) * Affine::rotate({1, 1, 0}, 0.7f));
    placed.radius = 2.0f;
    placed.uv = {2, 0, 0.1f, 0, 1, -0.2f};
    const Vec3 q = placed.to_world.point(p);
    check_derivatives(placed, q, normalize(placed.to_world.linear(p)));
}

TEST_CASE("cylinder default mapping: sides around y, caps as discs", "[shading][surface]") {
    ShapeShading sh = shape(ShapeShading::Kind::cylinder);
    sh.radius = 1.0f, sh.height = 4.0f;
    const SurfacePoint front = shape_surface(sh, {0, -2, 1}, {0, 0, 1});
    CHECK(front.s == Approx(0.5f));
    CHECK(front.t == Approx(0.0f)); // bottom edge of the side
    CHECK(shape_surface(sh, {0, 2, 1}, {0, 0, 1}).t == Approx(1.0f));
    const SurfacePoint top = shape_surface(sh, {1, 2, 0}, {0, 1, 0});
    CHECK(top.s == Approx(1.0f));
    CHECK(top.t == Approx(0.5f));
    CHECK(shape_surface(sh, {0, 2, -1}, {0, 1, 0}).t == Approx(1.0f)); // the top's top: the back
    CHECK(shape_surface(sh, {0, -2, -1}, {0, -1, 0}).t == Approx(0.0f));
    check_derivatives(sh, {std::sin(0.4f), 0.3f, std::cos(0.4f)},
                      {std::sin(0.4f), 0, std::cos(0.4f)});
    check_derivatives(sh, {0.2f, 2, 0.3f}, {0, 1, 0});
    check_derivatives(sh, {0.2f, -2, 0.3f}, {0, -1, 0});
}

TEST_CASE("cube default mapping: the whole texture upright on every face", "[shading][surface]") {
    ShapeShading sh = shape(ShapeShading::Kind::box, Affine::scale({2, 1, 1}));
    sh.size = {2, 4, 6}; // object space; the world cube is 4 x 4 x 6
    struct Face {
        Vec3 normal, lower_left; // object space: where (s, t) = (0, 0) is
    } faces[] = {{{0, 0, 1}, {-1, -2, 3}},   {{0, 0, -1}, {1, -2, -3}}, {{1, 0, 0}, {1, -2, 3}},
                 {{-1, 0, 0}, {-1, -2, -3}}, {{0, 1, 0}, {-1, 2, 3}},   {{0, -1, 0}, {-1, -2, -3}}};
    for (const Face& f : faces) {
        const Vec3 ng = normalize(sh.to_object.linear(f.normal)); // a scale keeps the axes
        const Vec3 centre = f.normal * std::fabs(dot(f.normal, Vec3{1, 2, 3}));
        const SurfacePoint c = shape_surface(sh, sh.to_world.point(centre), ng);
        CHECK(c.s == Approx(0.5f));
        CHECK(c.t == Approx(0.5f));
        const SurfacePoint ll = shape_surface(sh, sh.to_world.point(f.lower_left), ng);
        CHECK(ll.s == Approx(0.0f).margin(1e-6));
        CHECK(ll.t == Approx(0.0f).margin(1e-6));
        check_derivatives(sh, sh.to_world.point(f.lower_left * 0.5f), ng);
    }
}

TEST_CASE("surface_point: smooth normals, CSG triangles, flat fallbacks", "[shading][surface]") {
    SurfaceAttributes a;
    const Vec3 z{0, 0, 0};
    const Vec3 p0{0, 0, 0}, p1{1, 0, 0}, p2{0, 1, 0};
    a.triangles.push_back(triangle_shading(p0, p1, p2, {0, 0, 1}, normalize(Vec3{1, 0, 1}),
                                           normalize(Vec3{0, 1, 1}), 0, 0, 1, 0, 0, 1));
    a.triangles.push_back(triangle_shading(p0, p1, p2, z, z, z, 0, 0, 1, 0, 0, 1));
    Hit h;
    h.kind = int(PrimKind::triangle), h.prim = 0, h.u = 0.5f, h.v = 0.0f, h.ng = {0, 0, 1};
    SurfacePoint sp = surface_point(a, h, {0.5f, 0, 0}, true);
    check_near(sp.ns, normalize(Vec3{0.5f / std::sqrt(2.0f), 0, 0.5f + 0.5f / std::sqrt(2.0f)}),
               1e-5f);
    CHECK(sp.s == Approx(0.5f));
    // Geometric normal on the other side (a flipped, subtracted surface): ns follows it.
    h.ng = {0, 0, -1};
    CHECK(surface_point(a, h, {0.5f, 0, 0}, false).ns.z < 0.0f);
    h.prim = 1, h.ng = {0, 0, 1};
    check_near(surface_point(a, h, {0.5f, 0, 0}, false).ns, {0, 0, 1}, 0.0f); // flat
    // CSG: barycentrics from the point.
    a.csg.push_back({true, 0});
    a.csg_triangles.push_back({p0, p1, p2, a.triangles[0]});
    Hit c;
    c.kind = int(PrimKind::csg), c.prim = 0, c.ng = {0, 0, 1};
    const SurfacePoint cp = surface_point(a, c, {0.25f, 0.5f, 0}, true);
    CHECK(cp.s == Approx(0.25f));
    CHECK(cp.t == Approx(0.5f));
    // Kinds with no attributes: the geometric normal.
    Hit s;
    s.kind = int(PrimKind::sphere), s.prim = 3, s.ng = {0, 1, 0};
    check_near(surface_point(a, s, {0, 1, 0}, true).ns, {0, 1, 0}, 0.0f);
}
