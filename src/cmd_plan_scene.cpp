// pileplan plan --scene: a pile scene and a robot as the task. The support analysis gives the
// facts, the grounding plugin the objects and the feasibility of safe bimanual variants; the
// search and its statistics are cmd_plan.cpp's.
#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.h"
#include "pileplan/grounding/plan_storyboard.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_deadlocks.h"
#include "pileplan/grounding/support_graph_io.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "plan_command.h"

namespace pileplan::cli {

namespace {

using Clock = PlanClock;

struct ScenePlanOptions {
  std::string scene, goal, format = "text", graph, storyboard;
  RobotOptions robot;
  bool clear = false;
  grounding::SupportParams support;
};

TaskSource load_scene_task(const ScenePlanOptions& s, const PlanOptions& o,
                           Clock::time_point start) {
  TaskSource src;
  const auto t0 = Clock::now();
  const planner::Domain domain = planner::load_domain(o.domain);
  const grounding::Scene scene = grounding::load_scene(s.scene);
  // The support graph: from the analysis, or given (e.g. corrected by pileplan correct).
  const grounding::SupportGraph graph =
      s.graph.empty() ? grounding::planning_graph(grounding::analyse_support(scene, s.support))
                      : grounding::load_planning_graph(s.graph);
  const double analysis = seconds_since(t0);
  if (s.clear) {
    // Some piles cannot be cleared whatever the search does; say which objects and why at
    // once instead of searching until the space or the memory runs out.
    const auto dead = grounding::find_support_deadlocks(scene, graph);
    if (!dead.empty()) {
      std::string what;
      std::istringstream lines(grounding::describe_deadlocks(dead));
      for (std::string line; std::getline(lines, line);) what += "pileplan plan: " + line + "\n";
      throw planner::LimitReached(planner::PlanStatus::kUnsolvable, what);
    }
  }
  const LoadedRobot robot = load_robot(s.robot, &scene);
  if (!robot.placement.empty()) std::cerr << "; " << robot.placement << "\n";
  grounding::ScenePlanningOptions so;
  apply_robot(robot, scene, so);
  so.goal = s.goal;
  so.clear = s.clear;
  const auto t1 = Clock::now();
  if (!o.problem.empty()) so.extra_problem_text = planner::read_text_file(o.problem);
  so.extra_problem_file = o.problem;
  if (o.time_limit > 0) so.limits.time_limit_seconds = o.time_limit - seconds_since(start);
  so.limits.memory_limit_bytes = o.memory_limit * std::size_t{1024} * 1024;
  so.search.search = o.search;
  if (o.time_limit > 0) so.search.time_limit_seconds = o.time_limit - seconds_since(start);
  so.search.memory_limit_mb = o.memory_limit;
  grounding::SceneTask st =
      grounding::build_scene_task(domain, scene, graph, robot.model, robot.config, so);
  src.task = std::move(st.task);
  src.expansion = std::make_shared<planner::SafeExpansion>(std::move(st.expansion));
  src.seconds = seconds_since(t0);
  src.stats["support_analysis_seconds"] = analysis;
  src.stats["task_and_safe_variants_seconds"] = seconds_since(t1);
  src.stats["uncertain_facts"] = st.uncertain_facts;
  src.stats["safe_variant_candidates"] = src.expansion->candidates;
  src.stats["safe_variants"] = src.expansion->variants.size();
  src.stats["ik_solves"] = st.ik_solves;
  src.stats["deferred_searches"] = st.searches;
  src.stats["checked_steps"] = st.checked_steps;
  src.stats["unchecked_steps"] = st.unchecked_steps;
  for (const auto& [q, why] : src.expansion->rejected) {
    src.stats["rejected_safe_steps"].push_back(
        {{"step", q.ipc()}, {"securing_hand", q.securing_hand}, {"reason", why}});
  }
  src.stats["unreachable_steps"] = nlohmann::ordered_json::array();
  for (const auto& [q, why] : src.expansion->unreachable) {
    src.stats["unreachable_steps"].push_back({{"step", q.ipc()}, {"reason", why}});
  }
  // The plan for people (IPC lines; safe steps preceded by a comment) or as JSON, and the
  // storyboard of its steps.
  const auto expansion = src.expansion;
  const Eigen::Isometry3d base = robot.base;
  src.write_plan = [s, plan_file = o.plan_file, scene, expansion, base](
                       const planner::GroundTask& task, const planner::PlanResult& r) {
    const auto steps = grounding::scene_plan_steps(task, *expansion, r.plan);
    write_output(plan_file, s.format == "json" ? grounding::scene_plan_to_json(steps, r.cost)
                                               : grounding::scene_plan_to_text(
                                                     steps, r.cost, task.uses_action_costs));
    if (!s.storyboard.empty()) {
      const auto pages = grounding::write_plan_storyboard(scene, steps, base, s.storyboard);
      std::cerr << "pileplan plan: storyboard: " << s.storyboard << "/index.html (" << pages.size()
                << " pictures)\n";
    }
  };
  return src;
}

}  // namespace

PlanTaskSource add_scene_task_source(CLI::App* sub) {
  auto s = std::make_shared<ScenePlanOptions>();
  auto* scene =
      sub->add_option("--scene", s->scene, "pile scene (JSON): objects and support facts");
  add_robot_options(sub, s->robot, true, scene);
  sub->add_option("--graph", s->graph,
                  "use this support graph (JSON) instead of analysing the scene, e.g. one "
                  "corrected by pileplan correct --emit resulting")
      ->needs(scene);
  // Meaningless for a PDDL problem: an error there rather than ignored.
  auto* goal = sub->add_option("--goal", s->goal, "PDDL goal over scene ids, e.g. \"(away box_4)\"")
                   ->needs(scene);
  auto* clear = sub->add_flag("--clear", s->clear, "put every movable object away")->needs(scene);
  goal->excludes(clear);
  sub->add_option("--format", s->format, "plan output of scene tasks")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str()
      ->needs(scene);
  // Scene planning analyses with static equilibrium unless told: in the closed loop it drops
  // half as many objects as α10N+UD for as many piles cleared (README, "Clearing piles").
  s->support.strategy = grounding::SupportStrategy::kEquilibrium;
  add_support_options(sub, s->support);
  sub->add_option("--storyboard", s->storyboard,
                  "write one picture per step and an index page (DIR/index.html) here")
      ->needs(scene);
  PlanTaskSource source;
  source.given = [s]() { return !s->scene.empty(); };
  source.prepare = [s](PlanOptions& po) -> TaskLoader {
    if (s->robot.robot.empty()) throw CLI::ValidationError("plan", "--scene needs --robot");
    // A search that cannot end stops at a limit of its own, never by the kernel's hand.
    if (po.memory_limit == 0) {
      po.memory_limit = planner::default_memory_limit_mb();
      po.default_memory_limit = po.memory_limit > 0;
    }
    if (s->goal.empty() && !s->clear && po.problem.empty())
      throw CLI::ValidationError("plan",
                                 "--scene needs --goal, --clear or a --problem with a goal");
    return [s](const PlanOptions& o, Clock::time_point start) {
      return load_scene_task(*s, o, start);
    };
  };
  return source;
}

}  // namespace pileplan::cli
