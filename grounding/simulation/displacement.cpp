// How far a body moved: turning that leaves the space a shape fills unchanged is no motion.
#include <cmath>

#include "pileplan/grounding/physics_world.h"

namespace pileplan::grounding {

Displacement displacement(const Object& shape, const Pose& from, const Pose& to) {
  Displacement d;
  d.distance = (to.position - from.position).norm();
  const Eigen::Quaterniond a = from.orientation.normalized(), b = to.orientation.normalized();
  double angle = 0;
  switch (shape.shape) {
    case ShapeType::kSphere:
      break;
    case ShapeType::kCylinder: {  // the tilt of its axis (atan2: exact for small angles too)
      const Eigen::Vector3d u = a * Eigen::Vector3d::UnitZ(), v = b * Eigen::Vector3d::UnitZ();
      angle = std::atan2(u.cross(v).norm(), u.dot(v));
      break;
    }
    case ShapeType::kBox: {  // the angle of the relative rotation
      const Eigen::Quaterniond q = a.conjugate() * b;
      angle = 2 * std::atan2(q.vec().norm(), std::abs(q.w()));
      break;
    }
  }
  d.angle_deg = angle * 180 / M_PI;
  return d;
}

}  // namespace pileplan::grounding
