// pips scenes, pips export and pips animate, run as a user runs them.

#include <filesystem>
#include <string>

#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

namespace fs = std::filesystem;
using pips::test::run_pips;
using pips::test::scratch_dir;

TEST_CASE("pips scenes lists the seed's scenes and the animation", "[cli][scenes]") {
    const auto r = run_pips(scratch_dir("scenes"), "scenes");
    REQUIRE(r.code == 0);
    for (const char* name : {"backlit-die", "bigdiecards", "dieclose", "diegood", "houseofcards",
                             "jack-die", "spread", "twocards", "bendcard"})
        CHECK(r.out.find(name) != std::string::npos);
}

TEST_CASE("pips export writes an editable scene that renders", "[cli][scenes][export]") {
    const fs::path dir = scratch_dir("export");
    fs::remove_all(dir / "tc");
    const auto r = run_pips(dir, "export twocards tc");
    REQUIRE(r.code == 0);
    CHECK(fs::exists(dir / "tc" / "twocards.iv"));
    CHECK(fs::exists(dir / "tc" / "twocards.csg")); // the rounded corners
    CHECK(fs::exists(dir / "tc" / "textures" / "QD.png"));
    CHECK(fs::exists(dir / "tc" / "textures" / "marks.png"));
    const auto render = run_pips(dir, "render tc/twocards.iv -W 32 -H 24 -q -o tc.png");
    CHECK(render.code == 0);
    CHECK(fs::file_size(dir / "tc.png") > 100);
    // An unknown scene is a usage error, one line.
    const auto bad = run_pips(dir, "export nosuch tc2");
    CHECK(bad.code == 2);
    CHECK(pips::test::line_count(bad.err) == 1);
    CHECK_FALSE(fs::exists(dir / "tc2"));
}

TEST_CASE("pips animate writes the bendcard frames", "[cli][scenes][animate]") {
    const fs::path dir = scratch_dir("animate");
    fs::remove_all(dir / "frames");
    const auto r = run_pips(dir, "animate bendcard -o frames --frames 3 -W 24 -H 18 --spp-max 1 "
                                 "--no-video -q");
    REQUIRE(r.code == 0);
    for (int f = 0; f < 3; ++f) {
        const std::string name = "bendcard_000" + std::to_string(f) + ".png";
        CHECK(fs::exists(dir / "frames" / name));
    }
    CHECK_FALSE(fs::exists(dir / "frames" / "bendcard_0003.png"));
    const auto bad = run_pips(dir, "animate bendcard -o frames2 --spp-min 16 --spp-max 4");
    CHECK(bad.code == 2);
    CHECK_FALSE(fs::exists(dir / "frames2" / "bendcard_0000.png"));
}
