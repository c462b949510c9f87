#include "projected_scene.h"

namespace pileplan::grounding {

namespace {

constexpr int kRoundSegments = 48;

// Sutherland–Hodgman against the plane z = near of the camera frame.
std::vector<Eigen::Vector3d> clip_near(const std::vector<Eigen::Vector3d>& poly) {
  constexpr double near = CameraProjection::kNear;
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& p = poly[i];
    const Eigen::Vector3d& q = poly[(i + 1) % poly.size()];
    const bool pin = p.z() >= near, qin = q.z() >= near;
    if (pin) out.push_back(p);
    if (pin != qin) out.push_back(p + (q - p) * ((near - p.z()) / (q.z() - p.z())));
  }
  return out;
}

}  // namespace

ProjectedObject project_object(const Object& object, int index, const CameraProjection& camera) {
  ProjectedObject po;
  po.index = index;
  po.mesh = shape_mesh(object, kRoundSegments);
  po.centre = object.position;
  po.distance = (object.position - camera.eye()).norm();
  po.camera.reserve(po.mesh.vertices.size());
  for (const Eigen::Vector3d& v : po.mesh.vertices) po.camera.push_back(camera.to_camera(v));
  Polygon2 all;
  for (const MeshFace& f : po.mesh.faces) {
    po.front.push_back(f.normal.dot(f.centroid - camera.eye()) < 0);
    std::vector<Eigen::Vector3d> cam;
    for (int v : f.vertices) cam.push_back(po.camera[v]);
    Polygon2 pic;
    for (const Eigen::Vector3d& c : clip_near(cam)) pic.push_back(camera.to_picture(c));
    all.insert(all.end(), pic.begin(), pic.end());
    po.faces.push_back(std::move(pic));
  }
  po.outline = convex_hull(std::move(all));
  for (const Eigen::Vector2d& p : po.outline) po.bounds.extend(p);
  return po;
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> project_segment(
    const CameraProjection& camera, Eigen::Vector3d a, Eigen::Vector3d b) {
  constexpr double near = CameraProjection::kNear;
  if (a.z() < near && b.z() < near) return std::nullopt;
  if (a.z() < near) a = a + (b - a) * ((near - a.z()) / (b.z() - a.z()));
  if (b.z() < near) b = b + (a - b) * ((near - b.z()) / (a.z() - b.z()));
  return std::make_pair(camera.to_picture(a), camera.to_picture(b));
}

}  // namespace pileplan::grounding
