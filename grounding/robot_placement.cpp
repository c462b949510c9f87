#include "pileplan/grounding/robot_placement.h"

#include <cmath>
#include <limits>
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

RobotPlacement place_robot(const Scene& scene, const RobotModel& robot,
                           const BimanualConfig& config, const IkOptions& ik) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int movable = 0;
  for (const auto& o : scene.objects)
    if (!o.is_static) {
      centroid += o.position;
      ++movable;
    }
  if (movable == 0) fail("placing the robot: the scene has no movable object to face");
  centroid /= movable;

  const Object* table = nullptr;
  double table_area = -1;
  for (const auto& o : scene.objects) {
    if (!o.is_static || o.shape != ShapeType::kBox) continue;
    const Footprint f = footprint(o);
    if (vertical_extent(o).second > centroid.z() || !over(o, f, centroid)) continue;
    const double area = 4 * f.half[0] * f.half[1];
    if (area > table_area) {
      table_area = area;
      table = &o;
    }
  }
  if (!table) fail("placing the robot: no static box lies under the movable objects (the table)");
  const Footprint f = footprint(*table);
  const double top = vertical_extent(*table).second;

  RobotPlacement out;
  out.table = table->id;
  out.faced_from = scene.camera_pose ? "camera" : "origin";
  const Eigen::Vector3d view =
      scene.camera_pose ? scene.camera_pose->position : Eigen::Vector3d::Zero();
  // The side the viewpoint lies furthest beyond: its outward normal n and half-width h.
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  double h = 0, beyond = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (f.dir[k].norm() < 0.5) continue;  // a box on its edge: no side along this axis
    for (const double s : {1.0, -1.0}) {
      const double d = (view - table->position).dot(s * f.dir[k]) - f.half[k];
      if (d > beyond) {
        beyond = d;
        n = s * f.dir[k];
        h = f.half[k];
      }
    }
  }
  // On the edge's line, in line with the pile; the robot looks along -n.
  Eigen::Vector3d edge = centroid + (h - (centroid - table->position).dot(n)) * n;
  edge.z() = top - config.work_height;
  const double yaw = std::atan2(-n.y(), -n.x());

  BimanualIkSolver solver(robot, config, ik);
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
    out.base = base;
    out.edge_distance = d;
    return out;
  }
  fail("placing the robot: nowhere within 1.5 m of the edge of \"" + table->id +
       "\" does the robot stand clear of the furniture");
}

}  // namespace pileplan::grounding
