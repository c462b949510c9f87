// Link shapes from URDF <collision> elements, the clearance model (FCL distances and their
// gradients), and collision-aware bimanual IK.
#include "pileplan/grounding/robot_clearance.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "../../grounding/kinematics/oriented_box.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/bimanual_ik.h"

namespace pileplan::grounding {

// gtest's name of a parameter (ADL finds it here, beside the type).
void PrintTo(ClearanceMethod m, std::ostream* os) {
  *os << to_string(m);
}

namespace {

const std::string kUrdf = test::source_path("examples/robots/armar3_upper_body.urdf");
const std::string kConfig = test::source_path("examples/robots/armar3_upper_body.json");

std::string one_link_urdf(const std::string& collision) {
  return "<robot name='r'><link name='a'>" + collision + "</link></robot>";
}

TEST(LinkShapes, ArmarHasShapesOnTheBodyAndBothArms) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  std::set<std::string> links;
  for (const auto& s : m.link_shapes()) links.insert(s.link);
  for (const char* l : {"platform", "torso", "upperarm_l_link", "underarm_l_link", "hand_l_base",
                        "upperarm_r_link", "underarm_r_link", "hand_r_base"})
    EXPECT_TRUE(links.count(l)) << l;
}

TEST(LinkShapes, PrimitivesAreRead) {
  const RobotModel m = RobotModel::from_urdf_string(
      one_link_urdf("<collision><origin xyz='0 0 0.1' rpy='0 0 0'/><geometry><box size='0.1 0.2 "
                    "0.3'/></geometry></collision>"
                    "<collision><geometry><cylinder radius='0.05' length='0.4'/></geometry>"
                    "</collision><collision><geometry><sphere radius='0.07'/></geometry>"
                    "</collision>"),
      "inline");
  ASSERT_EQ(m.link_shapes().size(), 3u);
  EXPECT_EQ(m.link_shapes()[0].type, LinkShapeType::kBox);
  EXPECT_EQ(m.link_shapes()[0].extents, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_NEAR(m.link_shapes()[0].origin.translation().z(), 0.1, 1e-12);
  EXPECT_EQ(m.link_shapes()[1].type, LinkShapeType::kCylinder);
  EXPECT_EQ(m.link_shapes()[1].length, 0.4);
  EXPECT_EQ(m.link_shapes()[2].radius, 0.07);
}

TEST(LinkShapes, StlMeshesAreReadBinaryAndAscii) {
  const auto dir = std::filesystem::temp_directory_path() / "pileplan_stl_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream a(dir / "tri.stl");
    a << "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
         "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
    std::ofstream b(dir / "tri_bin.stl", std::ios::binary);
    const std::string header(80, ' ');
    b.write(header.data(), 80);
    const std::uint32_t n = 1;
    b.write(reinterpret_cast<const char*>(&n), 4);
    const float v[12] = {0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 2, 0};
    b.write(reinterpret_cast<const char*>(v), sizeof v);
    const std::uint16_t attr = 0;
    b.write(reinterpret_cast<const char*>(&attr), 2);
  }
  for (const char* file : {"tri.stl", "tri_bin.stl"}) {
    const RobotModel m = RobotModel::from_urdf_string(
        one_link_urdf(std::string("<collision><geometry><mesh filename='") + file +
                      "' scale='1 1 3'/></geometry></collision>"),
        "inline", dir.string());
    ASSERT_EQ(m.link_shapes().size(), 1u) << file;
    const LinkShape& s = m.link_shapes()[0];
    EXPECT_EQ(s.type, LinkShapeType::kMesh);
    EXPECT_EQ(s.vertices.size(), 3u);
    EXPECT_EQ(s.triangles.size(), 1u);
  }
  std::filesystem::remove_all(dir);
}

TEST(LinkShapes, BadShapesNameTheLink) {
  auto message = [](const std::string& collision) {
    try {
      RobotModel::from_urdf_string(one_link_urdf(collision), "r.urdf", "/nonexistent");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("<collision><geometry><mesh filename='package://x/y.stl'/></geometry>"
                    "</collision>")
                .find("link 'a'"),
            std::string::npos);
  EXPECT_NE(message("<collision><geometry><mesh filename='none.stl'/></geometry></collision>")
                .find("/nonexistent/none.stl"),
            std::string::npos);
  // urdfdom itself refuses a negative radius; either way the file is named.
  EXPECT_NE(
      message("<collision><geometry><sphere radius='-1'/></geometry></collision>").find("r.urdf"),
      std::string::npos);
}

struct Armar {
  RobotModel model = RobotModel::from_urdf_file(kUrdf);
  BimanualConfig config = BimanualConfig::from_json_file(kConfig);
};

Object box(const std::string& id, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kBox;
  o.extents = size;
  o.position = centre;
  return o;
}

OrientedBox oriented(const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                     const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  OrientedBox b;
  b.centre = centre;
  b.half = half;
  b.axes = axes;
  return b;
}

// Points on a box's surface: a grid on each face.
std::vector<Eigen::Vector3d> surface(const OrientedBox& b, int n) {
  std::vector<Eigen::Vector3d> out;
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0})
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d u;
          u[axis] = side;
          u[(axis + 1) % 3] = -1 + 2.0 * i / n;
          u[(axis + 2) % 3] = -1 + 2.0 * j / n;
          out.push_back(b.centre + b.axes * u.cwiseProduct(b.half));
        }
  return out;
}

TEST(OrientedBoxGap, NeverMoreThanTheDistanceAndExactForFacingBoxes) {
  // Side by side, 5 cm between their faces: the gap is the distance.
  const Eigen::Vector3d half(0.05, 0.1, 0.02);
  EXPECT_NEAR(gap(oriented({0, 0, 0}, half), oriented({0.15, 0.03, 0}, half)), 0.05, 1e-12);
  EXPECT_EQ(gap(oriented({0, 0, 0}, half), oriented({0.09, 0, 0}, half)), 0);  // overlapping
  // A box turned 45 degrees about z beside the corner of another: its axis-aligned bounds
  // reach into the first box, the oriented ones do not.
  const Eigen::Matrix3d turned =
      Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const OrientedBox a = oriented({0, 0, 0}, {0.1, 0.1, 0.1});
  const OrientedBox b = oriented({0.23, 0.23, 0}, {0.1, 0.02, 0.1}, turned);
  EXPECT_GT(gap(a, b), 0.07);
  // Random pairs: never more than the closest pair of surface points (which is at least the
  // true distance), and symmetric.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), len(0.01, 0.15);
  for (int k = 0; k < 200; ++k) {
    auto random_box = [&] {
      const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
      return oriented(0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)), {len(rng), len(rng), len(rng)},
                      q.toRotationMatrix());
    };
    const OrientedBox p = random_box(), q = random_box();
    double closest = std::numeric_limits<double>::infinity();
    const auto sp = surface(p, 12), sq = surface(q, 12);
    for (const auto& x : sp)
      for (const auto& y : sq) closest = std::min(closest, (x - y).norm());
    const double g = gap(p, q);
    EXPECT_LE(g, closest + 1e-12) << k;
    EXPECT_NEAR(g, gap(q, p), 1e-12) << k;
  }
}

TEST(RobotClearance, KeepsSaysWhetherTheClosestPairIsAtLeastThatFarApart) {
  Armar a;
  BimanualIkSolver s(a.model, a.config);
  const Eigen::Vector3d hand = s.left_pose(s.rest_posture()).translation();
  s.set_obstacles(
      {{box("can", hand + Eigen::Vector3d(0, 0, -0.2), Eigen::Vector3d::Constant(0.04)), {}}});
  const double d = s.clearance()->closest(s.rest_posture()).distance;
  ASSERT_GT(d, 0.005);
  EXPECT_TRUE(s.clearance()->keeps(s.rest_posture(), d - 1e-4));
  EXPECT_FALSE(s.clearance()->keeps(s.rest_posture(), d + 1e-4));
}

TEST(RobotClearance, RestPostureIsClearAndNeighboursAreNotChecked) {
  Armar a;
  BimanualIkSolver s(a.model, a.config);
  ASSERT_NE(s.clearance(), nullptr);
  const ClearancePair p = s.clearance()->closest(s.rest_posture());
  EXPECT_GT(p.distance, 0.01) << p.a << " " << p.b;
  const auto pairs = s.clearance()->self_pairs();
  auto has = [&](const std::string& x) {
    return std::find(pairs.begin(), pairs.end(), x) != pairs.end();
  };
  EXPECT_TRUE(has("hand_l_base|hand_r_base"));
  EXPECT_TRUE(has("torso|underarm_l_link"));
  EXPECT_FALSE(has("elbow_l_link|upperarm_l_link"));     // one joint apart
  EXPECT_FALSE(has("underarm_l_link|upperarm_l_link"));  // the config's collision_ignore
}

TEST(RobotClearance, AnObstacleAtTheHandIsTheClosestUnlessTheHandMayTouchIt) {
  Armar a;
  BimanualIkSolver s(a.model, a.config);
  const Eigen::Vector3d hand = s.left_pose(s.rest_posture()).translation();
  s.set_obstacles({{box("can", hand, Eigen::Vector3d::Constant(0.04)), {}}});
  ClearancePair p = s.clearance()->closest(s.rest_posture());
  EXPECT_LT(p.distance, 0);
  EXPECT_EQ(p.a, "hand_l_base");
  EXPECT_EQ(p.b, "can");
  EXPECT_TRUE(p.b_is_obstacle);
  s.set_obstacles({{box("can", hand, Eigen::Vector3d::Constant(0.04)), s.left_hand_links()}});
  p = s.clearance()->closest(s.rest_posture());
  EXPECT_GT(p.distance, 0.01);
  EXPECT_NE(p.b, "can");
}

TEST(RobotClearance, DistanceGradientsMatchFiniteDifferences) {
  Armar a;
  BimanualIkSolver s(a.model, a.config);
  const Eigen::VectorXd x = s.rest_posture();
  // A ball 3 cm below the left forearm's middle (a unique nearest point, unlike a face that
  // runs parallel to the forearm).
  const Eigen::Vector3d elbow(0.143, 0.312, 1.076), wrist(0.383, 0.319, 1.078);
  Object ball;
  ball.id = "b";
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.03;
  ball.position = 0.5 * (elbow + wrist) - Eigen::Vector3d(0, 0, 0.045 + 0.03 + 0.03);
  s.set_obstacles({{ball, {}}});
  const auto near = s.clearance()->near(x, 0.05);
  ASSERT_FALSE(near.empty());
  bool found = false;
  for (const auto& n : near) {
    if (n.pair.b != "b" || n.pair.a != "underarm_l_link") continue;
    found = true;
    EXPECT_NEAR(n.pair.distance, 0.03, 2e-3);
    for (int i = 0; i < s.dof(); ++i) {
      const double h = 1e-3;  // FCL's GJK resolves distances to ~1e-7
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      auto dist = [&](const Eigen::VectorXd& y) {
        for (const auto& m : s.clearance()->near(y, 0.05))
          if (m.pair.a == n.pair.a && m.pair.b == "b") return m.pair.distance;
        return 1.0;
      };
      EXPECT_NEAR(n.gradient[i], (dist(xp) - dist(xm)) / (2 * h), 3e-3) << s.variable_names()[i];
    }
  }
  EXPECT_TRUE(found);
}

// Where a link's frame is for an IK result's joint values (joints it does not hold at 0).
Eigen::Vector3d link_position(const RobotModel& m, const IkResult& r, const std::string& link) {
  const KinematicChain c = m.chain("base_link", link);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(c.dof());
  for (int k = 0; k < c.dof(); ++k)
    for (std::size_t v = 0; v < r.joint_names.size(); ++v)
      if (r.joint_names[v] == c.joint_names()[static_cast<std::size_t>(k)])
        q[k] = r.joint_values[static_cast<Eigen::Index>(v)];
  return c.forward(q).translation();
}

// Both ways of making a colliding solution clear must pass the same cases.
class CollisionAwareIkMethod : public ::testing::TestWithParam<ClearanceMethod> {
 protected:
  IkOptions options() const {
    IkOptions o;
    o.clearance_method = GetParam();
    return o;
  }
};

// Targets from seeded clear configurations; a tall box stands where the reach-only solution
// has its elbow (but clear of the sampled configuration, so that a clear solution exists).
// The clearance-aware solver must find a way around it. With no random restarts the first
// start's solution is the reach-only one (both start from the rest posture), so the repair or
// the constrained solve alone must move the elbow off the box.
struct TallBoxTally {
  int cases = 0, solved = 0;
};
TallBoxTally tall_box_cases(const IkOptions& options) {
  Armar a;
  IkOptions reach_only;
  reach_only.avoid_collisions = false;
  reach_only.max_restarts = options.max_restarts;
  BimanualIkSolver plain(a.model, a.config, reach_only);
  BimanualIkSolver aware(a.model, a.config, options);
  std::mt19937 g(3);
  int cases = 0, solved = 0;
  for (int k = 0; k < 40; ++k) {
    aware.set_obstacles({});
    Eigen::VectorXd x(aware.dof());
    do {
      for (int i = 0; i < aware.dof(); ++i)
        x[i] = std::uniform_real_distribution<double>(aware.lower_bounds()[i],
                                                      aware.upper_bounds()[i])(g);
    } while (aware.clearance()->closest(x).distance < 0.01);
    const Eigen::Isometry3d pl = aware.left_pose(x);
    const IkTarget left =
        IkTarget::position_axis(pl.translation(), pl.linear() * a.config.left_approach_axis);
    const IkTarget right = IkTarget::position_only(aware.right_pose(x).translation());
    const IkResult r0 = plain.solve(left, right);
    if (!r0.feasible) continue;
    const Object tall = box("tall", link_position(a.model, r0, "elbow_l_link"), {0.05, 0.05, 0.4});
    aware.set_obstacles({{tall, {}}});
    if (aware.clearance()->closest(r0.joint_values).distance >= 0.01) continue;
    if (aware.clearance()->closest(x).distance < 0.01) continue;
    ++cases;
    const IkResult r1 = aware.solve(left, right);
    EXPECT_TRUE(r1.clearance_checked);
    if (r1.feasible) {
      ++solved;
      EXPECT_GE(r1.clearance.distance, 0.01);
      EXPECT_GE(aware.clearance()->closest(r1.joint_values).distance, 0.01);
      EXPECT_LE(r1.left.position, options.position_tolerance);
      EXPECT_LE(r1.right.position, options.position_tolerance);
      EXPECT_LE(r1.left.orientation, options.orientation_tolerance);
    }
  }
  return {cases, solved};
}

TEST_P(CollisionAwareIkMethod, TheArmGoesAroundATallBox) {
  const TallBoxTally t = tall_box_cases(options());
  ASSERT_GE(t.cases, 5);
  EXPECT_GE(t.solved, t.cases - 1) << "of " << t.cases;
}

TEST_P(CollisionAwareIkMethod, TheFirstStartsSolutionIsMadeClearWithoutRestarts) {
  IkOptions o = options();
  o.max_restarts = 0;
  const TallBoxTally t = tall_box_cases(o);
  ASSERT_GE(t.cases, 5);
  EXPECT_GE(2 * t.solved, t.cases) << "of " << t.cases;
}

TEST_P(CollisionAwareIkMethod, AHandTargetInsideAnObstacleIsInfeasibleAndSaysWhy) {
  Armar a;
  IkOptions o = options();
  o.max_restarts = 3;
  BimanualIkSolver s(a.model, a.config, o);
  const Eigen::Vector3d p(0.5, 0.2, 1.0);
  s.set_obstacles({{box("crate", p, Eigen::Vector3d::Constant(0.2)), {}}});
  const IkResult r = s.solve(IkTarget::position_only(p),
                             IkTarget::position_only(s.right_pose(s.rest_posture()).translation()));
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.clearance_checked);
  EXPECT_LT(r.clearance.distance, 0.01);
  EXPECT_EQ(r.clearance.b, "crate");
}

INSTANTIATE_TEST_SUITE_P(Methods, CollisionAwareIkMethod,
                         ::testing::Values(ClearanceMethod::kRepair, ClearanceMethod::kConstraints),
                         [](const ::testing::TestParamInfo<ClearanceMethod>& i) {
                           return std::string(to_string(i.param));
                         });

TEST(IkClearanceMethod, NamesRoundTripAndABadNameThrows) {
  for (ClearanceMethod m : {ClearanceMethod::kRepair, ClearanceMethod::kConstraints})
    EXPECT_EQ(clearance_method_from_string(to_string(m)), m);
  EXPECT_STREQ(to_string(ClearanceMethod::kConstraints), "constraints");
  EXPECT_THROW(clearance_method_from_string("penalty"), Error);
}

TEST(CollisionAwareIk, NoLinkShapesMeansNoClearanceCheck) {
  Armar a;
  IkOptions o;
  o.avoid_collisions = false;
  BimanualIkSolver s(a.model, a.config, o);
  EXPECT_EQ(s.clearance(), nullptr);
  const IkResult r = s.solve(IkTarget::position_only(s.left_pose(s.rest_posture()).translation()),
                             IkTarget::position_only(s.right_pose(s.rest_posture()).translation()));
  EXPECT_TRUE(r.feasible);
  EXPECT_FALSE(r.clearance_checked);
}

TEST(CollisionAwareIk, CollisionIgnoreMustNameLinks) {
  Armar a;
  a.config.collision_ignore.push_back({"torso", "no_such_link"});
  EXPECT_THROW(BimanualIkSolver(a.model, a.config), Error);
  EXPECT_THROW(BimanualConfig::from_json_string(
                   R"({"base_frame":"b","left_end_effector":"l","right_end_effector":"r",
                       "hip":{"yaw":"y"},"collision_ignore":[["a"]]})",
                   "c.json"),
               Error);
}

}  // namespace
}  // namespace pileplan::grounding
