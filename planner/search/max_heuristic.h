// h_max: the most expensive goal fact in the relaxation (admissible with the task's costs).
#pragma once

#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

class MaxHeuristic : public RelaxationHeuristic {
 public:
  using RelaxationHeuristic::RelaxationHeuristic;
  std::int64_t evaluate(const Word* s, std::vector<OpId>*) override {
    return explore(s, Aggregation::kMax);
  }
  bool admissible() const override { return costs_ == CostType::kNormal; }
  std::string name() const override { return "max"; }
};

}  // namespace pileplan::planner::search
