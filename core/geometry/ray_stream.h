#pragma once
// RayStream and HitStream: rays and hits as structure-of-arrays, the unit of batched tracing.
// Packets are K consecutive entries; sizes are padded to a multiple of 16 with inactive rays
// (tmin > tmax), so every packet load is aligned and in bounds.

#include <cstddef>
#include <vector>

#include "core/geometry/hit.h"
#include "core/io/large_pages.h"
#include "core/math/ray.h"

namespace pips {

/// 64-byte aligned (a packet load of 16 floats), and on huge pages when large
/// (core/io/large_pages.h).
template <class T>
using AlignedVector = std::vector<T, LargePageAllocator<T, 64>>;

struct RayStream {
    AlignedVector<float> ox, oy, oz, dx, dy, dz, tmin, tmax;
    std::size_t count = 0; ///< rays pushed; the arrays hold count rounded up to 16

    std::size_t size() const { return count; }

    /// Room for n rays without reallocating (the arrays grow 16 rays at a time otherwise).
    void reserve(std::size_t n) {
        const std::size_t padded = (n + 15) / 16 * 16;
        for (auto* a : {&ox, &oy, &oz, &dx, &dy, &dz, &tmin, &tmax}) a->reserve(padded);
    }
    std::size_t padded_size() const { return ox.size(); }
    /// No rays, capacity kept (streams reused batch after batch allocate nothing).
    void clear() {
        for (auto* a : {&ox, &oy, &oz, &dx, &dy, &dz, &tmin, &tmax}) a->clear();
        count = 0;
    }

    void push(const Ray& r) {
        if (count == ox.size()) grow();
        ox[count] = r.org.x, oy[count] = r.org.y, oz[count] = r.org.z;
        dx[count] = r.dir.x, dy[count] = r.dir.y, dz[count] = r.dir.z;
        tmin[count] = r.tmin, tmax[count] = r.tmax;
        ++count;
    }
    Ray ray(std::size_t i) const {
        return {{ox[i], oy[i], oz[i]}, {dx[i], dy[i], dz[i]}, tmin[i], tmax[i]};
    }
    /// Rays first .. first + K - 1; first a multiple of K.
    template <int K>
    RayK<K> packet(std::size_t first) const {
        return {{load<K>(&ox[first]), load<K>(&oy[first]), load<K>(&oz[first])},
                {load<K>(&dx[first]), load<K>(&dy[first]), load<K>(&dz[first])},
                load<K>(&tmin[first]),
                load<K>(&tmax[first])};
    }
    /// Lanes of the packet at first that hold real rays.
    template <int K>
    vbool<K> active(std::size_t first) const {
        return first_lanes<K>(int(count > first ? count - first : 0));
    }

private:
    void grow() {
        const std::size_t n = ox.size() + 16;
        for (auto* a : {&ox, &oy, &oz, &dx, &dy, &dz}) a->resize(n, 0.0f);
        // Padding rays have a valid direction and an empty interval.
        for (std::size_t i = n - 16; i < n; ++i) dz[i] = 1.0f;
        tmin.resize(n, 1.0f);
        tmax.resize(n, 0.0f);
    }
};

struct HitStream {
    AlignedVector<float> t, u, v, ngx, ngy, ngz;
    AlignedVector<std::int32_t> prim, kind;

    /// Sizes the arrays for `padded` rays. Existing values are kept (the kernels overwrite
    /// every entry of every packet), so a stream reused frame after frame is not cleared again.
    void resize(std::size_t padded) {
        for (auto* a : {&t, &u, &v, &ngx, &ngy, &ngz}) a->resize(padded, 0.0f);
        prim.resize(padded, -1);
        kind.resize(padded, 0);
    }
    void store(std::size_t i, const Hit& h) {
        t[i] = h.t, u[i] = h.u, v[i] = h.v, prim[i] = h.prim, kind[i] = h.kind;
        ngx[i] = h.ng.x, ngy[i] = h.ng.y, ngz[i] = h.ng.z;
    }
    template <int K>
    void store(std::size_t first, const HitK<K>& h) {
        pips::store(&t[first], h.t), pips::store(&u[first], h.u), pips::store(&v[first], h.v);
        pips::store(&prim[first], h.prim), pips::store(&kind[first], h.kind);
        pips::store(&ngx[first], h.ng.x), pips::store(&ngy[first], h.ng.y);
        pips::store(&ngz[first], h.ng.z);
    }
};

} // namespace pips
