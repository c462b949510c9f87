#include "pileplan/grounding/way_out.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "../contacts.h"

namespace pileplan::grounding {

namespace {

Object shrunk(Object o, double by) {
  switch (o.shape) {
    case ShapeType::kBox:
      for (int k = 0; k < 3; ++k) o.extents[k] = std::max(o.extents[k] - 2 * by, o.extents[k] / 2);
      break;
    case ShapeType::kCylinder:
      o.radius = std::max(o.radius - by, o.radius / 2);
      o.height = std::max(o.height - 2 * by, o.height / 2);
      break;
    case ShapeType::kSphere:
      o.radius = std::max(o.radius - by, o.radius / 2);
      break;
  }
  return o;
}

// The radius of a ball round the object's centre that holds it.
double bounding_radius(const Object& o) {
  switch (o.shape) {
    case ShapeType::kBox:
      return 0.5 * o.extents.norm();
    case ShapeType::kCylinder:
      return std::hypot(o.radius, 0.5 * o.height);
    case ShapeType::kSphere:
      return o.radius;
  }
  return 0;
}

}  // namespace

WayOut way_out(const Scene& scene, int object, const Eigen::Vector2d& outward,
               const WayOutParams& params, const std::vector<int>& held) {
  // The obstacles: only what the sweep could reach.
  const Object& moved = scene.objects[static_cast<std::size_t>(object)];
  double longest_out = 0;
  for (double o : params.out) longest_out = std::max(longest_out, o);
  const double reach = params.distance + longest_out + bounding_radius(moved);
  std::vector<Object> near;
  std::vector<int> index_of;  // obstacle -> scene index
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (static_cast<int>(i) != object && (scene.objects[i].position - moved.position).norm() <
                                             reach + bounding_radius(scene.objects[i])) {
      near.push_back(scene.objects[i]);
      index_of.push_back(static_cast<int>(i));
    }
  // What the object touches now (within the clearance) is tested against the object shrunk by
  // it: what it lies on or leans against is no obstacle to moving off it. Anything else is
  // tested against its full size: a shrunk sweep may pass within the clearance of it, and a
  // kinematic body that grazes an object flings it (a board lifted past the overhanging end of
  // a box on its neighbour sent the box off the table).
  std::vector<char> touches(near.size(), 0);
  for (int t : IntersectionTest(near, params.clearance / 2).hits(moved))
    touches[static_cast<std::size_t>(t)] = 1;  // both grown by half: within the clearance
  std::vector<Object> touching_now, apart;
  std::vector<int> touching_index, apart_index;
  for (std::size_t i = 0; i < near.size(); ++i) {
    (touches[i] ? touching_now : apart).push_back(near[i]);
    (touches[i] ? touching_index : apart_index).push_back(index_of[i]);
  }
  const IntersectionTest touching_test(touching_now, 0.0), apart_test(apart, 0.0);
  Object probe = shrunk(moved, params.clearance), full = moved;

  // Whether the straight leg from `from` by `offset` meets nothing; with `met`, every object it
  // meets (the whole leg is tested), else it stops at the first.
  auto clear = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& offset,
                   std::vector<int>* met = nullptr) {
    const int n = std::max(1, static_cast<int>(std::ceil(offset.norm() / params.sample)));
    bool free = true;
    for (int k = 1; k <= n; ++k) {
      probe.position = full.position = from + offset * (static_cast<double>(k) / n);
      for (const auto& [test, moving, index] : {std::tuple{&touching_test, &probe, &touching_index},
                                                std::tuple{&apart_test, &full, &apart_index}}) {
        const std::vector<int> hit = test->hits(*moving, met == nullptr);
        if (hit.empty()) continue;
        if (!met) return false;
        free = false;
        for (int h : hit) met->push_back((*index)[static_cast<std::size_t>(h)]);
      }
    }
    return free;
  };
  WayOut out;
  const Eigen::Vector3d up = params.distance * Eigen::Vector3d::UnitZ();
  const bool up_free = clear(moved.position, up, &out.above);
  std::sort(out.above.begin(), out.above.end());
  out.above.erase(std::unique(out.above.begin(), out.above.end()), out.above.end());
  if (up_free) {
    out.legs = {up};
    return out;
  }
  // What rests on it would be dragged along a way out from under it.
  std::vector<int> resting;
  for (int a : out.above) {
    if (std::find(held.begin(), held.end(), a) != held.end()) continue;
    if (!IntersectionTest({scene.objects[static_cast<std::size_t>(a)]}, params.touching)
             .hits(moved, true)
             .empty())
      resting.push_back(a);
  }
  if (!resting.empty()) {
    out.above = resting;
    return out;
  }
  const double start = outward.squaredNorm() > 1e-12 ? std::atan2(outward.y(), outward.x()) : 0.0;
  for (double elevation : {std::numbers::pi / 4, 0.0}) {
    // Headings nearest `outward` first: 0, +45°, -45°, +90°, ...
    for (int k : {0, 1, -1, 2, -2, 3, -3, 4}) {
      const double h = start + k * std::numbers::pi / 4;
      const Eigen::Vector3d d(std::cos(elevation) * std::cos(h), std::cos(elevation) * std::sin(h),
                              std::sin(elevation));
      // The legs out are tested as they grow: a longer one starts where a shorter one ended.
      double done = 0;
      for (double o : params.out) {
        if (o <= done) continue;
        if (!clear(moved.position + done * d, (o - done) * d)) break;
        done = o;
        if (clear(moved.position + o * d, up)) {
          out.legs = {o * d, up};
          return out;
        }
      }
    }
  }
  return out;
}

}  // namespace pileplan::grounding
