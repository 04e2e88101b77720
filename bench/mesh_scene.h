#pragma once
// A mesh of the user's as a scene of the trace benchmarks (pips_bench --mesh FILE.obj): its
// triangles, the camera pips render frames it with, and a point light above it; and the card
// piles written as OBJ (pips_bench --write-obj), the mesh the suite is tested on.

#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/math/aabb.h"
#include "core/render/camera.h"

namespace pips::bench {

struct MeshScene {
    std::string name;    ///< the file's stem: the benchmarks are mesh/<name>/<rays>/<kernel>
    GeometryInput input; ///< triangles only (what the scene reader makes of the file's faces)
    /// The view compile_scene gives a file without a camera (along -z at the whole mesh).
    Camera camera;
    /// Above the mesh (along the camera's up), toward the camera and to its left, one bounds
    /// diagonal from the centre: the light of the shadow rays.
    Vec3 light;
    AABB bounds; ///< where the incoherent rays start
};

/// Reads the mesh (.obj, or any scene file pips reads) as pips render would. Throws pips::Error
/// naming the file for one that cannot be read or has no triangles, or that has primitives other
/// than triangles (Embree's baseline traces triangles only).
MeshScene load_mesh_scene(const std::string& path);

/// Writes the triangles as an OBJ file (one vertex per corner, so no face shares a vertex),
/// atomically; throws pips::Error when it cannot.
void write_obj(const std::vector<TriangleInput>& triangles, const std::string& path);

} // namespace pips::bench
