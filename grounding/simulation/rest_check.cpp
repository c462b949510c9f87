// Rest and overlap checks: the window is the whole run, not one frame, so a stack that creeps
// slowly is caught as well as one that falls.
#include "pileplan/grounding/rest_check.h"

#include <algorithm>
#include <cmath>

namespace pileplan::grounding {

std::vector<Displacement> run_and_track(PhysicsWorld& world, double seconds, const CalmStop* stop) {
  const Scene& scene = world.scene();
  const int n = static_cast<int>(scene.objects.size());
  std::vector<Displacement> worst(static_cast<std::size_t>(n));
  const double dt = world.params().time_step;
  const long long steps = std::max(1LL, static_cast<long long>(std::ceil(seconds / dt - 1e-9)));
  // Below the lowest static object a body has left the scene for good.
  double floor = INFINITY;
  for (const Object& o : scene.objects)
    if (o.is_static)
      floor = std::min(floor, o.position.z() - o.extents.norm() - o.radius - o.height);
  const long long window =
      stop ? std::max(1LL, static_cast<long long>(std::llround(stop->window / dt))) : 0;
  std::vector<Pose> window_start;
  for (int i = 0; i < n; ++i) window_start.push_back(world.pose(i));
  for (long long k = 0; k < steps; ++k) {
    world.run(dt);
    for (int i = 0; i < n; ++i) {
      const Object& o = scene.objects[static_cast<std::size_t>(i)];
      if (o.is_static || !world.present(i)) continue;
      const Pose now = world.pose(i);
      const Displacement d = displacement(o, Pose{o.position, o.orientation}, now);
      auto& w = worst[static_cast<std::size_t>(i)];
      w.distance = std::max(w.distance, d.distance);
      w.angle_deg = std::max(w.angle_deg, d.angle_deg);
      if (stop && now.position.z() < floor) world.remove(i);
    }
    if (!stop || (k + 1) % window != 0) continue;
    const double left = double(steps - k - 1) / double(window);  // windows still to run
    bool calm = true;
    for (int i = 0; i < n; ++i) {
      const Object& o = scene.objects[static_cast<std::size_t>(i)];
      if (o.is_static || !world.present(i)) continue;
      const Pose now = world.pose(i);
      const Displacement d = displacement(o, window_start[static_cast<std::size_t>(i)], now);
      window_start[static_cast<std::size_t>(i)] = now;
      const Displacement& so_far = worst[static_cast<std::size_t>(i)];
      if (stop->moved.exceeded(so_far)) continue;
      calm = calm && so_far.distance + stop->safety * left * d.distance <= stop->moved.distance &&
             so_far.angle_deg + stop->safety * left * d.angle_deg <= stop->moved.angle_deg;
    }
    if (calm && double(k + 1) * dt >= stop->min_seconds) break;
  }
  return worst;
}

std::vector<Overlap> find_overlaps(const Scene& scene, double tolerance,
                                   const PhysicsParams& params) {
  PhysicsWorld world(scene, params);
  std::vector<Overlap> out;
  for (const auto& p : world.penetrations(tolerance)) out.push_back({p.a, p.b, -p.distance});
  return out;
}

RestCheck check_rest(const Scene& scene, const PhysicsParams& params, const RestParams& rest) {
  PhysicsWorld world(scene, params);
  RestCheck r;
  r.max_motion = run_and_track(world, rest.seconds);
  r.end = world.current_scene();
  double worst = 0;
  for (std::size_t i = 0; i < r.max_motion.size(); ++i) {
    const Displacement& d = r.max_motion[i];
    const double ratio =
        std::max(d.distance / rest.limits.distance, d.angle_deg / rest.limits.angle_deg);
    if (ratio > worst) {
      worst = ratio;
      r.object = static_cast<int>(i);
      r.motion = d;
    }
    if (rest.limits.exceeded(d)) r.at_rest = false;
  }
  return r;
}

}  // namespace pileplan::grounding
