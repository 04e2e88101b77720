// scene/seed_scenes.h: the seed's scenes hold what the seed describes (cards, dice, lights), rest
// on the table without floating or sinking, and come back bit for bit through their export.

#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>

#include <unistd.h>

#include "core/render/render.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/iv_write.h"
#include "scene/load.h"
#include "scene/seed_scenes.h"
#include "tests/support/finite_image.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;

namespace {

/// Copies the scene's textures next to `iv` and writes it there, as pips export does.
fs::path export_scene(scene::Description d, const fs::path& dir) {
    fs::create_directories(dir / "textures");
    for (scene::Material& m : d.materials)
        for (scene::TextureMap& map : m.maps) {
            if (map.path.empty()) continue;
            const fs::path to = dir / "textures" / fs::path(map.path).filename();
            fs::copy_file(map.path, to, fs::copy_options::overwrite_existing);
            map.path = to.string();
        }
    const fs::path iv = dir / (d.source + ".iv");
    scene::save_scene(d, iv);
    return iv;
}

Image small_render(const World& w) {
    RenderSettings s;
    s.sampling.width = 40;
    s.sampling.height = 30;
    s.sampling.spp_max = 4;
    return render(w, s);
}

/// The lowest (or highest) z of the vertices of the meshes whose names start with one of the
/// prefixes; none when no mesh does.
std::optional<float> extreme_z(const scene::Description& d,
                               std::initializer_list<std::string> names, bool lowest) {
    std::optional<float> z;
    for (const scene::Mesh& m : d.meshes) {
        bool named = false;
        for (const std::string& n : names) named = named || m.name.rfind(n, 0) == 0;
        if (!named) continue;
        for (const Vec3& v : m.positions)
            if (!z || (lowest ? v.z < *z : v.z > *z)) z = v.z;
    }
    return z;
}

template <class... Names>
std::optional<float> lowest_point(const scene::Description& d, const Names&... names) {
    return extreme_z(d, {std::string(names)...}, true);
}

template <class... Names>
std::optional<float> highest_point(const scene::Description& d, const Names&... names) {
    return extreme_z(d, {std::string(names)...}, false);
}

int csg_trees(const scene::Description& d) {
    return int(d.csg_trees.size());
}

} // namespace

TEST_CASE("the seed's scenes hold their cards and dice", "[scene][seed]") {
    const fs::path tex = scene::texture_dir();
    struct Expect {
        const char* name;
        int cards, dice;
    } expect[] = {{"backlit-die", 0, 1}, {"bigdiecards", 2, 1},  {"dieclose", 0, 1},
                  {"diegood", 0, 1},     {"houseofcards", 7, 0}, {"jack-die", 5, 1},
                  {"spread", 8, 2},      {"twocards", 2, 0}};
    REQUIRE(scene::seed_scene_names().size() == 8);
    for (const Expect& e : expect) {
        INFO(e.name);
        const scene::Description d = scene::seed_scene(e.name, tex);
        // A card is 4 corner trees, a die one tree.
        CHECK(csg_trees(d) == 4 * e.cards + e.dice);
        REQUIRE(d.camera);
        CHECK_FALSE(d.lights.empty());
        // Nothing sinks into the table (CSG trees are bounded by what they keep).
        const World w = scene::compile_scene(d);
        CHECK(w.geometry.bounds().lo.z >= 0.0f);
    }
}

TEST_CASE("a card resting on the table sits on it; one on a card clears it", "[scene][seed]") {
    // The cards placed first in their scenes, with nothing under them: each must touch the
    // table, neither sunk into it nor floating over it. Its lowest point is the lowest vertex
    // of its meshes (flat triangles between them; the corners, cut from the same cells, are
    // higher). The composer leaves kClearance (0.015 cm) under the height field's lowest
    // point, and the tessellation misses that point by up to 0.011 cm (warp 0.25, measured
    // 0.0255 in all): 0.03 cm, a tenth of a millimetre past both, where a card lying on
    // another card is at least 0.18 cm up.
    constexpr float kRestTolerance = 0.03f;
    struct Resting {
        const char* scene;
        const char* card;
    } on_table[] = {{"bigdiecards", "card0"},
                    {"houseofcards", "card0"},
                    {"jack-die", "card0"},
                    {"spread", "card0"},
                    {"twocards", "card0"}};
    for (const Resting& e : on_table) {
        INFO(e.scene << " " << e.card);
        const scene::Description d = scene::seed_scene(e.scene, scene::texture_dir());
        REQUIRE(lowest_point(d, "table").has_value());
        const float table_top = *highest_point(d, "table");
        CHECK(*lowest_point(d, "table") == table_top); // flat
        const std::optional<float> card =
            lowest_point(d, std::string(e.card) + "Face", std::string(e.card) + "Back");
        REQUIRE(card.has_value());
        CHECK(*card >= table_top);
        CHECK(*card <= table_top + kRestTolerance);
    }

    const scene::Description d = scene::seed_scene("twocards", scene::texture_dir());
    // The second card is said to rest on the first, not on the table: it clears the table by
    // more than a card resting there would.
    CHECK(*lowest_point(d, "card1Face", "card1Back") > kRestTolerance);
    const World w = scene::compile_scene(d);
    // Straight down across the middle of the pair: cards everywhere, none floating high.
    int on_table_hits = 0;
    for (float x = -3.0f; x <= 3.0f; x += 0.25f) {
        Ray r{{x, 0.3f, 10}, {0, 0, -1}, 0.0f, kInf};
        const Hit top = w.geometry.intersect1(r);
        REQUIRE(top.prim >= 0);
        CHECK(10.0f - top.t < 1.2f); // no card floats higher than its bend allows
        on_table_hits += 10.0f - top.t < 0.1f;
    }
    // The upper card rests on the lower one's raised edge, its middle above the lower's.
    CHECK(on_table_hits == 0);
}

TEST_CASE("every seed scene renders the same through its export, bit for bit",
          "[scene][seed][export]") {
    const fs::path dir = fs::path(PIPS_TEST_TMP) / ("seed." + std::to_string(::getpid()));
    for (const std::string& name : scene::seed_scene_names()) {
        INFO(name);
        const scene::Description d = scene::seed_scene(name, scene::texture_dir());
        const fs::path iv = export_scene(d, dir / name);
        const World built_in = scene::compile_scene(d);
        const World exported = scene::compile_scene(scene::load_scene(iv));
        // Materials are not shared in the file (one per object), so only the image must agree.
        CHECK(built_in.geometry.triangle_count() == exported.geometry.triangle_count());
        CHECK(built_in.lights.size() == exported.lights.size());
        const Image a = small_render(built_in), b = small_render(exported);
        pips::test::require_finite(a);
        pips::test::require_finite(b);
        REQUIRE(a.rgb.size() == b.rgb.size());
        CHECK(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float)) == 0);
    }
    fs::remove_all(dir);
}
