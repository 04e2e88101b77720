// scene/compile.cpp: Cube and Cylinder materials bound PER_PART or PER_FACE are read per part
// (tests/scene/iv_convert_test.cpp) but drawn in the first part's material; the compiler says so,
// once for each kind of shape, and not when the shape has one material.

#include <string>
#include <vector>

#include "scene/compile.h"
#include "tests/support/scene_text.h"

#include "catch2/catch.hpp"

using namespace pips;
using namespace pips::test;

namespace {

/// The warnings compiling `body` gives.
std::vector<std::string> compile_warnings(const std::string& body) {
    const scene::Description d = read_scene(body);
    std::vector<std::string> messages;
    scene::compile_scene(d, [&](const scene::Warning& w) { messages.push_back(w.message); });
    return messages;
}

int count_containing(const std::vector<std::string>& messages, const std::string& part) {
    int n = 0;
    for (const std::string& m : messages) n += m.find(part) != std::string::npos;
    return n;
}

} // namespace

TEST_CASE("per-part Cube and Cylinder materials: one warning per kind", "[scene][compile]") {
    const std::string six = "PointLight {} Material { diffuseColor [ 1 0 0, 0 1 0, 0 0 1, 1 1 0, "
                            "0 1 1, 1 0 1 ] } MaterialBinding { value PER_PART } ";
    const auto w = compile_warnings(six + "Cube {} Cube {} Cylinder {} Cylinder {} Sphere {}");
    CHECK(count_containing(w, "Cube materials bound PER_PART or PER_FACE") == 1);
    CHECK(count_containing(w, "Cylinder materials bound PER_PART or PER_FACE") == 1);
    // Bound per face, the same.
    const auto f = compile_warnings("PointLight {} Material { diffuseColor [ 1 0 0, 0 1 0, 0 0 1, "
                                    "1 1 0, 0 1 1, 1 0 1 ] } MaterialBinding { value PER_FACE } "
                                    "Cube {}");
    CHECK(count_containing(f, "Cube materials bound") == 1);
    // One material for the whole shape: nothing to say.
    CHECK(count_containing(compile_warnings("PointLight {} Material { diffuseColor 1 0 0 } Cube {} "
                                            "Cylinder {}"),
                           "bound PER_PART") == 0);
}
