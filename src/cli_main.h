// The common main of pileplan's programs: parse, run the chosen subcommand, map errors to the
// documented exit codes.
#pragma once

#include "commands.h"

namespace pileplan::cli {

int run_main(CLI::App& app, const CommandTable& table, int argc, char** argv);

}  // namespace pileplan::cli
