// Fact landmarks of a task's delete relaxation, as Zhu & Givan (2003) find them (the label
// propagation over the relaxed planning graph of Fast Downward's lm_zg): a proposition's label
// holds what every relaxed path from the initial state reaches before it. The goals' labels
// are the task's landmarks; the labels also order them. Landmarks are propositions of the
// relaxation, so "(supp b a) is false" can be one (complement atoms, relaxation_heuristic.h).
#pragma once

#include <cstdint>
#include <vector>

#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

struct Landmark {
  FactId prop = 0;       // a fact, or a complement proposition (>= the task's fact count)
  bool goal = false;     // a goal proposition
  bool initial = false;  // true in the initial state
  // Natural orderings: landmarks that every relaxed path reaches before this one.
  std::vector<std::uint32_t> before;
  // Greedy-necessary orderings: landmarks that are a precondition of every achiever of this
  // one, so true just before it is first made true (none for an initial landmark).
  std::vector<std::uint32_t> just_before;
  // Relaxed operators (indices into the relaxation's operators) that add it.
  std::vector<std::uint32_t> achievers;
};

struct LandmarkGraph {
  std::vector<Landmark> landmarks;  // ordered by proposition
  bool relaxed_solvable = true;     // false: a goal is unreachable even in the relaxation
};

// `ops` over `facts` (each operator's preconditions and adds as ranges into it) with
// `num_props` propositions; `initial` the propositions true at the start, `goals` the goal
// propositions.
LandmarkGraph zhu_givan_landmarks(std::size_t num_props,
                                  const std::vector<RelaxationHeuristic::RelaxedOperator>& ops,
                                  const std::vector<FactId>& facts,
                                  const std::vector<FactId>& initial,
                                  const std::vector<FactId>& goals);

}  // namespace pileplan::planner::search
