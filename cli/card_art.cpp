// pips card-art: write the generated card and table textures (scene/card_art.h) as PNG files.

#include "scene/card_art.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/numbers.h"
#include "cli/output_paths.h"
#include "core/error.h"
#include "core/image/image_io.h"
#include "core/io/memory.h"
#include "scene/card_textures.h"

namespace pips::cli {

namespace {

struct CardArtOptions {
    std::string dir;
    int width = 630;
    int height = 880;
    int table_size = 1024;
    std::uint32_t seed = 1;
    bool quiet = false;
};

} // namespace

Run add_card_art(CLI::App& app) {
    auto o = std::make_shared<CardArtOptions>();
    CLI::App* cmd = app.add_subcommand(
        "card-art", "Write the generated card faces, back, emboss bump map and table textures "
                    "as PNG files into a folder");
    cmd->add_option("dir", o->dir, "Folder to write into (created if missing)")
        ->required()
        ->check(output_folder_validator());
    cmd->add_option("-W,--width", o->width, "Card texture width in pixels")
        ->check(integer_in(63, 16384))
        ->capture_default_str();
    cmd->add_option("-H,--height", o->height, "Card texture height in pixels")
        ->check(integer_in(88, 16384))
        ->capture_default_str();
    cmd->add_option("--table-size", o->table_size, "Side of the square felt and wood textures")
        ->check(integer_in(16, 16384))
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Seed of the emboss, felt and wood noise")
        ->check(seed_value(32))
        ->capture_default_str();
    cmd->add_flag("-q,--quiet", o->quiet, "Print nothing on success");
    return [o] {
        const auto start = std::chrono::steady_clock::now();
        // Each texture is drawn in float RGB (12 bytes a pixel) and encoded to 8-bit RGB (3
        // more), one at a time; twice that leaves room for the PNG encoder's own buffers.
        const std::uint64_t card_pixels = std::uint64_t(o->width) * std::uint64_t(o->height);
        const std::uint64_t table_pixels =
            std::uint64_t(o->table_size) * std::uint64_t(o->table_size);
        require_memory("drawing " + std::to_string(o->width) + "x" + std::to_string(o->height) +
                           " card and " + std::to_string(o->table_size) + "x" +
                           std::to_string(o->table_size) + " table textures",
                       2 * 15 * std::max(card_pixels, table_pixels));
        make_output_folder(o->dir);
        const std::filesystem::path dir(o->dir);
        auto out = [&](const std::string& name) { return (dir / (name + ".png")).string(); };
        const scene::CardArtSize size{o->width, o->height};
        const scene::Font& font = scene::card_font();
        int files = 0;
        for (scene::Suit suit :
             {scene::Suit::spades, scene::Suit::hearts, scene::Suit::diamonds, scene::Suit::clubs})
            for (int rank = 1; rank <= 13; ++rank) {
                const scene::CardId card{rank, suit};
                write_png(scene::card_face(card, font, size), out(scene::card_code(card)));
                ++files;
            }
        write_png(scene::card_back(size), out("back"));
        write_png(scene::bump_map_for_png(scene::machine_marks(size, o->seed)), out("marks"));
        write_png(scene::felt_texture(o->table_size, o->seed), out("felt"));
        write_png(scene::wood_texture(o->table_size, o->seed), out("wood"));
        files += 4;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!o->quiet)
            std::printf("pips card-art: wrote %d textures (%dx%d cards, %dx%d table) to %s in "
                        "%.2f s\n",
                        files, o->width, o->height, o->table_size, o->table_size, o->dir.c_str(),
                        seconds);
        return 0;
    };
}

} // namespace pips::cli
