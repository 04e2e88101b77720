#include "scene/description.h"

namespace pips::scene {

std::size_t Description::triangle_count() const {
    std::size_t n = 0;
    for (const Mesh& m : meshes) n += m.triangles.size();
    return n;
}

AABB object_bounds(const Shape& s) {
    switch (s.kind) {
    case ShapeKind::sphere:
        return {{-s.radius, -s.radius, -s.radius}, {s.radius, s.radius, s.radius}};
    case ShapeKind::cylinder:
        return {{-s.radius, -0.5f * s.height, -s.radius}, {s.radius, 0.5f * s.height, s.radius}};
    case ShapeKind::cube:
        return {s.size * -0.5f, s.size * 0.5f};
    }
    return {};
}

AABB bounds(const Description& d) {
    AABB b;
    for (const Mesh& m : d.meshes)
        for (const Vec3& p : m.positions) b.extend(p);
    for (const Shape& s : d.shapes) b.extend(transform_bounds(s.object_to_world, object_bounds(s)));
    return b;
}

const char* to_string(ShapeKind k) {
    switch (k) {
    case ShapeKind::sphere:
        return "sphere";
    case ShapeKind::cylinder:
        return "cylinder";
    case ShapeKind::cube:
        return "cube";
    }
    return "?";
}

const char* to_string(LightKind k) {
    switch (k) {
    case LightKind::point:
        return "point";
    case LightKind::directional:
        return "directional";
    case LightKind::spot:
        return "spot";
    case LightKind::area:
        return "area";
    }
    return "?";
}

const char* to_string(MapSlot s) {
    switch (s) {
    case MapSlot::diffuse:
        return "diffuse";
    case MapSlot::ambient:
        return "ambient";
    case MapSlot::specular:
        return "specular";
    case MapSlot::transparency:
        return "transparency";
    case MapSlot::shininess:
        return "shininess";
    case MapSlot::bump:
        return "bump";
    }
    return "?";
}

} // namespace pips::scene
