// The planner's library facade: search a GroundTask for a plan under time and memory limits.
//
//   GroundTask task = instantiate(load_domain(d), load_problem(p, domain));
//   PlanResult r = plan(task, SearchOptions{.search = "astar-lmcut", .time_limit_seconds = 60});
//   if (r.status == PlanStatus::kSolved) std::cout << format_ipc_plan(task, r.plan);
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pileplan/planner/task.h"

namespace pileplan::planner {

enum class PlanStatus {
  kSolved,        // plan holds a plan
  kUnsolvable,    // proved: the reachable state space has no goal state
  kSearchFailed,  // an incomplete search ended without a plan and without a proof
  kTimeLimit,     // SearchOptions::time_limit_seconds reached
  kMemoryLimit,   // SearchOptions::memory_limit_mb reached, or an allocation failed
};

// "solved", "unsolvable", "search-failed", "time-limit", "memory-limit".
const char* to_string(PlanStatus status);
// The pileplan program's exit code for a status (include/pileplan/exit_codes.h).
int exit_code(PlanStatus status);

struct SearchOptions {
  // A search configuration, see parse_search_config() and docs/planner.md:
  // "lama" (default, satisficing: gbfs-ff+lmcount), "gbfs-ff+goalcount", "gbfs-ff",
  // "wastar-ff:w=2", "astar-lmcut", "astar-hmax", "blind", ...
  std::string search = "lama";
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  std::size_t memory_limit_mb = 0;  // 0: no limit
};

// A parsed search configuration.
struct SearchConfig {
  enum class Engine { kLazyGreedy, kEagerGreedy, kWeightedAStar, kAStar };
  Engine engine = Engine::kLazyGreedy;
  std::string heuristic = "ff";  // ff, add, max, lmcut, goalcount, blind; "ff+goalcount": several
  int weight = 1;                // weighted A*: f = g + weight * h
  bool preferred = true;         // use preferred operators if the heuristic has them
  std::string costs = "normal";  // heuristic's view of costs: normal, one, plusone
  int boost = 1000;              // priority boost of the preferred queue on progress
  bool reopen = true;            // eager engines: reopen closed states reached more cheaply
  // lmcount's landmarks: zg (Zhu-Givan) or rhw (RHW, as LAMA).
  std::string landmarks = "zg";
  std::string canonical;  // the configuration written back out in full
};

// Parses "ENGINE-HEURISTIC[+HEURISTIC...][:key=value,...]" or "blind". Engines: gbfs (lazy greedy),
// lazy-gbfs, eager-gbfs, wastar, astar. Keys: w, pref, costs, boost, reopen, landmarks. Throws
// pileplan::Error naming the bad part.
SearchConfig parse_search_config(const std::string& text);
// The configuration names the program accepts, for help texts.
std::vector<std::string> search_config_examples();

struct SearchStatistics {
  std::size_t expanded = 0;           // states whose successors were generated
  std::size_t generated = 0;          // successor states produced (duplicates included)
  std::size_t evaluated = 0;          // heuristic evaluations
  std::size_t reopened = 0;           // closed states reopened with a cheaper path
  std::size_t dead_ends = 0;          // states with h = infinity
  std::size_t registered = 0;         // distinct states stored
  std::int64_t initial_h = -1;        // h of the initial state; -1 infinite
  std::size_t peak_memory_bytes = 0;  // largest memory measured during search
  double setup_seconds = 0.0;         // building the successor generator and heuristic
  double search_seconds = 0.0;        // the search itself
};

struct PlanResult {
  PlanStatus status = PlanStatus::kSearchFailed;
  std::vector<std::size_t> plan;  // operator indices into GroundTask::operators, auxiliary too
  std::int64_t cost = 0;          // sum of the plan's operator costs
  bool optimal = false;           // proved optimal (admissible A*)
  std::string config;             // canonical configuration that ran
  SearchStatistics stats;
};

// The memory limit that scene planning uses when none is given: `fraction` of the machine's
// physical memory [MB], so that a search that cannot end (a pile no plan clears) stops with
// kMemoryLimit instead of being killed by the kernel. 0 when the size cannot be read.
inline constexpr double kDefaultMemoryFraction = 0.5;
std::size_t default_memory_limit_mb(double fraction = kDefaultMemoryFraction);

// Searches `task`. Never throws for search outcomes (limits, unsolvable); throws
// pileplan::Error for a bad configuration name or a malformed task. Reentrant: every call
// builds its own search structures and only reads `task`.
PlanResult plan(const GroundTask& task, const SearchOptions& options = {});

// The plan's steps as "(action arg ...)", auxiliary operators left out.
std::vector<std::string> plan_steps(const GroundTask& task, const std::vector<std::size_t>& plan);

// The goals no relaxed plan from the initial state reaches (deletes ignored, negative
// conditions as complement facts), as "(away box_3)" or "(not (on a b))", in goal order: why a
// task is relaxed-unsolvable. Empty when a relaxed plan exists.
std::vector<std::string> relaxed_unreachable_goals(const GroundTask& task);
// IPC plan text: one step per line, then "; cost = N (unit cost)" or "(general cost)".
std::string format_ipc_plan(const GroundTask& task, const std::vector<std::size_t>& plan);

}  // namespace pileplan::planner
