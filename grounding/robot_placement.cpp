#include "pileplan/grounding/robot_placement.h"

#include <cmath>
#include <limits>
#include <vector>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_clearance.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene_frames.h"

namespace pileplan::grounding {

namespace {

constexpr double kStep = 0.01;        // m, how far the base moves back per try
constexpr double kMaxDistance = 1.5;  // m, from the edge

[[noreturn]] void fail(const std::string& m) {
  throw Error(SourceLocation{"", 0, 0, "robot_pose"}, m);
}

// A box's axes in the world; `up` the one closest to vertical.
struct BoxFrame {
  Eigen::Vector3d axis[3];
  int up = 2;
  double half[3];
};

BoxFrame box_frame(const Object& o) {
  BoxFrame f;
  const Eigen::Matrix3d r = o.orientation.normalized().toRotationMatrix();
  double best = -1;
  for (int i = 0; i < 3; ++i) {
    f.axis[i] = r.col(i);
    f.half[i] = 0.5 * o.extents[i];
    if (std::abs(f.axis[i].z()) > best) {
      best = std::abs(f.axis[i].z());
      f.up = i;
    }
  }
  return f;
}

double top_of(const Object& o, const BoxFrame& f) {
  double z = o.position.z();
  for (int i = 0; i < 3; ++i) z += f.half[i] * std::abs(f.axis[i].z());
  return z;  // the highest corner
}

// Whether p (horizontally) lies within the box's footprint.
bool over(const Object& o, const BoxFrame& f, const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) {
    if (i == f.up) continue;
    Eigen::Vector3d a = f.axis[i];
    a.z() = 0;
    if (a.norm() < 1e-9) continue;
    const double len = a.norm();
    if (std::abs((p - o.position).dot(a / len)) > f.half[i] * len) return false;
  }
  return true;
}

}  // namespace

bool on_top_of(const Object& o, const Eigen::Vector3d& point, double tolerance) {
  if (o.shape != ShapeType::kBox) return false;
  const BoxFrame f = box_frame(o);
  return over(o, f, point) && std::abs(point.z() - top_of(o, f)) <= tolerance;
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
    const BoxFrame f = box_frame(o);
    if (top_of(o, f) > centroid.z() || !over(o, f, centroid)) continue;
    double area = 1;
    for (int i = 0; i < 3; ++i)
      if (i != f.up) area *= 2 * f.half[i];
    if (area > table_area) {
      table_area = area;
      table = &o;
    }
  }
  if (!table) fail("placing the robot: no static box lies under the movable objects (the table)");
  const BoxFrame f = box_frame(*table);
  const double top = top_of(*table, f);

  RobotPlacement out;
  out.table = table->id;
  out.faced_from = scene.camera_pose ? "camera" : "origin";
  const Eigen::Vector3d view =
      scene.camera_pose ? scene.camera_pose->position : Eigen::Vector3d::Zero();
  // The side the viewpoint lies furthest beyond: its outward normal n and half-width h.
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  double h = 0, beyond = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (i == f.up) continue;
    Eigen::Vector3d a = f.axis[i];
    a.z() = 0;
    if (a.norm() < 1e-9) continue;
    const double half = f.half[i] * a.norm();
    a.normalize();
    for (const double s : {1.0, -1.0}) {
      const double d = (view - table->position).dot(s * a) - half;
      if (d > beyond) {
        beyond = d;
        n = s * a;
        h = half;
      }
    }
  }
  // On the edge's line, in line with the pile; the robot looks along -n.
  Eigen::Vector3d edge = centroid + (h - (centroid - table->position).dot(n)) * n;
  edge.z() = top - config.work_height;
  const double yaw = std::atan2(-n.y(), -n.x());

  BimanualIkSolver solver(robot, config, ik);
  const RobotClearance* clearance = solver.clearance();
  for (double d = 0; d <= kMaxDistance + 1e-9; d += kStep) {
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
  fail("placing the robot: nowhere within " + std::to_string(kMaxDistance) +
       " m of the edge of \"" + table->id + "\" does the robot stand clear of the furniture");
}

}  // namespace pileplan::grounding
