// The drawing camera: projection conventions (nothing upside down or mirrored) and the default
// view in front of the robot.
#include "pileplan/grounding/drawing_camera.h"

#include <gtest/gtest.h>

#include <numbers>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/safe_manipulation.h"

namespace pg = pileplan::grounding;

TEST(DrawingCamera, TargetInTheMiddleUpIsUpLeftIsLeft) {
  pg::DrawingCamera c;
  c.eye = {0, 0, 1.5};
  c.target = {1, 0, 0.8};
  const pg::CameraProjection p(c, 400, 300);
  const Eigen::Vector2d mid = *p.project(c.target);
  EXPECT_NEAR(mid.x(), 200, 1e-9);
  EXPECT_NEAR(mid.y(), 150, 1e-9);
  // Looking along +x with z up: +z is up in the picture (smaller y), +y (the robot's left) left.
  EXPECT_LT(p.project(c.target + Eigen::Vector3d(0, 0, 0.1))->y(), mid.y());
  EXPECT_LT(p.project(c.target + Eigen::Vector3d(0, 0.1, 0))->x(), mid.x());
  EXPECT_FALSE(p.project({-1, 0, 1.5}).has_value());  // behind the eye
  // The field of view is vertical: a point at half of it lands on the top edge.
  const double half = c.fov_deg / 2 * std::numbers::pi / 180;
  const Eigen::Vector3d forward = (c.target - c.eye).normalized();
  const Eigen::Vector3d upward = -p.axes().col(1);
  const Eigen::Vector3d edge = c.eye + std::cos(half) * forward + std::sin(half) * upward;
  EXPECT_NEAR(p.project(edge)->y(), 0, 1e-6);
  // ray() inverts project().
  const Eigen::Vector3d q(0.9, -0.2, 0.85);
  EXPECT_LT((p.ray(*p.project(q)) - (q - c.eye).normalized()).norm(), 1e-9);
}

TEST(DrawingCamera, RejectsBadCameras) {
  pg::DrawingCamera c;
  c.target = c.eye;
  EXPECT_THROW(pg::CameraProjection(c, 10, 10), pileplan::Error);
  c = {};
  c.fov_deg = 0;
  EXPECT_THROW(pg::CameraProjection(c, 10, 10), pileplan::Error);
  c = {};
  c.eye.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(pg::CameraProjection(c, 10, 10), pileplan::Error);
  EXPECT_THROW(pg::CameraProjection({}, 0, 10), pileplan::Error);
  EXPECT_THROW(pg::default_camera(pg::Scene{}), pileplan::Error);
}

TEST(DrawingCamera, DefaultViewStandsOnTheRobotsSideWithThePileInView) {
  const pg::Scene s =
      pg::load_scene(pileplan::test::source_path("examples/scenes/fig1_coffee_filters.json"));
  for (double yaw : {0.0, std::numbers::pi / 2}) {
    // The robot at the origin, looking along +x; turned, along +y (the scene turned with it).
    pg::Scene turned = s;
    const Eigen::AngleAxisd rot(yaw, Eigen::Vector3d::UnitZ());
    for (pg::Object& o : turned.objects) {
      o.position = rot * o.position;
      o.orientation = Eigen::Quaterniond(rot) * o.orientation;
    }
    const Eigen::Isometry3d base = pg::robot_pose(0, 0, 0, yaw);
    const pg::DrawingCamera c = pg::default_camera(turned, base, 4.0 / 3.0);
    const pg::CameraProjection p(c, 800, 600);
    const Eigen::Vector3d forward = rot * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d left = rot * Eigen::Vector3d::UnitY();
    double nearest = 1e9;
    for (const pg::Object& o : turned.objects) {
      if (o.is_static) continue;
      nearest = std::min(nearest, forward.dot(o.position));
      const Eigen::Vector2d q = *p.project(o.position);
      EXPECT_GT(q.x(), 0.05 * 800) << o.id;
      EXPECT_LT(q.x(), 0.95 * 800) << o.id;
      EXPECT_GT(q.y(), 0.05 * 600) << o.id;
      EXPECT_LT(q.y(), 0.95 * 600) << o.id;
    }
    EXPECT_LT(forward.dot(c.eye), nearest - 0.2);  // behind the pile, on the robot's side
    EXPECT_GT(c.eye.z(), 1.2);                     // above the table, looking down
    const Eigen::Vector2d mid = *p.project(c.target);
    EXPECT_LT(p.project(c.target + 0.1 * left)->x(), mid.x());  // the robot's left on the left
    EXPECT_LT(p.project(c.target + Eigen::Vector3d(0, 0, 0.1))->y(), mid.y());
  }
}

TEST(DrawingCamera, DefaultViewFramesThePileTightly) {
  const pg::Scene s =
      pg::load_scene(pileplan::test::source_path("examples/scenes/pile_of_ten.json"));
  pg::DefaultViewParams params;
  const pg::DrawingCamera c = pg::default_camera(s, Eigen::Isometry3d::Identity(), 1.0, params);
  const pg::CameraProjection p(c, 500, 500);
  // Every corner of every non-static box lies inside `fill` of the picture, and some corner
  // reaches close to it: the camera is as near as the fit allows.
  double widest = 0;
  for (const pg::Object& o : s.objects) {
    if (o.is_static || o.shape != pg::ShapeType::kBox) continue;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
      const Eigen::Vector2d q = *p.project(o.pose() * corner.cwiseProduct(o.extents));
      widest = std::max({widest, std::abs(q.x() - 250) / 250, std::abs(q.y() - 250) / 250});
    }
  }
  EXPECT_LE(widest, params.fill + 1e-6);
  EXPECT_GT(widest, params.fill - 0.08);
}
