// Oriented boxes and a cheap lower bound on the distance between two of them: the prefilter
// that keeps most pairs of links and pile objects away from FCL's GJK.
#pragma once

#include <Eigen/Core>

namespace pileplan::grounding {

struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: the box's unit axes
  Eigen::Vector3d half = Eigen::Vector3d::Zero();      // half extents along them
};

// The largest gap between the boxes' projections on the 15 axes of the separating-axis test
// (each face normal, each cross product of edge directions): a lower bound on the Euclidean
// distance between anything inside the two boxes, 0 when the projections overlap on every axis.
double gap(const OrientedBox& a, const OrientedBox& b);

}  // namespace pileplan::grounding
