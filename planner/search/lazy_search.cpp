#include "lazy_search.h"

namespace pileplan::planner::search {

LazySearch::LazySearch(const SearchTask& task, const SuccessorGenerator& successors,
                       std::vector<Heuristic*> heuristics, const SearchLimits& limits,
                       const LazyOptions& options)
    : SearchEngine(task, successors, limits),
      h_(std::move(heuristics)),
      options_(options),
      open_(2 * h_.size()) {
  // Queue 2i holds heuristic i's successors, queue 2i+1 its preferred successors.
  // As in LAMA, every heuristic gets a preferred queue once one of them recommends operators.
  for (Heuristic* h : h_) has_preferred_.push_back(options.preferred && h->supports_preferred());
  options_.preferred = false;
  for (bool p : has_preferred_) options_.preferred = options_.preferred || p;
}

PlanStatus LazySearch::search() {
  std::vector<OpId> preferred_ops;
  std::vector<std::uint8_t> is_preferred(task_->num_operators(), 0);
  std::vector<OpId> ops;
  const std::size_t k = h_.size();
  std::vector<std::int64_t> best_h(k, kInfinity), h(k, 0);

  // The current state: registered, closed, about to be evaluated and expanded.
  StateId cur = register_state(kNoState, kNoOp).first;
  info_[cur].status = Status::kClosed;
  for (Heuristic* x : h_)
    if (x->path_dependent()) x->reached_initial(cur, registry_.lookup(cur));
  bool first = true;
  PlanStatus why;
  for (;;) {
    const Word* s = registry_.lookup(cur);
    if (task_->is_goal(s)) {
      extract_plan(cur);
      return PlanStatus::kSolved;
    }
    preferred_ops.clear();
    bool dead = false, progress = false;
    for (std::size_t i = 0; i < k && !dead; ++i) {
      h[i] = h_[i]->evaluate_state(cur, s, has_preferred_[i] ? &preferred_ops : nullptr);
      dead = h[i] == kInfinity;  // every heuristic here is safe: infinity proves a dead end
    }
    ++stats_.evaluated;
    if (first) stats_.initial_h = h[0] == kInfinity ? -1 : h[0];
    if (dead) {
      info_[cur].status = Status::kDeadEnd;
      ++stats_.dead_ends;
    } else {
      info_[cur].h = h[0];
      for (std::size_t i = 0; i < k; ++i) {
        if (h[i] < best_h[i]) {
          progress = progress || !first;
          best_h[i] = h[i];
        }
      }
      if (progress)
        for (std::size_t i = 0; i < k; ++i)
          if (options_.preferred) open_.boost(2 * i + 1, options_.boost);
      ++stats_.expanded;
      for (OpId op : preferred_ops) is_preferred[op] = 1;
      applicable(s, ops);
      for (OpId op : ops) {
        for (std::size_t i = 0; i < k; ++i) {
          open_.push(2 * i, h[i], 0, Entry{cur, op});
          if (is_preferred[op]) open_.push(2 * i + 1, h[i], 0, Entry{cur, op});
        }
      }
      for (OpId op : preferred_ops) is_preferred[op] = 0;
    }
    first = false;
    // Next: the first popped entry whose successor is not closed yet.
    for (;;) {
      if (open_.empty()) return PlanStatus::kUnsolvable;
      if (limit_reached(why)) return why;
      const Entry e = open_.pop();
      const auto [id, fresh] = register_state(e.parent, e.op);
      ++stats_.generated;
      // Every registered state is closed (or a dead end). A path-dependent heuristic keeps what
      // the first path to a state reached (Fast Downward intersects over later paths too).
      if (!fresh) continue;
      for (Heuristic* x : h_)
        if (x->path_dependent()) x->reached_by(e.parent, e.op, id, registry_.lookup(id));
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
