#pragma once
// The playing-card generator of the CS348b seed ("Height field for bent playing cards"): a
// rectangle tessellated into strips, bent by a height field, with vertex normals averaged over
// the faces around each vertex, texture coordinates over the card and rounded corners made by
// CSG. It appends meshes, shapes, materials and CSG trees to a scene::Description.
//
// Units are centimetres. In card space the card lies over [0, width] x [0, height] in x and y
// (x across, y along), its back surface at z = h(x / width, y / height) with
//   h(x, y) = warp * (0.25 |x - 0.5| + 0.125 |x + y - 1|) * width + noise,
// which is 0 at the card's centre, and its face `thickness` above. `placement` takes card space
// to world space. docs/generators.md has the construction of the corners.

#include <cstdint>
#include <string>
#include <vector>

#include "core/math/affine.h"
#include "scene/description.h"

namespace pips::scene {

struct CardOptions {
    std::string name = "card"; ///< prefix of every DEF name (a letter, then letters and digits)
    int strips_x = 25;         ///< cells across the card (the seed's 25)
    int strips_y = 30;         ///< cells along it (the seed's 30)
    float width = 6.3f;        ///< cm, a poker card's 63 mm
    float height = 8.8f;       ///< cm, its 88 mm
    /// Scale of the seed's height field, whose corners rise 0.25 card widths at warp 1: 0.25
    /// lifts them 0.39 cm, a card played gently (as bench/card_pile).
    float warp = 0.25f;
    float noise = 0.0f;          ///< cm: amplitude of the seeded per-vertex noise added to h
    std::uint32_t seed = 0;      ///< of the noise
    float corner_radius = 0.35f; ///< cm (3.5 mm, as real cards); 0: square corners, no CSG
    float thickness = 0.03f;     ///< cm between the face and the back surface
    std::string face_texture;    ///< difftex of the face (empty: none)
    std::string back_texture;    ///< difftex of the back (empty: none)
    std::string bump_texture;    ///< bumpmap of the face: the machine marks (empty: none)
    Vec3 face_colour{0.95f, 0.95f, 0.92f};
    Vec3 back_colour{0.7f, 0.1f, 0.1f};
    Affine placement; ///< card space to world space
};

/// What add_card appended, as indices into the Description.
struct CardParts {
    std::uint32_t face_mesh = 0, back_mesh = 0; ///< the two sides without their corner cells
    std::uint32_t face_material = 0, back_material = 0;
    std::vector<std::uint32_t> corner_trees;    ///< one CSG tree per corner (none without rounding)
    int corner_cells_x = 0, corner_cells_y = 0; ///< cells cut out at each corner
    std::size_t triangles = 0;                  ///< on both sides, corners included
};

/// The height field h of card space (without the noise), at x, y in [0, 1], in cm.
float card_height(const CardOptions& o, float x, float y);

/// Appends one card: throws pips::Error for strips below 1, a non-positive size, a corner radius
/// that is negative or wider than half the card, or a name that is not a plain word.
CardParts add_card(Description& d, const CardOptions& o);

} // namespace pips::scene
