// Checks a plan against a ground task by simulating it: every operator's precondition holds
// when it is applied, and the goal holds at the end. The ground task is the determinised one the
// planner searched (safe variants included), where the lifted validator cannot be used.
#pragma once

#include <string>
#include <vector>

#include "pileplan/planner/task.h"

namespace pileplan::planner {

struct GroundValidation {
  bool valid = false;
  int failed_step = -1;  // 1-based; -1 when no step failed (the goal may still be false)
  std::string message;
  std::int64_t cost = 0;
};

GroundValidation validate_ground_plan(const GroundTask& task, const std::vector<std::size_t>& plan);

}  // namespace pileplan::planner
