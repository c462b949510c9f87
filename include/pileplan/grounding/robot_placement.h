// Where the robot stands at a scene made elsewhere (perception, a simulation), whose frame is
// not the robot's: at the table's edge that faces the camera (or the scene's origin), square
// to it, in line with the pile, as close as its link shapes allow.
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct RobotPlacement {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // in the scene's world frame
  std::string table;                                       // the static box the pile stands on
  std::string faced_from;    // "camera" (the scene's camera_pose) or "origin"
  double edge_distance = 0;  // from the table's edge to the base, horizontally [m]
};

// The table: the static box with the largest top whose footprint holds the movable objects'
// centroid below it. The edge: the table's side the camera (else the origin) lies beyond. The
// base: yaw facing across that edge, x-y on the edge's line through the centroid, moved back in
// 1 cm steps until the robot in its rest posture keeps `ik.min_clearance` from every static
// object (at the edge itself when the model has no link shapes or `ik.avoid_collisions` is
// off), z at the table's top minus `config.work_height`. Throws pileplan::Error (field
// "robot_pose") when the scene has no movable object or no table under them, or when no place
// within 1.5 m of the edge is clear.
// Whether `point` lies on the top face of the box `o`: over its footprint and within
// `tolerance` of its highest corner's height (a robot base standing on a table).
bool on_top_of(const Object& o, const Eigen::Vector3d& point, double tolerance);

RobotPlacement place_robot(const Scene& scene, const RobotModel& robot,
                           const BimanualConfig& config, const IkOptions& ik);

// The robot's other stands at the same table, for a robot that may walk around it: one per side
// of the table but the one `base` stands at (the side it lies furthest beyond), each placed as
// place_robot places it (facing across the edge, in line with the pile's centroid, as close as
// the link shapes allow) at `base`'s height; nearest to the pile's centroid first. A side with
// no clear place within 1.5 m is left out. Throws pileplan::Error (field "robot_pose") as
// place_robot does when there is no movable object or no table.
std::vector<Eigen::Isometry3d> other_stands(const Scene& scene, const Eigen::Isometry3d& base,
                                            const RobotModel& robot, const BimanualConfig& config,
                                            const IkOptions& ik);

}  // namespace pileplan::grounding
