#include "pileplan/grounding/safe_manipulation.h"

#include <gtest/gtest.h>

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

TEST(SafeManipulation, IkTargetsAreInTheBaseFrame) {
  const auto base = robot_pose(1.0, 0.5, 0, M_PI / 2);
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
