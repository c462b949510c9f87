// The pile generator: build (drop or place), settle, round, and keep the pile only if the
// rounded scene, rebuilt, stays at rest; otherwise the next seed.
#include "pileplan/grounding/pile_generator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>

#include "pile_motifs.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

using piles::Random;
using piles::Region;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// The axis-aligned bounds of a shape at its pose.
void bounds(const Object& o, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d r = o.orientation.normalized().toRotationMatrix();
  switch (o.shape) {
    case ShapeType::kBox:
      half = r.cwiseAbs() * (o.extents / 2);
      break;
    case ShapeType::kCylinder: {
      const Eigen::Vector3d a = r.col(2);
      for (int i = 0; i < 3; ++i)
        half[i] =
            std::abs(a[i]) * o.height / 2 + o.radius * std::sqrt(std::max(0.0, 1 - a[i] * a[i]));
      break;
    }
    case ShapeType::kSphere:
      half = Eigen::Vector3d::Constant(o.radius);
      break;
  }
  lo = o.position - half;
  hi = o.position + half;
}

// A random object of the random kind: boxes of 4–30 cm sides (half of them turned at random,
// the others lying flat at a random yaw), standing and lying cylinders, some spheres.
Object random_object(Random& rnd) {
  Object o;
  const double kind = rnd.uniform(0, 1);
  const Eigen::Quaterniond yaw(
      Eigen::AngleAxisd(rnd.uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ()));
  if (kind < 0.6) {
    o.shape = ShapeType::kBox;
    o.extents = {rnd.uniform(0.04, 0.30), rnd.uniform(0.04, 0.30), rnd.uniform(0.04, 0.30)};
    o.orientation = rnd.chance(0.5) ? rnd.rotation() : yaw;
  } else if (kind < 0.9) {
    o.shape = ShapeType::kCylinder;
    o.radius = rnd.uniform(0.02, 0.06);
    o.height = rnd.uniform(0.04, 0.30);
    o.orientation =
        rnd.chance(0.5)
            ? yaw
            : yaw * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  } else {
    o.shape = ShapeType::kSphere;
    o.radius = rnd.uniform(0.02, 0.06);
  }
  return o;
}

struct Calm {
  double linear, angular;  // [m/s], [rad/s]
};
// Still, as a body at rest in the 2 mm / 3 s sense must be; and slow enough for the next batch.
constexpr Calm kStill{0.0005, 0.01}, kSlow{0.005, 0.05};

// Runs until every movable body is slower than `calm_below` at the ends of two consecutive
// 0.1 s chunks, or for `seconds` at most. After each chunk `after_chunk` may take bodies out
// (ones that fell off).
void settle(PhysicsWorld& world, double seconds, Calm calm_below = kStill,
            const std::function<void(PhysicsWorld&)>& after_chunk = {}) {
  int calm = 0;
  for (double t = 0; t < seconds && calm < 2; t += 0.1) {
    world.run(0.1);
    if (after_chunk) after_chunk(world);
    bool slow = true;
    for (std::size_t i = 0; i < world.scene().objects.size() && slow; ++i)
      slow = world.scene().objects[i].is_static || !world.present(int(i)) ||
             (world.linear_speed(int(i)) < calm_below.linear &&
              world.angular_speed(int(i)) < calm_below.angular);
    calm = slow ? calm + 1 : 0;
  }
}

Object make_table(const PileParams& p) {
  Object table;
  table.id = "table";
  table.shape = ShapeType::kBox;
  table.extents = p.table_extents;
  table.position = p.table_centre;
  table.is_static = true;
  return table;
}

Region region_of(const PileParams& p) {
  return Region{p.region_centre, p.region_size, p.table_centre.z() + p.table_extents.z() / 2};
}

bool on_region(const PileParams& p, const Object& o) {
  const Region g = region_of(p);
  const Eigen::Vector2d d = (o.position.head<2>() - g.centre).cwiseAbs();
  const Eigen::Vector2d table_half = p.table_extents.head<2>() / 2;
  const Eigen::Vector2d t = (o.position.head<2>() - p.table_centre.head<2>()).cwiseAbs();
  return o.position.z() > g.top && (d.array() <= (g.size / 2).array() + p.region_slack).all() &&
         (t.array() <= table_half.array()).all();
}

// random: batches dropped from just above what lies below them, half aimed at an object that
// is already there; what falls off the table or rolls far from the region is taken away and
// replaced by a later drop.
std::optional<Scene> drop_pile(const PileParams& p, Random& rnd, std::string& why) {
  const Region g = region_of(p);
  Scene scene;
  scene.objects.push_back(make_table(p));
  int drops = 0;
  const int max_drops = 10 * p.objects + 20;
  auto movable = [&] { return static_cast<int>(scene.objects.size()) - 1; };
  while (movable() < p.objects) {
    const int first_new = static_cast<int>(scene.objects.size());
    const int batch = std::min(p.batch, p.objects - movable());
    for (int k = 0; k < batch; ++k) {
      if (++drops > max_drops) {
        why = "more than " + std::to_string(max_drops) + " drops (objects kept falling off)";
        return std::nullopt;
      }
      Object o = random_object(rnd);
      Eigen::Vector3d lo, hi;
      bounds(o, lo, hi);  // at the origin: the half sizes of its bounds
      const Eigen::Vector2d half_object = hi.head<2>();
      // Aimed so that the whole object starts over the region (as far as the region allows):
      // the near edge of the table is only a few centimetres from it.
      const Eigen::Vector2d half = g.size / 2;
      const Eigen::Vector2d inner = half - (0.6 * half).cwiseMin(half_object);
      // The lowest free height over a place: just above every bound that reaches into the
      // object's own. A place where another object of this batch lies below is tried again,
      // so that a batch falls side by side rather than as a column.
      double best_floor = INFINITY;
      Eigen::Vector2d best_xy = g.centre;
      for (int tries = 0; tries < 8; ++tries) {
        Eigen::Vector2d xy;
        if (first_new > 1 && rnd.chance(0.5)) {
          const Object& target = scene.objects[std::size_t(rnd.integer(1, first_new - 1))];
          xy = target.position.head<2>() + Eigen::Vector2d(rnd.normal(0.02), rnd.normal(0.02));
          xy = xy.cwiseMax(g.centre - inner).cwiseMin(g.centre + inner);
        } else {
          xy = g.centre +
               Eigen::Vector2d(rnd.uniform(-1, 1) * inner.x(), rnd.uniform(-1, 1) * inner.y());
        }
        double floor = g.top;
        bool on_new = false;
        for (std::size_t i = 1; i < scene.objects.size(); ++i) {
          Eigen::Vector3d olo, ohi;
          bounds(scene.objects[i], olo, ohi);
          if (xy.x() + half_object.x() >= olo.x() && xy.x() - half_object.x() <= ohi.x() &&
              xy.y() + half_object.y() >= olo.y() && xy.y() - half_object.y() <= ohi.y()) {
            floor = std::max(floor, ohi.z());
            on_new = on_new || static_cast<int>(i) >= first_new;
          }
        }
        if (floor < best_floor) best_floor = floor, best_xy = xy;
        if (!on_new) {
          best_floor = floor, best_xy = xy;
          break;
        }
      }
      o.position = {best_xy.x(), best_xy.y(), best_floor + hi.z() + 0.003};
      o.id = "drop" + std::to_string(drops);
      scene.objects.push_back(o);
    }
    PhysicsWorld world(scene, p.physics);
    // Off the table: take it out at once rather than simulate its fall to the floor.
    const bool last = movable() == p.objects;
    settle(world, last ? p.settle_seconds : p.settle_seconds / 2, last ? kStill : kSlow,
           [&](PhysicsWorld& w) {
             for (std::size_t i = 1; i < scene.objects.size(); ++i)
               if (w.present(int(i)) && w.pose(int(i)).position.z() < g.top) w.remove(int(i));
           });
    for (std::size_t i = 1; i < scene.objects.size(); ++i) {
      if (!world.present(int(i))) continue;
      Object now = scene.objects[i];
      now.position = world.pose(int(i)).position;
      if (!on_region(p, now)) world.remove(int(i));
    }
    scene = world.current_scene();
  }
  return scene;
}

// The hand-shaped kinds, turned as a whole by a random yaw about the region's centre, settled;
// a pile whose construction moves while settling (more than 1 cm / 5°) does not stand.
std::optional<Scene> shaped(const PileParams& p, Random& rnd, std::string& why) {
  const Region g = region_of(p);
  const Eigen::Quaterniond yaw(
      Eigen::AngleAxisd(rnd.uniform(-15, 15) * M_PI / 180, Eigen::Vector3d::UnitZ()));
  Scene scene;
  scene.objects.push_back(make_table(p));
  for (Object o : piles::shaped_pile(p.kind, p.objects, g, rnd)) {
    const Eigen::Vector3d c(g.centre.x(), g.centre.y(), 0);
    o.position = c + yaw * (o.position - c);
    o.orientation = (yaw * o.orientation).normalized();
    scene.objects.push_back(o);
  }
  for (std::size_t i = 1; i < scene.objects.size(); ++i)
    scene.objects[i].id = "o" + std::to_string(i);
  PhysicsWorld world(scene, p.physics);
  settle(world, p.settle_seconds);
  const MotionThresholds fell;
  for (std::size_t i = 1; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const Displacement d = displacement(o, Pose{o.position, o.orientation}, world.pose(int(i)));
    if (fell.exceeded(d)) {
      why = "object " + std::to_string(i) + " of the " + to_string(p.kind) + " moved " +
            fixed(d.distance * 1000, 1) + " mm / " + fixed(d.angle_deg, 1) + " deg while settling";
      return std::nullopt;
    }
  }
  return world.current_scene();
}

// Ids box_1, cyl_2, sph_3, ... in scene order; poses rounded.
Scene finish(const PileParams& p, const Scene& settled, std::uint64_t seed) {
  Scene s;
  s.description = "pileplan sim pile --kind " + std::string(to_string(p.kind)) + " --objects " +
                  std::to_string(p.objects) + " --seed " + std::to_string(seed);
  // Divided by a whole power of ten: the nearest double to the rounded decimal, written short.
  auto round_to = [](double v, double step) {
    const double per_unit = std::round(1 / step);
    return std::round(v * per_unit) / per_unit;
  };
  int k = 0;
  for (Object o : settled.objects) {
    if (!o.is_static) {
      ++k;
      const char* prefix = o.shape == ShapeType::kBox        ? "box_"
                           : o.shape == ShapeType::kCylinder ? "cyl_"
                                                             : "sph_";
      o.id = prefix + std::to_string(k);
      for (int i = 0; i < 3; ++i) o.position[i] = round_to(o.position[i], p.position_rounding);
      // Sizes to a tenth of a millimetre (the rest check runs on the rounded shapes).
      for (int i = 0; i < 3; ++i) o.extents[i] = round_to(o.extents[i], 1e-4);
      o.radius = round_to(o.radius, 1e-4);
      o.height = round_to(o.height, 1e-4);
      Eigen::Quaterniond q = o.orientation.normalized();
      if (q.w() < 0) q.coeffs() = -q.coeffs();  // one of the two signs, always the same
      if (o.shape == ShapeType::kSphere) q = Eigen::Quaterniond::Identity();
      for (int i = 0; i < 4; ++i) q.coeffs()[i] = round_to(q.coeffs()[i], p.quaternion_rounding);
      o.orientation = q;
    }
    s.objects.push_back(o);
  }
  return s;
}

}  // namespace

const char* to_string(PileKind kind) {
  switch (kind) {
    case PileKind::kRandom:
      return "random";
    case PileKind::kStack:
      return "stack";
    case PileKind::kTower:
      return "tower";
    case PileKind::kLean:
      return "lean";
    case PileKind::kOverhang:
      return "overhang";
    case PileKind::kTent:
      return "tent";
  }
  return "?";
}

std::optional<PileKind> pile_kind_from_string(const std::string& name) {
  for (PileKind k : {PileKind::kRandom, PileKind::kStack, PileKind::kTower, PileKind::kLean,
                     PileKind::kOverhang, PileKind::kTent})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

std::pair<int, int> pile_kind_objects(PileKind kind) {
  switch (kind) {
    case PileKind::kRandom:
      return {1, 25};
    case PileKind::kStack:
      return {1, 16};
    case PileKind::kTower:
      return {1, 24};
    case PileKind::kLean:
      return {2, 9};
    case PileKind::kOverhang:
      return {4, 9};
    case PileKind::kTent:
      return {2, 8};
  }
  return {0, 0};
}

void PileParams::validate() const {
  const auto [lo, hi] = pile_kind_objects(kind);
  if (objects < lo || objects > hi)
    throw Error("objects: the kind " + std::string(to_string(kind)) + " builds " +
                std::to_string(lo) + " to " + std::to_string(hi) + " objects, not " +
                std::to_string(objects));
  if (max_attempts < 1) throw Error("max_attempts: must be at least 1");
  if (batch < 1) throw Error("batch: must be at least 1");
  physics.validate();
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) throw Error(std::string(name) + ": must be positive");
  };
  positive(rest.seconds, "rest seconds");
  positive(rest.limits.distance, "rest distance");
  positive(rest.limits.angle_deg, "rest angle");
  positive(max_overlap, "max_overlap");
  positive(settle_seconds, "settle_seconds");
  positive(position_rounding, "position_rounding");
  positive(quaternion_rounding, "quaternion_rounding");
  if (!(std::isfinite(region_slack) && region_slack >= 0))
    throw Error("region_slack: must be non-negative");
  if (!(table_extents.array() > 0).all() || !table_extents.allFinite() || !table_centre.allFinite())
    throw Error("table: extents must be positive, the centre finite");
  if (!(region_size.array() > 0).all() || !region_size.allFinite() || !region_centre.allFinite())
    throw Error("region: its size must be positive, its centre finite");
}

std::uint64_t pile_retry_seed(std::uint64_t seed, int attempt) {
  if (attempt <= 0) return seed;
  // splitmix64 of (seed, attempt): seed + 1 would be the next pile's own seed in a run over
  // seeds S, S + 1, ..., which then counted one pile twice.
  std::uint64_t z = seed ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(attempt));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Pile generate_pile(const PileParams& params, const PileLog& log) {
  params.validate();
  for (int attempt = 0; attempt < params.max_attempts; ++attempt) {
    const std::uint64_t seed = pile_retry_seed(params.seed, attempt);
    Random rnd(seed);
    std::string why;
    const std::optional<Scene> built =
        params.kind == PileKind::kRandom ? drop_pile(params, rnd, why) : shaped(params, rnd, why);
    // A pile that still moves a little in the rest check (a slow roll, a settling rebuilt from
    // rounded poses) gets two more chances from where the check left it, if nothing fell off.
    std::optional<Scene> candidate = built;
    for (int check = 0; candidate && check < 3; ++check) {
      const Scene rounded = finish(params, *candidate, seed);
      candidate.reset();
      Pile pile;
      pile.json = scene_to_json(rounded);
      // What a reader of the file gets, bit for bit, is what is checked.
      pile.scene = parse_scene(pile.json, "(pile)");
      const auto overlaps = find_overlaps(pile.scene, params.max_overlap, params.physics);
      if (!overlaps.empty()) {
        const auto& o = overlaps.front();
        why = pile.scene.objects[std::size_t(o.a)].id + " and " +
              pile.scene.objects[std::size_t(o.b)].id + " overlap by " + fixed(o.depth * 1000, 2) +
              " mm";
        break;
      }
      pile.rest = check_rest(pile.scene, params.physics, params.rest);
      if (pile.rest.at_rest) {
        pile.seed = seed;
        pile.attempts = attempt + 1;
        return pile;
      }
      why = pile.scene.objects[std::size_t(pile.rest.object)].id + " moved " +
            fixed(pile.rest.motion.distance * 1000, 1) + " mm / " +
            fixed(pile.rest.motion.angle_deg, 1) + " deg in the " + fixed(params.rest.seconds, 1) +
            " s rest check";
      bool kept = pile.rest.end.objects.size() == pile.scene.objects.size();
      for (const Object& o : pile.rest.end.objects)
        kept = kept && (o.is_static || on_region(params, o));
      if (kept) candidate = pile.rest.end;
    }
    if (log)
      log("seed " + std::to_string(seed) + ": " + why +
          (attempt + 1 < params.max_attempts
               ? "; trying seed " + std::to_string(pile_retry_seed(params.seed, attempt + 1))
               : std::string()));
  }
  throw NoPileError("no " + std::string(to_string(params.kind)) + " pile of " +
                    std::to_string(params.objects) + " objects at rest from seed " +
                    std::to_string(params.seed) +
                    (params.max_attempts > 1
                         ? " and its " + std::to_string(params.max_attempts - 1) + " retry seeds"
                         : std::string()));
}

}  // namespace pileplan::grounding
