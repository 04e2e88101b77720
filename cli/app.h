#pragma once
// The pips command line as one object: every subcommand with its options (so tests can list
// them from the parser itself), and running it on argv with pips' exit codes.

#include <map>
#include <memory>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

namespace pips::cli {

struct CommandLine {
    CLI::App app{"pips: a SIMD packet ray tracer built to be measured", "pips"};
    std::map<CLI::App*, Run> commands; ///< each subcommand's body
};

/// The app with all subcommands registered.
std::unique_ptr<CommandLine> make_command_line();

/// Parses argv and runs the subcommand named. Exit codes: 0 success, 1 bad input or failed I/O
/// (pips::Error, out of memory), 2 bad arguments (CLI11's errors, raised while parsing or by a
/// command's own checks before any work). Every failure is one line on stderr.
int run_command_line(CommandLine& cl, int argc, char** argv);

} // namespace pips::cli
