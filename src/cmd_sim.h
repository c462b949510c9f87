// The subcommand group `pileplan sim` (the physics simulation): each member registers itself
// on the group from its own file.
#pragma once

#include "commands.h"

namespace pileplan::cli {

void register_sim_pile(CLI::App& sim, CommandTable& table);   // cmd_sim.cpp
void register_sim_truth(CLI::App& sim, CommandTable& table);  // cmd_sim.cpp
void register_sim_run(CLI::App& sim, CommandTable& table);    // cmd_sim_run.cpp: execute, run
void register_sim_bench(CLI::App& sim, CommandTable& table);  // cmd_sim_bench.cpp

}  // namespace pileplan::cli
