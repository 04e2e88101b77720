#include "scene/card_art.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/image/srgb.h"
#include "core/render/sample_hash.h"

namespace pips::scene {

namespace {

// ---- colours and painting -----------------------------------------------------------------

struct Rgb {
    float r, g, b;
};

/// A colour given as 8-bit sRGB, as a designer would pick it, in linear RGB.
Rgb srgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return {srgb8_to_linear(r), srgb8_to_linear(g), srgb8_to_linear(b)};
}

Rgb mix(Rgb a, Rgb b, float t) {
    return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

Rgb scale(Rgb a, float k) {
    return {a.r * k, a.g * k, a.b * k};
}

const Rgb kStock = srgb(250, 247, 238);    // white card stock, a little warm
const Rgb kRed = srgb(196, 18, 36);        // hearts and diamonds
const Rgb kBlack = srgb(22, 22, 26);       // spades and clubs
const Rgb kCourtBlue = srgb(28, 52, 132);  // the frame and linework of the court cards
const Rgb kCourtGold = srgb(232, 178, 44); // crowns and bands
const Rgb kCourtCream = srgb(252, 238, 200);
const Rgb kBackRed = srgb(170, 22, 38);

void fill(Image& img, Rgb c) {
    for (std::size_t p = 0; p < img.pixel_count(); ++p) {
        img.rgb[3 * p] = c.r, img.rgb[3 * p + 1] = c.g, img.rgb[3 * p + 2] = c.b;
    }
}

void blend(Image& img, int x, int y, Rgb c, float a) {
    if (a <= 0.0f || x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    float* p = img.pixel(x, y);
    p[0] += (c.r - p[0]) * a, p[1] += (c.g - p[1]) * a, p[2] += (c.b - p[2]) * a;
}

/// Paints colour c through mask m, shifted by (dx, dy) pixels; `turned` paints it turned by
/// 180 degrees about the picture's centre instead (pixel (x, y) to (W-1-x, H-1-y)).
void paint(Image& img, const CoverageMask& m, Rgb c, bool turned = false, int dx = 0, int dy = 0) {
    for (int j = 0; j < m.height; ++j)
        for (int i = 0; i < m.width; ++i) {
            const int x = m.x0 + dx + i, y = m.y0 + dy + j;
            if (turned)
                blend(img, img.width - 1 - x, img.height - 1 - y, c, m.at(i, j));
            else
                blend(img, x, y, c, m.at(i, j));
        }
}

/// Fills the axis-aligned rectangle [x0, x1) x [y0, y1) (pixel units, fractional edges) with
/// its exact area coverage of each pixel.
void fill_rect(Image& img, float x0, float y0, float x1, float y1, Rgb c) {
    const int i0 = std::max(0, int(std::floor(x0))), i1 = std::min(img.width, int(std::ceil(x1)));
    const int j0 = std::max(0, int(std::floor(y0))), j1 = std::min(img.height, int(std::ceil(y1)));
    for (int j = j0; j < j1; ++j) {
        const float cy = std::min(y1, float(j + 1)) - std::max(y0, float(j));
        for (int i = i0; i < i1; ++i) {
            const float cx = std::min(x1, float(i + 1)) - std::max(x0, float(i));
            blend(img, i, j, c, std::clamp(cx * cy, 0.0f, 1.0f));
        }
    }
}

/// A rectangle's outline `width` pixels wide, inside its edges.
void stroke_rect(Image& img, float x0, float y0, float x1, float y1, float width, Rgb c) {
    fill_rect(img, x0, y0, x1, y0 + width, c);
    fill_rect(img, x0, y1 - width, x1, y1, c);
    fill_rect(img, x0, y0 + width, x0 + width, y1 - width, c);
    fill_rect(img, x1 - width, y0 + width, x1, y1 - width, c);
}

// ---- the card's millimetre layout -----------------------------------------------------------

constexpr float kCardW = 63.0f, kCardH = 88.0f; // mm

/// Millimetres of the 63 x 88 mm card to pixels of the texture; shapes scale by the smaller
/// of the two axis scales so they stay round.
struct Layout {
    int width, height;
    float sx, sy, s;

    explicit Layout(CardArtSize size)
        : width(size.width), height(size.height), sx(float(size.width) / kCardW),
          sy(float(size.height) / kCardH), s(std::min(sx, sy)) {}

    float x(float mm) const { return mm * sx; }
    float y(float mm) const { return mm * sy; }
};

void check_size(CardArtSize size) {
    if (size.width < 63 || size.height < 88 || size.width > 16384 || size.height > 16384)
        throw Error("card texture size " + std::to_string(size.width) + "x" +
                    std::to_string(size.height) +
                    " is outside 63x88 .. 16384x16384 pixels (one pixel per millimetre at least)");
}

/// Paints a vector shape centred at (x, y) mm, `half` mm from its centre to its box's side,
/// upright or (turned) at the half-turned position, itself turned.
template <class Inside>
void paint_shape(Image& img, const Layout& l, const Inside& inside, float x, float y, float half,
                 Rgb c, bool turned, float extent = 1.0f) {
    float cx = snap_to_eighth(l.x(x)), cy = snap_to_eighth(l.y(y));
    if (turned) cx = float(l.width) - cx, cy = float(l.height) - cy;
    paint(img, rasterise_shape(inside, cx, cy, half * l.s, turned, extent), c);
}

void paint_suit(Image& img, const Layout& l, Suit s, float x, float y, float half, Rgb c,
                bool turned) {
    paint_shape(
        img, l, [s](float fx, float fy) { return suit_contains(s, fx, fy); }, x, y, half, c,
        turned);
}

/// Paints text whose ink is centred on x mm with its top at y mm (upright or half-turned).
void paint_text(Image& img, const Layout& l, CoverageMask m, float x, float top, Rgb c,
                bool turned) {
    m.x0 = int(std::lround(l.x(x) - float(m.width) * 0.5f));
    m.y0 = int(std::lround(l.y(top)));
    paint(img, m, c, turned);
}

const char* rank_label(int rank) {
    static const std::array<const char*, 13> labels = {"A", "2", "3",  "4", "5", "6", "7",
                                                       "8", "9", "10", "J", "Q", "K"};
    return labels[std::size_t(rank - 1)];
}

void check_card(CardId c) {
    if (c.rank < 1 || c.rank > 13)
        throw Error("card rank " + std::to_string(c.rank) + " is outside 1 (ace) .. 13 (king)");
    if (std::uint8_t(c.suit) > 3) throw Error("unknown card suit");
}

// ---- the face -------------------------------------------------------------------------------

/// Rank and suit in the top-left corner, and half-turned in the bottom-right one.
void paint_indices(Image& img, const Layout& l, const Font& font, CardId c, Rgb ink) {
    constexpr float kX = 5.6f, kTop = 3.6f, kCap = 6.0f, kSuitY = 13.8f, kSuitHalf = 2.5f;
    const bool ten = c.rank == 10;
    const float squeeze = ten ? 0.64f : 1.0f;
    CoverageMask label = font.text(rank_label(c.rank), kCap * l.sy, squeeze);
    // A J's descender or a Q's tail must not reach the suit below: such a letter is set smaller.
    const float room = 1.2f * kCap * l.sy;
    if (float(label.height) > room)
        label = font.text(rank_label(c.rank), kCap * l.sy * room / float(label.height), squeeze);
    for (bool turned : {false, true}) {
        paint_text(img, l, label, kX, kTop, ink, turned);
        paint_suit(img, l, c.suit, kX, kSuitY, kSuitHalf, ink, turned);
    }
}

/// The standard pip positions of ranks 1 to 10 as fractions of the card's width and height;
/// pips below the middle are printed upside down.
struct Pip {
    float u, v;
};

std::vector<Pip> pip_layout(int rank) {
    constexpr float L = 0.30f, C = 0.5f, R = 0.70f;
    constexpr float top = 0.2f, bottom = 0.8f, mid = 0.5f;
    // Rows of the 9 and 10, four evenly spaced between top and bottom.
    constexpr float q1 = 0.4f, q2 = 0.6f;
    switch (rank) {
    case 1:
        return {{C, mid}};
    case 2:
        return {{C, top}, {C, bottom}};
    case 3:
        return {{C, top}, {C, mid}, {C, bottom}};
    case 4:
        return {{L, top}, {R, top}, {L, bottom}, {R, bottom}};
    case 5:
        return {{L, top}, {R, top}, {C, mid}, {L, bottom}, {R, bottom}};
    case 6:
        return {{L, top}, {R, top}, {L, mid}, {R, mid}, {L, bottom}, {R, bottom}};
    case 7:
        return {{L, top}, {R, top}, {C, 0.35f}, {L, mid}, {R, mid}, {L, bottom}, {R, bottom}};
    case 8:
        return {{L, top}, {R, top},   {C, 0.35f},  {L, mid},
                {R, mid}, {C, 0.65f}, {L, bottom}, {R, bottom}};
    case 9:
        return {{L, top}, {R, top}, {L, q1},     {R, q1},    {C, mid},
                {L, q2},  {R, q2},  {L, bottom}, {R, bottom}};
    default:
        return {{L, top}, {R, top}, {C, 0.3f}, {L, q1},     {R, q1},
                {L, q2},  {R, q2},  {C, 0.7f}, {L, bottom}, {R, bottom}};
    }
}

void paint_pips(Image& img, const Layout& l, CardId c, Rgb ink) {
    const float half = c.rank == 1 ? (c.suit == Suit::spades ? 16.0f : 12.0f) : 5.0f;
    for (const Pip& p : pip_layout(c.rank)) {
        // A pip's place is a fraction of the card; turned pips are drawn at the mirrored
        // place, so the layout is exactly symmetric where the standard layout is.
        const bool turned = p.v > 0.5f;
        const float u = turned ? 1.0f - p.u : p.u, v = turned ? 1.0f - p.v : p.v;
        paint_suit(img, l, c.suit, u * kCardW, v * kCardH, half, ink, turned);
    }
}

// -- court cards: a framed panel, the same picture above and (half-turned) below a diagonal.

bool in_triangle(float x, float y, float ax, float ay, float bx, float by, float cx, float cy) {
    const float d1 = (x - bx) * (ay - by) - (ax - bx) * (y - by);
    const float d2 = (x - cx) * (by - cy) - (bx - cx) * (y - cy);
    const float d3 = (x - ax) * (cy - ay) - (cx - ax) * (y - ay);
    const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
    return !(neg && pos);
}

/// The headgear above the letter, in a frame of half-width 1 (y up, band along y in [-0.3, 0]):
/// a king's crown of five points, a queen's of three points with pearls, a jack's cap with a
/// feather.
bool headgear(int rank, float x, float y) {
    const float ax = std::fabs(x);
    if (rank == 13) {
        if (ax <= 1.0f && y >= -0.3f && y <= 0.0f) return true;
        for (float px : {0.0f, 0.45f, 0.9f})
            if (in_triangle(ax, y, px - 0.22f, -0.01f, px + 0.22f, -0.01f, px, 0.75f - 0.2f * px))
                return true;
        return false;
    }
    if (rank == 12) {
        if (ax <= 0.85f && y >= -0.3f && y <= 0.0f) return true;
        for (float px : {0.0f, 0.6f}) {
            const float tip = 0.62f - 0.15f * px;
            if (in_triangle(ax, y, px - 0.3f, -0.01f, px + 0.3f, -0.01f, px, tip)) return true;
            const float dx = ax - px, dy = y - tip - 0.09f;
            if (dx * dx + dy * dy <= 0.11f * 0.11f) return true;
        }
        return false;
    }
    // Jack: a round cap and a feather leaning right.
    if (y >= -0.3f && y <= 0.45f) {
        const float dy = y + 0.3f;
        if (x * x / (0.8f * 0.8f) + dy * dy / (0.75f * 0.75f) <= 1.0f) return true;
    }
    const float fx = x - 0.55f - 0.5f * (y - 0.2f), fy = y - 0.55f;
    return fx * fx / (0.12f * 0.12f) + fy * fy / (0.45f * 0.45f) <= 1.0f && y >= 0.2f;
}

void paint_court(Image& img, const Layout& l, const Font& font, CardId c, Rgb ink) {
    constexpr float kX0 = 11.0f, kX1 = kCardW - 11.0f, kY0 = 9.5f, kY1 = kCardH - 9.5f;
    constexpr float kCx = kCardW / 2, kCy = kCardH / 2;
    fill_rect(img, l.x(kX0), l.y(kY0), l.x(kX1), l.y(kY1), kCourtCream);

    // The diagonal that parts the two halves, through the centre so a half turn keeps it.
    constexpr float kRise = 5.0f; // mm from the centre line at the panel's sides
    const float slope = -kRise / (kCx - kX0);
    paint_shape(
        img, l,
        [&](float x, float y) {
            // The shape frame is in mm about the centre (half = 1 mm), y up.
            if (std::fabs(x) > kCx - kX0) return false;
            return std::fabs(y + slope * x) <= 0.35f; // a band 0.7 mm wide
        },
        kCx, kCy, 1.0f, kCourtBlue, false, kCardW / 2);

    // The letter sits below the headgear and ends above the sash, descender and all.
    constexpr float kLetterTop = 21.0f, kLetterRoom = 15.5f, kLetterCap = 15.0f;
    CoverageMask letter = font.text(rank_label(c.rank), kLetterCap * l.sy);
    if (float(letter.height) > kLetterRoom * l.sy) // a tail or descender: set it smaller
        letter = font.text(rank_label(c.rank),
                           kLetterCap * l.sy * kLetterRoom * l.sy / float(letter.height));
    constexpr float hat_x = kCx - 3.5f, hat_y = kLetterTop - 2.6f, hat_half = 7.0f;
    auto hat = [&](float x, float y) { return headgear(c.rank, x, y); };
    auto hat_inner = [&](float x, float y) {
        // The headgear shrunk by a thin rim (eroded in eight directions), for its outline.
        constexpr float e = 0.075f, d = e * 0.7071f;
        return hat(x, y) && hat(x + e, y) && hat(x - e, y) && hat(x, y + e) && hat(x, y - e) &&
               hat(x + d, y + d) && hat(x - d, y + d) && hat(x + d, y - d) && hat(x - d, y - d);
    };
    // A sash parallel to the diagonal, above it, with beads in the suit's colour.
    auto sash = [&](float x, float y) {
        if (std::fabs(x) > kCx - kX0) return false;
        const float off = y + slope * x - 3.2f; // mm above the diagonal
        return std::fabs(off) <= 1.1f;
    };
    for (bool turned : {false, true}) {
        paint_shape(img, l, hat, hat_x, hat_y, hat_half, kCourtBlue, turned, 1.3f);
        paint_shape(img, l, hat_inner, hat_x, hat_y, hat_half, kCourtGold, turned, 1.3f);
        if (c.rank != 11) // jewels on the crown's band
            for (float jx : {-0.5f, 0.0f, 0.5f})
                paint_shape(
                    img, l, [](float bx, float by) { return bx * bx + by * by <= 1.0f; },
                    hat_x + jx * hat_half, hat_y + 0.15f * hat_half, 0.55f,
                    jx == 0.0f ? ink : kCourtBlue, turned);
        paint_text(img, l, letter, hat_x, kLetterTop, ink, turned);
        paint_suit(img, l, c.suit, kX1 - 7.0f, kY0 + 7.5f, 4.2f, ink, turned);
        paint_shape(img, l, sash, kCx, kCy, 1.0f, kCourtGold, turned, kCardW / 2);
        for (int k = 0; k < 6; ++k) {
            const float x = kX0 + 5.0f + float(k) * (kX1 - kX0 - 10.0f) / 5.0f;
            const float y = kCy + slope * (x - kCx) - 3.2f;
            paint_shape(
                img, l, [](float bx, float by) { return bx * bx + by * by <= 1.0f; }, x, y, 0.7f,
                k % 2 ? ink : kCourtBlue, turned);
        }
    }
    // Frame: a blue outer line, a thin inner line in the suit's colour.
    stroke_rect(img, l.x(kX0), l.y(kY0), l.x(kX1), l.y(kY1), 0.6f * l.s, kCourtBlue);
    stroke_rect(img, l.x(kX0 + 1.2f), l.y(kY0 + 1.2f), l.x(kX1 - 1.2f), l.y(kY1 - 1.2f), 0.3f * l.s,
                ink);
}

// ---- noise ------------------------------------------------------------------------------------

/// A hash-seeded uniform in [0, 1) of integer lattice point (x, y), layer and seed.
float lattice(int x, int y, int layer, std::uint32_t seed) {
    return hash_uniform(std::uint64_t(std::uint32_t(x)), std::uint64_t(std::uint32_t(y)),
                        std::uint64_t(layer), seed);
}

float fade(float t) {
    return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); // C2-smooth (Perlin 2002)
}

/// Value noise in [0, 1) over the unit square [0, 1)^2 with px x py lattice cells, periodic
/// (the square tiles).
float tile_noise(float u, float v, int px, int py, int layer, std::uint32_t seed) {
    const float gx = u * float(px), gy = v * float(py);
    const float fx0 = std::floor(gx), fy0 = std::floor(gy);
    const float tx = fade(gx - fx0), ty = fade(gy - fy0);
    auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
    const int x0 = wrap(int(fx0), px), x1 = wrap(int(fx0) + 1, px);
    const int y0 = wrap(int(fy0), py), y1 = wrap(int(fy0) + 1, py);
    const float a = lattice(x0, y0, layer, seed), b = lattice(x1, y0, layer, seed);
    const float c = lattice(x0, y1, layer, seed), d = lattice(x1, y1, layer, seed);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Sum of `octaves` layers of tile_noise, each twice as fine and half as strong, in [0, 1).
float tile_fbm(float u, float v, int px, int py, int octaves, int layer, std::uint32_t seed) {
    float sum = 0, weight = 0, amp = 1;
    for (int o = 0; o < octaves; ++o) {
        sum += amp * tile_noise(u, v, px << o, py << o, layer + o, seed);
        weight += amp;
        amp *= 0.5f;
    }
    return sum / weight;
}

void set(Image& img, int x, int y, Rgb c) {
    float* p = img.pixel(x, y);
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
}

void check_square(int size) {
    if (size < 16 || size > 16384)
        throw Error("table texture size " + std::to_string(size) + " is outside 16 .. 16384");
}

} // namespace

std::string card_code(CardId c) {
    check_card(c);
    static const char suits[] = {'S', 'H', 'D', 'C'};
    return std::string(rank_label(c.rank)) + suits[int(c.suit)];
}

Image card_face(CardId c, CardArtSize size) {
    check_card(c);
    check_size(size);
    return card_face(c, card_font(), size);
}

Image card_face(CardId c, const Font& font, CardArtSize size) {
    check_card(c);
    check_size(size);
    const Layout l(size);
    Image img(size.width, size.height);
    fill(img, kStock);
    const Rgb ink = is_red(c.suit) ? kRed : kBlack;
    if (c.rank <= 10)
        paint_pips(img, l, c, ink);
    else
        paint_court(img, l, font, c, ink);
    paint_indices(img, l, font, c, ink);
    return img;
}

Image card_back(CardArtSize size) {
    check_size(size);
    const Layout l(size);
    Image img(size.width, size.height);
    constexpr float kBorder = 4.0f, kCorner = 3.0f; // white border, rounded field corners
    constexpr float kFrame = 1.4f, kFrameW = 0.55f; // white line inside the field's edge
    constexpr float kCellX = 3.15f, kCellY = 4.4f;  // the lattice's diamonds, mm
    constexpr float kLine = 0.075f, kDot = 0.14f;   // in lattice units
    const float hx = kCardW / 2 - kBorder, hy = kCardH / 2 - kBorder;
    constexpr int n = 4; // 4 x 4 samples per pixel, at dyadic offsets
    for (int j = 0; j < size.height; ++j)
        for (int i = 0; i < size.width; ++i) {
            float white = 0;
            for (int sj = 0; sj < n; ++sj)
                for (int si = 0; si < n; ++si) {
                    // mm from the centre, y down; symmetric under a half turn.
                    // Pixels from the centre first: exact, so a half turn only flips signs.
                    const float x =
                        (float(i) + (float(si) + 0.5f) / n - 0.5f * float(size.width)) / l.sx;
                    const float y =
                        (float(j) + (float(sj) + 0.5f) / n - 0.5f * float(size.height)) / l.sy;
                    // Distance outside the rounded field (negative inside).
                    const float qx = std::fabs(x) - (hx - kCorner),
                                qy = std::fabs(y) - (hy - kCorner);
                    const float out = std::hypot(std::max(qx, 0.0f), std::max(qy, 0.0f)) +
                                      std::min(std::max(qx, qy), 0.0f) - kCorner;
                    bool w;
                    if (out > 0) {
                        w = true; // the border
                    } else if (out > -(kFrame + kFrameW) && out <= -kFrame) {
                        w = true; // the frame line
                    } else if (out > -kFrame - kFrameW - 0.9f) {
                        w = false; // a plain red strip inside the frame
                    } else {
                        const float a = x / kCellX + y / kCellY, b = x / kCellX - y / kCellY;
                        const float fa = a - std::floor(a), fb = b - std::floor(b);
                        const float da = std::fabs(fa - 0.5f), db = std::fabs(fb - 0.5f);
                        // Lines where a or b is a whole number: da or db near 0.5.
                        const bool line = da > 0.5f - kLine || db > 0.5f - kLine;
                        // A small diamond in each cell's middle.
                        const bool dot = da + db < kDot;
                        w = line || dot;
                    }
                    white += w ? 1.0f : 0.0f;
                }
            set(img, i, j, mix(kBackRed, kStock, white / float(n * n)));
        }
    return img;
}

Image machine_marks(CardArtSize size, std::uint32_t seed) {
    check_size(size);
    const Layout l(size);
    Image img(size.width, size.height);
    // A hexagonal grid of dimples (pixels): pitch along rows, rows sqrt(3)/2 pitch apart.
    const float pitch = 0.55f * l.s, row = pitch * 0.8660254f;
    const float radius = 0.45f * pitch, jitter = 0.08f * pitch;
    for (int j = 0; j < size.height; ++j)
        for (int i = 0; i < size.width; ++i) {
            const float x = float(i) + 0.5f, y = float(j) + 0.5f;
            const int r0 = int(std::floor(y / row));
            float dimple = 0;
            for (int r = r0 - 1; r <= r0 + 1; ++r) {
                const float shift = (r & 1) ? 0.5f * pitch : 0.0f;
                const int c0 = int(std::floor((x - shift) / pitch));
                for (int c = c0 - 1; c <= c0 + 1; ++c) {
                    const float jx = (lattice(c, r, 0, seed) - 0.5f) * 2.0f * jitter;
                    const float jy = (lattice(c, r, 1, seed) - 0.5f) * 2.0f * jitter;
                    const float depth = 0.8f + 0.2f * lattice(c, r, 2, seed);
                    const float dx = x - (float(c) * pitch + shift + jx);
                    const float dy = y - (float(r) * row + jy);
                    const float t = (dx * dx + dy * dy) / (radius * radius);
                    if (t < 1.0f) dimple = std::max(dimple, depth * (1.0f - t) * (1.0f - t));
                }
            }
            // A faint unevenness of the paper, a few millimetres across.
            const float u = x / float(size.width), v = y / float(size.height);
            const float paper = tile_fbm(u, v, 12, 16, 2, 3, seed);
            const float h = 0.92f - 0.7f * dimple - 0.1f * paper;
            const float hc = std::clamp(h, 0.0f, 1.0f);
            set(img, i, j, {hc, hc, hc});
        }
    return img;
}

Image felt_texture(int size, std::uint32_t seed) {
    check_square(size);
    Image img(size, size);
    const Rgb base = srgb(26, 98, 54);
    // Lattice periods scale with the size so a texel stays about the same on the table.
    const int coarse = std::max(2, size / 128), fine = std::max(4, size / 4);
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            const float u = (float(i) + 0.5f) / float(size), v = (float(j) + 0.5f) / float(size);
            const float mottle = tile_fbm(u, v, coarse, coarse, 4, 10, seed);
            const float fibre = tile_fbm(u, v, fine, fine, 2, 20, seed);
            const float speck = lattice(i, j, 30, seed); // per texel: wraps trivially
            const float k =
                1.0f + 0.35f * (mottle - 0.5f) + 0.3f * (fibre - 0.5f) + 0.14f * (speck - 0.5f);
            set(img, i, j, scale(base, k));
        }
    return img;
}

Image wood_texture(int size, std::uint32_t seed) {
    check_square(size);
    Image img(size, size);
    const Rgb light = srgb(196, 140, 86), dark = srgb(122, 74, 38);
    constexpr int kPlanks = 4;
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            const float u = (float(i) + 0.5f) / float(size), v = (float(j) + 0.5f) / float(size);
            const int plank = std::min(kPlanks - 1, int(v * kPlanks));
            const float pv = v * kPlanks - float(plank); // across the plank, [0, 1)
            const auto pseed = std::uint32_t(seed * 7919u + std::uint32_t(plank));
            // Growth rings: stripes along the plank, warped by slow noise.
            const float warp = tile_fbm(u, v, 3, 6, 3, 40, pseed);
            const float count = 5.0f + 3.0f * lattice(plank, 2, 41, seed); // rings across it
            const float rings = count * pv + 1.4f * warp + lattice(plank, 0, 41, seed) * 10.0f;
            // Late wood: a narrow dark band in each ring, soft on both sides.
            const float wave = 0.5f - 0.5f * std::cos(6.2831853f * rings);
            const float late = wave * wave * wave;
            // Grain: fine streaks, long along the plank and narrow across it.
            const float grain = tile_fbm(u, v, 6, 192, 2, 50, pseed);
            const float tint = 0.9f + 0.2f * lattice(plank, 1, 42, seed);
            Rgb c = mix(light, dark,
                        std::clamp(0.7f * late + 0.9f * (grain - 0.5f) + 0.15f, 0.0f, 1.0f));
            c = scale(c, tint);
            // The seam between planks (also at the top and bottom edges: the texture tiles).
            const float seam = std::min(pv, 1.0f - pv) * float(size) / kPlanks; // pixels
            if (seam < 1.5f) c = scale(c, 0.45f + 0.55f * seam / 1.5f);
            set(img, i, j, c);
        }
    return img;
}

} // namespace pips::scene
