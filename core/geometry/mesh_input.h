#pragma once
// Indexed triangle meshes as a Geometry's input: a caller's vertex and index buffers (as Embree's
// and madmann91/bvh's users hold them) appended as TriangleInputs.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/geometry/shapes.h"

namespace pips {

/// Appends triangle_count triangles whose corners are vertices[3 * index] .. + 2 (x, y, z), with
/// three indices per triangle in `indices`. Returns the input index of the first one: a hit on
/// this mesh's triangle i reports Hit::prim == first + i. Throws pips::Error naming the triangle
/// when an index is not below vertex_count; nothing is appended then.
inline std::size_t append_triangle_mesh(std::vector<TriangleInput>& triangles,
                                        const float* vertices, std::size_t vertex_count,
                                        const std::uint32_t* indices, std::size_t triangle_count) {
    for (std::size_t i = 0; i < 3 * triangle_count; ++i)
        if (indices[i] >= vertex_count)
            throw Error("triangle " + std::to_string(i / 3) + " names vertex " +
                        std::to_string(indices[i]) + " of " + std::to_string(vertex_count));
    const std::size_t first = triangles.size();
    triangles.reserve(first + triangle_count);
    const auto corner = [&](std::uint32_t v) {
        return Vec3{vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]};
    };
    for (std::size_t i = 0; i < triangle_count; ++i)
        triangles.push_back(
            {corner(indices[3 * i]), corner(indices[3 * i + 1]), corner(indices[3 * i + 2])});
    return first;
}

} // namespace pips
