// core/io/large_pages.h and large_array.h: small allocations keep the alignment asked for, large
// ones are on a 2 MiB boundary; arrays and vectors on them hold what is written to every element.

#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "core/io/large_array.h"
#include "core/io/large_pages.h"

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

TEST_CASE("allocate_large keeps the alignment asked for, and 2 MiB when large", "[large_array]") {
    for (const std::size_t bytes :
         {std::size_t(0), std::size_t(1), std::size_t(100), std::size_t(1) << 20, kHugePage - 1,
          kHugePage, 3 * kHugePage + 5}) {
        for (const std::size_t align :
             {std::size_t(16), std::size_t(64), std::size_t(4096), std::size_t(4) << 20}) {
            void* p = allocate_large(bytes, align);
            REQUIRE(p != nullptr);
            const auto at = reinterpret_cast<std::uintptr_t>(p);
            CHECK(at % align == 0);
            if (bytes >= kHugePage) CHECK(at % kHugePage == 0);
            std::free(p);
        }
    }
    CHECK(allocate_large(~std::size_t(0) - 5) == nullptr);
}

TEST_CASE("a vector on LargePageAllocator is aligned and holds its elements", "[large_array]") {
    std::vector<float, LargePageAllocator<float, 64>> v;
    for (int i = 0; i < (1 << 20); ++i) { // grows through small and huge-page buffers
        v.push_back(float(i));
        if ((i & (i - 1)) == 0) CHECK(reinterpret_cast<std::uintptr_t>(v.data()) % 64 == 0);
    }
    double sum = 0;
    for (const float x : v) sum += double(x);
    CHECK(sum == 0.5 * double(1 << 20) * double((1 << 20) - 1));
    CHECK(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePage == 0); // 4 MiB of floats
}
