// The common main of pileplan's programs: parse, run the chosen subcommand, map errors to the
// documented exit codes.
#pragma once

#include <functional>

#include "commands.h"

namespace pileplan::cli {

// `on_parse_error`, when given, runs instead of the usage message when the command line does
// not parse (pileplan hands such a line to pileplan-scene, which knows more options).
int run_main(CLI::App& app, const CommandTable& table, int argc, char** argv,
             const std::function<int()>& on_parse_error = {});

}  // namespace pileplan::cli
