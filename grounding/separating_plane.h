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

// The interval an object covers along a unit direction: [min, max] of x·n over its points.
struct Extent {
  double min = 0, max = 0;
};

// ACT(A, B) when A's centre is above the plane and B's below, ACT(B, A) vice versa. When both
// centres lie on the same side — a large object whose centre is far from a tilted contact, such
// as a table under a board standing on its edge — A is above B when A's extent along the normal
// lies higher at both ends than B's.
Act act_relation(const SeparatingPlane& plane, const Eigen::Vector3d& centre_a,
                 const Eigen::Vector3d& centre_b, const Extent& extent_a, const Extent& extent_b);

}  // namespace pileplan::grounding
