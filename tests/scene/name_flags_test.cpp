// scene/name_flags.h: how a DEF name splits into flags, and every flag problem is a warning.

#include <string>
#include <vector>

#include "scene/name_flags.h"

#include "catch2/catch.hpp"

using namespace pips::scene;

namespace {

struct Read {
    NameFlags flags;
    std::vector<std::string> warnings;
};

Read read(const std::string& name) {
    Read r;
    r.flags = parse_name_flags(name, [&](const std::string& m) { r.warnings.push_back(m); });
    return r;
}

} // namespace

TEST_CASE("words after the first are flags; the first is the name unless it is a flag",
          "[iv][flags]") {
    const Read r = read("aceOfSpades_difftex_bumpmap");
    CHECK(r.warnings.empty());
    CHECK(r.flags.base == "aceOfSpades");
    CHECK(r.flags.has_map(MapSlot::diffuse));
    CHECK(r.flags.has_map(MapSlot::bump));
    CHECK_FALSE(r.flags.has_map(MapSlot::ambient));
    CHECK_FALSE(r.flags.modulates(MapSlot::diffuse));
    CHECK(r.flags.found == std::vector<std::string>{"difftex", "bumpmap"});

    const Read first = read("useCSG");
    CHECK(first.flags.base.empty());
    CHECK(first.flags.use_csg);
    const Read plain = read("table");
    CHECK(plain.flags.empty());
    CHECK(plain.flags.base == "table");
    CHECK(plain.warnings.empty());
}

TEST_CASE("every flag word, case-insensitive", "[iv][flags]") {
    const Read r = read("x_DIFFTEX_ambtex_SpecTex_transmap_shinymap_bumpmap_usecsg_AreaLight");
    CHECK(r.flags.maps == 0x3f);
    CHECK(r.flags.modulate == 0);
    CHECK(r.flags.use_csg);
    CHECK(r.flags.area_light);
    CHECK(r.warnings.empty());
    CHECK(r.flags.found.size() == 8);
    CHECK(r.flags.found[6] == "useCSG");
}

TEST_CASE("a ...mode flag asks for its map and modulates it", "[iv][flags]") {
    const Read r = read("card_difftexmode_spectex_transmapmode");
    CHECK(r.warnings.empty());
    CHECK(r.flags.has_map(MapSlot::diffuse));
    CHECK(r.flags.modulates(MapSlot::diffuse));
    CHECK(r.flags.has_map(MapSlot::specular));
    CHECK_FALSE(r.flags.modulates(MapSlot::specular));
    CHECK(r.flags.has_map(MapSlot::transparency));
    CHECK(r.flags.modulates(MapSlot::transparency));
    CHECK(map_mode_flag(MapSlot::ambient) == "ambtexmode");
    // Modes that cannot change anything say so.
    const Read s = read("x_shinymapmode_bumpmapmode");
    CHECK(s.flags.has_map(MapSlot::shininess));
    CHECK(s.flags.has_map(MapSlot::bump));
    REQUIRE(s.warnings.size() == 2);
    CHECK(s.warnings[0] == "flag 'shinymapmode' in DEF name 'x_shinymapmode_bumpmapmode' has no "
                           "effect: shininess maps always modulate");
    CHECK(s.warnings[1].find("'bumpmapmode'") != std::string::npos);
}

TEST_CASE("value flags: ior and refl with 'p' as the decimal point", "[iv][flags]") {
    const Read r = read("die_ior1p52_refl0p25");
    CHECK(r.warnings.empty());
    REQUIRE(r.flags.ior);
    CHECK(*r.flags.ior == 1.52f);
    REQUIRE(r.flags.reflectivity);
    CHECK(*r.flags.reflectivity == 0.25f);
    CHECK(*read("glass_ior2").flags.ior == 2.0f);
    CHECK(r.flags.found == std::vector<std::string>{"ior", "refl"});

    const Read bad = read("x_ior1p5p2");
    CHECK_FALSE(bad.flags.ior);
    REQUIRE(bad.warnings.size() == 1);
    CHECK(bad.warnings[0] == "bad value in flag 'ior1p5p2' of DEF name 'x_ior1p5p2': expected ior "
                             "and a number written with 'p' for the point, e.g. ior1p5");
    const Read range = read("x_ior0p5_refl2");
    CHECK_FALSE(range.flags.ior);
    CHECK_FALSE(range.flags.reflectivity);
    REQUIRE(range.warnings.size() == 2);
    CHECK(range.warnings[0] == "index of refraction 'ior0p5' of DEF name 'x_ior0p5_refl2' is out "
                               "of range [1, 10]; the flag is ignored");
    CHECK(range.warnings[1].find("reflectivity 'refl2'") == 0);
}

TEST_CASE("unknown and misspelt flags are warnings, never silent", "[iv][flags]") {
    const Read r = read("card_difftx_shiny_useCGS");
    CHECK(r.flags.empty());
    REQUIRE(r.warnings.size() == 3);
    CHECK(r.warnings[0] == "unknown flag 'difftx' in DEF name 'card_difftx_shiny_useCGS' (did you "
                           "mean 'difftex'?); every word after the first is read as a flag (see "
                           "docs/scene-format.md)");
    CHECK(r.warnings[1].find("unknown flag 'shiny'") == 0);
    CHECK(r.warnings[2].find("unknown flag 'useCGS' in DEF name 'card_difftx_shiny_useCGS' (did "
                             "you mean 'useCSG'?)") == 0);
    // Words like "reflective" are unknown words, not value flags with a bad number.
    const Read w = read("x_reflective");
    REQUIRE(w.warnings.size() == 1);
    CHECK(w.warnings[0].find("unknown flag 'reflective'") == 0);
}

TEST_CASE("separators: empty words skipped, numeric words part of the name, repeats warned",
          "[iv][flags]") {
    const Read r = read("_Cube__001_difftex_");
    CHECK(r.warnings.empty());
    CHECK(r.flags.base == "Cube");
    CHECK(r.flags.has_map(MapSlot::diffuse));
    const Read twice = read("a_difftex_DIFFTEX");
    REQUIRE(twice.warnings.size() == 1);
    CHECK(twice.warnings[0] == "flag 'difftex' is repeated in DEF name 'a_difftex_DIFFTEX'");
    CHECK(twice.flags.found.size() == 1);
}

TEST_CASE("flag_words lists the documented flags", "[iv][flags]") {
    std::vector<std::string> words(flag_words().begin(), flag_words().end());
    CHECK(words.size() == 17);
    CHECK(words.front() == "difftex");
    CHECK(words[12] == "useCSG");
    CHECK(words[13] == "arealight");
    CHECK(words[15] == "refl");
    CHECK(words.back() == "bumpscale");
}

TEST_CASE("bumpscaleN sets the bump scale, with p for the point", "[iv][flags]") {
    std::vector<std::string> warnings;
    const auto warn = [&](const std::string& w) { warnings.push_back(w); };
    const NameFlags f = parse_name_flags("card_bumpmap_bumpscale0p02", warn);
    REQUIRE(f.bump_scale);
    CHECK(*f.bump_scale == Approx(0.02f));
    CHECK(f.has_map(MapSlot::bump));
    CHECK(warnings.empty());
    const NameFlags bad = parse_name_flags("card_bumpscale0pxx", warn);
    CHECK_FALSE(bad.bump_scale);
    CHECK(warnings.size() == 1);
}
