#include "depth_order.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace pileplan::grounding {

namespace {

// Overlaps smaller than this (px²) are slivers along a shared outline: no order needed.
constexpr double kMinOverlap = 0.25;

}  // namespace

std::vector<int> painter_order(const std::vector<ProjectedObject>& objects,
                               const CameraProjection& camera) {
  const int n = static_cast<int>(objects.size());
  std::vector<std::vector<int>> nearer(n);  // i -> objects that cover i somewhere
  std::vector<int> farther_count(n, 0);     // how many objects must be painted before i
  for (int i = 0; i < n; ++i) {
    if (!objects[i].in_view()) continue;
    for (int j = i + 1; j < n; ++j) {
      if (!objects[j].in_view() || !objects[i].bounds.intersects(objects[j].bounds)) continue;
      const Polygon2 overlap = clip_convex(objects[i].outline, objects[j].outline);
      if (overlap.size() < 3 || std::abs(signed_area(overlap)) < kMinOverlap) continue;
      const Eigen::Vector3d dir = camera.ray(centroid(overlap));
      const auto ti = ray_entry(objects[i].mesh, camera.eye(), dir);
      const auto tj = ray_entry(objects[j].mesh, camera.eye(), dir);
      if (!ti || !tj || *ti == *tj) continue;
      const int front = *ti < *tj ? i : j, back = front == i ? j : i;
      nearer[back].push_back(front);
      ++farther_count[front];
    }
  }
  // Kahn's algorithm, the farthest ready object first; ties by position, for determinism.
  auto farther = [&](int a, int b) {
    if (objects[a].distance != objects[b].distance)
      return objects[a].distance < objects[b].distance;
    return a > b;
  };
  std::priority_queue<int, std::vector<int>, decltype(farther)> ready(farther);
  std::vector<bool> done(n, false);
  int remaining = 0;
  for (int i = 0; i < n; ++i) {
    if (!objects[i].in_view()) continue;
    ++remaining;
    if (farther_count[i] == 0) ready.push(i);
  }
  std::vector<int> order;
  while (remaining > 0) {
    int next = -1;
    if (!ready.empty()) {
      next = ready.top();
      ready.pop();
      if (done[next]) continue;
    } else {  // a cycle: paint its farthest object now
      for (int i = 0; i < n; ++i)
        if (objects[i].in_view() && !done[i] && (next < 0 || farther(next, i))) next = i;
    }
    done[next] = true;
    --remaining;
    order.push_back(next);
    for (int k : nearer[next])
      if (!done[k] && --farther_count[k] == 0) ready.push(k);
  }
  return order;
}

}  // namespace pileplan::grounding
