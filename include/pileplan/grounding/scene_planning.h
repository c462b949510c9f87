// Planning for a pile scene: the task built from a scene, its support graph and a robot (the
// pile plugin's facts and safe bimanual variants), the search, and the plan as steps that say
// which hand acts, which secures and what. What `pileplan plan --scene` prints and what the
// closed loop of the simulation executes and replans with.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/pile_plugin.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"
#include "pileplan/planner/instantiate.h"
#include "pileplan/planner/pddl.h"
#include "pileplan/planner/planner.h"
#include "pileplan/planner/safe_variants.h"
#include "pileplan/planner/task.h"

namespace pileplan::grounding {

// Answers of the safe-step check kept from one task to the next (the closed loop of the
// simulation builds a task after every step): an answer is reused while the objects the step
// names are where they were, to the millimetre and the milliradian. One cache per robot, base
// pose, IK and manipulation options.
struct SafeStepCache {
  std::map<std::string, planner::StepAnnotation> answers;
  std::size_t hits = 0;
};

// One step of a scene plan. Names are the plan's (lower-case scene ids, hand names).
struct ScenePlanStep {
  std::string action;
  std::vector<std::string> arguments;
  bool safe = false;  // a safe bimanual step (a branch point of Algorithm 1)
  // Safe steps only (empty otherwise): the hands, and the uncertain edge secured against:
  // `supporter` may support `secured`, which the securing hand holds while the acting hand acts.
  std::string acting_hand, securing_hand, supporter, secured;
  std::string details;  // the plugin's annotation (JSON: poses, IK, grasp point, stand), if any

  std::string ipc() const;  // "(lift filters container right)"
};

struct ScenePlanningOptions {
  IkOptions ik;  // of the safe steps' feasibility checks
  Eigen::Isometry3d base_in_world = Eigen::Isometry3d::Identity();
  // Where else the robot may stand for a step it cannot take from base_in_world (a robot that
  // walks around the table: other_stands, robot_placement.h), in the order tried
  // (StandsPlugin, robot_stands.h). Empty: it acts from its base only.
  std::vector<Eigen::Isometry3d> other_stands;
  // A PDDL goal over the plugin's object names (lower-case scene ids), or clear: every movable
  // object away (clear_goal). An extra problem may add goals, then `goal` may be empty.
  std::string goal;
  bool clear = false;
  // A PDDL problem text that adds objects, facts and goals; `extra_problem_file` names it in
  // error messages.
  std::string extra_problem_text, extra_problem_file;
  planner::InstantiateLimits limits;
  PilePluginOptions plugin;
  SafeStepCache* cache = nullptr;  // not owned; null: every task solves its own IK
  // Check (IK) only the steps a plan uses (planner/deferred_checks.h): the task is searched
  // with `search` until a plan uses checked steps only; the steps no plan needed are left out.
  // Off: every step is checked while the task is built, as the paper does.
  bool defer_checks = true;
  planner::SearchOptions search;
  // Deferred checks: a plan to check before any search (the rest of a plan being executed);
  // while it is a plan of the task, the task keeps its steps.
  std::vector<ScenePlanStep> candidate_plan;
  // Actions a clearing task (`clear`) does without: its domain has them not. In
  // domains/pile.pddl a push only slides an
  // object on its supporter (its effect, pushed, is no goal of clearing), shoving what it meets;
  // a safe push served a clearing plan only as a way to have the secured object fall into the
  // other hand. Empty: every action of the domain.
  std::set<std::string> clear_left_out = {"push"};
};

// The determinised task the planner searches, with the safe variants it was expanded with.
struct SceneTask {
  planner::GroundTask task;
  planner::SafeExpansion expansion;
  std::string goal;                 // as handed to the task builder
  std::size_t uncertain_facts = 0;  // facts the plugin labelled uncertain
  std::size_t ik_solves = 0;        // distinct bimanual IK problems solved
  // Deferred checks: searches made to find the steps to check, steps checked, steps no plan
  // needed (left out unchecked).
  int searches = 0;
  std::size_t checked_steps = 0, unchecked_steps = 0;
};

// "(and (away a) (away b) ...)" over the scene's movable objects, in scene order.
std::string clear_goal(const Scene& scene);

// Throws pileplan::Error for input that does not fit (goal, extra problem, graph vertices) and
// planner::LimitReached at options.limits.
SceneTask build_scene_task(const planner::Domain& domain, const Scene& scene,
                           const SupportGraph& graph, const RobotModel& robot,
                           const BimanualConfig& config, const ScenePlanningOptions& options);

// The steps as operators of `task` (a safe step by its securing hand and secured object); false
// when a step has no operator there.
bool map_scene_plan_steps(const planner::GroundTask& task, const planner::SafeExpansion& expansion,
                          const std::vector<ScenePlanStep>& steps, std::vector<std::size_t>& ops);

// The plan's steps, auxiliary operators left out.
std::vector<ScenePlanStep> scene_plan_steps(const planner::GroundTask& task,
                                            const planner::SafeExpansion& expansion,
                                            const std::vector<std::size_t>& plan);

struct ScenePlan {
  planner::PlanResult result;  // status, operator indices, cost, statistics
  std::vector<ScenePlanStep> steps;
};

// Searches the task; a plan found is checked against the task (a failing check is a bug and
// throws std::logic_error). Never throws for search outcomes (see planner::plan).
ScenePlan plan_scene(const SceneTask& task, const planner::SearchOptions& search);

// The plan file formats of `pileplan plan --scene`. Text: the IPC plan, each safe step preceded
// by a comment naming its hands, the secured object and the IK joint values, then the cost
// line. JSON: {"steps": [{"action", "arguments", "safe", "branch_point", "acting_hand",
// "securing_hand", "secured", "details"}], "cost"}.
std::string scene_plan_to_text(const std::vector<ScenePlanStep>& steps, std::int64_t cost,
                               bool general_cost);
std::string scene_plan_to_json(const std::vector<ScenePlanStep>& steps, std::int64_t cost);
// Reads the JSON format; `source` names it in errors (pileplan::Error with the field path).
std::vector<ScenePlanStep> parse_scene_plan_json(const std::string& json_text,
                                                 const std::string& source);
std::vector<ScenePlanStep> load_scene_plan_json(const std::string& path);

}  // namespace pileplan::grounding
