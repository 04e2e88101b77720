#pragma once
// The scenes pips renders by name, without any file.

#include <string>
#include <vector>

#include "core/world.h"

namespace pips::scene {

/// Names of the built-in scenes; the first is the default of `pips render`.
const std::vector<std::string>& builtin_names();

/// One-line description of a built-in scene, for `pips render --list`.
std::string builtin_summary(const std::string& name);

/// Builds a built-in scene (and its BVH, reported in *report if given); throws pips::Error naming
/// the known scenes for an unknown name.
World builtin_scene(const std::string& name, bvh::BuildReport* report = nullptr);

} // namespace pips::scene
