#pragma once
// pips as a library: a BVH over your triangles (and spheres, cylinders, boxes, CSG trees) and
// its traversal kernels, closest hit and any hit, for one ray, a packet of W rays with an active
// mask, and a stream of rays. The same code the renderer traces with. docs/api.md.
//
//   pips::GeometryInput in;                      // primitives, by kind
//   pips::append_triangle_mesh(in.triangles, xyz, n_vertices, indices, n_triangles);
//   pips::Geometry g = pips::Geometry::build(in);
//   pips::Hit h = g.intersect1({{0, 0, 5}, {0, 0, -1}, 0.0f, INFINITY});
//
// Link pips::core (find_package(pips CONFIG REQUIRED)).

#include "core/bvh/build_report.h"
#include "core/bvh/config.h"
#include "core/bvh/stats.h"
#include "core/error.h"
#include "core/geometry/geometry.h"
#include "core/geometry/hit.h"
#include "core/geometry/mesh_input.h"
#include "core/geometry/ray_stream.h"
#include "core/geometry/shapes.h"
#include "core/math/ray.h"
#include "simd/simd.h"
