// Handing a command line to another of pileplan's programs, installed beside the running one.
#pragma once

namespace pileplan::cli {

// Runs the program `name` from the running program's directory with argv[1..] (execv: it
// replaces this process). Returns only when it cannot be run: says so on stderr and returns
// kExitToolMissing.
int run_program_beside(const char* name, int argc, char** argv);

}  // namespace pileplan::cli
