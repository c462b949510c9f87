#include "separating_plane.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pileplan::grounding {

SeparatingPlane fit_separating_plane(const std::vector<Eigen::Vector3d>& points,
                                     const std::vector<Eigen::Vector3d>& normals,
                                     double min_spread) {
  SeparatingPlane p;
  if (points.empty()) return p;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& x : points) centroid += x;
  centroid /= static_cast<double>(points.size());
  p.point = centroid;

  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  bool fitted = false;
  if (points.size() >= 3) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& x : points) cov += (x - centroid) * (x - centroid).transpose();
    cov /= static_cast<double>(points.size());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    // Eigenvalues ascending: the middle one measures the spread across the second in-plane axis.
    if (es.info() == Eigen::Success &&
        std::sqrt(std::max(0.0, es.eigenvalues()[1])) >= min_spread) {
      n = es.eigenvectors().col(0);
      fitted = true;
    }
  }
  if (!fitted) {
    // Normals of one contact set all point from the same object to the other, so they add up.
    for (const auto& k : normals) n += k;
  }
  if (n.norm() < 1e-12) n = Eigen::Vector3d::UnitZ();
  n.normalize();
  if (n.z() < 0) n = -n;
  p.normal = n;
  p.angle_to_gravity_deg = std::asin(std::clamp(n.z(), 0.0, 1.0)) * 180.0 / std::numbers::pi;
  return p;
}

Act act_relation(const SeparatingPlane& plane, const Eigen::Vector3d& centre_a,
                 const Eigen::Vector3d& centre_b, const Extent& extent_a, const Extent& extent_b) {
  const double sa = plane.normal.dot(centre_a - plane.point);
  const double sb = plane.normal.dot(centre_b - plane.point);
  if (plane.normal.z() <= 0) return Act::kNone;  // exactly vertical: no up side
  if (sa > 0 && sb < 0) return Act::kAOnB;
  if (sb > 0 && sa < 0) return Act::kBOnA;
  if (extent_a.min > extent_b.min && extent_a.max > extent_b.max) return Act::kAOnB;
  if (extent_b.min > extent_a.min && extent_b.max > extent_a.max) return Act::kBOnA;
  return Act::kNone;
}

}  // namespace pileplan::grounding
