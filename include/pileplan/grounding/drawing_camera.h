// The perspective camera of scene pictures: where it stands, what it looks at, how world points
// land on the picture's pixels, and the default view "in front of the robot".
//
// Picture coordinates: x to the right, y down, in pixels, (0, 0) the top-left corner of the
// top-left pixel (Cairo's convention), so pixel (i, j) covers [i, i+1) x [j, j+1).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct DrawingCamera {
  Eigen::Vector3d eye = Eigen::Vector3d(-0.4, 0, 1.6);
  Eigen::Vector3d target = Eigen::Vector3d(0.7, 0, 0.85);
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // the world direction that appears up
  double fov_deg = 40;                            // vertical field of view, (0, 170]
};

// The default view: the camera stands on the robot's side of the pile (behind the base along
// its forward axis, so the robot's left is on the picture's left), looks down at the pile's
// centre at `elevation_deg`, turned `azimuth_deg` about z (positive: from the robot's left),
// and stands just far enough back that every point of the pile is inside `fill` of the
// picture's half-width and half-height.
struct DefaultViewParams {
  double elevation_deg = 35;
  double azimuth_deg = 15;
  double fov_deg = 30;
  double fill = 0.8;
};

// The default camera for a picture of `aspect` = width / height. The pile is every object that
// is not static and not listed in `hidden` (indices); with none, every object; `extra` points
// (e.g. hand markers) are framed too. The robot's forward axis is the base's x axis (projected
// on the floor). Throws pileplan::Error for an empty scene or invalid parameters.
DrawingCamera default_camera(const Scene& scene,
                             const Eigen::Isometry3d& robot_base = Eigen::Isometry3d::Identity(),
                             double aspect = 4.0 / 3.0, const DefaultViewParams& params = {},
                             const std::vector<int>& hidden = {},
                             const std::vector<Eigen::Vector3d>& extra = {});

// A camera and a picture size: world points to pixels and back.
class CameraProjection {
 public:
  // Points nearer than this along the optical axis are clipped [m].
  static constexpr double kNear = 0.005;

  // Throws pileplan::Error when eye and target coincide, the field of view is out of range,
  // the size is not positive or a number is not finite.
  CameraProjection(const DrawingCamera& camera, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Vector3d& eye() const { return eye_; }
  double focal() const { return focal_; }  // [px]
  // The camera's axes in the world: x right, y down (in the picture), z forward.
  const Eigen::Matrix3d& axes() const { return axes_; }

  // World to camera frame (x right, y down, z forward).
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const;
  // A camera-frame point in front of the near plane to picture coordinates.
  Eigen::Vector2d to_picture(const Eigen::Vector3d& camera_point) const;
  // A world point to picture coordinates; nothing when it lies before the near plane.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // The world direction (unit) of the ray from the eye through a picture point.
  Eigen::Vector3d ray(const Eigen::Vector2d& picture) const;

 private:
  int width_ = 0, height_ = 0;
  Eigen::Vector3d eye_;
  Eigen::Matrix3d axes_;  // columns: the camera's x, y, z in the world
  double focal_ = 0;
};

}  // namespace pileplan::grounding
