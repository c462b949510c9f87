// The simulated depth camera: geometry of the ray casting, the noise model, determinism.
#include "pileplan/grounding/depth_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "../common/test_paths.h"
#include "pileplan/error.h"

using namespace pileplan::grounding;

namespace {

constexpr double kPi = 3.14159265358979323846;

Object box(const std::string& id, Eigen::Vector3d extents, Eigen::Vector3d position) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kBox;
  o.extents = extents;
  o.position = position;
  return o;
}

Object cylinder(const std::string& id, double r, double h, Eigen::Vector3d position,
                Eigen::Quaterniond q = Eigen::Quaterniond::Identity()) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kCylinder;
  o.radius = r;
  o.height = h;
  o.position = position;
  o.orientation = q;
  return o;
}

Object sphere(const std::string& id, double r, Eigen::Vector3d position) {
  Object o;
  o.id = id;
  o.shape = ShapeType::kSphere;
  o.radius = r;
  o.position = position;
  return o;
}

// A small camera whose centre pixel (50, 40) lies exactly on the optical axis.
CameraIntrinsics small_camera() {
  CameraIntrinsics k;
  k.width = 101;
  k.height = 81;
  k.fx = k.fy = 100;
  k.cx = 50;
  k.cy = 40;
  return k;
}

DepthNoise ideal() {
  DepthNoise n;
  n.enabled = false;
  return n;
}

// Signed distance from p (world) to the surface of the object.
double surface_distance(const Object& o, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d p = o.pose().inverse() * p_world;
  switch (o.shape) {
    case ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - o.extents / 2;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - o.radius, std::abs(p.z()) - o.height / 2);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kSphere:
      return p.norm() - o.radius;
  }
  return 0;
}

}  // namespace

TEST(LookAt, TargetOnOpticalAxisAndImageUpIsWorldUp) {
  const Eigen::Vector3d eye(0.1, -0.2, 1.5), target(0.7, 0.1, 0.8);
  const Eigen::Isometry3d pose = look_at(eye, target);
  const Eigen::Vector3d t_cam = pose.inverse() * target;
  EXPECT_NEAR(t_cam.x(), 0, 1e-12);
  EXPECT_NEAR(t_cam.y(), 0, 1e-12);
  EXPECT_NEAR(t_cam.z(), (target - eye).norm(), 1e-12);
  EXPECT_NEAR(pose.linear().determinant(), 1, 1e-12);
  EXPECT_LT(pose.linear().col(1).z(), 0);           // camera y (down) points down in the world
  EXPECT_NEAR(pose.linear().col(0).z(), 0, 1e-12);  // x (right) stays horizontal
}

TEST(LookAt, StraightDownPutsWorldXAtTheTopOfTheImage) {
  const Eigen::Isometry3d pose = look_at({0, 0, 1}, {0, 0, 0});
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(pose.linear().col(1).isApprox(Eigen::Vector3d(-1, 0, 0)));  // y down = −x world
  EXPECT_THROW(look_at({1, 2, 3}, {1, 2, 3}), pileplan::Error);
  EXPECT_THROW(look_at({0, 0, 0}, {1, 0, 0}, {0, 0, 0}), pileplan::Error);
  EXPECT_THROW(look_at({0, 0, NAN}, {1, 0, 0}), pileplan::Error);
}

TEST(DepthCamera, BoxFromAboveGivesHeightMinusTopAndItsLabel) {
  Scene s;
  s.objects.push_back(box("far", {0.1, 0.1, 0.1}, {5, 5, 0.05}));  // out of view
  s.objects.push_back(box("box", {0.2, 0.296, 0.25}, {0.3, -0.1, 0.125}));
  const auto k = small_camera();
  const LabelledCloud c = render_depth(s, look_at({0.3, -0.1, 1.0}, {0.3, -0.1, 0}), k, ideal());
  ASSERT_EQ(c.width, 101);
  ASSERT_EQ(c.height, 81);
  ASSERT_EQ(c.points.size(), 101u * 81u);
  EXPECT_EQ(c.label(50, 40), 1);
  EXPECT_NEAR(c.at(50, 40).z(), 1.0 - 0.25, 1e-6);
  EXPECT_NEAR(c.at(50, 40).x(), 0, 1e-7);
  // The top face spans ±0.1 m along world x (image rows) and ±0.148 m along world y (columns)
  // at depth 0.75: 13.3 and 19.7 pixels from the centre.
  EXPECT_EQ(c.label(50, 40 - 13), 1);
  EXPECT_EQ(c.label(50, 40 - 14), -1);
  EXPECT_EQ(c.label(50 + 19, 40), 1);
  EXPECT_EQ(c.label(50 + 20, 40), -1);
  EXPECT_EQ(c.label(50 - 20, 40), -1);
  // Every hit lies on the top face at depth 0.75; everything else is NaN with label −1.
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      if (c.label(u, v) == 1) {
        EXPECT_NEAR(c.at(u, v).z(), 0.75, 1e-6);
      } else {
        EXPECT_EQ(c.label(u, v), -1);
        EXPECT_TRUE(std::isnan(c.at(u, v).x()) && std::isnan(c.at(u, v).z()));
      }
    }
  const std::size_t expected = 27 * 39;  // rows |dv| <= 13, columns |du| <= 19
  EXPECT_EQ(c.hit_count(), expected);
}

TEST(DepthCamera, NearestObjectWins) {
  Scene s;
  s.objects.push_back(box("back", {1.0, 1.0, 0.1}, {0, 0, 0.05}));  // top at 0.1
  s.objects.push_back(box("front", {0.1, 0.1, 0.1}, {0, 0, 0.4}));  // top at 0.45, floating
  s.objects.push_back(sphere("hidden", 0.03, {0, 0, 0.2}));         // between, fully hidden
  const LabelledCloud c = render_depth(s, look_at({0, 0, 1}, {0, 0, 0}), small_camera(), ideal());
  EXPECT_EQ(c.label(50, 40), 1);
  EXPECT_NEAR(c.at(50, 40).z(), 0.55, 1e-6);
  EXPECT_EQ(c.label(50, 40 + 20), 0);
  EXPECT_NEAR(c.at(50, 40 + 20).z(), 0.9, 1e-6);
  for (int l : c.labels) EXPECT_NE(l, 2);
  // Object order does not matter: swap them.
  std::swap(s.objects[0], s.objects[1]);
  const LabelledCloud d = render_depth(s, look_at({0, 0, 1}, {0, 0, 0}), small_camera(), ideal());
  EXPECT_EQ(d.label(50, 40), 0);
  EXPECT_NEAR(d.at(50, 40).z(), 0.55, 1e-6);
}

TEST(DepthCamera, SphereSilhouetteRadiusIsFocalTimesRadiusOverDistance) {
  Scene s;
  const double r = 0.1, d = 1.0;
  s.objects.push_back(sphere("ball", r, {d, 0, 0.5}));
  CameraIntrinsics k;
  k.width = 201;
  k.height = 201;
  k.fx = k.fy = 300;
  k.cx = k.cy = 100;
  const LabelledCloud c = render_depth(s, look_at({0, 0, 0.5}, {d, 0, 0.5}), k, ideal());
  EXPECT_NEAR(c.at(100, 100).z(), d - r, 1e-6);
  const double radius_px = std::sqrt(c.hit_count() / kPi);
  EXPECT_NEAR(radius_px, k.fx * r / d, 0.02 * k.fx * r / d);
  // Exactly: the silhouette's image radius is f r / sqrt(d² − r²).
  EXPECT_NEAR(radius_px, k.fx * r / std::sqrt(d * d - r * r), 0.3);
  // Hits lie on the sphere.
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      if (c.label(u, v) == 0) {
        const Eigen::Vector3d p = c.camera_in_world * c.at(u, v).cast<double>();
        EXPECT_NEAR(surface_distance(s.objects[0], p), 0, 1e-6);
      }
}

TEST(DepthCamera, LyingCylinderSideAndCap) {
  Scene s;
  // Axis along world x: rotate local z onto x.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  s.objects.push_back(cylinder("can", 0.05, 0.3, {0, 0, 0.05}, q));
  const auto k = small_camera();
  const LabelledCloud c = render_depth(s, look_at({0, 0, 1}, {0, 0, 0}), k, ideal());
  EXPECT_NEAR(c.at(50, 40).z(), 0.9, 1e-6);
  // Along the axis (image rows, world x) the top line spans ±0.15 m at depth 0.9: ±16.7 px.
  EXPECT_EQ(c.label(50, 40 - 16), 0);
  EXPECT_EQ(c.label(50, 40 + 16), 0);
  EXPECT_EQ(c.label(50, 40 - 17), -1);
  EXPECT_NEAR(c.at(50, 40 - 16).z(), 0.9, 1e-6);
  // Across the axis the surface curves away: depth grows with the column offset, hits lie on
  // the side, and the silhouette half-width is f r / sqrt(d² − r²) for d = 0.95: 5.27 px.
  EXPECT_GT(c.at(53, 40).z(), c.at(51, 40).z());
  EXPECT_EQ(c.label(55, 40), 0);
  EXPECT_EQ(c.label(56, 40), -1);
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (c.labels[i] == 0) {
      const Eigen::Vector3d p = c.camera_in_world * c.points[i].cast<double>();
      EXPECT_NEAR(surface_distance(s.objects[0], p), 0, 1e-6);
    }
  // Seen along its axis from 1 m away, the cap is a disc at depth 1 − h/2.
  const LabelledCloud e = render_depth(s, look_at({1.0, 0, 0.05}, {0, 0, 0.05}), k, ideal());
  EXPECT_NEAR(e.at(50, 40).z(), 0.85, 1e-6);
  const double radius_px = std::sqrt(e.hit_count() / kPi);
  EXPECT_NEAR(radius_px, k.fx * 0.05 / 0.85, 0.3);
}

TEST(DepthCamera, StandingCylinderFromTheSide) {
  Scene s;
  s.objects.push_back(cylinder("cup", 0.04, 0.1, {0.6, 0, 0.05}));
  const LabelledCloud c =
      render_depth(s, look_at({0, 0, 0.05}, {0.6, 0, 0.05}), small_camera(), ideal());
  EXPECT_NEAR(c.at(50, 40).z(), 0.56, 1e-6);
  // Height 0.1 m at depth ~0.56–0.6: about ±8.5 rows; the rim row beyond that is empty.
  EXPECT_EQ(c.label(50, 40 + 8), 0);
  EXPECT_EQ(c.label(50, 40 + 10), -1);
}

TEST(DepthCamera, NoiseStatisticsFollowTheModel) {
  // σ(z) = 1.2 mm + 1.9 mm/m² (z − 0.4 m)², written out here rather than taken from DepthNoise.
  for (const auto& [depth, sigma] : {std::pair{1.0, 0.001884}, std::pair{2.0, 0.006064}}) {
    Scene s;
    s.objects.push_back(box("floor", {20, 20, 0.1}, {0, 0, -0.05}));
    CameraIntrinsics k;
    k.width = 160;
    k.height = 120;
    k.fx = k.fy = 130;
    k.cx = 79.5;
    k.cy = 59.5;
    DepthNoise n;
    n.quantisation = 0;
    const LabelledCloud c = render_depth(s, look_at({0, 0, depth}, {0, 0, 0}), k, n);
    ASSERT_EQ(c.hit_count(), c.points.size());
    double sum = 0, sum2 = 0;
    for (const auto& p : c.points) {
      sum += p.z() - depth;
      sum2 += (p.z() - depth) * (p.z() - depth);
    }
    const double count = static_cast<double>(c.points.size());
    const double mean = sum / count;
    const double sd = std::sqrt(sum2 / count - mean * mean);
    EXPECT_NEAR(n.sigma(depth), sigma, 1e-12);
    EXPECT_NEAR(sd, sigma, 0.2 * sigma) << "depth " << depth;
    EXPECT_NEAR(sd, sigma, 0.03 * sigma) << "depth " << depth;  // 19200 samples: ~0.5 %
    EXPECT_NEAR(mean, 0, 5 * sigma / std::sqrt(count)) << "depth " << depth;
    // The noise moves points along their rays: x/z and y/z stay those of the pixel.
    const auto& p = c.at(10, 20);
    EXPECT_NEAR(p.x() / p.z(), (10 - k.cx) / k.fx, 1e-6);
    EXPECT_NEAR(p.y() / p.z(), (20 - k.cy) / k.fy, 1e-6);
  }
}

TEST(DepthCamera, DepthIsQuantisedToOneMillimetre) {
  Scene s;
  s.objects.push_back(sphere("ball", 0.3, {1.2, 0, 0}));
  const LabelledCloud c = render_depth(s, look_at({0, 0, 0}, {1, 0, 0}), small_camera());
  ASSERT_GT(c.hit_count(), 1000u);
  std::set<long> levels;
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (c.labels[i] >= 0) {
      const double mm = c.points[i].z() * 1000.0;
      EXPECT_NEAR(mm, std::round(mm), 1e-3);
      levels.insert(std::lround(mm));
    }
  EXPECT_GT(levels.size(), 50u);  // a curved surface covers many levels
}

TEST(DepthCamera, SameSeedSameCloudOtherSeedOtherCloud) {
  Scene s;
  s.objects.push_back(box("floor", {2, 2, 0.1}, {0, 0, -0.05}));
  s.objects.push_back(sphere("ball", 0.1, {0, 0, 0.1}));
  const Eigen::Isometry3d pose = look_at({-0.5, 0.2, 1.0}, {0, 0, 0});
  DepthNoise n;
  const LabelledCloud a = render_depth(s, pose, small_camera(), n);
  const LabelledCloud b = render_depth(s, pose, small_camera(), n);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof a.points[0]), 0);
  EXPECT_EQ(a.labels, b.labels);
  n.seed = 2;
  const LabelledCloud d = render_depth(s, pose, small_camera(), n);
  EXPECT_EQ(a.labels, d.labels);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.labels[i] >= 0 && a.points[i].z() != d.points[i].z()) ++differ;
  EXPECT_GT(differ, a.hit_count() / 2);
}

TEST(DepthCamera, RejectsInvalidParameters) {
  Scene s;
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  CameraIntrinsics k;
  k.width = 0;
  EXPECT_THROW(render_depth(s, pose, k), pileplan::Error);
  k = {};
  k.fx = -1;
  EXPECT_THROW(render_depth(s, pose, k), pileplan::Error);
  k = {};
  k.cy = NAN;
  EXPECT_THROW(render_depth(s, pose, k), pileplan::Error);
  DepthNoise n;
  n.sigma0 = -0.001;
  EXPECT_THROW(render_depth(s, pose, {}, n), pileplan::Error);
  n = {};
  n.quantisation = -1;
  EXPECT_THROW(render_depth(s, pose, {}, n), pileplan::Error);
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2;
  EXPECT_THROW(render_depth(s, scaled), pileplan::Error);
}

TEST(DepthCamera, Fig1CoffeeFiltersPointsLieOnTheirObjects) {
  const Scene s =
      load_scene(pileplan::test::source_path("examples/scenes/fig1_coffee_filters.json"));
  // 1 m in front of the pile (the robot's side, −x) and 0.6 m above the table top.
  const Eigen::Vector3d target(0.6, -0.05, 0.9);
  const Eigen::Isometry3d pose = look_at(target + Eigen::Vector3d(-0.8, 0, 0.6), target);
  const DepthNoise n;
  const LabelledCloud c = render_depth(s, pose, {}, n);
  std::vector<int> per_object(s.objects.size(), 0);
  std::size_t within3 = 0, hits = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const int l = c.labels[i];
    if (l < 0) continue;
    ++hits;
    ++per_object[l];
    const Eigen::Vector3d p_cam = c.points[i].cast<double>();
    const Eigen::Vector3d p = c.camera_in_world * p_cam;
    // A depth error e moves the point by e·|ray| along its ray, at most that from the surface.
    const double ray_len = p_cam.norm() / p_cam.z();
    const double tol3 = (3 * n.sigma(p_cam.z()) + n.quantisation / 2) * ray_len + 1e-5;
    const double dist = std::abs(surface_distance(s.objects[l], p));
    if (dist <= tol3) ++within3;
    EXPECT_LE(dist, 2 * tol3) << s.objects[l].id;
  }
  // 3σ holds for 99.7 % of a Gaussian; allow for the tail.
  EXPECT_GE(static_cast<double>(within3), 0.99 * hits);
  for (const char* id : {"table", "filters", "container", "box_1", "box_2", "cup"})
    EXPECT_GT(per_object[s.find(id)], 200) << id;
  EXPECT_EQ(per_object[s.find("sugar")], 0);  // hidden behind box_2
}

TEST(DepthCamera, RotatedBoxSeenFromAboveIsADiamond) {
  Scene s;
  Object b = box("box", {0.2, 0.2, 0.1}, {0, 0, 0.05});
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()));
  s.objects.push_back(b);
  const LabelledCloud c = render_depth(s, look_at({0, 0, 1}, {0, 0, 0}), small_camera(), ideal());
  // Half-diagonal 0.1414 m at depth 0.9: 15.7 px along rows and columns, but the corners of the
  // unrotated square (11.1 px in both directions) are outside the diamond.
  EXPECT_EQ(c.label(50 + 15, 40), 0);
  EXPECT_EQ(c.label(50, 40 - 15), 0);
  EXPECT_EQ(c.label(50 + 10, 40 + 10), -1);
  EXPECT_EQ(c.label(50 + 7, 40 + 7), 0);
  EXPECT_NEAR(static_cast<double>(c.hit_count()), 2 * 15.71 * 15.71, 15);  // area of the diamond
}

TEST(DepthCamera, EveryExampleSceneGivesPointsOnTheSurfaceOfTheirObjectOnly) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(pileplan::test::source_path("examples/scenes")))
    if (e.path().extension() == ".json" && !e.path().string().ends_with(".truth.json"))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 10u);
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 131;
  k.cx = 79.5;
  k.cy = 59.5;
  for (const auto& file : files) {
    const Scene s = load_scene(file.string());
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    int movable = 0;
    for (const auto& o : s.objects)
      if (!o.is_static) {
        centre += o.position;
        ++movable;
      }
    ASSERT_GT(movable, 0) << file;
    centre /= movable;
    const LabelledCloud c =
        render_depth(s, look_at(centre + Eigen::Vector3d(-0.8, 0.1, 0.6), centre), k, ideal());
    std::size_t hits = 0;
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const int l = c.labels[i];
      if (l < 0) continue;
      ++hits;
      const Eigen::Vector3d p = c.camera_in_world * c.points[i].cast<double>();
      ASSERT_NEAR(surface_distance(s.objects[l], p), 0, 1e-5) << file << " " << s.objects[l].id;
      // A visible point is never inside another object: the ray would have entered it first.
      for (std::size_t j = 0; j < s.objects.size(); ++j)
        if (static_cast<int>(j) != l) {
          ASSERT_GT(surface_distance(s.objects[j], p), -1e-5)
              << file << ": point of " << s.objects[l].id << " inside " << s.objects[j].id;
        }
    }
    EXPECT_GT(hits, c.points.size() / 20) << file;
  }
}
