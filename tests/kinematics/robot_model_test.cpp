// Robot model: URDF reading, forward kinematics against an independent transcription of the
// Simox description, Jacobians against finite differences, error messages.
#include "pileplan/grounding/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "../common/test_paths.h"
#include "pileplan/error.h"

namespace pileplan::grounding {
namespace {

const std::string kUrdf = test::source_path("examples/robots/armar3_upper_body.urdf");

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// Random joint values within the chain's limits, from a seeded generator.
Eigen::VectorXd random_q(const RobotModel& m, const KinematicChain& c, std::mt19937& g) {
  Eigen::VectorXd q(c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    const RobotJoint& j = m.joint(c.joint_names()[static_cast<std::size_t>(i)]);
    q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(g);
  }
  return q;
}

// --- An independent transcription of the Simox ARMAR-III files, in Simox's own convention:
// mm and degrees, node pose = parent * transforms in order * RotZ(q) (arm joints rotate about
// z), DH = RotZ(theta) TransZ(d) TransX(a) RotX(alpha), Simox axes x right, y forward.
Eigen::Isometry3d dh(double a, double d, double theta, double alpha) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(deg(theta), Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, d));
  t.translate(Eigen::Vector3d(a, 0, 0));
  t.rotate(Eigen::AngleAxisd(deg(alpha), Eigen::Vector3d::UnitX()));
  return t;
}
Eigen::Isometry3d trans(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  return t;
}
Eigen::Isometry3d rot(const Eigen::Vector3d& axis, double q) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(q, axis));
}

// TCP pose in the REP 103 root frame (metres) for hip (pitch, roll, yaw) and 7 arm joints.
Eigen::Isometry3d simox_tcp(bool left, const double hip[3], const double arm[7]) {
  const double s = left ? -1 : 1;
  Eigen::Isometry3d t = trans(0, 158, 890) * rot(Eigen::Vector3d::UnitX(), hip[0]) *
                        rot(Eigen::Vector3d::UnitY(), hip[1]) *
                        rot(Eigen::Vector3d::UnitZ(), hip[2]);
  t = t * trans(0, -35, 485) * trans(s * 232, 0, 0) * dh(0, 0, -90, 90);
  const Eigen::Isometry3d nodes[7] = {
      dh(0, 0, 90, 0),
      dh(0, 0, 0, 90) * dh(0, 0, left ? 75 : 105, 0),
      dh(0, 0, 0, 90) * dh(0, 0, -90, 0),
      dh(20, -310, 0, 90) * dh(0, 0, 90, 0),
      dh(0, left ? -7.5 : 7.5, 0, -90) * dh(0, 0, 90, 0),
      dh(0, -240, 0, -90) * dh(0, 0, -90, 0),
      dh(0, 0, 0, -90) * dh(0, 0, -90, 0),
  };
  for (int i = 0; i < 7; ++i) t = t * nodes[i] * rot(Eigen::Vector3d::UnitZ(), arm[i]);
  t = t * dh(0, 0, 0, 90) * trans(0, 0, 130);  // EndArm, TCP
  // Simox (x right, y forward) to REP 103 (x forward, y left); mm to m.
  Eigen::Isometry3d root =
      Eigen::Isometry3d(Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d out = root * t;
  out.translation() /= 1000.0;
  return out;
}

TEST(RobotModel, ReadsTheArmarModel) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  EXPECT_EQ(m.name(), "armar3_upper_body");
  EXPECT_EQ(m.root_link(), "base_link");
  int movable = 0;
  for (const auto& j : m.joints()) movable += j.movable();
  EXPECT_EQ(movable, 17);  // hip 3 + 2 x 7
  const RobotJoint& elbow = m.joint("elbow_l");
  EXPECT_EQ(elbow.type, JointType::kRevolute);
  EXPECT_NEAR(elbow.lower, deg(-122.96), 1e-12);
  EXPECT_NEAR(elbow.upper, deg(55), 1e-12);
  EXPECT_NEAR(m.joint("shoulder_2_r").lower, deg(-13.85), 1e-12);
  EXPECT_NEAR(m.joint("hip_yaw").upper, deg(45), 1e-12);
  const KinematicChain c = m.chain("base_link", "tcp_l");
  const std::vector<std::string> expected = {
      "hip_pitch",  "hip_roll", "hip_yaw",    "shoulder_1_l", "shoulder_2_l",
      "upperarm_l", "elbow_l",  "underarm_l", "wrist_1_l",    "wrist_2_l"};
  EXPECT_EQ(c.joint_names(), expected);
}

TEST(RobotModel, ZeroPoseMatchesHandComputedPositions) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  // Shoulders: hip at 158 mm forward, 890 mm up; centre of arms 35 mm back, 485 mm up; arms
  // 232 mm to either side. In REP 103: x = 0.158 - 0.035, y = +-0.232, z = 0.890 + 0.485.
  const KinematicChain sl = m.chain("base_link", "arm_base_l");
  const KinematicChain sr = m.chain("base_link", "arm_base_r");
  EXPECT_TRUE(sl.forward(Eigen::VectorXd::Zero(3))
                  .translation()
                  .isApprox(Eigen::Vector3d(0.123, 0.232, 1.375), 1e-12));
  EXPECT_TRUE(sr.forward(Eigen::VectorXd::Zero(3))
                  .translation()
                  .isApprox(Eigen::Vector3d(0.123, -0.232, 1.375), 1e-12));

  // TCPs at the zero pose. By hand along the Simox chain (mm, Simox axes): from the shoulder
  // the upper arm (310 mm, 20 mm offset) and forearm (240 mm, 7.5 mm offset) point down and
  // forward; shoulder 2's 75 deg offset turns the arm 15 deg outwards. The hand base ends at
  // (-319.478, 383.0, 1077.504), its z axis forward, the TCP 130 mm further forward.
  const Eigen::Isometry3d tl = m.chain("base_link", "tcp_l").forward(Eigen::VectorXd::Zero(10));
  const Eigen::Isometry3d tr = m.chain("base_link", "tcp_r").forward(Eigen::VectorXd::Zero(10));
  EXPECT_NEAR(tl.translation().x(), 0.513, 1e-6);
  EXPECT_NEAR(tl.translation().y(), 0.3194783, 1e-6);
  EXPECT_NEAR(tl.translation().z(), 1.0775041, 1e-6);
  EXPECT_NEAR(tr.translation().x(), 0.513, 1e-6);
  EXPECT_NEAR(tr.translation().y(), -0.3194783, 1e-6);
  EXPECT_NEAR(tr.translation().z(), 1.0775041, 1e-6);
  // Both hands point forward (+x): the TCP z axis.
  EXPECT_TRUE(tl.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(tr.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(RobotModel, ForwardKinematicsMatchesTheSimoxDescription) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  std::mt19937 g(7);
  for (bool left : {true, false}) {
    const KinematicChain c = m.chain("base_link", left ? "tcp_l" : "tcp_r");
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = random_q(m, c, g);
      const double hip[3] = {q[0], q[1], q[2]};
      const double arm[7] = {q[3], q[4], q[5], q[6], q[7], q[8], q[9]};
      const Eigen::Isometry3d want = simox_tcp(left, hip, arm);
      const Eigen::Isometry3d got = c.forward(q);
      EXPECT_LT((got.translation() - want.translation()).norm(), 1e-9);
      EXPECT_LT((got.linear() - want.linear()).norm(), 1e-9);
    }
  }
}

TEST(RobotModel, JacobianMatchesFiniteDifferences) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  std::mt19937 g(11);
  // Down the tree, and across it (left hand relative to the right one: up, then down).
  for (auto [base, tip] : {std::pair{"base_link", "tcp_l"}, std::pair{"base_link", "tcp_r"},
                           std::pair{"tcp_r", "tcp_l"}, std::pair{"torso", "wrist_1_r_link"}}) {
    const KinematicChain c = m.chain(base, tip);
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = random_q(m, c, g);
      const KinematicChain::Jacobian j = c.jacobian(q);
      ASSERT_EQ(j.cols(), c.dof());
      const double h = 1e-6;
      for (int i = 0; i < c.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Isometry3d tp = c.forward(qp), tm = c.forward(qm);
        const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
        // Angular velocity from dR/dq R^T = [w]x.
        const Eigen::Matrix3d dr = (tp.linear() - tm.linear()) / (2 * h);
        const Eigen::Matrix3d w = dr * c.forward(q).linear().transpose();
        const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
        EXPECT_LT((j.col(i).head<3>() - v).norm(), 1e-6) << base << "->" << tip << " joint " << i;
        EXPECT_LT((j.col(i).tail<3>() - omega).norm(), 1e-6) << base << "->" << tip;
      }
    }
  }
}

TEST(RobotModel, ChainAcrossTheTreeComposesBothArms) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  const KinematicChain across = m.chain("tcp_r", "tcp_l");
  // Only the arm joints: the hip is above the common ancestor.
  EXPECT_EQ(across.dof(), 14);
  const KinematicChain l = m.chain("torso", "tcp_l"), r = m.chain("torso", "tcp_r");
  std::mt19937 g(3);
  const Eigen::VectorXd ql = random_q(m, l, g), qr = random_q(m, r, g);
  Eigen::VectorXd q(14);
  q << qr.reverse(), ql;  // up the right arm (tip first), then down the left one
  const Eigen::Isometry3d want = r.forward(qr).inverse() * l.forward(ql);
  EXPECT_TRUE(across.forward(q).isApprox(want, 1e-12));
}

TEST(RobotModel, PrismaticAndContinuousJoints) {
  const std::string xml = R"(<robot name="r">
    <link name="a"/><link name="b"/><link name="c"/>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
      <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 2"/>
      <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
    <joint name="spin" type="continuous"><parent link="b"/><child link="c"/>
      <origin xyz="0 1 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
  </robot>)";
  const RobotModel m = RobotModel::from_urdf_string(xml, "inline.urdf");
  EXPECT_TRUE(std::isinf(m.joint("spin").upper));
  const KinematicChain c = m.chain("a", "c");
  Eigen::Vector2d q(0.25, std::numbers::pi / 2);
  const Eigen::Isometry3d t = c.forward(q);
  // Axis normalised: 0.25 m along z; the spin does not move c's origin.
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(1, 1, 0.25), 1e-12));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  const KinematicChain::Jacobian j = c.jacobian(q);
  EXPECT_TRUE(j.col(0).isApprox((Eigen::VectorXd(6) << 0, 0, 1, 0, 0, 0).finished(), 1e-12));
}

TEST(RobotModel, UnknownLinkIsRejectedByName) {
  const RobotModel m = RobotModel::from_urdf_file(kUrdf);
  try {
    (void)m.chain("base_link", "tcp_x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no link 'tcp_x'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("armar3_upper_body.urdf"), std::string::npos);
  }
  EXPECT_THROW((void)m.joint("knee"), Error);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RobotModel, MalformedUrdfIsRejectedWithUrdfdomsMessageAndTheFileName) {
  // A joint whose parent link does not exist: urdfdom names it.
  const std::string path = write_temp("pileplan_bad_joint.urdf", R"(<robot name="r">
    <link name="a"/>
    <joint name="j" type="fixed"><parent link="nowhere"/><child link="a"/></joint>
  </robot>)");
  try {
    (void)RobotModel::from_urdf_file(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, path);
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("malformed URDF"), std::string::npos) << what;
    EXPECT_NE(what.find("nowhere"), std::string::npos) << what;  // urdfdom's own words
  }
  // Not XML at all.
  const std::string junk = write_temp("pileplan_junk.urdf", "<robot name='r'><link name=");
  try {
    (void)RobotModel::from_urdf_file(junk);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed URDF: "), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)RobotModel::from_urdf_file(test::source_path("no/such/file.urdf")), Error);
}

TEST(RobotModel, FloatingJointsAreRejected) {
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  try {
    (void)RobotModel::from_urdf_string(xml, "float.urdf");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'free'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pileplan::grounding

TEST(RobotModel, DeeplyNestedXmlIsRejectedBeforeParsing) {
  // 100 000 nested elements took urdfdom's XML parser beyond 10 s.
  std::string xml = "<robot name=\"r\">\n";
  for (int i = 0; i < 100000; ++i) xml += "<a>";
  for (int i = 0; i < 100000; ++i) xml += "</a>";
  xml += "</robot>\n";
  try {
    pileplan::grounding::RobotModel::from_urdf_string(xml, "deep.urdf");
    FAIL();
  } catch (const pileplan::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "deep.urdf:2: error: malformed URDF: elements nested deeper than 256 levels");
  }
}
