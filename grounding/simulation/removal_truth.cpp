// Removal truth: one run per movable object with that object taken away, then the relation
// reduced over clusters of mutual support (a tent's boards hold each other up).
#include "pileplan/grounding/removal_truth.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "pileplan/error.h"
#include "pileplan/grounding/equilibrium_support.h"

namespace pileplan::grounding {

namespace {

std::string field_of(const Scene& scene, int i) {
  return "objects[" + std::to_string(i) + "] \"" + scene.objects[std::size_t(i)].id + "\"";
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::vector<Eigen::Vector3d> box_corners(const Object& o) {
  std::vector<Eigen::Vector3d> c;
  const Eigen::Isometry3d t = o.pose();
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d local((k & 1 ? 0.5 : -0.5) * o.extents.x(),
                                (k & 2 ? 0.5 : -0.5) * o.extents.y(),
                                (k & 4 ? 0.5 : -0.5) * o.extents.z());
    c.push_back(t * local);
  }
  return c;
}

// The lowest point of a shape; for a face or a line lying lowest, its middle.
Eigen::Vector3d lowest_point(const Object& o) {
  switch (o.shape) {
    case ShapeType::kSphere:
      return o.position - Eigen::Vector3d(0, 0, o.radius);
    case ShapeType::kBox: {
      const auto c = box_corners(o);
      double low = INFINITY;
      for (const auto& p : c) low = std::min(low, p.z());
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (const auto& p : c)
        if (p.z() < low + 1e-3) sum += p, ++n;
      return {sum.x() / n, sum.y() / n, low};
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector3d a = o.orientation.normalized() * Eigen::Vector3d::UnitZ();
      const double az = a.z();
      if (std::abs(az) > 1 - 1e-9)  // standing: the bottom disk
        return o.position - Eigen::Vector3d(0, 0, o.height / 2);
      const Eigen::Vector3d end = o.position - (az > 0 ? 1 : az < 0 ? -1 : 0) * a * o.height / 2;
      const Eigen::Vector3d down = -(Eigen::Vector3d::UnitZ() - az * a).normalized();
      return end + o.radius * down;
    }
  }
  return o.position;
}

}  // namespace

void RemovalTruthParams::validate() const {
  physics.validate();
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) throw Error(std::string(name) + ": must be positive");
  };
  positive(seconds, "seconds");
  positive(moved.distance, "moved distance");
  positive(moved.angle_deg, "moved angle");
  positive(rest.seconds, "rest seconds");
  positive(rest.limits.distance, "rest distance");
  positive(rest.limits.angle_deg, "rest angle");
  positive(max_overlap, "max_overlap");
  positive(surface_distance, "surface_distance");
  positive(contact_distance, "contact_distance");
  if (stop_when_calm) {
    positive(calm.min_seconds, "calm min_seconds");
    positive(calm.window, "calm window");
    if (!(std::isfinite(calm.safety) && calm.safety >= 1))
      throw Error("calm safety: must be at least 1");
  }
}

std::vector<std::pair<int, int>> surface_support(const Scene& scene, double distance) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t s = 0; s < scene.objects.size(); ++s) {
    const Object& surface = scene.objects[s];
    if (!surface.is_static) continue;
    // The top and outline of a surface: boxes by their corners, round shapes by their bounds.
    Eigen::Vector3d lo, hi;
    if (surface.shape == ShapeType::kBox) {
      lo = Eigen::Vector3d::Constant(INFINITY);
      hi = -lo;
      for (const auto& p : box_corners(surface)) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    } else {
      const double r = surface.shape == ShapeType::kSphere
                           ? surface.radius
                           : std::hypot(surface.radius, surface.height / 2);
      lo = surface.position.array() - r;
      hi = surface.position.array() + r;
    }
    for (std::size_t y = 0; y < scene.objects.size(); ++y) {
      const Object& o = scene.objects[y];
      if (o.is_static) continue;
      const Eigen::Vector3d p = lowest_point(o);
      if (std::abs(p.z() - hi.z()) <= distance && p.x() >= lo.x() - distance &&
          p.x() <= hi.x() + distance && p.y() >= lo.y() - distance && p.y() <= hi.y() + distance)
        out.emplace_back(int(s), int(y));
    }
  }
  return out;
}

RemovalTruth removal_truth(const Scene& scene, const RemovalTruthParams& params,
                           const std::string& source) {
  validate_scene(scene, source);
  params.validate();
  const int n = static_cast<int>(scene.objects.size());

  const auto overlaps = find_overlaps(scene, params.max_overlap, params.physics);
  if (!overlaps.empty()) {
    const Overlap& o = overlaps.front();
    throw Error(SourceLocation{source, 0, 0, field_of(scene, o.a)},
                "overlaps \"" + scene.objects[std::size_t(o.b)].id + "\" by " +
                    fixed(o.depth * 1000, 1) + " mm (at most " +
                    fixed(params.max_overlap * 1000, 1) +
                    " mm allowed): the simulation would push them apart");
  }

  RemovalTruth result;
  result.rest = check_rest(scene, params.physics, params.rest);
  if (!result.rest.at_rest) {
    const Displacement& d = result.rest.motion;
    throw Error(SourceLocation{source, 0, 0, field_of(scene, result.rest.object)},
                "the scene is not at rest: left alone, this object moves " +
                    fixed(d.distance * 1000, 1) + " mm and turns " + fixed(d.angle_deg, 1) +
                    " deg within " + fixed(params.rest.seconds, 1) + " s (limits " +
                    fixed(params.rest.limits.distance * 1000, 1) + " mm, " +
                    fixed(params.rest.limits.angle_deg, 1) + " deg)");
  }

  // Contacts decide which objects a removal can take the support of (a chain of touching
  // movable objects from X) and break ties in the reduction. A surface touches what rests on it.
  const std::vector<std::pair<int, int>> surface = surface_support(scene, params.surface_distance);
  std::vector<std::pair<int, int>> touching;
  {
    const PhysicsWorld world(scene, params.physics);
    for (const auto& p : world.proximities(params.contact_distance))
      touching.emplace_back(p.a, p.b);
  }
  touching.insert(touching.end(), surface.begin(), surface.end());
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
  for (const auto& [a, b] : touching) {
    neighbours[std::size_t(a)].push_back(b);
    neighbours[std::size_t(b)].push_back(a);
  }
  // Everything touches the table: a chain runs through movable objects only.
  auto chained = [&](int x) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    std::vector<int> todo{x};
    seen[std::size_t(x)] = 1;
    while (!todo.empty()) {
      const int a = todo.back();
      todo.pop_back();
      for (int b : neighbours[std::size_t(a)])
        if (!seen[std::size_t(b)] && !scene.objects[std::size_t(b)].is_static) {
          seen[std::size_t(b)] = 1;
          todo.push_back(b);
        }
    }
    return seen;
  };

  result.moved.resize(std::size_t(n));
  result.knocked.resize(std::size_t(n));
  result.simulated.assign(std::size_t(n), 0.0);
  std::vector<std::pair<int, int>> edges = surface;
  for (int x = 0; x < n; ++x) {
    // A surface is not taken away (everything on it would fall): the rule above stands for it.
    // Any other static object is, like a movable one (a stand that a board leans on).
    if (scene.objects[std::size_t(x)].is_static &&
        std::any_of(surface.begin(), surface.end(), [x](const auto& e) { return e.first == x; }))
      continue;
    const std::vector<char> reach = chained(x);
    PhysicsWorld world(scene, params.physics);
    world.remove(x);
    CalmStop calm = params.calm;
    calm.moved = params.moved;
    const auto motion =
        run_and_track(world, params.seconds, params.stop_when_calm ? &calm : nullptr);
    result.simulated[std::size_t(x)] = world.time();
    for (int y = 0; y < n; ++y) {
      if (y == x || !params.moved.exceeded(motion[std::size_t(y)])) continue;
      if (reach[std::size_t(y)] || params.count_knock_on) {
        result.moved[std::size_t(x)].push_back(y);
        edges.emplace_back(x, y);
      } else {
        result.knocked[std::size_t(x)].push_back(y);
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  result.edges = edges;

  result.truth.source = source;
  result.truth.why =
      "Removal truth by simulation (Bullet): for each object X the scene ran " +
      fixed(params.seconds, 1) + " s without X; every Y that moved more than " +
      fixed(params.moved.distance * 100, 1) + " cm or turned more than " +
      fixed(params.moved.angle_deg, 1) + " deg gives X -> Y" +
      (params.count_knock_on ? std::string()
                             : " (if a chain of touching objects joins them: no knock-on)") +
      "; a static surface supports what rests on it; transitively reduced over clusters of "
      "mutual support.";
  for (const auto& [a, b] : reduce_support_clusters(n, edges, touching))
    result.truth.support.emplace_back(scene.objects[std::size_t(a)].id,
                                      scene.objects[std::size_t(b)].id);
  return result;
}

}  // namespace pileplan::grounding
