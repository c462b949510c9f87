// The landmark-count heuristic of LAMA (Richter & Westphal 2010) over the Zhu-Givan or RHW
// landmarks of landmark_graph.h: the cost of the landmarks not yet reached on the path to a
// state, plus those reached but needed again (a goal that is false again, or one that must be
// true just before a landmark still to come). Path-dependent: what was reached is kept per
// state, as the search reports each state's path. Preferred operators: the applicable operators
// that achieve a landmark due next (all its predecessors reached) or needed again.
#pragma once

#include <algorithm>

#include "landmark_graph.h"
#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

class LandmarkCountHeuristic : public RelaxationHeuristic {
 public:
  // The search passes SearchConfig::landmarks; Zhu-Givan unless asked, as there.
  LandmarkCountHeuristic(const SearchTask& task, CostType costs,
                         LandmarkGenerator generator = LandmarkGenerator::kZhuGivan);

  // As if s were the initial state (the landmarks true in s are the ones reached).
  std::int64_t evaluate(const Word* s, std::vector<OpId>* preferred) override;
  std::int64_t evaluate_state(StateId id, const Word* s, std::vector<OpId>* preferred) override;
  bool path_dependent() const override { return true; }
  void reached_initial(StateId id, const Word* s) override;
  void reached_by(StateId parent, OpId op, StateId child, const Word* s) override;

  bool supports_preferred() const override { return true; }
  std::string name() const override { return "lmcount"; }
  const LandmarkGraph& graph() const { return graph_; }
  double generation_seconds() const { return generation_seconds_; }  // wall clock, for benchmarks

 private:
  // A landmark holds when one of its propositions does.
  bool holds(const Word* s, const Landmark& l) const {
    for (FactId p : l.props)
      if (prop_holds(s, p)) return true;
    return false;
  }
  // Everything ordered naturally or reasonably before l is in the reached set r.
  static bool predecessors_reached(const Word* r, const Landmark& l) {
    auto all = [&](const std::vector<std::uint32_t>& js) {
      return std::all_of(js.begin(), js.end(), [&](std::uint32_t j) { return test_fact(r, j); });
    };
    return all(l.before) && all(l.reasonable_before);
  }
  RhwInput rhw_input() const;
  Word* reached(StateId id);
  // The landmarks that hold in s, as a reached set: what the initial state starts with.
  void holding(const Word* s, Word* out) const;
  std::int64_t count(const Word* reached, const Word* s, std::vector<OpId>* preferred);

  LandmarkGraph graph_;
  double generation_seconds_ = 0;
  std::vector<std::int64_t> cost_;  // per landmark: its cheapest achiever's (adjusted) cost
  std::size_t words_ = 0;           // of a reached set
  std::vector<Word> reached_;       // words_ per state id
  std::vector<Word> scratch_;
  std::vector<std::uint8_t> needed_again_;
};

}  // namespace pileplan::planner::search
