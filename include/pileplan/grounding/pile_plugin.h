// pileplan's geometric grounding plugin: the planner's facts from a scene's support graph, and
// the feasibility of safe bimanual steps from Algorithm 1's poses and bimanual IK.
#pragma once

#include <Eigen/Geometry>
#include <condition_variable>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"
#include "pileplan/planner/grounding_plugin.h"

namespace pileplan::grounding {

struct PilePluginOptions {
  // Names the domain uses (domains/pile.pddl).
  std::string item_type = "item";        // movable objects
  std::string surface_type = "surface";  // static objects
  std::string hand_type = "hand";
  std::string left_hand = "left", right_hand = "right";
  std::string support_predicate = "supp";  // (supp supporter supported)
  std::string free_predicate = "free";     // (free hand)
  std::string away_predicate = "away";     // (away item): put away, off the pile
  // How the acting hand approaches its target, per action name; others: default_approach.
  std::map<std::string, Approach> approach_by_action = {{"lift", Approach::kFromAbove},
                                                        {"push", Approach::kFromFront}};
  Approach default_approach = Approach::kFromAbove;
  // Actions that carry an object the hand holds out of the pile: checked with the hand at the
  // carry pose (the object's lift target pose raised by manipulation.carry_height, else only
  // until it clears its neighbours: carry_pose).
  std::set<std::string> carry_actions = {"put-away"};
  // Scene ids of objects a hand has carried out of the pile already (lifted in a step executed
  // before this plan): a carry action on them is not checked again, and they are no obstacles
  // of other steps (the scene has them where they were last seen, not in the hand).
  std::set<std::string> carried;
  ManipulationParams manipulation;
  // ChooseHands: the hand on the target's side acts; the mirrored assignment is used only when
  // that one is infeasible or needs objects away that the mirrored one does not.
  bool prefer_chosen_hands = true;
  // Check plain lifts and pushes for reach and clearance too (check_step), at the pre-pose
  // and the target pose, the other hand at rest.
  bool check_plain_steps = true;
  // The IK checks keep the clearance from the movable objects too, not only from the static
  // ones (the table) and between the links; an object in the way becomes a condition of the
  // step: (away X) first (docs/safe-plans.md, "Clearance").
  bool pile_obstacles = true;
  // When the IK solution around what never moves comes too close to more movable objects than
  // this, no other way around them is sought: they are the objects to put away first. (A way
  // around 3 or more was found for 7 % of such checks on 15-object piles, at the cost of about
  // half of all IK time; docs/safe-plans.md, "Clearance".)
  int max_detour_blockers = 2;
  // Threads that check the steps prepared together (prepare: a plan's unchecked steps), one IK
  // solver pair each; 0: one per core. The answers do not depend on it.
  int ik_threads = 0;
};

class PilePlugin : public planner::GroundingPlugin {
 public:
  // Facts: every edge of `graph` is a (supp a b) fact, certain edges true, unknown and
  // uncertain ones uncertain; a hand is free unless it supports something. `graph`'s vertices
  // are scene ids or hand names (a corrected graph G_new holds the securing hand). Throws
  // pileplan::Error when a vertex is neither, or a scene id is the name of a hand, or the
  // robot (with link shapes and clearance on) stands inside a static object such as the table.
  PilePlugin(const Scene& scene, const SupportGraph& graph, const RobotModel& robot,
             const BimanualConfig& config, const IkOptions& ik,
             const Eigen::Isometry3d& base_in_world, PilePluginOptions options = {});
  ~PilePlugin() override;

  std::vector<planner::PluginObject> objects() const override;
  std::vector<planner::PluginFact> initial_facts() const override;
  // An acting hand that takes its object from above takes it at the centre of its top, or,
  // where a neighbour is in the way there, at the first other point of grasp_offsets that
  // needs nothing away (details: "grasp", the index).
  // Feasible when the acting hand's pre-pose and the securing hand's secure pose have a
  // bimanual IK solution that keeps the clearance (IkOptions) from the scene's objects, the
  // hands excepted from the objects they act on and secure; the details are JSON: hands,
  // poses (world frame), IK result and clearance.
  planner::StepAnnotation check_safe_step(const planner::SafeStepQuery& query) override;
  // A plain lift or push (an action of approach_by_action): feasible when the acting hand
  // reaches both its pre-pose and its target pose, the other hand at its rest position, with
  // the clearance kept. The scene is the one given, but for what the target holds up (gone by
  // the time it can be lifted): objects other steps remove first are still in the way, so the
  // answer holds in every state where the step can run. A carry action (put-away): feasible
  // when the hand holding its object reaches the carry pose above where it took it, the other
  // hand at rest (where the object goes beyond is not modelled). Other actions are applicable
  // without a check.
  planner::StepAnnotation check_step(const planner::StepQuery& query) override;
  // Checks these steps on ik_threads threads (each step's IK problems are independent of the
  // others'); the asks that follow are answered from what they found.
  void prepare(const std::vector<planner::StepQuery>& plain,
               const std::vector<planner::SafeStepQuery>& safe) override;

  // IK problems solved (each once, whichever thread solved it).
  std::size_t ik_solves() const;
  // Steps prepare() shared among several threads (the first it checks alone: see prepare).
  std::size_t parallel_checks() const { return parallel_checks_; }

 private:
  // One IK solver pair per thread: solvers are not thread-safe.
  struct Arms {
    std::unique_ptr<BimanualIkSolver> solver;
    std::unique_ptr<BimanualIkSolver> quick;  // solver's options with at most 3 restarts
  };
  planner::StepAnnotation answer_step(const planner::StepQuery& query, Arms& arms);
  planner::StepAnnotation answer_safe_step(const planner::SafeStepQuery& query, Arms& arms);
  struct Solved {
    int grasp = 0;   // the point of the target's top the acting hand takes (grasp_offsets)
    int secure = 0;  // where the securing hand holds the secured object (secure_poses)
    int points = 1;  // pairs of grasp point and secure pose tried (each one IK problem)
    HandTarget acting_pose, securing_pose;
    IkResult ik;
    std::vector<std::string> blockers;  // movable objects in the way: put away first
    // When every point has something in the way: the other points' feasible answers (ways of
    // their own; the step's answer drops those that need all another needs).
    std::vector<Solved> others;
  };
  const Solved& solve(const Object& target, const Object& secured, Approach approach, Hand acting,
                      Arms& arms);
  struct Reached {
    int grasp = 0, points = 1;  // as Solved's (each point two IK problems)
    HandTarget pre_pose, target_pose;
    IkResult pre, at;                   // the acting hand at the pre-pose and at the target pose
    std::vector<std::string> blockers;  // movable objects in the way: put away first
    std::vector<Reached> others;        // as Solved's
  };
  // IK for each target pair in `targets` (left, right) among `obstacles`: first around the
  // static ones and `keep` (the objects the step acts on and secures), then, when that
  // solution comes too close to movable objects, among all with a few restarts; failing that,
  // those movable objects are `blockers` (put away first) and the first solution is returned.
  std::vector<IkResult> solve_around(const std::vector<std::pair<IkTarget, IkTarget>>& targets,
                                     const std::vector<ClearanceObstacle>& obstacles,
                                     const std::set<std::string>& keep,
                                     std::vector<std::string>& blockers, Arms& arms);
  const Reached& reach(const Object& target, Approach approach, Hand acting, Arms& arms);
  struct Carried {
    HandTarget pose;                    // the carry pose
    IkResult ik;                        // the holding hand there, the other at rest
    std::vector<std::string> blockers;  // movable objects in the way: put away first
    int solves = 0;                     // IK problems (0: the lift's pre-pose answered)
  };
  const Carried& carry(const Object& target, Hand acting, Arms& arms);
  // The other hand's target while one acts alone: where the rest posture has it.
  IkTarget idle_hand(Hand acting) const;
  // Why `r` is no answer: "no [collision-free ]IK solution: left hand at the <where> (…)".
  std::string unreached(const IkResult& r, Hand acting, const std::string& where) const;
  // The step needs `blockers` away first: (away X) conditions, and the reason "<who> X now is".
  void needs_away(planner::StepAnnotation& a, const std::vector<std::string>& blockers,
                  const std::string& who) const;
  // Another way of the step (another grasp point) that needs `blockers` away.
  void add_way(planner::StepAnnotation& a, const std::vector<std::string>& blockers,
               std::string details, const std::string& who) const;
  planner::StepAnnotation check_carry(const planner::StepQuery& query, const Object& target,
                                      Hand acting, Arms& arms);
  // The scene's objects in the base frame, but those `acted_on` holds up (they are gone before
  // the step); the hands' links may touch `acted_on` (the acting hand) and `secured` (the other
  // hand).
  std::vector<ClearanceObstacle> obstacles(const Object* acted_on, Hand acting,
                                           const Object* secured) const;
  const Object* object(const std::string& pddl_name) const;
  // The object a carry action's step carries: the argument that names a movable scene object
  // (put-away: ?h ?a); null when none does.
  const Object* carried_object(const planner::StepQuery& query) const;
  // Throws pileplan::Error when the robot in its rest posture overlaps a static object.
  void check_robot_placement();
  std::string pddl_name(const Object& o) const;

  Scene scene_;
  SupportGraph graph_;
  Eigen::Isometry3d base_;
  PilePluginOptions options_;
  std::vector<Arms> arms_;  // the first answers the asks, the others help prepare()
  const BimanualIkSolver& solver() const { return *arms_.front().solver; }
  // Shared by the threads of prepare(): entries are added under the lock, never changed; the
  // keys being solved are busy (the threads that need them wait).
  mutable std::mutex cache_mutex_;
  std::condition_variable cache_solved_;
  std::map<std::tuple<std::string, std::string, int, int>, Solved> ik_cache_;
  std::map<std::tuple<std::string, int, int>, Reached> step_cache_;
  std::map<std::tuple<std::string, int>, Carried> carry_cache_;
  std::set<std::tuple<std::string, std::string, int, int>> ik_busy_;
  std::set<std::tuple<std::string, int, int>> step_busy_;
  std::set<std::tuple<std::string, int>> carry_busy_;
  // prepare()'s answers (or what checking the step threw), for the asks that follow.
  struct Prepared {
    planner::StepAnnotation answer;
    std::exception_ptr error;
  };
  std::map<planner::StepQuery, Prepared> prepared_plain_;
  std::map<planner::SafeStepQuery, Prepared> prepared_safe_;
  std::size_t parallel_checks_ = 0;
};

}  // namespace pileplan::grounding
