// Bilinear colour lookups, scalar against packets (core/shading/texture.h). Each benchmark checks
// its results against the scalar form before it times anything.

#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/image/image.h"
#include "core/shading/texture.h"
#include "simd/simd.h"

namespace {

constexpr std::size_t kCount = 4096; // lookups per iteration

using Floats = std::vector<float, xsimd::aligned_allocator<float, 64>>;

struct Inputs {
    pips::Texture texture;
    Floats s, t;
};

// A 512 x 512 colour texture (3 MiB of planes: out of L2, as a real map would be) and random
// coordinates over [-1, 2]^2, so repeat wraps a third of them.
Inputs inputs() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> value(0.0f, 1.0f), coord(-1.0f, 2.0f);
    pips::Image image(512, 512);
    for (float& v : image.rgb) v = value(rng);
    Inputs in{pips::Texture(image, pips::TextureKind::colour), Floats(kCount), Floats(kCount)};
    for (std::size_t i = 0; i < kCount; ++i) {
        in.s[i] = coord(rng);
        in.t[i] = coord(rng);
    }
    return in;
}

template <int K>
void lookup_all(const Inputs& in, float* r, float* g, float* b) {
    const pips::TextureWraps wrap{};
    for (std::size_t i = 0; i < kCount; i += K) {
        const auto c = pips::sample_rgb<K>(in.texture, pips::load<K>(in.s.data() + i),
                                           pips::load<K>(in.t.data() + i), wrap);
        pips::store(r + i, c.r);
        pips::store(g + i, c.g);
        pips::store(b + i, c.b);
    }
}

template <int K>
void BM_texture_rgb(benchmark::State& state) {
    const Inputs in = inputs();
    Floats r(kCount), g(kCount), b(kCount), r1(kCount), g1(kCount), b1(kCount);
    lookup_all<K>(in, r.data(), g.data(), b.data());
    lookup_all<1>(in, r1.data(), g1.data(), b1.data());
    if (r != r1 || g != g1 || b != b1) {
        state.SkipWithError("packet lookups differ from the scalar ones");
        return;
    }
    for (auto _ : state) {
        lookup_all<K>(in, r.data(), g.data(), b.data());
        benchmark::DoNotOptimize(r.data());
        benchmark::DoNotOptimize(g.data());
        benchmark::DoNotOptimize(b.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(kCount));
}

} // namespace

BENCHMARK(BM_texture_rgb<1>)->Name("texture/rgb/repeat/K=1");
BENCHMARK(BM_texture_rgb<8>)->Name("texture/rgb/repeat/K=8");
#if defined(__AVX512F__)
BENCHMARK(BM_texture_rgb<16>)->Name("texture/rgb/repeat/K=16");
#endif
