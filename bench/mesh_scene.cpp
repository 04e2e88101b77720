#include "bench/mesh_scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "scene/compile.h"
#include "scene/load.h"

namespace pips::bench {

MeshScene load_mesh_scene(const std::string& path) {
    const scene::Description d = scene::load_scene(path);
    WorldInput world = scene::compile_world_input(d);
    const GeometryInput& g = world.geometry;
    if (g.triangles.empty()) throw Error("'" + path + "' has no triangles to benchmark");
    if (!g.spheres.empty() || !g.cylinders.empty() || !g.boxes.empty() || !g.csg.empty())
        throw Error("'" + path +
                    "' has primitives other than triangles, which the Embree "
                    "baseline cannot trace");
    MeshScene m;
    m.name = std::filesystem::path(path).stem().string();
    m.input.triangles = std::move(world.geometry.triangles);
    m.camera = world.camera;
    for (const TriangleInput& t : m.input.triangles)
        for (const Vec3& v : {t.v0, t.v1, t.v2}) m.bounds.extend(v);
    const Vec3 centre = (m.bounds.lo + m.bounds.hi) * 0.5f;
    const Vec3 extent = m.bounds.hi - m.bounds.lo;
    const float diagonal = std::sqrt(dot(extent, extent));
    const Vec3 light_direction =
        m.camera.up * 0.8f - m.camera.forward * 0.5f - m.camera.right * 0.3f; // about unit: 0.99
    m.light = centre + light_direction * diagonal;
    return m;
}

void write_obj(const std::vector<TriangleInput>& triangles, const std::string& path) {
    write_atomically(path, [&](const std::string& temp) {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(temp.c_str(), "w"),
                                                          &std::fclose);
        if (!f) throw Error("cannot write '" + path + "'");
        std::fprintf(f.get(), "# %zu triangles, written by pips_bench --write-obj\n",
                     triangles.size());
        // %.9g: every float back bit for bit.
        for (const TriangleInput& t : triangles)
            for (const Vec3& v : {t.v0, t.v1, t.v2})
                std::fprintf(f.get(), "v %.9g %.9g %.9g\n", double(v.x), double(v.y), double(v.z));
        for (std::size_t i = 0; i < triangles.size(); ++i)
            std::fprintf(f.get(), "f %zu %zu %zu\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
        if (std::fflush(f.get()) != 0 || std::ferror(f.get()))
            throw Error("cannot write '" + path + "'");
    });
}

} // namespace pips::bench
