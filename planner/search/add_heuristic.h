// h_add: the sum of the relaxed costs of the goal facts (informative, not admissible).
#pragma once

#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

class AddHeuristic : public RelaxationHeuristic {
 public:
  using RelaxationHeuristic::RelaxationHeuristic;
  std::int64_t evaluate(const Word* s, std::vector<OpId>*) override {
    return explore(s, Aggregation::kSum);
  }
  std::string name() const override { return "add"; }
};

}  // namespace pileplan::planner::search
