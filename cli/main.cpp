// pips: the command line (cli/app.h). Exit codes: 0 success, 1 bad input or failed I/O, 2 bad
// arguments.

#include "cli/app.h"

int main(int argc, char** argv) {
    const auto command_line = pips::cli::make_command_line();
    return pips::cli::run_command_line(*command_line, argc, argv);
}
