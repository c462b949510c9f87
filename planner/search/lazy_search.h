// Lazy greedy best-first search (deferred evaluation, as in LAMA / Fast Downward's
// lazy_greedy): open entries are (parent, operator) pairs keyed by the parent's h; a successor
// is generated and evaluated only when its entry is popped. Successors reached by preferred
// operators also go into a second queue, alternated with the first and boosted whenever a new
// best h is found. Several heuristics may be given (e.g. FF and goal count, as LAMA combines FF
// with landmarks): each gets its own queues, all alternated, and progress on any of them boosts
// the preferred queues.
#pragma once

#include "open_list.h"
#include "search_engine.h"

namespace pileplan::planner::search {

struct LazyOptions {
  bool preferred = true;
  int boost = 1000;
};

class LazySearch : public SearchEngine {
 public:
  LazySearch(const SearchTask& task, const SuccessorGenerator& successors,
             std::vector<Heuristic*> heuristics, const SearchLimits& limits,
             const LazyOptions& options);

 private:
  PlanStatus search() override;
  std::size_t open_list_bytes() const override { return open_.memory_bytes(); }

  std::vector<Heuristic*> h_;
  std::vector<bool> has_preferred_;  // per heuristic: it has a preferred queue
  LazyOptions options_;
  struct Entry {
    StateId parent;
    OpId op;
  };
  AlternationQueue<Entry> open_;
};

}  // namespace pileplan::planner::search
