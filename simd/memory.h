#pragma once
// Moving lanes in and out of memory: load, store, gather, and bit casts between float and int.

#include <bit>
#include <cstdint>

#include "simd/mask.h"

namespace pips {

/// K consecutive floats from p; p aligned to K * 4 bytes (the SoA arrays of pips are).
template <int K>
inline vfloat<K> load(const float* p) {
    if constexpr (K == 1)
        return *p;
    else
        return vfloat<K>::load_aligned(p);
}
template <int K>
inline vint<K> load(const std::int32_t* p) {
    if constexpr (K == 1)
        return *p;
    else
        return vint<K>::load_aligned(p);
}
/// As load, with no alignment required.
template <int K>
inline vfloat<K> load_unaligned(const float* p) {
    if constexpr (K == 1)
        return *p;
    else
        return vfloat<K>::load_unaligned(p);
}

inline void store(float* p, float v) {
    *p = v;
}
inline void store(std::int32_t* p, std::int32_t v) {
    *p = v;
}
template <class A>
inline void store(float* p, const xsimd::batch<float, A>& v) {
    v.store_aligned(p);
}
template <class A>
inline void store(std::int32_t* p, const xsimd::batch<std::int32_t, A>& v) {
    v.store_aligned(p);
}
inline void store_unaligned(float* p, float v) {
    *p = v;
}
template <class A>
inline void store_unaligned(float* p, const xsimd::batch<float, A>& v) {
    v.store_unaligned(p);
}

/// Lane i is base[index_i]: texture texels, per-primitive data of a packet's hits.
inline float gather(const float* base, std::int32_t index) {
    return base[index];
}
/// (xsimd 8.1 routes AVX-512BW gathers to its element-by-element generic kernel; the hardware
/// gather instructions are called here instead.)
template <class A>
inline xsimd::batch<float, A> gather(const float* base,
                                     const xsimd::batch<std::int32_t, A>& index) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_i32gather_ps(index, base, 4);
    else if constexpr (std::is_base_of_v<xsimd::avx2, A>)
        return _mm256_i32gather_ps(base, index, 4);
    else
        return xsimd::batch<float, A>::gather(base, index);
}
template <class A>
inline xsimd::batch<std::int32_t, A> gather(const std::int32_t* base,
                                            const xsimd::batch<std::int32_t, A>& index) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_i32gather_epi32(index, base, 4);
    else if constexpr (std::is_base_of_v<xsimd::avx2, A>)
        return _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), index, 4);
    else
        return xsimd::batch<std::int32_t, A>::gather(base, index);
}
/// As gather, reading only active lanes' indices; inactive lanes read base[0] and return 0, so
/// garbage indices in lanes that hit nothing never touch memory outside the array.
inline float gather(const float* base, std::int32_t index, bool active) {
    return active ? base[index] : 0.0f;
}
template <class A>
inline xsimd::batch<float, A> gather(const float* base, const xsimd::batch<std::int32_t, A>& index,
                                     const xsimd::batch_bool<float, A>& active) {
    using I = xsimd::batch<std::int32_t, A>;
    using F = xsimd::batch<float, A>;
    const auto active_i = xsimd::bool_cast(active);
    const F v = gather(base, xsimd::select(active_i, index, I(0)));
    return xsimd::select(active, v, F(0.0f));
}

/// The same for int lanes (primitive ids of a packet's hits).
inline std::int32_t gather(const std::int32_t* base, std::int32_t index, bool active) {
    return active ? base[index] : 0;
}
template <class A>
inline xsimd::batch<std::int32_t, A> gather(const std::int32_t* base,
                                            const xsimd::batch<std::int32_t, A>& index,
                                            const xsimd::batch_bool<float, A>& active) {
    using I = xsimd::batch<std::int32_t, A>;
    const auto active_i = xsimd::bool_cast(active);
    const I v = gather(base, xsimd::select(active_i, index, I(0)));
    return xsimd::select(active_i, v, I(0));
}

/// The bits of a float as an int and back (the integer ulp steps of offset_ray_origin).
inline std::int32_t float_as_int(float v) {
    return std::bit_cast<std::int32_t>(v);
}
inline float int_as_float(std::int32_t v) {
    return std::bit_cast<float>(v);
}
template <class A>
inline xsimd::batch<std::int32_t, A> float_as_int(const xsimd::batch<float, A>& v) {
    return xsimd::bitwise_cast<xsimd::batch<std::int32_t, A>>(v);
}
template <class A>
inline xsimd::batch<float, A> int_as_float(const xsimd::batch<std::int32_t, A>& v) {
    return xsimd::bitwise_cast<xsimd::batch<float, A>>(v);
}

/// Float to int, rounding toward zero (as a C cast); int to float, rounding to nearest.
inline std::int32_t to_int(float v) {
    return std::int32_t(v);
}
inline float to_float(std::int32_t v) {
    return float(v);
}
template <class A>
inline xsimd::batch<std::int32_t, A> to_int(const xsimd::batch<float, A>& v) {
    return xsimd::to_int(v);
}
template <class A>
inline xsimd::batch<float, A> to_float(const xsimd::batch<std::int32_t, A>& v) {
    return xsimd::to_float(v);
}

/// Lane i of a packet, for tests and for the packet-to-single-ray switch.
inline float lane(float v, int) {
    return v;
}
inline std::int32_t lane(std::int32_t v, int) {
    return v;
}
inline bool lane(bool v, int) {
    return v;
}
template <class T, class A>
inline T lane(const xsimd::batch<T, A>& v, int i) {
    alignas(64) T lanes[xsimd::batch<T, A>::size];
    v.store_aligned(lanes);
    return lanes[i];
}
template <class A>
inline bool lane(const xsimd::batch_bool<float, A>& m, int i) {
    return (movemask(m) >> i) & 1u;
}

} // namespace pips
