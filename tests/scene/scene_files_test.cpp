// scene/scene_files.h: a scene and the files it reads as one byte string (pips render
// --broadcast-scene), and the scene loaded back from it where the files are not.

#include <filesystem>

#include "core/error.h"
#include "core/render/render.h"
#include "scene/compile.h"
#include "scene/load.h"
#include "scene/scene_files.h"
#include "tests/support/finite_image.h"
#include "tests/support/run_pips.h"

#include "catch2/catch.hpp"

using namespace pips;
namespace fs = std::filesystem;

namespace {

/// jack-die (an .iv, a .csg and card textures) exported into a fresh folder.
fs::path exported_scene(const std::string& folder) {
    const fs::path dir = test::scratch_dir("scene_files") / folder;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const test::PipsResult r = test::run_pips(dir, "export jack-die . -q");
    REQUIRE(r.code == 0);
    return dir / "jack-die.iv";
}

} // namespace

TEST_CASE("scene files pack and unpack to the same bytes", "[scene][broadcast]") {
    const fs::path iv = exported_scene("pack");
    scene::Description d;
    const scene::SceneFiles files = scene::read_scene_files(iv, {}, &d);
    CHECK(files.iv_text.size() == fs::file_size(iv));
    REQUIRE(files.csg_text);
    CHECK(files.csg_text->size() == fs::file_size(fs::path(iv).replace_extension(".csg")));
    // Every texture file the scene names, each once, with all its bytes.
    REQUIRE(!files.textures.empty());
    for (const auto& [path, bytes] : files.textures) CHECK(bytes.size() == fs::file_size(path));
    const scene::SceneFiles back = scene::unpack_scene_files(scene::pack_scene_files(files));
    CHECK(back.iv_path == files.iv_path);
    CHECK(back.iv_text == files.iv_text);
    CHECK(back.csg_path == files.csg_path);
    CHECK(back.csg_text == files.csg_text);
    CHECK(back.textures == files.textures);
}

TEST_CASE("a truncated or padded bundle is one clear error", "[scene][broadcast]") {
    const scene::SceneFiles files = scene::read_scene_files(exported_scene("truncated"));
    const std::string bytes = scene::pack_scene_files(files);
    for (std::size_t keep : {std::size_t(0), std::size_t(7), bytes.size() / 2, bytes.size() - 1})
        CHECK_THROWS_WITH(scene::unpack_scene_files(bytes.substr(0, keep)),
                          Catch::Contains("truncated"));
    CHECK_THROWS_WITH(scene::unpack_scene_files(bytes + "x"), Catch::Contains("trailing"));
}

TEST_CASE("a scene loaded from its bundle renders as from its files, with the files gone",
          "[scene][broadcast]") {
    const fs::path iv = exported_scene("gone");
    const World from_files = scene::compile_scene(scene::load_scene(iv));
    const std::string bytes = scene::pack_scene_files(scene::read_scene_files(iv));
    fs::remove_all(iv.parent_path()); // what a rank without the shared file system sees
    const fs::path local = test::scratch_dir("scene_files") / "local";
    fs::remove_all(local);
    fs::create_directories(local);
    const scene::Description d = scene::load_scene_files(scene::unpack_scene_files(bytes), local);
    // The maps point at the copies.
    bool mapped = false;
    for (const scene::Material& m : d.materials)
        for (const scene::TextureMap& map : m.maps)
            if (!map.path.empty()) {
                mapped = true;
                CHECK(fs::path(map.path).parent_path() == local);
                CHECK(fs::exists(map.path));
            }
    CHECK(mapped);
    const World from_bundle = scene::compile_scene(d);
    RenderSettings s;
    s.sampling.width = 48, s.sampling.height = 36;
    const Image a = render(from_files, s), b = render(from_bundle, s);
    test::require_finite(a);
    test::require_finite(b);
    REQUIRE(a.rgb.size() == b.rgb.size());
    CHECK(a.rgb == b.rgb);
}
