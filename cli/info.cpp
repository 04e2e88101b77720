// pips info: statistics of a scene, built-in or read from an .iv file (and its .csg file) or an
// .obj mesh.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "core/io/memory.h"
#include "scene/builtin.h"
#include "scene/load.h"
#include "scene/obj_file.h"

namespace pips::cli {

namespace {

struct InfoOptions {
    std::string scene;
    std::string csg;
};

bool is_builtin(const std::string& name) {
    const auto& names = scene::builtin_names();
    return std::find(names.begin(), names.end(), name) != names.end();
}

std::string vec(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
    return buf;
}

/// "a 1, b 2" from a count map, skipping zeros.
std::string counts(const std::map<std::string, int>& m) {
    std::string s;
    for (const auto& [name, n] : m)
        if (n) s += (s.empty() ? "" : ", ") + name + " " + std::to_string(n);
    return s.empty() ? "none" : s;
}

int print_builtin(const std::string& name) {
    bvh::BuildReport bvh;
    const World w = scene::builtin_scene(name, &bvh);
    const AABB b = w.geometry.bounds();
    std::printf("scene      %s\n", w.name.c_str());
    std::printf("triangles  %zu\n", w.triangle_material.size());
    std::printf("spheres    %zu\n", w.sphere_material.size());
    std::printf("cylinders  %zu\n", w.cylinder_material.size());
    std::printf("boxes      %zu\n", w.box_material.size());
    std::printf("materials  %zu\n", w.materials.size());
    std::printf("lights     %zu point\n", w.lights.size());
    std::printf("bounds     %s - %s\n", vec(b.lo).c_str(), vec(b.hi).c_str());
    const Camera& c = w.camera;
    std::printf("camera     at %s looking %s, height angle %g deg\n", vec(c.position).c_str(),
                vec(c.forward).c_str(), double(c.height_angle) * 57.29578);
    std::printf("bvh        %zu nodes, %zu leaves (mean %.2f primitives), depth %d, SAH cost %.2f, "
                "built in %.2f ms\n",
                bvh.nodes, bvh.leaves, bvh.mean_leaf_size, bvh.depth, bvh.sah_cost, bvh.build_ms);
    return 0;
}

void print_description(const scene::Description& d) {
    std::printf("scene       %s\n", d.source.c_str());
    std::printf("csg file    %s\n", d.csg_source.empty() ? "none" : d.csg_source.c_str());
    if (scene::is_obj_path(d.source))
        std::printf("statements  %s\n", counts(d.stats.nodes).c_str()); // v, vn, vt, f, mtllib
    else
        std::printf("nodes       %s; USE %d\n", counts(d.stats.nodes).c_str(), d.stats.uses);

    std::size_t vertices = 0, with_normals = 0, with_texcoords = 0, mesh_operands = 0;
    for (const scene::Mesh& m : d.meshes) {
        vertices += m.positions.size();
        with_normals += !m.normals.empty();
        with_texcoords += !m.texcoords.empty();
        mesh_operands += m.csg_operand;
    }
    std::printf("meshes      %zu: %zu triangles, %zu vertices; %zu with normals, %zu with "
                "texture coordinates\n",
                d.meshes.size(), d.triangle_count(), vertices, with_normals, with_texcoords);
    std::map<std::string, int> shape_kinds;
    std::size_t shape_operands = 0;
    for (const scene::Shape& s : d.shapes) {
        ++shape_kinds[scene::to_string(s.kind)];
        shape_operands += s.csg_operand;
    }
    std::printf("shapes      %zu: %s\n", d.shapes.size(), counts(shape_kinds).c_str());
    std::size_t csg_nodes = 0;
    for (const scene::CsgTree& t : d.csg_trees) csg_nodes += t.nodes.size();
    std::printf("csg trees   %zu (%zu nodes; operands: %zu meshes, %zu shapes)\n",
                d.csg_trees.size(), csg_nodes, mesh_operands, shape_operands);
    std::map<std::string, int> maps;
    for (const scene::Material& m : d.materials)
        for (int s = 0; s < scene::kMapSlots; ++s)
            if (!m.maps[std::size_t(s)].path.empty()) ++maps[scene::to_string(scene::MapSlot(s))];
    std::printf("materials   %zu; texture maps: %s\n", d.materials.size(), counts(maps).c_str());
    std::printf("flags       %s\n", counts(d.stats.flags).c_str());

    std::map<std::string, int> light_kinds;
    for (const scene::Light& l : d.lights) ++light_kinds[scene::to_string(l.kind)];
    std::printf("lights      %zu: %s%s\n", d.lights.size(), counts(light_kinds).c_str(),
                d.stats.lights_off
                    ? ("; " + std::to_string(d.stats.lights_off) + " off, left out").c_str()
                    : "");
    for (const scene::Light& l : d.lights) {
        const Vec3 e = l.colour * l.intensity;
        std::string where;
        switch (l.kind) {
        case scene::LightKind::point:
            where = "at " + vec(l.position);
            break;
        case scene::LightKind::directional:
            where = "towards " + vec(l.direction);
            break;
        case scene::LightKind::spot:
            where = "at " + vec(l.position) + " towards " + vec(l.direction);
            break;
        case scene::LightKind::area:
            where = "corner " + vec(l.corner) + " edges " + vec(l.edge_u) + " " + vec(l.edge_v);
            break;
        }
        std::printf("  %-11s %s%s, emits %s\n", scene::to_string(l.kind),
                    l.name.empty() ? "" : (l.name + " ").c_str(), where.c_str(), vec(e).c_str());
    }
    if (d.camera) {
        const scene::Camera& c = *d.camera;
        std::printf("camera      at %s looking %s, up %s, height angle %g deg\n",
                    vec(c.position).c_str(), vec(c.forward).c_str(), vec(c.up).c_str(),
                    double(c.height_angle) * 57.29578);
    } else {
        std::printf("camera      none in the file\n");
    }
    const AABB b = scene::bounds(d);
    if (b.is_empty())
        std::printf("bounds      empty\n");
    else
        std::printf("bounds      %s - %s\n", vec(b.lo).c_str(), vec(b.hi).c_str());
    if (d.stats.degenerate_faces)
        std::printf("skipped     %d faces of fewer than 3 vertices\n", d.stats.degenerate_faces);
    std::printf("warnings    %d\n", d.stats.warnings);
}

} // namespace

Run add_info(CLI::App& app) {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* cmd = app.add_subcommand("info", "Print statistics of a scene");
    cmd->add_option("scene", o->scene,
                    "Built-in scene name (default: " + scene::builtin_names().front() +
                        ") or an Open Inventor .iv file or a Wavefront .obj mesh")
        ->check(non_empty()); // an empty word is a mistake (an unset variable), not the default
    cmd->add_option("--csg", o->csg,
                    "The .csg file of the CSG trees (default: the .iv file's name with .csg, "
                    "when it exists)")
        ->check(non_empty());
    cmd->callback([o] {
        if (!o->csg.empty() && (o->scene.empty() || is_builtin(o->scene)))
            throw CLI::ValidationError("--csg", "applies to an .iv scene file, not to a "
                                                "built-in scene");
    });
    return [o] {
        if (o->scene.empty() || is_builtin(o->scene))
            return print_builtin(o->scene.empty() ? scene::builtin_names().front() : o->scene);
        // Not a built-in name: a file, unless it looks like neither (then the built-in error,
        // which lists the scenes there are).
        std::error_code ec;
        const bool looks_like_file = o->scene.find('/') != std::string::npos ||
                                     o->scene.find('.') != std::string::npos ||
                                     std::filesystem::exists(o->scene, ec);
        if (!looks_like_file) return print_builtin(o->scene);
        std::optional<std::filesystem::path> csg;
        if (!o->csg.empty()) csg = o->csg;
        const scene::Description d =
            naming_allocation_failure("reading the scene " + shown(o->scene), [&] {
                return scene::load_scene(o->scene, csg, [](const scene::Warning& w) {
                    std::cerr << scene::format_warning(w) << "\n";
                });
            });
        print_description(d);
        return 0;
    };
}

} // namespace pips::cli
