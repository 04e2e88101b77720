#pragma once
// The die of the CS348b seed, built as it was: a cube minus a rectangular prism along each of
// its 12 edges, plus a cylinder along each edge and a sphere at each of the 8 corners (the
// rounded edges and corners), minus a sphere for each pip. One CSG tree of useCSG shapes,
// appended to a scene::Description. docs/generators.md has the layout.
//
// Units are centimetres. In die space the die is centred on the origin, its faces
// perpendicular to the axes: +z shows 1, -z 6, +x 2, -x 5, +y 3, -y 4 (opposite faces sum to 7;
// 1, 2, 3 run counter-clockwise about their shared corner, as on Western dice). `placement`
// takes die space to world space (a die resting on the table z = 0 is translated by size / 2).

#include <cstdint>
#include <string>

#include "core/math/affine.h"
#include "scene/description.h"

namespace pips::scene {

struct DieOptions {
    std::string name = "die"; ///< prefix of every DEF name (a letter, then letters and digits)
    float size = 1.6f;        ///< cm, edge length (a 16 mm die)
    float edge_radius = 0.2f; ///< cm, radius of the rounded edges and corners
    float pip_radius = 0.13f; ///< cm, radius of the sphere cut out for each pip
    float pip_depth = 0.05f;  ///< cm, how deep each pip is below its face
    /// cm, distance of the outer pips from the face's centre along each face axis.
    float pip_spacing = 0.42f;
    Vec3 colour{0.75f, 0.04f, 0.04f}; ///< the plastic's diffuse colour
    float transparency = 0.8f;
    float ior = 1.5f;
    Vec3 pip_colour{0.95f, 0.95f, 0.95f}; ///< the paint in the pips (opaque)
    Affine placement;                     ///< die space to world space
};

/// What add_die appended.
struct DieParts {
    std::uint32_t tree = 0; ///< into Description::csg_trees
    std::uint32_t body_material = 0, pip_material = 0;
    std::uint32_t first_shape = 0; ///< the die's shapes are [first_shape, first_shape + leaves)
    int leaves = 0;                ///< 1 cube, 12 prisms, 12 cylinders, 8 spheres, 21 pips
};

/// The face of die space that shows `value` (1..6): its outward unit normal.
Vec3 die_face_normal(int value);

/// Appends one die. Throws pips::Error for a size or radius that is not positive, an edge
/// radius of half the size or more, pips that reach the rounded edges, or an ior outside
/// [1, 10].
DieParts add_die(Description& d, const DieOptions& o);

} // namespace pips::scene
