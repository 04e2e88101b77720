#pragma once
// What shading needs of a surface beyond the hit: the smooth normal, the texture coordinates and
// their partial derivatives dP/ds, dP/dt (for bump mapping), per triangle as the scene compiler
// precomputes them and per analytic shape by Inventor's default texture mappings. The mappings
// are written out in docs/textures.md, "Texture coordinates".

#include <cstdint>
#include <vector>

#include "core/geometry/hit.h"
#include "core/math/affine.h"

namespace pips {

/// A 2D affine map of texture coordinates (Inventor's Texture2Transform):
/// s' = a s + b t + c, t' = d s + e t + f.
struct UvTransform {
    float a = 1, b = 0, c = 0;
    float d = 0, e = 1, f = 0;
};

/// A triangle's shading attributes, corners in the order v0, v1, v2 of its TriangleInput.
struct TriangleShading {
    /// Unit vertex normals; all three zero: flat (the geometric normal).
    Vec3 n0{0, 0, 0}, n1{0, 0, 0}, n2{0, 0, 0};
    float s0 = 0, t0 = 0, s1 = 0, t1 = 0, s2 = 0, t2 = 0;
    /// dP/ds and dP/dt over the triangle (constant on it); zero where the corners' texture
    /// coordinates are degenerate (collinear).
    Vec3 dpds{0, 0, 0}, dpdt{0, 0, 0};
};

/// The shading attributes of a triangle from its corners, their normals (zero: flat) and texture
/// coordinates: dP/ds and dP/dt solve e1 = dpds ds1 + dpdt dt1, e2 = dpds ds2 + dpdt dt2.
TriangleShading triangle_shading(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& n0,
                                 const Vec3& n1, const Vec3& n2, float s0, float t0, float s1,
                                 float t1, float s2, float t2);

/// An analytic shape's placement, for its default texture coordinates.
struct ShapeShading {
    enum class Kind : std::uint8_t { sphere, cylinder, box };
    Kind kind = Kind::sphere;
    Affine to_world, to_object;
    float radius = 1.0f, height = 2.0f;
    Vec3 size{2, 2, 2};
    UvTransform uv;
};

/// A triangle of a CSG mesh or surface leaf: its corners (CSG hits carry no barycentrics, so
/// they are found from the hit point) and its attributes.
struct CsgTriangle {
    Vec3 p0, p1, p2;
    TriangleShading shading;
};

/// What a CSG source (World::csg_material entry) is: a triangle or an analytic shape.
struct CsgSurface {
    bool triangle = false;
    std::uint32_t index = 0; ///< into World::csg_triangles or World::csg_shapes
};

/// A shading point's surface.
struct SurfacePoint {
    Vec3 ns{0, 0, 0}; ///< unit shading normal, on the side of the hit's geometric normal
    float s = 0, t = 0;
    Vec3 dpds{0, 0, 0}, dpdt{0, 0, 0}; ///< zero where the surface has no usable mapping
};

/// The shading attributes of every primitive, by kind and input index like the materials;
/// a list left empty means flat normals and texture coordinates (0, 0) for its whole kind.
struct SurfaceAttributes {
    std::vector<TriangleShading> triangles;
    std::vector<ShapeShading> spheres, cylinders, boxes;
    std::vector<CsgSurface> csg; ///< per World::csg_material entry
    std::vector<CsgTriangle> csg_triangles;
    std::vector<ShapeShading> csg_shapes;
};

/// The surface at point p of the hit (prim >= 0). With want_uv false only the normal is
/// computed (s, t and the derivatives stay zero).
SurfacePoint surface_point(const SurfaceAttributes& attributes, const Hit& hit, const Vec3& p,
                           bool want_uv);

/// Inventor's default texture coordinates of a shape at world point p with the world normal ng
/// (which picks the cylinder's part and the cube's face), with dP/ds and dP/dt, after the
/// shape's UvTransform.
SurfacePoint shape_surface(const ShapeShading& shape, const Vec3& p, const Vec3& ng);

} // namespace pips
