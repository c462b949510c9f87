// Lazy greedy best-first search (deferred evaluation, as in LAMA / Fast Downward's
// lazy_greedy): open entries are (parent, operator) pairs keyed by the parent's h; a successor
// is generated and evaluated only when its entry is popped. Successors reached by preferred
// operators also go into a second queue, alternated with the first and boosted whenever a new
// best h is found.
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
  LazySearch(const SearchTask& task, const SuccessorGenerator& successors, Heuristic& h,
             const SearchLimits& limits, const LazyOptions& options);

 private:
  PlanStatus search() override;
  std::size_t open_list_bytes() const override { return open_.memory_bytes(); }

  Heuristic* h_;
  LazyOptions options_;
  struct Entry {
    StateId parent;
    OpId op;
  };
  AlternationQueue<Entry> open_;
};

}  // namespace pileplan::planner::search
