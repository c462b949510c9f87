// The separating-axis test with the gap kept instead of a yes/no: the distance between two
// convex sets is at least their projections' gap along any unit axis.
#include "oriented_box.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pileplan::grounding {

double gap(const OrientedBox& a, const OrientedBox& b) {
  // Everything in a's frame: b's axes are the columns of r, the centres' offset is t.
  const Eigen::Matrix3d r = a.axes.transpose() * b.axes;
  const Eigen::Vector3d t = a.axes.transpose() * (b.centre - a.centre);
  const Eigen::Matrix3d abs_r = r.cwiseAbs();
  double best = 0;
  // Projected half widths of both boxes on axis l (a's frame, any length) and the gap, per unit.
  auto along = [&](const Eigen::Vector3d& l) {
    const double length = l.norm();
    if (length < 1e-9) return;  // parallel edges: a face normal covers this axis
    const double ra = a.half.dot(l.cwiseAbs());
    const double rb = b.half.dot((r.transpose() * l).cwiseAbs());
    best = std::max(best, (std::abs(t.dot(l)) - ra - rb) / length);
  };
  for (int i = 0; i < 3; ++i) {
    best = std::max(best, std::abs(t[i]) - a.half[i] - b.half.dot(abs_r.row(i)));
    best = std::max(best, std::abs(t.dot(r.col(i))) - a.half.dot(abs_r.col(i)) - b.half[i]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) along(Eigen::Vector3d::Unit(i).cross(r.col(j)));
  return best;
}

}  // namespace pileplan::grounding
