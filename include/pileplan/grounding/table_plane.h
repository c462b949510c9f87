// The table: the largest roughly horizontal plane of a cloud, found by RANSAC. It defines the
// world frame (z up) when no camera pose gives one, and becomes a static box of the scene.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "pileplan/grounding/point_cloud.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct TablePlaneParams {
  double distance_threshold = 0.01;   // m, RANSAC inlier distance
  int max_iterations = 500;           // per plane
  double downsample_voxel = 0.01;     // m, RANSAC runs on a voxel-downsampled copy
  double max_tilt_deg = 60;           // accepted angle between the plane normal and "up"
  int max_planes = 4;                 // planes tried, largest first, until one is horizontal-ish
  double min_inlier_fraction = 0.05;  // of the finite points; below: "no plane"
  double thickness = 0.02;            // m, of the static table box below the plane
  // Seeds the RANSAC sampler (PCL's model-owned boost::mt19937, otherwise fixed at 12345).
  std::uint64_t seed = 1;
};

struct TablePlane {
  // n · p + d = 0 in the cloud's frame, |n| = 1, n pointing up (towards the camera's side).
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();
  std::vector<std::size_t> inliers;  // indices into the cloud (full resolution)
  // The world frame found from the plane: z = n, origin on the plane below the inliers'
  // centroid, x = the camera's viewing direction projected onto the plane.
  Eigen::Isometry3d world_from_cloud = Eigen::Isometry3d::Identity();
  // Static box in that world frame, top face at z = 0. Footprint: the minimum-area rectangle
  // around the inliers' xy (not axis-aligned: a table seen at an angle to its edges keeps a
  // tight box), its x axis the rectangle side closest to world x (yaw in (−45°, 45°]).
  Object table;
};

// `up_in_cloud`: the up direction in the cloud's frame when known (multi-view input whose poses
// give the world frame); otherwise the camera's −y axis (image up) serves as the hint. Without
// `up_in_cloud` the normal is first turned towards the camera (the origin) and the tilt test is
// signed, so a wall behind the table fails it at any camera pitch; a camera pitched down by more
// than max_tilt_deg (e.g. straight down) needs `up_in_cloud`. Each RANSAC plane is refitted by
// least squares to its full-resolution inliers. Throws pileplan::Error("no table plane ...")
// when no plane passes the tests, or for invalid parameters.
TablePlane find_table_plane(const PointCloud& cloud, const TablePlaneParams& params = {},
                            const std::optional<Eigen::Vector3d>& up_in_cloud = std::nullopt);

}  // namespace pileplan::grounding
