

// End to end on simulated data: render a known scene with the depth camera (noise on), perceive
// the cloud, and compare the fitted shapes and the support graph with the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "../common/simulated_cloud.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/perception.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"

namespace pileplan::grounding {
namespace {

// The camera of the perception test scenes (examples/perception/scenes/*.json, see their
// descriptions and README): about 0.9 m from the objects, looking down at the table at ~50°.
const Eigen::Vector3d kEye{0.1, -0.15, 1.5};
const Eigen::Vector3d kTarget{0.7, 0.0, 0.82};
// From the left: the supporting boxes under a bridge show their side and the front of their top.
const Eigen::Vector3d kLeftEye{0.0, -0.4, 1.3};
Eigen::Isometry3d test_camera(const Eigen::Vector3d& eye = kEye) {
  return look_at(eye, kTarget);
}

struct Perceived {
  Scene truth;
  Scene perceived;  // mapped into the truth's world frame, ids renamed to the matched true ids
  std::vector<std::string> problems;
};

// The perceived object's box axis most parallel to `axis`, and the extent along it.
double extent_along(const Object& o, const Eigen::Vector3d& axis) {
  const Eigen::Matrix3d r = o.orientation.toRotationMatrix();
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(r.col(k).dot(axis)) > std::abs(r.col(best).dot(axis))) best = k;
  return o.extents[best];
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

Perceived perceive_scene(const std::string& file, const Eigen::Vector3d& eye) {
  Perceived out;
  out.truth = load_scene(test::source_path(file));
  const Eigen::Isometry3d camera = test_camera(eye);
  const PointCloud cloud = test::to_point_cloud(render_depth(out.truth, camera));
  const PerceptionResult r = perceive(cloud);
  EXPECT_TRUE(r.scene.camera_pose.has_value());
  // A perceived point x maps into the true world as camera · camera_perceived⁻¹ · x.
  Eigen::Isometry3d cam_perceived = Eigen::Isometry3d::Identity();
  cam_perceived.translate(r.scene.camera_pose->position);
  cam_perceived.rotate(r.scene.camera_pose->orientation);
  const Eigen::Isometry3d to_truth = camera * cam_perceived.inverse();

  std::set<int> used;
  out.perceived.objects.clear();
  for (const Object& t : out.truth.objects) {
    if (t.is_static) continue;
    int best = -1;
    double best_d = 0.05;  // a match must be within 5 cm
    for (int i = 0; i < static_cast<int>(r.scene.objects.size()); ++i) {
      const Object& p = r.scene.objects[i];
      if (p.is_static || used.count(i)) continue;
      const double d = (to_truth * p.position - t.position).norm();
      if (d < best_d) best = i, best_d = d;
    }
    if (best < 0) {
      out.problems.push_back(t.id + ": no perceived object within 5 cm");
      continue;
    }
    used.insert(best);
    Object p = r.scene.objects[best];
    const Eigen::Isometry3d pose = to_truth * p.pose();
    p.position = pose.translation();
    p.orientation = Eigen::Quaterniond(pose.rotation()).normalized();
    p.id = t.id;
    const std::string tag = t.id + " (" + r.scene.objects[best].id + "): ";
    if (p.shape != t.shape) {
      out.problems.push_back(tag + "fitted as " + to_string(p.shape) + ", is " +
                             to_string(t.shape));
    } else if (t.shape == ShapeType::kBox) {
      if (best_d > 0.01) out.problems.push_back(tag + "centre off by " + fmt(best_d));
      const Eigen::Matrix3d rt = t.orientation.toRotationMatrix();
      for (int k = 0; k < 3; ++k) {
        const double e = extent_along(p, rt.col(k));
        if (std::abs(e - t.extents[k]) > 0.01)
          out.problems.push_back(tag + "extent " + std::to_string(k) + " " + fmt(e) + " vs " +
                                 fmt(t.extents[k]));
      }
    } else {
      if (std::abs(p.radius - t.radius) > 0.005)
        out.problems.push_back(tag + "radius " + fmt(p.radius) + " vs " + fmt(t.radius));
      if (best_d > 0.015) out.problems.push_back(tag + "centre off by " + fmt(best_d));
    }
    out.perceived.objects.push_back(p);
  }
  for (int i = 0; i < static_cast<int>(r.scene.objects.size()); ++i) {
    const Object& p = r.scene.objects[i];
    if (p.is_static) {
      Object table = p;
      const Eigen::Isometry3d pose = to_truth * p.pose();
      table.position = pose.translation();
      table.orientation = Eigen::Quaterniond(pose.rotation()).normalized();
      out.perceived.objects.push_back(table);
    } else if (!used.count(i)) {
      out.problems.push_back("extra object " + p.id);
    }
  }
  return out;
}

using EdgeSet = std::set<std::tuple<std::string, std::string, std::string>>;

EdgeSet edges_of(const Scene& s) {
  const SupportResult r = analyse_support(s);
  EdgeSet out;
  for (const SupportEdge& e : r.graph.edges())
    out.insert({r.graph.name(e.from), r.graph.name(e.to), to_string(e.label)});
  return out;
}

std::string describe(const EdgeSet& edges) {
  std::string s;
  for (const auto& [a, b, l] : edges) s += a + "->" + b + " " + l + "; ";
  return s;
}

struct SceneCase {
  const char* name;
  Eigen::Vector3d eye = kEye;  // some piles need a view from the side to show two faces
};
std::ostream& operator<<(std::ostream& o, const SceneCase& c) {
  return o << c.name;
}

class SimulatedScene : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SimulatedScene, ShapesAndSupportGraphMatchTheTruth) {
  const Perceived p = perceive_scene(
      std::string("examples/perception/scenes/") + GetParam().name + ".json", GetParam().eye);
  for (const std::string& problem : p.problems) ADD_FAILURE() << problem;
  // The perceived table is called "table" like the true one; objects carry the true ids.
  EXPECT_EQ(describe(edges_of(p.perceived)), describe(edges_of(p.truth)));
}

INSTANTIATE_TEST_SUITE_P(
    Perception, SimulatedScene,
    ::testing::Values(SceneCase{"s01_single_box"}, SceneCase{"s02_two_stack"},
                      SceneCase{"s03_three_stack"}, SceneCase{"s04_bridge", kLeftEye},
                      SceneCase{"s05_offset_overlap"}, SceneCase{"s06_cylinder_and_box"},
                      SceneCase{"s07_lying_cylinder"}, SceneCase{"s08_sphere_and_box"},
                      SceneCase{"s09_cylinder_on_box"}, SceneCase{"s10_yawed_stack"},
                      SceneCase{"s11_pile_of_four", kLeftEye}, SceneCase{"s12_three_shapes"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Perception, SceneIdsFollowTheShapesAndTheTableIsStatic) {
  const Scene truth =
      load_scene(test::source_path("examples/perception/scenes/s12_three_shapes.json"));
  const PerceptionResult r = perceive(test::to_point_cloud(render_depth(truth, test_camera())));
  std::set<std::string> ids;
  int tables = 0;
  for (const Object& o : r.scene.objects) {
    ids.insert(o.id);
    if (o.is_static) {
      ++tables;
      EXPECT_EQ(o.id, "table");
      // Top face at z = 0 of the world frame perception chose.
      EXPECT_NEAR(o.position.z() + o.extents.z() / 2, 0.0, 1e-9);
      continue;
    }
    const std::string prefix = o.shape == ShapeType::kBox        ? "box_"
                               : o.shape == ShapeType::kCylinder ? "cyl_"
                                                                 : "sph_";
    EXPECT_EQ(o.id.rfind(prefix, 0), 0u) << o.id;
  }
  EXPECT_EQ(tables, 1);
  EXPECT_EQ(ids.size(), r.scene.objects.size());
  // The scene round-trips through its file format, camera pose included.
  const Scene again = parse_scene(scene_to_json(r.scene), "perceived");
  ASSERT_TRUE(again.camera_pose.has_value());
  EXPECT_TRUE(again.camera_pose->position.isApprox(r.scene.camera_pose->position, 1e-9));
  // Stage times are reported, ending with the total.
  ASSERT_FALSE(r.times.empty());
  EXPECT_EQ(r.times.back().stage, "total");
}

TEST(Perception, SameCloudSameScene) {
  const Scene truth =
      load_scene(test::source_path("examples/perception/scenes/s11_pile_of_four.json"));
  const PointCloud cloud = test::to_point_cloud(render_depth(truth, test_camera(kLeftEye)));
  EXPECT_EQ(scene_to_json(perceive(cloud).scene), scene_to_json(perceive(cloud).scene));
}

TEST(Perception, ACloudWithoutATableIsAnError) {
  // Only a ball in front of the camera: no plane to stand on.
  Scene s;
  Object ball;
  ball.id = "ball";
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.1;
  ball.position = {0.7, 0, 0.9};
  s.objects.push_back(ball);
  const PointCloud cloud = test::to_point_cloud(render_depth(s, test_camera()));
  EXPECT_THROW(perceive(cloud), Error);
}

}  // namespace
}  // namespace pileplan::grounding
