#include "ff_heuristic.h"

#include <algorithm>

namespace pileplan::planner::search {

FFHeuristic::FFHeuristic(const SearchTask& task, CostType costs)
    : RelaxationHeuristic(task, costs),
      op_mark_(task.num_operators(), 0),
      prop_mark_(num_props(), 0) {}

std::int64_t FFHeuristic::evaluate(const Word* s, std::vector<OpId>* preferred) {
  relaxed_plan_.clear();
  if (explore(s, Aggregation::kSum) == kInfinity) return kInfinity;
  if (++epoch_ == 0) {  // wrapped: clear the marks once
    std::fill(op_mark_.begin(), op_mark_.end(), 0);
    std::fill(prop_mark_.begin(), prop_mark_.end(), 0);
    epoch_ = 1;
  }
  std::int64_t h = 0;
  stack_.assign(goal_facts_.begin(), goal_facts_.end());
  while (!stack_.empty()) {
    const FactId f = stack_.back();
    stack_.pop_back();
    if (prop_mark_[f] == epoch_) continue;
    prop_mark_[f] = epoch_;
    const std::int32_t su = supporter_[f];
    if (su < 0) continue;  // true in the state
    const RelaxedOperator& u = relaxed_[su];
    for (std::uint32_t k = u.pre_begin; k < u.pre_end; ++k) stack_.push_back(facts_[k]);
    if (op_mark_[u.op] != epoch_) {
      op_mark_[u.op] = epoch_;
      h += u.base_cost;  // the operator's adjusted cost
      relaxed_plan_.push_back(u.op);
      // The operator's own precondition: a conditional effect's relaxed operator has more.
      if (preferred && applicable_in_explored(u.op)) preferred->push_back(u.op);
    }
  }
  return h;
}

}  // namespace pileplan::planner::search
