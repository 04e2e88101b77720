// core/io/large_array.h: small arrays from malloc, large ones on a 2 MiB boundary; both hold
// what is written to every element, and moving one leaves the other empty.

#include <cstdint>
#include <utility>

#include "core/io/large_array.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("large arrays hold what is written, small and large", "[large_array]") {
    for (const std::size_t n :
         {std::size_t(0), std::size_t(1), std::size_t(1000),
          (std::size_t(2) << 20) / sizeof(double), (std::size_t(5) << 20) / sizeof(double) + 3}) {
        LargeArray<double> a(n);
        REQUIRE(a.size() == n);
        REQUIRE((n == 0) == (a.data() == nullptr));
        if (n * sizeof(double) >= kHugePage)
            CHECK(reinterpret_cast<std::uintptr_t>(a.data()) % kHugePage == 0);
        for (std::size_t i = 0; i < n; ++i) a[i] = double(i) * 0.5;
        double sum = 0;
        for (const double v : a) sum += v;
        CHECK(sum == 0.25 * double(n) * double(n > 0 ? n - 1 : 0));
        LargeArray<double> b = std::move(a);
        CHECK(b.size() == n);
        CHECK(a.size() == 0);
        if (n > 0) CHECK(b[n - 1] == double(n - 1) * 0.5);
    }
}

TEST_CASE("a large array too big to address is refused", "[large_array]") {
    CHECK_THROWS_AS(LargeArray<double>(~std::size_t(0) / 4), std::bad_alloc);
}
