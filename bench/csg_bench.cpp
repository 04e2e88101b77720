// CSG throughput on a die: csg/<shape>/<rays>/<culling>/<kernel>. The die is csg::make_test_die
// (54 leaves: a cube minus 12 edge prisms, plus 12 edge cylinders and 8 corner spheres, minus 21
// pips), as the balanced tree scene/die.cpp builds (`die`) or as a left-deep chain of one
// operator per leaf (`die_chain`), standing on a floor of two triangles, in one Geometry.
//
// Rays: `primary`, 256 x 256 pixel centres of a close-up looking down at a corner (three faces
// and their pips fill most of the view), in 4x4 pixel blocks (packets of 16, or 4x2 halves of 8),
// closest hit; `shadow`, one per primary hit, from the hit point (moved off the surface toward
// the camera) to a point light, interval (0, 1], any hit. Kernels: `scalar` (Geometry::intersect1
// / occluded1 per ray) and `packet` (Geometry::intersect<W> / occluded<W> per packet); culling:
// csg::Culling::node_bounds (each node's box tested when reached) or leaf_bounds (one sweep over
// the leaves' boxes first).
//
// csg/tree/... time the same rays on the tree alone (csg::intersect1 / occluded1, csg::intersect<W>
// / occluded<W>; no BVH, no floor) and, for shadow rays, `packet_closest`: occlusion answered by
// the closest-hit packet evaluator, as csg::occluded<W> did before its any-hit sweep.
//
// Before timing, every kernel's results over the whole set are compared with the scalar reference
// of the node_bounds tree: the same hit or occlusion on every ray, and on closest hits the same
// primitive (leaf), t and normal. Counters: rays_per_second; leaves_per_ray (leaves intersected
// per ray, counted by a separate pass of the same kernel on the tree alone, with
// csg::EvalCounters), packet_leaf_tests (leaf intersections per packet), time_per_leaf (wall time
// per ray over leaves per ray: everything a ray costs per leaf it tests), csg_rays (the fraction
// of rays whose segment meets the die's box).

#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/ray_sets.h"
#include "core/geometry/csg_die.h"
#include "core/geometry/csg_packet.h"
#include "core/math/offset.h"

namespace pips::bench {

namespace {

constexpr int kSide = 256;

enum class Shape { balanced, chain };
enum class Rays { primary, shadow };
enum class Kernel { scalar, packet, packet_closest };

const char* name_of(Shape s) {
    return s == Shape::balanced ? "die" : "die_chain";
}
const char* name_of(Rays r) {
    return r == Rays::primary ? "primary" : "shadow";
}
const char* name_of(Kernel k) {
    return k == Kernel::scalar ? "scalar" : k == Kernel::packet ? "packet" : "packet_closest";
}
const char* name_of(csg::Culling c) {
    return c == csg::Culling::node_bounds ? "node_bounds" : "leaf_bounds";
}

struct Results {
    HitStream hits;
    std::vector<std::uint8_t> occluded;
    explicit Results(std::size_t padded) : occluded(padded, 0) { hits.resize(padded); }
};

/// One die scene: a Geometry per culling mode, the ray sets and the reference results.
struct DieScene {
    csg::Tree tree[2]; ///< by Culling
    Geometry geometry[2];
    RayStream rays[2]; ///< by Rays
    std::unique_ptr<Results> reference[2];
    std::unique_ptr<Results> tree_reference[2]; ///< the node_bounds tree alone, by Rays
};

GeometryInput die_input(const csg::Tree& die) {
    GeometryInput in;
    const float z = -0.8f, r = 10.0f; // the floor under the die
    in.triangles.push_back({{-r, -r, z}, {r, -r, z}, {r, r, z}});
    in.triangles.push_back({{-r, -r, z}, {r, r, z}, {-r, r, z}});
    in.csg.push_back(die);
    return in;
}

std::unique_ptr<Results> reference_results(const Geometry& g, const RayStream& rays, bool any) {
    auto out = std::make_unique<Results>(rays.padded_size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (any)
            out->occluded[i] = g.occluded1(rays.ray(i));
        else
            out->hits.store(i, g.intersect1(rays.ray(i)));
    }
    return out;
}

std::unique_ptr<DieScene> make_scene(Shape shape) {
    auto s = std::make_unique<DieScene>();
    csg::TestDie o;
    o.chain = shape == Shape::chain;
    for (csg::Culling c : {csg::Culling::node_bounds, csg::Culling::leaf_bounds}) {
        s->tree[int(c)] = csg::make_test_die(o);
        s->tree[int(c)].set_culling(c);
        s->geometry[int(c)] = Geometry::build(die_input(s->tree[int(c)]));
    }
    const Camera camera =
        Camera::look_at({2.1f, -1.8f, 2.0f}, {0, 0, -0.1f}, {0, 0, 1}, 0.62f); // 35.5 degrees
    RayStream& primary = s->rays[int(Rays::primary)];
    primary = primary_rays(camera, kSide, kSide);
    const Geometry& ref = s->geometry[int(csg::Culling::node_bounds)];
    s->reference[int(Rays::primary)] = reference_results(ref, primary, false);
    const HitStream& hits = s->reference[int(Rays::primary)]->hits;
    const Vec3 light{1.5f, 2.5f, 5.0f};
    RayStream& shadow = s->rays[int(Rays::shadow)];
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (hits.prim[i] < 0) continue;
        const Ray r = primary.ray(i);
        const Vec3 p = r.org + r.dir * hits.t[i];
        Vec3 n{hits.ngx[i], hits.ngy[i], hits.ngz[i]};
        if (dot(n, r.dir) > 0.0f) n = -n;
        const Vec3 o = offset_ray_origin<1>(p, n);
        shadow.push({o, light - o, 0.0f, 1.0f});
    }
    s->reference[int(Rays::shadow)] = reference_results(ref, shadow, true);
    const csg::Tree& oracle = s->tree[int(csg::Culling::node_bounds)];
    for (Rays set : {Rays::primary, Rays::shadow}) {
        const RayStream& rays = s->rays[int(set)];
        auto out = std::make_unique<Results>(rays.padded_size());
        for (std::size_t i = 0; i < rays.size(); ++i) {
            if (set == Rays::shadow) {
                out->occluded[i] = csg::occluded1(oracle, rays.ray(i));
            } else {
                const csg::CsgHit h = csg::intersect1(oracle, rays.ray(i));
                out->hits.t[i] = h.at.t, out->hits.prim[i] = h.hit ? h.at.leaf : -1;
                out->hits.ngx[i] = h.at.n.x, out->hits.ngy[i] = h.at.n.y;
                out->hits.ngz[i] = h.at.n.z;
            }
        }
        s->tree_reference[int(set)] = std::move(out);
    }
    return s;
}

const DieScene& die_scene(Shape shape) {
    static std::mutex mutex;
    static std::unique_ptr<DieScene> scenes[2];
    const std::lock_guard lock(mutex);
    if (!scenes[int(shape)]) scenes[int(shape)] = make_scene(shape);
    return *scenes[int(shape)];
}

void trace(const Geometry& g, const RayStream& rays, bool any, Kernel kernel, Results& out) {
    if (kernel == Kernel::scalar) {
        for (std::size_t i = 0; i < rays.size(); ++i) {
            if (any)
                out.occluded[i] = g.occluded1(rays.ray(i));
            else
                out.hits.store(i, g.intersect1(rays.ray(i)));
        }
        return;
    }
    for (std::size_t p = 0; p < rays.padded_size(); p += W) {
        const vbool<W> active = rays.active<W>(p);
        if (none(active)) continue;
        if (any) {
            const std::uint32_t bits = movemask(g.occluded<W>(rays.packet<W>(p), active));
            for (int l = 0; l < W; ++l) out.occluded[p + std::size_t(l)] = (bits >> l) & 1u;
        } else {
            out.hits.store<W>(p, g.intersect<W>(rays.packet<W>(p), active));
        }
    }
}

/// The tree alone (no BVH, no floor): csg::intersect1 / occluded1 per ray, csg::intersect<W> /
/// occluded<W> per packet, or the occlusion answer of csg::intersect<W> (packet_closest: how any
/// hit ran before the packet any-hit sweep). counters, if given, are added to.
void trace_tree(const csg::Tree& tree, const RayStream& rays, bool any, Kernel kernel, Results& out,
                csg::EvalCounters* counters = nullptr) {
    if (kernel == Kernel::scalar) {
        for (std::size_t i = 0; i < rays.size(); ++i) {
            if (any) {
                out.occluded[i] = csg::occluded1(tree, rays.ray(i), counters);
            } else {
                const csg::CsgHit h = csg::intersect1(tree, rays.ray(i), counters);
                out.hits.t[i] = h.at.t, out.hits.prim[i] = h.hit ? h.at.leaf : -1;
                out.hits.ngx[i] = h.at.n.x, out.hits.ngy[i] = h.at.n.y, out.hits.ngz[i] = h.at.n.z;
            }
        }
        return;
    }
    for (std::size_t p = 0; p < rays.padded_size(); p += W) {
        const vbool<W> active = rays.active<W>(p);
        if (none(active)) continue;
        const RayK<W> r = rays.packet<W>(p);
        if (any) {
            const vbool<W> occ = kernel == Kernel::packet
                                     ? csg::occluded<W>(tree, r, active, counters)
                                     : csg::intersect<W>(tree, r, active, counters).hit;
            const std::uint32_t bits = movemask(occ);
            for (int l = 0; l < W; ++l) out.occluded[p + std::size_t(l)] = (bits >> l) & 1u;
        } else {
            const csg::CsgHitK<W> h = csg::intersect<W>(tree, r, active, counters);
            store(&out.hits.t[p], h.t),
                store(&out.hits.prim[p], select(h.hit, h.leaf, vint<W>(-1)));
            store(&out.hits.ngx[p], h.n.x), store(&out.hits.ngy[p], h.n.y);
            store(&out.hits.ngz[p], h.n.z);
        }
    }
}

/// Empty when every ray agrees exactly with the reference.
std::string compare(const Results& got, const Results& ref, std::size_t count, bool any) {
    std::size_t differ = 0;
    for (std::size_t i = 0; i < count; ++i) {
        if (any) {
            differ += got.occluded[i] != ref.occluded[i];
            continue;
        }
        const bool g = got.hits.prim[i] >= 0, r = ref.hits.prim[i] >= 0;
        if (g != r) {
            ++differ;
        } else if (g) {
            const HitStream &a = got.hits, &b = ref.hits;
            differ += a.prim[i] != b.prim[i] || a.kind[i] != b.kind[i] || a.t[i] != b.t[i] ||
                      a.ngx[i] != b.ngx[i] || a.ngy[i] != b.ngy[i] || a.ngz[i] != b.ngz[i];
        }
    }
    if (differ == 0) return {};
    return std::to_string(differ) + " rays differ from the scalar node_bounds reference";
}

/// Leaves intersected by the same kernel on the tree alone, over the whole set.
csg::EvalCounters count_work(const csg::Tree& tree, const RayStream& rays, bool any,
                             Kernel kernel) {
    csg::EvalCounters c;
    Results scratch(rays.padded_size());
    trace_tree(tree, rays, any, kernel, scratch, &c);
    return c;
}

double reach_fraction(const csg::Tree& tree, const RayStream& rays) {
    std::size_t reach = 0;
    const AABB box = tree.bounds();
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray r = rays.ray(i);
        float t0 = r.tmin, t1 = r.tmax;
        for (int k = 0; k < 3; ++k) {
            const float a = (box.lo[k] - r.org[k]) / r.dir[k];
            const float b = (box.hi[k] - r.org[k]) / r.dir[k];
            t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
        }
        reach += t0 <= t1;
    }
    return double(reach) / double(rays.size());
}

void report(benchmark::State& state, const RayStream& rays, const csg::EvalCounters& work,
            Kernel kernel, double reach) {
    const double n = double(rays.size());
    const double leaves = double(work.leaf_tests) / n;
    state.counters["rays_per_second"] =
        benchmark::Counter(n * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["leaves_per_ray"] = leaves;
    state.counters["csg_rays"] = reach;
    if (kernel != Kernel::scalar)
        state.counters["packet_leaf_tests"] = double(work.packet_leaf_tests) / (n / W);
    // Seconds per leaf tested: the time per ray over the leaves per ray.
    state.counters["time_per_leaf"] =
        benchmark::Counter(n * leaves * double(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// The tree alone.
void tree_benchmark(benchmark::State& state, Shape shape, Rays set, csg::Culling culling,
                    Kernel kernel) {
    const DieScene& s = die_scene(shape);
    const csg::Tree& tree = s.tree[int(culling)];
    const RayStream& rays = s.rays[int(set)];
    const bool any = set == Rays::shadow;
    Results out(rays.padded_size());
    trace_tree(tree, rays, any, kernel, out);
    if (const std::string error = compare(out, *s.tree_reference[int(set)], rays.size(), any);
        !error.empty()) {
        state.SkipWithError(error.c_str());
        return;
    }
    const csg::EvalCounters work = count_work(tree, rays, any, kernel);
    for (auto _ : state) {
        trace_tree(tree, rays, any, kernel, out);
        benchmark::DoNotOptimize(out.hits.t.data());
        benchmark::DoNotOptimize(out.occluded.data());
    }
    report(state, rays, work, kernel, reach_fraction(tree, rays));
}

void csg_benchmark(benchmark::State& state, Shape shape, Rays set, csg::Culling culling,
                   Kernel kernel) {
    const DieScene& s = die_scene(shape);
    const Geometry& g = s.geometry[int(culling)];
    const RayStream& rays = s.rays[int(set)];
    const bool any = set == Rays::shadow;
    Results out(rays.padded_size());
    trace(g, rays, any, kernel, out);
    if (const std::string error = compare(out, *s.reference[int(set)], rays.size(), any);
        !error.empty()) {
        state.SkipWithError(error.c_str());
        return;
    }
    const csg::EvalCounters work = count_work(s.tree[int(culling)], rays, any, kernel);
    for (auto _ : state) {
        trace(g, rays, any, kernel, out);
        benchmark::DoNotOptimize(out.hits.t.data());
        benchmark::DoNotOptimize(out.occluded.data());
    }
    report(state, rays, work, kernel, reach_fraction(s.tree[int(culling)], rays));
}

void register_all() {
    for (Shape shape : {Shape::balanced, Shape::chain})
        for (Rays set : {Rays::primary, Rays::shadow})
            for (csg::Culling c : {csg::Culling::node_bounds, csg::Culling::leaf_bounds})
                for (Kernel k : {Kernel::scalar, Kernel::packet}) {
                    const std::string name = std::string("csg/") + name_of(shape) + "/" +
                                             name_of(set) + "/" + name_of(c) + "/" + name_of(k);
                    benchmark::RegisterBenchmark(name.c_str(), csg_benchmark, shape, set, c, k)
                        ->UseRealTime()
                        ->Unit(benchmark::kMillisecond);
                }
    for (Shape shape : {Shape::balanced, Shape::chain})
        for (Rays set : {Rays::primary, Rays::shadow})
            for (csg::Culling c : {csg::Culling::node_bounds, csg::Culling::leaf_bounds})
                for (Kernel k : {Kernel::scalar, Kernel::packet, Kernel::packet_closest}) {
                    if (k == Kernel::packet_closest && set != Rays::shadow) continue;
                    const std::string name = std::string("csg/tree/") + name_of(shape) + "/" +
                                             name_of(set) + "/" + name_of(c) + "/" + name_of(k);
                    benchmark::RegisterBenchmark(name.c_str(), tree_benchmark, shape, set, c, k)
                        ->UseRealTime()
                        ->Unit(benchmark::kMillisecond);
                }
}

const int registered = (register_all(), 0);

} // namespace

} // namespace pips::bench
