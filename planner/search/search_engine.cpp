#include "search_engine.h"

#include <algorithm>
#include <fstream>
#include <new>

#include <unistd.h>

namespace pileplan::planner::search {

namespace {
// Resident set size of this process, 0 where /proc is unavailable.
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return pages_resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}
}  // namespace

SearchEngine::SearchEngine(const SearchTask& task, const SuccessorGenerator& successors,
                           const SearchLimits& limits)
    : task_(&task),
      successors_(&successors),
      limits_(limits),
      registry_(task.num_facts()),
      scratch_(task.num_words()) {}

PlanStatus SearchEngine::run() {
  start_ = std::chrono::steady_clock::now();
  PlanStatus status;
  try {
    status = search();
  } catch (const std::bad_alloc&) {
    status = PlanStatus::kMemoryLimit;
  } catch (const std::length_error&) {  // the registry ran out of state ids
    status = PlanStatus::kMemoryLimit;
  }
  stats_.registered = registry_.size();
  stats_.peak_memory_bytes = std::max(stats_.peak_memory_bytes, memory_bytes());
  stats_.search_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return status;
}

std::pair<StateId, bool> SearchEngine::register_state(StateId parent, OpId op) {
  if (parent == kNoState) {
    std::copy(task_->initial_state().begin(), task_->initial_state().end(), scratch_.begin());
  } else {
    task_->apply(registry_.lookup(parent), op, scratch_.data());
  }
  const auto result = registry_.insert(scratch_.data());
  if (result.second) info_.emplace_back();
  return result;
}

std::size_t SearchEngine::memory_bytes() const {
  return registry_.memory_bytes() + info_.capacity() * sizeof(StateInfo) + open_list_bytes();
}

bool SearchEngine::limit_reached(PlanStatus& why) {
  ++checks_;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed >= limits_.time_limit_seconds) {
    why = PlanStatus::kTimeLimit;
    return true;
  }
  if (checks_ % 1024 == 0) {
    std::size_t used = memory_bytes();
    // The resident size also counts the task and heuristic; read it less often (a file read).
    if (limits_.memory_limit_bytes > 0 && checks_ % 8192 == 0)
      used = std::max(used, resident_bytes());
    stats_.peak_memory_bytes = std::max(stats_.peak_memory_bytes, used);
    if (limits_.memory_limit_bytes > 0 && used >= limits_.memory_limit_bytes) {
      why = PlanStatus::kMemoryLimit;
      return true;
    }
  }
  return false;
}

void SearchEngine::extract_plan(StateId goal) {
  plan_.clear();
  plan_cost_ = info_[goal].g;
  for (StateId s = goal; info_[s].parent != kNoState; s = info_[s].parent)
    plan_.push_back(info_[s].op);
  std::reverse(plan_.begin(), plan_.end());
}

}  // namespace pileplan::planner::search
