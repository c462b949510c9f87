// Which way a hand can take an object out of the pile: straight up when nothing is above it,
// else first out (up and out, or sliding along what it rests on) from under what is above and
// then up — never through another object (a carried object is kinematic in the simulation, and
// one pushed through the pile flings it).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct WayOutParams {
  double distance = 0.3;  // how far up the object is carried at the end [m]
  double sample = 0.005;  // the path is tested every this [m]
  // Against what it touches now (within this), the object is shrunk by this, so that what it
  // lies on or leans against is no obstacle; against anything else it keeps its size [m].
  double clearance = 0.003;
  std::vector<double> out = {0.03, 0.06, 0.1, 0.15, 0.2};  // how far out first, tried in order [m]
  // What rests on the object is dragged along when it is pulled out from under: an object above
  // that touches it (within this) blocks every way but up [m].
  double touching = 0.002;
};

struct WayOut {
  // The legs (offsets, world frame, one after the other); empty when no way is free.
  std::vector<Eigen::Vector3d> legs;
  std::vector<int> above;  // objects the way straight up meets (scene indices, sorted)
};

// The way `object` of `scene` can be carried without meeting another object: straight up
// `distance`; else out along one of 16 ways (45° up and out, then level, each over eight headings
// starting from `outward`, in the table plane, e.g. away from the pile's middle) by the shortest
// of `out` that frees the way up, then up. No legs when every candidate meets something, or when
// an object above touches it (it rests on it, if not only on it) and is not `held` (by a hand: a
// safe step pulls an object out from under the one it secures); `above` then lists only those.
WayOut way_out(const Scene& scene, int object, const Eigen::Vector2d& outward,
               const WayOutParams& params = {}, const std::vector<int>& held = {});

}  // namespace pileplan::grounding
