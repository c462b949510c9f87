// Eager best-first search: successors are evaluated when generated. With f = g + w*h it is
// A* (w = 1), weighted A* (w > 1) or, with f = h, greedy best-first search. Optional second
// open list of states reached by preferred operators, alternated with the regular one.
#pragma once

#include "open_list.h"
#include "search_engine.h"

namespace pileplan::planner::search {

struct EagerOptions {
  bool greedy = false;  // f = h instead of g + weight*h
  int weight = 1;
  bool reopen = true;
  bool preferred = false;
  int boost = 1000;
};

class EagerSearch : public SearchEngine {
 public:
  EagerSearch(const SearchTask& task, const SuccessorGenerator& successors, Heuristic& h,
              const SearchLimits& limits, const EagerOptions& options);

 private:
  PlanStatus search() override;
  std::size_t open_list_bytes() const override { return open_.memory_bytes(); }
  void push(StateId id, bool preferred);

  Heuristic* h_;
  EagerOptions options_;
  struct Entry {
    StateId id;
    std::int64_t g;  // g when pushed: stale entries are skipped
  };
  AlternationQueue<Entry> open_;
};

}  // namespace pileplan::planner::search
