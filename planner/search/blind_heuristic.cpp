#include "blind_heuristic.h"

#include <algorithm>

namespace pileplan::planner::search {

BlindHeuristic::BlindHeuristic(const SearchTask& task, CostType costs) : task_(&task) {
  bool first = true;
  for (const Operator& op : task.task().operators) {
    const std::int64_t c = adjusted_cost(op.cost, costs);
    min_cost_ = first ? c : std::min(min_cost_, c);
    first = false;
  }
}

std::int64_t BlindHeuristic::evaluate(const Word* s, std::vector<OpId>*) {
  return task_->is_goal(s) ? 0 : min_cost_;
}

}  // namespace pileplan::planner::search
