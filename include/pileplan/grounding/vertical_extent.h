// An object's extent along the vertical: where a securing hand can press on it, where a grasp
// above it goes, what the floor under a pile is.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// Lowest and highest z of the object.
inline std::pair<double, double> vertical_extent(const Object& o) {
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  double half = 0;
  switch (o.shape) {
    case ShapeType::kBox:
      for (int i = 0; i < 3; ++i) half += 0.5 * o.extents[i] * std::abs(R(2, i));
      break;
    case ShapeType::kCylinder: {
      const double a = std::abs(R(2, 2));
      half = 0.5 * o.height * a + o.radius * std::sqrt(std::max(0.0, 1 - a * a));
      break;
    }
    case ShapeType::kSphere:
      half = o.radius;
      break;
  }
  return {o.position.z() - half, o.position.z() + half};
}

}  // namespace pileplan::grounding
