#pragma once
// Name flags: the words in a DEF name that ask for features Inventor has no field for, as the
// seed tracer read them (texture maps, CSG, area lights) plus index of refraction and
// reflectivity. The rules are in docs/scene-format.md, "Name flags".

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene/description.h"

namespace pips::scene {

struct NameFlags {
    std::string base;          ///< the object's own name: the first word, unless it is a flag
    std::uint8_t maps = 0;     ///< bit 1 << MapSlot: a texture map is asked for
    std::uint8_t modulate = 0; ///< bit 1 << MapSlot: its ...mode flag was given
    bool use_csg = false;      ///< useCSG: an operand of a .csg tree, not rendered on its own
    bool area_light = false;   ///< arealight: a 4-vertex face that becomes an area light
    std::optional<float> ior;  ///< iorN: index of refraction
    std::optional<float> reflectivity; ///< reflN: grey mirror weight instead of the specular colour
    std::optional<float> bump_scale;   ///< bumpscaleN: world units of bump height 1
    std::vector<std::string> found;    ///< canonical names of the flags read, in order, once each

    bool empty() const { return found.empty(); }
    bool has_map(MapSlot s) const { return (maps >> int(s)) & 1; }
    bool modulates(MapSlot s) const { return (modulate >> int(s)) & 1; }
};

/// Splits `def_name` into words at '_' (empty words are skipped) and reads every word after the
/// first as a flag, and the first too when it is a flag. Words are matched without regard to
/// case. A later word that is only digits is part of the name ("Cube_001"), not a flag. Every
/// other word that is not a flag, a repeated flag, a value out of range and a flag with no
/// effect is reported through `warn` (one line each, without position) and otherwise ignored.
NameFlags parse_name_flags(std::string_view def_name,
                           const std::function<void(const std::string&)>& warn);

/// The flag words, canonical spelling: the six maps, their ...mode variants, useCSG, arealight.
/// The value flags ior, refl and bumpscale (followed by a number) come last.
std::span<const std::string_view> flag_words();

/// The map flag of a slot ("difftex") and its mode variant ("difftexmode").
std::string_view map_flag(MapSlot s);
std::string map_mode_flag(MapSlot s);

} // namespace pips::scene
