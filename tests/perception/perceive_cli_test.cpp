// pileplan perceive as a user runs it: render → perceive → support, views files, debug output,
// real Kinect clouds, and the exit codes of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../common/run_cli.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/scene.h"

using pileplan::test::data_path;
using pileplan::test::run_cli;
using pileplan::test::source_path;

namespace {

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "perceive_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string render(const std::string& scene, const std::string& camera, const std::string& out) {
  const auto r =
      run_cli("render " + source_path(scene) + " --camera \"" + camera + "\" --binary -o " + out,
              "perceive_render");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

const char* kCamera = "0.1 -0.15 1.5 0.7 0 0.82";

}  // namespace

TEST(PerceiveCli, RenderedPileToSceneToSupportGraph) {
  const std::string cloud =
      render("examples/perception/scenes/s03_three_stack.json", kCamera, temp("stack.pcd"));
  const std::string scene = temp("stack.json"), debug = temp("stack_debug");
  std::filesystem::remove_all(debug);
  const auto r =
      run_cli("perceive " + cloud + " -o " + scene + " --debug-dir " + debug + " --times",
              "perceive_stack");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 objects from 3 segments"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("segmentation"), std::string::npos) << r.err;  // --times
  const pileplan::grounding::Scene s = pileplan::grounding::load_scene(scene);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects.back().id, "table");
  EXPECT_TRUE(s.camera_pose.has_value());
  // The debug files a person looks at: a PCD with colours and a PNG image.
  EXPECT_TRUE(slurp(debug + "/segments.pcd").find("FIELDS x y z rgb label") != std::string::npos);
  EXPECT_TRUE(slurp(debug + "/view_0.png").starts_with("\x89PNG\r\n\x1a\n"));

  const auto support = run_cli("support " + scene + " --format text", "perceive_support");
  ASSERT_EQ(support.exit_code, 0) << support.err;
  // A stack of three on the table: table -> lowest -> middle -> top.
  EXPECT_NE(support.out.find("4 objects, 3 support edges"), std::string::npos) << support.out;
}

TEST(PerceiveCli, SceneGoesToStdoutWithoutOutputFile) {
  // A box, a cylinder and a sphere: every model is tried, and none of them talks on stderr.
  const std::string cloud =
      render("examples/perception/scenes/s12_three_shapes.json", kCamera, temp("shapes.pcd"));
  const auto r = run_cli("perceive " + cloud, "perceive_stdout");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // nothing dropped, nothing to say
  const pileplan::grounding::Scene s = pileplan::grounding::parse_scene(r.out, "stdout");
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects.back().id, "table");
}

// Two simulated views of one pile with their camera poses: the views file path.
TEST(PerceiveCli, ViewsFileWithPosesIsRegisteredAndMerged) {
  using pileplan::grounding::look_at;
  const std::string scene = "examples/perception/scenes/s04_bridge.json";
  const Eigen::Vector3d target(0.7, 0, 0.82);
  const Eigen::Vector3d eyes[2] = {{0.1, -0.15, 1.5}, {0.15, 0.35, 1.45}};
  std::ostringstream views;
  views << "[\n";
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d& e = eyes[i];
    std::ostringstream cam;
    cam << e.x() << " " << e.y() << " " << e.z() << " 0.7 0 0.82";
    render(scene, cam.str(), temp("view" + std::to_string(i) + ".pcd"));
    const Eigen::Isometry3d pose = look_at(e, target);
    const Eigen::Quaterniond q(pose.rotation());
    views.precision(17);
    views << (i ? ",\n" : "") << "{\"cloud\": \"perceive_view" << i << ".pcd\", \"pose\": "
          << "{\"position\": [" << e.x() << ", " << e.y() << ", " << e.z() << "], "
          << "\"orientation\": {\"w\": " << q.w() << ", \"x\": " << q.x() << ", \"y\": " << q.y()
          << ", \"z\": " << q.z() << "}}}";
  }
  views << "\n]\n";
  const std::string views_file = temp("views.json");
  std::ofstream(views_file) << views.str();
  const std::string out = temp("views_scene.json"), debug = temp("views_debug");
  std::filesystem::remove_all(debug);
  const auto r =
      run_cli("perceive " + views_file + " -o " + out + " --debug-dir " + debug, "perceive_views");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 views"), std::string::npos) << r.err;  // progress on stderr
  const pileplan::grounding::Scene s = pileplan::grounding::load_scene(out);
  ASSERT_EQ(s.objects.size(), 4u) << slurp(out);
  // The poses give the world frame: every object lies where the scene file has it.
  const pileplan::grounding::Scene truth = pileplan::grounding::load_scene(source_path(scene));
  for (const auto& t : truth.objects) {
    if (t.is_static) continue;
    bool found = false;
    for (const auto& o : s.objects)
      found = found || (!o.is_static && (o.position - t.position).norm() < 0.01);
    EXPECT_TRUE(found) << t.id << " not perceived where it is:\n" << slurp(out);
  }
  EXPECT_TRUE(std::filesystem::exists(debug + "/view_0.png"));
  EXPECT_TRUE(std::filesystem::exists(debug + "/view_1.png"));
}

// A real Kinect frame of stacked boxes (mOSD), through to its support graph.
TEST(PerceiveCli, RealKinectCloudToSupportGraph) {
  const std::string out = temp("learn20.json");
  const auto r = run_cli("perceive " + data_path("pointclouds/mosd/learn20.pcd") + " -o " + out,
                         "perceive_mosd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const pileplan::grounding::Scene s = pileplan::grounding::load_scene(out);
  EXPECT_GE(s.objects.size(), 3u);
  const auto support = run_cli("support " + out + " --format text", "perceive_mosd_support");
  ASSERT_EQ(support.exit_code, 0) << support.err;
  EXPECT_NE(support.out.find("table -> "), std::string::npos) << support.out;
}

TEST(PerceiveCli, BadInputIsRefusedWithTheFileNamed) {
  const auto missing = run_cli("perceive " + temp("no_such.pcd"), "perceive_missing");
  EXPECT_EQ(missing.exit_code, pileplan::kExitInputError);
  EXPECT_NE(missing.err.find("no_such.pcd"), std::string::npos) << missing.err;

  const std::string garbage = temp("garbage.pcd");
  std::ofstream(garbage) << "this is not a point cloud\n";
  const auto bad = run_cli("perceive " + garbage, "perceive_garbage");
  EXPECT_EQ(bad.exit_code, pileplan::kExitInputError);
  EXPECT_NE(bad.err.find("garbage.pcd"), std::string::npos) << bad.err;

  // A ball alone in front of the camera: no table plane.
  const std::string ball_scene = temp("ball.json");
  std::ofstream(ball_scene) << R"({"objects": [{"id": "ball", "shape": "sphere", "radius": 0.1,
    "position": [0.7, 0, 0.9]}]})";
  const std::string ball = temp("ball.pcd");
  ASSERT_EQ(run_cli("render " + ball_scene + " --camera \"" + kCamera + "\" --binary -o " + ball,
                    "perceive_ball_render")
                .exit_code,
            0);
  const auto no_plane =
      run_cli("perceive " + ball + " -o " + temp("ball_out.json"), "perceive_no_plane");
  EXPECT_EQ(no_plane.exit_code, pileplan::kExitInputError);
  EXPECT_NE(no_plane.err.find("plane"), std::string::npos) << no_plane.err;
  EXPECT_FALSE(std::filesystem::exists(temp("ball_out.json")));  // nothing half-written

  const auto bad_option = run_cli("perceive " + ball + " --registration magic", "perceive_opt");
  EXPECT_EQ(bad_option.exit_code, pileplan::kExitUsage);
}
