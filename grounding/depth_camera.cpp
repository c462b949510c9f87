#include "pileplan/grounding/depth_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinDepth = 1e-9;  // hits at or behind the centre of projection are ignored

bool finite3(const Eigen::Vector3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Smallest t > kMinDepth with o + t d on the surface of the axis-aligned box |p_i| <= h_i.
double hit_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h) {
  double t_near = -kInf, t_far = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (std::abs(o[i]) > h[i]) return kInf;
      continue;
    }
    double t1 = (-h[i] - o[i]) / d[i], t2 = (h[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
  }
  if (t_near > t_far) return kInf;
  if (t_near > kMinDepth) return t_near;
  if (t_far > kMinDepth) return t_far;  // the camera is inside the box
  return kInf;
}

// Cylinder x² + y² <= r², |z| <= hz: the side and both caps.
double hit_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz) {
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / a, (-b + s) / a})
        if (t > kMinDepth && t < best && std::abs(o.z() + t * d.z()) <= hz) best = t;
    }
  }
  if (d.z() != 0) {
    for (double zc : {-hz, hz}) {
      const double t = (zc - o.z()) / d.z();
      if (t <= kMinDepth || t >= best) continue;
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r * r) best = t;
    }
  }
  return best;
}

// Sphere |p| <= r.
double hit_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r) {
  const double a = d.squaredNorm();
  const double b = o.dot(d);
  const double c = o.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double s = std::sqrt(disc);
  const double t1 = (-b - s) / a;
  if (t1 > kMinDepth) return t1;
  const double t2 = (-b + s) / a;
  return t2 > kMinDepth ? t2 : kInf;
}

// One object as the renderer sees it: the camera origin in the object frame and the rotation
// that takes camera-frame ray directions into the object frame. A ray parameter t is the same
// in both frames (rigid transform), and equals the depth because the ray's camera z is 1.
struct LocalObject {
  ShapeType shape;
  Eigen::Vector3d origin;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d half_extents;
  double radius, half_height;
};

double uniform01(std::mt19937_64& g) {  // in (0, 1]: safe for log
  return (static_cast<double>(g() >> 11) + 1.0) * 0x1.0p-53;
}

double standard_normal(std::mt19937_64& g) {  // Box–Muller, the cosine branch
  const double u1 = uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void check(bool ok, const std::string& what) {
  if (!ok) throw Error("render_depth: " + what);
}

}  // namespace

std::size_t LabelledCloud::hit_count() const {
  return static_cast<std::size_t>(
      std::count_if(labels.begin(), labels.end(), [](int l) { return l >= 0; }));
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up) {
  if (!finite3(eye) || !finite3(target) || !finite3(up))
    throw Error("look_at: eye, target and up must be finite");
  const Eigen::Vector3d forward = target - eye;
  if (forward.norm() < 1e-12) throw Error("look_at: eye and target coincide");
  if (up.norm() < 1e-12) throw Error("look_at: up is the zero vector");
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d x = z.cross(up.normalized());
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

LabelledCloud render_depth(const Scene& scene, const Eigen::Isometry3d& camera_in_world,
                           const CameraIntrinsics& k, const DepthNoise& noise) {
  check(k.width > 0 && k.height > 0, "image width and height must be positive");
  check(static_cast<long long>(k.width) * k.height <= 100'000'000LL,
        "image larger than 10^8 pixels");
  check(std::isfinite(k.fx) && std::isfinite(k.fy) && k.fx > 0 && k.fy > 0,
        "focal lengths must be positive and finite");
  check(std::isfinite(k.cx) && std::isfinite(k.cy), "principal point must be finite");
  if (noise.enabled) {
    check(std::isfinite(noise.sigma0) && std::isfinite(noise.sigma2) && std::isfinite(noise.z0) &&
              noise.sigma0 >= 0 && noise.sigma2 >= 0,
          "noise sigmas must be non-negative and finite");
    check(std::isfinite(noise.quantisation) && noise.quantisation >= 0,
          "quantisation must be non-negative and finite");
  }
  const Eigen::Matrix3d rc = camera_in_world.linear();
  check(rc.allFinite() && finite3(camera_in_world.translation()), "camera pose is not finite");
  check((rc.transpose() * rc - Eigen::Matrix3d::Identity()).norm() < 1e-6 && rc.determinant() > 0,
        "camera pose is not a rigid transform");

  std::vector<LocalObject> objects;
  objects.reserve(scene.objects.size());
  for (const Object& obj : scene.objects) {
    const Eigen::Isometry3d world_to_obj = obj.pose().inverse();
    objects.push_back({obj.shape, world_to_obj * camera_in_world.translation(),
                       world_to_obj.linear() * rc, obj.extents / 2, obj.radius, obj.height / 2});
  }

  LabelledCloud cloud;
  cloud.width = k.width;
  cloud.height = k.height;
  cloud.camera_in_world = camera_in_world;
  const std::size_t n = static_cast<std::size_t>(k.width) * k.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(n, Eigen::Vector3f(nan, nan, nan));
  cloud.labels.assign(n, -1);
  std::mt19937_64 gen(noise.seed);

  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = kInf;
      int label = -1;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const LocalObject& o = objects[i];
        const Eigen::Vector3d d = o.rotation * ray;
        double t = kInf;
        switch (o.shape) {
          case ShapeType::kBox:
            t = hit_box(o.origin, d, o.half_extents);
            break;
          case ShapeType::kCylinder:
            t = hit_cylinder(o.origin, d, o.radius, o.half_height);
            break;
          case ShapeType::kSphere:
            t = hit_sphere(o.origin, d, o.radius);
            break;
        }
        if (t < best) {  // ties keep the earlier object
          best = t;
          label = static_cast<int>(i);
        }
      }
      const double z_noise = noise.enabled ? standard_normal(gen) : 0.0;
      if (label < 0) continue;
      double z = best;
      if (noise.enabled) {
        z += noise.sigma(best) * z_noise;
        if (noise.quantisation > 0) z = std::round(z / noise.quantisation) * noise.quantisation;
        if (!(z > kMinDepth)) continue;  // noise pushed the point behind the camera
      }
      const std::size_t idx = static_cast<std::size_t>(v) * k.width + u;
      cloud.points[idx] = (ray * z).cast<float>();
      cloud.labels[idx] = label;
    }
  }
  return cloud;
}

}  // namespace pileplan::grounding
