// scene/cardgen.h: the bent card with rounded corners, as meshes and CSG trees; rays down onto
// it find the rounded outline, no gaps at the seams, the face above and the back below.

#include <cmath>
#include <filesystem>

#include <unistd.h>

#include "core/error.h"
#include "core/image/image_io.h"
#include "scene/cardgen.h"
#include "scene/compile.h"
#include "scene/iv_write.h"
#include "scene/load.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
namespace pips::scene {

namespace {

/// A small grey image where a scene names a texture (the renderer reads its maps).
void tiny_png(const fs::path& path) {
    fs::create_directories(path.parent_path());
    Image img(4, 4);
    for (float& v : img.rgb) v = 0.5f;
    write_png(img, path.string());
}

struct Card {
    Description d;
    CardParts parts;
    World world;
};

Card make_card(const CardOptions& o) {
    Card c;
    c.parts = add_card(c.d, o);
    c.world = compile_scene(c.d);
    return c;
}

/// The ray straight down onto card-space point (x, y).
Hit down(const World& w, float x, float y) {
    return w.geometry.intersect1(Ray{{x, y, 10}, {0, 0, -1}, 0.0f, kInf});
}
Hit up(const World& w, float x, float y) {
    return w.geometry.intersect1(Ray{{x, y, -10}, {0, 0, 1}, 0.0f, kInf});
}

} // namespace

TEST_CASE("the card height field is the seed's formula", "[cardgen]") {
    CardOptions o;
    CHECK(card_height(o, 0.5f, 0.5f) == 0.0f);
    CHECK(card_height(o, 0, 0) == Approx(0.25f * o.warp * o.width));
    CHECK(card_height(o, 1, 1) == Approx(0.25f * o.warp * o.width));
    CHECK(card_height(o, 0, 1) == Approx(0.125f * o.warp * o.width));
    o.warp = 0;
    CHECK(card_height(o, 0, 0) == 0.0f);
}

TEST_CASE("a card has 1500 triangles a side, normals and texture coordinates", "[cardgen]") {
    CardOptions o;
    o.face_texture = "AS.png";
    o.back_texture = "back.png";
    o.bump_texture = "marks.png";
    Description d;
    const CardParts p = add_card(d, o);
    CHECK(p.corner_cells_x == 2); // 3.5 mm over cells of 2.52 mm
    CHECK(p.corner_cells_y == 2); // and of 2.93 mm
    CHECK(p.triangles == 3000);
    CHECK(d.triangle_count() == 3000);
    CHECK(d.meshes[p.face_mesh].triangles.size() == 1500 - 4 * 2 * 2 * 2);
    CHECK(p.corner_trees.size() == 4);
    for (const Mesh& m : d.meshes) {
        INFO(m.name);
        CHECK(m.texcoord_indices.size() == m.triangles.size());
        CHECK(m.normal_indices.size() == m.triangles.size());
        CHECK(m.triangle_materials.size() == m.triangles.size());
        for (const Vec3& n : m.normals) CHECK(length(n) == Approx(1.0f));
        for (const Vec2& t : m.texcoords) {
            CHECK(t.x >= 0.0f);
            CHECK(t.x <= 1.0f);
            CHECK(t.y >= 0.0f);
            CHECK(t.y <= 1.0f);
        }
    }
    const Material& face = d.materials[p.face_material];
    CHECK(face.map(MapSlot::diffuse).path == "AS.png");
    CHECK(face.map(MapSlot::bump).path == "marks.png");
    CHECK(d.materials[p.back_material].map(MapSlot::diffuse).path == "back.png");
    // t = 0 at the bottom edge (y = 0), s across.
    const Mesh& fm = d.meshes[p.face_mesh];
    for (std::size_t k = 0; k < fm.positions.size(); ++k) {
        CHECK(fm.texcoords[k].x == Approx(fm.positions[k].x / o.width).margin(1e-5));
        CHECK(fm.texcoords[k].y == Approx(fm.positions[k].y / o.height).margin(1e-5));
    }
    // The face's normals point up, the back's down.
    CHECK(fm.normals[0].z > 0.9f);
    CHECK(d.meshes[p.back_mesh].normals[0].z < -0.9f);
}

TEST_CASE("rays down onto a card find the rounded corners and no gaps", "[cardgen]") {
    CardOptions o;
    const Card c = make_card(o);
    const World& w = c.world;
    const float r = o.corner_radius;
    const float cw = o.width / 25, ch = o.height / 30;
    const int face = int(c.parts.face_material), back = int(c.parts.back_material);
    auto face_z = [&](float x, float y) {
        return card_height(o, x / o.width, y / o.height) + o.thickness;
    };
    // Each corner, mirrored into card space: (qx, qy) picks the corner.
    for (int q = 0; q < 4; ++q) {
        const int qx = q & 1, qy = q >> 1;
        auto at = [&](float dx, float dy) {
            return std::pair<float, float>{qx ? o.width - dx : dx, qy ? o.height - dy : dy};
        };
        INFO("corner " << q);
        const float diag = float(M_SQRT1_2);
        // Just inside the arc (45 degrees), and just outside it.
        {
            const auto [x, y] = at(r - (r - 0.01f) * diag, r - (r - 0.01f) * diag);
            const Hit h = down(w, x, y);
            REQUIRE(h.prim >= 0);
            CHECK(w.material_of(h) == face);
            CHECK(10 - h.t == Approx(face_z(x, y)).margin(0.01));
            const Hit b = up(w, x, y);
            REQUIRE(b.prim >= 0);
            CHECK(w.material_of(b) == back);
        }
        {
            const auto [x, y] = at(r - (r + 0.01f) * diag, r - (r + 0.01f) * diag);
            CHECK(down(w, x, y).prim < 0);
            CHECK(up(w, x, y).prim < 0);
        }
        // Along the edges: outside the arc near the edge, inside past the radius.
        for (const auto& [dx, dy, hit] :
             {std::tuple{0.01f, 0.2f, false}, std::tuple{0.2f, 0.01f, false},
              std::tuple{0.01f, r + 0.01f, true}, std::tuple{r + 0.01f, 0.01f, true},
              std::tuple{0.05f, 0.05f, false}, std::tuple{r, r, true}}) {
            const auto [x, y] = at(dx, dy);
            INFO("at " << dx << ", " << dy);
            CHECK((down(w, x, y).prim >= 0) == hit);
        }
        // Across the seams between the corner piece and the main mesh: every ray hits, on the
        // face, at the face's height.
        const float sx = 2 * cw, sy = 2 * ch; // the cut rectangle
        for (float t = -0.06f; t <= 0.06f; t += 0.0005f) {
            for (float along : {0.02f, 0.2f, 0.4f, 0.55f}) {
                const auto [x1, y1] = at(sx + t, along);
                const Hit h1 = down(w, x1, y1);
                const auto [x2, y2] = at(along, sy + t);
                const Hit h2 = down(w, x2, y2);
                INFO("seam offset " << t << " along " << along);
                REQUIRE(h1.prim >= 0);
                REQUIRE(h2.prim >= 0);
                CHECK(w.material_of(h1) == face);
                CHECK(w.material_of(h2) == face);
                CHECK(10 - h1.t == Approx(face_z(x1, y1)).margin(0.01));
            }
        }
    }
    // The middle of the card, and off it.
    CHECK(down(w, 3.15f, 4.4f).prim >= 0);
    CHECK(down(w, -0.01f, 4.4f).prim < 0);
    CHECK(down(w, 3.15f, 8.81f).prim < 0);
}

TEST_CASE("card options: tessellation, noise, placement, square corners", "[cardgen]") {
    CardOptions o;
    o.strips_x = 10, o.strips_y = 12, o.corner_radius = 0;
    Description d;
    const CardParts p = add_card(d, o);
    CHECK(p.corner_trees.empty());
    CHECK(d.triangle_count() == 2 * 2 * 10 * 12);
    CHECK(d.csg_trees.empty());

    // Noise is seeded: the same seed gives the same card, another seed another.
    auto positions = [](float noise, std::uint32_t seed) {
        CardOptions n;
        n.noise = noise, n.seed = seed;
        Description e;
        add_card(e, n);
        return e.meshes[0].positions;
    };
    const auto a = positions(0.02f, 7), b = positions(0.02f, 7), c = positions(0.02f, 8),
               flat = positions(0, 7);
    REQUIRE(a.size() == c.size());
    bool all_same = true, some_differ = false;
    float largest = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        all_same = all_same && a[k].z == b[k].z;
        some_differ = some_differ || a[k].z != c[k].z;
        largest = std::fmax(largest, std::fabs(a[k].z - flat[k].z));
    }
    CHECK(all_same);
    CHECK(some_differ);
    CHECK(largest <= 0.02f + 1e-6f);
    CHECK(largest > 0.01f);

    // The placement moves everything, CSG cutters included.
    CardOptions moved;
    moved.placement = Affine::translate({10, 20, 1});
    Card m = make_card(moved);
    CHECK(down(m.world, 10 + 3.15f, 20 + 4.4f).prim >= 0);
    CHECK(down(m.world, 10 + 0.05f, 20 + 0.05f).prim < 0);
    CHECK(down(m.world, 10 + 0.35f, 20 + 0.35f).prim >= 0);

    CardOptions bad;
    bad.strips_x = 0;
    Description e;
    CHECK_THROWS_AS(add_card(e, bad), Error);
    bad = {};
    bad.corner_radius = 4;
    CHECK_THROWS_AS(add_card(e, bad), Error);
    bad = {};
    bad.name = "two words";
    CHECK_THROWS_AS(add_card(e, bad), Error);
}

TEST_CASE("a card written as .iv and .csg reads back whole", "[cardgen][iv_write]") {
    const fs::path dir = fs::path(PIPS_TEST_TMP) / ("cardgen." + std::to_string(::getpid()));
    fs::create_directories(dir);
    CardOptions o;
    o.face_texture = (dir / "AS.png").string();
    o.back_texture = (dir / "back.png").string();
    tiny_png(o.face_texture);
    tiny_png(o.back_texture);
    o.noise = 0.01f;
    Description d;
    add_card(d, o);
    save_scene(d, dir / "card.iv");
    const Description back = load_scene(dir / "card.iv");
    REQUIRE(back.meshes.size() == d.meshes.size());
    for (std::size_t i = 0; i < d.meshes.size(); ++i) {
        CHECK(back.meshes[i].name == d.meshes[i].name);
        CHECK(back.meshes[i].triangles == d.meshes[i].triangles);
        CHECK(back.meshes[i].texcoords == d.meshes[i].texcoords);
        bool same_positions = back.meshes[i].positions.size() == d.meshes[i].positions.size();
        for (std::size_t k = 0; same_positions && k < d.meshes[i].positions.size(); ++k)
            same_positions = back.meshes[i].positions[k].z == d.meshes[i].positions[k].z &&
                             back.meshes[i].positions[k].x == d.meshes[i].positions[k].x &&
                             back.meshes[i].normals[k].z == d.meshes[i].normals[k].z;
        CHECK(same_positions);
    }
    CHECK(back.shapes.size() == d.shapes.size());
    CHECK(back.csg_trees.size() == 4);
    CHECK(compile_scene(back).geometry.triangle_count() ==
          compile_scene(d).geometry.triangle_count());
}

} // namespace pips::scene
