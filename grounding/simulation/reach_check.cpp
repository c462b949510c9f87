#include "pileplan/grounding/reach_check.h"

#include <cmath>

#include "pileplan/grounding/scene_frames.h"

namespace pileplan::grounding {

namespace {

// The plan kept `min_clearance` (a margin for what perception and the world's creep do between
// planning and acting); at the step, in the world as it is then, half of it is kept: objects
// settle by millimetres after every step, and a plan's 11 mm became 4 mm.
IkOptions execution_options(IkOptions ik) {
  ik.min_clearance *= 0.5;
  return ik;
}

}  // namespace

ReachCheck::ReachCheck(const RobotModel& robot, const BimanualConfig& config, const IkOptions& ik,
                       const Eigen::Isometry3d& base_in_world, const ManipulationParams& params,
                       bool pile_obstacles)
    : base_(base_in_world),
      params_(params),
      pile_obstacles_(pile_obstacles),
      solver_(std::make_unique<BimanualIkSolver>(robot, config, execution_options(ik))) {
  params_.validate();
}

ReachCheck::~ReachCheck() = default;

std::optional<std::string> ReachCheck::unreachable(Hand acting, const Object& target,
                                                   Approach approach, const Object* secured,
                                                   const Scene* world,
                                                   const PlannedReach& planned) {
  const Eigen::Isometry3d base = planned.stand.value_or(base_);
  std::vector<ClearanceObstacle> obstacles;
  if (world && solver_->clearance()) {
    const Eigen::Isometry3d to_base = base.inverse();
    for (const Object& o : world->objects) {
      if (!o.is_static && !pile_obstacles_) continue;
      ClearanceObstacle c;
      c.object = in_frame(o, to_base);
      // Ids name the same object in the world and in the step.
      if (o.id == target.id)
        c.touching_links =
            acting == Hand::kLeft ? solver_->left_hand_links() : solver_->right_hand_links();
      if (secured && o.id == secured->id)
        c.touching_links =
            acting == Hand::kLeft ? solver_->right_hand_links() : solver_->left_hand_links();
      obstacles.push_back(std::move(c));
    }
  }
  solver_->set_obstacles(std::move(obstacles));
  const HandTarget act =
      pre_pose(grasp_target(target, approach, base, params_, planned.grasp), params_);
  const IkTarget a = to_ik_target(act, base);
  IkTarget b;
  if (secured) {
    b = to_ik_target(secure_target(*secured, base, params_, planned.secure), base);
  } else {
    // The idle hand stays where the rest posture puts it (position only: it may turn).
    const Eigen::VectorXd& rest = solver_->rest_posture();
    const Eigen::Isometry3d idle =
        acting == Hand::kLeft ? solver_->right_pose(rest) : solver_->left_pose(rest);
    b = IkTarget::position_only(idle.translation());
  }
  Eigen::VectorXd start = solver_->rest_posture();
  const auto& names = solver_->variable_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (const auto it = planned.joints.find(names[i]);
        it != planned.joints.end() && std::isfinite(it->second))
      start[static_cast<Eigen::Index>(i)] = it->second;
  const IkResult r =
      acting == Hand::kLeft ? solver_->solve(a, b, start) : solver_->solve(b, a, start);
  if (r.feasible) return std::nullopt;
  std::string why = std::string("no IK solution for the ") + to_string(acting) +
                    " hand at the pre-pose of " + target.id;
  if (secured)
    why += " with the " + std::string(to_string(other(acting))) + " hand securing " + secured->id;
  if (r.clearance_checked && r.clearance.distance < solver_->options().min_clearance)
    return why + " clear of the links and objects (closest: " + r.clearance.a + " and " +
           r.clearance.b + ")";
  return why + " (" + r.status + ")";
}

}  // namespace pileplan::grounding
