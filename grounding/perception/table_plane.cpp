// The table plane: RANSAC (PCL's RandomSampleConsensus with SampleConsensusModelPlane) on a
// voxel-downsampled copy, then a least-squares refit and the inliers at full resolution.
//
// Determinism: PCL's sample-consensus models draw their samples from their own boost::mt19937
// (`rng_alg_`), seeded in the constructor with 12345 unless `random` is true (then with the
// time); std::rand is not used. RANSAC runs serially unless setNumberOfThreads asks for OpenMP.
// SeededPlaneModel re-seeds that generator from TablePlaneParams::seed, so the result is a
// function of the cloud, the parameters and the seed.
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/table_plane.h"

namespace pileplan::grounding {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

class SeededPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  SeededPlaneModel(const PclCloud::ConstPtr& cloud, const pcl::Indices& indices, std::uint64_t seed)
      : pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, indices, false) {
    // rng_gen_ holds a reference to rng_alg_, so re-seeding here takes effect.
    rng_alg_.seed(static_cast<std::uint32_t>(seed ^ (seed >> 32)));
  }
};

bool finite(const Eigen::Vector3f& p) {
  return p.allFinite();
}

// Plane n·p + d = 0 fitted by least squares (smallest eigenvector of the covariance).
Eigen::Vector4d fit_plane(const std::vector<Eigen::Vector3f>& points,
                          const std::vector<std::size_t>& indices) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : indices) mean += points[i].cast<double>();
  mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : indices) {
    const Eigen::Vector3d q = points[i].cast<double>() - mean;
    cov.noalias() += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  return {n.x(), n.y(), n.z(), -n.dot(mean)};
}

std::vector<std::size_t> plane_inliers(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<std::size_t>& finite_indices,
                                       const Eigen::Vector4d& plane, double threshold) {
  const Eigen::Vector3f n = plane.head<3>().cast<float>();
  const auto d = static_cast<float>(plane[3]);
  const auto t = static_cast<float>(threshold);
  std::vector<std::size_t> inliers;
  for (std::size_t i : finite_indices) {
    if (std::abs(n.dot(points[i]) + d) <= t) inliers.push_back(i);
  }
  return inliers;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull, counter-clockwise. Points strictly inside the octagon of the extremes in
// x, y, x+y, x−y cannot be hull vertices and are dropped first (Akl–Toussaint), so that the
// sort runs on a few points instead of every table inlier.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  if (pts.size() > 64) {
    const std::array<Eigen::Vector2d, 4> dirs = {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                                                 Eigen::Vector2d(0, 1), Eigen::Vector2d(-1, 1)};
    std::array<Eigen::Vector2d, 8> ext;
    ext.fill(pts.front());
    std::array<double, 8> best;
    best.fill(-std::numeric_limits<double>::infinity());
    for (const auto& p : pts) {
      for (int k = 0; k < 4; ++k) {
        const double s = dirs[k].dot(p);
        if (s > best[k]) best[k] = s, ext[k] = p;
        if (-s > best[k + 4]) best[k + 4] = -s, ext[k + 4] = p;
      }
    }
    // Octagon in counter-clockwise order: +x, +x+y, +y, −x+y, −x, −x−y, −y, +x−y.
    const std::array<Eigen::Vector2d, 8> oct = {ext[0], ext[1], ext[2], ext[3],
                                                ext[4], ext[5], ext[6], ext[7]};
    std::erase_if(pts, [&](const Eigen::Vector2d& p) {
      for (int k = 0; k < 8; ++k) {
        const auto& a = oct[k];
        const auto& b = oct[(k + 1) % 8];
        // Coinciding extremes (a corner that is extreme in two directions) make no edge.
        if (a != b && cross(a, b, p) <= 0) return false;
      }
      return true;
    });
  }
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

struct Rectangle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Zero();  // along the rectangle's own x, y
  double angle = 0;                                // of its x axis from the world x axis
};

// Minimum-area enclosing rectangle: one side lies on a hull edge (Freeman & Shapira), so every
// edge direction is tried. The angle is brought into (−45°, 45°] so that the table's x axis is
// the one closest to the world x axis (the viewing direction).
Rectangle min_area_rectangle(const std::vector<Eigen::Vector2d>& hull) {
  Rectangle best;
  double best_area = std::numeric_limits<double>::infinity();
  const std::size_t n = hull.size();
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector2d e = hull[(i + 1) % n] - hull[i];
    if (n > 1 && e.norm() < 1e-12) continue;
    const Eigen::Vector2d u = n > 1 ? e.normalized() : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d v(-u.y(), u.x());
    double lo_u = std::numeric_limits<double>::infinity(), hi_u = -lo_u, lo_v = lo_u, hi_v = -lo_u;
    for (const auto& p : hull) {
      lo_u = std::min(lo_u, u.dot(p)), hi_u = std::max(hi_u, u.dot(p));
      lo_v = std::min(lo_v, v.dot(p)), hi_v = std::max(hi_v, v.dot(p));
    }
    const double area = (hi_u - lo_u) * (hi_v - lo_v);
    if (area < best_area) {
      best_area = area;
      best.centre = u * (lo_u + hi_u) / 2 + v * (lo_v + hi_v) / 2;
      best.size = {hi_u - lo_u, hi_v - lo_v};
      best.angle = std::atan2(u.y(), u.x());
    }
    if (n == 1) break;
  }
  constexpr double kQuarter = std::numbers::pi / 2;
  while (best.angle > kQuarter / 2) best.angle -= kQuarter, std::swap(best.size.x(), best.size.y());
  while (best.angle <= -kQuarter / 2) {
    best.angle += kQuarter, std::swap(best.size.x(), best.size.y());
  }
  return best;
}

void check_params(const TablePlaneParams& p) {
  auto bad = [](const std::string& what) { throw Error("find_table_plane: " + what); };
  if (!(p.distance_threshold > 0) || !std::isfinite(p.distance_threshold)) {
    bad("distance_threshold must be positive");
  }
  if (p.max_iterations < 1) bad("max_iterations must be at least 1");
  if (!(p.downsample_voxel >= 0) || !std::isfinite(p.downsample_voxel)) {
    bad("downsample_voxel must be >= 0");
  }
  if (!(p.max_tilt_deg >= 0 && p.max_tilt_deg <= 180)) bad("max_tilt_deg must be in [0, 180]");
  if (p.max_planes < 1) bad("max_planes must be at least 1");
  if (!(p.min_inlier_fraction >= 0 && p.min_inlier_fraction <= 1)) {
    bad("min_inlier_fraction must be in [0, 1]");
  }
  if (!(p.thickness > 0) || !std::isfinite(p.thickness)) bad("thickness must be positive");
}

}  // namespace

TablePlane find_table_plane(const PointCloud& cloud, const TablePlaneParams& params,
                            const std::optional<Eigen::Vector3d>& up_in_cloud) {
  check_params(params);
  if (up_in_cloud && (!up_in_cloud->allFinite() || up_in_cloud->norm() < 1e-12)) {
    throw Error("find_table_plane: the up direction must be finite and non-zero");
  }
  const Eigen::Vector3d hint = up_in_cloud ? up_in_cloud->normalized() : Eigen::Vector3d(0, -1, 0);

  std::vector<std::size_t> finite_indices;
  finite_indices.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (finite(cloud.points[i])) finite_indices.push_back(i);
  }
  if (finite_indices.size() < 3) {
    throw Error("no table plane found: the cloud has fewer than 3 finite points");
  }

  // RANSAC on a voxel-downsampled copy: the cost per hypothesis falls with the point count,
  // and the far, sparse part of the table weighs as much as the near, dense part.
  auto full = std::make_shared<PclCloud>();
  full->reserve(finite_indices.size());
  for (std::size_t i : finite_indices) {
    const auto& p = cloud.points[i];
    full->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  PclCloud::Ptr sampled = full;
  if (params.downsample_voxel > 0) {
    sampled = std::make_shared<PclCloud>();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(full);
    const auto leaf = static_cast<float>(params.downsample_voxel);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(*sampled);
  }

  const double cos_tilt = std::cos(params.max_tilt_deg * std::numbers::pi / 180);
  const auto min_inliers = static_cast<std::size_t>(
      std::ceil(params.min_inlier_fraction * static_cast<double>(finite_indices.size())));
  pcl::Indices remaining(sampled->size());
  for (std::size_t i = 0; i < remaining.size(); ++i) remaining[i] = static_cast<pcl::index_t>(i);

  for (int attempt = 0; attempt < params.max_planes && remaining.size() >= 3; ++attempt) {
    auto model = std::make_shared<SeededPlaneModel>(sampled, remaining, params.seed);
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.distance_threshold);
    ransac.setMaxIterations(params.max_iterations);
    if (!ransac.computeModel()) break;
    pcl::Indices sampled_inliers;
    ransac.getInliers(sampled_inliers);
    if (sampled_inliers.size() < 3) break;

    // Least-squares refit on the full-resolution inliers of the RANSAC plane, then the final
    // inliers of the refitted plane.
    Eigen::VectorXf c;
    ransac.getModelCoefficients(c);
    Eigen::Vector4d plane(c[0], c[1], c[2], c[3]);
    plane /= plane.head<3>().norm();
    auto inliers = plane_inliers(cloud.points, finite_indices, plane, params.distance_threshold);
    if (inliers.size() >= 3) {
      plane = fit_plane(cloud.points, inliers);
      inliers = plane_inliers(cloud.points, finite_indices, plane, params.distance_threshold);
    }

    // Orientation: towards the given up, or, in the camera frame, towards the camera (the
    // origin, d > 0). The tilt test is then signed, so that a wall behind the table (whose
    // camera-facing normal points down in the image) fails it whatever the camera's pitch.
    if (up_in_cloud ? plane.head<3>().dot(hint) < 0 : plane[3] < 0) plane = -plane;
    const bool level = plane.head<3>().dot(hint) >= cos_tilt;
    if (level && inliers.size() >= min_inliers && inliers.size() >= 3) {
      TablePlane result;
      result.coefficients = plane;
      result.inliers = std::move(inliers);

      // World frame: z = n, origin below the inliers' centroid, x = the viewing direction
      // (cloud z) on the plane, or cloud x when the view is along the normal (a cloud already
      // in a z-up world frame).
      const Eigen::Vector3d n = plane.head<3>();
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (std::size_t i : result.inliers) centroid += cloud.points[i].cast<double>();
      centroid /= static_cast<double>(result.inliers.size());
      const Eigen::Vector3d origin = centroid - (n.dot(centroid) + plane[3]) * n;
      Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - n.z() * n;
      if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitX() - n.x() * n;
      x.normalize();
      Eigen::Matrix3d axes;  // columns: world axes in the cloud frame
      axes << x, n.cross(x), n;
      result.world_from_cloud.linear() = axes.transpose();
      result.world_from_cloud.translation() = -axes.transpose() * origin;

      std::vector<Eigen::Vector2d> xy;
      xy.reserve(result.inliers.size());
      for (std::size_t i : result.inliers) {
        xy.push_back((result.world_from_cloud * cloud.points[i].cast<double>()).head<2>());
      }
      const Rectangle rect = min_area_rectangle(convex_hull(std::move(xy)));
      Object& table = result.table;
      table.id = "table";
      table.shape = ShapeType::kBox;
      table.is_static = true;
      // A degenerate footprint (collinear inliers) still gives a valid box.
      table.extents = {std::max(rect.size.x(), 1e-3), std::max(rect.size.y(), 1e-3),
                       params.thickness};
      table.position = {rect.centre.x(), rect.centre.y(), -params.thickness / 2};
      table.orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(rect.angle, Eigen::Vector3d::UnitZ()));
      return result;
    }

    // Not the table: take this plane's points out and look for the next largest.
    std::vector<char> taken(sampled->size(), 0);
    for (auto i : sampled_inliers) taken[static_cast<std::size_t>(i)] = 1;
    std::erase_if(remaining, [&](pcl::index_t i) { return taken[static_cast<std::size_t>(i)]; });
  }
  throw Error("no table plane found: no plane with at least " + std::to_string(min_inliers) +
              " inliers within " + std::to_string(params.max_tilt_deg) + " deg of up");
}

}  // namespace pileplan::grounding
