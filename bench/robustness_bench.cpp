// What robustness costs: the watertight triangle test against Möller-Trumbore (throughput, rays
// that leak through shared edges, error of t against float64), and the Wächter-Binder ray offset
// against a fixed epsilon (self-hits and missed near hits at scales 1e-3 to 1e6). The error
// figures are computed once per process and reported as counters next to the timings.

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/moller_trumbore.h"
#include "core/geometry/leaf_intersect.h"
#include "core/math/offset.h"
#include "core/math/vec3.h"

namespace pips::bench {
namespace {

constexpr int L = kLeafLanes; // triangles per test, as in a BVH leaf

/// A closed, finely tessellated unit sphere (fans of long thin triangles at the poles) in SoA
/// blocks of L, padded with copies of the last triangle masked off by `count`.
struct Mesh {
    std::vector<float> x0, y0, z0, x1, y1, z1, x2, y2, z2;
    std::size_t count = 0;
    void push(const Vec3& a, const Vec3& b, const Vec3& c) {
        x0.push_back(a.x), y0.push_back(a.y), z0.push_back(a.z);
        x1.push_back(b.x), y1.push_back(b.y), z1.push_back(b.z);
        x2.push_back(c.x), y2.push_back(c.y), z2.push_back(c.z);
        ++count;
    }
    Vec3v<L> v(const std::vector<float>& x, const std::vector<float>& y,
               const std::vector<float>& z, std::size_t i) const {
        return {load_unaligned<L>(&x[i]), load_unaligned<L>(&y[i]), load_unaligned<L>(&z[i])};
    }
};

Mesh sphere_mesh(int rings, int segments) {
    Mesh m;
    auto vertex = [&](int ring, int seg) {
        const float theta = 3.14159265f * float(ring) / float(rings);
        const float phi = 6.2831853f * float(seg % segments) / float(segments);
        return Vec3{std::sin(theta) * std::cos(phi), std::cos(theta),
                    std::sin(theta) * std::sin(phi)};
    };
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const Vec3 a = vertex(r, s), b = vertex(r + 1, s), c = vertex(r + 1, s + 1),
                       d = vertex(r, s + 1);
            if (r > 0) m.push(a, b, d);
            if (r < rings - 1) m.push(b, c, d);
        }
    }
    for (auto* a : {&m.x0, &m.y0, &m.z0, &m.x1, &m.y1, &m.z1, &m.x2, &m.y2, &m.z2})
        a->resize(a->size() + L, a->back());
    return m;
}

/// Rays from inside the sphere aimed exactly at its vertices and shared edges.
std::vector<Ray> edge_rays(const Mesh& m, std::size_t n) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-0.4f, 0.4f);
    std::uniform_int_distribution<std::size_t> pick(0, m.count - 1);
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t t = pick(rng);
        const Vec3 a{m.x0[t], m.y0[t], m.z0[t]}, b{m.x1[t], m.y1[t], m.z1[t]};
        const Vec3 target = i % 3 == 0 ? a : a + (b - a) * (float(i % 7 + 1) / 8.0f);
        const Vec3 o{u(rng), u(rng), u(rng)};
        rays.push_back({o, target - o, 0.0f, kInf});
    }
    return rays;
}

enum class Test { watertight, moller_trumbore };

/// The single-ray kernel's test of one ray against L triangles (triangle_block in
/// core/geometry/leaf_intersect.h, which picks the permuted arrays once per ray), on vertices
/// already loaded: the permutation is a choice among the loaded components.
TriangleHit<L> watertight_block(const TriangleRay<1>& r, const vbool<L>& active, const Vec3v<L>& v0,
                                const Vec3v<L>& v1, const Vec3v<L>& v2) {
    using F = vfloat<L>;
    auto permuted = [&](const Vec3v<L>& v) {
        return Vec3v<L>{v[r.kx] - F(r.org[r.kx]), v[r.ky] - F(r.org[r.ky]),
                        v[r.kz] - F(r.org[r.kz])};
    };
    return watertight_hit<L>(permuted(v0), permuted(v1), permuted(v2), F(r.sx), F(r.sy), F(r.sz),
                             F(r.tmin), F(r.tmax), active);
}

template <Test T>
TriangleHit<L> test_block(const Mesh& m, const Ray& ray, const TriangleRay<1>& tri, std::size_t i) {
    const vbool<L> active = first_lanes<L>(int(m.count - i));
    const auto a = m.v(m.x0, m.y0, m.z0, i), b = m.v(m.x1, m.y1, m.z1, i),
               c = m.v(m.x2, m.y2, m.z2, i);
    if constexpr (T == Test::watertight)
        return watertight_block(tri, active, a, b, c);
    else
        return moller_trumbore<L>(ray, active, a, b, c);
}

struct TriangleFigures {
    double leaks = 0, t_error_max = 0, t_error_mean = 0;
};

/// Leaks: rays that find no triangle of the closed mesh. t error: |t - t64| / t64 over all hits,
/// with t64 the ray-plane distance in double from the float vertices.
template <Test T>
TriangleFigures triangle_figures() {
    const Mesh m = sphere_mesh(48, 96);
    const auto rays = edge_rays(m, 20000);
    TriangleFigures f;
    double error_sum = 0;
    std::size_t hits = 0;
    for (const Ray& ray : rays) {
        const TriangleRay<1> tri(ray);
        bool any_hit = false;
        for (std::size_t i = 0; i < m.count; i += L) {
            const TriangleHit<L> h = test_block<T>(m, ray, tri, i);
            std::uint32_t bits = movemask(h.hit);
            any_hit |= bits != 0;
            while (bits) {
                const int l = std::countr_zero(bits);
                bits &= bits - 1;
                const std::size_t k = i + std::size_t(l);
                const double ax = m.x0[k], ay = m.y0[k], az = m.z0[k];
                const double e1[3] = {m.x1[k] - ax, m.y1[k] - ay, m.z1[k] - az};
                const double e2[3] = {m.x2[k] - ax, m.y2[k] - ay, m.z2[k] - az};
                const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                     e1[0] * e2[1] - e1[1] * e2[0]};
                const double num =
                    (ax - ray.org.x) * n[0] + (ay - ray.org.y) * n[1] + (az - ray.org.z) * n[2];
                const double den = ray.dir.x * n[0] + ray.dir.y * n[1] + ray.dir.z * n[2];
                const double t64 = num / den;
                const double err = std::fabs(double(lane(h.t, l)) - t64) / std::fabs(t64);
                f.t_error_max = std::max(f.t_error_max, err);
                error_sum += err;
                ++hits;
            }
        }
        f.leaks += any_hit ? 0 : 1;
    }
    f.t_error_mean = hits ? error_sum / double(hits) : 0;
    return f;
}

template <Test T>
void BM_triangle_test(benchmark::State& state) {
    static const TriangleFigures figures = triangle_figures<T>();
    const Mesh m = sphere_mesh(48, 96);
    const auto rays = edge_rays(m, 256);
    // Checked before timing: the two tests agree on the nearest hit of rays from the centre
    // toward triangle centres (no edge cases there).
    for (std::size_t r = 0; r < 64; ++r) {
        const std::size_t k = (r * 131) % m.count;
        const Vec3 target = Vec3{m.x0[k] + m.x1[k] + m.x2[k], m.y0[k] + m.y1[k] + m.y2[k],
                                 m.z0[k] + m.z1[k] + m.z2[k]} /
                            3.0f;
        const Ray ray{{0, 0, 0}, target, 0.0f, kInf};
        const TriangleRay<1> tri(ray);
        const std::size_t block = k / L * L;
        const auto h = test_block<T>(m, ray, tri, block);
        if (!lane(h.hit, int(k - block)) || std::fabs(lane(h.t, int(k - block)) - 1.0f) > 1e-5f) {
            state.SkipWithError("triangle test misses the centre of a triangle");
            return;
        }
    }
    std::size_t tests = 0;
    for (auto _ : state) {
        for (const Ray& ray : rays) {
            const TriangleRay<1> tri(ray);
            for (std::size_t i = 0; i < 512; i += L) {
                const TriangleHit<L> h = test_block<T>(m, ray, tri, i);
                benchmark::DoNotOptimize(h.hit);
                benchmark::DoNotOptimize(h.t);
            }
            tests += 512;
        }
    }
    state.counters["tests_per_second"] =
        benchmark::Counter(double(tests), benchmark::Counter::kIsRate);
    state.counters["leaks_per_20k_edge_rays"] = figures.leaks;
    state.counters["t_rel_error_max"] = figures.t_error_max;
    state.counters["t_rel_error_mean"] = figures.t_error_mean;
}

// ---- offsets ---------------------------------------------------------------------------------

enum class Offset { wachter_binder, epsilon };

/// The usual fixed step along the normal, for comparison; 1e-4 is a common default.
constexpr float kFixedEpsilon = 1e-4f;

Vec3 offset(Offset o, const Vec3& p, const Vec3& n) {
    return o == Offset::wachter_binder ? offset_ray_origin<1>(p, n) : p + n * kFixedEpsilon;
}

struct OffsetFigures {
    double self_hits = 0, missed_near = 0;
};

/// A square at `distance` from the origin, size distance / 10 (at least 1e-3), and a parallel
/// square 5% of the size above it. Rays from between them hit the lower square; from the
/// offset point, a ray leaving at a grazing angle must not hit the lower square again, and the
/// ray straight up must find the upper one.
OffsetFigures offset_figures(Offset method, float distance) {
    const float size = std::max(distance * 0.1f, 1e-3f);
    const Vec3 c = normalize(Vec3{1, 0.7f, 0.4f}) * distance;
    const Vec3 n = normalize(Vec3{0.3f, 1, 0.2f});
    Vec3 t, b;
    orthonormal_basis(n, t, b);
    const float gap = 0.05f * size;
    auto square = [&](float lift, Vec3 v[4]) {
        const Vec3 o = c + n * lift;
        v[0] = o - t * size - b * size, v[1] = o + t * size - b * size;
        v[2] = o + t * size + b * size, v[3] = o - t * size + b * size;
    };
    Vec3 lower[4], upper[4];
    square(0.0f, lower);
    square(gap, upper);
    auto hit_square = [&](const Vec3 q[4], const Ray& r, float& t_hit) {
        const TriangleRay<1> tri(r);
        for (const auto& [i, j] : {std::pair{1, 2}, std::pair{2, 3}}) {
            const auto h = intersect_triangle<1>(tri, true, q[0], q[i], q[j]);
            if (h.hit) return t_hit = h.t, true;
        }
        return false;
    };
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.9f, 0.9f);
    OffsetFigures f;
    for (int i = 0; i < 10000; ++i) {
        const Vec3 target = c + t * (u(rng) * size) + b * (u(rng) * size);
        const Vec3 start = target + n * (0.4f * gap);
        const Ray down{start, target - start, 0.0f, kInf};
        float th = 0;
        if (!hit_square(lower, down, th)) continue;
        const Vec3 spawn = offset(method, down.at(th), n);
        float ignored;
        const Vec3 grazing = normalize(n * 0.05f + t * u(rng) + b * u(rng));
        f.self_hits += hit_square(lower, Ray{spawn, grazing, 0.0f, kInf}, ignored) ? 1 : 0;
        f.missed_near += hit_square(upper, Ray{spawn, n, 0.0f, kInf}, ignored) ? 0 : 1;
    }
    return f;
}

template <Offset O>
void BM_offset(benchmark::State& state) {
    const float distance = std::pow(10.0f, float(state.range(0)));
    const OffsetFigures f = offset_figures(O, distance);
    std::vector<Vec3> points(1024), normals(1024);
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (std::size_t i = 0; i < points.size(); ++i) {
        points[i] = Vec3{u(rng), u(rng), u(rng)} * distance;
        normals[i] = normalize(Vec3{u(rng), u(rng), u(rng) + 2.0f});
    }
    // Checked before timing: every offset point is finite, and the robust one lies strictly on
    // the normal's side of its point (a fixed epsilon may round back onto the point far out).
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3 q = offset(O, points[i], normals[i]);
        const double side = (double(q.x) - points[i].x) * normals[i].x +
                            (double(q.y) - points[i].y) * normals[i].y +
                            (double(q.z) - points[i].z) * normals[i].z;
        if (!std::isfinite(q.x + q.y + q.z) || (O == Offset::wachter_binder && !(side > 0))) {
            state.SkipWithError("offset point not beside its surface point");
            return;
        }
    }
    for (auto _ : state) {
        for (std::size_t i = 0; i < points.size(); ++i) {
            const Vec3 q = offset(O, points[i], normals[i]);
            benchmark::DoNotOptimize(q);
        }
    }
    state.counters["offsets_per_second"] = benchmark::Counter(
        double(state.iterations()) * double(points.size()), benchmark::Counter::kIsRate);
    state.counters["self_hits_per_10k"] = f.self_hits;
    state.counters["missed_near_per_10k"] = f.missed_near;
}

} // namespace
} // namespace pips::bench

using pips::bench::Offset;
using pips::bench::Test;
BENCHMARK(pips::bench::BM_triangle_test<Test::watertight>)->Name("robust/triangle/watertight");
BENCHMARK(pips::bench::BM_triangle_test<Test::moller_trumbore>)
    ->Name("robust/triangle/moller_trumbore");
BENCHMARK(pips::bench::BM_offset<Offset::wachter_binder>)
    ->Name("robust/offset/wachter_binder/log10_distance")
    ->DenseRange(-3, 6, 1);
BENCHMARK(pips::bench::BM_offset<Offset::epsilon>)
    ->Name("robust/offset/epsilon_1e-4/log10_distance")
    ->DenseRange(-3, 6, 1);
