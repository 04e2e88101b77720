// pips cardgen: write one bent playing card with rounded corners, on a table, lit and framed,
// as FILE.iv and FILE.csg (docs/generators.md).

#include "scene/cardgen.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/output_paths.h"
#include "core/error.h"
#include "scene/iv_write.h"

namespace pips::cli {

namespace {

struct CardgenOptions {
    std::string output;
    scene::CardOptions card;
    bool quiet = false;
};

/// The card, a table under it, a light and a camera looking down at about 40 degrees.
scene::Description card_scene(const scene::CardOptions& card) {
    scene::Description d;
    scene::add_card(d, card);

    scene::Material felt;
    felt.name = "table";
    felt.diffuse = {0.08f, 0.3f, 0.12f};
    felt.ambient = felt.diffuse * 0.5f;
    d.materials.push_back(felt);
    scene::Mesh table;
    table.name = "table";
    const float cx = 0.5f * card.width, cy = 0.5f * card.height, r = 2.5f * card.height;
    const float z = -0.002f; // just under the card's lowest point (its centre, at z = 0)
    table.positions = {
        {cx - r, cy - r, z}, {cx + r, cy - r, z}, {cx + r, cy + r, z}, {cx - r, cy + r, z}};
    table.triangles = {{0, 1, 2}, {0, 2, 3}};
    table.triangle_materials = {std::uint32_t(d.materials.size() - 1),
                                std::uint32_t(d.materials.size() - 1)};
    d.meshes.push_back(table);

    scene::Light lamp;
    lamp.kind = scene::LightKind::point;
    lamp.name = "lamp";
    lamp.position = {cx - 8, cy - 12, 30};
    lamp.intensity = 0.9f;
    d.lights.push_back(lamp);

    scene::Camera cam;
    const Vec3 target = card.placement.point({cx, cy, 0});
    cam.position = target + Vec3{0, -0.85f, 0.75f} * (1.9f * card.height);
    cam.forward = scene::stable_unit(target - cam.position);
    const Vec3 up{0, 0, 1};
    cam.up = scene::stable_unit(up - cam.forward * dot(up, cam.forward));
    cam.height_angle = 0.6f;
    cam.aspect_ratio = 4.0f / 3.0f;
    cam.near_distance = 0.1f;
    cam.far_distance = 200;
    cam.focal_distance = length(target - cam.position);
    d.camera = cam;
    return d;
}

int run_cardgen(const CardgenOptions& o) {
    scene::Description d;
    try {
        d = card_scene(o.card);
    } catch (const Error& e) {
        // Sizes that only the generator can check are still bad arguments.
        throw CLI::ValidationError(e.what());
    }
    scene::save_scene(d, o.output);
    if (!o.quiet)
        std::cerr << "pips cardgen: wrote " << o.output << " and "
                  << scene::csg_path_for(o.output).string() << " (" << d.triangle_count()
                  << " triangles, " << d.csg_trees.size() << " CSG trees)\n";
    return 0;
}

} // namespace

Run add_cardgen(CLI::App& app) {
    auto o = std::make_shared<CardgenOptions>();
    CLI::App* cmd = app.add_subcommand(
        "cardgen", "Write a bent playing card with rounded corners as FILE.iv + FILE.csg");
    cmd->add_option("-o,--output", o->output, "The .iv file; the .csg file goes beside it")
        ->required()
        ->check(output_file_validator());
    cmd->add_option("--strips-x", o->card.strips_x, "Cells across the card")
        ->check(integer_in(1, 10000))
        ->capture_default_str();
    cmd->add_option("--strips-y", o->card.strips_y, "Cells along the card")
        ->check(integer_in(1, 10000))
        ->capture_default_str();
    cmd->add_option("--warp", o->card.warp,
                    "Scale of the seed's height field (corners rise 0.25 card widths at 1)")
        ->check(real_in(-10.0, 10.0))
        ->capture_default_str();
    cmd->add_option("--noise", o->card.noise, "Amplitude (cm) of seeded per-vertex noise")
        ->check(real_in(0.0, 1.0))
        ->capture_default_str();
    cmd->add_option("--seed", o->card.seed, "Seed of the noise")
        ->check(seed_value(32))
        ->capture_default_str();
    cmd->add_option("--corner-radius", o->card.corner_radius,
                    "Radius (cm) of the rounded corners; 0: square")
        ->check(real_in(0.0, 3.15))
        ->capture_default_str();
    cmd->add_option("--face", o->card.face_texture, "Texture of the face (difftex)");
    cmd->add_option("--back", o->card.back_texture, "Texture of the back (difftex)");
    cmd->add_option("--bump", o->card.bump_texture, "Bump map of the face (machine marks)");
    cmd->add_flag("-q,--quiet", o->quiet, "Say nothing on success");
    return [o] { return run_cardgen(*o); };
}

} // namespace pips::cli
