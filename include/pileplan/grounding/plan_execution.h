// Executing plan steps in the physics simulation (docs/simulation.md, "Executing plans"): the
// acting hand moves its object along a trajectory (a kinematic body), the securing hand of a
// safe step holds the secured object while a simulated force/torque sensor feeds the fall
// detector, Algorithm 1 corrects the support graph, and every other object that moved counts
// as an unintended fall. Holds what the planner must know of the world afterwards: the scene
// as it is now, its support graph, and what the hands hold.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pileplan/grounding/fall_detection.h"
#include "pileplan/grounding/graph_correction.h"
#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/reach_check.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

struct ExecutionParams {
  PhysicsParams physics;
  // lift / put-away: the hand carries the object this far straight up, then out of the world.
  double lift_height = 0.3;   // [m]
  double lift_seconds = 1.0;  // [s]
  // push: the hand moves the object this far along the push direction (away from the robot).
  double push_distance = 0.05;  // [m]
  double push_seconds = 0.5;    // [s]
  // Safe steps: the securing hand holds this long before the acting hand moves, and the force
  // is monitored this long after it stopped, before the verdict.
  double hold_seconds = 0.25;  // [s]
  // The securing hand waits at the secure pose, off the object's surface; it catches the
  // object (PhysicsWorld::hold) once it moved this far or turned this much.
  double catch_distance = 0.002;  // [m]
  double catch_angle_deg = 1;     // [deg]
  double monitor_seconds = 0.5;   // [s]
  double settle_seconds = 1.0;    // after every step, before motion is measured [s]
  // Before the first step: the scene's poses come to rest in the simulation (contacts
  // resolve), so that the first step's motion is the step's own.
  double initial_settle_seconds = 1.0;  // [s]
  MotionThresholds motion;              // what counts as moved (1 cm, 5°)
  // An object whose centre is this far below the bottom of the lowest static object has fallen
  // off the surfaces: it leaves the world.
  double lost_depth = 0.1;  // [m]
  FallDetectorParams fall_detector;
  ManipulationParams manipulation;  // secure and target poses (Algorithm 1)
  SupportParams support;            // the support graph rebuilt from the world

  void validate() const;  // throws pileplan::Error naming the parameter
};

// What an object did during a step (it moved beyond the thresholds, or left the world).
struct ObjectMotion {
  std::string id;
  Displacement displacement;
  bool unintended = false;  // neither manipulated nor secured in the step: an unintended fall
  bool lost = false;        // fell off the surfaces and was taken out of the world
};

// The force/torque monitoring of a safe step and what Algorithm 1 made of it.
struct MonitorRecord {
  std::string supporter, secured, securing_hand;  // scene ids, hand name
  std::vector<ForceSample> trace;  // force along gravity in the securing hand, every time step
  FallVerdict verdict;
  // Whether (supporter, secured) was an uncertain or unknown edge of the graph before the step,
  // so that Algorithm 1's update applied; `graphs` then holds G_new and G_corr.
  bool corrected = false;
  CorrectedGraphs graphs;
};

// One executed step: what the hands did, what the monitor said, what moved, and the scene after
// settling (with the hand targets, what a storyboard picture needs).
struct StepRecord {
  ScenePlanStep step;
  std::string acting_hand;                    // "left" / "right"
  std::string object;                         // scene id of the object the acting hand moved
  HandTarget acting_target;                   // where the acting hand took the object (world frame)
  std::optional<HandTarget> securing_target;  // safe steps: the secure pose
  // Where the robot stood for the step when the plan has it walk (robot_stands.h); nullopt: at
  // its base.
  std::optional<Eigen::Isometry3d> stand;
  std::optional<MonitorRecord> monitor;  // safe steps
  // A lift from the other hand, which carried the object: nothing in the world moved (not a
  // lift from the pile, and not counted as one).
  bool hand_over = false;
  // lift, put-away of a caught object: the way the hand took the object out, as legs (offsets in
  // the world frame, one after the other; see way_out.h); empty otherwise
  std::vector<Eigen::Vector3d> exit_path;
  std::vector<ObjectMotion> moved;            // in scene order
  std::vector<std::string> unintended_falls;  // ids, in scene order
  Scene scene_after;                          // present objects at their poses after settling
  double time_after = 0;                      // simulated seconds
};

// A step that cannot be executed in the world as it is now (the object is gone, the hand is
// busy, the robot cannot reach): not bad input, the world disagrees with the plan.
class StepFailure : public std::runtime_error {
 public:
  // kBlocked: the object cannot be taken out, the movable `blockers` above it are in the way
  // (nothing moved); with only static objects in the way the step is kNotExecutable.
  enum class Kind { kNotExecutable, kUnreachable, kBlocked };
  StepFailure(Kind kind, const std::string& what, std::vector<std::string> blockers = {},
              std::string object = {})
      : std::runtime_error(what),
        kind_(kind),
        blockers_(std::move(blockers)),
        object_(std::move(object)) {}
  Kind kind() const noexcept { return kind_; }
  const std::vector<std::string>& blockers() const noexcept { return blockers_; }
  // kBlocked: what was stuck; kUnreachable: the object the hand could not reach
  const std::string& object() const noexcept { return object_; }

 private:
  Kind kind_;
  std::vector<std::string> blockers_;
  std::string object_;
};

class PlanExecutor {
 public:
  // `reach`, when given, checks every step's hand targets before the hands move (not owned).
  // Throws pileplan::Error for an invalid scene or parameters.
  PlanExecutor(const Scene& scene, const Eigen::Isometry3d& base_in_world,
               const ExecutionParams& params = {}, ReachCheck* reach = nullptr);
  ~PlanExecutor();
  PlanExecutor(const PlanExecutor&) = delete;
  PlanExecutor& operator=(const PlanExecutor&) = delete;

  // Executes push, lift or put-away (domains/pile.pddl), safe or not, then lets the world
  // settle. `name` names the step in messages, e.g. "step 3 (lift box_1 table right)". Throws
  // pileplan::Error when the step names an object or hand that does not exist or an action
  // it cannot execute, StepFailure when the world does not allow it now.
  StepRecord execute(const ScenePlanStep& step, const std::string& name);
  // The pileplan::Error that execute() would throw for the step's names, without executing it.
  void check(const ScenePlanStep& step, const std::string& name) const;

  const PhysicsWorld& world() const;
  const ExecutionParams& params() const;

  // What the planner must start from now. The scene: present objects at their simulated poses,
  // then the objects carried in a hand after a lift (at their last pose). The graph: the
  // support analysis of the present objects, with what monitoring learnt (refuted edges stay
  // removed, confirmed ones become certain), a hand supporting what it holds (instead of
  // anything else). The problem: objects that left the world, and the facts the scene does
  // not carry — (away x), (holding h x), (pushed x) — as an extra PDDL problem.
  Scene planning_scene() const;
  SupportGraph support_graph() const;
  std::string planning_problem() const;
  // Scene ids of the objects in a hand after a lift: carried out of the pile already.
  std::set<std::string> carried() const;

  // Every movable object is away or off the surfaces: none is left on the pile or in a hand.
  bool cleared() const;
  // Objects that fell unintendedly so far, in the order they first fell.
  const std::vector<std::string>& fallen() const;
  // Objects that fell off the surfaces and left the world.
  const std::vector<std::string>& lost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
