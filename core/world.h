#pragma once
// World: what the renderer reads. Immutable once built, shared by all render threads.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/render/camera.h"
#include "core/shading/material.h"
#include "core/shading/material_maps.h"
#include "core/shading/surface.h"

namespace pips {

/// Inventor's PointLight, DirectionalLight and SpotLight, with hard shadows (core/render/light.h
/// has what each sends toward a point).
struct Light {
    enum class Kind : std::uint8_t { point, directional, spot, area };
    Vec3 position;  ///< point, spot
    Vec3 intensity; ///< colour times Inventor's intensity
    Kind kind = Kind::point;
    Vec3 direction{0, 0, -1};        ///< unit, the way the light travels: directional, spot
    float cut_off_angle = 0.785398f; ///< spot: radians from the axis beyond which it is dark
    float drop_off_rate = 0.0f;      ///< spot: 0 (even) .. 1 (sharply peaked)
    /// area: the parallelogram position + s edge_u + t edge_v (s, t in [0, 1]), emitting
    /// `intensity` in all, toward its front (along edge_u x edge_v) only.
    Vec3 edge_u{0, 0, 0}, edge_v{0, 0, 0};
};
using PointLight = Light;

struct World {
    std::string name;
    Geometry geometry;
    std::vector<Material> materials;
    /// Material of each primitive, by kind and input index (as Hit::kind and Hit::prim).
    std::vector<int> triangle_material, sphere_material, cylinder_material, box_material;
    /// Materials of CSG leaf surfaces: a CSG hit reports kind csg and an index here (the leaves'
    /// sources, csg::Tree::set_source; a mesh leaf one entry per triangle).
    std::vector<int> csg_material;
    /// The texture maps of each material (index as materials); empty when no material has any.
    std::vector<MaterialMaps> material_maps;
    /// Smooth normals and texture coordinates (core/shading/surface.h).
    SurfaceAttributes surfaces;
    std::vector<Light> lights;
    Vec3 ambient_light{1, 1, 1}; ///< scales every material's ambient term
    Vec3 background{0, 0, 0};
    Camera camera;

    /// Whether material m has any texture map.
    bool mapped(int m) const {
        return !material_maps.empty() && material_maps[std::size_t(m)].any();
    }

    int material_of(const Hit& h) const {
        switch (PrimKind(h.kind)) {
        case PrimKind::csg:
            return csg_material[std::size_t(h.prim)];
        case PrimKind::triangle:
            return triangle_material[std::size_t(h.prim)];
        case PrimKind::sphere:
            return sphere_material[std::size_t(h.prim)];
        case PrimKind::cylinder:
            return cylinder_material[std::size_t(h.prim)];
        default:
            return box_material[std::size_t(h.prim)];
        }
    }
};

/// A World from its primitives (with per-primitive materials) and the rest of the scene: builds
/// the BVH. Materials indices must be valid (checked: pips::Error otherwise).
struct WorldInput {
    std::string name;
    GeometryInput geometry;
    std::vector<int> triangle_material, sphere_material, cylinder_material, box_material;
    std::vector<int> csg_material;
    std::vector<Material> materials;
    std::vector<MaterialMaps> material_maps; ///< empty, or one per material
    /// Empty lists: flat normals; sphere, cylinder and box lists are made from the geometry
    /// (untransformed texture coordinates) when left empty.
    SurfaceAttributes surfaces;
    std::vector<Light> lights;
    Vec3 ambient_light{1, 1, 1};
    Vec3 background{0, 0, 0};
    Camera camera;
};
World build_world(WorldInput input, const bvh::Config& config = {},
                  bvh::BuildReport* report = nullptr);

} // namespace pips
