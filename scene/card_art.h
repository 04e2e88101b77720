#pragma once
// Generated textures of the card scenes: the 52 faces of a deck, a card back, the bump map of a
// card's embossed finish, and two table tops (green felt, wood). All are made by code, the same
// bits on every run; docs/card-art.md shows them and names the files `pips card-art` writes.

#include <cstdint>
#include <string>

#include "core/image/image.h"
#include "scene/card_font.h"
#include "scene/card_suits.h"

namespace pips::scene {

/// A card: rank 1 (ace) to 13 (king), and suit.
struct CardId {
    int rank = 1;
    Suit suit = Suit::spades;
};

/// Pixel size of a card texture: 10 pixels per millimetre of a 63 x 88 mm poker card by
/// default. Other sizes scale the design; a width/height ratio other than 63:88 stretches the
/// layout but keeps the shapes round.
struct CardArtSize {
    int width = 630;
    int height = 880;
};

/// "AS", "10H", "QC": rank A, 2-10, J, Q or K, then suit S, H, D or C. Throws pips::Error for
/// a rank outside 1..13.
std::string card_code(CardId c);

/// The face of card c: indices in the top-left corner and, turned by 180 degrees, in the
/// bottom-right one; the standard pip layout for A-10, a framed two-way court picture for J, Q,
/// K. Linear RGB on warm white stock. Throws pips::Error for a bad rank or a size under 63 x 88
/// pixels, and (the first overload) if the card font is missing.
Image card_face(CardId c, CardArtSize size = {});
Image card_face(CardId c, const Font& font, CardArtSize size = {});

/// The back: a red diamond lattice inside a white border, symmetric under a half turn.
Image card_back(CardArtSize size = {});

/// The embossed "linen" finish of a card as a height field in [0, 1] (1 the raised paper
/// surface, lower in the dimples), the same value in R, G and B: a hexagonal grid of small
/// dimples, about 0.55 mm apart, each jittered in place and depth from a hash of seed.
Image machine_marks(CardArtSize size = {}, std::uint32_t seed = 1);

/// Green baize, size x size pixels, tileable: fine fibre noise over a soft mottle.
Image felt_texture(int size = 1024, std::uint32_t seed = 1);

/// Planks of wood, size x size pixels, tileable: growth rings along the planks, fine grain
/// streaks and a darker seam between planks.
Image wood_texture(int size = 1024, std::uint32_t seed = 1);

} // namespace pips::scene
