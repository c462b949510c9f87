// pileplan plan: parse a PDDL domain and problem, instantiate, search, print an IPC plan.
// The task comes from one function (load_pddl_task) so that other task sources (a pile scene
// with a robot and a goal) can be added beside it without touching the search and output part.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/pile_plugin.h"
#include "pileplan/grounding/plan_storyboard.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_deadlocks.h"
#include "pileplan/grounding/support_graph_io.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/plugin_task.h"

namespace pileplan::cli {

namespace {

using planner::GroundTask;
using planner::PlanResult;
using planner::PlanStatus;
using Clock = std::chrono::steady_clock;

struct PlanOptions {
  std::string domain, problem;
  // A pile scene as the task source (instead of --problem).
  std::string scene, goal, format = "text", graph;
  RobotOptions robot;
  bool clear = false;
  grounding::SupportParams support;
  std::string search = planner::SearchOptions{}.search;
  std::string plan_file, stats_file, storyboard;
  double time_limit = 0;              // seconds; 0: none
  std::size_t memory_limit = 0;       // MB; 0: none
  bool default_memory_limit = false;  // scene tasks: memory_limit is planner's default
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// What the task source reports besides the task: phase times and ground sizes.
struct TaskSource {
  GroundTask task;
  std::shared_ptr<planner::SafeExpansion> expansion;  // scene tasks: the safe variants
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  double seconds = 0;                     // time spent building the task
  std::optional<grounding::Scene> scene;  // scene tasks: for the storyboard
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
};

// `start`: when the run began, which --time-limit counts from. Instantiation throws
// planner::LimitReached at the limits.
TaskSource load_pddl_task(const PlanOptions& o, Clock::time_point start) {
  TaskSource src;
  const auto t0 = Clock::now();
  const planner::Domain domain = planner::load_domain(o.domain);
  const planner::Problem problem = planner::load_problem(o.problem, domain);
  const double parse = seconds_since(t0);
  const auto t1 = Clock::now();
  planner::InstantiateStats is;
  planner::InstantiateLimits limits;
  if (o.time_limit > 0) limits.time_limit_seconds = o.time_limit - seconds_since(start);
  limits.memory_limit_bytes = o.memory_limit * std::size_t{1024} * 1024;
  src.task = planner::instantiate(domain, problem, &is, limits);
  const double inst = seconds_since(t1);
  src.seconds = seconds_since(t0);
  src.stats["parse_seconds"] = parse;
  src.stats["instantiate_seconds"] = inst;
  src.stats["reachable_bindings"] = is.reachable_bindings;
  src.stats["static_predicates"] = is.static_predicates;
  return src;
}

// The pile scene as a task: support analysis gives the facts, the grounding plugin the objects
// and the feasibility of safe bimanual variants.
TaskSource load_scene_task(const PlanOptions& o, Clock::time_point start) {
  TaskSource src;
  const auto t0 = Clock::now();
  const planner::Domain domain = planner::load_domain(o.domain);
  const grounding::Scene scene = grounding::load_scene(o.scene);
  // The support graph: from the analysis, or given (e.g. corrected by pileplan correct).
  const grounding::SupportGraph graph =
      o.graph.empty() ? grounding::planning_graph(grounding::analyse_support(scene, o.support))
                      : grounding::load_planning_graph(o.graph);
  const double analysis = seconds_since(t0);
  if (o.clear) {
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
  const LoadedRobot robot = load_robot(o.robot, &scene);
  if (!robot.placement.empty()) std::cerr << "; " << robot.placement << "\n";
  grounding::ScenePlanningOptions so;
  apply_robot(robot, scene, so);
  so.goal = o.goal;
  so.clear = o.clear;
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
  src.scene = scene;
  src.base = robot.base;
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
  return src;
}

// The plan for people (IPC lines; safe steps preceded by a comment) or as JSON.
std::string format_scene_plan(const GroundTask& task, const PlanResult& r,
                              const planner::SafeExpansion& x, const std::string& format) {
  const auto steps = grounding::scene_plan_steps(task, x, r.plan);
  return format == "json" ? grounding::scene_plan_to_json(steps, r.cost)
                          : grounding::scene_plan_to_text(steps, r.cost, task.uses_action_costs);
}

int run_plan(const PlanOptions& o, TaskSource (*load)(const PlanOptions&, Clock::time_point)) {
  const auto start = Clock::now();
  try {
    planner::parse_search_config(o.search);
  } catch (const Error& e) {
    std::cerr << "pileplan plan: --search: " << e.message() << "\n";
    return kExitUsage;
  }
  const double time_limit =
      o.time_limit > 0 ? o.time_limit : std::numeric_limits<double>::infinity();
  PlanResult r;
  r.config = planner::parse_search_config(o.search).canonical;
  TaskSource src;
  bool stopped_early = false;    // a limit was reached while building the task
  std::string deadlock_message;  // or the support graph showed the task unsolvable
  try {
    src = load(o, start);
  } catch (const planner::LimitReached& e) {
    r.status = e.status();
    stopped_early = true;
    if (r.status == PlanStatus::kUnsolvable) deadlock_message = e.what();
  }
  const GroundTask& task = src.task;
  std::size_t auxiliary = 0;
  for (const auto& op : task.operators) auxiliary += op.auxiliary ? 1 : 0;

  if (stopped_early) {
    // The statistics below report an empty task.
  } else if (seconds_since(start) >= time_limit) {
    r.status = PlanStatus::kTimeLimit;  // the front end used up the time
  } else {
    planner::SearchOptions so;
    so.search = o.search;
    so.time_limit_seconds = time_limit - seconds_since(start);
    so.memory_limit_mb = o.memory_limit;
    r = planner::plan(task, so);
  }
  const double total = seconds_since(start);

  if (r.status == PlanStatus::kSolved) {
    if (src.expansion) {
      // Every plan is checked against the determinised task it was searched in.
      const auto check = planner::validate_ground_plan(task, r.plan);
      if (!check.valid) throw std::logic_error("plan fails its own task: " + check.message);
      write_output(o.plan_file, format_scene_plan(task, r, *src.expansion, o.format));
      if (!o.storyboard.empty() && src.scene) {
        const auto pages = grounding::write_plan_storyboard(
            *src.scene, grounding::scene_plan_steps(task, *src.expansion, r.plan), src.base,
            o.storyboard);
        std::cerr << "pileplan plan: storyboard: " << o.storyboard << "/index.html ("
                  << pages.size() << " pictures)\n";
      }
    } else {
      write_output(o.plan_file, format_ipc_plan(task, r.plan));
    }
  }

  const auto steps = planner::plan_steps(task, r.plan);
  nlohmann::ordered_json j;
  j["status"] = planner::to_string(r.status);
  j["search"] = r.config;
  j["facts"] = task.num_facts();
  j["operators"] = task.operators.size();
  j["auxiliary_operators"] = auxiliary;
  j["action_costs"] = task.uses_action_costs;
  if (r.status == PlanStatus::kSolved) {
    j["plan_length"] = steps.size();
    j["plan_cost"] = r.cost;
    j["optimal"] = r.optimal;
  }
  const auto& s = r.stats;
  j["expanded"] = s.expanded;
  j["generated"] = s.generated;
  j["evaluated"] = s.evaluated;
  j["reopened"] = s.reopened;
  j["dead_ends"] = s.dead_ends;
  j["registered_states"] = s.registered;
  j["initial_h"] = s.initial_h;
  j["peak_memory_mb"] = static_cast<double>(s.peak_memory_bytes) / (1024.0 * 1024.0);
  nlohmann::ordered_json times = src.stats;
  times["search_setup_seconds"] = s.setup_seconds;
  times["search_seconds"] = s.search_seconds;
  times["total_seconds"] = total;
  j["time"] = times;
  if (o.time_limit > 0) j["time_limit_seconds"] = o.time_limit;
  if (o.memory_limit > 0) j["memory_limit_mb"] = o.memory_limit;

  if (!o.stats_file.empty()) {
    write_output(o.stats_file, j.dump(2) + "\n");
  } else {
    std::ostringstream err;
    err << "; status " << j["status"].get<std::string>() << ", search " << r.config << "\n"
        << "; ground task: " << task.num_facts() << " facts, " << task.operators.size()
        << " operators (" << auxiliary << " auxiliary)\n";
    if (r.status == PlanStatus::kSolved)
      err << "; plan: " << steps.size() << " steps, cost " << r.cost
          << (r.optimal ? " (optimal)" : "") << "\n";
    err << "; expanded " << s.expanded << ", generated " << s.generated << ", evaluated "
        << s.evaluated << ", states " << s.registered << ", initial h " << s.initial_h << "\n";
    err << "; time: ";
    for (auto it = times.begin(); it != times.end(); ++it) {
      if (!it.value().is_number_float()) continue;
      std::string k = it.key();
      k = k.substr(0, k.size() - std::string("_seconds").size());
      err << k << " " << it.value().get<double>() << " s"
          << (std::next(it) == times.end() ? "" : ", ");
    }
    err << "\n";
    std::cerr << err.str();
  }
  switch (r.status) {
    case PlanStatus::kSolved:
      break;
    case PlanStatus::kUnsolvable:
      if (stopped_early)
        std::cerr << deadlock_message;
      else if (r.stats.initial_h < 0 && r.stats.expanded == 0)
      // Complement atoms make the relaxation see negative preconditions that never hold.
      {
        std::cerr << "pileplan plan: unsolvable: no relaxed plan exists (the delete relaxation "
                     "reaches no goal from the initial state)\n";
        std::string goals;
        for (const auto& g : planner::relaxed_unreachable_goals(task)) goals += " " + g;
        if (!goals.empty())
          std::cerr << "pileplan plan: never reached, even ignoring what steps delete:" << goals
                    << "\n";
      } else
        std::cerr << "pileplan plan: the task is unsolvable (search space exhausted)\n";
      if (src.expansion) {
        for (const auto& [q, why] : src.expansion->unreachable) {
          std::cerr << "pileplan plan: " << q.ipc() << " left out: " << why << "\n";
        }
        for (const auto& [q, why] : src.expansion->rejected)
          std::cerr << "pileplan plan: safe variant of (" << q.action << " ...) with the "
                    << q.securing_hand << " hand securing " << q.secured << " rejected: " << why
                    << "\n";
        for (const auto& c : src.expansion->conditions) std::cerr << "pileplan plan: " << c << "\n";
      }
      break;
    case PlanStatus::kSearchFailed:
      std::cerr << "pileplan plan: search failed without a plan\n";
      break;
    case PlanStatus::kTimeLimit:
      std::cerr << "pileplan plan: time limit of " << o.time_limit << " s reached"
                << (stopped_early ? " while instantiating the task" : "") << "\n";
      break;
    case PlanStatus::kMemoryLimit:
      if (o.memory_limit > 0)
        std::cerr << "pileplan plan: memory limit of " << o.memory_limit << " MB reached"
                  << (stopped_early ? " while instantiating the task" : "")
                  << (o.default_memory_limit
                          ? " (the default of scene tasks: half of the machine's memory; "
                            "--memory-limit sets another)"
                          : "")
                  << "\n";
      else
        std::cerr << "pileplan plan: out of memory"
                  << (stopped_early ? " while instantiating the task" : "") << "\n";
      break;
  }
  return planner::exit_code(r.status);
}

}  // namespace

void register_plan(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Find a plan for a PDDL domain and problem, or for a pile scene and a robot");
  sub->add_option("--domain", o->domain, "PDDL domain file")->required();
  sub->add_option("--problem", o->problem,
                  "PDDL problem file; with --scene it adds objects, facts and goals");
  auto* scene =
      sub->add_option("--scene", o->scene, "pile scene (JSON): objects and support facts");
  add_robot_options(sub, o->robot, true, scene);
  sub->add_option("--graph", o->graph,
                  "use this support graph (JSON) instead of analysing the scene, e.g. one "
                  "corrected by pileplan correct --emit resulting")
      ->needs(scene);
  auto* goal =
      sub->add_option("--goal", o->goal, "PDDL goal over scene ids, e.g. \"(away box_4)\"");
  auto* clear = sub->add_flag("--clear", o->clear, "put every movable object away");
  goal->excludes(clear);
  sub->add_option("--format", o->format, "plan output of scene tasks")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  // Scene planning analyses with static equilibrium unless told: in the closed loop it drops
  // half as many objects as α10N+UD for as many piles cleared (README, "Clearing piles").
  o->support.strategy = grounding::SupportStrategy::kEquilibrium;
  add_support_options(sub, o->support);
  std::string examples;
  for (const auto& e : planner::search_config_examples()) examples += " " + e;
  sub->add_option("--search", o->search, "search configuration, e.g." + examples)
      ->capture_default_str();
  sub->add_option("--plan-file", o->plan_file, "write the plan here instead of stdout");
  sub->add_option("--time-limit", o->time_limit, "seconds for the whole run (exit code 12)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--memory-limit", o->memory_limit,
                  "megabytes for instantiation and for the search (exit code 13); scene tasks "
                  "default to half of the machine's memory")
      ->check(CLI::PositiveNumber);
  sub->add_option("--stats", o->stats_file, "write statistics as JSON here instead of stderr");
  sub->add_option("--storyboard", o->storyboard,
                  "write one picture per step and an index page (DIR/index.html) here")
      ->needs(scene);
  table.add(sub, [o]() {
    if (o->scene.empty()) {
      if (o->problem.empty()) throw CLI::ValidationError("plan", "needs --problem or --scene");
      return run_plan(*o, load_pddl_task);
    }
    if (o->robot.robot.empty()) throw CLI::ValidationError("plan", "--scene needs --robot");
    // A search that cannot end stops at a limit of its own, never by the kernel's hand.
    if (o->memory_limit == 0) {
      o->memory_limit = planner::default_memory_limit_mb();
      o->default_memory_limit = o->memory_limit > 0;
    }
    if (o->goal.empty() && !o->clear && o->problem.empty())
      throw CLI::ValidationError("plan",
                                 "--scene needs --goal, --clear or a --problem with a goal");
    return run_plan(*o, load_scene_task);
  });
}

}  // namespace pileplan::cli
