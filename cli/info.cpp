// pips info: statistics of a scene.

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "scene/builtin.h"

namespace pips::cli {

Run add_info(CLI::App& app) {
    auto scene_name = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("info", "Print statistics of a scene");
    cmd->add_option("scene", *scene_name,
                    "Built-in scene name (default: " + scene::builtin_names().front() + ")");
    return [scene_name] {
        const std::string name = scene_name->empty() ? scene::builtin_names().front() : *scene_name;
        const World w = scene::builtin_scene(name);
        const AABB b = w.geometry.bounds();
        std::printf("scene      %s\n", w.name.c_str());
        std::printf("triangles  %zu\n", w.triangle_material.size());
        std::printf("spheres    %zu\n", w.sphere_material.size());
        std::printf("cylinders  %zu\n", w.cylinder_material.size());
        std::printf("boxes      %zu\n", w.box_material.size());
        std::printf("materials  %zu\n", w.materials.size());
        std::printf("lights     %zu point\n", w.lights.size());
        std::printf("bounds     (%g, %g, %g) - (%g, %g, %g)\n", b.lo.x, b.lo.y, b.lo.z, b.hi.x,
                    b.hi.y, b.hi.z);
        const Camera& c = w.camera;
        std::printf("camera     at (%g, %g, %g) looking (%g, %g, %g), height angle %g deg\n",
                    c.position.x, c.position.y, c.position.z, c.forward.x, c.forward.y, c.forward.z,
                    c.height_angle * 57.29578f);
        return 0;
    };
}

} // namespace pips::cli
