// The heuristic interface every search engine reads: a value for a packed state and, for
// heuristics that have them, preferred operators.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "search_task.h"

namespace pileplan::planner::search {

inline constexpr std::int64_t kInfinity = std::numeric_limits<std::int64_t>::max();

// Which operator costs a heuristic counts. The search's g-values always use the real costs.
enum class CostType {
  kNormal,   // the task's costs
  kOne,      // every operator costs 1 (plan length)
  kPlusOne,  // cost + 1: like kNormal, but zero-cost operators are not free
};

class Heuristic {
 public:
  virtual ~Heuristic() = default;

  // h(s), or kInfinity when the heuristic proves `s` a dead end. When `preferred` is not null,
  // heuristics that support it append operators they recommend in `s` (all applicable in s;
  // possibly with duplicates).
  virtual std::int64_t evaluate(const Word* s, std::vector<OpId>* preferred) = 0;

  virtual bool supports_preferred() const { return false; }

  // Path-dependent heuristics (landmark count) keep what was reached on the way to each state:
  // a search that uses one reports the initial state and, for every state it registers anew,
  // the state and operator it came from, before evaluating it by id.
  virtual bool path_dependent() const { return false; }
  virtual void reached_initial(StateId, const Word*) {}
  virtual void reached_by(StateId /*parent*/, OpId, StateId /*child*/, const Word*) {}
  virtual std::int64_t evaluate_state(StateId, const Word* s, std::vector<OpId>* preferred) {
    return evaluate(s, preferred);
  }
  // Admissible for the task's real costs (only then may A* claim optimality).
  virtual bool admissible() const { return false; }
  virtual std::string name() const = 0;
};

// Operator cost under a cost type.
inline std::int64_t adjusted_cost(std::int64_t cost, CostType type) {
  switch (type) {
    case CostType::kOne:
      return 1;
    case CostType::kPlusOne:
      return cost + 1;
    case CostType::kNormal:
      break;
  }
  return cost;
}

// How landmark count finds its landmarks (landmark_graph.h): Zhu-Givan or RHW.
enum class LandmarkGenerator { kZhuGivan, kRHW };

// Builds a heuristic by name: "ff", "add", "max", "lmcut", "lmcount", "goalcount", "blind".
// `landmarks` only matters to "lmcount".
std::unique_ptr<Heuristic> make_heuristic(
    const std::string& name, const SearchTask& task, CostType costs,
    LandmarkGenerator landmarks = LandmarkGenerator::kZhuGivan);

}  // namespace pileplan::planner::search
