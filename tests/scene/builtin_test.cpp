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
        CHECK(w.triangles.size() + w.spheres.size() > 0);
        CHECK_FALSE(w.lights.empty());
        CHECK_FALSE(scene::builtin_summary(name).empty());
        for (const Triangle& t : w.triangles)
            CHECK((t.material >= 0 && std::size_t(t.material) < w.materials.size()));
        for (const Sphere& s : w.spheres)
            CHECK((s.material >= 0 && std::size_t(s.material) < w.materials.size()));
    }
    const World test = scene::builtin_scene("test");
    CHECK(test.triangles.size() == 200);
    CHECK(test.spheres.size() == 4);
}

TEST_CASE("an unknown scene name lists the known ones", "[scene]") {
    CHECK_THROWS_AS(scene::builtin_scene("nope"), Error);
    CHECK_THROWS_WITH(scene::builtin_scene("nope"),
                      Catch::Contains("unknown scene 'nope'") && Catch::Contains("test"));
}
