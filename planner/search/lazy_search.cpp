#include "lazy_search.h"

namespace pileplan::planner::search {

LazySearch::LazySearch(const SearchTask& task, const SuccessorGenerator& successors, Heuristic& h,
                       const SearchLimits& limits, const LazyOptions& options)
    : SearchEngine(task, successors, limits),
      h_(&h),
      options_(options),
      open_(options.preferred && h.supports_preferred() ? 2 : 1) {
  options_.preferred = options.preferred && h.supports_preferred();
}

PlanStatus LazySearch::search() {
  std::vector<OpId> preferred_ops;
  std::vector<OpId>* want = options_.preferred ? &preferred_ops : nullptr;
  std::vector<std::uint8_t> is_preferred(task_->num_operators(), 0);
  std::vector<OpId> ops;
  std::int64_t best_h = kInfinity;

  // The current state: registered, closed, about to be evaluated and expanded.
  StateId cur = register_state(kNoState, kNoOp).first;
  info_[cur].status = Status::kClosed;
  bool first = true;
  PlanStatus why;
  for (;;) {
    const Word* s = registry_.lookup(cur);
    if (task_->is_goal(s)) {
      extract_plan(cur);
      return PlanStatus::kSolved;
    }
    preferred_ops.clear();
    const std::int64_t h = h_->evaluate(s, want);
    ++stats_.evaluated;
    if (first) stats_.initial_h = h == kInfinity ? -1 : h;
    first = false;
    if (h == kInfinity) {
      info_[cur].status = Status::kDeadEnd;
      ++stats_.dead_ends;
    } else {
      info_[cur].h = h;
      if (h < best_h) {
        if (best_h != kInfinity && options_.preferred) open_.boost(1, options_.boost);
        best_h = h;
      }
      ++stats_.expanded;
      for (OpId op : preferred_ops) is_preferred[op] = 1;
      applicable(s, ops);
      for (OpId op : ops) {
        open_.push(0, h, 0, Entry{cur, op});
        if (is_preferred[op]) open_.push(1, h, 0, Entry{cur, op});
      }
      for (OpId op : preferred_ops) is_preferred[op] = 0;
    }
    // Next: the first popped entry whose successor is not closed yet.
    for (;;) {
      if (open_.empty()) return PlanStatus::kUnsolvable;
      if (limit_reached(why)) return why;
      const Entry e = open_.pop();
      const auto [id, fresh] = register_state(e.parent, e.op);
      ++stats_.generated;
      if (!fresh) continue;  // every registered state is closed (or a dead end)
      StateInfo& i = info_[id];
      i.g = info_[e.parent].g + task_->cost(e.op);
      i.parent = e.parent;
      i.op = e.op;
      i.status = Status::kClosed;
      cur = id;
      break;
    }
  }
}

}  // namespace pileplan::planner::search
