// Object candidates: supervoxels (PCL's SupervoxelClustering) merged by LCCP (locally convex
// connected patches), which cuts at concave edges, so boxes stacked on boxes come apart where
// Euclidean clustering would keep them as one.
#pragma once

#include <cstddef>
#include <vector>

#include "pileplan/grounding/point_cloud.h"

namespace pileplan::grounding {

struct SegmentationParams {
  double voxel_resolution = 0.0075;   // m, supervoxel voxel size
  double seed_resolution = 0.03;      // m, supervoxel seed spacing
  double colour_importance = 0.0;
  double spatial_importance = 1.0;
  double normal_importance = 4.0;
  bool single_camera_transform = true;  // for one organised view in the camera frame
  double concavity_tolerance_deg = 10;  // LCCP
  double smoothness_threshold = 0.1;    // LCCP
  unsigned k_factor = 0;                // LCCP extended convexity (0 or 1)
  bool sanity_criterion = true;         // LCCP
  unsigned min_supervoxel_segment_size = 3;  // LCCP merges smaller segments into neighbours
  std::size_t min_points = 100;         // segments with fewer points are dropped
};

struct Segment {
  std::vector<std::size_t> indices;  // into the input cloud, ascending
};

// Segments the points `candidates` (indices into `cloud`, e.g. everything above the table) of
// `cloud`. Segments are ordered by their smallest index, so the output does not depend on
// container iteration order.
std::vector<Segment> segment_objects(const PointCloud& cloud,
                                     const std::vector<std::size_t>& candidates,
                                     const SegmentationParams& params = {});

// Segmentation against a per-point ground-truth mask: for every true object, the segment with
// the largest overlap; coverage = overlap / object points, purity = overlap / segment points.
struct ObjectSegmentationScore {
  int object = 0;             // the true object's label
  std::size_t points = 0;     // of the object
  std::size_t segment = 0;    // index of the best segment (meaningless when overlap is 0)
  std::size_t overlap = 0;
  double coverage = 0;
  double purity = 0;
  bool found = false;         // coverage and purity both >= the threshold
};
struct SegmentationScore {
  std::vector<ObjectSegmentationScore> objects;  // by ascending object label
  std::size_t found = 0;
};

// `truth[i]`: the object label of point i, or -1 for points that belong to no object (table,
// invalid). Segment points with label -1 count against purity.
SegmentationScore score_segmentation(const std::vector<int>& truth,
                                     const std::vector<Segment>& segments,
                                     double threshold = 0.9);

// mOSD's labels: 0 invalid, 1–9 table, 10·k … 10·k+9 parts of object k−1 (k >= 2). Returns k−1
// for object points, −1 otherwise.
int mosd_object_label(std::uint32_t label);

}  // namespace pileplan::grounding
