// pileplan plan: parse a PDDL domain and problem, instantiate, search, print an IPC plan.
// The task comes from a TaskLoader (load_pddl_task here) so that other task sources (a pile
// scene with a robot and a goal, cmd_plan_scene.cpp) plug in without touching the search and
// output part. Nothing here links a geometry library.
#include <chrono>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "output_file.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "plan_command.h"

namespace pileplan::cli {

namespace {

using planner::GroundTask;
using planner::PlanResult;
using planner::PlanStatus;
using Clock = PlanClock;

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

int run_plan(const PlanOptions& o, const TaskLoader& load) {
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
    }
    if (src.write_plan)
      src.write_plan(task, r);
    else
      write_output(o.plan_file, format_ipc_plan(task, r.plan));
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

void register_plan(CLI::App& app, CommandTable& table, AddPlanTaskSource scene_source) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Find a plan for a PDDL domain and problem, or for a pile scene and a robot");
  sub->add_option("--domain", o->domain, "PDDL domain file")->required();
  sub->add_option("--problem", o->problem,
                  "PDDL problem file; with --scene it adds objects, facts and goals");
  const PlanTaskSource scene = scene_source ? scene_source(sub) : PlanTaskSource{};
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
  table.add(sub, [o, scene]() {
    if (scene.given && scene.given()) return run_plan(*o, scene.prepare(*o));
    if (o->problem.empty()) throw CLI::ValidationError("plan", "needs --problem or --scene");
    return run_plan(*o, load_pddl_task);
  });
}

}  // namespace pileplan::cli
