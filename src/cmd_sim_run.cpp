// pileplan sim execute: a plan of `pileplan plan --scene --format json` executed in the physics
// simulation. pileplan sim run: the closed loop of support analysis, planning, execution,
// monitoring and replanning.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "cli_util.h"
#include "cmd_sim.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/closed_loop.h"
#include "pileplan/grounding/reach_check.h"
#include "pileplan/grounding/storyboard.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::cli {

namespace {

struct SimRunOptions {
  std::string scene, plan, domain, goal, format = "text", output, storyboard, scenes;
  RobotOptions robot;
  bool clear = false;
  grounding::SupportParams support;
  int max_replans = grounding::ClosedLoopOptions::kDefaultMaxReplans;
  int max_steps = 0;
  bool explain_falls = false;
  double time_limit = 0;         // seconds; 0: none
  double search_time_limit = 0;  // seconds per search; 0: none
  std::string search = planner::SearchOptions{}.search;
};

int exit_code(const grounding::ClosedLoopResult& r) {
  using grounding::LoopOutcome;
  switch (r.outcome) {
    case LoopOutcome::kGoalReached:
    case LoopOutcome::kPlanExecuted:
      return kExitOk;
    case LoopOutcome::kNoPlan:
      return planner::exit_code(r.plan_status);
    case LoopOutcome::kStepFailed:
      return kExitStepFailed;
    case LoopOutcome::kUnreachable:
      return kExitInfeasible;
    case LoopOutcome::kReplanLimit:
    case LoopOutcome::kStepLimit:
      return kExitLoopLimit;
    case LoopOutcome::kTimeLimit:
      return kExitTimeLimit;
  }
  return kExitInternalError;
}

// The whole report, then the exit code; a message on stderr when the goal was not reached.
int report(const char* command, const grounding::ClosedLoopResult& r, const SimRunOptions& o) {
  write_output(o.output, o.format == "json" ? grounding::closed_loop_to_json(r)
                                            : grounding::closed_loop_to_text(r));
  const int rc = exit_code(r);
  if (rc != kExitOk) std::cerr << "pileplan sim " << command << ": " << r.message << "\n";
  return rc;
}

// One picture per executed step in --storyboard DIR, from a camera in front of the robot.
grounding::StepObserver storyboard_observer(const SimRunOptions& o, const grounding::Scene& scene,
                                            const Eigen::Isometry3d& base) {
  if (o.storyboard.empty()) return {};
  grounding::SceneDrawingOptions d;
  d.robot_base = base;
  d.labels = true;
  auto board = std::make_shared<grounding::Storyboard>(scene, o.storyboard, d);
  auto count = std::make_shared<int>(0);
  return [board, count](const grounding::LoopStep& ls, const grounding::PlanExecutor&) {
    const grounding::StepRecord& r = ls.record;
    grounding::StoryboardStep s;
    s.summary.step = ++*count;
    s.summary.action = r.step.action;
    s.summary.object = r.object;
    auto hand = [](const std::string& h) -> std::optional<grounding::Hand> {
      if (h == "left") return grounding::Hand::kLeft;
      if (h == "right") return grounding::Hand::kRight;
      return std::nullopt;
    };
    s.summary.acting = hand(r.acting_hand);
    if (r.step.safe) {
      s.summary.securing = hand(r.step.securing_hand);
      s.summary.secured = r.step.secured;
    }
    s.summary.fallen = r.unintended_falls;
    if (ls.replan.rfind("blocked", 0) == 0) s.summary.note = ls.replan;  // nothing moved
    s.object = r.object;
    s.scene_after = r.scene_after;
    if (s.summary.acting) s.acting_target = r.acting_target;
    s.securing_target = r.securing_target;
    board->add(s);
  };
}

// The scene after every executed step in --scenes DIR (DIR/step_001.json, ...): present objects
// at their settled poses, to be analysed again (pileplan support, sim truth) or planned from.
grounding::StepObserver scenes_observer(const SimRunOptions& o) {
  if (o.scenes.empty()) return {};
  std::error_code ec;
  std::filesystem::create_directories(o.scenes, ec);
  if (ec || !std::filesystem::is_directory(o.scenes))
    throw Error(o.scenes + ": cannot make the scenes directory" +
                (ec ? " (" + ec.message() + ")" : ""));
  auto count = std::make_shared<int>(0);
  const std::string dir = o.scenes;
  return [dir, count](const grounding::LoopStep& ls, const grounding::PlanExecutor&) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%03d.json", ++*count);
    write_output((std::filesystem::path(dir) / name).string(),
                 grounding::scene_to_json(ls.record.scene_after));
  };
}

// Both of the run's observers, in that order.
grounding::StepObserver observers(const SimRunOptions& o, const grounding::Scene& scene,
                                  const Eigen::Isometry3d& base) {
  auto board = storyboard_observer(o, scene, base);
  auto scenes = scenes_observer(o);
  if (!scenes) return board;
  if (!board) return scenes;
  return [board, scenes](const grounding::LoopStep& ls, const grounding::PlanExecutor& e) {
    board(ls, e);
    scenes(ls, e);
  };
}

void add_output_options(CLI::App* sub, SimRunOptions& o) {
  sub->add_option("--scenes", o.scenes,
                  "write the scene after every step here (DIR/step_001.json, ...): present "
                  "objects at their settled poses");
  sub->add_option("--storyboard", o.storyboard,
                  "write one picture per step here (DIR/step_001.png, ...)");
  sub->add_option("--format", o.format, "report format")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  sub->add_option("-o,--output", o.output, "write the report here instead of stdout");
}

int run_execute(const SimRunOptions& o) {
  const grounding::Scene scene = grounding::load_scene(o.scene);
  const auto plan = grounding::load_scene_plan_json(o.plan);
  grounding::ExecutionParams params;
  params.support = o.support;
  std::optional<LoadedRobot> robot;
  std::unique_ptr<grounding::ReachCheck> reach;
  Eigen::Isometry3d base =
      grounding::robot_pose(o.robot.pose[0], o.robot.pose[1], o.robot.pose[2], o.robot.pose[3]);
  if (!o.robot.robot.empty()) {
    robot = load_robot(o.robot, &scene);
    base = robot->base;  // the scene's robot_pose unless --robot-pose
    reach =
        std::make_unique<grounding::ReachCheck>(robot->model, robot->config, robot->ik, robot->base,
                                                params.manipulation, robot->pile_obstacles);
  }
  return report(
      "execute",
      grounding::execute_plan(scene, plan, base, params, reach.get(), observers(o, scene, base)),
      o);
}

int run_loop(const SimRunOptions& o) {
  const planner::Domain domain = planner::load_domain(o.domain);
  const grounding::Scene scene = grounding::load_scene(o.scene);
  const LoadedRobot robot = load_robot(o.robot, &scene);  // the scene's robot_pose too
  if (!robot.placement.empty()) std::cerr << "; " << robot.placement << "\n";
  grounding::ClosedLoopOptions lo;
  lo.execution.support = o.support;
  apply_robot(robot, scene, lo.planning);
  lo.planning.goal = o.goal;
  lo.planning.clear = o.goal.empty();
  lo.search.search = o.search;
  lo.max_replans = o.max_replans;
  lo.explain_falls = o.explain_falls;
  lo.max_steps = o.max_steps;
  if (o.time_limit > 0) lo.time_limit_seconds = o.time_limit;
  if (o.search_time_limit > 0) lo.search.time_limit_seconds = o.search_time_limit;
  return report("run",
                grounding::run_closed_loop(domain, scene, robot.model, robot.config, lo,
                                           observers(o, scene, robot.base)),
                o);
}

}  // namespace

void register_sim_run(CLI::App& sim, CommandTable& table) {
  {
    auto o = std::make_shared<SimRunOptions>();
    CLI::App* sub = sim.add_subcommand(
        "execute", "Execute a plan (pileplan plan --scene ... --format json) in the simulation");
    sub->add_option("--scene", o->scene, "the scene (JSON)")->required();
    sub->add_option("--plan", o->plan, "the plan (JSON of pileplan plan --format json)")
        ->required();
    add_robot_options(sub, o->robot);
    add_support_options(sub, o->support);
    add_output_options(sub, *o);
    table.add(sub, [o] { return run_execute(*o); });
  }
  {
    auto o = std::make_shared<SimRunOptions>();
    CLI::App* sub = sim.add_subcommand(
        "run", "Closed loop in the simulation: analyse support, plan, execute, monitor, replan");
    sub->add_option("--scene", o->scene, "the scene (JSON)")->required();
    sub->add_option("--domain", o->domain, "PDDL domain file (domains/pile.pddl)")->required();
    add_robot_options(sub, o->robot);
    sub->get_option("--robot")->required();
    auto* goal =
        sub->add_option("--goal", o->goal, "PDDL goal over scene ids, e.g. \"(away box_4)\"");
    auto* clear = sub->add_flag("--clear", o->clear, "put every movable object away (default)");
    goal->excludes(clear);
    o->support.strategy = grounding::SupportStrategy::kEquilibrium;  // as plan --scene
    add_support_options(sub, o->support);
    sub->add_flag("--explain-falls", o->explain_falls,
                  "after a step with unintended falls, say what the removal truth of the scene "
                  "before it and the planning graph said of each");
    sub->add_option("--max-replans", o->max_replans, "stop after this many replans (exit 15)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--max-steps", o->max_steps,
                    "stop after this many steps (exit 15); 0: 3 per movable object, plus 10")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--time-limit", o->time_limit, "seconds for the whole run (exit code 12)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--search-time-limit", o->search_time_limit,
                    "seconds per search; a search that runs out is a run without a plan (exit 12)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--search", o->search, "search configuration (as pileplan plan)")
        ->capture_default_str();
    add_output_options(sub, *o);
    table.add(sub, [o] { return run_loop(*o); });
  }
}

}  // namespace pileplan::cli
