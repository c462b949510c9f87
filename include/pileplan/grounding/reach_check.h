// Whether the robot can reach what a plan step asks of its hands, at the objects' poses of now:
// the executor's check before a hand moves (the planner checks at plan time, with the poses
// it perceived then). With link shapes, the solution keeps the IK's clearance from the world's
// objects as they are now.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// What a plan step's details say of how the step is done: the plan's own IK solution of it
// (joint name -> value), where the robot stands for it (robot_stands.h; nullopt: the base
// this check was made with), which point of the target's top the hand takes from above
// (grasp_offsets; 0 the centre), and where the securing hand holds (secure_poses; 0 the side
// facing the robot).
struct PlannedReach {
  std::map<std::string, double> joints;
  std::optional<Eigen::Isometry3d> stand;
  int grasp = 0;
  int secure = 0;
};

class ReachCheck {
 public:
  // `pile_obstacles`: the movable objects are obstacles too (as the pile plugin's option),
  // not only the static ones.
  ReachCheck(const RobotModel& robot, const BimanualConfig& config, const IkOptions& ik,
             const Eigen::Isometry3d& base_in_world, const ManipulationParams& params = {},
             bool pile_obstacles = true);
  ~ReachCheck();
  ReachCheck(const ReachCheck&) = delete;
  ReachCheck& operator=(const ReachCheck&) = delete;

  // The acting hand at the pre-pose of `target` (approached as `approach`) and, for a safe
  // step, the other hand at `secured`'s secure pose; without one, the other hand keeps the
  // position it has in the rest posture. `world` (world frame, may be null): the objects to keep
  // clear of; the acting hand may touch `target`, the other hand `secured`; half the options'
  // min_clearance is kept (the plan kept all of it; objects creep by millimetres between
  // planning and the step). `planned`: the stand, the grasp point and the secure pose as the plan
  // has them, and its joints as the first start (objects move by millimetres, and from it a
  // solution is near; a fresh start can miss one that exists). nullopt when IK finds a solution,
  // else the reason.
  std::optional<std::string> unreachable(Hand acting, const Object& target, Approach approach,
                                         const Object* secured = nullptr,
                                         const Scene* world = nullptr,
                                         const PlannedReach& planned = {});

 private:
  Eigen::Isometry3d base_;
  ManipulationParams params_;
  bool pile_obstacles_;
  std::unique_ptr<BimanualIkSolver> solver_;
};

}  // namespace pileplan::grounding
