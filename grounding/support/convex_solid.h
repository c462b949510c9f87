// Boxes and cylinders (as prisms) as convex solids: vertices, edges and half-spaces, for the
// separating-axis test that gives reliable contact normals, and for contact patches.
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// Vertices, edges and half-spaces normals[k]·x <= offsets[k].
struct Solid {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::pair<int, int>> edges;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
};

Solid box_solid(const Object& o, double margin);
// The prism circumscribing the cylinder grown by `margin` (faces at distance radius + margin).
Solid prism_solid(const Object& o, double margin, int sides);
// A box or a cylinder's prism; spheres have no solid here.
Solid convex_solid(const Object& o, double margin, int cylinder_sides);

// The vertices of the part of `s` with n·x >= level: its vertices there and its edges' crossings.
std::vector<Eigen::Vector3d> slab_vertices(const Solid& s, const Eigen::Vector3d& n, double level);

// min over b of n·x minus max over a of n·x: how far `n` separates a from b (negative: overlap).
double separation(const Solid& a, const Solid& b, const Eigen::Vector3d& n);

// The contact normal from a into b by the separating-axis test over face normals and edge
// cross products; axes within `tie` [m] of the best are averaged (two edges that meet get the
// bisector of their faces).
Eigen::Vector3d separating_axis(const Solid& a, const Solid& b, double tie);

}  // namespace pileplan::grounding
