#include "scene/name_flags.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace pips::scene {

namespace {

// Index = MapSlot. The seed tracer's spelling.
constexpr std::string_view kMapFlags[kMapSlots] = {"difftex",  "ambtex",   "spectex",
                                                   "transmap", "shinymap", "bumpmap"};

constexpr std::string_view kAllFlags[] = {
    "difftex",     "ambtex",     "spectex",     "transmap",     "shinymap",     "bumpmap",
    "difftexmode", "ambtexmode", "spectexmode", "transmapmode", "shinymapmode", "bumpmapmode",
    "useCSG",      "arealight",  "ior",         "refl",         "bumpscale"};

struct ValueFlag {
    std::string_view prefix;
    float lo, hi;
    const char* meaning;
};
constexpr ValueFlag kIor{"ior", 1.0f, 10.0f, "index of refraction"};
constexpr ValueFlag kRefl{"refl", 0.0f, 1.0f, "reflectivity"};
constexpr ValueFlag kBumpScale{"bumpscale", 0.0f, 100.0f, "bump scale"};

bool starts_with_ci(std::string_view word, std::string_view prefix) {
    return word.size() >= prefix.size() && iequals(word.substr(0, prefix.size()), prefix);
}

bool all_digits(std::string_view w) {
    return !w.empty() &&
           std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// "1p5" -> 1.5: digits, optionally 'p' (the decimal point, which names cannot hold) and digits.
std::optional<float> parse_flag_number(std::string_view text) {
    const std::size_t p = text.find_first_of("pP");
    const std::string_view whole = text.substr(0, p);
    const std::string_view fraction = p == std::string_view::npos ? "" : text.substr(p + 1);
    if (!all_digits(whole) || (p != std::string_view::npos && !all_digits(fraction))) return {};
    std::string decimal(whole);
    if (!fraction.empty()) {
        decimal += '.';
        decimal += fraction;
    }
    float value = 0;
    const auto [end, ec] = std::from_chars(decimal.data(), decimal.data() + decimal.size(), value);
    if (ec != std::errc() || end != decimal.data() + decimal.size() || !std::isfinite(value))
        return {};
    return value;
}

} // namespace

std::span<const std::string_view> flag_words() {
    return kAllFlags;
}

std::string_view map_flag(MapSlot s) {
    return kMapFlags[int(s)];
}

std::string map_mode_flag(MapSlot s) {
    return std::string(kMapFlags[int(s)]) + "mode";
}

NameFlags parse_name_flags(std::string_view def_name,
                           const std::function<void(const std::string&)>& warn) {
    NameFlags flags;
    const std::string name_text = "DEF name " + in_quotes(def_name);
    auto note = [&](const std::string& canonical) {
        if (std::find(flags.found.begin(), flags.found.end(), canonical) != flags.found.end()) {
            if (warn) warn("flag '" + canonical + "' is repeated in " + name_text);
            return false;
        }
        flags.found.push_back(canonical);
        return true;
    };
    // Returns whether `word` is a flag (and applies it); reports nothing for a non-flag.
    auto apply = [&](std::string_view word) -> bool {
        for (int s = 0; s < kMapSlots; ++s) {
            const MapSlot slot = MapSlot(s);
            if (iequals(word, kMapFlags[s])) {
                if (note(std::string(kMapFlags[s]))) flags.maps |= std::uint8_t(1u << s);
                return true;
            }
            if (iequals(word, map_mode_flag(slot))) {
                // As in the seed, where the flag was found by substring, "difftexmode" implies
                // "difftex": the map is asked for and modulated.
                if (note(map_mode_flag(slot))) {
                    flags.maps |= std::uint8_t(1u << s);
                    flags.modulate |= std::uint8_t(1u << s);
                    if (warn && (slot == MapSlot::shininess || slot == MapSlot::bump))
                        warn("flag '" + map_mode_flag(slot) + "' in " + name_text +
                             " has no effect: " +
                             (slot == MapSlot::shininess
                                  ? "shininess maps always modulate"
                                  : "a bump map perturbs the normal, it has no decal mode"));
                }
                return true;
            }
        }
        if (iequals(word, "useCSG")) {
            if (note("useCSG")) flags.use_csg = true;
            return true;
        }
        if (iequals(word, "arealight")) {
            if (note("arealight")) flags.area_light = true;
            return true;
        }
        for (const ValueFlag* vf : {&kBumpScale, &kIor, &kRefl}) {
            if (!starts_with_ci(word, vf->prefix)) continue;
            const std::string_view rest = word.substr(vf->prefix.size());
            // "reflective" or "iorn" are not value flags with a bad number; leave them to the
            // unknown-word report unless the rest starts like a number.
            if (rest.empty() || !(rest[0] >= '0' && rest[0] <= '9')) continue;
            const std::optional<float> v = parse_flag_number(rest);
            if (!v) {
                if (warn)
                    warn("bad value in flag " + in_quotes(word) + " of " + name_text +
                         ": expected " + std::string(vf->prefix) +
                         " and a number written with 'p' for the point, "
                         "e.g. " +
                         std::string(vf->prefix) +
                         (vf == &kIor    ? "1p5"
                          : vf == &kRefl ? "0p8"
                                         : "0p02"));
                return true;
            }
            if (!(*v >= vf->lo && *v <= vf->hi)) {
                if (warn)
                    warn(std::string(vf->meaning) + " " + in_quotes(word) + " of " + name_text +
                         " is out of range [" + std::to_string(int(vf->lo)) + ", " +
                         std::to_string(int(vf->hi)) + "]; the flag is ignored");
                return true;
            }
            if (note(std::string(vf->prefix)))
                (vf == &kIor    ? flags.ior
                 : vf == &kRefl ? flags.reflectivity
                                : flags.bump_scale) = *v;
            return true;
        }
        return false;
    };

    bool first = true;
    std::size_t start = 0;
    while (start <= def_name.size()) {
        std::size_t end = def_name.find('_', start);
        if (end == std::string_view::npos) end = def_name.size();
        const std::string_view word = def_name.substr(start, end - start);
        start = end + 1;
        if (word.empty()) continue;
        if (first) {
            first = false;
            if (!apply(word)) flags.base = std::string(word);
            continue;
        }
        if (all_digits(word) || apply(word)) continue;
        if (warn)
            warn("unknown flag " + in_quotes(word) + " in " + name_text +
                 did_you_mean(word, kAllFlags) +
                 "; every word after the first is read as a flag (see docs/scene-format.md)");
    }
    return flags;
}

} // namespace pips::scene
