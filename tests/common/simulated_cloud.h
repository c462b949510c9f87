// Test helper: a rendered depth image (grounding/depth_camera.h) as the PointCloud that
// perception reads, labels kept (object index; 0xFFFFFFFF where nothing was hit).
#pragma once

#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/point_cloud.h"

namespace pileplan::test {

inline grounding::PointCloud to_point_cloud(const grounding::LabelledCloud& rendered) {
  grounding::PointCloud cloud;
  cloud.width = rendered.width;
  cloud.height = rendered.height;
  cloud.points = rendered.points;
  cloud.labels.reserve(rendered.labels.size());
  for (int l : rendered.labels) cloud.labels.push_back(static_cast<std::uint32_t>(l));
  return cloud;
}

}  // namespace pileplan::test
