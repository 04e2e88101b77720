// CSG shadow rays as a render traces them: csg/spread/transmit/<sampling>/<kernel>. The scene
// `spread` (two translucent dice on cards) is rendered once at 320x240 on one thread with a
// RayLog, `adaptive` with the default sampling (1 to 64 samples per pixel) and `spp16` with 16 in
// every pixel; its shadow streams (point and area lights) are replayed through a Geometry that
// holds the scene's CSG trees alone (the dice) with the scene's transmission table. Kernels:
// `packet`, Geometry::transmit stream by stream as the renderer calls it; `scalar`, the scalar
// span evaluator (csg::evaluate) per ray and tree, the product of what each boundary in the
// segment lets through.
//
// Checked before timing: every ray that transmit answers (not left to the caller as redo) lets
// through exactly what the scalar evaluator does. Counters: rays_per_second (all shadow rays),
// csg_rays (the fraction whose segment meets a die's box), redo (the fraction transmit leaves to
// the caller).

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "core/geometry/csg.h"
#include "core/geometry/geometry.h"
#include "core/render/ray_log.h"
#include "core/render/render.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/seed_scenes.h"

namespace pips::bench {

namespace {

enum class Sampling { adaptive, spp16 };
enum class Kernel { scalar, packet };

struct TransmitScene {
    std::vector<csg::Tree> trees;
    Transmission pass;
    Geometry geometry; ///< the trees alone
    std::vector<RayStream> streams;
    std::size_t rays = 0, csg_rays = 0;
    std::vector<std::vector<Vec3>> reference; ///< per stream and ray: the scalar answer
};

/// What the trees let through along one ray, by the scalar evaluator, in tree order.
Vec3 scalar_through(const TransmitScene& s, const Ray& ray) {
    Vec3 f{1, 1, 1};
    for (const csg::Tree& tree : s.trees) {
        const csg::Spans spans = csg::evaluate(tree, tree.root(), ray);
        Vec3 g{1, 1, 1};
        const auto cross = [&](const csg::Boundary& b) {
            if (b.t > ray.tmin && b.t <= ray.tmax) {
                const csg::Leaf& l = tree.leaves()[std::size_t(b.leaf)];
                const bool triangles =
                    l.kind == csg::LeafKind::mesh || l.kind == csg::LeafKind::surface;
                g = g * s.pass.of(l.source_kind, l.source_prim + (triangles ? b.prim : 0));
            }
        };
        for (const csg::Span& span : spans.spans) cross(span.in), cross(span.out);
        for (const csg::Boundary& b : spans.points) cross(b);
        f = f * g;
    }
    return f;
}

bool meets(const AABB& box, const Ray& r) {
    float t0 = r.tmin, t1 = r.tmax;
    for (int k = 0; k < 3; ++k) {
        const float a = (box.lo[k] - r.org[k]) / r.dir[k];
        const float b = (box.hi[k] - r.org[k]) / r.dir[k];
        t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
    }
    return t0 <= t1;
}

std::unique_ptr<TransmitScene> make_scene(Sampling sampling) {
    auto s = std::make_unique<TransmitScene>();
    WorldInput wi = scene::compile_world_input(scene::seed_scene("spread", scene::texture_dir()));
    s->trees = wi.geometry.csg;
    s->pass.csg.resize(wi.csg_material.size());
    for (std::size_t i = 0; i < wi.csg_material.size(); ++i)
        s->pass.csg[i] = wi.materials[std::size_t(wi.csg_material[i])].passed();
    GeometryInput dice;
    dice.csg = s->trees;
    s->geometry = Geometry::build(dice);
    s->geometry.set_transmission(s->pass);
    const World world = build_world(std::move(wi));
    RayLog log(std::size_t(1) << 22);
    RenderSettings settings;
    settings.sampling.width = 320;
    settings.sampling.height = 240;
    if (sampling == Sampling::spp16) settings.sampling.spp_min = settings.sampling.spp_max = 16;
    settings.ray_log = &log;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        (void)render(world, settings, nullptr);
    }
    s->streams = log.streams(RayLog::Kind::shadow);
    for (const RayStream& stream : s->streams) {
        std::vector<Vec3> ref(stream.size());
        for (std::size_t i = 0; i < stream.size(); ++i) {
            const Ray r = stream.ray(i);
            ref[i] = scalar_through(*s, r);
            bool any = false;
            for (const csg::Tree& t : s->trees) any = any || meets(t.bounds(), r);
            s->csg_rays += any;
        }
        s->rays += stream.size();
        s->reference.push_back(std::move(ref));
    }
    return s;
}

const TransmitScene& transmit_scene(Sampling sampling) {
    static std::mutex mutex;
    static std::unique_ptr<TransmitScene> scenes[2];
    const std::lock_guard lock(mutex);
    if (!scenes[int(sampling)]) scenes[int(sampling)] = make_scene(sampling);
    return *scenes[int(sampling)];
}

void transmit_benchmark(benchmark::State& state, Sampling sampling, Kernel kernel) {
    const TransmitScene& s = transmit_scene(sampling);
    std::vector<Vec3> through;
    std::vector<std::uint8_t> redo;
    std::size_t differ = 0, redone = 0;
    for (std::size_t k = 0; k < s.streams.size(); ++k) {
        s.geometry.transmit(s.streams[k], through, redo);
        for (std::size_t i = 0; i < s.streams[k].size(); ++i) {
            const Vec3& a = through[i];
            const Vec3& b = s.reference[k][i];
            if (redo[i])
                ++redone;
            else
                differ += a.x != b.x || a.y != b.y || a.z != b.z;
        }
    }
    if (differ) {
        const std::string e = std::to_string(differ) + " rays differ from the scalar evaluator";
        state.SkipWithError(e.c_str());
        return;
    }
    for (auto _ : state) {
        for (const RayStream& stream : s.streams) {
            if (kernel == Kernel::packet) {
                s.geometry.transmit(stream, through, redo);
                benchmark::DoNotOptimize(through.data());
            } else {
                for (std::size_t i = 0; i < stream.size(); ++i) {
                    Vec3 f = scalar_through(s, stream.ray(i));
                    benchmark::DoNotOptimize(f);
                }
            }
        }
    }
    const double n = double(s.rays);
    state.counters["rays_per_second"] =
        benchmark::Counter(n * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["csg_rays"] = double(s.csg_rays) / n;
    state.counters["redo"] = double(redone) / n;
}

bool register_all() {
    for (Sampling sampling : {Sampling::adaptive, Sampling::spp16})
        for (Kernel kernel : {Kernel::scalar, Kernel::packet}) {
            const std::string name = std::string("csg/spread/transmit/") +
                                     (sampling == Sampling::adaptive ? "adaptive" : "spp16") + "/" +
                                     (kernel == Kernel::packet ? "packet" : "scalar");
            benchmark::RegisterBenchmark(name.c_str(), transmit_benchmark, sampling, kernel)
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
    return true;
}

[[maybe_unused]] const bool registered = register_all();

} // namespace

} // namespace pips::bench
