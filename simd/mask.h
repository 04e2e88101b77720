#pragma once
// Masks: select, any/all/none, movemask and lane counts, for scalar (bool) and packet masks.

#include <bit>
#include <cstdint>

#include "simd/width.h"

namespace pips {

// ---- scalar (K = 1) -------------------------------------------------------------------------

inline float select(bool m, float a, float b) {
    return m ? a : b;
}
inline std::int32_t select(bool m, std::int32_t a, std::int32_t b) {
    return m ? a : b;
}
inline bool select(bool m, bool a, bool b) {
    return m ? a : b;
}
inline bool any(bool m) {
    return m;
}
inline bool all(bool m) {
    return m;
}
inline bool none(bool m) {
    return !m;
}
inline std::uint32_t movemask(bool m) {
    return m ? 1u : 0u;
}

// ---- packets ----------------------------------------------------------------------------------

/// Lane i of the result is a where m is set, b elsewhere.
template <class A>
inline xsimd::batch<float, A> select(const xsimd::batch_bool<float, A>& m,
                                     const xsimd::batch<float, A>& a,
                                     const xsimd::batch<float, A>& b) {
    return xsimd::select(m, a, b);
}
/// Integer lanes chosen by a float mask (the common case: primitive ids by hit mask).
template <class A>
inline xsimd::batch<std::int32_t, A> select(const xsimd::batch_bool<float, A>& m,
                                            const xsimd::batch<std::int32_t, A>& a,
                                            const xsimd::batch<std::int32_t, A>& b) {
    // xsimd 8.1's AVX-512BW integer select does not compile without optimisation (its switch
    // instantiates the 8- and 16-bit blends, which GCC defines as casting macros at -O0).
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>)
        return _mm512_mask_blend_epi32(__mmask16(m), b, a);
    else
        return xsimd::select(xsimd::bool_cast(m), a, b);
}
template <class A>
inline xsimd::batch_bool<float, A> select(const xsimd::batch_bool<float, A>& m,
                                          const xsimd::batch_bool<float, A>& a,
                                          const xsimd::batch_bool<float, A>& b) {
    return (m & a) | (~m & b);
}

template <class A>
inline bool any(const xsimd::batch_bool<float, A>& m) {
    return xsimd::any(m);
}
template <class A>
inline bool all(const xsimd::batch_bool<float, A>& m) {
    return xsimd::all(m);
}
template <class A>
inline bool none(const xsimd::batch_bool<float, A>& m) {
    return !xsimd::any(m);
}

/// A mask from an integer comparison, usable to select floats (bool stays bool).
inline bool float_mask(bool m) {
    return m;
}
template <class A>
inline xsimd::batch_bool<float, A> float_mask(const xsimd::batch_bool<std::int32_t, A>& m) {
    return xsimd::bool_cast(m);
}

/// Bit i set where lane i of m is set. xsimd 8.1 has no batch_bool::mask(): this wraps the one
/// intrinsic per register kind, here and nowhere else.
template <class A>
inline std::uint32_t movemask(const xsimd::batch_bool<float, A>& m) {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
        return std::uint32_t(__mmask16(m));
    } else if constexpr (std::is_base_of_v<xsimd::avx, A>) {
        return std::uint32_t(_mm256_movemask_ps(__m256(m)));
    } else {
        static_assert(std::is_base_of_v<xsimd::sse2, A>, "movemask: unsupported architecture");
        return std::uint32_t(_mm_movemask_ps(__m128(m)));
    }
}

/// The mask with lane i set where bit i of bits is: the inverse of movemask.
template <int K>
inline vbool<K> lane_mask(std::uint32_t bits) {
    if constexpr (K == 1) {
        return (bits & 1u) != 0;
    } else if constexpr (K == 16) { // AVX-512: the mask register itself
        return vbool<K>(__mmask16(bits));
    } else {
        alignas(64) static constexpr std::int32_t kBit[16] = {
            1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768};
        static_assert(K <= 16);
        const vint<K> bit = vint<K>::load_aligned(kBit);
        return xsimd::bool_cast((vint<K>(std::int32_t(bits)) & bit) == bit);
    }
}

/// Number of set lanes.
template <class M>
inline int count(const M& m) {
    return std::popcount(movemask(m));
}

/// 0, 1, ..., K-1 (the scalar instance is 0).
template <int K>
inline vint<K> lane_index() {
    if constexpr (K == 1) {
        return 0;
    } else {
        alignas(64) static constexpr std::int32_t kIota[16] = {0, 1, 2,  3,  4,  5,  6,  7,
                                                               8, 9, 10, 11, 12, 13, 14, 15};
        static_assert(K <= 16);
        return vint<K>::load_aligned(kIota);
    }
}

/// Mask with the first n lanes set (n clamped to [0, K]): the active lanes of a partial packet.
template <int K>
inline vbool<K> first_lanes(int n) {
    if constexpr (K == 1) {
        return n > 0;
    } else {
        return xsimd::bool_cast(lane_index<K>() < vint<K>(n));
    }
}

} // namespace pips
