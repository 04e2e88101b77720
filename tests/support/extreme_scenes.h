#pragma once
// Valid but extreme scenes, for "no NaN or inf reaches an image": degenerate and sliver
// triangles, spheres of radius 0 and 1e30, geometry near 1e30 and 1e-30, coincident CSG faces,
// a CSG tree 200 deep, area lights of zero and huge area, ior 1 and 10, clear solids, 1000
// lights, cameras inside solids. Each is a scene::Description built in code, the way the
// readers would fill one, for the renderer to show without a NaN or inf in any pixel.
//
// Catch2-free: the sanitizer executable (tests/fuzz/extreme_scenes_main.cpp) uses it too.

#include <filesystem>
#include <string>
#include <vector>

#include "core/render/render.h"
#include "scene/description.h"

namespace pips::test {

struct ExtremeScene {
    std::string name;
    std::string what; ///< one line: what makes it hard
    scene::Description description;
    /// Fraction of the pixels that must be brighter than black (some channel above 0) in a
    /// 32x24 render: 0 when the case makes no promise beyond finite pixels (say why where the
    /// scene is built).
    float min_lit_fraction = 0.0f;
};

/// Every extreme scene, in a fixed order. Scenes with texture maps read a small image that is
/// written into `scratch` (created if missing) the first time.
std::vector<ExtremeScene> extreme_scenes(const std::filesystem::path& scratch);

/// The scene of "coordinates_1e30" and "coordinates_1e-30" with every coordinate and size
/// multiplied by 2^exponent (97 and -103 for those two; 0 for the ordinary scene they are): a
/// floor, a sphere and a cube of size 2^exponent about 10 * 2^exponent on each axis, the camera
/// and a point light at that scale. Scaling by a power of two is exact, so the renders at every
/// exponent should match the one at 0.
ExtremeScene scaled_coordinates(int exponent);

/// How every extreme scene is rendered: 32x24, 1 to 16 samples per pixel and 4 + 16 area-light
/// rays (so the adaptive sampler and the area-light refinement both run), every AOV.
inline RenderSettings extreme_render_settings() {
    RenderSettings s;
    s.sampling.width = 32, s.sampling.height = 24;
    s.sampling.spp_min = 1, s.sampling.spp_max = 16;
    s.shadow_samples = 4, s.shadow_refine = 2;
    s.aovs = {"spp", "depth", "normal", "albedo", "cost"};
    return s;
}

/// The fraction of pixels of an RGB buffer (3 floats a pixel) with some channel above 0.
float lit_fraction(const std::vector<float>& rgb);

} // namespace pips::test
