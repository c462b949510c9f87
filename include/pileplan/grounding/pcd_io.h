// Writing labelled clouds as PCD v0.7 files (the Point Cloud Library's format), without PCL.
#pragma once

#include <string>

#include "pileplan/grounding/depth_camera.h"

namespace pileplan::grounding {

// Writes `cloud` as an organised PCD v0.7 file: FIELDS x y z label, SIZE 4 4 4 4, TYPE F F F I,
// WIDTH/HEIGHT of the image, points in the camera frame with NaN where nothing was hit and
// label -1 there (PCL's PointXYZL reads the label as uint32 0xFFFFFFFF). VIEWPOINT is the
// origin, as the points are in the sensor's frame; the camera's pose in the world is kept in a
// comment line "# camera_in_world tx ty tz qw qx qy qz" that PCL skips. `binary` writes
// "DATA binary" (packed little-endian records of 16 bytes) instead of "DATA ascii" ("nan" for
// missing coordinates). The file is written beside its final name and renamed; errors throw
// pileplan::Error naming the file.
void write_pcd(const LabelledCloud& cloud, const std::string& path, bool binary = false);

// The same document as a string (what write_pcd writes).
std::string pcd_document(const LabelledCloud& cloud, bool binary = false);

}  // namespace pileplan::grounding
