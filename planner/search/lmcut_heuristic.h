// LM-cut (Helmert & Domshlak 2009): repeatedly compute h_max, find a cut of operators
// separating the state from the goal in the justification graph, add its cheapest cost and
// subtract that from the cut's operators. Admissible, and much stronger than h_max.
// Conditional effects are relaxed to unconditional ones (conditions dropped), which keeps
// the estimate admissible; negative literals are ignored as in every relaxation here.
#pragma once

#include <vector>

#include "bucket_queue.h"
#include "heuristic.h"

namespace pileplan::planner::search {

class LMCutHeuristic : public Heuristic {
 public:
  LMCutHeuristic(const SearchTask& task, CostType costs);
  std::int64_t evaluate(const Word* s, std::vector<OpId>* preferred) override;
  bool admissible() const override { return costs_ == CostType::kNormal; }
  std::string name() const override { return "lmcut"; }

 private:
  struct RelaxedOp {
    std::uint32_t pre_begin, pre_end, eff_begin, eff_end;  // into facts_
    std::int64_t base_cost;
  };
  void compute_hmax(const Word* s);
  void update_hmax();
  void add_state_props(const Word* s, std::vector<FactId>& out) const;

  const SearchTask* task_;
  CostType costs_;
  std::size_t num_props_ = 0;  // task facts + init prop + goal prop
  FactId init_prop_ = 0, goal_prop_ = 0;
  std::vector<RelaxedOp> ops_;
  std::vector<FactId> facts_;
  std::vector<std::uint32_t> pre_of_begin_, pre_of_;  // prop -> ops with it as precondition
  std::vector<std::uint32_t> ach_begin_, ach_;        // prop -> ops adding it

  // Per evaluation.
  std::vector<std::int64_t> cost_;   // remaining operator costs
  std::vector<std::int64_t> hmax_;   // per prop
  std::vector<std::int32_t> unsat_;  // per op
  std::vector<FactId> pcf_;          // per op: precondition with the largest h_max
  std::vector<std::uint8_t> goal_zone_, reached_, in_cut_;
  std::vector<FactId> stack_;
  std::vector<std::uint32_t> cut_;
  BucketQueue<FactId> queue_;
};

}  // namespace pileplan::planner::search
