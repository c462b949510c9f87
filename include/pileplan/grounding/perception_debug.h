// Debug output of perception for a person to check: the segmentation as a coloured cloud and,
// per camera view, an image with the segments coloured and the fitted shapes outlined.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/perception.h"

namespace pileplan::grounding {

struct DebugView {
  std::string name;                                                   // file stem of the image
  Eigen::Isometry3d camera_in_world = Eigen::Isometry3d::Identity();  // in the scene's frame
  CameraIntrinsics intrinsics;
};

// The colour of segment `i` (a fixed palette, so images of two runs compare).
std::array<std::uint8_t, 3> segment_colour(std::size_t i);

// Writes DIR/segments.pcd (the result's cloud, x y z rgb label: label = segment index + 1, 0
// elsewhere; table points grey, unsegmented points dark) and DIR/NAME.png per view (the
// coloured points projected into the view, fitted shapes outlined in white). Creates DIR.
// Returns the paths written. Throws pileplan::Error when a file cannot be written.
std::vector<std::string> write_perception_debug(const PerceptionResult& result,
                                                const std::vector<DebugView>& views,
                                                const std::string& dir);

}  // namespace pileplan::grounding
