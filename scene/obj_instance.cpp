#include "scene/obj_instance.h"

#include <cmath>

#include "core/math/affine.h"

namespace pips::scene {

namespace {

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

} // namespace

void place_obj(const Description& obj, const ObjPlacement& where, std::vector<Mesh>& out) {
    const Affine inverse = where.object_to_world.inverse();
    for (const Mesh& m : obj.meshes) {
        Mesh placed;
        placed.triangles = m.triangles;
        placed.normal_indices = m.normal_indices;
        placed.texcoord_indices = m.texcoord_indices;
        placed.positions.reserve(m.positions.size());
        const auto overflow = [&](const char* what) {
            fail_at(where.file, where.pos,
                    std::string("a ") + what + " of group " + in_quotes(m.name) + " of " +
                        obj.source + " overflows the float range in world space");
        };
        for (const Vec3& v : m.positions) {
            const Vec3 p = where.object_to_world.point(v);
            if (!finite(p)) overflow("vertex");
            placed.positions.push_back(p);
        }
        placed.normals.reserve(m.normals.size());
        for (const Vec3& v : m.normals) {
            const Vec3 n = transform_normal<1>(inverse, v);
            const float len = length(n);
            if (!(len > 0) || !std::isfinite(len)) overflow("normal");
            placed.normals.push_back(n / len);
        }
        placed.texcoords.reserve(m.texcoords.size());
        for (const Vec2& t : m.texcoords) placed.texcoords.push_back(where.texture_matrix.apply(t));
        placed.triangle_materials.reserve(m.triangle_materials.size());
        for (std::uint32_t id : m.triangle_materials)
            placed.triangle_materials.push_back(where.materials[id]);
        out.push_back(std::move(placed));
    }
}

} // namespace pips::scene
