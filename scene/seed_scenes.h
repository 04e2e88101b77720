#pragma once
// The scenes of the CS348b seed ("Images" in seed/000_b8821a5f3dedd462.txt), composed from the
// card and die generators on a textured table: backlit-die, bigdiecards, dieclose, diegood,
// houseofcards, jack-die, spread, twocards, and the frames of the bendcard animation.
//
// Units are centimetres, z is up, the table is z = 0. Cards and dice rest on what is under them:
// each is lifted until it clears everything below it (docs/scenes.md).

#include <filesystem>
#include <string>
#include <vector>

#include "scene/description.h"

namespace pips::scene {

/// The seed's eight stills, in the seed's order.
const std::vector<std::string>& seed_scene_names();

/// One line on what a seed scene shows.
std::string seed_scene_summary(const std::string& name);

/// The scene `name` (one of seed_scene_names()), its textures in `texture_dir` (generated there
/// when missing, scene/card_textures.h; paths in the Description are absolute). Throws
/// pips::Error for an unknown name.
Description seed_scene(const std::string& name, const std::filesystem::path& texture_dir);

/// Frames of the bendcard animation.
inline constexpr int kBendcardFrames = 50;

/// Frame `frame` (0 .. frames - 1) of bendcard: one card, its warp growing from flat to
/// strongly bent and its seeded noise (the beating it takes) growing with it.
Description bendcard_frame(int frame, int frames, const std::filesystem::path& texture_dir);

} // namespace pips::scene
