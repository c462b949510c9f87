// The common part of every search engine: the state registry, per-state bookkeeping, limit
// checks, statistics and plan extraction. Engines implement search().
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "heuristic.h"
#include "pileplan/planner/planner.h"
#include "state_registry.h"
#include "successor_generator.h"

namespace pileplan::planner::search {

struct SearchLimits {
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  std::size_t memory_limit_bytes = 0;  // 0: none
};

class SearchEngine {
 public:
  SearchEngine(const SearchTask& task, const SuccessorGenerator& successors,
               const SearchLimits& limits);
  virtual ~SearchEngine() = default;

  // Runs the search once. Catches std::bad_alloc and reports it as the memory limit.
  PlanStatus run();

  const std::vector<OpId>& plan() const { return plan_; }
  std::int64_t plan_cost() const { return plan_cost_; }
  const SearchStatistics& stats() const { return stats_; }

 protected:
  enum class Status : std::uint8_t { kNew, kOpen, kClosed, kDeadEnd };
  struct StateInfo {
    std::int64_t g = 0;
    std::int64_t h = 0;
    StateId parent = kNoState;
    OpId op = kNoOp;
    Status status = Status::kNew;
  };

  virtual PlanStatus search() = 0;
  virtual std::size_t open_list_bytes() const = 0;

  // Registers the successor of `parent` under `op` (or the initial state when parent is
  // kNoState). Grows info_ for new states. Returns the id and whether it was new.
  std::pair<StateId, bool> register_state(StateId parent, OpId op);

  // True when a limit is reached; `why` then says which. Cheap: call once per expansion.
  bool limit_reached(PlanStatus& why);

  // Fills plan_ and plan_cost_ from parent pointers.
  void extract_plan(StateId goal);

  // Appends the operators applicable in `s` to `out` (cleared first).
  void applicable(const Word* s, std::vector<OpId>& out) const {
    out.clear();
    successors_->applicable(s, out);
  }

  const SearchTask* task_;
  const SuccessorGenerator* successors_;
  SearchLimits limits_;
  StateRegistry registry_;
  std::vector<StateInfo> info_;
  SearchStatistics stats_;
  std::vector<OpId> plan_;
  std::int64_t plan_cost_ = 0;

 private:
  std::size_t memory_bytes() const;
  std::chrono::steady_clock::time_point start_;
  std::vector<Word> scratch_;
  std::uint64_t checks_ = 0;
};

}  // namespace pileplan::planner::search
