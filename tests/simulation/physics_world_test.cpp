// PhysicsWorld: gravity, removal, the kinematic acting hand, the holding securing hand and its
// force, determinism, contacts, parameters; displacement.
#include <gtest/gtest.h>

#include <cmath>

#include "pileplan/error.h"
#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/rest_check.h"
#include "stability_scenes.h"

namespace {

using namespace pileplan::grounding;
using pileplan::test::sim_box;

Pose pose_of(const Eigen::Vector3d& p,
             const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return Pose{p, q};
}

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
}

}  // namespace

TEST(Displacement, DistanceAndTurnOfABox) {
  Object box = sim_box("b", {0.1, 0.1, 0.1}, {0, 0, 0});
  const Displacement d =
      displacement(box, pose_of({0, 0, 0}), pose_of({0.03, 0.04, 0}, about({0, 0, 1}, 30)));
  EXPECT_NEAR(d.distance, 0.05, 1e-12);
  EXPECT_NEAR(d.angle_deg, 30, 1e-9);
  // q and -q are the same rotation.
  Eigen::Quaterniond q = about({1, 0, 0}, 10);
  Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(displacement(box, pose_of({0, 0, 0}, q), pose_of({0, 0, 0}, minus_q)).angle_deg, 0,
              1e-6);
}

TEST(Displacement, RoundShapesTurnWithoutMoving) {
  Object sphere;
  sphere.shape = ShapeType::kSphere;
  sphere.radius = 0.05;
  EXPECT_EQ(
      displacement(sphere, pose_of({0, 0, 0}), pose_of({0, 0, 0}, about({1, 2, 3}, 90))).angle_deg,
      0);
  Object can;
  can.shape = ShapeType::kCylinder;
  can.radius = 0.03;
  can.height = 0.1;
  const Eigen::Quaterniond lying = about({1, 0, 0}, 90);
  // Rolling about its own axis does not count, tipping does.
  EXPECT_NEAR(
      displacement(can, pose_of({0, 0, 0}, lying), pose_of({0, 0, 0}, lying * about({0, 0, 1}, 70)))
          .angle_deg,
      0, 1e-9);
  EXPECT_NEAR(
      displacement(can, pose_of({0, 0, 0}), pose_of({0, 0, 0}, about({0, 1, 0}, 12))).angle_deg, 12,
      1e-9);
}

TEST(PhysicsWorld, ABoxFallsUnderGravityAndLandsOnTheTable) {
  Scene s = pileplan::test::sim_table_scene();
  s.objects.push_back(sim_box("b", {0.1, 0.1, 0.1}, {0.6, 0, 1.3}));
  PhysicsParams p;
  p.linear_damping = 0;  // free fall as in the textbook
  PhysicsWorld w(s, p);
  w.run(0.2);
  EXPECT_NEAR(w.time(), 0.2, 1e-12);
  // Semi-implicit Euler: after n steps of dt the fall is g dt² n (n + 1) / 2.
  const double dt = 1.0 / 240, n = 48;
  EXPECT_NEAR(w.pose(1).position.z(), 1.3 - 9.81 * dt * dt * n * (n + 1) / 2, 1e-5);
  w.run(2);
  EXPECT_NEAR(w.pose(1).position.z(), 0.85, 1e-3);
  EXPECT_LT(w.linear_speed(1), 1e-3);
  EXPECT_EQ(w.pose(0).position, Eigen::Vector3d(0.8, 0, 0.78));  // static stays
}

TEST(PhysicsWorld, RunCoversWholeStepsAndAtLeastOne) {
  PhysicsWorld w(pileplan::test::two_box_stack());
  w.run(0);
  EXPECT_NEAR(w.time(), 1.0 / 240, 1e-15);
  w.run(1.5 / 240);  // two more steps cover 1.5 steps
  EXPECT_NEAR(w.time(), 3.0 / 240, 1e-15);
}

TEST(PhysicsWorld, RemovingTheLowerBoxDropsTheUpperOne) {
  PhysicsWorld w(pileplan::test::two_box_stack());
  w.remove(1);
  EXPECT_FALSE(w.present(1));
  EXPECT_TRUE(w.pose(1).position.isApprox(Eigen::Vector3d(0.6, 0, 0.85), 1e-7));  // the last pose
  w.run(1);
  EXPECT_NEAR(w.pose(2).position.z(), 0.84, 2e-3);  // the upper box now lies on the table
  const Scene now = w.current_scene();
  ASSERT_EQ(now.objects.size(), 2u);
  EXPECT_FALSE(now.robot_pose);  // none in, none out
  // Where the robot stands is the scene's, whatever moved: a scene written from the world is
  // planned from the same base.
  Scene with_robot = pileplan::test::two_box_stack();
  Pose base;
  base.position = {-0.2, 0.1, 0};
  with_robot.robot_pose = base;
  const PhysicsWorld v(with_robot);
  ASSERT_TRUE(v.current_scene().robot_pose);
  EXPECT_EQ(v.current_scene().robot_pose->position, base.position);
  EXPECT_EQ(now.objects[1].id, "upper");
  EXPECT_EQ(now.objects[1].position, w.pose(2).position);
  w.remove(1);  // again: nothing happens
}

TEST(PhysicsWorld, AKinematicHandCarriesItsObjectAndPushesOthers) {
  Scene s = pileplan::test::sim_table_scene();
  s.objects.push_back(sim_box("pusher", {0.05, 0.05, 0.05}, {0.5, 0, 0.825}));
  s.objects.push_back(sim_box("pushed", {0.05, 0.05, 0.05}, {0.6, 0, 0.825}));
  PhysicsWorld w(s);
  w.make_kinematic(1);
  for (int k = 1; k <= 240; ++k) {  // 20 cm in 1 s along +x
    w.set_kinematic_pose(1, pose_of({0.5 + 0.2 * k / 240.0, 0, 0.825}));
    w.run(1.0 / 240);
  }
  EXPECT_NEAR(w.pose(1).position.x(), 0.7, 1e-6);  // exactly where the hand put it
  EXPECT_GT(w.pose(2).position.x(), 0.7 + 0.045);  // pushed ahead of it
  w.make_dynamic(1);  // released: it falls again under gravity, it no longer follows poses
  EXPECT_THROW(w.set_kinematic_pose(1, pose_of({0, 0, 2})), pileplan::Error);
  w.run(0.5);
  EXPECT_NEAR(w.pose(1).position.z(), 0.825, 1e-3);
}

TEST(PhysicsWorld, KinematicPoseNeedsAKinematicObject) {
  PhysicsWorld w(pileplan::test::two_box_stack());
  EXPECT_THROW(w.set_kinematic_pose(1, pose_of({0, 0, 1})), pileplan::Error);
  EXPECT_THROW(w.make_kinematic(0), pileplan::Error);  // the static table
  w.remove(2);
  EXPECT_THROW(w.hold(2, {0.6, 0, 0.98}), pileplan::Error);
  EXPECT_THROW(w.pose(7), std::out_of_range);
}

TEST(PhysicsWorld, TheSecuringHandHoldsWhatLostItsSupportAndFeelsItsWeight) {
  PhysicsWorld w(pileplan::test::two_box_stack());
  const Pose start = w.pose(2);
  w.hold(2, {0.6, 0.01, 0.98});
  EXPECT_TRUE(w.held(2));
  w.run(0.5);
  // Resting on the lower box, the held box's weight is shared between the support and the
  // hand in some way (a rigid grip is statically indeterminate); never more than the weight.
  const double weight = 500 * 0.12 * 0.1 * 0.08 * 9.81;  // density x volume x g
  EXPECT_LT(w.hold_force(2).z(), 1.05 * weight);
  w.remove(1);
  w.run(0.5);
  EXPECT_NEAR(w.hold_force(2).z(), weight, 0.05 * weight);  // the hand pushes up
  EXPECT_LT(displacement(w.scene().objects[2], start, w.pose(2)).distance, 1e-3);
  w.release(2);
  EXPECT_FALSE(w.held(2));
  EXPECT_EQ(w.hold_force(2), Eigen::Vector3d::Zero());
  w.run(0.5);
  EXPECT_LT(w.pose(2).position.z(), 0.85);  // now it falls
}

TEST(PhysicsWorld, SameSceneSameMotionBitForBit) {
  const Scene s = pileplan::test::plank_on_pillars();
  PhysicsWorld a(s), b(s);
  a.remove(1);
  b.remove(1);
  a.run(1);
  b.run(1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.pose(i).position, b.pose(i).position);
    EXPECT_EQ(a.pose(i).orientation.coeffs(), b.pose(i).orientation.coeffs());
  }
  EXPECT_NE(a.pose(3).position, s.objects[3].position);  // something happened
}

TEST(PhysicsWorld, ProximitiesAndPenetrations) {
  Scene s = pileplan::test::sim_table_scene();
  s.objects.push_back(sim_box("a", {0.1, 0.1, 0.1}, {0.6, 0, 0.85}));
  s.objects.push_back(sim_box("b", {0.1, 0.1, 0.1}, {0.6, 0.105, 0.85}));  // 5 mm apart
  s.objects.push_back(sim_box("c", {0.1, 0.1, 0.1}, {0.6, -0.09, 0.85}));  // 1 cm into a
  PhysicsWorld w(s);
  const auto near = w.proximities(0.006);
  bool ab = false, ac = false;
  for (const auto& p : near) {
    if (p.a == 1 && p.b == 2) {
      ab = true;
      EXPECT_NEAR(p.distance, 0.005, 5e-4);
    }
    if (p.a == 1 && p.b == 3) {
      ac = true;
      EXPECT_LT(p.distance, -0.005);  // a penetration, its depth only estimated
    }
  }
  EXPECT_TRUE(ab);
  EXPECT_TRUE(ac);
  const auto deep = w.penetrations(0.002);
  ASSERT_EQ(deep.size(), 1u);
  EXPECT_EQ(deep[0].a, 1);
  EXPECT_EQ(deep[0].b, 3);
  EXPECT_NEAR(deep[0].distance, -0.01, 1e-3);
  const auto overlaps = find_overlaps(s, 0.001);
  ASSERT_EQ(overlaps.size(), 1u);
  EXPECT_NEAR(overlaps[0].depth, 0.01, 1e-3);
}

TEST(PhysicsWorld, InvalidParametersAndScenesAreRejected) {
  PhysicsParams p;
  p.time_step = 0;
  EXPECT_THROW(PhysicsWorld(pileplan::test::two_box_stack(), p), pileplan::Error);
  p = {};
  p.friction = -1;
  EXPECT_THROW(p.validate(), pileplan::Error);
  p = {};
  p.cylinder_sides = 3;
  EXPECT_THROW(p.validate(), pileplan::Error);
  Scene s = pileplan::test::two_box_stack();
  s.objects[1].extents.x() = 0;
  EXPECT_THROW(PhysicsWorld{s}, pileplan::Error);
}
