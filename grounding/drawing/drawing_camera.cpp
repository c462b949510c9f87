#include "pileplan/grounding/drawing_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/depth_camera.h"
#include "shape_mesh.h"

namespace pileplan::grounding {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

void check(bool ok, const std::string& message) {
  if (!ok) throw Error("drawing camera: " + message);
}

// Largest |x|/(w/2), |y|/(h/2) of the points seen from `eye` looking at `target`; infinity
// when a point is at or behind the near plane.
double spread(const std::vector<Eigen::Vector3d>& points, const DrawingCamera& camera, int width,
              int height) {
  const CameraProjection proj(camera, width, height);
  double worst = 0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d c = proj.to_camera(p);
    if (c.z() <= CameraProjection::kNear) return std::numeric_limits<double>::infinity();
    const Eigen::Vector2d q = proj.to_picture(c);
    worst = std::max({worst, std::abs(q.x() - width / 2.0) / (width / 2.0),
                      std::abs(q.y() - height / 2.0) / (height / 2.0)});
  }
  return worst;
}

}  // namespace

CameraProjection::CameraProjection(const DrawingCamera& camera, int width, int height)
    : width_(width), height_(height), eye_(camera.eye) {
  check(width > 0 && height > 0, "picture size must be positive");
  check(std::isfinite(camera.fov_deg) && camera.fov_deg > 0 && camera.fov_deg <= 170,
        "field of view must be in (0, 170] degrees");
  try {
    axes_ = look_at(camera.eye, camera.target, camera.up).linear();
  } catch (const Error& e) {
    throw Error("drawing camera: " + e.message());
  }
  focal_ = (height / 2.0) / std::tan(camera.fov_deg * kDeg / 2);
}

Eigen::Vector3d CameraProjection::to_camera(const Eigen::Vector3d& world) const {
  return axes_.transpose() * (world - eye_);
}

Eigen::Vector2d CameraProjection::to_picture(const Eigen::Vector3d& c) const {
  return {width_ / 2.0 + focal_ * c.x() / c.z(), height_ / 2.0 + focal_ * c.y() / c.z()};
}

std::optional<Eigen::Vector2d> CameraProjection::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = to_camera(world);
  if (!(c.z() > kNear)) return std::nullopt;
  return to_picture(c);
}

Eigen::Vector3d CameraProjection::ray(const Eigen::Vector2d& picture) const {
  const Eigen::Vector3d c((picture.x() - width_ / 2.0) / focal_,
                          (picture.y() - height_ / 2.0) / focal_, 1);
  return (axes_ * c).normalized();
}

DrawingCamera default_camera(const Scene& scene, const Eigen::Isometry3d& robot_base, double aspect,
                             const DefaultViewParams& p, const std::vector<int>& hidden,
                             const std::vector<Eigen::Vector3d>& extra) {
  check(!scene.objects.empty(), "the scene has no objects");
  check(std::isfinite(aspect) && aspect > 0, "aspect ratio must be positive");
  check(std::isfinite(p.elevation_deg) && p.elevation_deg > -89 && p.elevation_deg < 89,
        "elevation must be in (-89, 89) degrees");
  check(std::isfinite(p.azimuth_deg), "azimuth must be finite");
  check(std::isfinite(p.fov_deg) && p.fov_deg > 0 && p.fov_deg <= 170,
        "field of view must be in (0, 170] degrees");
  check(std::isfinite(p.fill) && p.fill > 0 && p.fill <= 1, "fill must be in (0, 1]");
  check(robot_base.matrix().allFinite(), "robot base pose is not finite");

  auto is_hidden = [&](int i) {
    return std::find(hidden.begin(), hidden.end(), i) != hidden.end();
  };
  std::vector<Eigen::Vector3d> points;
  for (int pass = 0; pass < 2 && points.empty(); ++pass)
    for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
      const Object& o = scene.objects[i];
      if (is_hidden(i) || (pass == 0 && o.is_static)) continue;
      const ShapeMesh mesh = shape_mesh(o, 16);
      points.insert(points.end(), mesh.vertices.begin(), mesh.vertices.end());
    }
  if (points.empty())  // everything hidden: frame the whole scene
    for (const Object& o : scene.objects) {
      const ShapeMesh mesh = shape_mesh(o, 16);
      points.insert(points.end(), mesh.vertices.begin(), mesh.vertices.end());
    }
  for (const Eigen::Vector3d& q : extra) {
    check(q.allFinite(), "extra points must be finite");
    points.push_back(q);
  }
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& q : points) box.extend(q);

  // The robot's forward axis on the floor, turned by the azimuth.
  Eigen::Vector3d forward = robot_base.linear().col(0);
  forward.z() = 0;
  if (forward.norm() < 1e-9) forward = Eigen::Vector3d::UnitX();
  forward =
      Eigen::AngleAxisd(-p.azimuth_deg * kDeg, Eigen::Vector3d::UnitZ()) * forward.normalized();
  const Eigen::Vector3d back = -std::cos(p.elevation_deg * kDeg) * forward +
                               std::sin(p.elevation_deg * kDeg) * Eigen::Vector3d::UnitZ();

  DrawingCamera camera;
  camera.target = box.center();
  camera.fov_deg = p.fov_deg;
  camera.up = Eigen::Vector3d::UnitZ();
  // A picture of kRef pixels high with the asked aspect; the fit does not depend on the scale.
  constexpr int kRef = 1000;
  const int width = std::max(1, static_cast<int>(std::lround(kRef * aspect)));
  // Bisection on the distance: the nearest eye from which the pile fits.
  const double radius = std::max(box.diagonal().norm() / 2, 1e-3);
  double lo = radius * 1e-3, hi = radius;
  auto fits = [&](double d) {
    camera.eye = camera.target + d * back;
    return spread(points, camera, width, kRef) <= p.fill;
  };
  for (int i = 0; i < 60 && !fits(hi); ++i) hi *= 2;
  for (int i = 0; i < 60; ++i) {
    const double mid = (lo + hi) / 2;
    (fits(mid) ? hi : lo) = mid;
  }
  camera.eye = camera.target + hi * back;
  return camera;
}

}  // namespace pileplan::grounding
