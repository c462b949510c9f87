// Blind heuristic: 0 in goal states, otherwise the cheapest operator cost (admissible).
#pragma once

#include "heuristic.h"

namespace pileplan::planner::search {

class BlindHeuristic : public Heuristic {
 public:
  BlindHeuristic(const SearchTask& task, CostType costs);
  std::int64_t evaluate(const Word* s, std::vector<OpId>* preferred) override;
  bool admissible() const override { return true; }
  std::string name() const override { return "blind"; }

 private:
  const SearchTask* task_;
  std::int64_t min_cost_ = 0;
};

}  // namespace pileplan::planner::search
