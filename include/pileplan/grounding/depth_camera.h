// A simulated depth camera: renders a scene of boxes, cylinders and spheres into an organised,
// labelled point cloud by exact ray casting, with an optional axial noise model. It produces
// test data for perception; it needs no point-cloud library.
//
// Camera frame: z forward along the optical axis, x right, y down (image rows grow with y).
// Pixel (u, v) has its centre at image coordinates (u, v); its ray in the camera frame is
// ((u - cx) / fx, (v - cy) / fy, 1), so a point on it at depth z is z times that vector.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// Pinhole intrinsics in pixels. The defaults are those of a 640 x 480 Kinect-type sensor.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525;
  double fy = 525;
  double cx = 319.5;
  double cy = 239.5;
};

// Axial depth noise: a hit at true depth z is reported at z + N(0, σ(z)²), with
// σ(z) = sigma0 + sigma2 (z − z0)² [m], then rounded to a multiple of `quantisation` [m]
// (0: no rounding). `enabled` false gives the ideal sensor: exact depth, no rounding.
// The normal samples come from std::mt19937_64 seeded with `seed`, one per pixel in row-major
// order (hit or not), through a Box–Muller transform of our own, so the same input gives the
// same cloud on every platform.
struct DepthNoise {
  bool enabled = true;
  double sigma0 = 0.0012;
  double sigma2 = 0.0019;
  double z0 = 0.4;
  double quantisation = 0.001;
  std::uint64_t seed = 1;

  double sigma(double z) const { return sigma0 + sigma2 * (z - z0) * (z - z0); }
};

// An organised cloud (row-major, width × height) in the camera frame, with the index of the
// scene object that each point lies on.
struct LabelledCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points;  // camera frame [m]; NaN where the ray hit nothing
  std::vector<int> labels;              // index into Scene::objects; -1 where nothing was hit
  Eigen::Isometry3d camera_in_world = Eigen::Isometry3d::Identity();

  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * width + u; }
  const Eigen::Vector3f& at(int u, int v) const { return points[index(u, v)]; }
  int label(int u, int v) const { return labels[index(u, v)]; }
  std::size_t hit_count() const;
};

// The camera pose (camera in world) of a camera at `eye` whose optical axis points at `target`,
// with image "up" (−y) as close to `up` as possible. When the view is parallel to `up` (e.g.
// straight down with the default up), world +x is used as "up" instead, so that a camera
// looking down at a table from the robot's side sees far objects at the top of the image.
// Throws pileplan::Error when eye and target coincide, when `up` is zero or any number is
// not finite.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// Casts one ray per pixel against every object (boxes by the slab method in the box frame,
// cylinders by side and caps in the cylinder frame, spheres analytically); the nearest surface
// in front of the camera wins. Throws pileplan::Error for invalid intrinsics or noise
// parameters (non-positive size or focal length, negative sigma or quantisation, non-finite
// numbers) and for a camera pose that is not a rigid transform.
LabelledCloud render_depth(const Scene& scene, const Eigen::Isometry3d& camera_in_world,
                           const CameraIntrinsics& intrinsics = {}, const DepthNoise& noise = {});

}  // namespace pileplan::grounding
