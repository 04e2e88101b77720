// Packet arithmetic against its scalar twin: rcp (estimate + Newton step) against division.
// Each benchmark checks its result before it times anything.

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <benchmark/benchmark.h>

#include "simd/simd.h"

namespace {

constexpr std::size_t kCount = 4096; // 16 KiB in and out: stays in L1

std::vector<float, xsimd::aligned_allocator<float, 64>> inputs() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.01f, 100.0f);
    std::vector<float, xsimd::aligned_allocator<float, 64>> v(kCount);
    for (float& x : v) x = (rng() & 1 ? 1.0f : -1.0f) * u(rng);
    return v;
}

template <int K>
void rcp_all(const float* in, float* out) {
    for (std::size_t i = 0; i < kCount; i += K)
        pips::store(out + i, pips::rcp(pips::load<K>(in + i)));
}
template <int K>
void div_all(const float* in, float* out) {
    using F = pips::vfloat<K>;
    for (std::size_t i = 0; i < kCount; i += K)
        pips::store(out + i, F(1.0f) / pips::load<K>(in + i));
}

/// Fails the benchmark unless out holds 1 / in to within 2 ulp (relative 2.4e-7).
bool check_reciprocals(const float* in, const float* out) {
    for (std::size_t i = 0; i < kCount; ++i)
        if (std::fabs(out[i] * in[i] - 1.0f) > 2.4e-7f) return false;
    return true;
}

template <int K, void (*Kernel)(const float*, float*)>
void BM_reciprocal(benchmark::State& state) {
    const auto in = inputs();
    std::vector<float, xsimd::aligned_allocator<float, 64>> out(kCount);
    Kernel(in.data(), out.data());
    if (!check_reciprocals(in.data(), out.data())) {
        state.SkipWithError("wrong reciprocals");
        return;
    }
    for (auto _ : state) {
        Kernel(in.data(), out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(kCount));
}

} // namespace

BENCHMARK(BM_reciprocal<1, div_all<1>>)->Name("simd/reciprocal/div/K=1");
BENCHMARK(BM_reciprocal<8, div_all<8>>)->Name("simd/reciprocal/div/K=8");
BENCHMARK(BM_reciprocal<8, rcp_all<8>>)->Name("simd/reciprocal/rcp/K=8");
#if defined(__AVX512F__)
BENCHMARK(BM_reciprocal<16, div_all<16>>)->Name("simd/reciprocal/div/K=16");
BENCHMARK(BM_reciprocal<16, rcp_all<16>>)->Name("simd/reciprocal/rcp/K=16");
#endif
