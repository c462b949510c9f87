// pileplan ik: exit codes, output formats, error messages.
#include <gtest/gtest.h>

#include <fstream>

#include "../common/run_cli.h"

namespace pileplan::test {
namespace {

const std::string kRobot = "--robot " + source_path("examples/robots/armar3_upper_body.urdf");
// The zero pose's TCPs (robot_model_test): reachable, hands pointing forward (+x).
const std::string kLeftPose = "--left '0.513 0.3194783 1.0775041 0.7071068 0 0.7071068 0'";
const std::string kRight = "--right '0.45 -0.3 1.0'";

TEST(IkCli, ReachableTargetsPrintJsonAndExitZero) {
  const CliResult r =
      run_cli("ik " + kRobot + " " + kLeftPose + " " + kRight + " --format json", "ik_ok");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"feasible\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"name\": \"hip_yaw\""), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"name\": \"hip_pitch\""), std::string::npos) << r.out;  // yaw only
  EXPECT_NE(r.out.find("\"target\": \"pose\""), std::string::npos) << r.out;
  // Ipopt's banner is silenced.
  EXPECT_EQ(r.out.find("Ipopt"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("Ipopt"), std::string::npos) << r.err;
}

TEST(IkCli, FullHipAndTextFormat) {
  const CliResult r =
      run_cli("ik " + kRobot + " " + kLeftPose + " " + kRight + " --hip full", "ik_full");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("feasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("17 joints"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("hip_pitch"), std::string::npos) << r.out;
}

TEST(IkCli, NamesOnTheCommandLineNeedNoConfig) {
  // A URDF copy without a JSON beside it: the four names given as options instead.
  const std::string urdf = ::testing::TempDir() + "pileplan_cli_noconfig.urdf";
  {
    std::ifstream in(source_path("examples/robots/armar3_upper_body.urdf"));
    std::ofstream(urdf) << in.rdbuf();
  }
  const std::string names =
      " --base-frame base_link --left-end-effector tcp_l --right-end-effector tcp_r"
      " --hip-joints hip_pitch,hip_roll,hip_yaw";
  CliResult r = run_cli("ik --robot " + urdf + " " + kLeftPose + " " + kRight + names +
                            " --format json --position-tolerance 0.002",
                        "ik_names");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"feasible\": true"), std::string::npos) << r.out;
  // Without them the config beside the URDF is required, and its absence is named.
  r = run_cli("ik --robot " + urdf + " " + kLeftPose + " " + kRight, "ik_noconfig");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("pileplan_cli_noconfig.json"), std::string::npos) << r.err;
}

TEST(IkCli, UnreachableTargetExitsInfeasible) {
  const CliResult r = run_cli(
      "ik " + kRobot + " --left '2 0.3 1' " + kRight + " --max-restarts 2 --format json", "ik_far");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.out.find("\"feasible\": false"), std::string::npos) << r.out;
}

TEST(IkCli, BadInputIsAnInputError) {
  // A frame that does not exist.
  CliResult r =
      run_cli("ik " + kRobot + " " + kLeftPose + " " + kRight + " --left-end-effector tcp_nowhere",
              "ik_frame");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("'tcp_nowhere' is not a link"), std::string::npos) << r.err;
  // A target with the wrong count of numbers.
  r = run_cli("ik " + kRobot + " --left '0.5 0.3' " + kRight, "ik_count");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--left"), std::string::npos) << r.err;
  // A malformed URDF: urdfdom's message with the file name.
  const std::string bad = ::testing::TempDir() + "pileplan_cli_bad.urdf";
  std::ofstream(bad) << "<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
                        "<parent link='a'/><child link='b'/></joint></robot>";
  r = run_cli("ik --robot " + bad + " --config " +
                  source_path("examples/robots/armar3_upper_body.json") + " --left '0 0 1' " +
                  kRight,
              "ik_bad");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed URDF"), std::string::npos) << r.err;
  // An unknown Ipopt option.
  r = run_cli("ik " + kRobot + " " + kLeftPose + " " + kRight + " --ipopt bogus_option=1",
              "ik_opt");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("bogus_option"), std::string::npos) << r.err;
}

// A scene file with a crate (static) around the left target (0.45, 0.3, 1.0).
std::string crate_scene(const std::string& name) {
  const std::string scene = ::testing::TempDir() + name;
  std::ofstream(scene)
      << R"({"objects": [{"id": "crate", "shape": "box", "extents": [0.2, 0.2, 0.2],
    "position": [0.45, 0.3, 1.0], "static": true}]})";
  return scene;
}

// A crate around the left target: with the scene the target is unreachable without touching
// it (exit 6, the crate named); with --no-collision the paper's reach-only check accepts it.
TEST(IkCli, SceneObjectsAreObstaclesAndTheClearanceIsPrinted) {
  const std::string scene = crate_scene("pileplan_ik_crate.json");
  const std::string targets = " --left '0.45 0.3 1.0' " + kRight + " --max-restarts 3";
  const CliResult clear = run_cli("ik " + kRobot + targets, "ik_clear");
  EXPECT_EQ(clear.exit_code, 0) << clear.err;
  EXPECT_NE(clear.out.find("clearance "), std::string::npos) << clear.out;
  EXPECT_NE(clear.out.find("at least 10 mm kept"), std::string::npos) << clear.out;
  const CliResult blocked =
      run_cli("ik " + kRobot + targets + " --scene " + scene + " --format json", "ik_crate");
  EXPECT_EQ(blocked.exit_code, 6) << blocked.err;
  EXPECT_NE(blocked.out.find("\"crate\""), std::string::npos) << blocked.out;
  const CliResult reach_only =
      run_cli("ik " + kRobot + targets + " --scene " + scene + " --no-collision", "ik_nocoll");
  EXPECT_EQ(reach_only.exit_code, 0) << reach_only.err;
  EXPECT_NE(reach_only.out.find("clearance not checked (--no-collision)"), std::string::npos)
      << reach_only.out;
  const CliResult bad = run_cli("ik " + kRobot + targets + " --scene /nonexistent.json", "ik_ns");
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  EXPECT_NE(bad.err.find("/nonexistent.json"), std::string::npos) << bad.err;
}

// --clearance-method picks how a colliding solution is made clear; both keep the crate's
// verdict, and a value that is neither is a command-line error.
TEST(IkCli, ClearanceMethodIsAcceptedAndABadOneIsACommandLineError) {
  const std::string scene = crate_scene("pileplan_ik_crate_method.json");
  const std::string targets = " --left '0.45 0.3 1.0' " + kRight + " --max-restarts 3";
  for (const std::string method : {"repair", "constraints"}) {
    const CliResult clear =
        run_cli("ik " + kRobot + targets + " --clearance-method " + method, "ik_m_" + method);
    EXPECT_EQ(clear.exit_code, 0) << method << ": " << clear.err;
    const CliResult blocked = run_cli("ik " + kRobot + targets + " --scene " + scene +
                                          " --format json --clearance-method " + method,
                                      "ik_mb_" + method);
    EXPECT_EQ(blocked.exit_code, 6) << method << ": " << blocked.err;
    EXPECT_NE(blocked.out.find("\"crate\""), std::string::npos) << blocked.out;
  }
  const CliResult bad =
      run_cli("ik " + kRobot + targets + " --clearance-method penalty", "ik_m_bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--clearance-method"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("penalty"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace pileplan::test
