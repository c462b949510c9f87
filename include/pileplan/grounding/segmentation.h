// Object candidates: supervoxels (PCL's SupervoxelClustering) merged by LCCP (locally convex
// connected patches), which cuts at concave edges, so boxes stacked on boxes come apart where
// Euclidean clustering would keep them as one.
#pragma once

#include <cstddef>
#include <vector>

#include "pileplan/grounding/point_cloud.h"

namespace pileplan::grounding {

// Defaults tuned on mOSD learn17–24, 33, 34 (Kinect, ~1 m): seed 0.04 and concavity 15° found
// 23 of 28 objects against 21 with seed 0.03 / 10°; voxels of 5 mm were twice as slow and no
// better. With single_camera_transform the resolutions hold at 1 m depth and scale with depth.
struct SegmentationParams {
  double voxel_resolution = 0.0075;  // m, supervoxel voxel size
  double seed_resolution = 0.04;     // m, supervoxel seed spacing
  double colour_importance = 0.0;
  double spatial_importance = 1.0;
  double normal_importance = 4.0;
  bool single_camera_transform = true;  // for one organised view in the camera frame
  double concavity_tolerance_deg = 15;  // LCCP
  double smoothness_threshold = 0.1;    // LCCP; 0 switches the smoothness check off
  unsigned k_factor = 0;                // LCCP extended convexity (0 or 1)
  bool sanity_criterion = true;         // LCCP
  // Segments of at most this many supervoxels merge into their largest neighbour (LCCP's rule,
  // done in label order here so that the result does not depend on heap addresses). 4, not 3:
  // a box side seen at a grazing angle (perception scene s04) otherwise stays a segment.
  unsigned min_supervoxel_segment_size = 4;
  std::size_t min_points = 100;  // segments with fewer points are dropped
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

// Selecting candidates by height (e.g. more than 8 mm above the table) loses the lowest part of
// every object, which costs small objects much of their coverage. This gives each point of
// `near_points` (indices into `cloud`, e.g. those 3–8 mm above the table) to the segment that
// holds its nearest segment point, when that lies within `radius` [m]; other points stay out.
// Segments stay ascending and ordered by their smallest index.
void attach_near_points(const PointCloud& cloud, std::vector<Segment>& segments,
                        const std::vector<std::size_t>& near_points, double radius = 0.01);

// Segmentation against a per-point ground-truth mask: for every true object, the segment with
// the largest overlap; coverage = overlap / object points, purity = overlap / segment points.
struct ObjectSegmentationScore {
  int object = 0;           // the true object's label
  std::size_t points = 0;   // of the object
  std::size_t segment = 0;  // index of the best segment (meaningless when overlap is 0)
  std::size_t overlap = 0;
  double coverage = 0;
  double purity = 0;
  bool found = false;  // coverage and purity both >= the threshold
};
struct SegmentationScore {
  std::vector<ObjectSegmentationScore> objects;  // by ascending object label
  std::size_t found = 0;
};

// `truth[i]`: the object label of point i, or -1 for points that belong to no object (table,
// invalid). Segment points with label -1 count against purity.
SegmentationScore score_segmentation(const std::vector<int>& truth,
                                     const std::vector<Segment>& segments, double threshold = 0.9);

// mOSD's labels: 0 invalid, 1–9 table, 10·k … 10·k+9 parts of object k−1 (k >= 2). Returns k−1
// for object points, −1 otherwise.
int mosd_object_label(std::uint32_t label);

}  // namespace pileplan::grounding
