// pips: the command line. Exit codes: 0 success, 1 bad input or failed I/O, 2 bad arguments.

#include <cstdio>
#include <exception>
#include <iostream>
#include <map>

#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
    CLI::App app{"pips: a SIMD packet ray tracer built to be measured", "pips"};
    app.set_version_flag("--version", std::string("pips 0.1.0"));
    app.require_subcommand(1);
    std::map<CLI::App*, pips::cli::Run> commands;
    auto add = [&](pips::cli::Run (*make)(CLI::App&)) {
        const std::size_t before = app.get_subcommands({}).size();
        pips::cli::Run run = make(app);
        commands[app.get_subcommands({})[before]] = std::move(run);
    };
    add(pips::cli::add_render);
    add(pips::cli::add_info);
    add(pips::cli::add_compare);
    add(pips::cli::add_card_art);
    add(pips::cli::add_cardgen);
    add(pips::cli::add_scenes);
    add(pips::cli::add_export);
    add(pips::cli::add_animate);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "pips: " << e.what() << " (see pips --help)\n";
        return 2;
    }
    try {
        for (auto& [sub, run] : commands) {
            if (sub->parsed()) return run();
        }
        return 2;
    } catch (const CLI::Error& e) {
        // Settings that only the command can check, still before any work: bad arguments.
        std::cerr << "pips: " << e.what() << " (see pips --help)\n";
        return 2;
    } catch (const pips::Error& e) {
        std::cerr << "pips: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "pips: internal error: " << e.what() << "\n";
        return 1;
    }
}
