// Scene poses and objects in other frames: where the robot stands, objects in its base frame.
#pragma once

#include <Eigen/Geometry>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

inline Eigen::Isometry3d to_isometry(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = p.position;
  t.linear() = p.orientation.normalized().toRotationMatrix();
  return t;
}

// `o` posed in the frame that `to_frame` maps world coordinates into.
inline Object in_frame(Object o, const Eigen::Isometry3d& to_frame) {
  o.position = to_frame * o.position;
  o.orientation = Eigen::Quaterniond(to_frame.linear()) * o.orientation;
  return o;
}

}  // namespace pileplan::grounding
