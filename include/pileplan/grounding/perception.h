// The perception pipeline: point cloud(s) → table plane and world frame → segments → fitted
// primitives → a scene (ids box_1, cyl_2, sph_3, ... plus the static `table`), ready for
// support analysis.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/point_cloud.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/segmentation.h"
#include "pileplan/grounding/shape_fitting.h"
#include "pileplan/grounding/table_plane.h"
#include "pileplan/grounding/view_registration.h"

namespace pileplan::grounding {

struct PerceptionParams {
  TablePlaneParams table;
  SegmentationParams segmentation;
  ShapeFittingParams fitting;
  RegistrationParams registration;
  double min_height = 0.008;   // m above the table: lower points count as table
  double max_height = 1.0;     // m above the table: higher points are ignored
  double table_margin = 0.02;  // m: points outside the table's footprint by more are ignored
  // Points between attach_min_height and min_height above the table join the segment of their
  // nearest segment point within attach_radius (they are object bottoms more than table).
  double attach_min_height = 0.003;  // m; >= min_height switches attaching off
  double attach_radius = 0.01;       // m
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct PerceivedSegment {
  Segment segment;      // indices into PerceptionResult::cloud
  bool fitted = false;  // false: no model fitted (the scene omits it); see `reason`
  FittedShape shape;    // when fitted; shape.object.id is the scene id
  std::string reason;
};

// Everything but `table` is in the scene's world frame: the table's frame (z up, top at z = 0)
// for one view, the poses' frame for several.
struct PerceptionResult {
  Scene scene;       // objects, then the static table; camera_pose set
  PointCloud cloud;  // the (merged) input cloud, same indices as the input
  TablePlane table;  // as found, in the frame of the cloud it was found in
  std::vector<PerceivedSegment> segments;
  std::vector<Eigen::Isometry3d> camera_poses;  // per view (registered), in the scene's frame
  std::vector<StageTime> times;
};

// One organised or unorganised cloud in the camera frame.
PerceptionResult perceive(const PointCloud& cloud, const PerceptionParams& params = {});
// Several views with poses (registered and merged first; the poses give the world frame).
PerceptionResult perceive(const std::vector<CameraView>& views, const PerceptionParams& params,
                          const std::function<void(const std::string&)>& progress = {});

}  // namespace pileplan::grounding
