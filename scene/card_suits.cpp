#include "scene/card_suits.h"

#include <algorithm>

namespace pips::scene {

namespace {

constexpr float kPi = 3.14159265358979f;

bool in_circle(float x, float y, float cx, float cy, float r) {
    const float dx = x - cx, dy = y - cy;
    return dx * dx + dy * dy <= r * r;
}

/// The heart: two lobes (circles) on top, and below them a point whose sides run from the tip
/// to the lobes' outer tangent points, bowed slightly outward as printed hearts are.
struct HeartShape {
    static constexpr float kLobeX = 0.5f, kLobeY = 0.45f, kLobeR = 0.5f, kTipY = -0.95f;
    float tangent_x = 0, tangent_y = 0; ///< where the right side leaves the right lobe

    HeartShape() {
        // Tangent from the tip T to the lobe of centre C: the touching point is at angle
        // asin(r / |C - T|) off the line T -> C, at distance sqrt(|C - T|^2 - r^2) from T.
        const float dx = kLobeX, dy = kLobeY - kTipY;
        const float d = std::sqrt(dx * dx + dy * dy);
        const float len = std::sqrt(d * d - kLobeR * kLobeR);
        const float turn = std::asin(kLobeR / d);
        const float ux = dx / d, uy = dy / d;
        // Turn clockwise (away from the axis) by `turn`.
        const float c = std::cos(turn), s = std::sin(turn);
        tangent_x = len * (ux * c + uy * s);
        tangent_y = kTipY + len * (-ux * s + uy * c);
    }

    bool contains(float x, float y) const {
        const float ax = std::fabs(x);
        if (in_circle(ax, y, kLobeX, kLobeY, kLobeR)) return true;
        if (y < kTipY || y > kLobeY) return false;
        if (y >= tangent_y) return ax <= kLobeX;
        const float t = (y - kTipY) / (tangent_y - kTipY);
        const float bow = 1.0f + 0.07f * std::sin(kPi * t);
        return ax <= tangent_x * t * bow;
    }
};

const HeartShape& heart() {
    static const HeartShape h;
    return h;
}

/// The flared stem of spades and clubs: from a narrow neck at `top` to a wide foot at the bottom
/// of the frame, its sides curving inward; neck is its half-width at the top.
bool in_stem(float x, float y, float top, float neck) {
    constexpr float kBottom = -0.95f, kFoot = 0.36f;
    if (y > top || y < kBottom) return false;
    const float t = (top - y) / (top - kBottom);
    return std::fabs(x) <= neck + (kFoot - neck) * t * t;
}

bool spade(float x, float y) {
    // An upside-down heart, scaled by 0.8 and lifted, on a stem.
    constexpr float kScale = 0.82f, kLift = 0.17f;
    if (heart().contains(x / kScale, -(y - kLift) / kScale)) return true;
    return in_stem(x, y, -0.1f, 0.07f);
}

bool club(float x, float y) {
    constexpr float r = 0.37f;
    if (in_circle(x, y, 0.0f, 0.5f, r)) return true;
    if (in_circle(x, y, -0.46f, -0.1f, r)) return true;
    if (in_circle(x, y, 0.46f, -0.1f, r)) return true;
    if (in_circle(x, y, 0.0f, 0.05f, 0.24f)) return true; // fills the gap between the three
    return in_stem(x, y, 0.0f, 0.11f);
}

bool diamond(float x, float y) {
    // A rhombus |x|/a + |y|/b <= 1 whose sides are pulled in a little by the u v term.
    const float u = std::fabs(x) / 0.76f, v = std::fabs(y) / 0.98f;
    return u + v + 0.3f * u * v <= 1.0f;
}

} // namespace

bool suit_contains(Suit s, float x, float y) {
    switch (s) {
    case Suit::spades:
        return spade(x, y);
    case Suit::hearts:
        return heart().contains(x, y);
    case Suit::diamonds:
        return diamond(x, y);
    case Suit::clubs:
        return club(x, y);
    }
    return false;
}

CoverageMask rasterise_suit(Suit s, float cx, float cy, float half_size, bool rotated) {
    switch (s) {
    case Suit::spades:
        return rasterise_shape(spade, cx, cy, half_size, rotated);
    case Suit::hearts: {
        const HeartShape& h = heart();
        return rasterise_shape([&h](float x, float y) { return h.contains(x, y); }, cx, cy,
                               half_size, rotated);
    }
    case Suit::diamonds:
        return rasterise_shape(diamond, cx, cy, half_size, rotated);
    case Suit::clubs:
        return rasterise_shape(club, cx, cy, half_size, rotated);
    }
    return {};
}

} // namespace pips::scene
