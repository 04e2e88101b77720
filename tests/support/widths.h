#pragma once
// The packet widths every kernel test runs over: TEMPLATE_LIST_TEST_CASE(..., PacketWidths).

#include <tuple>
#include <type_traits>

#include "simd/width.h"

namespace pips::test {

template <int K>
using Width = std::integral_constant<int, K>;

#if defined(__AVX512F__)
using PacketWidths = std::tuple<Width<8>, Width<16>>;
#else
using PacketWidths = std::tuple<Width<8>>;
#endif

} // namespace pips::test
