// A plan validator that checks IPC plan files against the lifted PDDL semantics directly,
// independent of the instantiator, so that it can catch instantiation bugs too.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pileplan/planner/pddl.h"

namespace pileplan::planner {

// One plan line "(action arg ...)", lower-cased.
struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  int line = 0;
  int column = 0;
};

// Parses an IPC plan: one "(action arg ...)" per line, ';' comments (the "; cost = N" trailer
// included), case-insensitive. Syntax errors throw pileplan::Error with file:line:col.
std::vector<PlanStep> parse_plan(const std::string& text, const std::string& file);

struct ValidationResult {
  bool valid = false;
  // 1-based number of the step that cannot be applied (unknown action, wrong arity, unknown
  // object, wrong type, false precondition); -1 when no step failed (the plan is valid, or all
  // steps apply but the goal does not hold).
  int failed_step = -1;
  // Why the plan is invalid, e.g. "step 3 (unstack a b): precondition (clear a) is false" or
  // "goal (on a b) is false after the last step"; empty when valid.
  std::string message;
  // Sum of the action costs of the steps that were applied (the whole plan when valid); with
  // no :metric minimize (total-cost) every step costs 1.
  std::int64_t cost = 0;
};

ValidationResult validate_plan(const Domain& domain, const Problem& problem,
                               const std::vector<PlanStep>& plan);

}  // namespace pileplan::planner
