// Fitting one primitive to one segment (see shape_fitting.h).
//
// Pipeline: drop non-finite points; voxel-downsample large segments for RANSAC (sizes are then
// measured on all points, so the voxel size does not shrink them); normals by PCA over a
// radius, oriented to the viewpoint; then box -> sphere -> cylinder, each later model only when
// a cheap normal-based test finds it plausible, stopping at the first model that explains
// accept_ratio of the points. Every candidate is scored the same way (the share of points
// within distance_threshold of the fitted solid's surface whose normal agrees with the
// surface's within kScoreAngleDeg), so that models of different kinds compare fairly.
//
// Determinism: PCL's RandomSampleConsensus draws nothing itself; each SampleConsensusModel
// draws its samples from its own boost::mt19937, seeded with 12345 at construction (time(0)
// only with random = true), and SACSegmentation builds a new model per call and does not let
// us reseed it. So we build the models ourselves and reseed that engine from params.seed and
// the attempt (Seeded below); RANSAC stays single-threaded (its default, threads < 0), voxel
// grid output is sorted by voxel, and the same input and seed give the same output.
#include "pileplan/grounding/shape_fitting.h"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_normal_plane.h>
#include <pcl/sample_consensus/sac_model_parallel_plane.h>
#include <pcl/sample_consensus/sac_model_sphere.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>

#include "pileplan/error.h"

namespace pileplan::grounding {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using NormalCloud = pcl::PointCloud<pcl::Normal>;

// Fewer points than this cannot support any model with its normals.
constexpr std::size_t kMinPoints = 30;
// RANSAC and normals run on at most about this many points (voxel-downsampled); measured: a
// 20 000-point box costs ~4 ms this way against ~60 ms at full resolution.
constexpr std::size_t kMaxFitPoints = 1000;
constexpr double kInitialLeaf = 0.004;  // m, first voxel size tried when downsampling
// An axis within this angle of vertical (or a cylinder axis within it of horizontal) is
// snapped exactly: support analysis reacts to small tilts of resting objects.
constexpr double kSnapDeg = 5;
// Score: a point counts for a model when its normal is within this angle of the surface's.
// Wide enough for normals blurred at edges, narrow enough that a box's faces do not explain a
// cylinder's side (45 degrees between them at the box's edges).
constexpr double kScoreAngleDeg = 25;
// Sizes are taken between these quantiles of the points' coordinates, not their extremes, so
// that a few stray points (segmentation leaks) do not inflate them.
constexpr double kSpanQuantile = 0.003;
// Normals within this angle of a cylinder's axis belong to a cap.
constexpr double kCapAngleDeg = 30;

double rad(double deg) {
  return deg * std::numbers::pi / 180;
}

// boost::mt19937 takes a 32-bit seed; splitmix64 spreads params.seed and the attempt over it.
std::uint32_t mix_seed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::uint32_t>(z ^ (z >> 31));
}

// A PCL model whose sample generator can be reseeded (rng_alg_ is protected in PCL 1.13).
template <class Model>
class Seeded : public Model {
 public:
  using Model::Model;
  void reseed(std::uint32_t s) { this->rng_alg_.seed(s); }
};

bool plane_sample_good(const Cloud& cloud, const pcl::Indices& s) {
  if (s.size() != 3) return false;
  const Eigen::Vector3f p0 = cloud[s[0]].getVector3fMap();
  return (cloud[s[1]].getVector3fMap() - p0).cross(cloud[s[2]].getVector3fMap() - p0).norm() >
         Eigen::NumTraits<float>::dummy_precision();
}

// SACMODEL_NORMAL_PLANE's inlier count with PCL's criterion, |w' angle + (1 - w') distance| <
// threshold with w' = w (1 - curvature), but skipping the acos for points whose distance alone
// rules them out (as PCL's cylinder model does). Debian's PCL is built without SSE4.1 and takes
// the scalar path, whose acos per point and iteration was 40 % of all fitting time (perf).
class NormalPlaneModel
    : public Seeded<pcl::SampleConsensusModelNormalPlane<pcl::PointXYZ, pcl::Normal>> {
 public:
  using Seeded::Seeded;
  std::size_t countWithinDistance(const Eigen::VectorXf& c, const double threshold) const override {
    if (!isModelValid(c)) return 0;
    const Eigen::Vector3f n(c[0], c[1], c[2]);
    const float n_len = n.norm();
    std::size_t count = 0;
    for (const auto i : *indices_) {
      const pcl::PointXYZ& p = (*input_)[i];
      const pcl::Normal& pn = (*normals_)[i];
      const double d = std::abs(n.dot(p.getVector3fMap()) + c[3]);
      const double w = normal_distance_weight_ * (1.0 - pn.curvature);
      if ((1.0 - w) * d >= threshold) continue;
      const float cosine =
          std::abs(n.dot(pn.getNormalVector3fMap())) / (n_len * pn.getNormalVector3fMap().norm());
      const double angle = std::acos(std::min(1.0f, cosine));
      if (w * angle + (1.0 - w) * d < threshold) ++count;
    }
    return count;
  }

 protected:
  bool isSampleGood(const pcl::Indices& s) const override { return plane_sample_good(*input_, s); }
};

// SACMODEL_PARALLEL_PLANE without PCL_ERROR on near-coincident samples (PCL's plane check,
// silent): quantised depths make them common, and they are no error, just a sample to skip.
class ParallelPlaneModel : public Seeded<pcl::SampleConsensusModelParallelPlane<pcl::PointXYZ>> {
 public:
  using Seeded::Seeded;

 protected:
  bool isSampleGood(const pcl::Indices& s) const override { return plane_sample_good(*input_, s); }
};

// The points RANSAC sees, each with a valid normal, as PCL clouds and as doubles.
struct Samples {
  Cloud::Ptr cloud;
  NormalCloud::Ptr normals;
  std::vector<Vec3> p, n;
};

struct Context {
  const std::vector<Vec3>& full;  // every finite input point (sizes are measured on these)
  const Samples& s;
  Vec3 viewpoint;
  double support_height;
  const ShapeFittingParams& params;
};

struct Candidate {
  Object object;
  double score = 0;
};

Vec3 to_vec(const pcl::PointXYZ& q) {
  return {q.x, q.y, q.z};
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Moves p along its viewing ray onto the plane {x : axis.x = offset}: depth noise lies along
// the ray, so this removes it instead of smearing it sideways as an orthogonal projection would.
Vec3 ray_to_plane(const Vec3& p, const Vec3& o, const Vec3& axis, double offset) {
  const Vec3 d = (p - o).normalized();
  const double den = axis.dot(d);
  if (std::abs(den) < 0.1) return p - (axis.dot(p) - offset) * axis;  // grazing ray
  return o + (offset - axis.dot(o)) / den * d;
}

// The same onto the side of the cylinder (centre c, unit axis a, radius r): the nearer
// intersection, or the radial projection when the ray misses (silhouette points).
Vec3 ray_to_cylinder(const Vec3& p, const Vec3& o, const Vec3& c, const Vec3& a, double r) {
  const Vec3 d = (p - o).normalized();
  const Vec3 w = o - c;
  const Vec3 wp = w - w.dot(a) * a;
  const Vec3 dp = d - d.dot(a) * a;
  const double qa = dp.squaredNorm(), qb = 2 * wp.dot(dp), qc = wp.squaredNorm() - r * r;
  const double disc = qb * qb - 4 * qa * qc;
  if (qa < 1e-9 || disc < 0) {
    const Vec3 v = p - c;
    const Vec3 radial = v - v.dot(a) * a;
    const double len = radial.norm();
    return len > 1e-12 ? Vec3(p + (r / len - 1) * radial) : p;
  }
  return o + (-qb - std::sqrt(disc)) / (2 * qa) * d;
}

// Geometric fit of a circle (D = 2) or sphere (D = 3): minimises sum (|x - c| - r)^2 by
// Gauss-Newton from (c, r). Algebraic fits are biased on the partial arcs a camera sees.
template <int D>
bool fit_round(const std::vector<Eigen::Matrix<double, D, 1>>& x, Eigen::Matrix<double, D, 1>& c,
               double& r) {
  using V = Eigen::Matrix<double, D + 1, 1>;
  using M = Eigen::Matrix<double, D + 1, D + 1>;
  if (x.size() < static_cast<std::size_t>(D + 2)) return false;
  for (int it = 0; it < 20; ++it) {
    M jtj = M::Zero();
    V jtr = V::Zero();
    for (const auto& xi : x) {
      const Eigen::Matrix<double, D, 1> v = xi - c;
      const double len = v.norm();
      if (len < 1e-12) continue;
      V j;
      j.template head<D>() = -v / len;
      j[D] = -1;
      const double res = len - r;
      jtj += j * j.transpose();
      jtr += j * res;
    }
    const V step = jtj.ldlt().solve(-jtr);
    if (!step.allFinite()) return false;
    c += step.template head<D>();
    r += step[D];
    if (step.norm() < 1e-8) break;
  }
  return std::isfinite(r) && r > 0 && c.allFinite();
}

// PCA plane through the points: unit normal (sign arbitrary) and the offset n.x = d.
std::pair<Vec3, double> pca_plane(const Samples& s, const pcl::Indices& idx) {
  Vec3 mean = Vec3::Zero();
  for (int i : idx) mean += s.p[i];
  mean /= double(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : idx) cov += (s.p[i] - mean) * (s.p[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Vec3 n = es.eigenvectors().col(0);
  return {n, n.dot(mean)};
}

// Signs `axis` so that it faces the viewpoint from the points.
Vec3 towards_viewer(const Vec3& axis, const Samples& s, const pcl::Indices& idx, const Vec3& o) {
  Vec3 mean = Vec3::Zero();
  for (int i : idx) mean += s.p[i];
  mean /= double(std::max<std::size_t>(idx.size(), 1));
  return axis.dot(o - mean) >= 0 ? axis : Vec3(-axis);
}

template <class Model>
std::optional<std::pair<Eigen::VectorXf, pcl::Indices>> run_ransac(std::shared_ptr<Model> model,
                                                                   const Context& ctx,
                                                                   std::uint64_t salt) {
  model->reseed(mix_seed(ctx.params.seed, salt));
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, ctx.params.distance_threshold);
  sac.setMaxIterations(ctx.params.max_iterations);
  if (!sac.computeModel()) return std::nullopt;
  Eigen::VectorXf coeff;
  sac.getModelCoefficients(coeff);
  pcl::Indices inliers;
  sac.getInliers(inliers);
  if (inliers.empty()) return std::nullopt;
  return std::make_pair(coeff, inliers);
}

// ---------------------------------------------------------------------------------------------
// Scoring: the share of the samples on the fitted solid's surface with a matching normal.

// Distance and surface normal of the nearest face of an axis-aligned box of half sizes h, from
// the local point q (works for boxes and, in (radial, axial) coordinates, cylinders).
template <int D>
std::pair<double, int> nearest_face(const Eigen::Matrix<double, D, 1>& q,
                                    const Eigen::Matrix<double, D, 1>& h) {
  const Eigen::Matrix<double, D, 1> out = q.cwiseAbs() - h;
  int j = 0;
  out.maxCoeff(&j);
  const double dist = out.maxCoeff() <= 0 ? -out[j] : out.cwiseMax(0.0).norm();
  return {dist, j};
}

double score(const Object& obj, const Context& ctx) {
  const double thr = ctx.params.distance_threshold;
  const double cos_tol = std::cos(rad(kScoreAngleDeg));
  const Eigen::Matrix3d rot = obj.orientation.toRotationMatrix();
  std::size_t hits = 0;
  for (std::size_t i = 0; i < ctx.s.p.size(); ++i) {
    const Vec3 v = ctx.s.p[i] - obj.position;
    double dist = 0;
    Vec3 normal;
    if (obj.shape == ShapeType::kBox) {
      const Vec3 q = rot.transpose() * v;
      const auto [d, j] = nearest_face<3>(q, obj.extents / 2);
      dist = d;
      normal = rot.col(j) * (q[j] >= 0 ? 1.0 : -1.0);
    } else if (obj.shape == ShapeType::kCylinder) {
      const Vec3 a = rot.col(2);
      const double t = v.dot(a);
      const Vec3 radial = v - t * a;
      const auto [d, j] = nearest_face<2>(Vec2(radial.norm(), t), Vec2(obj.radius, obj.height / 2));
      dist = d;
      normal = j == 0 ? Vec3(radial.normalized()) : Vec3(a * (t >= 0 ? 1.0 : -1.0));
    } else {
      dist = std::abs(v.norm() - obj.radius);
      normal = v.normalized();
    }
    if (dist < thr && std::abs(normal.dot(ctx.s.n[i])) > cos_tol) ++hits;
  }
  return double(hits) / double(ctx.s.p.size());
}

// ---------------------------------------------------------------------------------------------
// Box.

// Angle of the minimum-area rectangle around 2-D points (rotating calipers over the hull).
double min_area_rect_angle(std::vector<Vec2> pts) {
  if (pts.size() < 3) return 0;
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (const Vec2& p : pts) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  double best_area = std::numeric_limits<double>::infinity(), best_angle = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-9) continue;
    const Vec2 u = e.normalized(), w(-u.y(), u.x());
    double u0 = 1e9, u1 = -1e9, w0 = 1e9, w1 = -1e9;
    for (const Vec2& p : hull) {
      u0 = std::min(u0, u.dot(p)), u1 = std::max(u1, u.dot(p));
      w0 = std::min(w0, w.dot(p)), w1 = std::max(w1, w.dot(p));
    }
    if ((u1 - u0) * (w1 - w0) < best_area) {
      best_area = (u1 - u0) * (w1 - w0);
      best_angle = std::atan2(u.y(), u.x());
    }
  }
  return best_angle;
}

// Makes an axis within kSnapDeg of vertical exactly vertical and the other two horizontal,
// keeping every axis' sign (visible faces stay facing the viewer). Returns its index or -1.
int snap_vertical(std::array<Vec3, 3>& ax) {
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::abs(ax[j].z()) > std::abs(ax[k].z())) k = j;
  if (std::abs(ax[k].z()) < std::cos(rad(kSnapDeg))) return -1;
  const int j1 = (k + 1) % 3, j2 = (k + 2) % 3;
  const Vec3 old2 = ax[j2];
  ax[k] = Vec3(0, 0, ax[k].z() > 0 ? 1 : -1);
  ax[j1] = Vec3(ax[j1].x(), ax[j1].y(), 0).normalized();
  ax[j2] = ax[k].cross(ax[j1]);
  if (ax[j2].dot(old2) < 0) ax[j2] = -ax[j2];
  return k;
}

// Sizes and pose of the box with orthonormal axes `ax` (each visible face's axis pointing out
// of it, towards the viewer), from the full-resolution points on its visible faces.
std::optional<Object> assemble_box(std::array<Vec3, 3> ax, const std::array<bool, 3>& visible,
                                   const std::array<pcl::Indices, 3>& members, int vertical,
                                   const Context& ctx) {
  const double thr = ctx.params.distance_threshold;
  // An unseen vertical axis (two sides, no top) has no outward sign: make it point up.
  if (vertical >= 0 && !visible[vertical] && ax[vertical].z() < 0) ax[vertical] = -ax[vertical];
  std::array<double, 3> offset{};
  for (int k = 0; k < 3; ++k) {
    if (!visible[k]) continue;
    std::vector<double> c;
    c.reserve(members[k].size());
    for (int i : members[k]) c.push_back(ax[k].dot(ctx.s.p[i]));
    offset[k] = quantile(c, 0.5);
  }
  std::array<std::vector<double>, 3> coord;
  for (const Vec3& x : ctx.full) {
    int best = -1;
    double best_d = thr;
    for (int k = 0; k < 3; ++k) {
      if (!visible[k]) continue;
      const double d = std::abs(ax[k].dot(x) - offset[k]);
      if (d < best_d) best_d = d, best = k;
    }
    if (best < 0) continue;
    const Vec3 q = ray_to_plane(x, ctx.viewpoint, ax[best], offset[best]);
    for (int j = 0; j < 3; ++j) coord[j].push_back(ax[j].dot(q));
  }
  if (coord[0].size() < kMinPoints) return std::nullopt;
  std::array<double, 3> lo{}, hi{};
  for (int j = 0; j < 3; ++j) {
    lo[j] = quantile(coord[j], kSpanQuantile);
    hi[j] = visible[j] ? offset[j] : quantile(coord[j], 1 - kSpanQuantile);
    lo[j] = std::min(lo[j], hi[j]);
  }
  // An upright box rests on the support: its lower part is hidden (or only its top is seen), so
  // it reaches down to support_height unless points show it lower.
  if (vertical >= 0 && ax[vertical].z() > 0 && lo[vertical] > ctx.support_height - thr &&
      hi[vertical] > ctx.support_height)
    lo[vertical] = ctx.support_height;
  // A side whose depth is unseen (a single non-horizontal face) becomes a plate of min_extent
  // behind the face: the points give no thickness, and inventing one would be a guess.
  for (int j = 0; j < 3; ++j)
    if (hi[j] - lo[j] < ctx.params.min_extent) lo[j] = hi[j] - ctx.params.min_extent;

  // Local z: the axis nearest to world z, pointing up; x, y the others, right-handed.
  int z = vertical;
  if (z < 0) {
    z = 0;
    for (int j = 1; j < 3; ++j)
      if (std::abs(ax[j].z()) > std::abs(ax[z].z())) z = j;
  }
  const int x = (z + 1) % 3, y = (z + 2) % 3;
  Eigen::Matrix3d rot;
  Vec3 zc = ax[z].z() < 0 ? Vec3(-ax[z]) : ax[z];
  rot.col(0) = ax[x];
  rot.col(2) = zc;
  rot.col(1) = zc.cross(ax[x]);
  Object obj;
  obj.shape = ShapeType::kBox;
  obj.extents = Vec3(hi[x] - lo[x], hi[y] - lo[y], hi[z] - lo[z]);
  Vec3 centre = Vec3::Zero();
  for (int j = 0; j < 3; ++j) centre += ax[j] * (lo[j] + hi[j]) / 2;
  obj.position = centre;
  obj.orientation = Eigen::Quaterniond(rot).normalized();
  return obj;
}

std::optional<Candidate> fit_box(const Context& ctx) {
  const Samples& s = ctx.s;
  const ShapeFittingParams& prm = ctx.params;
  const std::size_t n = s.p.size();

  // First face: the largest plane whose points' normals agree with it.
  auto m1 = std::make_shared<NormalPlaneModel>(s.cloud, false);
  m1->setInputNormals(s.normals);
  m1->setNormalDistanceWeight(prm.normal_distance_weight);
  auto r1 = run_ransac(m1, ctx, 1);
  if (!r1 || r1->second.size() < kMinPoints) return std::nullopt;
  pcl::Indices face1 = r1->second;
  auto [a1, d1] = pca_plane(s, face1);
  a1 = towards_viewer(a1, s, face1, ctx.viewpoint);

  std::vector<char> used(n, 0);
  for (int i : face1) used[i] = 1;
  const double min_face = prm.min_face_fraction * double(n);

  // Second face: a plane parallel to a1 (SACMODEL_PARALLEL_PLANE: the plane contains the axis
  // direction, i.e. its normal is perpendicular to a1; NORMAL_PARALLEL_PLANE would instead ask
  // for a normal parallel to a1, a face parallel to the first). PARALLEL_PLANE ignores normals,
  // so the candidates are first restricted to points whose normal is roughly perpendicular.
  pcl::Indices cand2;
  const double sin_perp = std::sin(rad(std::min(prm.perpendicular_tolerance_deg + 30, 90.0)));
  for (std::size_t i = 0; i < n; ++i)
    if (!used[i] && std::abs(s.n[i].dot(a1)) < sin_perp) cand2.push_back(static_cast<int>(i));
  std::array<Vec3, 3> ax;
  std::array<bool, 3> visible{true, false, false};
  std::array<pcl::Indices, 3> members;
  bool two_faces = false;
  if (double(cand2.size()) >= std::max(min_face, double(kMinPoints))) {
    auto m2 = std::make_shared<ParallelPlaneModel>(s.cloud, cand2, false);
    m2->setAxis(a1.cast<float>());
    m2->setEpsAngle(rad(prm.perpendicular_tolerance_deg));
    auto r2 = run_ransac(m2, ctx, 2);
    if (r2 && double(r2->second.size()) >= std::max(min_face, double(kMinPoints))) {
      members[1] = r2->second;
      auto [a2, d2] = pca_plane(s, members[1]);
      a2 = towards_viewer(a2, s, members[1], ctx.viewpoint);
      (void)d2;
      // Symmetric orthogonalisation: neither face's normal is trusted more than the other's.
      const Vec3 mid = (a1 + a2).normalized(), dif = (a1 - a2).normalized();
      ax[0] = (mid + dif).normalized();
      ax[1] = (mid - dif).normalized();
      ax[2] = ax[0].cross(ax[1]).normalized();
      visible[1] = two_faces = true;
      for (int i : members[1]) used[i] = 1;
    }
  }
  (void)d1;
  members[0] = face1;

  if (two_faces) {
    // Third face: the remaining points whose normals lie along a3, around their median plane.
    pcl::Indices cand3;
    const double cos_cap = std::cos(rad(kCapAngleDeg));
    for (std::size_t i = 0; i < n; ++i)
      if (!used[i] && std::abs(s.n[i].dot(ax[2])) > cos_cap) cand3.push_back(static_cast<int>(i));
    if (double(cand3.size()) >= std::max(min_face, double(kMinPoints))) {
      ax[2] = towards_viewer(ax[2], s, cand3, ctx.viewpoint);
      std::vector<double> c;
      for (int i : cand3) c.push_back(ax[2].dot(s.p[i]));
      const double off = quantile(c, 0.5);
      for (int i : cand3)
        if (std::abs(ax[2].dot(s.p[i]) - off) < prm.distance_threshold) members[2].push_back(i);
      visible[2] = double(members[2].size()) >= std::max(min_face, double(kMinPoints));
    }
    if (!visible[2]) members[2].clear();
  } else {
    // One face (a top seen from above): its outline's minimum-area rectangle gives the others.
    ax[0] = a1;
    std::array<Vec3, 3> tmp{a1, Vec3::Zero(), Vec3::Zero()};
    const Vec3 ref = std::abs(a1.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
    tmp[1] = a1.cross(ref).normalized();
    tmp[2] = a1.cross(tmp[1]);
    if (std::abs(a1.z()) >= std::cos(rad(kSnapDeg))) {  // snap first: the outline is horizontal
      tmp[0] = Vec3(0, 0, a1.z() > 0 ? 1 : -1);
      tmp[1] = Vec3::UnitX();
      tmp[2] = tmp[0].cross(tmp[1]);
    }
    std::vector<Vec2> uv;
    uv.reserve(face1.size());
    for (int i : face1) uv.emplace_back(tmp[1].dot(s.p[i]), tmp[2].dot(s.p[i]));
    const double ang = min_area_rect_angle(uv);
    ax[0] = tmp[0];
    ax[1] = std::cos(ang) * tmp[1] + std::sin(ang) * tmp[2];
    ax[2] = ax[0].cross(ax[1]);
  }
  const int vertical = snap_vertical(ax);
  auto obj = assemble_box(ax, visible, members, vertical, ctx);
  if (!obj) return std::nullopt;
  return Candidate{*obj, score(*obj, ctx)};
}

// ---------------------------------------------------------------------------------------------
// Cylinder.

// Cheap plausibility tests on the normals. For a sphere every point satisfies p = c + r n; for
// a cylinder side the same holds across its axis. Both are linear least squares in (c, r);
// a box or a long cylinder leaves residuals of the order of its size, a true fit of the order
// of the normals' noise. Each costs a few microseconds against milliseconds of RANSAC.
bool plausible_round(const std::vector<Vec3>& p, const std::vector<Vec3>& nrm, double rmin,
                     double rmax) {
  if (p.size() < kMinPoints) return false;
  const int dim = 3;
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    Eigen::Matrix<double, 3, 4> a;
    a.leftCols<3>().setIdentity();
    a.col(3) = nrm[i];
    ata += a.transpose() * a;
    atb += a.transpose() * p[i];
  }
  const Eigen::Vector4d x = ata.ldlt().solve(atb);
  if (!x.allFinite()) return false;
  const double r = x[3];
  if (r < 0.5 * rmin || r > 1.5 * rmax) return false;
  double ss = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    ss += (p[i] - x.head<dim>() - r * nrm[i]).squaredNorm();
  return std::sqrt(ss / double(p.size())) < 0.3 * r;
}

bool plausible_sphere(const Context& ctx) {
  return plausible_round(ctx.s.p, ctx.s.n, ctx.params.min_radius, ctx.params.max_radius);
}

bool plausible_cylinder(const Context& ctx) {
  const Samples& s = ctx.s;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& n : s.n) scatter += n * n.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  // Caps put the axis anywhere in the eigen order, so every eigenvector is tried as the axis
  // (and vertical, the standing case), each refined once from the normals off the caps.
  const double cos_cap = std::cos(rad(kCapAngleDeg));
  for (int k = 0; k < 4; ++k) {
    Vec3 a = k < 3 ? Vec3(es.eigenvectors().col(k)) : Vec3::UnitZ();
    std::vector<Vec3> p, n;
    for (int pass = 0; pass < 2; ++pass) {
      p.clear(), n.clear();
      Eigen::Matrix3d side = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < s.p.size(); ++i) {
        if (std::abs(s.n[i].dot(a)) > cos_cap) continue;
        side += s.n[i] * s.n[i].transpose();
        p.push_back(s.p[i] - s.p[i].dot(a) * a);
        n.push_back((s.n[i] - s.n[i].dot(a) * a).normalized());
      }
      if (pass == 0) a = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(side).eigenvectors().col(0);
    }
    if (p.size() < s.p.size() / 3) continue;
    if (plausible_round(p, n, ctx.params.min_radius, ctx.params.max_radius)) return true;
  }
  return false;
}

std::optional<Candidate> fit_cylinder(const Context& ctx) {
  const Samples& s = ctx.s;
  const ShapeFittingParams& prm = ctx.params;
  auto m = std::make_shared<Seeded<pcl::SampleConsensusModelCylinder<pcl::PointXYZ, pcl::Normal>>>(
      s.cloud, false);
  m->setInputNormals(s.normals);
  m->setNormalDistanceWeight(prm.normal_distance_weight);
  m->setRadiusLimits(prm.min_radius, prm.max_radius);
  auto r = run_ransac(m, ctx, 3);
  if (!r || r->second.size() < kMinPoints) return std::nullopt;
  const Eigen::VectorXf& cf = r->first;
  Vec3 c(cf[0], cf[1], cf[2]);
  Vec3 a = Vec3(cf[3], cf[4], cf[5]).normalized();
  double radius = cf[6];
  const pcl::Indices& side = r->second;

  // Axis: side normals are perpendicular to it, so the least-scattered normal direction is a
  // better estimate than RANSAC's two-sample one (kept if the scatter is ambiguous).
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : side) scatter += s.n[i] * s.n[i].transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter);
  const Vec3 ev = es.eigenvectors().col(0);
  if (std::abs(ev.dot(a)) > std::cos(rad(15))) a = ev.dot(a) > 0 ? ev : Vec3(-ev);
  if (std::abs(a.z()) > std::cos(rad(kSnapDeg))) {
    a = Vec3::UnitZ();  // standing
  } else if (std::abs(a.z()) < std::sin(rad(kSnapDeg))) {
    // Lying: horizontal axis; its yaw again from the normals, within the horizontal plane.
    Eigen::Matrix2d s2 = Eigen::Matrix2d::Zero();
    for (int i : side) s2 += s.n[i].head<2>() * s.n[i].head<2>().transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es2(s2);
    Vec3 h(es2.eigenvectors()(0, 0), es2.eigenvectors()(1, 0), 0);
    Vec3 old(a.x(), a.y(), 0);
    old.normalize();
    a = std::abs(h.dot(old)) > std::cos(rad(15)) ? h.normalized() : old;
  }
  // Centre and radius across the fixed axis: a geometric circle fit of the side points.
  const Vec3 e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  std::vector<Vec2> uv;
  uv.reserve(side.size());
  for (int i : side) uv.emplace_back(e1.dot(s.p[i]), e2.dot(s.p[i]));
  Vec2 cc(e1.dot(c), e2.dot(c));
  double rr = radius;
  if (fit_round<2>(uv, cc, rr) && rr >= prm.min_radius * 0.9 && rr <= prm.max_radius * 1.1) {
    c = cc.x() * e1 + cc.y() * e2;  // on the axis, at axial coordinate 0
    radius = rr;
  } else {
    c = c - c.dot(a) * a;
  }

  // Length: the side's full-resolution points moved along their rays onto the fitted surface,
  // and the caps (normals along the axis) at their median.
  std::vector<double> t_side, t_cap_hi, t_cap_lo;
  for (const Vec3& x : ctx.full) {
    const Vec3 v = x - c;
    const double rho = (v - v.dot(a) * a).norm();
    if (std::abs(rho - radius) < prm.distance_threshold) {
      // Rim points of a cap seen from above would be moved far up their rays; noise is small.
      Vec3 q = ray_to_cylinder(x, ctx.viewpoint, c, a, radius);
      if ((q - x).norm() > 2 * prm.distance_threshold) q = x;
      t_side.push_back(a.dot(q - c));
    }
  }
  const double cos_cap = std::cos(rad(kCapAngleDeg));
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    const Vec3 v = s.p[i] - c;
    const double t = v.dot(a);
    if ((v - t * a).norm() > radius + prm.distance_threshold) continue;
    const double na = s.n[i].dot(a);
    if (na > cos_cap) t_cap_hi.push_back(t);
    if (na < -cos_cap) t_cap_lo.push_back(t);
  }
  if (t_side.size() < kMinPoints) return std::nullopt;
  double t_lo = quantile(t_side, kSpanQuantile), t_hi = quantile(t_side, 1 - kSpanQuantile);
  // A visible cap is the end: the side's extreme points near it are its blurred rim.
  if (t_cap_hi.size() >= kMinPoints / 2) t_hi = quantile(t_cap_hi, 0.5);
  if (t_cap_lo.size() >= kMinPoints / 2) t_lo = quantile(t_cap_lo, 0.5);
  // A standing cylinder's bottom is hidden; it reaches down to the support.
  if (a.z() == 1 && t_lo > ctx.support_height - prm.distance_threshold && t_hi > ctx.support_height)
    t_lo = ctx.support_height;
  if (t_hi - t_lo < prm.min_extent) t_lo = t_hi - prm.min_extent;

  Object obj;
  obj.shape = ShapeType::kCylinder;
  obj.radius = radius;
  obj.height = t_hi - t_lo;
  obj.position = c + a * (t_lo + t_hi) / 2;
  obj.orientation = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), a).normalized();
  return Candidate{obj, score(obj, ctx)};
}

// ---------------------------------------------------------------------------------------------
// Sphere.

std::optional<Candidate> fit_sphere(const Context& ctx) {
  const Samples& s = ctx.s;
  auto m = std::make_shared<Seeded<pcl::SampleConsensusModelSphere<pcl::PointXYZ>>>(s.cloud, false);
  m->setRadiusLimits(ctx.params.min_radius, ctx.params.max_radius);
  auto r = run_ransac(m, ctx, 4);
  if (!r || r->second.size() < kMinPoints) return std::nullopt;
  Vec3 c(r->first[0], r->first[1], r->first[2]);
  double radius = r->first[3];
  std::vector<Vec3> in;
  in.reserve(r->second.size());
  for (int i : r->second) in.push_back(s.p[i]);
  Vec3 c2 = c;
  double r2 = radius;
  if (fit_round<3>(in, c2, r2) && r2 >= ctx.params.min_radius * 0.9 &&
      r2 <= ctx.params.max_radius * 1.1)
    c = c2, radius = r2;
  Object obj;
  obj.shape = ShapeType::kSphere;
  obj.radius = radius;
  obj.position = c;
  return Candidate{obj, score(obj, ctx)};
}

// ---------------------------------------------------------------------------------------------

void check_params(const ShapeFittingParams& p) {
  auto bad = [](const std::string& what) { throw Error("fit_shape: invalid parameter " + what); };
  if (!(p.distance_threshold > 0)) bad("distance_threshold (must be > 0)");
  if (!(p.normal_distance_weight >= 0 && p.normal_distance_weight <= 1))
    bad("normal_distance_weight (must be in [0, 1])");
  if (!(p.normal_radius > 0)) bad("normal_radius (must be > 0)");
  if (p.max_iterations <= 0) bad("max_iterations (must be > 0)");
  if (!(p.perpendicular_tolerance_deg > 0 && p.perpendicular_tolerance_deg < 45))
    bad("perpendicular_tolerance_deg (must be in (0, 45))");
  if (!(p.min_face_fraction >= 0 && p.min_face_fraction < 1))
    bad("min_face_fraction (must be in [0, 1))");
  if (!(p.min_radius > 0 && p.max_radius > p.min_radius))
    bad("min_radius/max_radius (need 0 < min_radius < max_radius)");
  if (!(p.accept_ratio > 0 && p.accept_ratio <= 1)) bad("accept_ratio (must be in (0, 1])");
  if (!(p.min_extent > 0)) bad("min_extent (must be > 0)");
}

Samples make_samples(const std::vector<Vec3>& full, const Vec3& viewpoint,
                     const ShapeFittingParams& params) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(full.size());
  for (const Vec3& p : full)
    cloud->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
  if (cloud->size() > kMaxFitPoints) {
    // Grow the voxel until the cloud is small enough (points on a surface: count ~ 1/leaf^2).
    double leaf = kInitialLeaf;
    for (int it = 0; it < 8; ++it) {
      auto out = std::make_shared<Cloud>();
      pcl::VoxelGrid<pcl::PointXYZ> grid;
      grid.setInputCloud(cloud);
      const auto l = static_cast<float>(leaf);
      grid.setLeafSize(l, l, l);
      grid.filter(*out);
      if (out->size() <= kMaxFitPoints || it == 7) {
        cloud = out;
        break;
      }
      leaf *= std::max(1.1, std::sqrt(double(out->size()) / double(kMaxFitPoints)) * 1.02);
    }
  }
  auto normals = std::make_shared<NormalCloud>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  // Unsorted: PCA does not need the neighbours in order, and sorting them was a third of it.
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(false));
  ne.setViewPoint(float(viewpoint.x()), float(viewpoint.y()), float(viewpoint.z()));
  ne.setRadiusSearch(params.normal_radius);
  ne.compute(*normals);
  auto valid = [](const pcl::Normal& n) {
    return std::isfinite(n.normal_x) && std::isfinite(n.normal_y) && std::isfinite(n.normal_z);
  };
  const auto n_valid = std::count_if(normals->begin(), normals->end(), valid);
  if (2 * static_cast<std::size_t>(n_valid) < cloud->size()) {
    // Sparse segment (far away): the radius holds too few neighbours; use the nearest ones.
    ne.setRadiusSearch(0);
    ne.setKSearch(10);
    ne.compute(*normals);
  }
  Samples s;
  s.cloud = std::make_shared<Cloud>();
  s.normals = std::make_shared<NormalCloud>();
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    const pcl::Normal& nm = (*normals)[i];
    if (!valid(nm)) continue;
    s.cloud->push_back((*cloud)[i]);
    s.normals->push_back(nm);
    s.p.push_back(to_vec((*cloud)[i]));
    s.n.push_back(Vec3(nm.normal_x, nm.normal_y, nm.normal_z).normalized());
  }
  return s;
}

std::string attempt(const char* name, double score) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s %.2f", name, score);
  return buf;
}

}  // namespace

FittedShape fit_shape(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& viewpoint,
                      double support_height, const ShapeFittingParams& params) {
  check_params(params);
  if (!viewpoint.allFinite() || !std::isfinite(support_height))
    throw Error("fit_shape: viewpoint and support height must be finite");
  std::vector<Vec3> full;
  full.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) full.push_back(p.cast<double>());
  auto too_few = [&](std::size_t n) {
    throw Error("fit_shape: a segment of " + std::to_string(n) +
                " usable points is too small to fit a shape (at least " +
                std::to_string(kMinPoints) + " are needed)");
  };
  if (full.size() < kMinPoints) too_few(full.size());
  const Samples samples = make_samples(full, viewpoint, params);
  if (samples.p.size() < kMinPoints) too_few(samples.p.size());
  const Context ctx{full, samples, viewpoint, support_height, params};

  FittedShape out;
  std::optional<Candidate> best;
  auto consider = [&](const char* name, std::optional<Candidate> c) {
    out.attempts.push_back(attempt(name, c ? c->score : 0.0));
    if (c && (!best || c->score > best->score)) best = std::move(c);
    return best && best->score >= params.accept_ratio;
  };
  // Boxes are the common case and their planes the cheapest RANSAC, so they go first; the
  // round models only when the normals say they could fit (or nothing fitted well at all).
  bool done = consider("box", fit_box(ctx));
  bool tried_sphere = false, tried_cylinder = false;
  if (!done && plausible_sphere(ctx)) {
    done = consider("sphere", fit_sphere(ctx));
    tried_sphere = true;
  }
  if (!done && plausible_cylinder(ctx)) {
    done = consider("cylinder", fit_cylinder(ctx));
    tried_cylinder = true;
  }
  if (!done && (!best || best->score < 0.5)) {
    if (!tried_cylinder) done = consider("cylinder", fit_cylinder(ctx));
    if (!done && !tried_sphere) consider("sphere", fit_sphere(ctx));
  }
  if (!best) throw Error("fit_shape: no box, cylinder or sphere fits the segment");
  out.object = best->object;
  out.inlier_ratio = best->score;
  return out;
}

}  // namespace pileplan::grounding
