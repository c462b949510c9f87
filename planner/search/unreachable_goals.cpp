#include "unreachable_goals.h"

#include "max_heuristic.h"
#include "search_task.h"

namespace pileplan::planner::search {

namespace {

// h_max's exploration, read out per goal proposition.
class Reachability : public MaxHeuristic {
 public:
  using MaxHeuristic::MaxHeuristic;

  std::vector<Literal> unreachable(const GroundTask& task, const Word* s) {
    std::vector<Literal> out;
    if (evaluate(s, nullptr) != kInfinity) return out;
    // A goal literal's proposition: the fact, or its complement (num_facts() + its index in
    // complemented_).
    for (const Literal& l : task.goal) {
      std::size_t p = l.fact;
      if (!l.value)
        for (std::size_t k = 0; k < complemented_.size(); ++k)
          if (complemented_[k] == l.fact) p = task.num_facts() + k;
      if (prop_cost_[p] == kInfinity) out.push_back(l);
    }
    return out;
  }
};

}  // namespace

std::vector<Literal> relaxed_unreachable_goals(const GroundTask& task) {
  const SearchTask st(task);
  Reachability r(st, CostType::kOne);
  return r.unreachable(task, st.initial_state().data());
}

}  // namespace pileplan::planner::search
