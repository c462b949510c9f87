// The separating plane of two touching objects and the act relation it implies (paper III-B).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pileplan::grounding {

struct SeparatingPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // centroid of the contact points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, z >= 0 (points upwards)
  double angle_to_gravity_deg = 90;  // 0: vertical plane (contains gravity), 90: horizontal
};

// Through the contact points; the normal is the least-squares plane normal when there are three
// or more non-collinear points (spread of at least `min_spread` metres across the plane), the
// average contact normal otherwise.
SeparatingPlane fit_separating_plane(const std::vector<Eigen::Vector3d>& points,
                                     const std::vector<Eigen::Vector3d>& normals,
                                     double min_spread = 1e-3);

enum class Act { kNone, kAOnB, kBOnA };

// ACT(A, B) when A's centre is above the plane and B's below, ACT(B, A) vice versa.
Act act_relation(const SeparatingPlane& plane, const Eigen::Vector3d& centre_a,
                 const Eigen::Vector3d& centre_b);

}  // namespace pileplan::grounding
