// pileplan plan: parse a PDDL domain and problem, instantiate, search, print an IPC plan.
// The task comes from one function (load_pddl_task) so that other task sources (a pile scene
// with a robot and a goal) can be added beside it without touching the search and output part.
#include <chrono>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"

namespace pileplan::cli {

namespace {

using planner::GroundTask;
using planner::PlanResult;
using planner::PlanStatus;
using Clock = std::chrono::steady_clock;

struct PlanOptions {
  std::string domain, problem;
  std::string search = planner::SearchOptions{}.search;
  std::string plan_file, stats_file;
  double time_limit = 0;         // seconds; 0: none
  std::size_t memory_limit = 0;  // MB; 0: none
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// What the task source reports besides the task: phase times and ground sizes.
struct TaskSource {
  GroundTask task;
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  double seconds = 0;  // time spent building the task
};

TaskSource load_pddl_task(const PlanOptions& o) {
  TaskSource src;
  const auto t0 = Clock::now();
  const planner::Domain domain = planner::load_domain(o.domain);
  const planner::Problem problem = planner::load_problem(o.problem, domain);
  const double parse = seconds_since(t0);
  const auto t1 = Clock::now();
  planner::InstantiateStats is;
  src.task = planner::instantiate(domain, problem, &is);
  const double inst = seconds_since(t1);
  src.seconds = seconds_since(t0);
  src.stats["parse_seconds"] = parse;
  src.stats["instantiate_seconds"] = inst;
  src.stats["reachable_bindings"] = is.reachable_bindings;
  src.stats["static_predicates"] = is.static_predicates;
  return src;
}

int run_plan(const PlanOptions& o, TaskSource (*load)(const PlanOptions&)) {
  const auto start = Clock::now();
  try {
    planner::parse_search_config(o.search);
  } catch (const Error& e) {
    std::cerr << "pileplan plan: --search: " << e.message() << "\n";
    return kExitUsage;
  }
  const double time_limit =
      o.time_limit > 0 ? o.time_limit : std::numeric_limits<double>::infinity();
  TaskSource src = load(o);
  const GroundTask& task = src.task;
  std::size_t auxiliary = 0;
  for (const auto& op : task.operators) auxiliary += op.auxiliary ? 1 : 0;

  PlanResult r;
  r.config = planner::parse_search_config(o.search).canonical;
  if (seconds_since(start) >= time_limit) {
    r.status = PlanStatus::kTimeLimit;  // the front end used up the time
  } else {
    planner::SearchOptions so;
    so.search = o.search;
    so.time_limit_seconds = time_limit - seconds_since(start);
    so.memory_limit_mb = o.memory_limit;
    r = planner::plan(task, so);
  }
  const double total = seconds_since(start);

  if (r.status == PlanStatus::kSolved) write_output(o.plan_file, format_ipc_plan(task, r.plan));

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
      std::cerr << "pileplan plan: the task is unsolvable (search space exhausted)\n";
      break;
    case PlanStatus::kSearchFailed:
      std::cerr << "pileplan plan: search failed without a plan\n";
      break;
    case PlanStatus::kTimeLimit:
      std::cerr << "pileplan plan: time limit of " << o.time_limit << " s reached\n";
      break;
    case PlanStatus::kMemoryLimit:
      if (o.memory_limit > 0)
        std::cerr << "pileplan plan: memory limit of " << o.memory_limit << " MB reached\n";
      else
        std::cerr << "pileplan plan: out of memory\n";
      break;
  }
  return planner::exit_code(r.status);
}

}  // namespace

void register_plan(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Find a plan for a PDDL domain and problem");
  sub->add_option("--domain", o->domain, "PDDL domain file")->required();
  sub->add_option("--problem", o->problem, "PDDL problem file")->required();
  std::string examples;
  for (const auto& e : planner::search_config_examples()) examples += " " + e;
  sub->add_option("--search", o->search, "search configuration, e.g." + examples)
      ->capture_default_str();
  sub->add_option("--plan-file", o->plan_file, "write the plan here instead of stdout");
  sub->add_option("--time-limit", o->time_limit, "seconds for the whole run (exit code 12)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--memory-limit", o->memory_limit, "megabytes for the search (exit code 13)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--stats", o->stats_file, "write statistics as JSON here instead of stderr");
  table.add(sub, [o]() { return run_plan(*o, load_pddl_task); });
}

}  // namespace pileplan::cli
