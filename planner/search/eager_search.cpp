#include "eager_search.h"

namespace pileplan::planner::search {

EagerSearch::EagerSearch(const SearchTask& task, const SuccessorGenerator& successors, Heuristic& h,
                         const SearchLimits& limits, const EagerOptions& options)
    : SearchEngine(task, successors, limits),
      h_(&h),
      options_(options),
      open_(options.preferred && h.supports_preferred() ? 2 : 1) {
  options_.preferred = options.preferred && h.supports_preferred();
}

void EagerSearch::push(StateId id, bool preferred) {
  const StateInfo& i = info_[id];
  // Ties on f are broken towards lower h (closer to the goal), then FIFO.
  const std::int64_t f = options_.greedy ? i.h : i.g + options_.weight * i.h;
  const std::int64_t tie = options_.greedy ? 0 : i.h;
  open_.push(0, f, tie, Entry{id, i.g});
  if (preferred) open_.push(1, f, tie, Entry{id, i.g});
}

PlanStatus EagerSearch::search() {
  std::vector<OpId> preferred_ops;
  std::vector<OpId>* want = options_.preferred ? &preferred_ops : nullptr;
  std::vector<std::uint8_t> is_preferred(task_->num_operators(), 0);
  std::vector<OpId> ops;

  const StateId init = register_state(kNoState, kNoOp).first;
  const std::int64_t h0 = h_->evaluate(registry_.lookup(init), nullptr);
  ++stats_.evaluated;
  stats_.initial_h = h0 == kInfinity ? -1 : h0;
  if (h0 == kInfinity) {
    ++stats_.dead_ends;
    return PlanStatus::kUnsolvable;
  }
  info_[init].h = h0;
  info_[init].status = Status::kOpen;
  push(init, false);
  std::int64_t best_h = h0;

  PlanStatus why;
  while (!open_.empty()) {
    if (limit_reached(why)) return why;
    const Entry e = open_.pop();
    StateInfo& cur = info_[e.id];
    if (cur.status == Status::kClosed || e.g != cur.g) continue;  // stale
    cur.status = Status::kClosed;
    const Word* s = registry_.lookup(e.id);
    if (task_->is_goal(s)) {
      extract_plan(e.id);
      return PlanStatus::kSolved;
    }
    ++stats_.expanded;
    if (want) {
      // Preferred operators are not stored per state: recompute them for the expanded state.
      preferred_ops.clear();
      h_->evaluate(s, want);
      for (OpId op : preferred_ops) is_preferred[op] = 1;
    }
    applicable(s, ops);
    const std::int64_t g = cur.g;
    for (OpId op : ops) {
      const auto [id, fresh] = register_state(e.id, op);
      ++stats_.generated;
      StateInfo& succ = info_[id];
      const std::int64_t g2 = g + task_->cost(op);
      if (fresh) {
        succ.h = h_->evaluate(registry_.lookup(id), nullptr);
        ++stats_.evaluated;
        if (succ.h == kInfinity) {
          succ.status = Status::kDeadEnd;
          ++stats_.dead_ends;
          continue;
        }
        succ.g = g2;
        succ.parent = e.id;
        succ.op = op;
        succ.status = Status::kOpen;
        if (succ.h < best_h) {
          best_h = succ.h;
          if (options_.preferred) open_.boost(1, options_.boost);
        }
        push(id, is_preferred[op]);
      } else if (succ.status != Status::kDeadEnd && g2 < succ.g) {
        if (succ.status == Status::kClosed) {
          if (!options_.reopen) continue;
          ++stats_.reopened;
        }
        succ.g = g2;
        succ.parent = e.id;
        succ.op = op;
        succ.status = Status::kOpen;
        push(id, is_preferred[op]);
      }
    }
    if (want)
      for (OpId op : preferred_ops) is_preferred[op] = 0;
  }
  return PlanStatus::kUnsolvable;
}

}  // namespace pileplan::planner::search
