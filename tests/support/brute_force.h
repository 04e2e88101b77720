#pragma once
// The oracle of the traversal kernels: every primitive against one ray, with the scalar
// intersectors, in double-checked float.

#include "core/geometry/box.h"
#include "core/geometry/cylinder.h"
#include "core/geometry/geometry.h"
#include "core/geometry/sphere.h"
#include "core/geometry/triangle.h"

namespace pips::test {

/// Closest hit by looping over all of input: kind, input index and t (prim -1 for a miss).
inline Hit brute_force_hit(const GeometryInput& in, const Ray& ray) {
    Hit best;
    best.t = ray.tmax, best.u = 0, best.v = 0, best.prim = -1, best.kind = 0, best.ng = {0, 0, 0};
    Ray r = ray;
    TriangleRay<1> tri(ray);
    for (std::size_t i = 0; i < in.triangles.size(); ++i) {
        tri.tmax = r.tmax;
        const auto& t = in.triangles[i];
        const TriangleHit<1> h = intersect_triangle<1>(tri, true, t.v0, t.v1, t.v2);
        if (!h.hit) continue;
        r.tmax = h.t;
        best.t = h.t, best.u = h.u, best.v = h.v, best.prim = int(i);
        best.kind = int(PrimKind::triangle);
        best.ng = normalize(cross(t.v1 - t.v0, t.v2 - t.v0));
    }
    auto shapes = [&](PrimKind kind, std::size_t n, auto&& object_ray, auto&& span_of) {
        for (std::size_t i = 0; i < n; ++i) {
            const Affine w2o = object_ray(i).inverse();
            const Ray o{w2o.point(r.org), w2o.linear(r.dir), r.tmin, r.tmax};
            const ShapeSpan<1> s = span_of(i, o);
            float t;
            Vec3 n;
            if (!first_crossing<1>(s, r.tmin, r.tmax, t, n)) continue;
            r.tmax = t;
            best.t = t, best.u = 0, best.v = 0, best.prim = int(i), best.kind = int(kind);
            best.ng = normalize(transform_normal<1>(w2o, n));
        }
    };
    shapes(
        PrimKind::sphere, in.spheres.size(),
        [&](std::size_t i) { return in.spheres[i].object_to_world; },
        [&](std::size_t i, const Ray& o) {
            return intersect_sphere<1>(o, {0, 0, 0}, in.spheres[i].radius);
        });
    shapes(
        PrimKind::cylinder, in.cylinders.size(),
        [&](std::size_t i) { return in.cylinders[i].object_to_world; },
        [&](std::size_t i, const Ray& o) {
            return intersect_cylinder<1>(o, in.cylinders[i].radius, in.cylinders[i].height);
        });
    shapes(
        PrimKind::box, in.boxes.size(), [&](std::size_t i) { return in.boxes[i].object_to_world; },
        [&](std::size_t i, const Ray& o) { return intersect_box<1>(o, in.boxes[i].size * 0.5f); });
    return best;
}

} // namespace pips::test
