// Placing the robot at a scene's table (place_robot, --place-robot).
#include "pileplan/grounding/robot_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "../common/run_cli.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/robot_clearance.h"
#include "pileplan/grounding/robot_stands.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene_frames.h"

using namespace pileplan;
using namespace pileplan::grounding;
using pileplan::test::source_path;

namespace {

struct Armar {
  std::string urdf = source_path("examples/robots/armar3_upper_body.urdf");
  RobotModel robot = RobotModel::from_urdf_file(urdf);
  BimanualConfig config = BimanualConfig::from_json_file(BimanualConfig::default_path_for(urdf));
};

const Armar& armar() {
  static const Armar a;
  return a;
}

// A table 1.0 x 0.6 m, its top at 0.05, turned by `yaw`, with two boxes near its +x edge.
Scene table_scene(double yaw) {
  Scene s;
  Object t;
  t.id = "table";
  t.shape = ShapeType::kBox;
  t.extents = Eigen::Vector3d(1.0, 0.6, 0.04);
  t.position = Eigen::Vector3d(2.0, 1.0, 0.03);
  t.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.is_static = true;
  s.objects.push_back(t);
  for (int i = 0; i < 2; ++i) {
    Object b;
    b.id = "box_" + std::to_string(i);
    b.shape = ShapeType::kBox;
    b.extents = Eigen::Vector3d(0.06, 0.06, 0.06);
    b.position = t.position + t.orientation * Eigen::Vector3d(0.3, 0.1 * i - 0.05, 0.05);
    b.orientation = t.orientation;
    s.objects.push_back(b);
  }
  return s;
}

double angle_between(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * std::numbers::pi));
}

}  // namespace

// The camera beyond the table's +x side (in the table's frame): the robot stands there,
// facing the table, on the line through the boxes, just clear of the table, its base
// work_height (0.8 m) below the table's top.
TEST(RobotPlacement, FacesTheTableFromTheCamerasSideJustClearOfIt) {
  for (const double yaw : {0.0, 0.7, -2.0}) {
    Scene s = table_scene(yaw);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    Pose camera;
    camera.position = s.objects[0].position + q * Eigen::Vector3d(1.5, 0.2, 1.2);
    s.camera_pose = camera;
    IkOptions ik;
    const RobotPlacement p = place_robot(s, armar().robot, armar().config, ik);
    EXPECT_EQ(p.table, "table");
    EXPECT_EQ(p.faced_from, "camera");
    EXPECT_NEAR(angle_between(yaw_of(p.base), yaw + std::numbers::pi), 0, 1e-9) << yaw;
    // In the table's frame: beyond its +x edge (0.5 m from its centre), in line with the boxes.
    const Eigen::Vector3d local = q.inverse() * (p.base.translation() - s.objects[0].position);
    EXPECT_NEAR(local.x(), 0.5 + p.edge_distance, 1e-9);
    EXPECT_NEAR(local.y(), -0.0, 1e-9);
    EXPECT_NEAR(p.base.translation().z(), 0.05 - 0.8, 1e-9);
    // ARMAR-III's platform (radius 0.35 m) keeps the clearance, 1 cm closer it would not.
    EXPECT_GT(p.edge_distance, 0.35);
    EXPECT_LT(p.edge_distance, 0.40);
    BimanualIkSolver solver(armar().robot, armar().config, ik);
    auto clearance_at = [&](const Eigen::Isometry3d& base) {
      solver.set_obstacles({{in_frame(s.objects[0], base.inverse()), {}}});
      return solver.clearance()->closest(solver.rest_posture()).distance;
    };
    EXPECT_GE(clearance_at(p.base), ik.min_clearance);
    Eigen::Isometry3d closer = p.base;
    closer.translation() -= q * Eigen::Vector3d(0.01, 0, 0);
    EXPECT_LT(clearance_at(closer), ik.min_clearance);
  }
}

// A robot that walks around the table: its other stands are at the table's three other sides,
// each facing across its edge, in line with the boxes, just clear of the table (as place_robot
// stands it), the nearest to the boxes first; at the base's height.
TEST(RobotPlacement, TheOtherStandsAreAtTheTablesOtherSidesNearestFirst) {
  for (const double yaw : {0.0, 0.7}) {
    const Scene s = table_scene(yaw);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    IkOptions ik;
    const RobotPlacement p = place_robot(s, armar().robot, armar().config, ik);  // at -x
    const auto stands = other_stands(s, p.base, armar().robot, armar().config, ik);
    ASSERT_EQ(stands.size(), 3U) << yaw;
    const Eigen::Vector2d boxes(0.3, 0.0);  // their centroid in the table's frame
    double last = 0;
    std::set<std::string> sides;
    BimanualIkSolver solver(armar().robot, armar().config, ik);
    for (const auto& b : stands) {
      const Eigen::Vector3d local = q.inverse() * (b.translation() - s.objects[0].position);
      EXPECT_NEAR(b.translation().z(), p.base.translation().z(), 1e-9);
      const double d = (local.head<2>() - boxes).norm();
      EXPECT_GE(d, last - 1e-9);
      last = d;
      // Beyond exactly one edge, in line with the boxes, facing the table across it.
      std::string side;
      double facing = 0;
      if (local.x() > 0.5) {
        side = "+x";
        facing = std::numbers::pi;
        EXPECT_NEAR(local.y(), 0, 1e-9);
      } else if (local.y() > 0.3) {
        side = "+y";
        facing = -std::numbers::pi / 2;
        EXPECT_NEAR(local.x(), 0.3, 1e-9);
      } else if (local.y() < -0.3) {
        side = "-y";
        facing = std::numbers::pi / 2;
        EXPECT_NEAR(local.x(), 0.3, 1e-9);
      }
      ASSERT_FALSE(side.empty()) << local.transpose();
      sides.insert(side);
      EXPECT_NEAR(angle_between(yaw_of(b), yaw + facing), 0, 1e-9) << side;
      solver.set_obstacles({{in_frame(s.objects[0], b.inverse()), {}}});
      EXPECT_GE(solver.clearance()->closest(solver.rest_posture()).distance, ik.min_clearance);
      const double beyond = side == "+x" ? local.x() - 0.5 : std::abs(local.y()) - 0.3;
      EXPECT_LT(beyond, 0.40) << side;  // just clear: the platform's radius and a little
    }
    EXPECT_EQ(sides.size(), 3U);
    EXPECT_EQ(*sides.begin(), "+x");
  }
}

// The executor reads where a step is taken from out of its details; anything else is no stand
// (the robot's base).
TEST(RobotStands, AStepsStandIsReadFromItsDetailsOrNone) {
  const auto s = step_stand(R"({"ik": {}, "stand": {"index": 2, "base": [1.2, -0.96, 0, 1.5]}})");
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->translation().x(), 1.2, 1e-12);
  EXPECT_NEAR(s->translation().y(), -0.96, 1e-12);
  EXPECT_NEAR(yaw_of(*s), 1.5, 1e-12);
  for (const char* d : {"", "{", "[]", R"({"ik": {}})", R"({"stand": {"index": 1}})",
                        R"({"stand": {"base": [1, 2, 3]}})",
                        R"({"stand": {"base": [1, 2, 3, "a"]}})", R"({"stand": 5})"})
    EXPECT_FALSE(step_stand(d).has_value()) << d;
}

// Without a camera the origin is the viewpoint; without a table or objects there is nothing to
// stand at.
TEST(RobotPlacement, FacesTheOriginWithoutACameraAndNeedsATable) {
  Scene s = table_scene(0);  // the origin lies beyond the table's -x and -y sides, -x furthest
  const RobotPlacement p = place_robot(s, armar().robot, armar().config, IkOptions{});
  EXPECT_EQ(p.faced_from, "origin");
  EXPECT_NEAR(angle_between(yaw_of(p.base), 0), 0, 1e-9);
  EXPECT_LT(p.base.translation().x(), 1.5);
  Scene no_table = s;
  no_table.objects.erase(no_table.objects.begin());
  EXPECT_THROW(place_robot(no_table, armar().robot, armar().config, IkOptions{}), Error);
  Scene no_objects = s;
  no_objects.objects.resize(1);
  EXPECT_THROW(place_robot(no_objects, armar().robot, armar().config, IkOptions{}), Error);
}

// A perceived scene has the table's top at z = 0 and the pile at the origin, where the robot's
// base is by default: planning says so; --place-robot stands it at the table and plans.
TEST(RobotPlacementCli, APerceivedSceneIsPlannedWithTheRobotPlacedAtTheTable) {
  const std::string args = "plan --domain " + source_path("domains/pile.pddl") + " --scene " +
                           source_path("tests/data/scenes/perceived_learn17.json") + " --robot " +
                           armar().urdf + " --clear";
  const auto on_table = pileplan::test::run_cli(args, "place1");
  EXPECT_EQ(on_table.exit_code, 3) << on_table.err;
  EXPECT_NE(on_table.err.find("is on top of \"table\", which box_1 rests on"), std::string::npos)
      << on_table.err;
  EXPECT_NE(on_table.err.find("--place-robot"), std::string::npos) << on_table.err;
  EXPECT_EQ(on_table.out, "");
  const auto placed = pileplan::test::run_cli(args + " --place-robot", "place2");
  ASSERT_EQ(placed.exit_code, 0) << placed.err;
  EXPECT_NE(placed.err.find("; robot placed at "), std::string::npos) << placed.err;
  EXPECT_NE(placed.err.find("the edge of table that faces the camera"), std::string::npos);
  EXPECT_NE(placed.out.find("(put-away"), std::string::npos) << placed.out;
  const auto both =
      pileplan::test::run_cli(args + " --place-robot --robot-pose '0 0 0 0'", "place3");
  EXPECT_EQ(both.exit_code, 2) << both.err;  // a usage error: one or the other
}

TEST(RobotPlacement, TheConfigsWorkHeightIsReadAndChecked) {
  const std::string base =
      R"({"base_frame": "b", "left_end_effector": "l", "right_end_effector": "r",
    "hip": {"yaw": "y"})";
  EXPECT_DOUBLE_EQ(BimanualConfig::from_json_string(base + "}", "c.json").work_height, 0.8);
  EXPECT_DOUBLE_EQ(
      BimanualConfig::from_json_string(base + R"(, "work_height": 0.95})", "c.json").work_height,
      0.95);
  try {
    BimanualConfig::from_json_string(base + R"(, "work_height": -1})", "c.json");
    FAIL() << "a negative work height was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("work_height"), std::string::npos) << e.what();
  }
}
