// The perception pipeline: table plane → world frame → candidates above the table → segments →
// one primitive per segment, fitted bottom-up so that each segment knows what it rests on.
#include "pileplan/grounding/perception.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  explicit StageTimer(std::vector<StageTime>& times) : times_(times), start_(Clock::now()) {}
  void lap(const std::string& stage) {
    const Clock::time_point now = Clock::now();
    times_.push_back({stage, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<StageTime>& times_;
  Clock::time_point start_;
};

bool finite(const Eigen::Vector3f& p) {
  return p.allFinite();
}

PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& t) {
  PointCloud out = cloud;
  const Eigen::Isometry3f tf = t.cast<float>();
  for (Eigen::Vector3f& p : out.points)
    if (finite(p)) p = tf * p;
  return out;
}

// Indices of the finite points between `low` and `high` above the table (world frame, table
// top at z = 0) and over the table's footprint (with a margin).
std::vector<std::size_t> points_above(const PointCloud& world_cloud, const Object& table,
                                      double low, double high, double margin) {
  const Eigen::Isometry3d table_from_world = table.pose().inverse();
  const double hx = table.extents.x() / 2 + margin;
  const double hy = table.extents.y() / 2 + margin;
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < world_cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = world_cloud.points[i];
    if (!finite(p) || p.z() <= low || p.z() > high) continue;
    const Eigen::Vector3d local = table_from_world * p.cast<double>();
    if (std::abs(local.x()) > hx || std::abs(local.y()) > hy) continue;
    out.push_back(i);
  }
  return out;
}

struct Footprint {
  Eigen::Vector2d min{std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity()};
  Eigen::Vector2d max = -min;
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -std::numeric_limits<double>::infinity();
  void add(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p.head<2>());
    max = max.cwiseMax(p.head<2>());
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  double overlap_area(const Footprint& o) const {
    const Eigen::Vector2d lo = min.cwiseMax(o.min), hi = max.cwiseMin(o.max);
    return (hi - lo).cwiseMax(0.0).prod();
  }
};

// The world-axis-aligned bounds of a fitted object (its corners, or its bounding box for
// round shapes).
Footprint bounds_of(const Object& o) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (o.shape) {
    case ShapeType::kBox:
      half = o.extents / 2;
      break;
    case ShapeType::kCylinder:
      half = {o.radius, o.radius, o.height / 2};
      break;
    case ShapeType::kSphere:
      half = Eigen::Vector3d::Constant(o.radius);
      break;
  }
  Footprint f;
  const Eigen::Isometry3d pose = o.pose();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                 (c & 4 ? 1 : -1) * half.z());
    f.add(pose * corner);
  }
  return f;
}

const char* id_prefix(ShapeType t) {
  switch (t) {
    case ShapeType::kBox:
      return "box_";
    case ShapeType::kCylinder:
      return "cyl_";
    case ShapeType::kSphere:
      return "sph_";
  }
  return "obj_";
}

Pose to_pose(const Eigen::Isometry3d& t) {
  Pose p;
  p.position = t.translation();
  p.orientation = Eigen::Quaterniond(t.rotation()).normalized();
  return p;
}

// Segments → fitted objects, lowest segments first: a segment rests on the highest fitted
// object (or the table) beneath its footprint, which is where a box seen only from above and a
// standing cylinder are extruded down to.
// Where the points of each view start in the cloud (the last entry is its size), with the
// view's camera position in the fitting frame. One view: {0, size} and its camera.
struct ViewRanges {
  std::vector<std::size_t> start;
  std::vector<Eigen::Vector3d> viewpoint;
  std::size_t view_of(std::size_t i) const {
    return static_cast<std::size_t>(std::upper_bound(start.begin(), start.end(), i) -
                                    start.begin()) -
           1;
  }
};

void fit_segments(PerceptionResult& r, const PointCloud& world_cloud, const ViewRanges& views,
                  const PerceptionParams& params) {
  struct Pending {
    std::size_t index;
    Footprint bounds;
  };
  std::vector<Pending> order;
  for (std::size_t s = 0; s < r.segments.size(); ++s) {
    Footprint f;
    for (std::size_t i : r.segments[s].segment.indices) f.add(world_cloud.points[i].cast<double>());
    order.push_back({s, f});
  }
  std::stable_sort(order.begin(), order.end(), [](const Pending& a, const Pending& b) {
    return a.bounds.zmin < b.bounds.zmin;
  });

  constexpr double kRestTolerance = 0.02;  // m: a supporter's top may reach this far into S
  std::vector<Footprint> fitted_bounds;
  int next_id = 1;
  std::vector<PerceivedSegment> ordered;
  for (const Pending& p : order) {
    PerceivedSegment seg = std::move(r.segments[p.index]);
    double support = 0;  // the table's top
    for (const Footprint& below : fitted_bounds)
      if (below.overlap_area(p.bounds) > 0 && below.zmax <= p.bounds.zmin + kRestTolerance)
        support = std::max(support, below.zmax);
    // The fit reads the segment as the view that sees most of it saw it: normals are turned
    // towards one viewpoint, which faces seen only from another view would contradict.
    std::vector<std::size_t> per_view(views.viewpoint.size(), 0);
    for (std::size_t i : seg.segment.indices) ++per_view[views.view_of(i)];
    const std::size_t best = static_cast<std::size_t>(
        std::max_element(per_view.begin(), per_view.end()) - per_view.begin());
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(per_view[best]);
    for (std::size_t i : seg.segment.indices)
      if (views.view_of(i) == best) pts.push_back(world_cloud.points[i]);
    try {
      seg.shape = fit_shape(pts, views.viewpoint[best], support, params.fitting);
      seg.fitted = true;
      seg.shape.object.id = id_prefix(seg.shape.object.shape) + std::to_string(next_id++);
      fitted_bounds.push_back(bounds_of(seg.shape.object));
    } catch (const Error& e) {
      seg.fitted = false;
      seg.reason = e.message();
    }
    ordered.push_back(std::move(seg));
  }
  r.segments = std::move(ordered);
}

// Everything after the table plane is known: `seg_cloud` is what segmentation reads (the camera
// frame for one view), `world_from_seg` maps it into the world frame used for fitting.
void perceive_above_table(PerceptionResult& r, const PointCloud& seg_cloud,
                          const Eigen::Isometry3d& world_from_seg, const ViewRanges& views,
                          const PerceptionParams& params, const SegmentationParams& seg_params,
                          StageTimer& timer) {
  r.cloud = transformed(seg_cloud, world_from_seg);
  const std::vector<std::size_t> candidates = points_above(
      r.cloud, r.table.table, params.min_height, params.max_height, params.table_margin);
  timer.lap("candidates");
  std::vector<Segment> segments = segment_objects(seg_cloud, candidates, seg_params);
  timer.lap("segmentation");
  if (params.attach_min_height < params.min_height) {
    const std::vector<std::size_t> near = points_above(
        r.cloud, r.table.table, params.attach_min_height, params.min_height, params.table_margin);
    attach_near_points(seg_cloud, segments, near, params.attach_radius);
    timer.lap("attach");
  }
  for (Segment& s : segments) r.segments.push_back({std::move(s), false, {}, {}});
  fit_segments(r, r.cloud, views, params);
  timer.lap("fitting");
}

void finish_scene(PerceptionResult& r, const Eigen::Isometry3d& out_from_world,
                  const Eigen::Isometry3d& camera_in_out) {
  for (PerceivedSegment& s : r.segments) {
    if (!s.fitted) continue;
    Object& o = s.shape.object;
    const Eigen::Isometry3d pose = out_from_world * o.pose();
    o.position = pose.translation();
    o.orientation = Eigen::Quaterniond(pose.rotation()).normalized();
    r.scene.objects.push_back(o);
  }
  Object table = r.table.table;
  const Eigen::Isometry3d pose = out_from_world * table.pose();
  table.position = pose.translation();
  table.orientation = Eigen::Quaterniond(pose.rotation()).normalized();
  r.scene.objects.push_back(table);
  r.scene.camera_pose = to_pose(camera_in_out);
}

}  // namespace

PerceptionResult perceive(const PointCloud& cloud, const PerceptionParams& params) {
  PerceptionResult r;
  const Clock::time_point start = Clock::now();
  StageTimer timer(r.times);
  r.table = find_table_plane(cloud, params.table);
  timer.lap("table plane");
  const Eigen::Isometry3d& world_from_camera = r.table.world_from_cloud;
  const ViewRanges one{{0, cloud.size()}, {world_from_camera.translation()}};
  perceive_above_table(r, cloud, world_from_camera, one, params, params.segmentation, timer);
  finish_scene(r, Eigen::Isometry3d::Identity(), world_from_camera);
  r.camera_poses = {world_from_camera};
  r.scene.description = "perceived from one view";
  r.times.push_back({"total", std::chrono::duration<double>(Clock::now() - start).count()});
  return r;
}

PerceptionResult perceive(const std::vector<CameraView>& views, const PerceptionParams& params,
                          const std::function<void(const std::string&)>& progress) {
  if (views.empty()) throw Error("perceive: no views");
  PerceptionResult r;
  const Clock::time_point start = Clock::now();
  StageTimer timer(r.times);
  std::vector<Eigen::Isometry3d> poses;
  if (params.registration.method == RegistrationMethod::kNone || views.size() == 1) {
    for (const CameraView& v : views) poses.push_back(v.pose);
  } else {
    poses = register_views(views, params.registration, progress).poses;
  }
  timer.lap("registration");
  const PointCloud merged = merge_views(views, poses);
  timer.lap("merge");
  if (progress)
    progress("merged " + std::to_string(views.size()) + " views: " + std::to_string(merged.size()) +
             " points");

  // The poses give the world frame (z up); the table plane is found with that hint, and the
  // fitting runs in the table's frame (top at z = 0), mapped back into the poses' frame after.
  r.table = find_table_plane(merged, params.table, Eigen::Vector3d::UnitZ());
  timer.lap("table plane");
  const Eigen::Isometry3d table_from_world = r.table.world_from_cloud;
  // Segmentation runs in the first camera's frame: LCCP judges convexity with normals that
  // PCL's supervoxels turn towards the origin, which must therefore be a viewpoint.
  const PointCloud in_first_camera = transformed(merged, poses[0].inverse());
  SegmentationParams seg = params.segmentation;
  seg.single_camera_transform = false;  // points of other views may lie behind camera 0
  const Eigen::Isometry3d table_from_camera = table_from_world * poses[0];
  ViewRanges ranges;
  for (std::size_t v = 0; v < views.size(); ++v) {
    ranges.start.push_back(v == 0 ? 0 : ranges.start.back() + views[v - 1].cloud.finite_count());
    ranges.viewpoint.push_back(table_from_world * poses[v].translation());
  }
  ranges.start.push_back(merged.size());
  perceive_above_table(r, in_first_camera, table_from_camera, ranges, params, seg, timer);
  if (progress) progress(std::to_string(r.segments.size()) + " segments fitted");
  finish_scene(r, table_from_world.inverse(), poses[0]);
  r.camera_poses = poses;
  // The result's cloud is in the scene's frame (the poses' world), like the scene.
  r.cloud = merged;
  r.scene.description = "perceived from " + std::to_string(views.size()) + " views";
  r.times.push_back({"total", std::chrono::duration<double>(Clock::now() - start).count()});
  return r;
}

}  // namespace pileplan::grounding
