#include "pileplan/grounding/robot_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_clearance.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene_frames.h"
#include "pileplan/grounding/vertical_extent.h"

namespace pileplan::grounding {

namespace {

constexpr double kStep = 0.01;  // m, how far the base moves back per try
constexpr int kMaxSteps = 150;  // 1.5 m from the edge

[[noreturn]] void fail(const std::string& m) {
  throw Error(SourceLocation{"", 0, 0, "robot_pose"}, m);
}

// A box's two sides about the vertical: the horizontal unit directions of its two axes that
// are not the one closest to vertical, and its half-width along each.
struct Footprint {
  Eigen::Vector3d dir[2];
  double half[2] = {0, 0};
};

Footprint footprint(const Object& o) {
  const Eigen::Matrix3d r = o.orientation.normalized().toRotationMatrix();
  int up = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(r(2, i)) > std::abs(r(2, up))) up = i;
  Footprint f;
  int k = 0;
  for (int i = 0; i < 3; ++i) {
    if (i == up) continue;
    Eigen::Vector3d a = r.col(i);
    a.z() = 0;
    f.half[k] = 0.5 * o.extents[i] * a.norm();
    f.dir[k++] = a.norm() < 1e-9 ? Eigen::Vector3d::Zero() : a.normalized();
  }
  return f;
}

// Whether p (horizontally) lies within the footprint.
bool over(const Object& o, const Footprint& f, const Eigen::Vector3d& p) {
  for (int k = 0; k < 2; ++k)
    if (std::abs((p - o.position).dot(f.dir[k])) > f.half[k]) return false;
  return true;
}

}  // namespace

bool on_top_of(const Object& o, const Eigen::Vector3d& point, double tolerance) {
  return o.shape == ShapeType::kBox && over(o, footprint(o), point) &&
         std::abs(point.z() - vertical_extent(o).second) <= tolerance;
}

namespace {

struct TableAt {
  const Object* table = nullptr;
  Footprint f;
  double top = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

// The movable objects' centroid and the table under it (RobotPlacement's doc).
TableAt find_table(const Scene& scene) {
  TableAt t;
  int movable = 0;
  for (const auto& o : scene.objects)
    if (!o.is_static) {
      t.centroid += o.position;
      ++movable;
    }
  if (movable == 0) fail("placing the robot: the scene has no movable object to face");
  t.centroid /= movable;
  double table_area = -1;
  for (const auto& o : scene.objects) {
    if (!o.is_static || o.shape != ShapeType::kBox) continue;
    const Footprint f = footprint(o);
    if (vertical_extent(o).second > t.centroid.z() || !over(o, f, t.centroid)) continue;
    const double area = 4 * f.half[0] * f.half[1];
    if (area > table_area) {
      table_area = area;
      t.table = &o;
      t.f = f;
    }
  }
  if (!t.table) fail("placing the robot: no static box lies under the movable objects (the table)");
  t.top = vertical_extent(*t.table).second;
  return t;
}

// The table's sides: outward normal and half-width, in a fixed order (+a, -a, +b, -b).
std::vector<std::pair<Eigen::Vector3d, double>> sides(const Footprint& f) {
  std::vector<std::pair<Eigen::Vector3d, double>> out;
  for (int k = 0; k < 2; ++k) {
    if (f.dir[k].norm() < 0.5) continue;  // a box on its edge: no side along this axis
    for (const double s : {1.0, -1.0}) out.emplace_back(s * f.dir[k], f.half[k]);
  }
  return out;
}

// Facing across the side with outward normal n (half-width h), on the edge's line through the
// pile's centroid, moved back from the edge in 1 cm steps until the rest posture keeps the
// clearance from the furniture; nullopt when nowhere within 1.5 m is.
std::optional<RobotPlacement> stand_at(const Scene& scene, const TableAt& t,
                                       const Eigen::Vector3d& n, double h, double z,
                                       BimanualIkSolver& solver, const IkOptions& ik) {
  Eigen::Vector3d edge = t.centroid + (h - (t.centroid - t.table->position).dot(n)) * n;
  edge.z() = z;
  const double yaw = std::atan2(-n.y(), -n.x());
  const RobotClearance* clearance = solver.clearance();
  for (int step = 0; step <= kMaxSteps; ++step) {
    const double d = step * kStep;
    const Eigen::Vector3d p = edge + d * n;
    const Eigen::Isometry3d base = robot_pose(p.x(), p.y(), p.z(), yaw);
    if (clearance) {
      std::vector<ClearanceObstacle> furniture;
      for (const auto& o : scene.objects)
        if (o.is_static) furniture.push_back({in_frame(o, base.inverse()), {}});
      solver.set_obstacles(std::move(furniture));
      if (clearance->closest(solver.rest_posture()).distance < ik.min_clearance) continue;
    }
    RobotPlacement out;
    out.table = t.table->id;
    out.base = base;
    out.edge_distance = d;
    return out;
  }
  return std::nullopt;
}

}  // namespace

RobotPlacement place_robot(const Scene& scene, const RobotModel& robot,
                           const BimanualConfig& config, const IkOptions& ik) {
  const TableAt t = find_table(scene);
  const Eigen::Vector3d view =
      scene.camera_pose ? scene.camera_pose->position : Eigen::Vector3d::Zero();
  // The side the viewpoint lies furthest beyond.
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  double h = 0, beyond = -std::numeric_limits<double>::infinity();
  for (const auto& [normal, half] : sides(t.f)) {
    const double d = (view - t.table->position).dot(normal) - half;
    if (d > beyond) {
      beyond = d;
      n = normal;
      h = half;
    }
  }
  BimanualIkSolver solver(robot, config, ik);
  auto out = stand_at(scene, t, n, h, t.top - config.work_height, solver, ik);
  if (!out)
    fail("placing the robot: nowhere within 1.5 m of the edge of \"" + t.table->id +
         "\" does the robot stand clear of the furniture");
  out->faced_from = scene.camera_pose ? "camera" : "origin";
  return *out;
}

std::vector<Eigen::Isometry3d> other_stands(const Scene& scene, const Eigen::Isometry3d& base,
                                            const RobotModel& robot, const BimanualConfig& config,
                                            const IkOptions& ik) {
  const TableAt t = find_table(scene);
  const Eigen::Vector3d p = base.translation();
  // The side the robot stands at now: the one it is furthest beyond.
  const auto all = sides(t.f);
  std::size_t at = 0;
  double beyond = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const double d = (p - t.table->position).dot(all[i].first) - all[i].second;
    if (d > beyond) {
      beyond = d;
      at = i;
    }
  }
  BimanualIkSolver solver(robot, config, ik);
  std::vector<std::pair<double, Eigen::Isometry3d>> found;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i == at) continue;
    // At the base's height: the robot walks around the table, it does not change its stature.
    if (auto s = stand_at(scene, t, all[i].first, all[i].second, p.z(), solver, ik)) {
      Eigen::Vector3d d = s->base.translation() - t.centroid;
      d.z() = 0;
      found.emplace_back(d.norm(), s->base);
    }
  }
  // Nearest to the pile first (stable: ties keep the sides' order).
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Isometry3d> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace pileplan::grounding
