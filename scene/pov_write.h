#pragma once
// Writing a compiled scene (WorldInput: what the renderer traces) as a POV-Ray 3.7 scene file,
// so that the baseline renderer of docs/pov-ray.md sees the same geometry, lights and camera.
//
// What is written: the triangles as mesh2 objects (one per material, with their vertex normals
// and texture coordinates), spheres, cylinders and boxes placed by a matrix, CSG trees as
// merge / difference / intersection (closed operand meshes get an inside_vector, so POV-Ray
// takes them as solids; open ones stay surfaces, as in pips), point, spot, directional and area
// lights, the pinhole camera, the ambient light and the background. Materials become POV-Ray
// textures: the diffuse colour or map as the pigment (uv_mapping image_map), ambient, diffuse,
// Blinn specular (roughness 1 / (128 shininess)), the mirror weight as reflection, transparency
// as the pigment's filter (tinted as pips tints refracted light) with an interior of the
// material's ior, bump maps as uv-mapped bump_map. Texture maps are written as PNG files from
// the textures the world holds: colour maps sRGB-encoded (the same 8-bit codes the scene read),
// bump maps linear.
//
// What POV-Ray cannot say the same way, approximated (docs/pov-ray.md): an ambient colour that a
// different map (or none) drives than the diffuse colour (POV-Ray's ambient multiplies the
// pigment: the ratio of the two means is written), specular colours (their mean), specular,
// transparency and shininess maps (left out), clamped texture wrapping (POV-Ray repeats), the
// orientation of bump maps (POV-Ray tilts image bump maps in a frame of its own, not along the
// texture's tangents; the strength is matched per texel), texture coordinates of analytic
// shapes (POV-Ray's own mappings), area lights that light their back side too.

#include <filesystem>
#include <string>
#include <vector>

#include "core/image/image.h"
#include "core/image/image_io.h"
#include "core/world.h"

namespace pips::scene {

struct PovOptions {
    /// Points along each edge of an area light (POV-Ray's area_light size; 2^n + 1 suits its
    /// adaptive sampling).
    int area_light_size = 9;
    /// POV-Ray's adaptive level for area lights: (2^level + 1)^2 first rays, refined where they
    /// disagree; negative: every point of the grid.
    int area_light_adaptive = 1;
    bool area_light_jitter = true;
    /// Diffuse and specular terms averaged over the light's points, as pips shades them (POV-Ray's
    /// area_illumination); off: shaded from the light's centre.
    bool area_illumination = true;
    /// Rays along one path at most: pips' --depth (bounces) plus the camera ray.
    int max_trace_level = 9;
    /// No ray of a weight below this (pips' --cutoff).
    float adc_bailout = 1.0f / 256.0f;
    /// Folder of the texture files, relative to the .pov file.
    std::string texture_folder = "textures";
};

/// A texture file the scene refers to: its path relative to the .pov file and its pixels.
struct PovTexture {
    std::string file;
    Image image;
    Encoding encoding = Encoding::srgb;
};

struct PovScene {
    std::string text; ///< the .pov file
    std::vector<PovTexture> textures;
};

/// The world as a POV-Ray scene (nothing written). Throws pips::Error for a world with no camera
/// frame (a zero forward or up vector).
PovScene pov_scene(const WorldInput& world, const PovOptions& options = {});

/// Writes dir/NAME.pov and its textures (under dir/options.texture_folder), each file through a
/// temporary file renamed into place; returns the .pov file's path. Throws pips::Error when a
/// file cannot be written.
std::filesystem::path write_pov(const WorldInput& world, const std::filesystem::path& dir,
                                const std::string& name, const PovOptions& options = {});

} // namespace pips::scene
