// Object candidates by PCL's SupervoxelClustering followed by LCCPSegmentation.
//
// Determinism: both run serially and keep their supervoxels in std::map / boost lists keyed by
// label, and the octree's order depends only on the input order, which is fixed here by sorting
// the candidate indices. No random numbers are drawn.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

#include "pileplan/error.h"
#include "pileplan/grounding/segmentation.h"

namespace pileplan::grounding {
namespace {

using PointT = pcl::PointXYZRGBA;

void check_params(const SegmentationParams& p) {
  auto bad = [](const std::string& what) { throw Error("segment_objects: " + what); };
  if (!(p.voxel_resolution > 0) || !std::isfinite(p.voxel_resolution)) {
    bad("voxel_resolution must be positive");
  }
  // PCL's seeding needs seeds spaced wider than the voxels.
  if (!(p.seed_resolution > p.voxel_resolution) || !std::isfinite(p.seed_resolution)) {
    bad("seed_resolution must be larger than voxel_resolution");
  }
  for (double w : {p.colour_importance, p.spatial_importance, p.normal_importance}) {
    if (!(w >= 0) || !std::isfinite(w)) bad("importances must be finite and >= 0");
  }
  if (!(p.concavity_tolerance_deg >= 0) || !std::isfinite(p.concavity_tolerance_deg)) {
    bad("concavity_tolerance_deg must be >= 0");
  }
  if (!(p.smoothness_threshold >= 0) || !std::isfinite(p.smoothness_threshold)) {
    bad("smoothness_threshold must be >= 0");
  }
  if (p.k_factor > 1) bad("k_factor must be 0 or 1");
}

// LCCP's segments (supervoxel label → segment label) with segments of at most `max_small`
// supervoxels merged into their largest neighbour, as LCCP's setMinSegmentSize does, but in a
// fixed order: groups are named by their smallest supervoxel label, small groups are visited in
// ascending name, ties between neighbours go to the smaller name. Returns supervoxel label →
// group name.
std::map<std::uint32_t, std::uint32_t> merge_small_groups(
    const std::map<std::uint32_t, std::uint32_t>& sv_to_segment,
    const std::multimap<std::uint32_t, std::uint32_t>& adjacency, unsigned max_small) {
  // Rename LCCP's segments (numbered in address order) by their smallest supervoxel label.
  std::map<std::uint32_t, std::uint32_t> segment_name;
  for (const auto& [sv, seg] : sv_to_segment) segment_name.try_emplace(seg, sv);
  std::map<std::uint32_t, std::uint32_t> group;
  for (const auto& [sv, seg] : sv_to_segment) group[sv] = segment_name[seg];
  if (max_small == 0) return group;

  for (;;) {
    std::map<std::uint32_t, std::size_t> size;
    for (const auto& [sv, g] : group) ++size[g];
    std::map<std::uint32_t, std::set<std::uint32_t>> neighbours;
    for (const auto& [a, b] : adjacency) {
      const auto ga = group.find(a), gb = group.find(b);
      if (ga == group.end() || gb == group.end() || ga->second == gb->second) continue;
      neighbours[ga->second].insert(gb->second);
      neighbours[gb->second].insert(ga->second);
    }
    bool merged = false;
    for (const auto& [g, n] : size) {
      if (n > max_small) continue;
      const auto it = neighbours.find(g);
      if (it == neighbours.end()) continue;  // isolated: stays, min_points decides
      std::uint32_t target = g;
      std::size_t target_size = 0;
      for (std::uint32_t h : it->second) {  // ascending, strict >: ties to the smaller name
        if (size[h] > target_size) target = h, target_size = size[h];
      }
      // The merged group keeps the smaller name, so names stay "smallest supervoxel label".
      const std::uint32_t from = std::max(g, target), to = std::min(g, target);
      for (auto& [sv, h] : group) {
        if (h == from) h = to;
      }
      merged = true;
      break;  // sizes and neighbours changed: recount
    }
    if (!merged) return group;
  }
}

}  // namespace

std::vector<Segment> segment_objects(const PointCloud& cloud,
                                     const std::vector<std::size_t>& candidates,
                                     const SegmentationParams& params) {
  check_params(params);
  // Sorted and unique, so that the result does not depend on the order the caller listed them
  // in; non-finite points cannot be placed in a voxel and are left out.
  std::vector<std::size_t> points;
  points.reserve(candidates.size());
  for (std::size_t i : candidates) {
    if (i >= cloud.points.size()) {
      throw Error("segment_objects: candidate index " + std::to_string(i) + " beyond the cloud's " +
                  std::to_string(cloud.points.size()) + " points");
    }
    if (cloud.points[i].allFinite()) points.push_back(i);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.empty()) return {};

  auto input = std::make_shared<pcl::PointCloud<PointT>>();
  input->reserve(points.size());
  for (std::size_t i : points) {
    PointT p;
    p.x = cloud.points[i].x();
    p.y = cloud.points[i].y();
    p.z = cloud.points[i].z();
    if (cloud.has_colours()) {
      p.r = cloud.colours[i][0];
      p.g = cloud.colours[i][1];
      p.b = cloud.colours[i][2];
    } else {
      p.r = p.g = p.b = 0;
    }
    p.a = 255;
    input->push_back(p);
  }
  if (params.single_camera_transform) {
    // PCL's camera transform maps z to log z: points at or behind the camera have no voxel.
    if (std::any_of(input->begin(), input->end(), [](const PointT& p) { return p.z <= 0; })) {
      throw Error(
          "segment_objects: single_camera_transform needs every point in front of the "
          "camera (z > 0)");
    }
  }

  pcl::SupervoxelClustering<PointT> supervoxels(static_cast<float>(params.voxel_resolution),
                                                static_cast<float>(params.seed_resolution));
  supervoxels.setUseSingleCameraTransform(params.single_camera_transform);
  supervoxels.setColorImportance(static_cast<float>(params.colour_importance));
  supervoxels.setSpatialImportance(static_cast<float>(params.spatial_importance));
  supervoxels.setNormalImportance(static_cast<float>(params.normal_importance));
  supervoxels.setInputCloud(input);
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> clusters;
  supervoxels.extract(clusters);
  if (clusters.empty()) return {};
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<PointT> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(params.concavity_tolerance_deg));
  lccp.setSanityCheck(params.sanity_criterion);
  // A zero threshold switches the smoothness check off.
  lccp.setSmoothnessCheck(
      params.smoothness_threshold > 0, static_cast<float>(params.voxel_resolution),
      static_cast<float>(params.seed_resolution), static_cast<float>(params.smoothness_threshold));
  lccp.setKFactor(params.k_factor);
  // LCCP's own small-segment merging walks a boost::adjacency_list<setS, setS>, whose vertices
  // are ordered by heap address, so its result changes with the allocation history. It is off
  // here and done in merge_small_groups, in label order.
  lccp.setMinSegmentSize(0);
  lccp.setInputSupervoxels(clusters, adjacency);
  lccp.segment();
  std::map<std::uint32_t, std::uint32_t> sv_to_segment;
  lccp.getSupervoxelToSegmentMap(sv_to_segment);
  const std::map<std::uint32_t, std::uint32_t> sv_to_group =
      merge_small_groups(sv_to_segment, adjacency, params.min_supervoxel_segment_size);

  // Every input point gets the label of its voxel's supervoxel (0: no supervoxel), then its
  // group.
  const pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
  std::map<std::uint32_t, std::vector<std::size_t>> by_group;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto it = sv_to_group.find((*labelled)[k].label);
    if (it != sv_to_group.end()) by_group[it->second].push_back(points[k]);  // ascending
  }
  std::vector<Segment> segments;
  for (auto& [group, indices] : by_group) {
    if (indices.size() >= params.min_points) segments.push_back(Segment{std::move(indices)});
  }
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    return a.indices.front() < b.indices.front();
  });
  return segments;
}

void attach_near_points(const PointCloud& cloud, std::vector<Segment>& segments,
                        const std::vector<std::size_t>& near_points, double radius) {
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw Error("attach_near_points: radius must be positive");
  }
  // Segment points in a hash grid of cells `radius` wide: a point's neighbours within radius lie
  // in its 27 cells. The grid is only looked up, never iterated, and ties go to the smaller point
  // index, so the hash order does not reach the result. (A k-d tree took 3× longer to build.)
  const double cell = radius;
  auto key = [cell](const Eigen::Vector3f& p, int dx, int dy, int dz) {
    // Cell coordinates clamped and wrapped into 21 bits each: far-out points share cells, which
    // costs only time (the distance test decides), and the arithmetic cannot overflow.
    const auto c = [cell](float v, int d) {
      const double k = std::clamp(std::floor(v / cell), -1e9, 1e9) + d;
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(k)) & 0x1FFFFFu;
    };
    return (c(p.x(), dx) << 42) | (c(p.y(), dy) << 21) | c(p.z(), dz);
  };
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::size_t, std::size_t>>> grid;
  std::vector<char> taken(cloud.points.size(), 0);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (std::size_t i : segments[s].indices) {
      if (i >= cloud.points.size()) throw Error("attach_near_points: segment index out of range");
      if (!cloud.points[i].allFinite()) continue;
      grid[key(cloud.points[i], 0, 0, 0)].emplace_back(i, s);
      taken[i] = 1;
    }
  }
  const double r2 = radius * radius;
  std::vector<std::pair<std::size_t, std::size_t>> attached;  // (point, segment)
  for (std::size_t i : near_points) {
    if (i >= cloud.points.size()) throw Error("attach_near_points: point index out of range");
    const Eigen::Vector3f& p = cloud.points[i];
    if (taken[i] || !p.allFinite()) continue;
    taken[i] = 1;  // a duplicate in near_points is attached once
    // Against the segments' own points only, not those attached here, so that the order of
    // near_points does not matter.
    double best = r2;
    std::size_t best_point = 0, best_segment = segments.size();
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (const auto& [j, s] : it->second) {
            const double d2 = (cloud.points[j] - p).cast<double>().squaredNorm();
            if (d2 < best || (d2 == best && best_segment < segments.size() && j < best_point)) {
              best = d2, best_point = j, best_segment = s;
            }
          }
        }
      }
    }
    if (best_segment < segments.size()) attached.emplace_back(i, best_segment);
  }
  if (attached.empty()) return;
  for (const auto& [i, s] : attached) segments[s].indices.push_back(i);
  for (Segment& s : segments) std::sort(s.indices.begin(), s.indices.end());
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    if (a.indices.empty() || b.indices.empty()) return !a.indices.empty() && b.indices.empty();
    return a.indices.front() < b.indices.front();
  });
}

}  // namespace pileplan::grounding
