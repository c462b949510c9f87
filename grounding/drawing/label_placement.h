// Where each object's label goes: on a part of the object that the camera sees (an object's
// centre is often behind another one), as far inside that part as the label needs, near the
// projected centre, and not over another label or a reserved area (title, legend).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "pileplan/grounding/drawing_camera.h"
#include "projected_scene.h"

namespace pileplan::grounding {

// `sizes[k]`: the label box (width, height) [px] of objects[k]. The answer has one entry per
// object: the label box's centre, or nothing when no part of the object is visible.
std::vector<std::optional<Eigen::Vector2d>> place_labels(
    const std::vector<ProjectedObject>& objects, const std::vector<Eigen::Vector2d>& sizes,
    const CameraProjection& camera, const std::vector<Eigen::AlignedBox2d>& reserved);

// For each cell of a grid with `step` px cells, the position (into `objects`) of the object
// that the ray through the cell's centre meets first, or -1.
std::vector<int> visible_owner(const std::vector<ProjectedObject>& objects,
                               const CameraProjection& camera, int step, int& columns, int& rows);

}  // namespace pileplan::grounding
