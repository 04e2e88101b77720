#include "scene/compile.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "core/shading/texture_cache.h"
#include "scene/name_flags.h"

namespace pips::scene {

namespace {

/// Sends each kind of warning once, at its first occurrence.
class OnceWarner {
public:
    OnceWarner(const WarningSink& sink, std::string file) : sink_(sink), file_(std::move(file)) {}
    void operator()(const std::string& kind, SourcePos pos, const std::string& message) {
        if (!sink_ || !seen_.insert(kind).second) return;
        sink_({file_, pos, message});
    }

private:
    const WarningSink& sink_;
    std::string file_;
    std::set<std::string> seen_;
};

/// Texture kind of each map slot: colours decode sRGB, scalar maps read linear, bump maps also
/// keep the spread of their slopes.
TextureKind slot_kind(int slot) {
    if (MapSlot(slot) == MapSlot::bump) return TextureKind::bump;
    return MapSlot(slot) <= MapSlot::specular ? TextureKind::colour : TextureKind::scalar;
}

TextureWrap wrap_of(Wrap w) {
    return w == Wrap::clamp ? TextureWrap::clamp : TextureWrap::repeat;
}

/// The shading attributes of triangle k of a mesh: its vertex normals and texture coordinates
/// where the mesh has them.
TriangleShading mesh_shading(const Mesh& m, std::size_t k) {
    const auto& tri = m.triangles[k];
    const Vec3 zero{0, 0, 0};
    Vec3 n[3] = {zero, zero, zero};
    if (k < m.normal_indices.size())
        for (int c = 0; c < 3; ++c) n[c] = m.normals[m.normal_indices[k][std::size_t(c)]];
    Vec2 st[3] = {};
    if (k < m.texcoord_indices.size())
        for (int c = 0; c < 3; ++c) st[c] = m.texcoords[m.texcoord_indices[k][std::size_t(c)]];
    return triangle_shading(m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]], n[0],
                            n[1], n[2], st[0].x, st[0].y, st[1].x, st[1].y, st[2].x, st[2].y);
}

ShapeShading shape_shading(const Shape& s) {
    ShapeShading sh;
    sh.kind = s.kind == ShapeKind::sphere     ? ShapeShading::Kind::sphere
              : s.kind == ShapeKind::cylinder ? ShapeShading::Kind::cylinder
                                              : ShapeShading::Kind::box;
    sh.to_world = s.object_to_world;
    sh.to_object = s.object_to_world.inverse();
    sh.radius = s.radius, sh.height = s.height, sh.size = s.size;
    sh.uv = {s.uv.a, s.uv.b, s.uv.c, s.uv.d, s.uv.e, s.uv.f};
    return sh;
}

} // namespace

WorldInput compile_world_input(const Description& d, const WarningSink& warn,
                               const CompileOptions& options) {
    OnceWarner once(warn, d.source);
    WorldInput w;
    w.name = d.source;
    TextureCache own_cache;
    TextureCache& cache = options.textures ? *options.textures : own_cache;
    bool any_map = false;
    for (const scene::Material& m : d.materials) {
        pips::Material out;
        out.ambient = m.ambient, out.diffuse = m.diffuse, out.specular = m.specular;
        out.emissive = m.emissive, out.shininess = m.shininess;
        out.transparency = m.transparency, out.ior = m.index_of_refraction;
        // Only a reflN flag parts the mirror weight from the specular colour (which a spectex
        // map may change).
        if (m.reflectivity.x != m.specular.x || m.reflectivity.y != m.specular.y ||
            m.reflectivity.z != m.specular.z)
            out.reflectivity = m.reflectivity;
        w.materials.push_back(out);

        MaterialMaps maps;
        maps.bump_scale = m.bump_scale;
        for (int slot = 0; slot < kMapSlots; ++slot) {
            const TextureMap& map = m.maps[std::size_t(slot)];
            if (map.path.empty()) continue;
            MaterialMap& mm = maps.slots[std::size_t(slot)];
            try {
                mm.texture = cache.get(map.path, slot_kind(slot));
            } catch (const Error& e) {
                const std::string what =
                    std::string(map_flag(MapSlot(slot))) + " of '" + m.name + "': " + e.what();
                if (!options.missing_textures_warn) throw Error(d.source + ": texture map " + what);
                if (warn) warn({d.source, {}, "texture map left out: " + what});
                continue;
            }
            mm.modulate = map.mode == MapMode::modulate;
            mm.opacity = map.mode == MapMode::opacity && MapSlot(slot) == MapSlot::transparency;
            mm.wrap = {wrap_of(map.wrap_s), wrap_of(map.wrap_t)};
            any_map = true;
        }
        w.material_maps.push_back(std::move(maps));
    }
    if (!any_map) w.material_maps.clear();
    if (w.materials.empty()) w.materials.push_back({});
    const auto material = [&](std::uint32_t i) { return i < w.materials.size() ? int(i) : 0; };
    // Per-triangle attributes only when some mesh has normals or texture coordinates.
    const bool smooth_or_mapped = std::any_of(d.meshes.begin(), d.meshes.end(), [](const Mesh& m) {
        return !m.csg_operand && (!m.normal_indices.empty() || !m.texcoord_indices.empty());
    });
    for (const Mesh& mesh : d.meshes) {
        if (mesh.csg_operand) continue;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const auto& tri = mesh.triangles[t];
            w.geometry.triangles.push_back(
                {mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]});
            w.triangle_material.push_back(
                material(t < mesh.triangle_materials.size() ? mesh.triangle_materials[t] : 0));
            if (smooth_or_mapped) w.surfaces.triangles.push_back(mesh_shading(mesh, t));
        }
    }
    // Materials bound PER_PART / PER_FACE reach a Cube or Cylinder as one per part; the
    // intersectors do not say which part a ray hit, so the first part's material is drawn.
    for (const Shape& s : d.shapes) {
        const std::size_t parts = s.kind == ShapeKind::cube       ? 6
                                  : s.kind == ShapeKind::cylinder ? 3
                                                                  : 1;
        const auto first = s.part_materials.begin();
        if (std::all_of(first, first + parts, [&](std::uint32_t m) { return m == *first; }))
            continue;
        const std::string kind = s.kind == ShapeKind::cube ? "Cube" : "Cylinder";
        once(kind + " part materials", s.pos,
             kind + " materials bound PER_PART or PER_FACE are not drawn per part yet ('" + s.name +
                 "' and every " + kind + " like it drawn in its first part's material)");
    }
    for (const Shape& s : d.shapes) {
        if (s.csg_operand) continue;
        const int m = material(s.part_materials[0]);
        switch (s.kind) {
        case ShapeKind::sphere:
            w.geometry.spheres.push_back({s.object_to_world, s.radius});
            w.sphere_material.push_back(m);
            w.surfaces.spheres.push_back(shape_shading(s));
            break;
        case ShapeKind::cylinder:
            w.geometry.cylinders.push_back({s.object_to_world, s.radius, s.height});
            w.cylinder_material.push_back(m);
            w.surfaces.cylinders.push_back(shape_shading(s));
            if (s.cylinder_parts != kCylinderAll)
                once("parts", s.pos,
                     "cylinder parts are not rendered separately yet ('" + s.name +
                         "' drawn whole)");
            break;
        case ShapeKind::cube:
            w.geometry.boxes.push_back({s.object_to_world, s.size});
            w.box_material.push_back(m);
            w.surfaces.boxes.push_back(shape_shading(s));
            break;
        }
    }
    // CSG trees: each one primitive; a leaf's hits take its operand's material (a mesh's per
    // triangle), through the world's csg_material list.
    for (const CsgTree& t : d.csg_trees) {
        if (t.nodes.empty()) continue;
        csg::Tree tree;
        const auto build = [&](const auto& self, int index) -> std::int32_t {
            const CsgNode& n = t.nodes[std::size_t(index)];
            if (n.op != CsgOp::leaf) {
                const std::int32_t a = self(self, n.left), b = self(self, n.right);
                return n.op == CsgOp::unite      ? tree.unite(a, b)
                       : n.op == CsgOp::subtract ? tree.subtract(a, b)
                                                 : tree.intersect(a, b);
            }
            const std::int32_t base = std::int32_t(w.csg_material.size());
            if (n.operand.kind == ShapeRef::Kind::shape) {
                const Shape& s = d.shapes[n.operand.index];
                std::int32_t leaf;
                if (s.kind == ShapeKind::sphere)
                    leaf = tree.sphere({s.object_to_world, s.radius});
                else if (s.kind == ShapeKind::cylinder)
                    leaf = tree.cylinder({s.object_to_world, s.radius, s.height});
                else
                    leaf = tree.box({s.object_to_world, s.size});
                w.csg_material.push_back(material(s.part_materials[0]));
                w.surfaces.csg.push_back({false, std::uint32_t(w.surfaces.csg_shapes.size())});
                w.surfaces.csg_shapes.push_back(shape_shading(s));
                tree.set_source(leaf, PrimKind::csg, base);
                return leaf;
            }
            const Mesh& m = d.meshes[n.operand.index];
            std::vector<TriangleInput> tris;
            for (std::size_t k = 0; k < m.triangles.size(); ++k) {
                const auto& tri = m.triangles[k];
                tris.push_back({m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]]});
                w.csg_material.push_back(
                    material(k < m.triangle_materials.size() ? m.triangle_materials[k] : 0));
                w.surfaces.csg.push_back({true, std::uint32_t(w.surfaces.csg_triangles.size())});
                w.surfaces.csg_triangles.push_back(
                    {tris.back().v0, tris.back().v1, tris.back().v2, mesh_shading(m, k)});
            }
            // A closed mesh is a solid; an open one a surface the other operand clips.
            const std::int32_t leaf =
                m.solid ? tree.mesh(std::move(tris)) : tree.surface(std::move(tris));
            tree.set_source(leaf, PrimKind::csg, base);
            return leaf;
        };
        tree.set_root(build(build, 0));
        w.geometry.csg.push_back(std::move(tree));
    }
    if (w.geometry.triangles.empty() && w.geometry.spheres.empty() &&
        w.geometry.cylinders.empty() && w.geometry.boxes.empty() && w.geometry.csg.empty())
        throw Error(d.source + ": nothing to render (no shapes or meshes outside CSG trees)");

    const AABB box = bounds(d);
    const Vec3 centre = (box.lo + box.hi) * 0.5f;
    const float radius = std::max(0.5f * length(box.hi - box.lo), 1e-6f);
    for (const Light& l : d.lights) {
        const Vec3 power = l.colour * l.intensity;
        switch (l.kind) {
        case LightKind::point:
            w.lights.push_back({l.position, power});
            break;
        case LightKind::spot: {
            pips::Light spot{l.position, power, pips::Light::Kind::spot, l.direction};
            spot.cut_off_angle = l.cut_off_angle;
            spot.drop_off_rate = l.drop_off_rate;
            w.lights.push_back(spot);
            break;
        }
        case LightKind::directional:
            w.lights.push_back({{0, 0, 0}, power, pips::Light::Kind::directional, l.direction});
            break;
        case LightKind::area: {
            pips::Light area{l.corner, power, pips::Light::Kind::area};
            area.edge_u = l.edge_u, area.edge_v = l.edge_v;
            w.lights.push_back(area);
            // Seen by camera rays too: the face, glowing in the light's colour.
            pips::Material glow;
            glow.ambient = glow.diffuse = {0, 0, 0};
            glow.emissive = power;
            w.materials.push_back(glow);
            const Vec3 a = l.corner, b = l.corner + l.edge_u, c = b + l.edge_v,
                       e = l.corner + l.edge_v;
            w.geometry.triangles.push_back({a, b, c});
            w.geometry.triangles.push_back({a, c, e});
            w.triangle_material.push_back(int(w.materials.size() - 1));
            w.triangle_material.push_back(int(w.materials.size() - 1));
            if (!w.material_maps.empty()) w.material_maps.emplace_back();
            if (!w.surfaces.triangles.empty())
                w.surfaces.triangles.resize(w.surfaces.triangles.size() + 2);
            break;
        }
        }
    }
    if (d.camera) {
        const scene::Camera& c = *d.camera;
        w.camera.position = c.position;
        w.camera.forward = c.forward;
        w.camera.up = c.up;
        w.camera.right = normalize(cross(c.forward, c.up));
        w.camera.height_angle = c.height_angle;
    } else {
        const float angle = 0.785398f;
        w.camera = pips::Camera::look_at(centre + Vec3{0, 0, radius / std::sin(0.5f * angle)},
                                         centre, {0, 1, 0}, angle);
    }
    if (w.lights.empty()) {
        // As Inventor's viewers do: a headlight.
        w.lights.push_back({w.camera.position, {1, 1, 1}});
        once("headlight", {}, "no lights: a headlight at the camera");
    }
    return w;
}

World compile_scene(const Description& d, const WarningSink& warn, bvh::BuildReport* report,
                    const CompileOptions& options) {
    return build_world(compile_world_input(d, warn, options), {}, report);
}

} // namespace pips::scene
