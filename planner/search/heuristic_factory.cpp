// make_heuristic: the one place that maps heuristic names to classes.
#include "add_heuristic.h"
#include "blind_heuristic.h"
#include "ff_heuristic.h"
#include "goalcount_heuristic.h"
#include "heuristic.h"
#include "landmark_count_heuristic.h"
#include "lmcut_heuristic.h"
#include "max_heuristic.h"
#include "pileplan/error.h"

namespace pileplan::planner::search {

std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const SearchTask& task,
                                          CostType costs, LandmarkGenerator landmarks) {
  if (name == "ff") return std::make_unique<FFHeuristic>(task, costs);
  if (name == "add") return std::make_unique<AddHeuristic>(task, costs);
  if (name == "max") return std::make_unique<MaxHeuristic>(task, costs);
  if (name == "lmcut") return std::make_unique<LMCutHeuristic>(task, costs);
  if (name == "lmcount") return std::make_unique<LandmarkCountHeuristic>(task, costs, landmarks);
  if (name == "goalcount") return std::make_unique<GoalCountHeuristic>(task);
  if (name == "blind") return std::make_unique<BlindHeuristic>(task, costs);
  throw Error("unknown heuristic '" + name + "'");
}

}  // namespace pileplan::planner::search
