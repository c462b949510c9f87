// Whether the robot can reach what a plan step asks of its hands, at the objects' poses of now:
// the executor's check before a hand moves (the planner checks only safe steps, at plan time).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

class ReachCheck {
 public:
  ReachCheck(const RobotModel& robot, const BimanualConfig& config, const IkOptions& ik,
             const Eigen::Isometry3d& base_in_world, const ManipulationParams& params = {});
  ~ReachCheck();
  ReachCheck(const ReachCheck&) = delete;
  ReachCheck& operator=(const ReachCheck&) = delete;

  // The acting hand at the pre-pose of `target` (approached as `approach`) and, for a safe
  // step, the other hand at `secured`'s secure pose; without one, the other hand keeps the
  // position it has in the rest posture. nullopt when IK finds a solution, else the reason.
  std::optional<std::string> unreachable(Hand acting, const Object& target, Approach approach,
                                         const Object* secured = nullptr);

 private:
  Eigen::Isometry3d base_;
  ManipulationParams params_;
  std::unique_ptr<BimanualIkSolver> solver_;
};

}  // namespace pileplan::grounding
