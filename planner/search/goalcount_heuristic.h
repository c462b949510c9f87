// Goal-count heuristic: the number of goal literals not yet satisfied (not admissible in
// general; cheap, for tests and as a baseline).
#pragma once

#include "heuristic.h"

namespace pileplan::planner::search {

class GoalCountHeuristic : public Heuristic {
 public:
  explicit GoalCountHeuristic(const SearchTask& task) : task_(&task) {}
  std::int64_t evaluate(const Word* s, std::vector<OpId>*) override {
    std::int64_t n = 0;
    for (const Literal& l : task_->task().goal) n += holds(s, l) ? 0 : 1;
    return n;
  }
  std::string name() const override { return "goalcount"; }

 private:
  const SearchTask* task_;
};

}  // namespace pileplan::planner::search
