// pileplan plan's two halves: the search and its output (cmd_plan.cpp, planner only) and the
// task sources besides a PDDL problem (cmd_plan_scene.cpp: a pile scene and a robot). The
// program `pileplan` plans PDDL tasks with the first half alone, without loading a geometry
// library; the scene half is in pileplan-scene.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/safe_variants.h"
#include "pileplan/planner/task.h"

namespace pileplan::cli {

using PlanClock = std::chrono::steady_clock;

inline double seconds_since(PlanClock::time_point t) {
  return std::chrono::duration<double>(PlanClock::now() - t).count();
}

struct PlanOptions {
  std::string domain, problem;
  std::string search = planner::SearchOptions{}.search;
  std::string plan_file, stats_file;
  double time_limit = 0;              // seconds; 0: none
  std::size_t memory_limit = 0;       // MB; 0: none
  bool default_memory_limit = false;  // memory_limit is the planner's default, not the user's
};

// What a task source hands the search besides the task: phase times and ground sizes.
struct TaskSource {
  planner::GroundTask task;
  std::shared_ptr<planner::SafeExpansion> expansion;  // scene tasks: the safe variants
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  double seconds = 0;  // time spent building the task
  // Writes a found plan; empty: IPC lines to --plan-file.
  std::function<void(const planner::GroundTask&, const planner::PlanResult&)> write_plan;
};

// `start`: when the run began, which --time-limit counts from. Throws planner::LimitReached at
// the limits (kUnsolvable: a source that sees at once that the task has no plan).
using TaskLoader = std::function<TaskSource(const PlanOptions&, PlanClock::time_point start)>;

// A task source with options of its own. After parsing, `given` says whether they were given;
// then `prepare` checks them (throws CLI::ValidationError), sets their defaults and returns the
// loader that replaces the PDDL problem's.
struct PlanTaskSource {
  std::function<bool()> given;
  std::function<TaskLoader(PlanOptions&)> prepare;
};
using AddPlanTaskSource = PlanTaskSource (*)(CLI::App* sub);

// `pileplan plan`; `scene_source` (may be null) adds the pile scene's options and task source.
void register_plan(CLI::App& app, CommandTable& table, AddPlanTaskSource scene_source);

// cmd_plan_scene.cpp: --scene, the robot, --graph, --goal, --clear, --format, the support
// options and --storyboard.
PlanTaskSource add_scene_task_source(CLI::App* sub);

}  // namespace pileplan::cli
