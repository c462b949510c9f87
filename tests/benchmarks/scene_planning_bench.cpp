// Clearing plans of a 15-object pile end to end, as `pileplan plan --domain domains/pile.pddl
// --scene P --clear --robot examples/robots/armar3_upper_body.urdf` makes them: the support
// analysis (static equilibrium), the task with its IK checks, the search (the process's start-up
// and the file reading are not in it). Argument: the IK threads (1, or 0: one per core).
// Run: build/tests/benchmarks/scene_planning_bench  (see README, "Measured figures").
#include <benchmark/benchmark.h>

#include <string>

#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_frames.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"

namespace {

using namespace pileplan;

void BM_ClearDroppedPile(benchmark::State& state) {
  const std::string source = PILEPLAN_SOURCE_DIR;
  const planner::Domain domain = planner::load_domain(source + "/domains/pile.pddl");
  // The pile `pileplan sim pile --objects 15 --seed 40003` drops. (support_bench's pile, seed
  // 40009, has no clearing plan since eq's 2 mm contact margin: more of its support is
  // uncertain, and the safe lifts that would cover it are out of reach.)
  const grounding::Scene scene =
      grounding::load_scene(source + "/tests/data/scenes/dropped_pile_15_cleared.json");
  const std::string urdf = source + "/examples/robots/armar3_upper_body.urdf";
  const grounding::RobotModel robot = grounding::RobotModel::from_urdf_file(urdf);
  const grounding::BimanualConfig config =
      grounding::BimanualConfig::from_json_file(grounding::BimanualConfig::default_path_for(urdf));
  grounding::SupportParams support;
  support.strategy = grounding::SupportStrategy::kEquilibrium;  // plan --scene's default
  grounding::ScenePlanningOptions options;
  options.ik.hip = grounding::HipMode::kFull;
  if (scene.robot_pose) options.base_in_world = grounding::to_isometry(*scene.robot_pose);
  options.plugin.ik_threads = static_cast<int>(state.range(0));
  options.clear = true;
  std::size_t steps = 0, solves = 0;
  for (auto _ : state) {
    const grounding::SupportGraph graph =
        grounding::planning_graph(grounding::analyse_support(scene, support));
    const grounding::SceneTask task =
        grounding::build_scene_task(domain, scene, graph, robot, config, options);
    const grounding::ScenePlan plan = grounding::plan_scene(task, options.search);
    if (plan.result.status != planner::PlanStatus::kSolved) state.SkipWithError("no plan");
    steps = plan.steps.size();
    solves = task.ik_solves;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["ik_solves"] = static_cast<double>(solves);
}
BENCHMARK(BM_ClearDroppedPile)
    ->ArgName("ik_threads")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
