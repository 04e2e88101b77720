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

namespace {

/// The error line for a first word that is neither one of the app's own options nor a
/// subcommand, or "": for it CLI11 would say only that a subcommand is required, or print the
/// general help for "pips WORD --help" and exit 0.
std::string unknown_first_word(const CLI::App& app, const std::string& word) {
    if (word.rfind('-', 0) == 0) {
        const std::string name = word.substr(0, word.find('='));
        for (const CLI::Option* opt : app.get_options())
            if (opt->check_name(name)) return {};
        return "pips: unknown option " + shown(word) + " before the subcommand (see pips --help)";
    }
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
        if (sub->check_name(word)) return {};
        names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    return "pips: unknown subcommand " + shown(word) + " (subcommands: " + names + ")";
}

} // namespace

int run_command_line(CommandLine& cl, int argc, char** argv) {
    CLI::App& app = cl.app;
    if (argc > 1)
        if (const std::string error = unknown_first_word(app, argv[1]); !error.empty()) {
            std::cerr << error << "\n";
            return 2;
        }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) { // --help, --help-all, --version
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
        // The commands name what they were allocating (naming_allocation_failure) wherever the
        // need can be known; this is what is left.
        std::cerr << "pips: out of memory (an allocation failed outside the checked steps)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "pips: internal error: " << e.what() << "\n";
        return 1;
    }
}

} // namespace pips::cli
