// Planning: PDDL tasks (plan, validate) and pile scenes with a robot (plan_scene), the search
// run with the GIL released.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bindings.h"
#include "pileplan/error.h"
#include "pileplan/grounding/robot_placement.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_frames.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_deadlocks.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/validate.h"

namespace pileplan::python {

namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct PyPlan {
  std::string status, search, ipc;
  std::vector<std::string> steps;
  std::int64_t cost = 0;
  bool optimal = false;
  std::string stats;  // JSON, the keys of `pileplan plan --stats`
};

struct PyValidation {
  bool valid = false;
  int failed_step = -1;
  std::string message;
  std::int64_t cost = 0;
};

struct PyScenePlan {
  std::string status, message, stats;
  std::vector<grounding::ScenePlanStep> steps;
  std::int64_t cost = 0;
  bool general_cost = false;
};

planner::SearchOptions search_options(const std::string& search, std::optional<double> time_limit,
                                      std::optional<std::size_t> memory_limit) {
  planner::parse_search_config(search);  // pileplan.Error naming the bad part
  if (time_limit && !(*time_limit > 0)) argument_error("time_limit", "must be positive");
  if (memory_limit && *memory_limit == 0) argument_error("memory_limit", "must be positive");
  planner::SearchOptions so;
  so.search = search;
  if (time_limit) so.time_limit_seconds = *time_limit;
  so.memory_limit_mb = memory_limit.value_or(0);
  return so;
}

Json search_stats(const planner::GroundTask& task, const planner::PlanResult& r) {
  Json j;
  j["status"] = planner::to_string(r.status);
  j["search"] = r.config;
  j["facts"] = task.num_facts();
  j["operators"] = task.operators.size();
  j["expanded"] = r.stats.expanded;
  j["generated"] = r.stats.generated;
  j["evaluated"] = r.stats.evaluated;
  j["reopened"] = r.stats.reopened;
  j["dead_ends"] = r.stats.dead_ends;
  j["registered_states"] = r.stats.registered;
  j["initial_h"] = r.stats.initial_h;
  j["peak_memory_mb"] = static_cast<double>(r.stats.peak_memory_bytes) / (1024.0 * 1024.0);
  return j;
}

PyPlan plan_pddl(const std::string& domain_in, const std::string& problem_in,
                 const planner::SearchOptions& so) {
  const auto start = Clock::now();
  const auto [dtext, dsource] = pddl_text(domain_in, "<domain>");
  const auto [ptext, psource] = pddl_text(problem_in, "<problem>");
  const planner::Domain domain = planner::parse_domain(dtext, dsource);
  const planner::Problem problem = planner::parse_problem(ptext, psource, domain);
  const double parse = since(start);
  planner::InstantiateLimits limits;
  limits.time_limit_seconds = so.time_limit_seconds;
  limits.memory_limit_bytes = so.memory_limit_mb * std::size_t{1024} * 1024;
  PyPlan out;
  planner::GroundTask task;
  planner::PlanResult r;
  r.config = planner::parse_search_config(so.search).canonical;
  const auto t1 = Clock::now();
  try {
    task = planner::instantiate(domain, problem, nullptr, limits);
  } catch (const planner::LimitReached& e) {
    r.status = e.status();
  }
  const double inst = since(t1);
  if (r.status != planner::PlanStatus::kMemoryLimit &&
      r.status != planner::PlanStatus::kTimeLimit) {
    planner::SearchOptions s = so;
    s.time_limit_seconds = so.time_limit_seconds - since(start);
    if (s.time_limit_seconds > 0)
      r = planner::plan(task, s);
    else
      r.status = planner::PlanStatus::kTimeLimit;  // the front end used up the time
  }
  out.status = planner::to_string(r.status);
  out.search = r.config;
  if (r.status == planner::PlanStatus::kSolved) {
    out.steps = planner::plan_steps(task, r.plan);
    out.ipc = planner::format_ipc_plan(task, r.plan);
    out.cost = r.cost;
    out.optimal = r.optimal;
  }
  Json j = search_stats(task, r);
  j["time"] = {{"parse_seconds", parse},
               {"instantiate_seconds", inst},
               {"search_setup_seconds", r.stats.setup_seconds},
               {"search_seconds", r.stats.search_seconds},
               {"total_seconds", since(start)}};
  out.stats = j.dump();
  return out;
}

PyValidation validate(const std::string& domain_in, const std::string& problem_in,
                      const std::string& plan_text, const std::string& plan_source) {
  const auto [dtext, dsource] = pddl_text(domain_in, "<domain>");
  const auto [ptext, psource] = pddl_text(problem_in, "<problem>");
  const planner::Domain domain = planner::parse_domain(dtext, dsource);
  const planner::Problem problem = planner::parse_problem(ptext, psource, domain);
  const auto steps = planner::parse_plan(plan_text, plan_source);
  const auto v = planner::validate_plan(domain, problem, steps);
  return {v.valid, v.failed_step, v.message, v.cost};
}

struct SceneRequest {
  std::string domain, problem, goal;
  bool clear = false;
  std::optional<grounding::SupportGraph> graph;
  grounding::SupportParams support;
  planner::SearchOptions search;
  std::size_t memory_limit_mb = 0;
  std::optional<std::vector<double>> robot_pose;  // none: the scene's robot_pose, else the origin
  bool place_robot = false;                       // at the scene's table (place_robot)
  std::string hip = "full";
  bool collision = true;
  double min_clearance = 0.01;
  bool pile_clearance = true;
  bool check_reach = true;
  int ik_threads = 0;  // 0: one per core
  bool clear_with_pushes = false;
  bool walk_around = false;  // steps from the table's other sides too (other_stands)
};

PyScenePlan plan_scene(const SceneRequest& q, const grounding::Scene& scene, const PyRobot& robot) {
  const auto start = Clock::now();
  PyScenePlan out;
  const auto [dtext, dsource] = pddl_text(q.domain, "<domain>");
  const planner::Domain domain = planner::parse_domain(dtext, dsource);
  const grounding::SupportGraph graph =
      q.graph ? *q.graph : grounding::planning_graph(grounding::analyse_support(scene, q.support));
  const double analysis = since(start);
  Json stats;
  stats["support_analysis_seconds"] = analysis;
  if (q.memory_limit_mb > 0) stats["memory_limit_mb"] = q.memory_limit_mb;
  if (q.clear) {
    // As `plan --clear`: a pile that no plan can clear is named at once, without a search.
    const auto dead = grounding::find_support_deadlocks(scene, graph);
    if (!dead.empty()) {
      out.message = grounding::describe_deadlocks(dead);
      out.status = planner::to_string(planner::PlanStatus::kUnsolvable);
      out.stats = stats.dump();
      return out;
    }
  }
  grounding::ScenePlanningOptions so;
  so.ik.hip = grounding::hip_mode_from_string(q.hip);
  so.ik.avoid_collisions = q.collision;
  so.ik.min_clearance = q.min_clearance;
  // collision=False: the paper's check, none of the clearance and reach checks.
  so.plugin.pile_obstacles = q.collision && q.pile_clearance;
  so.plugin.check_plain_steps = q.collision && q.check_reach;
  so.plugin.ik_threads = q.ik_threads;
  if (q.clear_with_pushes) so.clear_left_out.clear();
  so.search = q.search;
  if (q.place_robot) {
    const grounding::RobotPlacement p =
        grounding::place_robot(scene, robot.model, robot.config, so.ik);
    so.base_in_world = p.base;
    stats["robot_placed_at"] = {p.base.translation().x(), p.base.translation().y(),
                                p.base.translation().z(), grounding::yaw_of(p.base)};
  } else if (q.robot_pose) {
    const auto& p = *q.robot_pose;
    so.base_in_world = grounding::robot_pose(p[0], p[1], p[2], p[3]);
  } else if (scene.robot_pose) {
    so.base_in_world = grounding::to_isometry(*scene.robot_pose);
  }
  if (q.walk_around)
    so.other_stands =
        grounding::other_stands(scene, so.base_in_world, robot.model, robot.config, so.ik);
  so.goal = q.goal;
  so.clear = q.clear;
  if (!q.problem.empty()) {
    const auto [ptext, psource] = pddl_text(q.problem, "<problem>");
    so.extra_problem_text = ptext;
    so.extra_problem_file = psource;
  }
  so.limits.time_limit_seconds = q.search.time_limit_seconds - since(start);
  so.search.time_limit_seconds = so.limits.time_limit_seconds;
  so.search.memory_limit_mb = q.memory_limit_mb;
  so.limits.memory_limit_bytes = q.memory_limit_mb * std::size_t{1024} * 1024;
  const auto t1 = Clock::now();
  grounding::SceneTask task;
  try {
    task = grounding::build_scene_task(domain, scene, graph, robot.model, robot.config, so);
  } catch (const planner::LimitReached& e) {
    out.status = planner::to_string(e.status());
    out.message = e.what();
    out.stats = stats.dump();
    return out;
  }
  stats["task_and_safe_variants_seconds"] = since(t1);
  stats["uncertain_facts"] = task.uncertain_facts;
  stats["safe_variants"] = task.expansion.variants.size();
  stats["ik_solves"] = task.ik_solves;
  stats["checked_steps"] = task.checked_steps;
  stats["unchecked_steps"] = task.unchecked_steps;
  for (const auto& [sq, why] : task.expansion.rejected) {
    stats["rejected_safe_steps"].push_back(
        {{"step", sq.ipc()}, {"securing_hand", sq.securing_hand}, {"reason", why}});
  }
  planner::SearchOptions search = q.search;
  search.time_limit_seconds = q.search.time_limit_seconds - since(start);
  grounding::ScenePlan p;
  if (search.time_limit_seconds > 0) {
    p = grounding::plan_scene(task, search);
  } else {
    p.result.status = planner::PlanStatus::kTimeLimit;
  }
  out.status = planner::to_string(p.result.status);
  out.steps = p.steps;
  out.cost = p.result.cost;
  out.general_cost = task.task.uses_action_costs;
  Json s = search_stats(task.task, p.result);
  for (auto it = s.begin(); it != s.end(); ++it) stats[it.key()] = it.value();
  stats["total_seconds"] = since(start);
  out.stats = stats.dump();
  if (p.result.status == planner::PlanStatus::kUnsolvable)
    out.message = "the task is unsolvable (search space exhausted)";
  return out;
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace

void init_planning(py::module_& m) {
  py::class_<PyPlan>(m, "Plan", "A plan for a PDDL task.")
      .def_readonly("status", &PyPlan::status,
                    "\"solved\", \"unsolvable\", \"search-failed\", \"time-limit\", "
                    "\"memory-limit\"")
      .def_property_readonly("solved", [](const PyPlan& p) { return p.status == "solved"; })
      .def_readonly("steps", &PyPlan::steps, "IPC strings such as \"(pick-up b)\"")
      .def_readonly("cost", &PyPlan::cost)
      .def_readonly("optimal", &PyPlan::optimal, "proved optimal (admissible A*)")
      .def_readonly("search", &PyPlan::search, "the search configuration that ran, in full")
      .def_property_readonly(
          "stats", [](const PyPlan& p) { return json_loads(p.stats); },
          "the statistics of `pileplan plan --stats` (a dict)")
      .def(
          "to_ipc", [](const PyPlan& p) { return p.ipc; }, "the IPC plan text")
      .def("__len__", [](const PyPlan& p) { return p.steps.size(); })
      .def("__repr__", [](const PyPlan& p) {
        return "<Plan " + p.status + ", " + std::to_string(p.steps.size()) + " steps, cost " +
               std::to_string(p.cost) + ">";
      });

  m.def(
      "_plan",
      [](const std::string& domain, const std::string& problem, const std::string& search,
         std::optional<double> time_limit, std::optional<std::size_t> memory_limit) {
        const auto so = search_options(search, time_limit, memory_limit);
        py::gil_scoped_release release;
        return plan_pddl(domain, problem, so);
      },
      py::arg("domain"), py::arg("problem"), py::arg("search"), py::arg("time_limit"),
      py::arg("memory_limit"));
  // The same call timed in C++ only: what the Python call adds is measured against it.
  m.def(
      "_plan_seconds",
      [](const std::string& domain, const std::string& problem, const std::string& search,
         int repeats) {
        const auto so = search_options(search, std::nullopt, std::nullopt);
        py::gil_scoped_release release;
        const auto t0 = Clock::now();
        for (int i = 0; i < repeats; ++i) plan_pddl(domain, problem, so);
        return since(t0) / std::max(repeats, 1);
      },
      py::arg("domain"), py::arg("problem"), py::arg("search"), py::arg("repeats"));
  m.attr("DEFAULT_SEARCH") = planner::SearchOptions{}.search;

  py::class_<PyValidation>(m, "Validation", "Whether a plan solves a PDDL problem.")
      .def_readonly("valid", &PyValidation::valid)
      .def_readonly("failed_step", &PyValidation::failed_step,
                    "1-based step that cannot be applied, or -1")
      .def_readonly("message", &PyValidation::message, "why the plan is invalid, or \"\"")
      .def_readonly("cost", &PyValidation::cost)
      .def("__bool__", [](const PyValidation& v) { return v.valid; })
      .def("__repr__", [](const PyValidation& v) {
        return v.valid ? "Validation(valid, cost=" + std::to_string(v.cost) + ")"
                       : "Validation(invalid: " + v.message + ")";
      });
  m.def("_validate", &validate, py::arg("domain"), py::arg("problem"), py::arg("plan_text"),
        py::arg("plan_source"), py::call_guard<py::gil_scoped_release>());

  py::class_<grounding::ScenePlanStep>(m, "SceneStep",
                                       "One step of a scene plan (names in lower case).")
      .def_readonly("action", &grounding::ScenePlanStep::action)
      .def_readonly("arguments", &grounding::ScenePlanStep::arguments)
      .def_readonly("safe", &grounding::ScenePlanStep::safe,
                    "a safe bimanual step: one hand acts, the other secures")
      .def_readonly("acting_hand", &grounding::ScenePlanStep::acting_hand)
      .def_readonly("securing_hand", &grounding::ScenePlanStep::securing_hand)
      .def_readonly("supporter", &grounding::ScenePlanStep::supporter,
                    "safe steps: the object that may support `secured`")
      .def_readonly("secured", &grounding::ScenePlanStep::secured)
      .def_property_readonly(
          "details",
          [](const grounding::ScenePlanStep& s) -> py::object {
            if (s.details.empty()) return py::none();
            return json_loads(s.details);
          },
          "safe steps: poses and the IK solution (a dict), else None")
      .def_property_readonly("ipc", &grounding::ScenePlanStep::ipc)
      .def("__repr__", [](const grounding::ScenePlanStep& s) {
        std::string r = "<SceneStep " + s.ipc();
        if (s.safe)
          r += " safe: " + s.acting_hand + " acts, " + s.securing_hand + " secures " + s.secured;
        return r + ">";
      });

  py::class_<PyScenePlan>(m, "ScenePlan", "A plan for a pile scene, safe steps marked.")
      .def_readonly("status", &PyScenePlan::status)
      .def_property_readonly("solved", [](const PyScenePlan& p) { return p.status == "solved"; })
      .def_readonly("steps", &PyScenePlan::steps)
      .def_readonly("cost", &PyScenePlan::cost)
      .def_readonly("message", &PyScenePlan::message,
                    "why there is no plan (objects that can never be lifted, ...), or \"\"")
      .def_property_readonly("stats", [](const PyScenePlan& p) { return json_loads(p.stats); })
      .def(
          "to_json",
          [](const PyScenePlan& p) { return grounding::scene_plan_to_json(p.steps, p.cost); },
          "the text of `pileplan plan --scene ... --format json`")
      .def(
          "to_text",
          [](const PyScenePlan& p) {
            return grounding::scene_plan_to_text(p.steps, p.cost, p.general_cost);
          },
          "the text of `pileplan plan --scene ...`")
      .def("__len__", [](const PyScenePlan& p) { return p.steps.size(); })
      .def("__repr__", [](const PyScenePlan& p) {
        int safe = 0;
        for (const auto& s : p.steps) safe += s.safe ? 1 : 0;
        return "<ScenePlan " + p.status + ", " + std::to_string(p.steps.size()) + " steps (" +
               std::to_string(safe) + " safe)>";
      });

  m.def(
      "_plan_scene",
      [](const std::string& domain, const grounding::Scene& scene, const PyRobot& robot,
         const std::string& goal, bool clear, const std::string& problem,
         const PySupportGraph* graph, const std::string& strategy, bool ud,
         const std::string& search, std::optional<double> time_limit,
         std::optional<std::size_t> memory_limit, std::optional<std::vector<double>> robot_pose,
         const std::string& hip, bool collision, double min_clearance, bool pile_clearance,
         bool check_reach, bool place_robot, int ik_threads, bool clear_with_pushes,
         bool walk_around, const py::kwargs& kw) {
        SceneRequest q;
        q.domain = domain;
        q.problem = problem;
        q.goal = goal;
        q.clear = clear;
        if (graph) q.graph = graph->planning_graph();
        q.support = support_params(strategy, ud, kw);
        // As the CLI: a scene search stops at half of the machine's memory unless told.
        if (!memory_limit) memory_limit = planner::default_memory_limit_mb();
        if (memory_limit && *memory_limit == 0) memory_limit.reset();
        q.search = search_options(search, time_limit, memory_limit);
        q.memory_limit_mb = memory_limit.value_or(0);
        if (robot_pose && robot_pose->size() != 4)
          argument_error("robot_pose", "expected (x, y, z, yaw)");
        if (!(min_clearance >= 0) || !std::isfinite(min_clearance))
          argument_error("min_clearance", "expected a distance >= 0 [m]");
        q.robot_pose = robot_pose;
        q.place_robot = place_robot;
        q.collision = collision;
        q.min_clearance = min_clearance;
        q.pile_clearance = pile_clearance;
        q.check_reach = check_reach;
        if (ik_threads < 0) argument_error("ik_threads", "expected 0 (one per core) or more");
        q.ik_threads = ik_threads;
        q.clear_with_pushes = clear_with_pushes;
        q.walk_around = walk_around;
        grounding::hip_mode_from_string(hip);
        q.hip = hip;
        py::gil_scoped_release release;
        return plan_scene(q, scene, robot);
      },
      py::arg("domain"), py::arg("scene"), py::arg("robot"), py::arg("goal"), py::arg("clear"),
      py::arg("problem"), py::arg("graph").none(true), py::arg("strategy"), py::arg("ud"),
      py::arg("search"), py::arg("time_limit"), py::arg("memory_limit"),
      py::arg("robot_pose").none(true), py::arg("hip"), py::arg("collision"),
      py::arg("min_clearance"), py::arg("pile_clearance"), py::arg("check_reach"),
      py::arg("place_robot"), py::arg("ik_threads"), py::arg("clear_with_pushes"),
      py::arg("walk_around"));
}

}  // namespace pileplan::python
