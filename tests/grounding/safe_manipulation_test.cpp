#include "pileplan/grounding/safe_manipulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../common/test_paths.h"
#include "pileplan/error.h"

using namespace pileplan;
using namespace pileplan::grounding;

namespace {
Object box_at(const Eigen::Vector3d& p, const Eigen::Vector3d& e) {
  Object o;
  o.id = "b";
  o.extents = e;
  o.position = p;
  return o;
}
}  // namespace

TEST(SafeManipulation, ActingHandIsOnTheTargetsSide) {
  const auto base = Eigen::Isometry3d::Identity();
  EXPECT_EQ(choose_hands(base, box_at({0.6, -0.2, 0.9}, {0.1, 0.1, 0.1})).acting, Hand::kRight);
  EXPECT_EQ(choose_hands(base, box_at({0.6, -0.2, 0.9}, {0.1, 0.1, 0.1})).securing, Hand::kLeft);
  EXPECT_EQ(choose_hands(base, box_at({0.6, 0.2, 0.9}, {0.1, 0.1, 0.1})).acting, Hand::kLeft);
  // Turned by 180°, the robot sees the same object on its other side.
  EXPECT_EQ(
      choose_hands(robot_pose(1.2, 0, 0, M_PI), box_at({0.6, -0.2, 0.9}, {0.1, 0.1, 0.1})).acting,
      Hand::kLeft);
}

TEST(SafeManipulation, SecurePoseIsOnTheSideFacingTheRobotBelowTheTop) {
  const Object c = box_at({0.6, 0, 0.9}, {0.2, 0.3, 0.1});
  const HandTarget s = secure_pose(c, Eigen::Isometry3d::Identity());
  // The face towards the robot is at x = 0.5; the hand 2 cm off it, palm along +x.
  EXPECT_NEAR(s.position.x(), 0.48, 1e-12);
  EXPECT_NEAR(s.position.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.position.z(), 0.9, 1e-12);  // half-way between bottom 0.85 and top 0.95
  EXPECT_TRUE(s.approach.isApprox(Eigen::Vector3d::UnitX()));
  ManipulationParams low;
  low.secure_height = 0.2;
  EXPECT_NEAR(secure_pose(c, Eigen::Isometry3d::Identity(), low).position.z(), 0.87, 1e-12);
  // A cylinder standing off to the side: the hand is on the line towards the robot.
  Object cyl;
  cyl.shape = ShapeType::kCylinder;
  cyl.radius = 0.05;
  cyl.height = 0.2;
  cyl.position = {0.3, 0.4, 1.0};
  const HandTarget t = secure_pose(cyl, Eigen::Isometry3d::Identity());
  EXPECT_NEAR((t.position - Eigen::Vector3d(0.3, 0.4, 1.0)).norm(), 0.07, 1e-12);
  EXPECT_TRUE(t.approach.isApprox(Eigen::Vector3d(0.6, 0.8, 0)));
}

// Where the securing hand may hold: the side facing the robot first (secure_pose), then from
// above over the top's centre, then the sides to the object's left and right as the robot sees
// them, each at the standoff from the surface.
TEST(SafeManipulation, TheSecuringHandHoldsFromTheFrontThenFromAboveThenFromTheSides) {
  const Object c = box_at({0.6, 0, 0.9}, {0.2, 0.3, 0.1});
  const auto base = Eigen::Isometry3d::Identity();
  const auto poses = secure_poses(c, base);
  ASSERT_EQ(poses.size(), 4u);
  const HandTarget front = secure_pose(c, base);
  EXPECT_TRUE(poses[0].position.isApprox(front.position));
  EXPECT_TRUE(poses[0].approach.isApprox(front.approach));
  EXPECT_TRUE(poses[1].position.isApprox(Eigen::Vector3d(0.6, 0, 0.97)));  // top 0.95 + 2 cm
  EXPECT_TRUE(poses[1].approach.isApprox(-Eigen::Vector3d::UnitZ()));
  // Left (+y, the robot's left) of the face at y = 0.15, then right, palm towards the object.
  EXPECT_TRUE(poses[2].position.isApprox(Eigen::Vector3d(0.6, 0.17, 0.9)));
  EXPECT_TRUE(poses[2].approach.isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(poses[3].position.isApprox(Eigen::Vector3d(0.6, -0.17, 0.9)));
  EXPECT_TRUE(poses[3].approach.isApprox(Eigen::Vector3d::UnitY()));
  // The robot turned to face the object from the other side of the table: its left is -y.
  const auto behind = secure_poses(c, robot_pose(1.2, 0, 0, std::numbers::pi));
  EXPECT_TRUE(behind[0].position.isApprox(Eigen::Vector3d(0.72, 0, 0.9)));
  EXPECT_TRUE(behind[2].position.isApprox(Eigen::Vector3d(0.6, -0.17, 0.9)));
  for (int way = 0; way < 4; ++way)
    EXPECT_TRUE(secure_target(c, base, {}, way)
                    .position.isApprox(poses[static_cast<std::size_t>(way)].position));
  EXPECT_TRUE(secure_target(c, base, {}, 7).position.isApprox(front.position));  // out of range
  // A sphere's sides are where the line from the robot, turned a quarter, meets it.
  Object ball;
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.05;
  ball.position = {0.6, 0, 0.85};
  const auto round = secure_poses(ball, base);
  EXPECT_TRUE(round[2].position.isApprox(Eigen::Vector3d(0.6, 0.07, 0.85)));
  EXPECT_TRUE(round[1].position.isApprox(Eigen::Vector3d(0.6, 0, 0.92)));
}

TEST(SafeManipulation, LiftFromAbovePushFromTheFront) {
  const Object b = box_at({0.6, 0.1, 0.9}, {0.2, 0.2, 0.1});
  const auto base = Eigen::Isometry3d::Identity();
  const HandTarget lift = target_pose(b, Approach::kFromAbove, base);
  EXPECT_TRUE(lift.position.isApprox(Eigen::Vector3d(0.6, 0.1, 0.95)));
  EXPECT_TRUE(lift.approach.isApprox(-Eigen::Vector3d::UnitZ()));
  const HandTarget pre = pre_pose(lift);
  EXPECT_TRUE(pre.position.isApprox(Eigen::Vector3d(0.6, 0.1, 1.05)));
  const HandTarget push = target_pose(b, Approach::kFromFront, base);
  EXPECT_LT(push.position.x(), 0.6);
  EXPECT_NEAR((push.position - b.position).dot(push.approach), -(0.1 / push.approach.x()) - 0.02,
              1e-9);
  EXPECT_LT(pre_pose(push).position.x(), push.position.x());
}

// Where a hand may take an object from above: the centre first, then a quarter of the way to
// the edge either way along each horizontal axis (the longer first); a lying cylinder along its
// axis; nothing but the centre for a top too small, a sphere or a standing cylinder.
TEST(SafeManipulation, GraspPointsAreTheCentreThenAQuarterTowardsTheEdges) {
  Object bar = box_at({0.6, 0, 0.8}, {0.08, 0.4, 0.05});
  auto g = grasp_offsets(bar);
  ASSERT_EQ(g.size(), 5U);
  EXPECT_TRUE(g[0].isZero());
  EXPECT_TRUE(g[1].isApprox(Eigen::Vector3d(0, 0.1, 0), 1e-12)) << g[1].transpose();
  EXPECT_TRUE(g[2].isApprox(Eigen::Vector3d(0, -0.1, 0), 1e-12)) << g[2].transpose();
  EXPECT_TRUE(g[3].isApprox(Eigen::Vector3d(0.02, 0, 0), 1e-12)) << g[3].transpose();
  EXPECT_TRUE(g[4].isApprox(Eigen::Vector3d(-0.02, 0, 0), 1e-12)) << g[4].transpose();
  // Turned about z by 90 degrees: the long axis now along x.
  bar.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  g = grasp_offsets(bar);
  ASSERT_EQ(g.size(), 5U);
  EXPECT_NEAR(std::abs(g[1].x()), 0.1, 1e-12);
  EXPECT_NEAR(g[1].y(), 0, 1e-12);
  EXPECT_EQ(grasp_offsets(box_at({0.6, 0, 0.8}, {0.05, 0.05, 0.05})).size(), 1U);
  Object can;
  can.shape = ShapeType::kCylinder;
  can.radius = 0.04;
  can.height = 0.2;
  EXPECT_EQ(grasp_offsets(can).size(), 1U);  // standing
  can.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  g = grasp_offsets(can);  // lying along y
  ASSERT_EQ(g.size(), 3U);
  EXPECT_NEAR(std::abs(g[1].y()), 0.05, 1e-12);
  Object ball;
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.1;
  EXPECT_EQ(grasp_offsets(ball).size(), 1U);
}

TEST(SafeManipulation, IkTargetsAreInTheBaseFrame) {
  const auto base = robot_pose(1.0, 0.5, 0, std::numbers::pi / 2);
  HandTarget t;
  t.position = {1.0, 1.2, 0.9};  // 0.7 m in front of the robot (its x is world y)
  t.approach = {0, 1, 0};
  const IkTarget k = to_ik_target(t, base);
  EXPECT_EQ(k.kind, IkTarget::Kind::kPositionAxis);
  EXPECT_TRUE(k.position.isApprox(Eigen::Vector3d(0.7, 0, 0.9)));
  EXPECT_TRUE(k.axis.isApprox(Eigen::Vector3d::UnitX()));
}

TEST(SafeManipulation, RejectsBadParameters) {
  ManipulationParams p;
  p.secure_height = 2;
  EXPECT_THROW(
      secure_pose(box_at({0.6, 0, 0.9}, {0.1, 0.1, 0.1}), Eigen::Isometry3d::Identity(), p), Error);
}
