#include "scene/builtin.h"

#include <algorithm>

#include "core/error.h"
#include "scene/card_textures.h"
#include "scene/compile.h"
#include "scene/seed_scenes.h"

namespace pips::scene {

namespace {

/// Adds the quad a, b, c, d (counter-clockwise seen from its front) as two triangles.
void add_quad(WorldInput& w, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
              int material) {
    w.geometry.triangles.push_back({a, b, c});
    w.geometry.triangles.push_back({a, c, d});
    w.triangle_material.insert(w.triangle_material.end(), 2, material);
}

void add_sphere(WorldInput& w, const Vec3& centre, float radius, int material) {
    w.geometry.spheres.push_back({Affine::translate(centre), radius});
    w.sphere_material.push_back(material);
}

int add_material(WorldInput& w, const pips::Material& m) {
    w.materials.push_back(m);
    return int(w.materials.size()) - 1;
}

pips::Material matte(const Vec3& colour) {
    pips::Material m;
    m.diffuse = colour;
    m.ambient = colour * 0.1f;
    return m;
}

/// A few spheres on a checkered triangle floor under two point lights: small, fast, and it
/// shows shadows, a mirror, specular highlights and shared triangle edges at a glance.
World test_scene(bvh::BuildReport* report) {
    WorldInput w;
    w.name = "test";
    const int light_tile = add_material(w, matte({0.75f, 0.75f, 0.72f}));
    const int dark_tile = add_material(w, matte({0.12f, 0.14f, 0.18f}));
    pips::Material red = matte({0.7f, 0.08f, 0.06f});
    red.specular = {0.3f, 0.3f, 0.3f};
    red.shininess = 0.4f;
    const int red_id = add_material(w, red);
    pips::Material mirror = matte({0.05f, 0.05f, 0.05f});
    mirror.specular = {0.85f, 0.85f, 0.85f};
    mirror.shininess = 0.9f;
    const int mirror_id = add_material(w, mirror);
    const int blue_id = add_material(w, matte({0.1f, 0.25f, 0.7f}));
    pips::Material gold = matte({0.6f, 0.45f, 0.1f});
    gold.specular = {0.5f, 0.4f, 0.15f};
    gold.shininess = 0.6f;
    const int gold_id = add_material(w, gold);

    // Floor: 10 x 10 tiles of 1 x 1, y = 0, 200 triangles sharing edges and vertices.
    const int tiles = 10;
    for (int i = 0; i < tiles; ++i) {
        for (int j = 0; j < tiles; ++j) {
            const float x0 = float(i - tiles / 2), z0 = float(j - tiles / 2);
            add_quad(w, {x0, 0, z0}, {x0, 0, z0 + 1}, {x0 + 1, 0, z0 + 1}, {x0 + 1, 0, z0},
                     (i + j) % 2 ? light_tile : dark_tile);
        }
    }
    add_sphere(w, {-1.3f, 1.0f, 0.0f}, 1.0f, mirror_id);
    add_sphere(w, {1.0f, 0.7f, 0.6f}, 0.7f, red_id);
    add_sphere(w, {0.2f, 0.35f, 1.9f}, 0.35f, blue_id);
    add_sphere(w, {2.2f, 0.45f, -1.2f}, 0.45f, gold_id);

    w.lights.push_back({{4.0f, 6.0f, 4.0f}, {0.75f, 0.72f, 0.68f}});
    w.lights.push_back({{-5.0f, 4.0f, 2.0f}, {0.25f, 0.28f, 0.35f}});
    w.ambient_light = {1, 1, 1};
    w.background = {0.55f, 0.65f, 0.8f};
    w.camera = pips::Camera::look_at({0.5f, 2.6f, 6.5f}, {0.2f, 0.6f, 0.0f}, {0, 1, 0}, 0.785398f);
    return build_world(std::move(w), {}, report);
}

} // namespace

const std::vector<std::string>& builtin_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n = {"test"};
        for (const std::string& s : seed_scene_names()) n.push_back(s);
        return n;
    }();
    return names;
}

std::string builtin_summary(const std::string& name) {
    if (name == "test") return "four spheres on a checkered floor of 200 triangles, two lights";
    return seed_scene_summary(name);
}

World builtin_scene(const std::string& name, bvh::BuildReport* report) {
    if (name == "test") return test_scene(report);
    const auto& seeds = seed_scene_names();
    if (std::find(seeds.begin(), seeds.end(), name) != seeds.end())
        return compile_scene(seed_scene(name, texture_dir()), {}, report);
    if (name == "bendcard")
        throw Error("'bendcard' is an animation of " + std::to_string(kBendcardFrames) +
                    " frames, not a still: pips animate bendcard -o DIR renders its frames");
    std::string known;
    for (const std::string& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown scene '" + name + "' (built-in scenes: " + known + ")");
}

} // namespace pips::scene
