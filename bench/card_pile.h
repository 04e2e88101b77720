#pragma once
// The benchmark scene: seven bent playing cards piled on a table, as triangles only, with the
// camera and the point light the ray sets are made from.
//
// Units are centimetres, z is up and the table is the plane z = 0. Each card is a real card's
// 6.3 x 8.8 cm, tessellated into cells_x x cells_y cells of two triangles and bent by the height
// field of the CS348b card generator (seed/000_b8821a5f3dedd462.txt, "Height field for bent
// playing cards"): z = 0.25 |x - 0.5| + 0.125 |x + y - 1| over x, y in [0, 1], here times the
// card width and kWarp, so the corners rise 6.25% of the width (0.39 cm).

#include <cstddef>
#include <string_view>

#include "core/geometry/geometry.h"
#include "core/math/aabb.h"
#include "core/render/camera.h"

namespace pips::bench {

inline constexpr float kCardWidth = 6.3f;  ///< cm, a poker card's 63 mm
inline constexpr float kCardHeight = 8.8f; ///< cm, its 88 mm
/// Scales the seed's height field (whose largest value is 0.25 card widths): a card played
/// gently, not folded.
inline constexpr float kWarp = 0.25f;
/// Clearance between a card and what it rests on: a playing card is about 0.3 mm thick, and the
/// cards here are surfaces of no thickness.
inline constexpr float kCardThickness = 0.03f;
inline constexpr int kCardCount = 7;

struct CardPile {
    /// Card k's triangles are [k * 2 * cells_x * cells_y, (k + 1) * ...), the bottom card first;
    /// the table's two triangles come last.
    GeometryInput input;
    Camera camera;    ///< about 45 degrees down onto the pile, framing it (4:3 images)
    Vec3 light;       ///< the point light of the shadow rays
    AABB card_bounds; ///< the cards alone, from the table (z = 0) up: the same at any resolution
};

/// The pile with each card cut into cells_x (across its width) by cells_y cells. The cards'
/// placement does not depend on the tessellation: every resolution is the same pile.
/// Throws pips::Error for a cell count below 1.
CardPile card_pile(int cells_x, int cells_y);

/// The named benchmark scenes.
struct CardPileScene {
    std::string_view name;
    int cells_x, cells_y;
};
inline constexpr CardPileScene kCardPileScenes[] = {
    {"cards7", 25, 30},        // the seed's 1500 triangles per card: 10,500 card triangles
    {"cards7_fine", 250, 300}, // ten times finer per side: 1,050,000
};

/// The scene of that name, built on first use and kept for the process (thread-safe).
/// Throws pips::Error for a name not in kCardPileScenes.
const CardPile& cached_card_pile(std::string_view name);

} // namespace pips::bench
