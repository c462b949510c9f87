// How close the robot's links come to each other and to the scene's objects: the clearance that
// collision-aware IK keeps (docs/kinematics.md, "Link shapes and clearance"). Distances come
// from FCL between the links' URDF collision shapes and the objects' primitives. SI units,
// robot base frame.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// A scene object the links must keep clear of, posed in the robot's base frame. The links in
// `touching_links` may touch it (a hand at the face it grasps or secures).
struct ClearanceObstacle {
  Object object;
  std::vector<std::string> touching_links;
};

// The closest pair of a configuration: two links, or a link and an obstacle (`b` is then the
// obstacle's id and `b_is_obstacle` is set). Distance negative when they overlap.
struct ClearancePair {
  double distance = std::numeric_limits<double>::infinity();
  std::string a, b;
  bool b_is_obstacle = false;
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero(), point_b = Eigen::Vector3d::Zero();
};

class RobotClearance {
 public:
  // `variables`: the joints a configuration x holds, in order (the IK solver's variables);
  // every other joint stays at `held` (joint name -> value; 0 when not named). Link pairs are
  // never checked when they are joined by at most one movable joint (neighbours touch at
  // their joint), or when they are closer than `ignore_below` at the `reference`
  // configuration (they touch in the rest posture by design), or named in `ignore`. Throws
  // pileplan::Error for a name in `ignore` that is not a link of the model.
  RobotClearance(const RobotModel& model, const std::string& base_frame,
                 const std::vector<std::string>& variables,
                 const std::map<std::string, double>& held, const Eigen::VectorXd& reference,
                 double ignore_below,
                 const std::vector<std::pair<std::string, std::string>>& ignore = {});
  ~RobotClearance();
  RobotClearance(const RobotClearance&) = delete;
  RobotClearance& operator=(const RobotClearance&) = delete;

  // Whether the model has collision shapes at all (without, every clearance is infinite).
  bool has_shapes() const;
  // The pairs of links checked against each other, as "a|b", sorted (for docs and tests).
  std::vector<std::string> self_pairs() const;

  void set_obstacles(std::vector<ClearanceObstacle> obstacles);
  const std::vector<ClearanceObstacle>& obstacles() const;

  // The closest checked pair at x (infinite distance when nothing is checked).
  ClearancePair closest(const Eigen::VectorXd& x) const;
  // Whether every checked pair is at least d apart at x (stops at the first that is not: a
  // cheaper question than the closest pair's distance).
  bool keeps(const Eigen::VectorXd& x, double d) const;

  // Every checked pair closer than `within` at x, with the gradient of its distance by x.
  struct Near {
    ClearancePair pair;
    Eigen::VectorXd gradient;
  };
  std::vector<Near> near(const Eigen::VectorXd& x, double within) const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
