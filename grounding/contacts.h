// Contacts between scene objects, computed with FCL on shapes inflated by the contact margin.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct ObjectContacts {
  int a = 0, b = 0;  // object indices, a < b
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // unit, from a to b
};

// Every pair of objects whose shapes, each grown by `margin` in every direction, intersect.
// With `broad_phase` FCL's dynamic AABB tree proposes the candidate pairs; without it every pair
// is tested (the baseline for benchmarks and the reference for tests). Sorted by (a, b).
std::vector<ObjectContacts> find_contacts(const Scene& scene, double margin,
                                          bool broad_phase = true);

}  // namespace pileplan::grounding
