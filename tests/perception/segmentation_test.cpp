// Segmentation (supervoxels + LCCP) on simulated clouds, attach_near_points, and the scoring.
#include "pileplan/grounding/segmentation.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <string>

#include "../common/simulated_cloud.h"
#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/table_plane.h"

using namespace pileplan::grounding;

namespace {

constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

struct Rendered {
  Scene scene;
  PointCloud cloud;
  std::vector<int> truth;  // object index, -1 for the table and for no hit
};

// A perception test scene (examples/perception/scenes) from the camera its README names.
Rendered render(const std::string& scene_file) {
  Rendered r;
  r.scene = load_scene(pileplan::test::source_path(scene_file));
  const auto camera = look_at({0.1, -0.15, 1.5}, {0.7, 0, 0.82});
  r.cloud = pileplan::test::to_point_cloud(render_depth(r.scene, camera));
  r.truth.assign(r.cloud.size(), -1);
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    const std::uint32_t l = r.cloud.labels[i];
    if (l != kNoHit && !r.scene.objects[l].is_static) r.truth[i] = static_cast<int>(l);
  }
  return r;
}

std::size_t object_count(const Scene& scene) {
  return static_cast<std::size_t>(std::count_if(scene.objects.begin(), scene.objects.end(),
                                                [](const Object& o) { return !o.is_static; }));
}

// The pipeline's selection: candidates more than 8 mm above the table, and the 3–8 mm band that
// attach_near_points gives back to the segments.
struct Split {
  std::vector<std::size_t> candidates, near;
};
Split split_by_height(const PointCloud& cloud, const TablePlane& table) {
  Split s;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    const double h =
        table.coefficients.head<3>().dot(cloud.points[i].cast<double>()) + table.coefficients[3];
    if (h > 0.008 && h <= 1.0) {
      s.candidates.push_back(i);
    } else if (h > 0.003 && h <= 0.008) {
      s.near.push_back(i);
    }
  }
  return s;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Every object of every perception test scene is found (coverage and purity >= 0.9), stacked
// boxes included: LCCP cuts at the concave edge between a box and the box on it.
TEST(Segmentation, PerceptionTestScenesEveryObjectFound) {
  for (const char* name :
       {"s01_single_box", "s02_two_stack", "s03_three_stack", "s04_bridge", "s05_offset_overlap",
        "s06_cylinder_and_box", "s07_lying_cylinder", "s08_sphere_and_box", "s09_cylinder_on_box",
        "s10_yawed_stack", "s11_pile_of_four", "s12_three_shapes"}) {
    SCOPED_TRACE(name);
    const Rendered r = render(std::string("examples/perception/scenes/") + name + ".json");
    const TablePlane table = find_table_plane(r.cloud);
    const Split split = split_by_height(r.cloud, table);
    const auto t0 = std::chrono::steady_clock::now();
    auto segments = segment_objects(r.cloud, split.candidates);
    const double t_segment = ms_since(t0);
    attach_near_points(r.cloud, segments, split.near);
    const SegmentationScore score = score_segmentation(r.truth, segments);
    std::printf("%-22s objects %zu found %zu segments %zu (%zu candidates, %.1f ms):", name,
                object_count(r.scene), score.found, segments.size(), split.candidates.size(),
                t_segment);
    for (const auto& o : score.objects) std::printf(" %.3f/%.3f", o.coverage, o.purity);
    std::printf("\n");
    EXPECT_EQ(score.objects.size(), object_count(r.scene));
    EXPECT_EQ(score.found, object_count(r.scene));
  }
}

namespace {

// A small synthetic cloud: two separate 10 cm boxes' top faces (planar patches 3 mm apart),
// unorganised, in front of a camera at the origin (z ≈ 1 m).
PointCloud two_patches() {
  PointCloud c;
  for (int patch = 0; patch < 2; ++patch) {
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) {
        c.points.emplace_back(
            -0.2f + 0.3f * static_cast<float>(patch) + 0.0025f * static_cast<float>(i),
            0.0025f * static_cast<float>(j), 1.0f);
      }
    }
  }
  c.width = static_cast<int>(c.points.size());
  return c;
}

std::vector<std::size_t> all_indices(const PointCloud& c) {
  std::vector<std::size_t> v(c.size());
  std::iota(v.begin(), v.end(), std::size_t{0});
  return v;
}

}  // namespace

TEST(Segmentation, SeparatePatchesAreSeparateSegmentsOrderedBySmallestIndex) {
  const PointCloud c = two_patches();
  const auto segments = segment_objects(c, all_indices(c));
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].indices.front(), 0u);
  EXPECT_EQ(segments[1].indices.front(), 1600u);
  for (const Segment& s : segments) {
    EXPECT_EQ(s.indices.size(), 1600u);
    EXPECT_TRUE(std::is_sorted(s.indices.begin(), s.indices.end()));
  }
}

TEST(Segmentation, EmptyAndNonFiniteCandidatesGiveNoSegments) {
  const PointCloud c = two_patches();
  EXPECT_TRUE(segment_objects(c, {}).empty());
  PointCloud nan = c;
  for (auto& p : nan.points) p = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(segment_objects(nan, all_indices(nan)).empty());
  // Three points: too few for a supervoxel seed, no segment and no crash.
  EXPECT_TRUE(segment_objects(c, {0, 1, 2}).empty());
}

TEST(Segmentation, SmallSegmentsAreDropped) {
  const PointCloud c = two_patches();
  SegmentationParams p;
  p.min_points = 1601;
  EXPECT_TRUE(segment_objects(c, all_indices(c), p).empty());
  p.min_points = 1600;
  EXPECT_EQ(segment_objects(c, all_indices(c), p).size(), 2u);
}

TEST(Segmentation, BadInputThrows) {
  const PointCloud c = two_patches();
  EXPECT_THROW(segment_objects(c, {c.size()}), pileplan::Error);
  SegmentationParams p;
  p.seed_resolution = p.voxel_resolution;
  EXPECT_THROW(segment_objects(c, all_indices(c), p), pileplan::Error);
  p = {};
  p.voxel_resolution = 0;
  EXPECT_THROW(segment_objects(c, all_indices(c), p), pileplan::Error);
  p = {};
  p.k_factor = 2;
  EXPECT_THROW(segment_objects(c, all_indices(c), p), pileplan::Error);
  PointCloud behind = c;
  behind.points[0].z() = -1;
  EXPECT_THROW(segment_objects(behind, all_indices(behind)), pileplan::Error);
  p = {};
  p.single_camera_transform = false;  // metric voxels: any z is fine
  EXPECT_NO_THROW(segment_objects(behind, all_indices(behind), p));
}

// The same input gives the same segments whatever the order of the candidates and whatever the
// heap looks like (LCCP's own small-segment merging would follow heap addresses).
TEST(Segmentation, DeterministicAcrossCandidateOrderAndHeapState) {
  const Rendered r = render("examples/perception/scenes/s11_pile_of_four.json");
  const TablePlane table = find_table_plane(r.cloud);
  Split split = split_by_height(r.cloud, table);
  const auto first = segment_objects(r.cloud, split.candidates);

  std::vector<std::unique_ptr<char[]>> clutter;  // shifts later allocations
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) clutter.emplace_back(new char[16 + rng() % 4096]);
  std::shuffle(split.candidates.begin(), split.candidates.end(), rng);
  split.candidates.push_back(split.candidates.front());  // a duplicate changes nothing
  const auto second = segment_objects(r.cloud, split.candidates);

  ASSERT_EQ(first.size(), second.size());
  for (std::size_t s = 0; s < first.size(); ++s) EXPECT_EQ(first[s].indices, second[s].indices);
}

// The 3–8 mm band goes back to the segment beside it: coverage of every object rises, and the
// table points that come with it cost little purity.
TEST(Segmentation, AttachNearPointsRestoresTheObjectsBottoms) {
  const Rendered r = render("examples/perception/scenes/s12_three_shapes.json");
  const TablePlane table = find_table_plane(r.cloud);
  const Split split = split_by_height(r.cloud, table);
  auto segments = segment_objects(r.cloud, split.candidates);
  const SegmentationScore before = score_segmentation(r.truth, segments);
  const auto t0 = std::chrono::steady_clock::now();
  attach_near_points(r.cloud, segments, split.near);
  std::printf("attach_near_points: %zu near points, %.2f ms\n", split.near.size(), ms_since(t0));
  const SegmentationScore after = score_segmentation(r.truth, segments);
  ASSERT_EQ(before.objects.size(), after.objects.size());
  double largest_gain = 0;
  for (std::size_t k = 0; k < after.objects.size(); ++k) {
    EXPECT_GE(after.objects[k].coverage, before.objects[k].coverage);
    EXPECT_GT(after.objects[k].purity, 0.95);
    largest_gain = std::max(largest_gain, after.objects[k].coverage - before.objects[k].coverage);
  }
  EXPECT_GT(largest_gain, 0.02);  // the box and the cylinder stand on the table with full faces
  for (const Segment& s : segments) EXPECT_TRUE(std::is_sorted(s.indices.begin(), s.indices.end()));
  for (std::size_t s = 1; s < segments.size(); ++s) {
    EXPECT_LT(segments[s - 1].indices.front(), segments[s].indices.front());
  }
}

TEST(Segmentation, AttachNearPointsRadiusAndDuplicates) {
  PointCloud c;
  c.points = {{0, 0, 1}, {0.1f, 0, 1}, {0.005f, 0, 1}, {0.094f, 0, 1}, {0.05f, 0, 1}};
  c.width = 5;
  std::vector<Segment> segments = {{{0}}, {{1}}};
  attach_near_points(c, segments, {4, 3, 2, 2, 0}, 0.01);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].indices, (std::vector<std::size_t>{0, 2}));  // 0 already in: unchanged
  EXPECT_EQ(segments[1].indices, (std::vector<std::size_t>{1, 3}));  // 4 is 5 cm from both
  EXPECT_THROW(attach_near_points(c, segments, {5}), pileplan::Error);
  EXPECT_THROW(attach_near_points(c, segments, {4}, 0), pileplan::Error);
}

TEST(SegmentationScore, CoveragePurityBestSegmentAndFound) {
  // Object 0: points 0–9; object 3: points 10–14; -1: points 15–19.
  std::vector<int> truth(20, -1);
  for (int i = 0; i < 10; ++i) truth[static_cast<std::size_t>(i)] = 0;
  for (int i = 10; i < 15; ++i) truth[static_cast<std::size_t>(i)] = 3;
  std::vector<Segment> segments(3);
  segments[0].indices = {0, 1};                        // 2 of object 0
  segments[1].indices = {2, 3, 4, 5, 6, 7, 8, 9, 15};  // 8 of object 0 + 1 table
  segments[2].indices = {10, 11, 12, 13, 14};          // all of object 3
  const SegmentationScore s = score_segmentation(truth, segments, 0.8);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].object, 0);
  EXPECT_EQ(s.objects[0].points, 10u);
  EXPECT_EQ(s.objects[0].segment, 1u);
  EXPECT_EQ(s.objects[0].overlap, 8u);
  EXPECT_DOUBLE_EQ(s.objects[0].coverage, 0.8);
  EXPECT_DOUBLE_EQ(s.objects[0].purity, 8.0 / 9.0);  // the table point counts against it
  EXPECT_TRUE(s.objects[0].found);
  EXPECT_EQ(s.objects[1].object, 3);
  EXPECT_EQ(s.objects[1].segment, 2u);
  EXPECT_TRUE(s.objects[1].found);
  EXPECT_EQ(s.found, 2u);
  EXPECT_EQ(score_segmentation(truth, segments, 0.9).found, 1u);  // coverage 0.8 < 0.9
}

TEST(SegmentationScore, TiesGoToTheLowerSegmentAndMissingObjectsScoreZero) {
  const std::vector<int> truth = {1, 1, 2, 2};
  const SegmentationScore tie = score_segmentation(truth, {Segment{{0}}, Segment{{1}}});
  ASSERT_EQ(tie.objects.size(), 2u);
  EXPECT_EQ(tie.objects[0].segment, 0u);
  EXPECT_DOUBLE_EQ(tie.objects[0].coverage, 0.5);
  EXPECT_FALSE(tie.objects[0].found);
  EXPECT_EQ(tie.objects[1].overlap, 0u);
  EXPECT_EQ(tie.objects[1].coverage, 0);
  EXPECT_FALSE(tie.objects[1].found);
  EXPECT_EQ(score_segmentation(truth, {}).found, 0u);
  EXPECT_THROW(score_segmentation(truth, {Segment{{4}}}), pileplan::Error);
}

TEST(SegmentationScore, MosdLabels) {
  EXPECT_EQ(mosd_object_label(0), -1);
  EXPECT_EQ(mosd_object_label(1), -1);
  EXPECT_EQ(mosd_object_label(9), -1);
  EXPECT_EQ(mosd_object_label(10), -1);
  EXPECT_EQ(mosd_object_label(19), -1);
  EXPECT_EQ(mosd_object_label(20), 1);
  EXPECT_EQ(mosd_object_label(31), 2);
  EXPECT_EQ(mosd_object_label(42), 3);
}
