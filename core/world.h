#pragma once
// World: what the tracer reads. Immutable once built, shared by all render threads.
//
// This first World holds world-space spheres and triangles traced by a plain loop; the geometry
// core (SoA primitive arrays and the SAH BVH) replaces that loop without changing the renderer's
// view of hits.

#include <string>
#include <vector>

#include "core/math/aabb.h"
#include "core/render/camera.h"

namespace pips {

/// Inventor's Material fields that the plain renderer shades with (defaults are Inventor's).
struct Material {
    Vec3 ambient{0.2f, 0.2f, 0.2f};
    Vec3 diffuse{0.8f, 0.8f, 0.8f};
    Vec3 specular{0, 0, 0}; ///< also weights the mirror reflection, as in the seed tracer
    Vec3 emissive{0, 0, 0};
    float shininess = 0.2f; ///< Inventor's 0..1; the Phong exponent is 128 * shininess
};

struct Sphere {
    Vec3 centre;
    float radius;
    int material;
};

struct Triangle {
    Vec3 v0, v1, v2;
    int material;
};

struct PointLight {
    Vec3 position;
    Vec3 intensity; ///< colour times Inventor's intensity
};

struct World {
    std::string name;
    std::vector<Material> materials;
    std::vector<Sphere> spheres;
    std::vector<Triangle> triangles;
    std::vector<PointLight> lights;
    Vec3 ambient_light{1, 1, 1}; ///< scales every material's ambient term
    Vec3 background{0, 0, 0};
    Camera camera;

    AABB bounds() const {
        AABB b;
        for (const Sphere& s : spheres) {
            b.extend(s.centre - Vec3{s.radius, s.radius, s.radius});
            b.extend(s.centre + Vec3{s.radius, s.radius, s.radius});
        }
        for (const Triangle& t : triangles) b.extend(t.v0).extend(t.v1).extend(t.v2);
        return b;
    }
};

} // namespace pips
