#include "scene/card_textures.h"

#include <cstdlib>
#include <system_error>

#include "core/error.h"
#include "core/image/image_io.h"
#include "core/image/srgb.h"
#include "scene/card_art.h"

namespace pips::scene {

Image bump_map_for_png(Image height) {
    for (float& v : height.rgb) v = srgb_to_linear(v);
    return height;
}

namespace {

constexpr Suit kSuits[] = {Suit::spades, Suit::hearts, Suit::diamonds, Suit::clubs};

} // namespace

std::filesystem::path texture_dir() {
    const std::string version = "textures-v" + std::to_string(kCardArtVersion);
    if (const char* d = std::getenv("PIPS_TEXTURE_DIR"); d && *d) return d;
    if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
        return std::filesystem::path(d) / "pips" / version;
    if (const char* d = std::getenv("HOME"); d && *d)
        return std::filesystem::path(d) / ".cache" / "pips" / version;
    return std::filesystem::temp_directory_path() / ("pips-" + version);
}

const std::vector<std::string>& card_texture_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (Suit s : kSuits)
            for (int rank = 1; rank <= 13; ++rank) n.push_back(card_code({rank, s}) + ".png");
        for (const char* extra : {"back.png", "marks.png", "felt.png", "wood.png"})
            n.push_back(extra);
        return n;
    }();
    return names;
}

void write_card_texture(const std::string& name, const std::filesystem::path& path) {
    const std::string p = path.string();
    if (name == "back.png") return write_png(card_back(), p);
    if (name == "marks.png") return write_png(bump_map_for_png(machine_marks()), p);
    if (name == "felt.png") return write_png(felt_texture(), p);
    if (name == "wood.png") return write_png(wood_texture(), p);
    for (Suit s : kSuits)
        for (int rank = 1; rank <= 13; ++rank)
            if (name == card_code({rank, s}) + ".png")
                return write_png(card_face({rank, s}, card_font()), p);
    throw Error("no generated texture is called '" + name + "'");
}

std::filesystem::path texture_file(const std::filesystem::path& dir, const std::string& name) {
    const std::filesystem::path path = dir / name;
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) return path;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(dir.string() + ": cannot create the folder of the generated textures (set "
                                   "PIPS_TEXTURE_DIR to a writable one)");
    write_card_texture(name, path); // atomic: a concurrent reader sees the whole file or none
    return path;
}

} // namespace pips::scene
