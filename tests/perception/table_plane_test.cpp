// The table plane on simulated depth images: the plane against the true table top, the world
// frame, the table box, the up hint, determinism, and the "no table plane" errors. (The real
// mOSD clouds: mosd_segmentation_test.cpp.)
#include "pileplan/grounding/table_plane.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "../common/simulated_cloud.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/depth_camera.h"

using namespace pileplan::grounding;

namespace {

constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 /
         std::numbers::pi;
}

struct View {
  Scene scene;
  Eigen::Isometry3d camera;  // camera in world
  PointCloud cloud;          // camera frame
  int table = -1;            // index of the static table object
  double top = 0;            // world z of the table's top face
};

View render_view(const std::string& scene_file, const Eigen::Vector3d& eye,
                 const Eigen::Vector3d& target, const DepthNoise& noise = {}) {
  View v;
  v.scene = load_scene(pileplan::test::source_path(scene_file));
  v.table = v.scene.find("table");
  v.top = v.scene.objects[static_cast<std::size_t>(v.table)].position.z() +
          v.scene.objects[static_cast<std::size_t>(v.table)].extents.z() / 2;
  v.camera = look_at(eye, target);
  v.cloud = pileplan::test::to_point_cloud(render_depth(v.scene, v.camera, {}, noise));
  return v;
}

View fig3a() {
  return render_view("examples/scenes/fig3a_stack.json", {-0.2, -0.05, 1.5}, {0.6, -0.05, 0.9});
}

// The true table top in the camera frame: normal (world up) and offset.
Eigen::Vector4d true_plane(const View& v) {
  const Eigen::Vector3d n = v.camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p = v.camera.inverse() * Eigen::Vector3d(0, 0, v.top);
  return {n.x(), n.y(), n.z(), -n.dot(p)};
}

}  // namespace

TEST(TablePlane, SimulatedNormalHeightAndWorldFrame) {
  const View v = fig3a();
  const auto t0 = std::chrono::steady_clock::now();
  const TablePlane t = find_table_plane(v.cloud);
  std::printf(
      "find_table_plane: %.1f ms, %zu inliers\n",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
      t.inliers.size());
  const Eigen::Vector4d truth = true_plane(v);
  const Eigen::Vector3d n = t.coefficients.head<3>();
  EXPECT_NEAR(n.norm(), 1, 1e-9);
  EXPECT_LT(angle_deg(n, truth.head<3>()), 1.0);    // oriented: up, not down
  EXPECT_NEAR(t.coefficients[3], truth[3], 0.005);  // height of the plane along the normal

  // Inliers are table points, nearly all the table's points are inliers.
  std::size_t table_points = 0, table_inliers = 0;
  for (std::size_t i = 0; i < v.cloud.size(); ++i) {
    table_points += v.cloud.labels[i] == static_cast<std::uint32_t>(v.table);
  }
  for (std::size_t i : t.inliers) {
    table_inliers += v.cloud.labels[i] == static_cast<std::uint32_t>(v.table);
  }
  // The simulated noise grows with depth (σ ≈ 7 mm at 2 m), so the far end of the table leaves
  // the 1 cm band.
  EXPECT_GT(static_cast<double>(table_inliers) / static_cast<double>(table_points), 0.9);
  EXPECT_GT(static_cast<double>(table_inliers) / static_cast<double>(t.inliers.size()), 0.98);
  EXPECT_TRUE(std::is_sorted(t.inliers.begin(), t.inliers.end()));

  // world_from_cloud: the table's true points at z ≈ 0, the boxes above; a rigid transform.
  const Eigen::Matrix3d r = t.world_from_cloud.linear();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_NEAR(r.determinant(), 1, 1e-9);
  double sum_abs_z = 0;
  double max_box_z = -1;
  for (std::size_t i = 0; i < v.cloud.size(); ++i) {
    if (v.cloud.labels[i] == kNoHit) continue;
    const Eigen::Vector3d w = t.world_from_cloud * v.cloud.points[i].cast<double>();
    if (v.cloud.labels[i] == static_cast<std::uint32_t>(v.table)) {
      sum_abs_z += std::abs(w.z());
    } else {
      max_box_z = std::max(max_box_z, w.z());
    }
  }
  EXPECT_LT(sum_abs_z / static_cast<double>(table_points), 0.003);
  EXPECT_NEAR(max_box_z, 1.04 - v.top, 0.01);  // top of the highest box (z 1.01 + 0.03)
  // x: the viewing direction (camera z) on the table; origin under the inliers.
  const Eigen::Vector3d view_in_world = r * Eigen::Vector3d::UnitZ();
  EXPECT_GT(view_in_world.x(), 0.5);
  EXPECT_NEAR(view_in_world.y(), 0, 1e-9);
  // The camera: above the table by its true height.
  const Eigen::Vector3d camera_in_table = t.world_from_cloud.translation();
  EXPECT_NEAR(camera_in_table.z(), 1.5 - v.top, 0.005);
}

TEST(TablePlane, SimulatedTableBox) {
  const View v = fig3a();
  const TablePlane t = find_table_plane(v.cloud);
  const Object& table = t.table;
  EXPECT_EQ(table.id, "table");
  EXPECT_EQ(table.shape, ShapeType::kBox);
  EXPECT_TRUE(table.is_static);
  TablePlaneParams defaults;
  EXPECT_DOUBLE_EQ(table.extents.z(), defaults.thickness);
  EXPECT_NEAR(table.position.z() + table.extents.z() / 2, 0, 1e-12);  // top at z = 0
  EXPECT_NEAR(std::abs(table.orientation.norm()), 1, 1e-12);
  EXPECT_LT(angle_deg(table.orientation * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()),
            1e-6);
  // Every inlier inside the footprint; the footprint no larger than the true table (0.8 × 1.2,
  // either way round) and at least the visible part of it.
  const Eigen::Isometry3d box_from_cloud = table.pose().inverse() * t.world_from_cloud;
  for (std::size_t i : t.inliers) {
    const Eigen::Vector3d b = box_from_cloud * v.cloud.points[i].cast<double>();
    ASSERT_LE(std::abs(b.x()), table.extents.x() / 2 + 1e-6);
    ASSERT_LE(std::abs(b.y()), table.extents.y() / 2 + 1e-6);
  }
  const double area = table.extents.x() * table.extents.y();
  EXPECT_LE(area, 0.8 * 1.2 + 0.02);
  EXPECT_GT(area, 0.3);
}

// A cloud already in a z-up world frame with up given: the normal is that up, x falls back to
// the cloud's x axis, and the table top maps to z = 0.
TEST(TablePlane, UpHintForACloudInTheWorldFrame) {
  const View v = fig3a();
  PointCloud world = v.cloud;
  for (auto& p : world.points) {
    if (p.allFinite()) p = (v.camera * p.cast<double>()).cast<float>();
  }
  const TablePlane t = find_table_plane(world, {}, Eigen::Vector3d::UnitZ());
  EXPECT_LT(angle_deg(t.coefficients.head<3>(), Eigen::Vector3d::UnitZ()), 1.0);
  EXPECT_NEAR(t.coefficients[3], -v.top, 0.005);
  EXPECT_GT((t.world_from_cloud.linear() * Eigen::Vector3d::UnitX()).x(), 0.999);
  EXPECT_NEAR((t.world_from_cloud * Eigen::Vector3d(0.7, 0.1, v.top)).z(), 0, 0.005);
  // Up given upside down: the normal follows it.
  const TablePlane down = find_table_plane(world, {}, -Eigen::Vector3d::UnitZ());
  EXPECT_LT(angle_deg(down.coefficients.head<3>(), -Eigen::Vector3d::UnitZ()), 1.0);
}

// A large wall behind the table, more points than the table, and a tilt limit (80°) that an
// unsigned test would let the wall (70° from image up) pass: with the camera-facing
// orientation and the signed tilt test the wall, whose normal points down the image, is
// rejected and the table found.
TEST(TablePlane, WallBehindTheTableIsNotTheTable) {
  View v;
  v.scene = load_scene(pileplan::test::source_path("examples/scenes/fig3a_stack.json"));
  Object wall;
  wall.id = "wall";
  wall.is_static = true;
  wall.extents = {0.05, 4, 3};
  wall.position = {1.3, 0, 1.5};
  v.scene.objects.push_back(wall);
  v.camera = look_at({-0.2, -0.05, 1.4}, {0.9, -0.05, 1.0});
  v.cloud = pileplan::test::to_point_cloud(render_depth(v.scene, v.camera));
  std::size_t wall_points = 0, table_points = 0;
  for (std::uint32_t l : v.cloud.labels) {
    wall_points += l == 4;
    table_points += l == 0;
  }
  ASSERT_GT(wall_points, table_points);
  TablePlaneParams params;
  params.max_tilt_deg = 80;
  const TablePlane t = find_table_plane(v.cloud, params);
  const Eigen::Vector3d up = v.camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(angle_deg(t.coefficients.head<3>(), up), 1.0);
}

TEST(TablePlane, DeterministicAndSeeded) {
  const View v = fig3a();
  const TablePlane a = find_table_plane(v.cloud);
  const TablePlane b = find_table_plane(v.cloud);
  EXPECT_EQ(a.coefficients, b.coefficients);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_TRUE(a.world_from_cloud.isApprox(b.world_from_cloud, 0));
  TablePlaneParams other;
  other.seed = 12345678901ull;
  const TablePlane c = find_table_plane(v.cloud, other);
  EXPECT_LT(angle_deg(a.coefficients.head<3>(), c.coefficients.head<3>()), 0.2);
}

// A sphere seen from the side has no plane, but any 2 cm-thick slice of it holds a share of
// its points of about 2 cm / radius (a cap facing up-and-towards the camera, the worst case):
// for a small ball that passes min_inlier_fraction (5 %). A ball of 0.7 m radius (2.9 %) does
// not: every RANSAC plane fails the tilt or the inlier test.
TEST(TablePlane, NoPlaneInASpheresPoints) {
  Scene scene;
  Object ball;
  ball.id = "ball";
  ball.shape = ShapeType::kSphere;
  ball.radius = 0.7;
  ball.position = {2.5, 0, 1};
  scene.objects.push_back(ball);
  const PointCloud cloud =
      pileplan::test::to_point_cloud(render_depth(scene, look_at({0, 0, 1}, {1, 0, 1})));
  ASSERT_GT(cloud.finite_count(), 10000u);
  try {
    find_table_plane(cloud);
    FAIL() << "a plane was found in a sphere";
  } catch (const pileplan::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no table plane"), std::string::npos) << e.what();
  }
}

TEST(TablePlane, EmptyOrInvalidInputThrows) {
  EXPECT_THROW(find_table_plane(PointCloud{}), pileplan::Error);
  PointCloud nan;
  nan.width = 4;
  nan.height = 2;
  nan.points.assign(8, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_THROW(find_table_plane(nan), pileplan::Error);
  const View v = fig3a();
  TablePlaneParams bad;
  bad.distance_threshold = 0;
  EXPECT_THROW(find_table_plane(v.cloud, bad), pileplan::Error);
  bad = {};
  bad.max_planes = 0;
  EXPECT_THROW(find_table_plane(v.cloud, bad), pileplan::Error);
  EXPECT_THROW(find_table_plane(v.cloud, {}, Eigen::Vector3d::Zero()), pileplan::Error);
  // A tilt limit the table cannot meet: camera pitched ~37° down, limit 20°.
  bad = {};
  bad.max_tilt_deg = 20;
  EXPECT_THROW(find_table_plane(v.cloud, bad), pileplan::Error);
}
