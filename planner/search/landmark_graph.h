// Fact landmarks of a task's delete relaxation, found in one of two ways:
// - as Zhu & Givan (2003) find them (the label propagation over the relaxed planning graph of
//   Fast Downward's lm_zg): a proposition's label holds what every relaxed path from the initial
//   state reaches before it. The goals' labels are the task's landmarks; the labels also order
//   them.
// - as Richter, Helmert & Westphal (2008) find them (LAMA, Fast Downward's lm_rhw): back-chaining
//   from the goals over the achievers that can apply before a landmark is first true, with
//   disjunctive landmarks (propositions of one predicate) and reasonable orderings.
// Landmarks are propositions of the relaxation, so "(supp b a) is false" can be one (complement
// atoms, relaxation_heuristic.h).
#pragma once

#include <cstdint>
#include <vector>

#include "relaxation_heuristic.h"

namespace pileplan::planner::search {

struct Landmark {
  FactId prop = 0;  // a fact, or a complement proposition (>= the task's fact count); props[0]
  // Sorted; more than one: a disjunctive landmark, reached when any of them holds (RHW only).
  std::vector<FactId> props;
  bool goal = false;     // a goal proposition
  bool initial = false;  // true in the initial state
  // Natural orderings: landmarks that every relaxed path reaches before this one (for RHW, the
  // natural and greedy-necessary parents; ZG lists the whole label).
  std::vector<std::uint32_t> before;
  // Greedy-necessary orderings: landmarks that are a precondition of every achiever of this
  // one, so true just before it is first made true (none for an initial landmark).
  std::vector<std::uint32_t> just_before;
  // Reasonable orderings (RHW only): landmarks that should be reached before this one, as
  // reaching this one first means making it true again later.
  std::vector<std::uint32_t> reasonable_before;
  // Relaxed operators (indices into the relaxation's operators) that add it (one of its
  // propositions) and can apply in the relaxation.
  std::vector<std::uint32_t> achievers;
};

struct LandmarkGraph {
  std::vector<Landmark> landmarks;  // ordered by propositions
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

// What RHW reads beyond the relaxation.
struct RhwInput {
  // Per proposition: its class for disjunctive landmarks (its predicate; complements have
  // classes of their own), -1 if it may not be part of one.
  std::vector<std::int32_t> disjunction_class;
  // Per task operator (RelaxedOperator::op): the propositions it makes false unconditionally
  // (the facts it deletes, the complements of the facts it adds), sorted. For interference.
  std::vector<std::vector<FactId>> falsified;
  // Per proposition: the complementary proposition (a fact's complement, a complement's fact),
  // -1 if it has none: the mutexes interference knows of.
  std::vector<std::int64_t> complement;
};

LandmarkGraph rhw_landmarks(std::size_t num_props,
                            const std::vector<RelaxationHeuristic::RelaxedOperator>& ops,
                            const std::vector<FactId>& facts, const std::vector<FactId>& initial,
                            const std::vector<FactId>& goals, const RhwInput& in);

}  // namespace pileplan::planner::search
