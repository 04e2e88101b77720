#pragma once
// The texture files of the built-in card scenes: generated (scene/card_art.h) into a folder the
// first time a scene asks for them, then read like any scene's textures, so a built-in scene and
// its export (`pips export`) see the same 8-bit texels.

#include <filesystem>
#include <string>
#include <vector>

#include "core/image/image.h"

namespace pips::scene {

/// Bumped when the generated art changes, so stale files in a cache are not reused.
inline constexpr int kCardArtVersion = 1;

/// Where built-in scenes keep their textures: $PIPS_TEXTURE_DIR if set, else
/// $XDG_CACHE_HOME/pips/textures-vN, else $HOME/.cache/pips/textures-vN, else
/// /tmp/pips-textures-vN (N = kCardArtVersion).
std::filesystem::path texture_dir();

/// The names texture_file can make: the 52 card codes + ".png" (AS.png ... KC.png), back.png,
/// marks.png (the machine-mark bump map), felt.png, wood.png.
const std::vector<std::string>& card_texture_names();

/// dir/name, generated and written (atomically) if it is not there yet. Throws pips::Error for a
/// name that is not in card_texture_names() or a folder that cannot be written.
std::filesystem::path texture_file(const std::filesystem::path& dir, const std::string& name);

/// A height field made ready for write_png, which stores the sRGB code of each value, while bump
/// maps are read back linear (code / 255): the heights are pre-decoded so that the stored code is
/// round(h * 255).
Image bump_map_for_png(Image height);

/// Generates `name` and writes it to `path` (PNG), whether or not it exists.
void write_card_texture(const std::string& name, const std::filesystem::path& path);

} // namespace pips::scene
