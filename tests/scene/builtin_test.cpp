// scene/builtin.h: the built-in scenes exist by name and unknown names fail clearly.

#include "core/error.h"
#include "scene/builtin.h"

#include "catch2/catch.hpp"

using namespace pips;

TEST_CASE("every built-in scene builds with geometry, lights and valid materials", "[scene]") {
    REQUIRE_FALSE(scene::builtin_names().empty());
    for (const std::string& name : scene::builtin_names()) {
        const World w = scene::builtin_scene(name);
        INFO(name);
        CHECK(w.name == name);
        CHECK(w.geometry.triangle_count() + w.geometry.shape_count() > 0);
        CHECK_FALSE(w.lights.empty());
        CHECK_FALSE(scene::builtin_summary(name).empty());
        for (const auto* ids :
             {&w.triangle_material, &w.sphere_material, &w.cylinder_material, &w.box_material})
            for (int m : *ids) CHECK((m >= 0 && std::size_t(m) < w.materials.size()));
    }
    const World test = scene::builtin_scene("test");
    CHECK(test.geometry.triangle_count() == 200);
    CHECK(test.geometry.shape_count() == 4);
    CHECK(test.sphere_material.size() == 4);
}

TEST_CASE("an unknown scene name lists the known ones", "[scene]") {
    CHECK_THROWS_AS(scene::builtin_scene("nope"), Error);
    CHECK_THROWS_WITH(scene::builtin_scene("nope"),
                      Catch::Contains("unknown scene 'nope'") && Catch::Contains("test"));
}
