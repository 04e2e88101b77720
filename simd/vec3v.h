#pragma once
// Vec3v<K>: three vfloat<K>, one 3-vector per lane (SoA). Vec3v<1> is the scalar Vec3.

#include "simd/arith.h"
#include "simd/memory.h"

namespace pips {

template <int K>
struct Vec3v {
    using Float = vfloat<K>;
    Float x, y, z;

    Vec3v() = default;
    constexpr Vec3v(Float x_, Float y_, Float z_) : x(x_), y(y_), z(z_) {}
    /// Broadcast: every lane holds the same vector.
    /// (A template, so that for K = 1 it is not mistaken for the copy constructor.)
    template <int J>
    requires(J == 1 && K > 1) explicit Vec3v(const Vec3v<J>& v) : x(v.x), y(v.y), z(v.z) {}

    Float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    const Float& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

    Vec3v& operator+=(const Vec3v& b) { return *this = *this + b; }
    Vec3v& operator-=(const Vec3v& b) { return *this = *this - b; }
    Vec3v& operator*=(const Float& s) { return *this = *this * s; }

    friend Vec3v operator+(const Vec3v& a, const Vec3v& b) {
        return {a.x + b.x, a.y + b.y, a.z + b.z};
    }
    friend Vec3v operator-(const Vec3v& a, const Vec3v& b) {
        return {a.x - b.x, a.y - b.y, a.z - b.z};
    }
    friend Vec3v operator-(const Vec3v& a) { return {-a.x, -a.y, -a.z}; }
    /// Component-wise product.
    friend Vec3v operator*(const Vec3v& a, const Vec3v& b) {
        return {a.x * b.x, a.y * b.y, a.z * b.z};
    }
    friend Vec3v operator*(const Vec3v& a, const Float& s) { return {a.x * s, a.y * s, a.z * s}; }
    friend Vec3v operator*(const Float& s, const Vec3v& a) { return {a.x * s, a.y * s, a.z * s}; }
    friend Vec3v operator/(const Vec3v& a, const Float& s) { return {a.x / s, a.y / s, a.z / s}; }
};

using Vec3 = Vec3v<1>;

template <int K>
inline vfloat<K> dot(const Vec3v<K>& a, const Vec3v<K>& b) {
    return fma(a.x, b.x, fma(a.y, b.y, a.z * b.z));
}
template <int K>
inline Vec3v<K> cross(const Vec3v<K>& a, const Vec3v<K>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <int K>
inline vfloat<K> length_squared(const Vec3v<K>& a) {
    return dot(a, a);
}
template <int K>
inline vfloat<K> length(const Vec3v<K>& a) {
    return sqrt(dot(a, a));
}
/// a / |a|; the zero vector gives NaN components, as the division does.
template <int K>
inline Vec3v<K> normalize(const Vec3v<K>& a) {
    return a / length(a);
}
template <int K>
inline Vec3v<K> min(const Vec3v<K>& a, const Vec3v<K>& b) {
    return {min(a.x, b.x), min(a.y, b.y), min(a.z, b.z)};
}
template <int K>
inline Vec3v<K> max(const Vec3v<K>& a, const Vec3v<K>& b) {
    return {max(a.x, b.x), max(a.y, b.y), max(a.z, b.z)};
}
template <int K>
inline Vec3v<K> abs(const Vec3v<K>& a) {
    return {abs(a.x), abs(a.y), abs(a.z)};
}
template <int K>
inline Vec3v<K> select(const vbool<K>& m, const Vec3v<K>& a, const Vec3v<K>& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
/// Component-wise reciprocal (rcp's rules: +-0 gives +-inf), for ray directions in slab tests.
template <int K>
inline Vec3v<K> rcp(const Vec3v<K>& a) {
    return {rcp(a.x), rcp(a.y), rcp(a.z)};
}

/// Lane i as a scalar Vec3.
template <int K>
inline Vec3 lane(const Vec3v<K>& a, int i) {
    return {lane(a.x, i), lane(a.y, i), lane(a.z, i)};
}

} // namespace pips
