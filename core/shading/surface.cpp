#include "core/shading/surface.h"

#include <algorithm>
#include <cmath>

namespace pips {

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;
constexpr float kPi = 3.14159265358979323846f;

bool is_zero(const Vec3& v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

/// n turned to the side of the geometric normal ng (unit), normalised; ng itself when n is zero
/// or not finite.
Vec3 facing(const Vec3& n, const Vec3& ng) {
    const float len2 = dot(n, n);
    if (!(len2 > 0.0f) || !std::isfinite(len2)) return ng;
    const Vec3 u = n * (1.0f / std::sqrt(len2));
    return dot(u, ng) < 0.0f ? -u : u;
}

/// The attributes of a triangle at barycentric weights (u, v) of its corners v1 and v2.
SurfacePoint at_barycentric(const TriangleShading& sh, float u, float v, const Vec3& ng,
                            bool want_uv) {
    SurfacePoint sp;
    const float w = 1.0f - u - v;
    sp.ns = is_zero(sh.n0) && is_zero(sh.n1) && is_zero(sh.n2)
                ? ng
                : facing(sh.n0 * w + sh.n1 * u + sh.n2 * v, ng);
    if (want_uv) {
        sp.s = sh.s0 * w + sh.s1 * u + sh.s2 * v;
        sp.t = sh.t0 * w + sh.t1 * u + sh.t2 * v;
        sp.dpds = sh.dpds, sp.dpdt = sh.dpdt;
    }
    return sp;
}

/// Barycentric weights of p1 and p2 for the point of the triangle's plane nearest to p.
void barycentric(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p, float& u,
                 float& v) {
    const Vec3 e1 = p1 - p0, e2 = p2 - p0, d = p - p0;
    const float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2);
    const float d1 = dot(d, e1), d2 = dot(d, e2);
    const float denom = d11 * d22 - d12 * d12;
    if (!(denom > 0.0f)) {
        u = v = 0.0f;
        return;
    }
    u = std::clamp((d22 * d1 - d12 * d2) / denom, 0.0f, 1.0f);
    v = std::clamp((d11 * d2 - d12 * d1) / denom, 0.0f, 1.0f - u);
}

} // namespace

TriangleShading triangle_shading(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& n0,
                                 const Vec3& n1, const Vec3& n2, float s0, float t0, float s1,
                                 float t1, float s2, float t2) {
    TriangleShading sh;
    sh.n0 = n0, sh.n1 = n1, sh.n2 = n2;
    sh.s0 = s0, sh.t0 = t0, sh.s1 = s1, sh.t1 = t1, sh.s2 = s2, sh.t2 = t2;
    const float ds1 = s1 - s0, dt1 = t1 - t0, ds2 = s2 - s0, dt2 = t2 - t0;
    const float det = ds1 * dt2 - ds2 * dt1;
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    // Relative to the coordinates' own scale, so tiny textures on tiny triangles still count.
    const float scale = std::max({std::fabs(ds1), std::fabs(dt1), std::fabs(ds2), std::fabs(dt2)});
    if (std::fabs(det) > 1e-12f * scale * scale && std::isfinite(det)) {
        const float inv = 1.0f / det;
        sh.dpds = (e1 * dt2 - e2 * dt1) * inv;
        sh.dpdt = (e2 * ds1 - e1 * ds2) * inv;
    }
    return sh;
}

SurfacePoint shape_surface(const ShapeShading& shape, const Vec3& p, const Vec3& ng) {
    const Vec3 q = shape.to_object.point(p);
    // The object-space normal (up to scale): the transpose of the linear part applied to ng.
    const Vec3 no{dot(shape.to_world.cx, ng), dot(shape.to_world.cy, ng),
                  dot(shape.to_world.cz, ng)};
    float s = 0, t = 0;
    Vec3 dqds{0, 0, 0}, dqdt{0, 0, 0};
    // Around the y axis, seam at the back (-z), counter-clockwise seen from +y: s = 0.5 at +z.
    const auto around_y = [&]() {
        s = 0.5f + std::atan2(q.x, q.z) / kTwoPi;
        dqds = Vec3{q.z, 0.0f, -q.x} * kTwoPi;
    };
    switch (shape.kind) {
    case ShapeShading::Kind::sphere: {
        around_y();
        const float r = shape.radius;
        const float sy = std::clamp(q.y / r, -1.0f, 1.0f);
        t = 0.5f + std::asin(sy) / kPi;
        const float rho = std::sqrt(q.x * q.x + q.z * q.z);
        if (rho > 1e-6f * r) dqdt = Vec3{-q.y * q.x / rho, rho, -q.y * q.z / rho} * kPi;
        break;
    }
    case ShapeShading::Kind::cylinder: {
        const float r = shape.radius, h = shape.height;
        if (std::fabs(no.y) > 0.5f * std::sqrt(dot(no, no))) {
            // A cap: a disc cut from the texture square, upright seen from outside.
            const float sign = no.y > 0.0f ? 1.0f : -1.0f;
            s = 0.5f + q.x / (2.0f * r);
            t = 0.5f - sign * q.z / (2.0f * r);
            dqds = {2.0f * r, 0, 0};
            dqdt = {0, 0, -sign * 2.0f * r};
        } else {
            around_y();
            t = (q.y + 0.5f * h) / h;
            dqdt = {0, h, 0};
        }
        break;
    }
    case ShapeShading::Kind::box: {
        // The whole texture on each face, upright seen from outside (+y faces: top edge at -z).
        const Vec3 sz = shape.size;
        const int axis = max_dimension({std::fabs(no.x), std::fabs(no.y), std::fabs(no.z)});
        const float sign = no[axis] > 0.0f ? 1.0f : -1.0f;
        if (axis == 2) {
            s = 0.5f + sign * q.x / sz.x, t = 0.5f + q.y / sz.y;
            dqds = {sign * sz.x, 0, 0}, dqdt = {0, sz.y, 0};
        } else if (axis == 0) {
            s = 0.5f - sign * q.z / sz.z, t = 0.5f + q.y / sz.y;
            dqds = {0, 0, -sign * sz.z}, dqdt = {0, sz.y, 0};
        } else {
            s = 0.5f + q.x / sz.x, t = 0.5f - sign * q.z / sz.z;
            dqds = {sz.x, 0, 0}, dqdt = {0, 0, -sign * sz.z};
        }
        break;
    }
    }
    SurfacePoint sp;
    sp.ns = ng;
    const UvTransform& m = shape.uv;
    sp.s = m.a * s + m.b * t + m.c;
    sp.t = m.d * s + m.e * t + m.f;
    const Vec3 dpds = shape.to_world.linear(dqds), dpdt = shape.to_world.linear(dqdt);
    // Through the transform: [dP/ds' dP/dt'] = [dP/ds dP/dt] J^-1, J = [[a, b], [d, e]].
    const float det = m.a * m.e - m.b * m.d;
    if (det != 0.0f && std::isfinite(det)) {
        const float inv = 1.0f / det;
        sp.dpds = (dpds * m.e - dpdt * m.d) * inv;
        sp.dpdt = (dpdt * m.a - dpds * m.b) * inv;
    }
    return sp;
}

SurfacePoint surface_point(const SurfaceAttributes& a, const Hit& hit, const Vec3& p,
                           bool want_uv) {
    const std::size_t i = std::size_t(hit.prim);
    const auto shape = [&](const std::vector<ShapeShading>& list) {
        if (!want_uv || i >= list.size()) return SurfacePoint{hit.ng};
        return shape_surface(list[i], p, hit.ng);
    };
    switch (PrimKind(hit.kind)) {
    case PrimKind::triangle:
        if (i >= a.triangles.size()) return SurfacePoint{hit.ng};
        return at_barycentric(a.triangles[i], hit.u, hit.v, hit.ng, want_uv);
    case PrimKind::sphere:
        return shape(a.spheres);
    case PrimKind::cylinder:
        return shape(a.cylinders);
    case PrimKind::box:
        return shape(a.boxes);
    case PrimKind::csg: {
        if (i >= a.csg.size()) return SurfacePoint{hit.ng};
        const CsgSurface& c = a.csg[i];
        if (!c.triangle) {
            if (!want_uv) return SurfacePoint{hit.ng};
            return shape_surface(a.csg_shapes[c.index], p, hit.ng);
        }
        const CsgTriangle& tri = a.csg_triangles[c.index];
        float u, v;
        barycentric(tri.p0, tri.p1, tri.p2, p, u, v);
        return at_barycentric(tri.shading, u, v, hit.ng, want_uv);
    }
    }
    return SurfacePoint{hit.ng};
}

} // namespace pips
