// The goal facts the delete relaxation never reaches from the initial state: why a task is
// relaxed-unsolvable, for people ("(away box_3) is never reached").
#pragma once

#include <vector>

#include "pileplan/planner/task.h"

namespace pileplan::planner::search {

// Goal literals (positive and negative) of `task` that no relaxed plan from the initial state
// achieves, in goal order; empty when a relaxed plan exists.
std::vector<Literal> relaxed_unreachable_goals(const GroundTask& task);

}  // namespace pileplan::planner::search
