#pragma once
// Bounds of the part of a triangle inside a box or on one side of a plane: what a spatial split
// (core/bvh/build.cpp) gives each of the references it makes of one triangle.

#include <algorithm>
#include <cmath>

#include "core/math/aabb.h"

namespace pips::bvh {

namespace clip_detail {

struct DVec {
    double v[3];
};

/// At most 3 vertices plus one per clipping plane (six of them).
constexpr int kMaxVertices = 9;

/// Sutherland-Hodgman against one plane: keeps the part with sign * (x[axis] - pos) <= 0. A
/// vertex made on the plane gets x[axis] = pos exactly, so both sides of a split share it.
inline int clip_plane(const DVec* in, int n, DVec* out, int axis, double pos, double sign) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
        const DVec& a = in[i];
        const DVec& b = in[(i + 1) % n];
        const double da = sign * (a.v[axis] - pos), db = sign * (b.v[axis] - pos);
        if (da <= 0.0) out[m++] = a;
        if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
            const double t = da / (da - db);
            DVec p;
            for (int k = 0; k < 3; ++k) p.v[k] = a.v[k] + t * (b.v[k] - a.v[k]);
            p.v[axis] = pos;
            out[m++] = p;
        }
    }
    return m;
}

/// float(x) rounded toward -inf (down) or +inf (up).
inline float round_down(double x) {
    const float f = float(x);
    return double(f) > x ? std::nextafter(f, -kInf) : f;
}
inline float round_up(double x) {
    const float f = float(x);
    return double(f) < x ? std::nextafter(f, kInf) : f;
}

} // namespace clip_detail

/// The bounds of triangle (a, b, c) inside `box`: the triangle clipped to the box's six planes
/// (Sutherland and Hodgman 1974) and the bounds of the polygon that is left, empty when nothing
/// is. Conservative: the clipping runs in double, whose error after six planes stays below
/// 2^-45 of the largest vertex coordinate on each axis; the bounds are widened by that and
/// rounded outward to float, then cut to the box (which holds the true part exactly). Double
/// also keeps edges between coordinates near +-FLT_MAX finite.
inline AABB clip_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const AABB& box) {
    using namespace clip_detail;
    DVec poly[2][kMaxVertices];
    int n = 3;
    const Vec3* v[3] = {&a, &b, &c};
    double magnitude[3] = {0, 0, 0};
    AABB tri = AABB::of_point(a);
    tri.extend(b).extend(c);
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            poly[0][i].v[k] = double((*v[i])[k]);
            magnitude[k] = std::max(magnitude[k], std::fabs(poly[0][i].v[k]));
        }
    int cur = 0;
    for (int k = 0; k < 3 && n > 0; ++k) {
        // Only planes that cut the triangle's bounds change the polygon.
        if (box.lo[k] > tri.lo[k]) {
            n = clip_plane(poly[cur], n, poly[1 - cur], k, double(box.lo[k]), -1.0);
            cur = 1 - cur;
        }
        if (n > 0 && box.hi[k] < tri.hi[k]) {
            n = clip_plane(poly[cur], n, poly[1 - cur], k, double(box.hi[k]), 1.0);
            cur = 1 - cur;
        }
    }
    if (n == 0) return AABB::empty();
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = poly[cur][0].v[k];
    for (int i = 1; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], poly[cur][i].v[k]);
            hi[k] = std::max(hi[k], poly[cur][i].v[k]);
        }
    AABB out;
    for (int k = 0; k < 3; ++k) {
        const double slack = std::ldexp(magnitude[k], -45);
        out.lo[k] = round_down(lo[k] - slack);
        out.hi[k] = round_up(hi[k] + slack);
    }
    return out.intersect(box).intersect(tri);
}

/// The bounds of triangle (a, b, c) on either side of the plane x[axis] = pos, each cut to
/// `box` (the bounds the reference had): the estimate the spatial binning uses (Embree's
/// splitter does the same, kernels/builders/splitter.h). Three edges instead of a polygon clip;
/// the final references come from clip_triangle, which is tighter. The binning calls this for
/// every slab boundary a reference crosses, so it keeps to std::min and std::max (fmin and fmax,
/// which AABB uses for NaN's sake, are library calls here; the vertices are finite).
inline void split_triangle(const Vec3& a, const Vec3& b, const Vec3& c, int axis, float pos,
                           const AABB& box, AABB& left, AABB& right) {
    float llo[3] = {kInf, kInf, kInf}, lhi[3] = {-kInf, -kInf, -kInf};
    float rlo[3] = {kInf, kInf, kInf}, rhi[3] = {-kInf, -kInf, -kInf};
    auto add = [](float* lo, float* hi, const float* p) {
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    };
    const float v[3][3] = {{a.x, a.y, a.z}, {b.x, b.y, b.z}, {c.x, c.y, c.z}};
    for (int i = 0; i < 3; ++i) {
        const float* p = v[i];
        const float* q = v[(i + 1) % 3];
        if (p[axis] <= pos) add(llo, lhi, p);
        if (p[axis] >= pos) add(rlo, rhi, p);
        if ((p[axis] < pos && q[axis] > pos) || (p[axis] > pos && q[axis] < pos)) {
            // In double: the edge of two coordinates near +-FLT_MAX stays finite.
            const double t = (double(pos) - p[axis]) / (double(q[axis]) - p[axis]);
            float x[3];
            for (int k = 0; k < 3; ++k) x[k] = float(p[k] + t * (double(q[k]) - p[k]));
            x[axis] = pos;
            add(llo, lhi, x), add(rlo, rhi, x);
        }
    }
    for (int k = 0; k < 3; ++k) {
        const float lo = box.lo[k], hi = box.hi[k];
        left.lo[k] = std::max(llo[k], lo), left.hi[k] = std::min(lhi[k], k == axis ? pos : hi);
        right.lo[k] = std::max(rlo[k], k == axis ? pos : lo), right.hi[k] = std::min(rhi[k], hi);
    }
}

} // namespace pips::bvh
