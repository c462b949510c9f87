// IPC plan output.
#include <sstream>

#include "pileplan/planner/planner.h"

namespace pileplan::planner {

std::vector<std::string> plan_steps(const GroundTask& task, const std::vector<std::size_t>& plan) {
  std::vector<std::string> steps;
  for (std::size_t op : plan)
    if (!task.operators.at(op).auxiliary) steps.push_back(task.operators[op].ipc_string());
  return steps;
}

std::string format_ipc_plan(const GroundTask& task, const std::vector<std::size_t>& plan) {
  std::ostringstream out;
  std::int64_t cost = 0;
  for (std::size_t op : plan) {
    const Operator& o = task.operators.at(op);
    if (o.auxiliary) continue;  // bookkeeping operators are not part of the plan
    out << o.ipc_string() << "\n";
    cost += task.uses_action_costs ? o.cost : 1;
  }
  out << "; cost = " << cost << (task.uses_action_costs ? " (general cost)" : " (unit cost)")
      << "\n";
  return out.str();
}

}  // namespace pileplan::planner
