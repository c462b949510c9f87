// plan(): builds the search components for a configuration and runs them.
#include "pileplan/planner/planner.h"

#include <unistd.h>

#include <algorithm>

#include <chrono>

#include "pileplan/exit_codes.h"
#include "search/eager_search.h"
#include "search/heuristic.h"
#include "search/lazy_search.h"
#include "search/unreachable_goals.h"

namespace pileplan::planner {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kUnsolvable:
      return "unsolvable";
    case PlanStatus::kSearchFailed:
      return "search-failed";
    case PlanStatus::kTimeLimit:
      return "time-limit";
    case PlanStatus::kMemoryLimit:
      return "memory-limit";
  }
  return "unknown";
}

int exit_code(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return kExitOk;
    case PlanStatus::kUnsolvable:
      return kExitUnsolvable;
    case PlanStatus::kSearchFailed:
      return kExitSearchFailed;
    case PlanStatus::kTimeLimit:
      return kExitTimeLimit;
    case PlanStatus::kMemoryLimit:
      return kExitMemoryLimit;
  }
  return kExitInternalError;
}

std::size_t default_memory_limit_mb(double fraction) {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0 || !(fraction > 0)) return 0;
  const double mb = static_cast<double>(pages) * static_cast<double>(page) / (1024.0 * 1024.0);
  return static_cast<std::size_t>(mb * std::min(fraction, 1.0));
}

PlanResult plan(const GroundTask& task, const SearchOptions& options) {
  using namespace search;
  const SearchConfig config = parse_search_config(options.search);
  PlanResult result;
  result.config = config.canonical;
  const auto t0 = std::chrono::steady_clock::now();
  SearchLimits limits;
  limits.time_limit_seconds = options.time_limit_seconds;
  limits.memory_limit_bytes = options.memory_limit_mb * std::size_t{1024} * 1024;
  try {
    const SearchTask stask(task);
    const SuccessorGenerator successors(stask);
    const CostType costs = config.costs == "one"       ? CostType::kOne
                           : config.costs == "plusone" ? CostType::kPlusOne
                                                       : CostType::kNormal;
    std::vector<std::unique_ptr<Heuristic>> hs;
    for (std::size_t pos = 0; pos <= config.heuristic.size();) {
      std::size_t end = config.heuristic.find('+', pos);
      if (end == std::string::npos) end = config.heuristic.size();
      hs.push_back(make_heuristic(
          config.heuristic.substr(pos, end - pos), stask, costs,
          config.landmarks == "rhw" ? LandmarkGenerator::kRHW : LandmarkGenerator::kZhuGivan));
      pos = end + 1;
    }
    Heuristic& h = *hs.front();
    const double setup =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    limits.time_limit_seconds -= setup;
    std::unique_ptr<SearchEngine> engine;
    using Engine = SearchConfig::Engine;
    if (config.engine == Engine::kLazyGreedy) {
      std::vector<Heuristic*> list;
      for (const auto& x : hs) list.push_back(x.get());
      engine = std::make_unique<LazySearch>(stask, successors, list, limits,
                                            LazyOptions{config.preferred, config.boost});
    } else {
      EagerOptions eo;
      eo.greedy = config.engine == Engine::kEagerGreedy;
      eo.weight = config.engine == Engine::kAStar ? 1 : config.weight;
      eo.reopen = config.reopen;
      eo.preferred = config.preferred;
      eo.boost = config.boost;
      engine = std::make_unique<EagerSearch>(stask, successors, h, limits, eo);
    }
    result.status = setup >= options.time_limit_seconds ? PlanStatus::kTimeLimit : engine->run();
    result.stats = engine->stats();
    result.stats.setup_seconds = setup;
    if (result.status == PlanStatus::kSolved) {
      result.plan.assign(engine->plan().begin(), engine->plan().end());
      result.cost = engine->plan_cost();
      result.optimal = config.engine == Engine::kAStar && h.admissible() && config.reopen;
    }
  } catch (const std::bad_alloc&) {
    result.status = PlanStatus::kMemoryLimit;
  }
  return result;
}

std::vector<std::string> relaxed_unreachable_goals(const GroundTask& task) {
  std::vector<std::string> out;
  for (const Literal& l : search::relaxed_unreachable_goals(task)) {
    const std::string& f = task.fact_names[l.fact];
    out.push_back(l.value ? f : "(not " + f + ")");
  }
  return out;
}

}  // namespace pileplan::planner
