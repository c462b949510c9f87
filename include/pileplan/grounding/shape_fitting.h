// Fitting a primitive to one segment: a box from two (or more) visible faces, or from its top
// face extruded down to the supporting surface; a cylinder, standing or lying; a sphere. The
// model with the largest inlier support wins; attempts are ordered and pruned so that a
// segment does not pay for every model.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct ShapeFittingParams {
  double distance_threshold = 0.006;        // m, inlier distance of every model
  double normal_distance_weight = 0.1;      // weight of the normal angle in plane/cylinder RANSAC
  double normal_radius = 0.015;             // m, neighbourhood for normal estimation
  int max_iterations = 200;                 // RANSAC iterations per model
  double perpendicular_tolerance_deg = 10;  // between the two faces of a box
  double min_face_fraction = 0.10;          // of the segment; smaller second faces are ignored
  double min_radius = 0.01;                 // m, cylinders and spheres
  double max_radius = 0.20;                 // m
  double accept_ratio = 0.85;  // a model explaining this share of points ends the search
  double min_extent = 0.005;   // m, smallest box side / cylinder length
  std::uint64_t seed = 1;
};

struct FittedShape {
  Object object;  // shape, sizes and pose in the world frame; id left empty
  double inlier_ratio = 0;
  std::vector<std::string> attempts;  // "box 0.93", "cylinder 0.41", ... in the order tried
};

// `points`: the segment in the world frame (z up, finite). `viewpoint`: the camera position in
// the world (faces are visible from it, so boxes and cylinders extend away from it).
// `support_height`: the z of the surface the segment rests on (the table's top or the top of
// an object beneath), used to extrude a box seen only from above and a standing cylinder down
// to it. Throws pileplan::Error when the segment has too few points for any model.
FittedShape fit_shape(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& viewpoint,
                      double support_height, const ShapeFittingParams& params = {});

}  // namespace pileplan::grounding
