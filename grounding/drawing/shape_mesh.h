// A scene object as a convex polyhedron in the world frame: the faces that the painter fills and
// the edges it outlines. Round shapes become prisms (cylinders) and latitude-longitude spheres.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct MeshFace {
  std::vector<int> vertices;  // counter-clockwise seen from outside
  Eigen::Vector3d normal;     // outward, unit
  Eigen::Vector3d centroid;
};

struct MeshEdge {
  int a = 0, b = 0;         // vertices
  int left = 0, right = 0;  // the two faces that share it
  bool crease = false;      // a real edge of the shape (box edge, cylinder rim), not a facet seam
};

struct ShapeMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<MeshFace> faces;
  std::vector<MeshEdge> edges;
};

// `segments`: facets around a round outline (at least 8).
ShapeMesh shape_mesh(const Object& object, int segments = 48);

// Where the ray origin + t·direction enters the convex mesh: the smallest t ≥ 0 inside it, or
// nothing when it misses. An origin inside the mesh gives 0.
std::optional<double> ray_entry(const ShapeMesh& mesh, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& direction);

// Whether the point lies strictly inside the object (analytic shape, not the mesh).
bool contains(const Object& object, const Eigen::Vector3d& point);

}  // namespace pileplan::grounding
