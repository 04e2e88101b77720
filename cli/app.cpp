#include "cli/app.h"

#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "cli/numbers.h"
#include "core/error.h"

namespace pips::cli {

std::unique_ptr<CommandLine> make_command_line() {
    auto cl = std::make_unique<CommandLine>();
    CLI::App& app = cl->app;
    app.set_version_flag("--version", std::string("pips 0.1.0"));
    app.require_subcommand(1);
    const auto add = [&](Run (*make)(CLI::App&)) {
        const std::size_t before = app.get_subcommands({}).size();
        Run run = make(app);
        cl->commands[app.get_subcommands({})[before]] = std::move(run);
    };
    add(add_render);
    add(add_info);
    add(add_compare);
    add(add_card_art);
    add(add_cardgen);
    add(add_scenes);
    add(add_export);
    add(add_animate);
    return cl;
}

int run_command_line(CommandLine& cl, int argc, char** argv) {
    CLI::App& app = cl.app;
    // A first word that names no subcommand: CLI11 would say only that one is required, or
    // print the general help for "pips WORD --help" and exit 0.
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
        known |= argc > 1 && sub->check_name(argv[1]);
    }
    if (argc > 1 && argv[1][0] == '-') {
        const std::string first = std::string(argv[1]).substr(0, std::string(argv[1]).find('='));
        bool option = false;
        for (const CLI::Option* opt : app.get_options()) option |= opt->check_name(first);
        if (!option) {
            std::cerr << "pips: unknown option " << shown(argv[1])
                      << " before the subcommand (see pips --help)\n";
            return 2;
        }
    }
    if (argc > 1 && argv[1][0] != '-' && !known) {
        std::cerr << "pips: unknown subcommand " << shown(argv[1]) << " (subcommands: " << names
                  << ")\n";
        return 2;
    }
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
    } catch (const std::bad_alloc&) {
        std::cerr << "pips: out of memory while reading the command line\n";
        return 1;
    }
    try {
        for (auto& [sub, run] : cl.commands)
            if (sub->parsed()) return run();
        return 2;
    } catch (const CLI::Error& e) {
        // Settings that only the command can check, still before any work: bad arguments.
        std::cerr << "pips: " << e.what() << " (see pips --help)\n";
        return 2;
    } catch (const pips::Error& e) {
        std::cerr << "pips: " << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        // The commands name what they were allocating (OutOfMemory, a pips::Error) wherever the
        // need can be known; this is what is left.
        std::cerr << "pips: out of memory (an allocation failed outside the checked steps)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "pips: internal error: " << e.what() << "\n";
        return 1;
    }
}

} // namespace pips::cli
