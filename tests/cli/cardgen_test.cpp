// pips cardgen -o FILE.iv [options]: a card scene as .iv + .csg that pips reads and renders;
// bad options are one line and exit 2.

#include <filesystem>
#include <string>

#include "core/image/image_io.h"
#include "scene/load.h"
#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
    return pips::test::scratch_dir("cli_cardgen");
}

/// A small grey image where a scene names a texture (the renderer reads its maps).
void tiny_png(const fs::path& path) {
    fs::create_directories(path.parent_path());
    pips::Image img(4, 4);
    for (float& v : img.rgb) v = 0.5f;
    pips::write_png(img, path.string());
}

} // namespace

TEST_CASE("cardgen writes a card scene that renders", "[cli][cardgen]") {
    const auto r = pips::test::run_pips(
        dir(), "cardgen -o card.iv --strips-x 10 --strips-y 12 --warp 0.5 --noise 0.01 --seed 3 "
               "--face AS.png --back back.png --bump marks.png");
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    REQUIRE(fs::exists(dir() / "card.iv"));
    REQUIRE(fs::exists(dir() / "card.csg"));
    const pips::scene::Description d = pips::scene::load_scene(dir() / "card.iv");
    CHECK(d.csg_trees.size() == 4);
    CHECK(d.triangle_count() == 2 * 2 * 10 * 12 + 2); // both sides and the table
    CHECK(d.camera.has_value());
    CHECK(d.lights.size() == 1);
    bool face = false;
    for (const auto& m : d.materials)
        face = face || m.map(pips::scene::MapSlot::diffuse).path == (dir() / "AS.png").string();
    CHECK(face);

    for (const char* t : {"AS.png", "back.png", "marks.png"}) tiny_png(dir() / t);
    const auto render = pips::test::run_pips(dir(), "render card.iv -W 64 -H 48 -q -o card.png");
    INFO(render.out << render.err);
    CHECK(render.code == 0);
    CHECK(fs::exists(dir() / "card.png"));
}

TEST_CASE("cardgen refuses bad options in one line with exit 2", "[cli][cardgen]") {
    for (const char* args :
         {"cardgen", "cardgen -o x.iv --strips-x 0", "cardgen -o x.iv --warp abc",
          "cardgen -o x.iv --corner-radius -1", "cardgen -o x.iv --strips-x 3 --corner-radius 3"}) {
        const auto r = pips::test::run_pips(dir(), args);
        INFO(args << ": " << r.err);
        CHECK(r.code == 2);
        CHECK(pips::test::line_count(r.err) == 1);
    }
}
