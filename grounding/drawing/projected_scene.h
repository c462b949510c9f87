// Scene objects as the camera sees them: meshes, which faces look at the eye, the faces' and
// the outline's picture polygons (clipped at the near plane). The painter, the depth order and
// the label placement all read this one projection.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <utility>
#include <vector>

#include "pileplan/grounding/drawing_camera.h"
#include "pileplan/grounding/scene.h"
#include "polygon2d.h"
#include "shape_mesh.h"

namespace pileplan::grounding {

struct ProjectedObject {
  int index = -1;  // into the scene
  ShapeMesh mesh;
  std::vector<Eigen::Vector3d> camera;  // mesh vertices in the camera frame
  std::vector<bool> front;              // per face: its outside faces the eye
  std::vector<Polygon2> faces;          // per face: picture polygon; empty when behind the eye
  Polygon2 outline;                     // the silhouette: hull of every projected face point
  Eigen::AlignedBox2d bounds;           // of the outline; empty when nothing is in front
  Eigen::Vector3d centre;               // the object's position (world)
  double distance = 0;                  // eye to the centre [m]

  bool in_view() const { return outline.size() >= 3; }
};

ProjectedObject project_object(const Object& object, int index, const CameraProjection& camera);

// The segment between two camera-frame points, clipped at the near plane, in picture
// coordinates; nothing when it lies wholly behind it.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> project_segment(
    const CameraProjection& camera, Eigen::Vector3d a, Eigen::Vector3d b);

}  // namespace pileplan::grounding
