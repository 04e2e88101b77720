#pragma once
// The pips subcommands: each registers its options on the app and runs after parsing.

#include <functional>

#include <CLI/CLI.hpp>

namespace pips::cli {

/// A subcommand's body; returns the process exit code. pips::Error thrown from it is reported by
/// main as one line and exit code 1.
using Run = std::function<int()>;

Run add_render(CLI::App& app);
Run add_info(CLI::App& app);
Run add_compare(CLI::App& app);
Run add_card_art(CLI::App& app);
Run add_cardgen(CLI::App& app);
Run add_scenes(CLI::App& app);
Run add_export(CLI::App& app);
Run add_animate(CLI::App& app);

} // namespace pips::cli
