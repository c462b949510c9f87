#include "relaxation_heuristic.h"

#include <algorithm>
#include <bit>

namespace pileplan::planner::search {

RelaxationHeuristic::RelaxationHeuristic(const SearchTask& task, CostType costs)
    : task_(&task), costs_(costs) {
  const std::size_t n = task.num_facts();
  const auto& ops = task.task().operators;
  std::vector<FactId> pre;
  for (OpId i = 0; i < ops.size(); ++i) {
    const Operator& op = ops[i];
    std::vector<FactId> base;
    for (const Literal& l : op.precondition)
      if (l.value) base.push_back(l.fact);
    for (const Effect& e : op.effects) {
      if (!e.literal.value) continue;
      pre = base;
      for (const Literal& c : e.conditions)
        if (c.value) pre.push_back(c.fact);
      std::sort(pre.begin(), pre.end());
      pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
      // An effect that needs its own fact adds nothing in the relaxation.
      if (std::binary_search(pre.begin(), pre.end(), e.literal.fact)) continue;
      UnaryOperator u;
      u.pre_begin = static_cast<std::uint32_t>(pre_facts_.size());
      pre_facts_.insert(pre_facts_.end(), pre.begin(), pre.end());
      u.pre_end = static_cast<std::uint32_t>(pre_facts_.size());
      u.effect = e.literal.fact;
      u.op = i;
      u.base_cost = adjusted_cost(op.cost, costs);
      unary_.push_back(u);
    }
  }
  // Compressed "precondition of" lists, in unary-operator order.
  pre_of_begin_.assign(n + 1, 0);
  for (FactId f : pre_facts_) ++pre_of_begin_[f + 1];
  for (std::size_t f = 0; f < n; ++f) pre_of_begin_[f + 1] += pre_of_begin_[f];
  pre_of_.resize(pre_facts_.size());
  std::vector<std::uint32_t> fill(pre_of_begin_.begin(), pre_of_begin_.end() - 1);
  for (std::uint32_t u = 0; u < unary_.size(); ++u) {
    if (unary_[u].pre_begin == unary_[u].pre_end) no_pre_.push_back(u);
    for (std::uint32_t k = unary_[u].pre_begin; k < unary_[u].pre_end; ++k)
      pre_of_[fill[pre_facts_[k]]++] = u;
  }
  is_goal_.assign(n, 0);
  for (const Literal& l : task.task().goal)
    if (l.value && !is_goal_[l.fact]) {
      is_goal_[l.fact] = 1;
      goal_facts_.push_back(l.fact);
    }
  prop_cost_.assign(n, kInfinity);
  supporter_.assign(n, -1);
  unsatisfied_.resize(unary_.size());
  op_cost_.resize(unary_.size());
}

std::int64_t RelaxationHeuristic::explore(const Word* s, Aggregation agg) {
  std::fill(prop_cost_.begin(), prop_cost_.end(), kInfinity);
  std::fill(supporter_.begin(), supporter_.end(), -1);
  std::fill(op_cost_.begin(), op_cost_.end(), 0);
  for (std::size_t u = 0; u < unary_.size(); ++u)
    unsatisfied_[u] = static_cast<std::int32_t>(unary_[u].pre_end - unary_[u].pre_begin);
  queue_.clear();

  const std::size_t n = prop_cost_.size();
  for (std::size_t w = 0; w < task_->num_words(); ++w) {
    Word bits = s[w];
    while (bits) {
      const FactId f = static_cast<FactId>(w * 64 + std::countr_zero(bits));
      bits &= bits - 1;
      if (f >= n) break;
      prop_cost_[f] = 0;
      queue_.push(0, f);
    }
  }
  auto reach = [&](std::uint32_t u, std::int64_t cost) {
    const FactId e = unary_[u].effect;
    if (cost < prop_cost_[e]) {
      prop_cost_[e] = cost;
      supporter_[e] = static_cast<std::int32_t>(u);
      queue_.push(cost, e);
    }
  };
  for (std::uint32_t u : no_pre_) reach(u, unary_[u].base_cost);

  std::size_t goals_left = goal_facts_.size();
  while (!queue_.empty() && goals_left > 0) {
    const auto [c, f] = queue_.pop();
    if (c > prop_cost_[f]) continue;  // stale entry
    if (is_goal_[f] && --goals_left == 0) break;
    for (std::uint32_t k = pre_of_begin_[f]; k < pre_of_begin_[f + 1]; ++k) {
      const std::uint32_t u = pre_of_[k];
      if (agg == Aggregation::kSum)
        op_cost_[u] += c;
      else
        op_cost_[u] = std::max(op_cost_[u], c);
      if (--unsatisfied_[u] == 0) reach(u, op_cost_[u] + unary_[u].base_cost);
    }
  }
  std::int64_t total = 0;
  for (FactId g : goal_facts_) {
    if (prop_cost_[g] == kInfinity) return kInfinity;
    total = agg == Aggregation::kSum ? total + prop_cost_[g] : std::max(total, prop_cost_[g]);
  }
  return total;
}

}  // namespace pileplan::planner::search
