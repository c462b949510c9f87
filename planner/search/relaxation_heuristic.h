// The shared base of the delete-relaxation heuristics (h_add, h_max, h_FF): the task's
// operators as relaxed operators (the unconditional adds of an operator form one relaxed
// operator with the operator's preconditions; each conditional add forms another, its
// conditions added to the preconditions). A fact needed false somewhere gets a complement
// proposition: negative literals become positive ones on it, deletes of the fact add it)
// and a generalised Dijkstra exploration that computes proposition costs under sum or max
// aggregation. Subclasses only aggregate the goal and, for FF, extract a plan.
#pragma once

#include <vector>

#include "bucket_queue.h"
#include "heuristic.h"

namespace pileplan::planner::search {

class RelaxationHeuristic : public Heuristic {
 public:
  RelaxationHeuristic(const SearchTask& task, CostType costs);

  std::size_t num_relaxed_operators() const { return relaxed_.size(); }
  // Facts and their complements: the propositions of the relaxation.
  std::size_t num_props() const { return num_props_; }

  // The fact that complement proposition p (>= the task's fact count) says is false.
  FactId complemented_fact(FactId p) const { return complemented_[p - task_->num_facts()]; }

  struct RelaxedOperator {
    std::uint32_t pre_begin = 0, pre_end = 0;  // into facts_
    std::uint32_t eff_begin = 0, eff_end = 0;  // into facts_
    OpId op = 0;                               // the task operator it comes from
    std::int64_t base_cost = 0;
  };

 protected:
  enum class Aggregation { kSum, kMax };

  // Whether proposition p (a fact, or a complement: p >= num_facts) holds in s.
  bool prop_holds(const Word* s, FactId p) const {
    return p < task_->num_facts() ? test_fact(s, p)
                                  : !test_fact(s, complemented_[p - task_->num_facts()]);
  }

  // Computes prop_cost_ and supporter_ from `s`. Returns the aggregated cost of the positive
  // goal facts (sum or max), or kInfinity if one is unreachable. Stops as soon as every goal
  // fact has its final cost.
  std::int64_t explore(const Word* s, Aggregation agg);

  bool in_state(FactId f) const { return prop_cost_[f] == 0 && supporter_[f] < 0; }

  // Whether task operator `op` is applicable in the state of the last explore(): its
  // precondition's propositions, read from the exploration's arrays (hot in the cache, where
  // the task's own operator records are not).
  bool applicable_in_explored(OpId op) const {
    for (std::uint32_t k = op_pre_begin_[op]; k < op_pre_begin_[op + 1]; ++k)
      if (!in_state(op_pre_[k])) return false;
    return true;
  }

  const SearchTask* task_;
  CostType costs_;
  std::vector<RelaxedOperator> relaxed_;
  std::vector<FactId> facts_;
  std::vector<FactId> goal_facts_;    // goal propositions (complements for negative goals)
  std::vector<FactId> complemented_;  // facts with a complement: proposition num_facts() + k
  std::size_t num_props_ = 0;

  // Results of the last explore().
  std::vector<std::int64_t> prop_cost_;
  std::vector<std::int32_t> supporter_;  // relaxed operator that gave prop_cost_, -1 if none

 private:
  // The exploration runs over groups of relaxed operators with the same preconditions and
  // cost (grounding makes many: a move's static "connected" preconditions are gone, so every
  // move from one place shares "at place"), each with one counter and the union of its
  // members' effects. That visits each (precondition, group) pair once instead of once per
  // operator. Effects keep the member that adds them first, so supporter_ still names a
  // relaxed operator.
  struct Group {
    std::uint32_t eff_begin = 0, eff_end = 0;  // into group_eff_
    std::int32_t num_pre = 0;
    std::int64_t base_cost = 0;
  };
  struct GroupEffect {
    FactId prop;
    std::uint32_t relaxed;  // the member relaxed operator that adds it
  };
  std::vector<Group> groups_;
  std::vector<GroupEffect> group_eff_;
  std::vector<std::uint32_t> pre_of_begin_;  // proposition -> groups with it as precondition
  std::vector<std::uint32_t> pre_of_;
  std::vector<std::uint32_t> no_pre_;        // groups without preconditions
  std::vector<std::uint32_t> op_pre_begin_;  // task operator -> its precondition's propositions
  std::vector<FactId> op_pre_;
  std::vector<std::uint8_t> is_goal_;
  // Per group, side by side so that a visit touches one cache line: the cost so far and the
  // preconditions still unreached. Reset from op_start_ by one copy per evaluation.
  struct OpState {
    std::int64_t cost = 0;
    std::int32_t unsatisfied = 0;
  };
  std::vector<OpState> op_state_, op_start_;
  std::vector<std::uint32_t> ready_;  // groups whose last precondition the current pop reached
  BucketQueue<FactId> queue_;
};

}  // namespace pileplan::planner::search
