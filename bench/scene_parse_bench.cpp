// Reading a scene file: scene/iv/parse/1M_triangles times parse_iv on the text of one
// IndexedFaceSet of 1,000,000 triangles (a 1000 x 500 grid of quads written as triangles,
// 501,501 points, 46 MB of text); scene/iv/read/1M_triangles adds building the Description
// (indices checked, points to world space, per-triangle materials). The text is made in memory
// once, so disk speed is not measured. Both check the triangle and point counts before timing.

#include <cstdio>
#include <string>

#include <benchmark/benchmark.h>

#include "core/error.h"
#include "scene/iv_convert.h"
#include "scene/iv_parser.h"

namespace pips::bench {

namespace {

constexpr int kQuadsX = 1000, kQuadsY = 500;
constexpr std::size_t kTriangles = 2 * std::size_t(kQuadsX) * kQuadsY;
constexpr std::size_t kPoints = std::size_t(kQuadsX + 1) * (kQuadsY + 1);

/// The grid as an Inventor file, its points with 6 significant digits as a modeller writes
/// them, two triangles per quad with their -1.
const std::string& grid_text() {
    static const std::string text = [] {
        std::string s = "#Inventor V2.1 ascii\n\nSeparator {\n  Coordinate3 { point [\n";
        s.reserve(40u << 20);
        char buf[96];
        for (int j = 0; j <= kQuadsY; ++j)
            for (int i = 0; i <= kQuadsX; ++i) {
                const double x = i * 0.00123456, y = j * 0.00234567;
                std::snprintf(buf, sizeof buf, "    %.6g %.6g %.6g,\n", x, y, 0.01 * x * y);
                s += buf;
            }
        s += "  ] }\n  IndexedFaceSet { coordIndex [\n";
        for (int j = 0; j < kQuadsY; ++j)
            for (int i = 0; i < kQuadsX; ++i) {
                const int a = j * (kQuadsX + 1) + i, b = a + 1, c = a + kQuadsX + 2,
                          d = a + kQuadsX + 1;
                std::snprintf(buf, sizeof buf, "    %d, %d, %d, -1, %d, %d, %d, -1,\n", a, b, c, a,
                              c, d);
                s += buf;
            }
        s += "  ] }\n}\n";
        return s;
    }();
    return text;
}

void set_counters(benchmark::State& state) {
    const double bytes = double(grid_text().size());
    state.SetBytesProcessed(std::int64_t(bytes * double(state.iterations())));
    state.counters["triangles"] = double(kTriangles);
    state.counters["Mtriangles/s"] = benchmark::Counter(
        double(kTriangles) * 1e-6 * double(state.iterations()), benchmark::Counter::kIsRate);
}

void parse_only(benchmark::State& state) {
    const std::string& text = grid_text();
    {
        const scene::IvFile f = scene::parse_iv(text, "grid.iv");
        const scene::IvNode& faces = *f.roots.at(0)->children.at(1);
        if (faces.field("coordIndex").ints.size() != 4 * kTriangles ||
            f.roots[0]->children[0]->field("point").floats.size() != 3 * kPoints) {
            state.SkipWithError("parse_iv lost points or indices");
            return;
        }
    }
    for (auto _ : state) {
        scene::IvFile f = scene::parse_iv(text, "grid.iv");
        benchmark::DoNotOptimize(f.nodes.data());
    }
    set_counters(state);
}

void read_whole(benchmark::State& state) {
    const std::string& text = grid_text();
    {
        const scene::Description d = scene::read_iv(text, "grid.iv", "");
        if (d.meshes.size() != 1 || d.triangle_count() != kTriangles ||
            d.meshes[0].positions.size() != kPoints ||
            d.meshes[0].triangle_materials.size() != kTriangles) {
            state.SkipWithError("read_iv lost triangles or points");
            return;
        }
    }
    for (auto _ : state) {
        scene::Description d = scene::read_iv(text, "grid.iv", "");
        benchmark::DoNotOptimize(d.meshes.data());
    }
    set_counters(state);
}

BENCHMARK(parse_only)->Name("scene/iv/parse/1M_triangles")->Unit(benchmark::kMillisecond);
BENCHMARK(read_whole)->Name("scene/iv/read/1M_triangles")->Unit(benchmark::kMillisecond);

} // namespace

} // namespace pips::bench
