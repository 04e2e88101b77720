#include "bench/card_pile.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"

namespace pips::bench {

namespace {

/// Where a card lies: turned about the vertical, its centre moved on the table. Chosen by hand
/// so that the cards overlap like a pile dropped on a table and each shows some of its face.
/// Some are half turned: the bend is not symmetric under a half turn, and such cards nest closer.
struct Placement {
    double degrees;
    double x, y; ///< cm
};
constexpr Placement kPlacements[kCardCount] = {
    {4, 0, 0},         {172, 1.4, 0.7},  {23, -1.3, 1.0}, {-152, 0.5, -1.3},
    {-19, -1.0, -0.8}, {195, 1.7, -1.0}, {11, -0.3, 1.5},
};

constexpr double kTableHalfSize = 30.0; ///< cm: the table fills the camera's view
/// Samples per side of the exact height field when resting the cards on each other.
constexpr int kRestSamples = 101;

/// A card's exact height field (the seed's formula, scaled) at (u, v) in [0, 1]^2.
double card_height(double u, double v) {
    return kWarp * kCardWidth * (0.25 * std::abs(u - 0.5) + 0.125 * std::abs(u + v - 1.0));
}

bool in_card(double u, double v) {
    return u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0;
}

/// A placed card: its frame on the table and its lift above it.
struct Card {
    double cos_a, sin_a, x, y, lift;

    /// (u, v) of the table point (px, py) in this card's parameter square (outside [0, 1]^2 when
    /// the point is not under the card).
    void to_card(double px, double py, double& u, double& v) const {
        const double dx = px - x, dy = py - y;
        u = (cos_a * dx + sin_a * dy) / kCardWidth + 0.5;
        v = (-sin_a * dx + cos_a * dy) / kCardHeight + 0.5;
    }
    void to_table(double u, double v, double& px, double& py) const {
        const double lx = (u - 0.5) * kCardWidth, ly = (v - 0.5) * kCardHeight;
        px = x + cos_a * lx - sin_a * ly;
        py = y + sin_a * lx + cos_a * ly;
    }
    /// Height of the card's surface above the table point, or -inf where it is not over it.
    double height_over(double px, double py) const {
        double u, v;
        to_card(px, py, u, v);
        return in_card(u, v) ? lift + card_height(u, v) : -HUGE_VAL;
    }
};

/// Drops the cards in order, each onto the ones below: its lift is the least that keeps it
/// kCardThickness above them (or the table) at every sample of either card. The bend is convex,
/// so a tessellated card lies on or above its exact surface, and above it by less than the
/// clearance (at 25 x 30 cells by 0.015 cm at most: half a cell's width times the slope change
/// at each crease); so the cards never cut into each other at that resolution or finer.
std::vector<Card> rest_cards() {
    std::vector<Card> cards;
    for (const Placement& p : kPlacements) {
        const double a = p.degrees * std::numbers::pi / 180.0;
        Card card{std::cos(a), std::sin(a), p.x, p.y, 0.0};
        // Highest required lift over the samples of the new card and of those below it.
        double lift = kCardThickness;
        auto require = [&](double px, double py) {
            double u, v;
            card.to_card(px, py, u, v);
            if (!in_card(u, v)) return;
            double below = 0.0; // the table
            for (const Card& c : cards) below = std::max(below, c.height_over(px, py));
            lift = std::max(lift, below + kCardThickness - card_height(u, v));
        };
        std::vector<const Card*> sampled_cards{&card};
        for (const Card& c : cards) sampled_cards.push_back(&c);
        for (const Card* c : sampled_cards)
            for (int j = 0; j < kRestSamples; ++j)
                for (int i = 0; i < kRestSamples; ++i) {
                    double px, py;
                    c->to_table(double(i) / (kRestSamples - 1), double(j) / (kRestSamples - 1), px,
                                py);
                    require(px, py);
                }
        card.lift = lift;
        cards.push_back(card);
    }
    return cards;
}

void add_card(const Card& card, int cells_x, int cells_y, std::vector<TriangleInput>& out) {
    // Vertices once, so the triangles sharing one use the same floats: a watertight mesh.
    const int nx = cells_x + 1, ny = cells_y + 1;
    std::vector<Vec3> vertices(std::size_t(nx) * std::size_t(ny));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double u = double(i) / cells_x, v = double(j) / cells_y;
            double px, py;
            card.to_table(u, v, px, py);
            vertices[std::size_t(j) * nx + i] = {float(px), float(py),
                                                 float(card.lift + card_height(u, v))};
        }
    auto at = [&](int i, int j) { return vertices[std::size_t(j) * nx + i]; };
    for (int j = 0; j < cells_y; ++j)
        for (int i = 0; i < cells_x; ++i) {
            // Counter-clockwise seen from above, so (v1 - v0) x (v2 - v0) points up.
            out.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
            out.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
}

} // namespace

CardPile card_pile(int cells_x, int cells_y) {
    if (cells_x < 1 || cells_y < 1)
        throw Error("card_pile: cells per side must be at least 1, got " + std::to_string(cells_x) +
                    " x " + std::to_string(cells_y));
    CardPile pile;
    auto& triangles = pile.input.triangles;
    triangles.reserve(std::size_t(kCardCount) * 2 * cells_x * cells_y + 2);
    for (const Card& card : rest_cards()) add_card(card, cells_x, cells_y, triangles);
    for (const TriangleInput& t : triangles)
        pile.card_bounds.extend(t.v0).extend(t.v1).extend(t.v2);

    const Vec3 c = pile.card_bounds.centroid();
    const float s = float(kTableHalfSize);
    const Vec3 t00{c.x - s, c.y - s, 0}, t10{c.x + s, c.y - s, 0};
    const Vec3 t01{c.x - s, c.y + s, 0}, t11{c.x + s, c.y + s, 0};
    triangles.push_back({t00, t10, t01});
    triangles.push_back({t10, t11, t01});

    // 45 degrees down, from the front and 20 degrees to the right, at a distance that frames the
    // pile (about 13 cm across) with a margin in Inventor's default 45-degree field of view.
    const double elevation = std::numbers::pi / 4, azimuth = 20.0 * std::numbers::pi / 180.0;
    const double distance = 19.0;
    const Vec3 eye{float(c.x + distance * std::cos(elevation) * std::sin(azimuth)),
                   float(c.y - distance * std::cos(elevation) * std::cos(azimuth)),
                   float(c.z + distance * std::sin(elevation))};
    pile.camera = Camera::look_at(eye, c, {0, 0, 1}, 0.785398f);
    // Up and to the left of the camera, about 40 degrees high: every card shades the ones below.
    pile.light = c + Vec3{-14.0f, -10.0f, 16.0f};
    return pile;
}

const CardPile& cached_card_pile(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<CardPile>, std::less<>> piles;
    const std::lock_guard lock(mutex);
    if (auto it = piles.find(name); it != piles.end()) return *it->second;
    for (const CardPileScene& s : kCardPileScenes)
        if (s.name == name) {
            auto pile = std::make_unique<CardPile>(card_pile(s.cells_x, s.cells_y));
            return *piles.emplace(std::string(name), std::move(pile)).first->second;
        }
    std::string known;
    for (const CardPileScene& s : kCardPileScenes)
        known += (known.empty() ? "" : ", ") + std::string(s.name);
    throw Error("unknown card pile scene '" + std::string(name) + "' (known: " + known + ")");
}

} // namespace pips::bench
