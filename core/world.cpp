#include "core/world.h"

#include <algorithm>

#include "core/error.h"

namespace pips {

World build_world(WorldInput in, const bvh::Config& config, bvh::BuildReport* report) {
    auto check = [&](const std::vector<int>& ids, std::size_t prims, const char* kind) {
        if (ids.size() != prims)
            throw Error(std::string("scene '") + in.name + "': " + std::to_string(prims) + " " +
                        kind + "s but " + std::to_string(ids.size()) + " material indices");
        for (int m : ids)
            if (m < 0 || std::size_t(m) >= in.materials.size())
                throw Error(std::string("scene '") + in.name + "': " + kind + " material index " +
                            std::to_string(m) + " out of range");
    };
    check(in.triangle_material, in.geometry.triangles.size(), "triangle");
    check(in.sphere_material, in.geometry.spheres.size(), "sphere");
    check(in.cylinder_material, in.geometry.cylinders.size(), "cylinder");
    check(in.box_material, in.geometry.boxes.size(), "box");
    std::size_t csg_sources = 0;
    for (const csg::Tree& t : in.geometry.csg)
        for (const csg::Leaf& l : t.leaves())
            if (l.source_kind == PrimKind::csg)
                csg_sources =
                    std::max(csg_sources, std::size_t(l.source_prim) +
                                              std::max<std::size_t>(1, l.triangles.size()));
    if (in.csg_material.size() < csg_sources)
        throw Error(std::string("scene '") + in.name + "': CSG leaves name " +
                    std::to_string(csg_sources) + " materials but " +
                    std::to_string(in.csg_material.size()) + " are given");
    for (int m : in.csg_material)
        if (m < 0 || std::size_t(m) >= in.materials.size())
            throw Error(std::string("scene '") + in.name + "': CSG material index " +
                        std::to_string(m) + " out of range");
    if (!in.material_maps.empty() && in.material_maps.size() != in.materials.size())
        throw Error(std::string("scene '") + in.name +
                    "': " + std::to_string(in.material_maps.size()) + " material map sets for " +
                    std::to_string(in.materials.size()) + " materials");
    const SurfaceAttributes& sa = in.surfaces;
    if (!sa.triangles.empty() && sa.triangles.size() != in.geometry.triangles.size())
        throw Error(std::string("scene '") + in.name + "': shading attributes for " +
                    std::to_string(sa.triangles.size()) + " of " +
                    std::to_string(in.geometry.triangles.size()) + " triangles");
    if (!sa.csg.empty() && sa.csg.size() != in.csg_material.size())
        throw Error(std::string("scene '") + in.name + "': shading attributes for " +
                    std::to_string(sa.csg.size()) + " of " +
                    std::to_string(in.csg_material.size()) + " CSG surfaces");
    for (const CsgSurface& c : sa.csg)
        if (c.index >= (c.triangle ? sa.csg_triangles.size() : sa.csg_shapes.size()))
            throw Error(std::string("scene '") + in.name + "': CSG surface index out of range");
    // Default texture coordinates of analytic shapes need only their placement.
    const auto frames = [](std::vector<ShapeShading>& out, const auto& shapes,
                           ShapeShading::Kind kind) {
        if (!out.empty()) return;
        for (const auto& s : shapes) {
            ShapeShading sh;
            sh.kind = kind;
            sh.to_world = s.object_to_world;
            sh.to_object = s.object_to_world.inverse();
            if constexpr (requires { s.radius; }) sh.radius = s.radius;
            if constexpr (requires { s.height; }) sh.height = s.height;
            if constexpr (requires { s.size; }) sh.size = s.size;
            out.push_back(sh);
        }
    };
    frames(in.surfaces.spheres, in.geometry.spheres, ShapeShading::Kind::sphere);
    frames(in.surfaces.cylinders, in.geometry.cylinders, ShapeShading::Kind::cylinder);
    frames(in.surfaces.boxes, in.geometry.boxes, ShapeShading::Kind::box);
    World w;
    w.name = std::move(in.name);
    w.geometry = Geometry::build(in.geometry, config, report);
    // What each primitive lets through to a light, for shadow rays (Geometry::transmit).
    if (std::any_of(in.materials.begin(), in.materials.end(),
                    [](const Material& m) { return m.transparency > 0.0f; })) {
        Transmission pass;
        const auto passed = [&](const std::vector<int>& material, std::vector<Vec3>& out) {
            out.resize(material.size());
            for (std::size_t i = 0; i < material.size(); ++i)
                out[i] = in.materials[std::size_t(material[i])].passed();
        };
        passed(in.triangle_material, pass.triangle), passed(in.sphere_material, pass.sphere);
        passed(in.cylinder_material, pass.cylinder), passed(in.box_material, pass.box);
        passed(in.csg_material, pass.csg);
        w.geometry.set_transmission(std::move(pass));
    }
    w.materials = std::move(in.materials);
    w.triangle_material = std::move(in.triangle_material);
    w.sphere_material = std::move(in.sphere_material);
    w.cylinder_material = std::move(in.cylinder_material);
    w.box_material = std::move(in.box_material);
    w.csg_material = std::move(in.csg_material);
    w.material_maps = std::move(in.material_maps);
    w.surfaces = std::move(in.surfaces);
    w.lights = std::move(in.lights);
    w.ambient_light = in.ambient_light;
    w.background = in.background;
    w.camera = in.camera;
    return w;
}

} // namespace pips
