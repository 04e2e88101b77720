#pragma once
// Material: what a surface reflects and transmits, Inventor's Material node plus the seed
// tracer's index of refraction and mirror weight.

#include <optional>

#include "core/math/vec3.h"

namespace pips {

/// Inventor's Material fields that the renderer shades with (defaults are Inventor's).
struct Material {
    Vec3 ambient{0.2f, 0.2f, 0.2f};
    Vec3 diffuse{0.8f, 0.8f, 0.8f};
    Vec3 specular{0, 0, 0}; ///< also weights the mirror reflection, as in the seed tracer
    Vec3 emissive{0, 0, 0};
    float shininess = 0.2f;    ///< Inventor's 0..1; the Phong exponent is 128 * shininess
    float transparency = 0.0f; ///< 0 opaque .. 1 clear: the refracted ray's weight
    float ior = 1.5f;          ///< index of refraction of the solid's inside
    /// The mirror ray's weight when it is not the specular colour (the reflN name flag).
    std::optional<Vec3> reflectivity;

    Vec3 mirror_weight() const { return reflectivity ? *reflectivity : specular; }
    /// The colour the surface filters light by, refracted or on its way to a light: the diffuse
    /// colour scaled so its largest channel is 1 (white for a black diffuse colour), so that the
    /// transparency alone says how much of the dominant colour passes.
    Vec3 filter_colour() const {
        const float top = max_component(diffuse);
        return top > 0.0f ? diffuse * (1.0f / top) : Vec3{1, 1, 1};
    }
    /// What passes through the surface: the filter colour times the transparency (0: opaque).
    Vec3 passed() const {
        return transparency > 0.0f ? filter_colour() * transparency : Vec3{0, 0, 0};
    }
};

} // namespace pips
