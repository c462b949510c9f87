#include "pileplan/grounding/safe_manipulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "pileplan/error.h"
#include "pileplan/grounding/vertical_extent.h"

namespace pileplan::grounding {

const char* to_string(Hand h) {
  return h == Hand::kLeft ? "left" : "right";
}
Hand other(Hand h) {
  return h == Hand::kLeft ? Hand::kRight : Hand::kLeft;
}

void ManipulationParams::validate() const {
  auto bad = [](const char* f, const char* m) { throw Error(SourceLocation{"", 0, 0, f}, m); };
  if (!std::isfinite(approach_distance) || approach_distance < 0)
    bad("approach_distance", "must be >= 0 metres");
  if (!std::isfinite(grasp_clearance) || grasp_clearance < 0)
    bad("grasp_clearance", "must be >= 0");
  if (!std::isfinite(hand_standoff) || hand_standoff < 0) bad("hand_standoff", "must be >= 0");
  if (!std::isfinite(secure_height) || secure_height < 0 || secure_height > 1)
    bad("secure_height", "must be between 0 and 1");
  if (!std::isfinite(carry_height) || carry_height < 0) bad("carry_height", "must be >= 0");
  if (!std::isfinite(carry_reach) || carry_reach < 0) bad("carry_reach", "must be >= 0");
}

HandAssignment choose_hands(const Eigen::Isometry3d& base_in_world, const Object& target) {
  const Eigen::Vector3d local = base_in_world.inverse() * target.position;
  HandAssignment h;
  h.acting = local.y() < 0 ? Hand::kRight : Hand::kLeft;
  h.securing = other(h.acting);
  return h;
}

namespace {

// The horizontal unit direction from the robot's base towards the object.
Eigen::Vector3d away_from_robot(const Object& o, const Eigen::Isometry3d& base_in_world) {
  Eigen::Vector3d d = o.position - base_in_world.translation();
  d.z() = 0;
  if (d.norm() < 1e-9) d = base_in_world.linear().col(0);  // straight ahead
  d.z() = 0;
  return d.normalized();
}

// Distance from the object's centre to its surface along the horizontal unit direction -d
// (towards the robot), at the centre's height.
double reach_to_surface(const Object& o, const Eigen::Vector3d& d) {
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  switch (o.shape) {
    case ShapeType::kBox: {
      // Ray from the centre: the first box face it leaves through.
      const Eigen::Vector3d local = R.transpose() * (-d);
      double t = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i)
        if (std::abs(local[i]) > 1e-12) t = std::min(t, 0.5 * o.extents[i] / std::abs(local[i]));
      return t;
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector3d local = R.transpose() * (-d);
      const double radial = std::hypot(local.x(), local.y());
      double t = std::numeric_limits<double>::infinity();
      if (radial > 1e-12) t = std::min(t, o.radius / radial);
      if (std::abs(local.z()) > 1e-12) t = std::min(t, 0.5 * o.height / std::abs(local.z()));
      return t;
    }
    case ShapeType::kSphere:
      return o.radius;
  }
  return 0;
}

// A box is secured flat against its face that faces the robot most: the palm parallel to the
// face, so that the whole hand keeps the standoff from it and from what is flush with it (a
// palm square to the line from the robot stands askew to the face, one edge closer).
Eigen::Vector3d secure_direction(const Object& o, const Eigen::Vector3d& d) {
  if (o.shape != ShapeType::kBox) return d;  // round: the surface is square to d already
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  const Eigen::Vector3d local = R.transpose() * (-d);
  int i = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(local[k]) > std::abs(local[i])) i = k;
  Eigen::Vector3d n = R.col(i) * (local[i] < 0 ? -1.0 : 1.0);  // out of the face, to the robot
  n.z() = 0;
  return n.norm() > 1e-6 ? Eigen::Vector3d(-n.normalized()) : d;
}

}  // namespace

HandTarget secure_pose(const Object& secured, const Eigen::Isometry3d& base_in_world,
                       const ManipulationParams& params) {
  params.validate();
  const Eigen::Vector3d d = secure_direction(secured, away_from_robot(secured, base_in_world));
  const auto [bottom, top] = vertical_extent(secured);
  HandTarget t;
  t.approach = d;  // palm towards the object
  t.position = secured.position - (reach_to_surface(secured, d) + params.hand_standoff) * d;
  t.position.z() = bottom + params.secure_height * (top - bottom);
  return t;
}

std::vector<HandTarget> secure_poses(const Object& secured, const Eigen::Isometry3d& base_in_world,
                                     const ManipulationParams& params) {
  std::vector<HandTarget> out{secure_pose(secured, base_in_world, params)};
  const auto [bottom, top] = vertical_extent(secured);
  HandTarget above;
  above.approach = -Eigen::Vector3d::UnitZ();
  above.position = secured.position;
  above.position.z() = top + params.hand_standoff;
  out.push_back(above);
  const Eigen::Vector3d d = away_from_robot(secured, base_in_world);
  for (double sign : {1.0, -1.0}) {
    // d turned a quarter turn: from the object's left, then its right, as the robot sees it.
    const Eigen::Vector3d side =
        secure_direction(secured, sign * Eigen::Vector3d(d.y(), -d.x(), 0));
    HandTarget t;
    t.approach = side;
    t.position = secured.position - (reach_to_surface(secured, side) + params.hand_standoff) * side;
    t.position.z() = bottom + params.secure_height * (top - bottom);
    out.push_back(t);
  }
  return out;
}

HandTarget secure_target(const Object& secured, const Eigen::Isometry3d& base_in_world,
                         const ManipulationParams& params, int way) {
  const auto poses = secure_poses(secured, base_in_world, params);
  return way > 0 && way < static_cast<int>(poses.size()) ? poses[static_cast<std::size_t>(way)]
                                                         : poses.front();
}

HandTarget target_pose(const Object& target, Approach approach,
                       const Eigen::Isometry3d& base_in_world, const ManipulationParams& params) {
  params.validate();
  HandTarget t;
  if (approach == Approach::kFromAbove) {
    t.approach = -Eigen::Vector3d::UnitZ();
    t.position = target.position;
    t.position.z() = vertical_extent(target).second + params.grasp_clearance;
  } else {
    const Eigen::Vector3d d = away_from_robot(target, base_in_world);
    t.approach = d;
    t.position = target.position - (reach_to_surface(target, d) + params.hand_standoff) * d;
  }
  return t;
}

std::vector<Eigen::Vector3d> grasp_offsets(const Object& target) {
  std::vector<Eigen::Vector3d> out{Eigen::Vector3d::Zero()};
  const Eigen::Matrix3d r = target.orientation.normalized().toRotationMatrix();
  // (horizontal direction, quarter width along it) per axis that lies across the top.
  std::vector<std::pair<Eigen::Vector3d, double>> along;
  auto add = [&](int i, double extent) {
    Eigen::Vector3d a = r.col(i);
    a.z() = 0;
    const double q = 0.25 * extent * a.norm();
    if (q >= 0.015) along.emplace_back(a.normalized(), q);
  };
  if (target.shape == ShapeType::kBox) {
    int up = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(r(2, i)) > std::abs(r(2, up))) up = i;
    for (int i = 0; i < 3; ++i)
      if (i != up) add(i, target.extents[i]);
    std::stable_sort(along.begin(), along.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
  } else if (target.shape == ShapeType::kCylinder &&
             std::abs(r(2, 2)) < std::cos(std::numbers::pi / 4)) {
    add(2, target.height);  // lying: along its axis
  }
  for (const auto& [dir, q] : along) {
    out.push_back(q * dir);
    out.push_back(-q * dir);
  }
  return out;
}

HandTarget grasp_target(const Object& target, Approach approach,
                        const Eigen::Isometry3d& base_in_world, const ManipulationParams& params,
                        int grasp) {
  HandTarget t = target_pose(target, approach, base_in_world, params);
  if (approach == Approach::kFromAbove && grasp > 0) {
    const auto offsets = grasp_offsets(target);
    if (grasp < static_cast<int>(offsets.size()))
      t.position += offsets[static_cast<std::size_t>(grasp)];
  }
  return t;
}

HandTarget pre_pose(const HandTarget& target, const ManipulationParams& params) {
  params.validate();
  HandTarget p = target;
  p.position -= params.approach_distance * target.approach;
  return p;
}

namespace {

// Half the object's extent along the world's x and y axes (its axis-aligned footprint).
Eigen::Vector2d footprint_half(const Object& o) {
  const Eigen::Matrix3d r = o.orientation.toRotationMatrix();
  Eigen::Vector2d h = Eigen::Vector2d::Zero();
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d half = Eigen::Vector3d::Zero();  // the object's own axis i, half length
    switch (o.shape) {
      case ShapeType::kBox:
        half = 0.5 * o.extents[i] * r.col(i);
        break;
      case ShapeType::kCylinder:
        half = (i == 2 ? 0.5 * o.height : o.radius) * r.col(i);
        break;
      case ShapeType::kSphere:
        half = o.radius * Eigen::Vector3d::Unit(i);
        break;
    }
    h += half.head<2>().cwiseAbs();
  }
  return h;
}

}  // namespace

HandTarget carry_pose(const Object& target, const std::vector<Object>& around,
                      const Eigen::Isometry3d& base_in_world, const ManipulationParams& params) {
  params.validate();
  const double bottom = vertical_extent(target).first;
  const Eigen::Vector2d half = footprint_half(target);
  double rise = params.approach_distance;
  for (const auto& o : around) {
    const Eigen::Vector2d gap =
        (o.position - target.position).head<2>().cwiseAbs() - half - footprint_half(o);
    if (gap.maxCoeff() > params.carry_reach) continue;  // apart along x or y
    rise = std::max(rise, vertical_extent(o).second - bottom + 0.01);
  }
  HandTarget p = target_pose(target, Approach::kFromAbove, base_in_world, params);
  p.position.z() += std::min(rise, params.carry_height);  // up in the world
  return p;
}

IkTarget to_ik_target(const HandTarget& target, const Eigen::Isometry3d& base_in_world) {
  const Eigen::Isometry3d world_to_base = base_in_world.inverse();
  return IkTarget::position_axis(world_to_base * target.position,
                                 (world_to_base.linear() * target.approach).normalized());
}

Eigen::Isometry3d robot_pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

double yaw_of(const Eigen::Isometry3d& base_in_world) {
  return std::atan2(base_in_world.linear()(1, 0), base_in_world.linear()(0, 0));
}

}  // namespace pileplan::grounding
