// The painter's order of convex objects: which object to paint first so that nearer ones cover
// farther ones. Two convex bodies that do not overlap have one order along every ray that meets
// both, so one ray through the overlap of their outlines decides each pair; the pairs give a
// graph, painted farthest-first in topological order (cycles, which three mutually overlapping
// sticks can form, are broken at the farthest object).
#pragma once

#include <vector>

#include "pileplan/grounding/drawing_camera.h"
#include "projected_scene.h"

namespace pileplan::grounding {

// Positions into `objects`, to paint in this order. Objects out of view are left out.
std::vector<int> painter_order(const std::vector<ProjectedObject>& objects,
                               const CameraProjection& camera);

}  // namespace pileplan::grounding
