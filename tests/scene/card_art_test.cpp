// scene/card_art.h, card_suits.h, card_font.h: the generated card and table textures.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/error.h"
#include "core/image/image_io.h"
#include "scene/card_art.h"
#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::scene;

namespace {

// 3 pixels per millimetre: small enough to be quick, large enough to keep pips apart.
constexpr CardArtSize kSmall{189, 264};

bool is_red_ink(const float* p) {
    return p[0] > 0.25f && p[1] < 0.05f && p[2] < 0.08f;
}
bool is_dark_ink(const float* p) {
    return p[0] < 0.05f && p[1] < 0.05f && p[2] < 0.05f;
}
/// Anything printed, even a thin anti-aliased stroke: not near the white stock.
bool is_any_ink(const float* p) {
    return p[1] < 0.5f;
}

struct Blob {
    int area = 0;
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

/// The 4-connected blobs of pixels in [x0, x1) x [y0, y1) for which ink(pixel) holds.
template <class Ink>
std::vector<Blob> blobs(const Image& img, int x0, int y0, int x1, int y1, const Ink& ink) {
    const int w = x1 - x0, h = y1 - y0;
    std::vector<char> seen(std::size_t(w * h), 0);
    std::vector<Blob> out;
    std::vector<std::pair<int, int>> stack;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            if (seen[std::size_t(j * w + i)] || !ink(img.pixel(x0 + i, y0 + j))) continue;
            Blob b;
            stack.push_back({i, j});
            seen[std::size_t(j * w + i)] = 1;
            while (!stack.empty()) {
                const auto [ci, cj] = stack.back();
                stack.pop_back();
                ++b.area;
                b.x0 = std::min(b.x0, x0 + ci), b.x1 = std::max(b.x1, x0 + ci);
                b.y0 = std::min(b.y0, y0 + cj), b.y1 = std::max(b.y1, y0 + cj);
                const int ni[4] = {ci - 1, ci + 1, ci, ci}, nj[4] = {cj, cj, cj - 1, cj + 1};
                for (int k = 0; k < 4; ++k) {
                    if (ni[k] < 0 || nj[k] < 0 || ni[k] >= w || nj[k] >= h) continue;
                    char& s = seen[std::size_t(nj[k] * w + ni[k])];
                    if (s || !ink(img.pixel(x0 + ni[k], y0 + nj[k]))) continue;
                    s = 1;
                    stack.push_back({ni[k], nj[k]});
                }
            }
            out.push_back(b);
        }
    return out;
}

/// Blobs of ink of the card's colour at least min_area pixels large.
std::vector<Blob> ink_blobs(const Image& img, Suit s, int x0, int y0, int x1, int y1,
                            int min_area) {
    std::vector<Blob> all = is_red(s) ? blobs(img, x0, y0, x1, y1, is_red_ink)
                                      : blobs(img, x0, y0, x1, y1, is_dark_ink);
    std::vector<Blob> big;
    for (const Blob& b : all)
        if (b.area >= min_area) big.push_back(b);
    return big;
}

/// Largest |difference| between pixel (x, y) and pixel (W-1-x, H-1-y) over a region.
float half_turn_difference(const Image& img, int x0, int y0, int x1, int y1) {
    float worst = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            for (int c = 0; c < 3; ++c)
                worst =
                    std::max(worst, std::fabs(img.pixel(x, y)[c] -
                                              img.pixel(img.width - 1 - x, img.height - 1 - y)[c]));
    return worst;
}

const Suit kSuits[] = {Suit::spades, Suit::hearts, Suit::diamonds, Suit::clubs};

} // namespace

TEST_CASE("card codes name rank and suit", "[card_art]") {
    CHECK(card_code({1, Suit::spades}) == "AS");
    CHECK(card_code({10, Suit::hearts}) == "10H");
    CHECK(card_code({12, Suit::clubs}) == "QC");
    CHECK(card_code({13, Suit::diamonds}) == "KD");
    CHECK(card_code({7, Suit::diamonds}) == "7D");
    CHECK_THROWS_AS(card_code({0, Suit::spades}), Error);
    CHECK_THROWS_AS(card_code({14, Suit::spades}), Error);
    CHECK_THROWS_AS(card_face({5, Suit::clubs}, CardArtSize{40, 50}), Error);
}

TEST_CASE("suit shapes are filled where expected and empty outside", "[card_art]") {
    for (Suit s : kSuits) {
        INFO(int(s));
        CHECK(suit_contains(s, 0.0f, 0.0f));                         // the middle
        if (s != Suit::hearts) CHECK(suit_contains(s, 0.0f, 0.85f)); // near the top
        CHECK_FALSE(suit_contains(s, 0.99f, 0.99f));
        CHECK_FALSE(suit_contains(s, -0.99f, -0.99f));
        CHECK_FALSE(suit_contains(s, 0.0f, 1.01f));
        CHECK_FALSE(suit_contains(s, 1.05f, 0.0f));
    }
    // A heart's notch between its lobes, a spade's point on top, the diamond's pulled-in sides.
    CHECK_FALSE(suit_contains(Suit::hearts, 0.0f, 0.9f));
    CHECK(suit_contains(Suit::hearts, 0.0f, -0.9f));
    CHECK_FALSE(suit_contains(Suit::spades, 0.3f, 0.9f));
    CHECK_FALSE(suit_contains(Suit::diamonds, 0.38f, 0.49f)); // on the straight rhombus' side
    CHECK(suit_contains(Suit::diamonds, 0.36f, 0.45f));
    // Coverage is fractional only along the edge: a big disc-free mask has full interior.
    const CoverageMask m = rasterise_suit(Suit::diamonds, 50.0f, 50.0f, 40.0f, false);
    CHECK(m.at(50 - m.x0, 50 - m.y0) == 1.0f);
    CHECK(m.at(0, 0) == 0.0f);
    int partial = 0;
    for (float a : m.alpha) partial += a > 0.0f && a < 1.0f;
    CHECK(partial > 100); // anti-aliased edges
}

TEST_CASE("pip cards show as many pips as their rank, in the card's colour", "[card_art]") {
    const int W = kSmall.width, H = kSmall.height;
    // The body: between the corner indices' columns (indices end 9 mm in, pips start 13 mm in).
    const int bx0 = W * 17 / 100, bx1 = W - bx0;
    for (Suit s : kSuits)
        for (int rank = 1; rank <= 10; ++rank) {
            const Image img = card_face({rank, s}, kSmall);
            INFO(card_code({rank, s}));
            const std::vector<Blob> pips = ink_blobs(img, s, bx0, 0, bx1, H, 40);
            CHECK(int(pips.size()) == rank);
            // Every ink blob of the whole card: the pips and the two indices' marks (rank,
            // whose "10" is two blobs, and suit).
            CHECK(int(blobs(img, 0, 0, W, H, is_any_ink).size()) == rank + (rank == 10 ? 6 : 4));
        }
    // The seven of hearts: seven red pips and nothing black.
    const Image seven = card_face({7, Suit::hearts}, kSmall);
    CHECK(blobs(seven, 0, 0, W, H, is_dark_ink).empty());
    // Its single middle pip sits in the upper half, at 35% of the height.
    const std::vector<Blob> pips = ink_blobs(seven, Suit::hearts, bx0, 0, bx1, H, 40);
    int centre_column = 0;
    for (const Blob& b : pips) {
        const float cx = 0.5f * float(b.x0 + b.x1 + 1) / float(W);
        if (std::fabs(cx - 0.5f) < 0.05f) {
            ++centre_column;
            CHECK(0.5f * float(b.y0 + b.y1 + 1) / float(H) == Approx(0.35f).margin(0.03f));
        }
    }
    CHECK(centre_column == 1);
}

TEST_CASE("the ace of spades has one big black pip in the middle", "[card_art]") {
    const Image ace = card_face({1, Suit::spades}, kSmall);
    const int W = ace.width, H = ace.height;
    const std::vector<Blob> body = ink_blobs(ace, Suit::spades, W / 6, 0, W - W / 6, H, 40);
    REQUIRE(body.size() == 1);
    CHECK(float(body[0].x1 - body[0].x0) > 0.4f * float(W));
    CHECK(0.5f * float(body[0].x0 + body[0].x1 + 1) == Approx(0.5f * float(W)).margin(1.0f));
    CHECK(0.5f * float(body[0].y0 + body[0].y1 + 1) ==
          Approx(0.5f * float(H)).margin(0.05f * float(H)));
    CHECK(is_dark_ink(ace.pixel(W / 2, H / 2)));
    // A pip of hearts is red where a pip of spades is black.
    const Image two_hearts = card_face({2, Suit::hearts}, kSmall);
    const Image two_spades = card_face({2, Suit::spades}, kSmall);
    const int px = W / 2, py = H / 5; // the top pip's centre
    CHECK(is_red_ink(two_hearts.pixel(px, py)));
    CHECK(two_hearts.pixel(px, py)[0] > 10.0f * two_hearts.pixel(px, py)[1]);
    CHECK(is_dark_ink(two_spades.pixel(px, py)));
}

TEST_CASE("corner indices are upright top left and half-turned bottom right", "[card_art]") {
    for (CardId c : {CardId{1, Suit::spades}, CardId{10, Suit::hearts}, CardId{7, Suit::diamonds},
                     CardId{12, Suit::clubs}, CardId{11, Suit::hearts}}) {
        INFO(card_code(c));
        const Image img = card_face(c, kSmall);
        const int rw = img.width * 16 / 100, rh = img.height * 20 / 100;
        // Bit for bit: the bottom-right corner is the top-left one turned by 180 degrees.
        CHECK(half_turn_difference(img, 0, 0, rw, rh) == 0.0f);
        // The index is there: rank ("10" is two blobs) above suit.
        const std::vector<Blob> index = blobs(img, 0, 0, rw, rh, is_any_ink);
        REQUIRE(index.size() == (c.rank == 10 ? 3u : 2u));
        for (std::size_t k = 0; k + 1 < index.size(); ++k) CHECK(index[k].y1 < index.back().y0);
        // And it is not symmetric itself (so the test above could fail): the top-left corner
        // differs from its mirror image top to bottom.
        float flip = 0;
        for (int y = 0; y < rh; ++y)
            for (int x = 0; x < rw; ++x)
                flip = std::max(flip, std::fabs(img.pixel(x, y)[1] - img.pixel(x, rh - 1 - y)[1]));
        CHECK(flip > 0.5f);
    }
}

TEST_CASE("court cards are framed pictures that read the same either way up", "[card_art]") {
    for (Suit s : kSuits)
        for (int rank = 11; rank <= 13; ++rank) {
            const Image img = card_face({rank, s}, kSmall);
            INFO(card_code({rank, s}));
            CHECK(half_turn_difference(img, 0, 0, img.width, img.height) < 1e-3f);
            // The panel's middle is not card stock, and the panel has colour besides the ink.
            int gold = 0;
            for (std::size_t p = 0; p < img.pixel_count(); ++p) {
                const float* q = &img.rgb[3 * p];
                gold += q[0] > 0.6f && q[1] > 0.3f && q[1] < 0.6f && q[2] < 0.1f;
            }
            CHECK(gold > 200);
        }
    // Different ranks of a suit differ (the letter and headgear).
    const Image jack = card_face({11, Suit::spades}, kSmall),
                king = card_face({13, Suit::spades}, kSmall);
    CHECK(jack.rgb != king.rgb);
}

TEST_CASE("faces and back have a white border of card stock", "[card_art]") {
    auto border_is_stock = [](const Image& img, int px) {
        const float* ref = img.pixel(0, 0);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                if (x >= px && y >= px && x < img.width - px && y < img.height - px) continue;
                const float* p = img.pixel(x, y);
                if (p[0] != ref[0] || p[1] != ref[1] || p[2] != ref[2]) return false;
            }
        // Warm white: bright, red a little above blue.
        return ref[0] > 0.85f && ref[1] > 0.85f && ref[2] > 0.75f && ref[0] > ref[2];
    };
    for (CardId c : {CardId{1, Suit::hearts}, CardId{10, Suit::spades}, CardId{13, Suit::diamonds}})
        CHECK(border_is_stock(card_face(c, kSmall), 6)); // 2 mm
    const Image back = card_back(kSmall);
    CHECK(border_is_stock(back, 9)); // 3 mm
    // Inside, the back is mostly red with a white lattice, and symmetric under a half turn.
    int red = 0, white = 0, total = 0;
    for (int y = back.height / 4; y < back.height * 3 / 4; ++y)
        for (int x = back.width / 4; x < back.width * 3 / 4; ++x, ++total) {
            const float* p = back.pixel(x, y);
            red += p[0] > 0.3f && p[1] < 0.05f;
            white += p[1] > 0.8f;
        }
    CHECK(red > total / 3);
    CHECK(white > total / 20);
    CHECK(half_turn_difference(back, 0, 0, back.width, back.height) < 1e-3f);
}

TEST_CASE("card textures are the same bits on every run", "[card_art]") {
    CHECK(card_face({9, Suit::clubs}, kSmall).rgb == card_face({9, Suit::clubs}, kSmall).rgb);
    CHECK(card_face({12, Suit::hearts}, kSmall).rgb == card_face({12, Suit::hearts}, kSmall).rgb);
    CHECK(card_back(kSmall).rgb == card_back(kSmall).rgb);
    CHECK(machine_marks(kSmall, 3).rgb == machine_marks(kSmall, 3).rgb);
    CHECK(felt_texture(64, 5).rgb == felt_texture(64, 5).rgb);
    CHECK(wood_texture(64, 5).rgb == wood_texture(64, 5).rgb);
    // The default size is 10 pixels per millimetre.
    const Image full = card_face({1, Suit::diamonds});
    CHECK(full.width == 630);
    CHECK(full.height == 880);
}

TEST_CASE("machine marks are a height field in [0, 1] with fine relief", "[card_art]") {
    const Image m = machine_marks(kSmall, 1);
    double sum = 0, sq = 0;
    bool grey = true, in_range = true;
    for (std::size_t p = 0; p < m.pixel_count(); ++p) {
        const float h = m.rgb[3 * p];
        grey = grey && m.rgb[3 * p + 1] == h && m.rgb[3 * p + 2] == h;
        in_range = in_range && h >= 0.0f && h <= 1.0f;
        sum += h, sq += double(h) * h;
    }
    CHECK(grey);
    CHECK(in_range);
    const double mean = sum / double(m.pixel_count());
    const double variance = sq / double(m.pixel_count()) - mean * mean;
    CHECK(variance > 0.005);
    // Fine: neighbouring pixels differ by much more than on a smooth field.
    double step = 0;
    for (int y = 0; y < m.height; ++y)
        for (int x = 1; x < m.width; ++x)
            step += std::fabs(m.pixel(x, y)[0] - m.pixel(x - 1, y)[0]);
    CHECK(step / double(m.height * (m.width - 1)) > 0.05);
    // Another seed, other marks.
    CHECK(machine_marks(kSmall, 2).rgb != m.rgb);
}

TEST_CASE("felt and wood tile and have their colours", "[card_art]") {
    for (int which = 0; which < 2; ++which) {
        const Image t = which == 0 ? felt_texture(128, 1) : wood_texture(128, 1);
        INFO((which == 0 ? "felt" : "wood"));
        REQUIRE(t.width == 128);
        REQUIRE(t.height == 128);
        // Across the wrap (last column to first, last row to first) the texture changes no more
        // than between neighbours inside it.
        auto column_step = [&](int a, int b) {
            double d = 0;
            for (int y = 0; y < t.height; ++y)
                for (int c = 0; c < 3; ++c) d += std::fabs(t.pixel(a, y)[c] - t.pixel(b, y)[c]);
            return d;
        };
        auto row_step = [&](int a, int b) {
            double d = 0;
            for (int x = 0; x < t.width; ++x)
                for (int c = 0; c < 3; ++c) d += std::fabs(t.pixel(x, a)[c] - t.pixel(x, b)[c]);
            return d;
        };
        double inside_cols = 0, inside_rows = 0;
        for (int k = 1; k < 128; ++k)
            inside_cols += column_step(k - 1, k), inside_rows += row_step(k - 1, k);
        CHECK(column_step(127, 0) < 2.0 * inside_cols / 127.0);
        if (which == 0) CHECK(row_step(127, 0) < 2.0 * inside_rows / 127.0);
        double r = 0, g = 0, b = 0;
        for (std::size_t p = 0; p < t.pixel_count(); ++p)
            r += t.rgb[3 * p], g += t.rgb[3 * p + 1], b += t.rgb[3 * p + 2];
        if (which == 0) {
            CHECK(g > 2.0 * r); // green baize
            CHECK(g > 1.5 * b);
        } else {
            CHECK(r > g); // brown
            CHECK(g > b);
        }
    }
    CHECK_THROWS_AS(felt_texture(4), Error);
}

TEST_CASE("a missing or broken font file is a clear error", "[card_art]") {
    const std::string missing = "/nonexistent/fonts/NoSuchFont.ttf";
    CHECK_THROWS_AS(Font(missing), Error);
    CHECK_THROWS_WITH(Font(missing),
                      Catch::Contains(missing) && Catch::Contains("fonts-dejavu-core"));
    const auto junk = test::scratch_dir("card_art") / "junk.ttf";
    std::ofstream(junk) << "this is not a font, just some words in a file";
    CHECK_THROWS_WITH(Font(junk.string()), Catch::Contains("not a TrueType font"));
    // The real one sets text: wider for "10" than for "A", with ink.
    const Font& font = card_font();
    const CoverageMask a = font.text("A", 30.0f), ten = font.text("10", 30.0f);
    CHECK(a.height == Approx(30).margin(2));
    CHECK(ten.width > a.width);
    float most = 0;
    for (float v : a.alpha) most = std::max(most, v);
    CHECK(most == 1.0f);
}

TEST_CASE("pips card-art writes every texture as PNG", "[card_art]") {
    const auto dir = test::scratch_dir("card_art") / "out";
    std::filesystem::remove_all(dir);
    const auto r = test::run_pips(test::scratch_dir("card_art"),
                                  "card-art out --width 126 --height 176 --table-size 32");
    INFO(r.err);
    REQUIRE(r.code == 0);
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        files += e.path().extension() == ".png";
    CHECK(files == 56);
    for (const char* name : {"AS", "10H", "QC", "KD", "back", "marks", "felt", "wood"}) {
        INFO(name);
        CHECK(std::filesystem::exists(dir / (std::string(name) + ".png")));
    }
    const Image ace = read_image((dir / "AS.png").string());
    CHECK(ace.width == 126);
    CHECK(ace.height == 176);
    // The bump map is stored so that reading it linear gives back the heights.
    const Image marks = read_image((dir / "marks.png").string(), Encoding::linear);
    const Image heights = machine_marks({126, 176}, 1);
    float worst = 0;
    for (std::size_t k = 0; k < heights.rgb.size(); ++k)
        worst = std::max(worst, std::fabs(marks.rgb[k] - heights.rgb[k]));
    CHECK(worst <= 1.0f / 255.0f);
}
