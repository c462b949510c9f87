// fit_shape on segments cut out of simulated depth images (default noise): one object's points
// by their label, in the world frame, fitted with the true support height. Sizes and poses are
// compared with the scene's truth.
#include "pileplan/grounding/shape_fitting.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {
namespace {

constexpr double kPi = std::numbers::pi;

// The robot's usual view: from behind the table's near edge, above it, looking down at ~45°.
const Eigen::Vector3d kEye(0.15, 0.0, 1.35);

Object table() {
  Object t;
  t.id = "table";
  t.extents = {0.8, 1.2, 0.04};
  t.position = {0.8, 0.0, 0.78};  // top at z = 0.80
  t.is_static = true;
  return t;
}
constexpr double kTableTop = 0.80;

Eigen::Quaterniond yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kPi / 180, Eigen::Vector3d::UnitZ()));
}

Object box(const Eigen::Vector3d& extents, double x, double y, double yaw_deg) {
  Object b;
  b.id = "box";
  b.extents = extents;
  b.position = {x, y, kTableTop + extents.z() / 2};
  b.orientation = yaw(yaw_deg);
  return b;
}

// Points of scene.objects[index] seen from `eye` (looking at the object), in the world frame.
std::vector<Eigen::Vector3f> segment(const Scene& scene, int index, const Eigen::Vector3d& eye,
                                     const DepthNoise& noise = {}) {
  const LabelledCloud c =
      render_depth(scene, look_at(eye, scene.objects[index].position), {}, noise);
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (c.labels[i] == index)
      pts.push_back((c.camera_in_world * c.points[i].cast<double>()).cast<float>());
  return pts;
}

// The z of the surface beneath a resting object: its lowest point.
double bottom_of(const Object& o) {
  const Eigen::Matrix3d r = o.orientation.toRotationMatrix();
  switch (o.shape) {
    case ShapeType::kBox:
      return o.position.z() - 0.5 * (r.cwiseAbs() * o.extents).z();
    case ShapeType::kCylinder: {
      const Eigen::Vector3d a = r.col(2);
      return o.position.z() - 0.5 * o.height * std::abs(a.z()) -
             o.radius * std::sqrt(std::max(0.0, 1 - a.z() * a.z()));
    }
    case ShapeType::kSphere:
      return o.position.z() - o.radius;
  }
  return 0;
}

struct BoxError {
  double extent = 0;  // largest |fitted - true| over the three sides
  double centre = 0;
  double angle_deg = 0;  // largest angle between a true axis and its fitted counterpart
};

// Box sides are compared axis by axis: each true axis with the fitted axis most parallel to it.
BoxError box_error(const Object& fit, const Object& truth) {
  const Eigen::Matrix3d rf = fit.orientation.toRotationMatrix();
  const Eigen::Matrix3d rt = truth.orientation.toRotationMatrix();
  BoxError e;
  for (int j = 0; j < 3; ++j) {
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(rt.col(j).dot(rf.col(k))) > std::abs(rt.col(j).dot(rf.col(best)))) best = k;
    e.extent = std::max(e.extent, std::abs(fit.extents[best] - truth.extents[j]));
    const double c = std::min(1.0, std::abs(rt.col(j).dot(rf.col(best))));
    e.angle_deg = std::max(e.angle_deg, std::acos(c) * 180 / kPi);
  }
  e.centre = (fit.position - truth.position).norm();
  return e;
}

double axis_angle_deg(const Object& a, const Object& b) {
  const double c = std::abs(
      a.orientation.toRotationMatrix().col(2).dot(b.orientation.toRotationMatrix().col(2)));
  return std::acos(std::min(1.0, c)) * 180 / kPi;
}

std::string attempts(const FittedShape& f) {
  std::string s;
  for (const auto& a : f.attempts) s += (s.empty() ? "" : ", ") + a;
  return s;
}

FittedShape fit_object(const Scene& scene, int index, const Eigen::Vector3d& eye) {
  const auto pts = segment(scene, index, eye);
  EXPECT_GT(pts.size(), 300u) << scene.objects[index].id << " barely visible";
  return fit_shape(pts, eye, bottom_of(scene.objects[index]));
}

void expect_box(const Scene& scene, int index, const Eigen::Vector3d& eye, const char* what) {
  const Object& truth = scene.objects[index];
  const auto pts = segment(scene, index, eye);
  const FittedShape f = fit_shape(pts, eye, bottom_of(truth));
  ASSERT_EQ(f.object.shape, ShapeType::kBox) << what << ": " << attempts(f);
  const BoxError e = box_error(f.object, truth);
  std::printf(
      "[ fit      ] %-28s %5zu pts  extent err %4.1f mm  centre err %4.1f mm  axes %.1f deg  "
      "(%s)\n",
      what, pts.size(), e.extent * 1e3, e.centre * 1e3, e.angle_deg, attempts(f).c_str());
  EXPECT_LT(e.extent, 0.01) << what << " extents " << f.object.extents.transpose();
  EXPECT_LT(e.centre, 0.01) << what << " centre " << f.object.position.transpose();
  EXPECT_LT(e.angle_deg, 3.0) << what;
}

void expect_cylinder(const Scene& scene, int index, const Eigen::Vector3d& eye, const char* what) {
  const Object& truth = scene.objects[index];
  const FittedShape f = fit_object(scene, index, eye);
  ASSERT_EQ(f.object.shape, ShapeType::kCylinder) << what << ": " << attempts(f);
  const double er = std::abs(f.object.radius - truth.radius);
  const double eh = std::abs(f.object.height - truth.height);
  const double ec = (f.object.position - truth.position).norm();
  const double ea = axis_angle_deg(f.object, truth);
  std::printf(
      "[ fit      ] %-28s radius err %4.1f mm  length err %4.1f mm  centre err %4.1f mm  axis %.1f "
      "deg  (%s)\n",
      what, er * 1e3, eh * 1e3, ec * 1e3, ea, attempts(f).c_str());
  EXPECT_LT(er, 0.005) << what << " radius " << f.object.radius;
  EXPECT_LT(eh, 0.01) << what << " length " << f.object.height;
  EXPECT_LT(ec, 0.01) << what << " centre " << f.object.position.transpose();
  EXPECT_LT(ea, 3.0) << what;
}

void expect_sphere(const Scene& scene, int index, const Eigen::Vector3d& eye, const char* what) {
  const Object& truth = scene.objects[index];
  const FittedShape f = fit_object(scene, index, eye);
  ASSERT_EQ(f.object.shape, ShapeType::kSphere) << what << ": " << attempts(f);
  const double er = std::abs(f.object.radius - truth.radius);
  const double ec = (f.object.position - truth.position).norm();
  std::printf("[ fit      ] %-28s radius err %4.1f mm  centre err %4.1f mm  (%s)\n", what, er * 1e3,
              ec * 1e3, attempts(f).c_str());
  EXPECT_LT(er, 0.005) << what << " radius " << f.object.radius;
  EXPECT_LT(ec, 0.01) << what << " centre " << f.object.position.transpose();
}

Scene with(std::vector<Object> objects) {
  Scene s;
  s.objects.push_back(table());
  for (auto& o : objects) s.objects.push_back(std::move(o));
  return s;
}

TEST(ShapeFitting, BoxWithThreeFacesVisible) {
  // Yawed so that the camera sees the top and two sides.
  expect_box(with({box({0.12, 0.18, 0.10}, 0.6, 0.05, 30)}), 1, kEye, "box 12x18x10 yaw 30");
  expect_box(with({box({0.08, 0.08, 0.15}, 0.55, -0.15, -50)}), 1, kEye, "box 8x8x15 yaw -50");
  expect_box(with({box({0.25, 0.15, 0.05}, 0.7, 0.1, 65)}), 1, kEye, "box 25x15x5 yaw 65");
}

TEST(ShapeFitting, BoxWithTwoFacesVisible) {
  // Yaw 0 straight ahead: the top and the front face only.
  expect_box(with({box({0.20, 0.10, 0.06}, 0.6, 0.0, 0)}), 1, kEye, "box 20x10x6 top+front");
  // Two sides and no top: the camera, below the box's top, looks at its vertical edge, both
  // sides at about 45 degrees.
  const Eigen::Vector3d low_eye(0.556, -0.5, 0.86);
  expect_box(with({box({0.14, 0.10, 0.12}, 0.6, 0.0, 40)}), 1, low_eye, "box 14x10x12 two sides");
}

TEST(ShapeFitting, UprightBoxWithHiddenBottomReachesTheSupport) {
  // The same two sides, their lower part hidden behind a low wall: the box still stands on the
  // table.
  Object wall = box({0.30, 0.02, 0.05}, 0.578, -0.25, -5);
  wall.id = "wall";
  const Scene s = with({box({0.14, 0.10, 0.12}, 0.6, 0.0, 40), wall});
  const Eigen::Vector3d low_eye(0.556, -0.5, 0.86);
  expect_box(s, 1, low_eye, "box 14x10x12 bottom hidden");
}

TEST(ShapeFitting, BoxSeenOnlyFromAboveIsExtrudedToTheSupport) {
  const Scene s = with({box({0.16, 0.10, 0.07}, 0.6, 0.05, 25)});
  const Eigen::Vector3d above(0.6, 0.05, 1.5);
  expect_box(s, 1, above, "box 16x10x7 from above");
  // The box's z axis is exactly vertical (snapped) and it stands on the support.
  const FittedShape f = fit_shape(segment(s, 1, above), above, kTableTop);
  const Eigen::Matrix3d r = f.object.orientation.toRotationMatrix();
  EXPECT_EQ(r.col(2), Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(f.object.position.z() - f.object.extents.z() / 2, kTableTop, 1e-9);
}

TEST(ShapeFitting, UprightBoxIsSnappedExactlyVertical) {
  const Scene s = with({box({0.12, 0.18, 0.10}, 0.6, 0.05, 30)});
  const FittedShape f = fit_shape(segment(s, 1, kEye), kEye, kTableTop);
  const Eigen::Matrix3d r = f.object.orientation.toRotationMatrix();
  EXPECT_EQ(r.col(2), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(r(2, 0), 0.0);
  EXPECT_EQ(r(2, 1), 0.0);
}

TEST(ShapeFitting, TiltedBoxKeepsItsTilt) {
  // Tipped by 20 degrees, well beyond the vertical snap: its axes come out tilted as they are.
  Object b = box({0.15, 0.10, 0.08}, 0.6, 0.0, 30);
  b.orientation = yaw(30) * Eigen::AngleAxisd(20 * kPi / 180, Eigen::Vector3d::UnitX());
  b.position.z() += 0.03;
  expect_box(with({b}), 1, kEye, "box 15x10x8 tilted 20");
}

TEST(ShapeFitting, StandingAndLyingCylinders) {
  Object can;
  can.shape = ShapeType::kCylinder;
  can.radius = 0.035;
  can.height = 0.12;
  can.position = {0.6, 0.1, kTableTop + 0.06};
  expect_cylinder(with({can}), 1, kEye, "standing can r35 h120");
  Object roll;
  roll.shape = ShapeType::kCylinder;
  roll.radius = 0.04;
  roll.height = 0.18;
  roll.position = {0.62, -0.05, kTableTop + 0.04};
  roll.orientation = yaw(20) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  expect_cylinder(with({roll}), 1, kEye, "lying roll r40 h180 yaw 20");
}

TEST(ShapeFitting, Spheres) {
  Object ball;
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.05;
  ball.position = {0.6, 0.0, kTableTop + 0.05};
  expect_sphere(with({ball}), 1, kEye, "ball r50");
  ball.radius = 0.03;
  ball.position = {0.55, 0.15, kTableTop + 0.03};
  expect_sphere(with({ball}), 1, kEye, "ball r30");
}

TEST(ShapeFitting, ExampleSceneCylinders) {
  const Scene s = load_scene(test::source_path("examples/scenes/cylinders_standing_lying.json"));
  for (const char* id : {"can_2", "can_3", "roll_1", "roll_2"})
    expect_cylinder(s, s.find(id), kEye, (std::string("cylinders_standing_lying ") + id).c_str());
  expect_box(s, s.find("box_2"), kEye, "cylinders_standing_lying box_2");
}

TEST(ShapeFitting, ExampleSceneBoxOnABox) {
  // B rests on A: its support height is A's top, not the table's.
  const Scene s = load_scene(test::source_path("examples/scenes/fig3c_side_by_side.json"));
  expect_box(s, s.find("B"), kEye, "fig3c_side_by_side B");
  expect_box(s, s.find("A"), kEye, "fig3c_side_by_side A");
}

TEST(ShapeFitting, ExampleSceneSpheres) {
  const Scene s = load_scene(test::source_path("examples/scenes/spheres_on_and_between.json"));
  for (const char* id : {"ball_1", "ball_3"})
    expect_sphere(s, s.find(id), kEye, (std::string("spheres_on_and_between ") + id).c_str());
  expect_box(s, s.find("box_4"), kEye, "spheres_on_and_between box_4");
}

TEST(ShapeFitting, AttemptsArePrunedWhenTheBoxExplainsTheSegment) {
  const Scene s = with({box({0.12, 0.18, 0.10}, 0.6, 0.05, 30)});
  const FittedShape f = fit_shape(segment(s, 1, kEye), kEye, kTableTop);
  ASSERT_EQ(f.attempts.size(), 1u) << attempts(f);
  EXPECT_EQ(f.attempts[0].rfind("box ", 0), 0u);
  EXPECT_GE(f.inlier_ratio, ShapeFittingParams{}.accept_ratio);
}

TEST(ShapeFitting, SameInputGivesTheSameOutput) {
  Object can;
  can.shape = ShapeType::kCylinder;
  can.radius = 0.035;
  can.height = 0.12;
  can.position = {0.6, 0.1, kTableTop + 0.06};
  const Scene s = with({box({0.12, 0.18, 0.10}, 0.6, -0.1, 30), can});
  for (int index : {1, 2}) {
    const auto pts = segment(s, index, kEye);
    const FittedShape a = fit_shape(pts, kEye, kTableTop);
    const FittedShape b = fit_shape(pts, kEye, kTableTop);
    EXPECT_EQ(a.object.shape, b.object.shape);
    EXPECT_EQ(a.object.extents, b.object.extents);
    EXPECT_EQ(a.object.radius, b.object.radius);
    EXPECT_EQ(a.object.height, b.object.height);
    EXPECT_EQ(a.object.position, b.object.position);
    EXPECT_EQ(a.object.orientation.coeffs(), b.object.orientation.coeffs());
    EXPECT_EQ(a.inlier_ratio, b.inlier_ratio);
    EXPECT_EQ(a.attempts, b.attempts);
  }
}

TEST(ShapeFitting, TooFewPointsThrow) {
  std::vector<Eigen::Vector3f> pts;
  EXPECT_THROW(fit_shape(pts, kEye, kTableTop), Error);
  for (int i = 0; i < 10; ++i) pts.emplace_back(0.6f + 0.001f * float(i), 0.0f, 0.9f);
  EXPECT_THROW(fit_shape(pts, kEye, kTableTop), Error);
  // Non-finite points do not count.
  std::vector<Eigen::Vector3f> nan(100, Eigen::Vector3f::Constant(NAN));
  EXPECT_THROW(fit_shape(nan, kEye, kTableTop), Error);
}

TEST(ShapeFitting, InvalidParametersThrow) {
  const Scene s = with({box({0.12, 0.18, 0.10}, 0.6, 0.05, 30)});
  const auto pts = segment(s, 1, kEye);
  ShapeFittingParams p;
  p.min_radius = 0.3;  // above max_radius
  EXPECT_THROW(fit_shape(pts, kEye, kTableTop, p), Error);
  p = {};
  p.distance_threshold = 0;
  EXPECT_THROW(fit_shape(pts, kEye, kTableTop, p), Error);
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

// Timing of a typical frame (run with --gtest_also_run_disabled_tests, in Release): the segments
// of examples/scenes/cylinders_standing_lying.json and spheres_on_and_between.json.
TEST(ShapeFitting, DISABLED_FrameTiming) {
  double total_ms = 0;
  std::size_t segments = 0;
  for (const char* name :
       {"cylinders_standing_lying", "spheres_on_and_between", "fig3c_side_by_side"}) {
    const Scene s = load_scene(test::source_path(std::string("examples/scenes/") + name + ".json"));
    const LabelledCloud c = render_depth(s, look_at(kEye, {0.65, 0, 0.8}));
    for (std::size_t k = 1; k < s.objects.size(); ++k) {
      std::vector<Eigen::Vector3f> pts;
      for (std::size_t i = 0; i < c.points.size(); ++i)
        if (c.labels[i] == int(k))
          pts.push_back((c.camera_in_world * c.points[i].cast<double>()).cast<float>());
      if (pts.size() < 100) continue;
      // CPU time of this thread: the machine is shared, wall time is not ours alone.
      const double t0 = thread_cpu_ms();
      const FittedShape f = fit_shape(pts, kEye, bottom_of(s.objects[k]));
      const double ms = thread_cpu_ms() - t0;
      total_ms += ms;
      ++segments;
      std::printf("[ timing   ] %s %-8s %6zu pts %6.2f ms  %s\n", name, s.objects[k].id.c_str(),
                  pts.size(), ms, attempts(f).c_str());
    }
  }
  std::printf("[ timing   ] %zu segments, %.1f ms in all\n", segments, total_ms);
}

}  // namespace
}  // namespace pileplan::grounding
