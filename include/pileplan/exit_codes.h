// Exit codes of the pileplan program, one table for every subcommand (see README).
#pragma once

namespace pileplan {

enum ExitCode : int {
  kExitOk = 0,             // success (a plan was found, a plan is valid, ...)
  kExitInternalError = 1,  // a bug: an unexpected exception
  kExitUsage = 2,          // bad command line
  kExitInputError = 3,     // unreadable or invalid input file (message names file and line/field)
  kExitPlanInvalid = 4,    // validate: the plan does not solve the task
  kExitToolMissing = 5,    // an external program (e.g. Graphviz dot) is not installed
  kExitInfeasible = 6,     // ik: no solution within tolerances; sim: a step out of reach
  kExitNoPile = 7,         // sim pile: no seed within --attempts gave a pile at rest
  kExitUnsolvable = 10,    // planner proved that no plan exists
  kExitSearchFailed = 11,  // incomplete search ended without a plan and without a proof
  kExitTimeLimit = 12,     // --time-limit reached
  kExitMemoryLimit = 13,   // --memory-limit reached
  kExitStepFailed = 14,    // sim execute/run: a plan step could not be executed in the world
  kExitLoopLimit = 15,     // sim run: --max-replans or --max-steps reached before the goal held
};

}  // namespace pileplan
