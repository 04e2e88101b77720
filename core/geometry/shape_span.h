#pragma once
// ShapeSpan: where K rays' lines enter and leave a solid, with the normal at each crossing.

#include "simd/simd.h"

namespace pips {

/// The interval [t0, t1] of the ray's *line* inside the solid (it may begin before the ray's
/// tmin or end after its tmax: closest-hit callers take the first crossing inside the ray's
/// interval, CSG takes the whole span). n0 and n1 are the outward normals at the entry and the
/// exit, in the space the ray was given in, not normalised.
template <int K>
struct ShapeSpan {
    vbool<K> hit;
    vfloat<K> t0, t1;
    Vec3v<K> n0, n1;
};

/// The first crossing of a span inside (tmin, tmax]: the entry if it lies there, else the exit.
/// Returns the mask of lanes that have one, and writes its t and outward normal.
template <int K>
inline vbool<K> first_crossing(const ShapeSpan<K>& s, const vfloat<K>& tmin, const vfloat<K>& tmax,
                               vfloat<K>& t, Vec3v<K>& n) {
    const vbool<K> entry = s.hit & (s.t0 > tmin) & (s.t0 <= tmax);
    const vbool<K> exit = s.hit & (!entry) & (s.t1 > tmin) & (s.t1 <= tmax);
    t = select(entry, s.t0, s.t1);
    n = select(entry, s.n0, s.n1);
    return entry | exit;
}

} // namespace pips
