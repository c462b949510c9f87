// h_FF: the cost of a relaxed plan extracted from h_add's best supporters, each task operator
// counted once. Preferred operators are the relaxed plan's operators applicable in the state.
#pragma once

#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

class FFHeuristic : public RelaxationHeuristic {
 public:
  FFHeuristic(const SearchTask& task, CostType costs);
  std::int64_t evaluate(const Word* s, std::vector<OpId>* preferred) override;
  bool supports_preferred() const override { return true; }
  std::string name() const override { return "ff"; }

  // The operators of the last relaxed plan, in extraction order.
  const std::vector<OpId>& relaxed_plan() const { return relaxed_plan_; }

 private:
  std::vector<std::uint32_t> op_mark_, prop_mark_;  // == epoch_: marked in this evaluation
  std::uint32_t epoch_ = 0;
  std::vector<FactId> stack_;
  std::vector<OpId> relaxed_plan_;
};

}  // namespace pileplan::planner::search
