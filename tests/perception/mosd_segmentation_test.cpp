// Table plane and segmentation on real Kinect clouds of the modified Object Segmentation Database
// (tests/data/pointclouds/mosd, NOTICE there): stacked boxes (learn17–24) and cylindrical
// objects (learn33, learn34). Per cloud: table plane → points more than 8 mm above it → supervoxels
// + LCCP → the 3–8 mm band attached → score against the labels (label / 10 = k, k >= 2 objects).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <set>
#include <string>

#include "../common/test_paths.h"
#include "pileplan/grounding/point_cloud.h"
#include "pileplan/grounding/segmentation.h"
#include "pileplan/grounding/table_plane.h"

using namespace pileplan::grounding;

namespace {

PointCloud load_mosd(const std::string& name) {
  return load_point_cloud(pileplan::test::data_path("pointclouds/mosd/" + name + ".pcd"));
}

bool is_table_label(std::uint32_t l) {
  return l >= 1 && l <= 9;
}

// Stage times as processor time of this (single-threaded) process: on a shared machine the
// wall clock mostly measures the other jobs.
struct Stopwatch {
  std::clock_t start = std::clock();
  double ms() const { return 1e3 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC; }
};

double signed_height(const TablePlane& t, const Eigen::Vector3f& p) {
  return t.coefficients.head<3>().dot(p.cast<double>()) + t.coefficients[3];
}

}  // namespace

// The plane found is the one of the points labelled "table": its normal agrees with a
// least-squares fit to them, nearly all of them are inliers and the inliers are nearly all
// theirs; the normal faces the camera and points up the image; the world frame puts them at
// z ≈ 0, inside the table box's footprint. One cloud per table/camera set-up in the data.
TEST(TablePlane, MosdFitsTheLabelledTable) {
  for (const char* name : {"learn17", "learn33"}) {
    SCOPED_TRACE(name);
    const PointCloud cloud = load_mosd(name);
    const Stopwatch watch;
    const TablePlane table = find_table_plane(cloud);
    const double t_table = watch.ms();

    std::vector<std::size_t> labelled;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (cloud.points[i].allFinite() && is_table_label(cloud.labels[i])) {
        labelled.push_back(i);
        mean += cloud.points[i].cast<double>();
      }
    }
    ASSERT_GT(labelled.size(), 100000u);
    mean /= static_cast<double>(labelled.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i : labelled) {
      const Eigen::Vector3d q = cloud.points[i].cast<double>() - mean;
      cov += q * q.transpose();
    }
    const Eigen::Vector3d fit =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
    const Eigen::Vector3d n = table.coefficients.head<3>();
    const double angle_deg =
        std::acos(std::min(1.0, std::abs(n.dot(fit)))) * 180 / std::numbers::pi;
    EXPECT_LT(angle_deg, 1.0);
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    EXPECT_GT(table.coefficients[3], 0) << "normal towards the camera";
    EXPECT_GT(-n.y(), 0.5) << "normal up the image";

    const std::set<std::size_t> inliers(table.inliers.begin(), table.inliers.end());
    std::size_t labelled_inliers = 0, inside = 0;
    double sum_abs_z = 0;
    const Eigen::Isometry3d to_table_box = table.table.pose().inverse() * table.world_from_cloud;
    for (std::size_t i : labelled) {
      labelled_inliers += inliers.count(i);
      const Eigen::Vector3d w = table.world_from_cloud * cloud.points[i].cast<double>();
      sum_abs_z += std::abs(w.z());
      const Eigen::Vector3d b = to_table_box * cloud.points[i].cast<double>();
      inside += std::abs(b.x()) <= table.table.extents.x() / 2 + 0.01 &&
                std::abs(b.y()) <= table.table.extents.y() / 2 + 0.01;
    }
    const double n_labelled = static_cast<double>(labelled.size());
    EXPECT_GT(labelled_inliers / n_labelled, 0.98);
    EXPECT_GT(labelled_inliers / static_cast<double>(table.inliers.size()), 0.98);
    EXPECT_LT(sum_abs_z / n_labelled, 0.005);
    EXPECT_GT(inside / n_labelled, 0.99);
    EXPECT_EQ(table.table.id, "table");
    EXPECT_TRUE(table.table.is_static);
    EXPECT_NEAR(table.table.position.z() + table.table.extents.z() / 2, 0, 1e-9);
    std::printf(
        "%s: table plane %.1f CPU ms, %zu inliers, %.2f deg from the labelled fit, %.2f x %.2f m\n",
        name, t_table, table.inliers.size(), angle_deg, table.table.extents.x(),
        table.table.extents.y());
  }
}

// The whole chain on the ten clouds. Floors: at least 22 of the 28 objects found (23 with the
// defaults), and in every stacked-box cloud at most one object missed and no two objects sharing
// their best segment with purity < 0.9 (i.e. the stacked boxes come apart). A Euclidean
// clustering, or LCCP without its concavity cut, keeps each stack as one segment and fails.
// What is missed and why: learn18's lower box is seen as two parts on either side of the box on
// it (LCCP cannot join disconnected parts); in learn33/34 the bowl and the mugs are cut at their
// concave insides.
TEST(MosdSegmentation, TablePlaneCandidatesSegmentsScore) {
  struct Case {
    const char* name;
    bool stacked_boxes;
  };
  const Case cases[] = {{"learn17", true},  {"learn18", true}, {"learn19", true}, {"learn20", true},
                        {"learn21", true},  {"learn22", true}, {"learn23", true}, {"learn24", true},
                        {"learn33", false}, {"learn34", false}};
  std::size_t total_objects = 0, total_found = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Stopwatch watch;
    const PointCloud cloud = load_mosd(c.name);
    const double t_load = watch.ms();
    ASSERT_TRUE(cloud.has_labels());

    watch = {};
    const TablePlane table = find_table_plane(cloud);
    const double t_table = watch.ms();

    std::vector<std::size_t> candidates, near;
    std::vector<int> truth(cloud.size(), -1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.points[i].allFinite()) continue;
      truth[i] = mosd_object_label(cloud.labels[i]);
      const double h = signed_height(table, cloud.points[i]);
      if (h > 0.008 && h <= 1.0) {
        candidates.push_back(i);
      } else if (h > 0.003 && h <= 0.008) {
        near.push_back(i);
      }
    }

    watch = {};
    std::vector<Segment> segments = segment_objects(cloud, candidates);
    const double t_segment = watch.ms();
    watch = {};
    attach_near_points(cloud, segments, near);
    const double t_attach = watch.ms();

    const SegmentationScore score = score_segmentation(truth, segments);
    total_objects += score.objects.size();
    total_found += score.found;
    std::printf(
        "%s: %zu objects, %zu found, %zu segments; %zu candidates; CPU ms: load %.0f, table "
        "%.1f, segment %.1f, attach %.1f\n",
        c.name, score.objects.size(), score.found, segments.size(), candidates.size(), t_load,
        t_table, t_segment, t_attach);
    for (const auto& o : score.objects) {
      std::printf("  object %d: %zu points, coverage %.3f, purity %.3f%s\n", o.object, o.points,
                  o.coverage, o.purity, o.found ? "" : "  (missed)");
    }

    ASSERT_GE(score.objects.size(), 2u);
    if (c.stacked_boxes) {
      EXPECT_GE(score.found + 1, score.objects.size());
      for (std::size_t a = 0; a < score.objects.size(); ++a) {
        EXPECT_GE(score.objects[a].purity, 0.9) << "object " << score.objects[a].object;
        for (std::size_t b = a + 1; b < score.objects.size(); ++b) {
          EXPECT_NE(score.objects[a].segment, score.objects[b].segment)
              << "objects " << score.objects[a].object << " and " << score.objects[b].object
              << " in one segment";
        }
      }
    }
  }
  std::printf("mOSD: %zu of %zu objects found\n", total_found, total_objects);
  EXPECT_EQ(total_objects, 28u);
  EXPECT_GE(total_found, 22u);
}
