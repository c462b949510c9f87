#include "relaxation_heuristic.h"

#include <algorithm>
#include <bit>

namespace pileplan::planner::search {

RelaxationHeuristic::RelaxationHeuristic(const SearchTask& task, CostType costs)
    : task_(&task), costs_(costs) {
  const std::size_t facts = task.num_facts();
  const auto& ops = task.task().operators;
  // Complement atoms, as Fast Downward's translator makes them: "f is false" is a proposition
  // of its own for every fact that some precondition, effect condition or goal needs false. A
  // delete of f adds it, the state has it where f is false. The relaxation then sees that
  // (not (supp y x)) is reached only by an operator that deletes (supp y x), and a task whose
  // negative preconditions can never hold has no relaxed plan: h = infinity.
  std::vector<std::int64_t> complement(facts, -1);
  auto note = [&](const Literal& l) {
    if (!l.value && complement[l.fact] < 0) {
      complement[l.fact] = static_cast<std::int64_t>(facts + complemented_.size());
      complemented_.push_back(l.fact);
    }
  };
  for (const Operator& op : ops) {
    for (const Literal& l : op.precondition) note(l);
    for (const Effect& e : op.effects)
      for (const Literal& c : e.conditions) note(c);
  }
  for (const Literal& l : task.task().goal) note(l);
  const std::size_t n = facts + complemented_.size();
  num_props_ = n;
  // A literal as a proposition: the fact, or its complement (none if it has no complement).
  auto prop = [&](const Literal& l) -> std::int64_t {
    return l.value ? static_cast<std::int64_t>(l.fact) : complement[l.fact];
  };
  auto add = [&](OpId i, std::vector<FactId> pre, std::vector<FactId> eff) {
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    std::sort(eff.begin(), eff.end());
    eff.erase(std::unique(eff.begin(), eff.end()), eff.end());
    // An effect that needs its own fact adds nothing in the relaxation.
    std::erase_if(eff, [&](FactId f) { return std::binary_search(pre.begin(), pre.end(), f); });
    if (eff.empty()) return;
    RelaxedOperator r;
    r.pre_begin = static_cast<std::uint32_t>(facts_.size());
    facts_.insert(facts_.end(), pre.begin(), pre.end());
    r.pre_end = r.eff_begin = static_cast<std::uint32_t>(facts_.size());
    facts_.insert(facts_.end(), eff.begin(), eff.end());
    r.eff_end = static_cast<std::uint32_t>(facts_.size());
    r.op = i;
    r.base_cost = adjusted_cost(ops[i].cost, costs);
    relaxed_.push_back(r);
  };
  for (OpId i = 0; i < ops.size(); ++i) {
    const Operator& op = ops[i];
    std::vector<FactId> base, adds;
    for (const Literal& l : op.precondition) base.push_back(static_cast<FactId>(prop(l)));
    op_pre_begin_.push_back(static_cast<std::uint32_t>(op_pre_.size()));
    op_pre_.insert(op_pre_.end(), base.begin(), base.end());
    for (const Effect& e : op.effects) {
      // An add adds the fact; a delete adds the fact's complement, where it has one.
      const std::int64_t p = prop(e.literal);
      if (p < 0) continue;
      if (e.conditions.empty()) {
        adds.push_back(static_cast<FactId>(p));
        continue;
      }
      std::vector<FactId> pre = base;
      for (const Literal& c : e.conditions) pre.push_back(static_cast<FactId>(prop(c)));
      add(i, std::move(pre), {static_cast<FactId>(p)});
    }
    add(i, base, std::move(adds));
  }
  op_pre_begin_.push_back(static_cast<std::uint32_t>(op_pre_.size()));
  // Groups of relaxed operators with equal preconditions and cost, numbered in the order of
  // their first member (a stable sort keeps the members in relaxed-operator order).
  std::vector<std::uint32_t> order(relaxed_.size());
  for (std::uint32_t u = 0; u < order.size(); ++u) order[u] = u;
  auto pre_less = [&](std::uint32_t a, std::uint32_t b) {
    const RelaxedOperator& x = relaxed_[a];
    const RelaxedOperator& y = relaxed_[b];
    if (x.base_cost != y.base_cost) return x.base_cost < y.base_cost;
    return std::lexicographical_compare(facts_.begin() + x.pre_begin, facts_.begin() + x.pre_end,
                                        facts_.begin() + y.pre_begin, facts_.begin() + y.pre_end);
  };
  std::stable_sort(order.begin(), order.end(), pre_less);
  // A group is a run of `order` [begin, end); its first member (the smallest index, the sort
  // being stable) is order[begin].
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    if (i == 0 || pre_less(order[i - 1], order[i])) runs.push_back({i, i});
    runs.back().second = i + 1;
  }
  std::sort(runs.begin(), runs.end(),
            [&](const auto& a, const auto& b) { return order[a.first] < order[b.first]; });
  groups_.resize(runs.size());
  std::vector<std::uint32_t> added(n, UINT32_MAX);  // group that already adds a proposition
  for (std::uint32_t g = 0; g < runs.size(); ++g) {
    const RelaxedOperator& first = relaxed_[order[runs[g].first]];
    Group& grp = groups_[g];
    grp.num_pre = static_cast<std::int32_t>(first.pre_end - first.pre_begin);
    grp.base_cost = first.base_cost;
    grp.eff_begin = static_cast<std::uint32_t>(group_eff_.size());
    for (std::uint32_t i = runs[g].first; i < runs[g].second; ++i) {
      const std::uint32_t u = order[i];
      for (std::uint32_t k = relaxed_[u].eff_begin; k < relaxed_[u].eff_end; ++k)
        if (added[facts_[k]] != g) {
          added[facts_[k]] = g;
          group_eff_.push_back({facts_[k], u});
        }
    }
    grp.eff_end = static_cast<std::uint32_t>(group_eff_.size());
  }
  // Compressed "precondition of" lists, in group order.
  pre_of_begin_.assign(n + 1, 0);
  for (std::uint32_t g = 0; g < groups_.size(); ++g) {
    const RelaxedOperator& r = relaxed_[order[runs[g].first]];
    for (std::uint32_t k = r.pre_begin; k < r.pre_end; ++k) ++pre_of_begin_[facts_[k] + 1];
  }
  for (std::size_t f = 0; f < n; ++f) pre_of_begin_[f + 1] += pre_of_begin_[f];
  pre_of_.resize(pre_of_begin_.back());
  std::vector<std::uint32_t> fill(pre_of_begin_.begin(), pre_of_begin_.end() - 1);
  for (std::uint32_t g = 0; g < groups_.size(); ++g) {
    const RelaxedOperator& r = relaxed_[order[runs[g].first]];
    if (r.pre_begin == r.pre_end) no_pre_.push_back(g);
    for (std::uint32_t k = r.pre_begin; k < r.pre_end; ++k) pre_of_[fill[facts_[k]]++] = g;
  }
  is_goal_.assign(n, 0);
  for (const Literal& l : task.task().goal) {
    const auto g = static_cast<FactId>(prop(l));
    if (!is_goal_[g]) {
      is_goal_[g] = 1;
      goal_facts_.push_back(g);
    }
  }
  prop_cost_.assign(n, kInfinity);
  supporter_.assign(n, -1);
  op_start_.resize(groups_.size());
  for (std::size_t g = 0; g < groups_.size(); ++g) op_start_[g].unsatisfied = groups_[g].num_pre;
  op_state_ = op_start_;
  std::uint32_t longest = 0;
  for (std::size_t f = 0; f < n; ++f)
    longest = std::max(longest, pre_of_begin_[f + 1] - pre_of_begin_[f]);
  ready_.resize(longest);
}

std::int64_t RelaxationHeuristic::explore(const Word* s, Aggregation agg) {
  std::fill(prop_cost_.begin(), prop_cost_.end(), kInfinity);
  std::fill(supporter_.begin(), supporter_.end(), -1);
  std::copy(op_start_.begin(), op_start_.end(), op_state_.begin());
  queue_.clear();

  const std::size_t n = task_->num_facts();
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
  // The complements of the facts the state lacks.
  for (std::size_t k = 0; k < complemented_.size(); ++k) {
    const FactId f = complemented_[k];
    if ((s[f / 64] >> (f % 64)) & 1) continue;
    prop_cost_[n + k] = 0;
    queue_.push(0, static_cast<FactId>(n + k));
  }
  auto reach = [&](std::uint32_t g, std::int64_t cost) {
    for (std::uint32_t k = groups_[g].eff_begin; k < groups_[g].eff_end; ++k) {
      const FactId e = group_eff_[k].prop;
      if (cost < prop_cost_[e]) {
        prop_cost_[e] = cost;
        supporter_[e] = static_cast<std::int32_t>(group_eff_[k].relaxed);
        queue_.push(cost, e);
      }
    }
  };
  for (std::uint32_t g : no_pre_) reach(g, groups_[g].base_cost);

  std::size_t goals_left = goal_facts_.size();
  while (!queue_.empty() && goals_left > 0) {
    const auto [c, f] = queue_.pop();
    if (c > prop_cost_[f]) continue;  // stale entry
    if (is_goal_[f] && --goals_left == 0) break;
    // Collected without a branch: whether a counter reaches zero is hard to predict.
    std::uint32_t num_ready = 0;
    for (std::uint32_t k = pre_of_begin_[f]; k < pre_of_begin_[f + 1]; ++k) {
      const std::uint32_t g = pre_of_[k];
      OpState& o = op_state_[g];
      if (agg == Aggregation::kSum)
        o.cost += c;
      else
        o.cost = std::max(o.cost, c);
      ready_[num_ready] = g;
      num_ready += --o.unsatisfied == 0;
    }
    for (std::uint32_t r = 0; r < num_ready; ++r)
      reach(ready_[r], op_state_[ready_[r]].cost + groups_[ready_[r]].base_cost);
  }
  std::int64_t total = 0;
  for (FactId g : goal_facts_) {
    if (prop_cost_[g] == kInfinity) return kInfinity;
    total = agg == Aggregation::kSum ? total + prop_cost_[g] : std::max(total, prop_cost_[g]);
  }
  return total;
}

}  // namespace pileplan::planner::search
