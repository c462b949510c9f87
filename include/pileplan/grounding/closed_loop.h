// The closed loop of planning and execution in the simulation (paper Algorithm 1 carried on
// to the end of the task): analyse support, plan, execute step by step, and plan again from
// the world as it is whenever monitoring corrected the support graph or something unexpected
// happened, until the goal holds, no plan is found, a step fails or a limit is reached.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/fall_explanation.h"
#include "pileplan/grounding/plan_execution.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"

namespace pileplan::grounding {

struct ClosedLoopOptions {
  ExecutionParams execution;  // its support parameters make every graph the loop plans with
  // The goal (or clear), the IK options and the robot's base; extra_problem_* and limits are
  // the loop's own (the world's state, the time left).
  ScenePlanningOptions planning;
  planner::SearchOptions search;  // its time limit is replaced by the time left
  static constexpr int kDefaultMaxReplans = 25;
  int max_replans = kDefaultMaxReplans;
  int max_steps = 0;  // 0: 3 per movable object, plus 10
  double time_limit_seconds = std::numeric_limits<double>::infinity();  // wall clock, all of it
  // After a step with unintended falls, explain each (explain_falls on the scene before the
  // step and its support analysis): one removal truth per such step.
  bool explain_falls = false;
};

enum class LoopOutcome {
  kGoalReached,   // run: the goal holds in the world
  kPlanExecuted,  // execute: every step of the given plan ran
  kNoPlan,        // the planner found no plan (first plan or a replan); see plan_status
  kStepFailed,    // a step could not be executed in the world as it was
  kUnreachable,   // the robot cannot reach a step's targets
  kReplanLimit,   // max_replans reached before the goal held
  kStepLimit,     // max_steps executed before the goal held
  kTimeLimit,     // time_limit_seconds reached
};
// "goal-reached", "plan-executed", "no-plan", "step-failed", "unreachable", "replan-limit",
// "step-limit", "time-limit".
const char* to_string(LoopOutcome outcome);

struct LoopStep {
  StepRecord record;
  int plan = 0;        // the plan the step came from: 0 the first, k after the k-th replan
  std::string replan;  // why a new plan followed this step; empty when the plan went on
  std::vector<FallExplanation> falls_explained;  // with ClosedLoopOptions::explain_falls
};

struct ClosedLoopResult {
  LoopOutcome outcome = LoopOutcome::kNoPlan;
  planner::PlanStatus plan_status = planner::PlanStatus::kSolved;  // of the last search
  std::string message;                                             // how it ended, for people
  std::vector<LoopStep> steps;
  int plans = 0;    // searches that found a plan
  int replans = 0;  // searches after the first one
  int lifts = 0, safe_steps = 0;
  int unintended_falls = 0;  // over all steps (an object that falls twice counts twice)
  std::vector<std::string> fallen, lost;  // see PlanExecutor
  bool cleared = false;                   // PlanExecutor::cleared() at the end
  double simulated_seconds = 0;
};

// Called after every executed step (the storyboard hook): the step, and the executor whose
// world is as the step left it.
using StepObserver = std::function<void(const LoopStep&, const PlanExecutor&)>;

// Throws pileplan::Error for bad input (scene, goal, a plan step naming an unknown object).
ClosedLoopResult run_closed_loop(const planner::Domain& domain, const Scene& scene,
                                 const RobotModel& robot, const BimanualConfig& config,
                                 const ClosedLoopOptions& options,
                                 const StepObserver& observer = {});

// Executes `plan` step by step without replanning, to its end or its first failing step.
// `reach` (may be null) checks the hands' targets before each step.
ClosedLoopResult execute_plan(const Scene& scene, const std::vector<ScenePlanStep>& plan,
                              const Eigen::Isometry3d& base_in_world, const ExecutionParams& params,
                              ReachCheck* reach = nullptr, const StepObserver& observer = {});

// The report of a run: JSON {"outcome", "message", "cleared", "plan_status", "steps": [{"step",
// "plan", "action", "arguments", "acting_hand", "securing_hand", "safe", "supporter",
// "secured", "object", "monitor", "corrected_graph", "moved", "unintended_falls",
// "falls_explained" ([{"id", "truth", "graph"}], with explain_falls), "replan",
// "time"}], "plans", "replans", "lifts", "safe_steps", "unintended_falls", "fallen", "lost",
// "simulated_seconds"} (docs/simulation.md), or text, one line per step and a summary line.
// Simulated time only, no wall-clock time: the same input gives the same report.
std::string closed_loop_to_json(const ClosedLoopResult& result);
std::string closed_loop_to_text(const ClosedLoopResult& result);

}  // namespace pileplan::grounding
