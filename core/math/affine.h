#pragma once
// Affine: a 3x4 transform (linear part and translation) with inverse and normal transform.

#include <cmath>

#include "core/math/vec3.h"

namespace pips {

/// x' = L x + p, with L stored as its three columns. Transforms of scene nodes (Inventor's
/// Transform, Rotation, Scale, MatrixTransform) compose into one Affine per shape.
struct Affine {
    Vec3 cx{1, 0, 0}, cy{0, 1, 0}, cz{0, 0, 1};
    Vec3 p{0, 0, 0};

    static Affine identity() { return {}; }
    static Affine translate(const Vec3& t) { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, t}; }
    static Affine scale(const Vec3& s) {
        return {{s.x, 0, 0}, {0, s.y, 0}, {0, 0, s.z}, {0, 0, 0}};
    }
    /// Rotation by `radians` about `axis` (normalised here), right-handed (Rodrigues).
    static Affine rotate(const Vec3& axis, float radians) {
        const Vec3 a = normalize(axis);
        const float c = std::cos(radians), s = std::sin(radians), k = 1.0f - c;
        return {{c + a.x * a.x * k, a.y * a.x * k + a.z * s, a.z * a.x * k - a.y * s},
                {a.x * a.y * k - a.z * s, c + a.y * a.y * k, a.z * a.y * k + a.x * s},
                {a.x * a.z * k + a.y * s, a.y * a.z * k - a.x * s, c + a.z * a.z * k},
                {0, 0, 0}};
    }
    /// Row-major 3x4 [L | p].
    static Affine from_rows(const float m[12]) {
        return {{m[0], m[4], m[8]}, {m[1], m[5], m[9]}, {m[2], m[6], m[10]}, {m[3], m[7], m[11]}};
    }

    float determinant() const { return dot(cx, cross(cy, cz)); }

    /// The inverse from the adjugate. A singular transform (determinant 0) gives non-finite
    /// entries; callers that accept scene input check determinant() first and report the node.
    Affine inverse() const {
        // Rows of L^-1 are the cross products of L's columns over the determinant.
        const Vec3 r0 = cross(cy, cz), r1 = cross(cz, cx), r2 = cross(cx, cy);
        const float inv_det = 1.0f / dot(cx, r0);
        Affine inv;
        inv.cx = Vec3{r0.x, r1.x, r2.x} * inv_det;
        inv.cy = Vec3{r0.y, r1.y, r2.y} * inv_det;
        inv.cz = Vec3{r0.z, r1.z, r2.z} * inv_det;
        inv.p = -(inv.cx * p.x + inv.cy * p.y + inv.cz * p.z);
        return inv;
    }

    /// this * b: apply b first, then this.
    friend Affine operator*(const Affine& a, const Affine& b) {
        return {a.linear(b.cx), a.linear(b.cy), a.linear(b.cz), a.point(b.p)};
    }

    /// L v and L v + p; the same arithmetic as transform_vector / transform_point below.
    Vec3 linear(const Vec3& v) const;
    Vec3 point(const Vec3& v) const;
};

/// Points and vectors of a packet through one transform (object-space intersection).
template <int K>
inline Vec3v<K> transform_point(const Affine& m, const Vec3v<K>& v) {
    return {fma(vfloat<K>(m.cx.x), v.x,
                fma(vfloat<K>(m.cy.x), v.y, fma(vfloat<K>(m.cz.x), v.z, vfloat<K>(m.p.x)))),
            fma(vfloat<K>(m.cx.y), v.x,
                fma(vfloat<K>(m.cy.y), v.y, fma(vfloat<K>(m.cz.y), v.z, vfloat<K>(m.p.y)))),
            fma(vfloat<K>(m.cx.z), v.x,
                fma(vfloat<K>(m.cy.z), v.y, fma(vfloat<K>(m.cz.z), v.z, vfloat<K>(m.p.z))))};
}
template <int K>
inline Vec3v<K> transform_vector(const Affine& m, const Vec3v<K>& v) {
    return {fma(vfloat<K>(m.cx.x), v.x, fma(vfloat<K>(m.cy.x), v.y, vfloat<K>(m.cz.x) * v.z)),
            fma(vfloat<K>(m.cx.y), v.x, fma(vfloat<K>(m.cy.y), v.y, vfloat<K>(m.cz.y) * v.z)),
            fma(vfloat<K>(m.cx.z), v.x, fma(vfloat<K>(m.cy.z), v.y, vfloat<K>(m.cz.z) * v.z))};
}
/// A normal of object space to world space, given the *inverse* of the object-to-world transform:
/// n' = (L^-1)^T n, which stays perpendicular to transformed surfaces under non-uniform scale.
/// Not normalised.
template <int K>
inline Vec3v<K> transform_normal(const Affine& inverse, const Vec3v<K>& n) {
    return {fma(vfloat<K>(inverse.cx.x), n.x,
                fma(vfloat<K>(inverse.cx.y), n.y, vfloat<K>(inverse.cx.z) * n.z)),
            fma(vfloat<K>(inverse.cy.x), n.x,
                fma(vfloat<K>(inverse.cy.y), n.y, vfloat<K>(inverse.cy.z) * n.z)),
            fma(vfloat<K>(inverse.cz.x), n.x,
                fma(vfloat<K>(inverse.cz.y), n.y, vfloat<K>(inverse.cz.z) * n.z))};
}

inline Vec3 Affine::linear(const Vec3& v) const {
    return transform_vector<1>(*this, v);
}
inline Vec3 Affine::point(const Vec3& v) const {
    return transform_point<1>(*this, v);
}

} // namespace pips
