// Contacts between scene objects, computed with FCL on shapes inflated by the contact margin.
#pragma once

#include <Eigen/Core>
#include <memory>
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

// Which of a fixed set of objects one moving object meets, for a path tested pose by pose:
// the others' FCL shapes are built once, and a query is a yes or no per pair (no contact
// points, no normals), which find_contacts on a whole scene would compute for every pair.
class IntersectionTest {
 public:
  IntersectionTest(const std::vector<Object>& others, double margin);
  ~IntersectionTest();
  IntersectionTest(const IntersectionTest&) = delete;
  IntersectionTest& operator=(const IntersectionTest&) = delete;
  // Indices into `others` that `moving` (grown by the margin too) intersects, ascending; only
  // the first one found with `first_only`.
  std::vector<int> hits(const Object& moving, bool first_only = false) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
