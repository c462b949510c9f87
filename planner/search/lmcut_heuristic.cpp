#include "lmcut_heuristic.h"

#include <algorithm>
#include <bit>

namespace pileplan::planner::search {

namespace {
// Compressed adjacency: for each prop, the ops listing it in [begin, end) of their range.
void build_index(std::size_t num_props, const std::vector<FactId>& facts,
                 const std::vector<std::pair<std::uint32_t, std::uint32_t>>& ranges,
                 std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& index) {
  begin.assign(num_props + 1, 0);
  for (const auto& [b, e] : ranges)
    for (std::uint32_t k = b; k < e; ++k) ++begin[facts[k] + 1];
  for (std::size_t p = 0; p < num_props; ++p) begin[p + 1] += begin[p];
  index.resize(begin.back());
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::uint32_t o = 0; o < ranges.size(); ++o)
    for (std::uint32_t k = ranges[o].first; k < ranges[o].second; ++k) index[fill[facts[k]]++] = o;
}
}  // namespace

LMCutHeuristic::LMCutHeuristic(const SearchTask& task, CostType costs)
    : task_(&task), costs_(costs) {
  const std::size_t n = task.num_facts();
  init_prop_ = static_cast<FactId>(n);
  goal_prop_ = static_cast<FactId>(n + 1);
  num_props_ = n + 2;
  auto add_op = [&](std::vector<FactId> pre, std::vector<FactId> eff, std::int64_t cost) {
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    std::sort(eff.begin(), eff.end());
    eff.erase(std::unique(eff.begin(), eff.end()), eff.end());
    std::erase_if(eff, [&](FactId f) { return std::binary_search(pre.begin(), pre.end(), f); });
    if (eff.empty()) return;
    if (pre.empty()) pre.push_back(init_prop_);
    RelaxedOp op;
    op.pre_begin = static_cast<std::uint32_t>(facts_.size());
    facts_.insert(facts_.end(), pre.begin(), pre.end());
    op.pre_end = op.eff_begin = static_cast<std::uint32_t>(facts_.size());
    facts_.insert(facts_.end(), eff.begin(), eff.end());
    op.eff_end = static_cast<std::uint32_t>(facts_.size());
    op.base_cost = cost;
    ops_.push_back(op);
  };
  for (const Operator& op : task.task().operators) {
    std::vector<FactId> pre, eff;
    for (const Literal& l : op.precondition)
      if (l.value) pre.push_back(l.fact);
    for (const Effect& e : op.effects)
      if (e.literal.value) eff.push_back(e.literal.fact);
    add_op(std::move(pre), std::move(eff), adjusted_cost(op.cost, costs));
  }
  std::vector<FactId> goal;
  for (const Literal& l : task.task().goal)
    if (l.value) goal.push_back(l.fact);
  add_op(std::move(goal), {goal_prop_}, 0);

  std::vector<std::pair<std::uint32_t, std::uint32_t>> pres, effs;
  for (const RelaxedOp& op : ops_) {
    pres.emplace_back(op.pre_begin, op.pre_end);
    effs.emplace_back(op.eff_begin, op.eff_end);
  }
  build_index(num_props_, facts_, pres, pre_of_begin_, pre_of_);
  build_index(num_props_, facts_, effs, ach_begin_, ach_);
  cost_.resize(ops_.size());
  unsat_.resize(ops_.size());
  pcf_.resize(ops_.size());
  in_cut_.assign(ops_.size(), 0);
  hmax_.resize(num_props_);
  goal_zone_.resize(num_props_);
  reached_.resize(num_props_);
}

void LMCutHeuristic::add_state_props(const Word* s, std::vector<FactId>& out) const {
  const std::size_t n = task_->num_facts();
  for (std::size_t w = 0; w < task_->num_words(); ++w) {
    Word bits = s[w];
    while (bits) {
      const FactId f = static_cast<FactId>(w * 64 + std::countr_zero(bits));
      bits &= bits - 1;
      if (f < n) out.push_back(f);
    }
  }
  out.push_back(init_prop_);
}

void LMCutHeuristic::compute_hmax(const Word* s) {
  std::fill(hmax_.begin(), hmax_.end(), kInfinity);
  for (std::size_t o = 0; o < ops_.size(); ++o)
    unsat_[o] = static_cast<std::int32_t>(ops_[o].pre_end - ops_[o].pre_begin);
  queue_.clear();
  stack_.clear();
  add_state_props(s, stack_);
  for (FactId p : stack_) {
    hmax_[p] = 0;
    queue_.push(0, p);
  }
  while (!queue_.empty()) {
    const auto [c, p] = queue_.pop();
    if (c > hmax_[p]) continue;
    // No early stop at the goal: the cut needs every reachable operator's choice function.
    for (std::uint32_t k = pre_of_begin_[p]; k < pre_of_begin_[p + 1]; ++k) {
      const std::uint32_t o = pre_of_[k];
      if (--unsat_[o] != 0) continue;
      // Popped in cost order, the last precondition reached has the largest h_max.
      pcf_[o] = p;
      const std::int64_t nc = c + cost_[o];
      for (std::uint32_t e = ops_[o].eff_begin; e < ops_[o].eff_end; ++e) {
        const FactId q = facts_[e];
        if (nc < hmax_[q]) {
          hmax_[q] = nc;
          queue_.push(nc, q);
        }
      }
    }
  }
}

// After the cut's costs were lowered, h_max values can only fall. Propagate the decreases from
// the cut's effects instead of recomputing from scratch (as Fast Downward's LM-cut does): an
// operator's value changes only when its cost or its largest precondition falls.
void LMCutHeuristic::update_hmax() {
  queue_.clear();
  auto lower = [&](std::uint32_t o) {
    const std::int64_t nc = hmax_[pcf_[o]] + cost_[o];
    for (std::uint32_t e = ops_[o].eff_begin; e < ops_[o].eff_end; ++e) {
      const FactId q = facts_[e];
      if (nc < hmax_[q]) {
        hmax_[q] = nc;
        queue_.push(nc, q);
      }
    }
  };
  for (std::uint32_t o : cut_) lower(o);
  while (!queue_.empty()) {
    const auto [c, p] = queue_.pop();
    if (c > hmax_[p]) continue;
    for (std::uint32_t k = pre_of_begin_[p]; k < pre_of_begin_[p + 1]; ++k) {
      const std::uint32_t o = pre_of_[k];
      if (unsat_[o] != 0 || pcf_[o] != p) continue;
      // p was the largest precondition and fell: the largest may now be another one.
      FactId best = p;
      for (std::uint32_t i = ops_[o].pre_begin; i < ops_[o].pre_end; ++i)
        if (hmax_[facts_[i]] > hmax_[best]) best = facts_[i];
      pcf_[o] = best;
      lower(o);
    }
  }
}

std::int64_t LMCutHeuristic::evaluate(const Word* s, std::vector<OpId>*) {
  for (std::size_t o = 0; o < ops_.size(); ++o) cost_[o] = ops_[o].base_cost;
  compute_hmax(s);
  if (hmax_[goal_prop_] == kInfinity) return kInfinity;
  std::int64_t h = 0;
  while (hmax_[goal_prop_] != 0) {
    // Goal zone: props from which the goal is reached through zero-cost operators along their
    // precondition choice functions.
    std::fill(goal_zone_.begin(), goal_zone_.end(), 0);
    stack_.assign(1, goal_prop_);
    goal_zone_[goal_prop_] = 1;
    while (!stack_.empty()) {
      const FactId p = stack_.back();
      stack_.pop_back();
      for (std::uint32_t k = ach_begin_[p]; k < ach_begin_[p + 1]; ++k) {
        const std::uint32_t o = ach_[k];
        if (cost_[o] != 0 || unsat_[o] != 0) continue;
        const FactId q = pcf_[o];
        if (!goal_zone_[q]) {
          goal_zone_[q] = 1;
          stack_.push_back(q);
        }
      }
    }
    // Forward from the state: operators whose choice is reached and that add a goal-zone prop
    // form the cut.
    std::fill(reached_.begin(), reached_.end(), 0);
    stack_.clear();
    add_state_props(s, stack_);
    for (FactId p : stack_) reached_[p] = 1;
    cut_.clear();
    while (!stack_.empty()) {
      const FactId p = stack_.back();
      stack_.pop_back();
      for (std::uint32_t k = pre_of_begin_[p]; k < pre_of_begin_[p + 1]; ++k) {
        const std::uint32_t o = pre_of_[k];
        if (unsat_[o] != 0 || pcf_[o] != p) continue;
        for (std::uint32_t e = ops_[o].eff_begin; e < ops_[o].eff_end; ++e) {
          const FactId q = facts_[e];
          if (goal_zone_[q]) {
            if (!in_cut_[o]) {
              in_cut_[o] = 1;
              cut_.push_back(o);
            }
          } else if (!reached_[q]) {
            reached_[q] = 1;
            stack_.push_back(q);
          }
        }
      }
    }
    std::int64_t m = kInfinity;
    for (std::uint32_t o : cut_) m = std::min(m, cost_[o]);
    // A non-empty cut of positive-cost operators always exists while h_max(goal) > 0.
    if (cut_.empty() || m <= 0) break;
    h += m;
    for (std::uint32_t o : cut_) {
      cost_[o] -= m;
      in_cut_[o] = 0;
    }
    update_hmax();
  }
  for (std::uint32_t o : cut_) in_cut_[o] = 0;
  return h;
}

}  // namespace pileplan::planner::search
