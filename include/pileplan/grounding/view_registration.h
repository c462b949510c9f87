// Several views of one pile: each cloud with its camera pose, transformed into the world frame
// and refined by ICP or GICP on voxel-downsampled copies, then merged.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "pileplan/grounding/point_cloud.h"

namespace pileplan::grounding {

struct CameraView {
  std::string cloud_file;  // as written in the views file, resolved relative to it
  PointCloud cloud;        // in the camera frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the camera in the world
};

// Reads a views file: a JSON list of {"cloud": FILE, "pose": {"position": [x, y, z],
// "orientation": {"w": .., "x": .., "y": .., "z": ..}}}; relative FILEs are resolved against the
// views file's folder. Loads every cloud. Errors name the file and the JSON field
// (`[2].pose.orientation.w`), and the cloud file for cloud errors.
std::vector<CameraView> load_views(const std::string& views_json_path);

enum class RegistrationMethod { kNone, kIcp, kGicp };
const char* to_string(RegistrationMethod m);

struct RegistrationParams {
  RegistrationMethod method = RegistrationMethod::kGicp;
  double voxel_size = 0.025;                  // m, downsampling of the copies that are aligned
  double max_correspondence_distance = 0.10;  // m
  int max_iterations = 60;
  double transformation_epsilon = 1e-6;
  double euclidean_fitness_epsilon = 1e-6;
};

struct RegistrationResult {
  std::vector<Eigen::Isometry3d> poses;  // refined camera poses, one per view (view 0 is kept)
  std::vector<double> fitness;           // mean squared correspondence distance after refinement
  std::vector<bool> converged;
};

// Aligns view i (i >= 1) to the union of views 0..i-1 (already refined), starting from its given
// pose. View 0 anchors the world frame. `progress` (may be empty) gets one line per view.
RegistrationResult register_views(const std::vector<CameraView>& views,
                                  const RegistrationParams& params,
                                  const std::function<void(const std::string&)>& progress = {});

// The union of all views' finite points in the world frame (unorganised), colours and labels
// kept when every view has them.
PointCloud merge_views(const std::vector<CameraView>& views,
                       const std::vector<Eigen::Isometry3d>& poses);

}  // namespace pileplan::grounding
