#include "pileplan/planner/ground_validate.h"

namespace pileplan::planner {

namespace {
bool holds(const std::vector<bool>& s, const std::vector<Literal>& lits, const GroundTask& task,
           std::string* why) {
  for (const Literal& l : lits)
    if (l.fact >= s.size() || s[l.fact] != l.value) {
      if (why)
        *why = (l.value ? "" : "(not ") +
               (l.fact < task.fact_names.size() ? task.fact_names[l.fact] : "?") +
               (l.value ? "" : ")") + " is false";
      return false;
    }
  return true;
}
}  // namespace

GroundValidation validate_ground_plan(const GroundTask& task,
                                      const std::vector<std::size_t>& plan) {
  GroundValidation r;
  std::vector<bool> s(task.num_facts(), false);
  for (FactId f : task.initial)
    if (f < s.size()) s[f] = true;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    if (plan[k] >= task.operators.size()) {
      r.failed_step = static_cast<int>(k + 1);
      r.message = "step " + std::to_string(k + 1) + ": no such operator";
      return r;
    }
    const Operator& op = task.operators[plan[k]];
    std::string why;
    if (!holds(s, op.precondition, task, &why)) {
      r.failed_step = static_cast<int>(k + 1);
      r.message = "step " + std::to_string(k + 1) + " " + op.ipc_string() + ": precondition " + why;
      return r;
    }
    // Effect conditions read the state before the step; deletes first, then adds.
    std::vector<Literal> fired;
    for (const Effect& e : op.effects)
      if (holds(s, e.conditions, task, nullptr)) fired.push_back(e.literal);
    for (const Literal& l : fired)
      if (!l.value) s[l.fact] = false;
    for (const Literal& l : fired)
      if (l.value) s[l.fact] = true;
    r.cost += op.cost;
  }
  std::string why;
  if (!holds(s, task.goal, task, &why)) {
    r.message = "the goal is not reached: " + why;
    return r;
  }
  r.valid = true;
  r.message = "plan valid, cost " + std::to_string(r.cost);
  return r;
}

}  // namespace pileplan::planner
