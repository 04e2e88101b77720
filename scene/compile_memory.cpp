#include "scene/compile_memory.h"

#include <set>
#include <string>

#include "core/image/image_io.h"

namespace pips::scene {

namespace {

/// Per triangle: vertices, smooth normals and texture coordinates in the World (36 + 36 + 24),
/// its material, and the SAH build's references and nodes. Measured: a 4,000,002-triangle card
/// (pips cardgen --strips-x 1000 --strips-y 1000) renders in 1.46 GB at most against 1.09 GB
/// to read its description; 200 bytes a triangle covers the difference with room.
constexpr std::uint64_t kTriangle = 200;
/// Per shape (sphere, cylinder, box) or CSG node: its arrays and its share of the BVH.
constexpr std::uint64_t kShape = 256;
/// Per texel: three float planes with their mip pyramid (12 x 4/3) and the decoded float RGB
/// image they come from (12).
constexpr std::uint64_t kTexel = 16 + 12;

} // namespace

std::uint64_t compile_memory(const Description& d) {
    std::uint64_t bytes = std::uint64_t(d.triangle_count()) * kTriangle;
    bytes += std::uint64_t(d.shapes.size()) * kShape;
    for (const CsgTree& t : d.csg_trees) bytes += std::uint64_t(t.nodes.size()) * kShape;
    std::set<std::string> textures; // each file is loaded once (TextureCache)
    for (const Material& m : d.materials)
        for (const TextureMap& map : m.maps)
            if (!map.path.empty()) textures.insert(map.path);
    for (const std::string& path : textures) bytes += image_pixels(path) * kTexel;
    return bytes;
}

} // namespace pips::scene
