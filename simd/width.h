#pragma once
// Packet widths and the lane types: vfloat<K>, vint<K>, vbool<K>, with K = 1 plain scalar.
//
// K is the number of rays (lanes) in a packet. One kernel template serves every K; K = 1 is the
// scalar instance that tests use as the oracle of the packet instances (the idea of Embree's
// common/simd/varying.h). W is the native float width: 16 with AVX-512, 8 with AVX2.

#include <cstdint>
// GCC 12's AVX-512 intrinsic headers trip its own -Wuninitialized (GCC bug 105593, the
// self-initialised _mm512_undefined_* values); the state applies to those headers' code only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#include <xsimd/xsimd.hpp>
#pragma GCC diagnostic pop

namespace pips {

namespace detail {

/// The xsimd architecture that holds K floats, or void where this build's ISA has none.
template <int K>
struct ArchFor {
    using type = void;
};
#if defined(__AVX512F__)
template <>
struct ArchFor<16> {
    using type = xsimd::default_arch;
};
#endif
#if !defined(__AVX2__) || !defined(__FMA__)
#error "pips needs at least AVX2 and FMA (-march=x86-64-v3): packets must fuse multiply-adds"
#endif
template <>
struct ArchFor<8> {
    using type = xsimd::fma3<xsimd::avx2>;
};

template <int K>
struct Lanes {
    using Arch = typename ArchFor<K>::type;
    static_assert(!std::is_void_v<Arch>, "this ISA has no K-lane float register");
    using Float = xsimd::batch<float, Arch>;
    using Int = xsimd::batch<std::int32_t, Arch>;
    using Bool = xsimd::batch_bool<float, Arch>;
    static_assert(Float::size == K);
};
template <>
struct Lanes<1> {
    using Float = float;
    using Int = std::int32_t;
    using Bool = bool;
};

} // namespace detail

template <int K>
using vfloat = typename detail::Lanes<K>::Float;
template <int K>
using vint = typename detail::Lanes<K>::Int;
template <int K>
using vbool = typename detail::Lanes<K>::Bool;

/// Native float lanes of the build's ISA: the width of camera, shadow and secondary packets.
inline constexpr int W = int(xsimd::batch<float>::size);

/// True where this build can instantiate K-lane kernels: 1 and 8 always, 16 with AVX-512.
/// (No 4-lane packets: xsimd 8.1 has no fused multiply-add on SSE registers once AVX is on, and
/// a packet whose fma is not fused would not match its scalar oracle bit for bit.)
template <int K>
inline constexpr bool has_width = K == 1 || !std::is_void_v<typename detail::ArchFor<K>::type>;

static_assert(std::is_same_v<vfloat<W>, xsimd::batch<float>>, "W must be xsimd's native batch");

} // namespace pips
