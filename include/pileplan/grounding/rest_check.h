// Whether a scene is fit to simulate: no two objects overlap, and left alone nothing moves.
// The pile generator keeps only such scenes, and removal truth refuses any other.
#pragma once

#include <vector>

#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// Ends a run early once its verdict is settled: after `min_seconds`, at the end of a `window`
// after which no movable body could still move more than `moved`: its largest displacement so
// far plus `safety` times what it moved in the window (a mean speed, so that contact jitter
// does not count), scaled to the time left, stays within `moved`. At the start of a 3 s run
// that allows 2 mm/s and 1°/s; a body that has lost its support has sped up far beyond that by
// `min_seconds`. A body that already moved more than `moved` (its verdict cannot change) is
// not waited for, nor one that fell below every static object, which is taken away.
struct CalmStop {
  double min_seconds = 0.5;
  double window = 0.25;
  double safety = 2;
  MotionThresholds moved;  // 1 cm / 5°
};

// Runs `world` for `seconds` (whole steps), or less when `stop` is given and met, and returns,
// for each object of its scene, the largest displacement from the object's pose in the scene
// seen after any step (zero for static and removed objects).
std::vector<Displacement> run_and_track(PhysicsWorld& world, double seconds,
                                        const CalmStop* stop = nullptr);

struct Overlap {
  int a = 0, b = 0;  // scene indices, a < b
  double depth = 0;  // [m] of penetration
};
// Pairs of objects that penetrate each other deeper than `tolerance` [m] as the simulation's
// contact detection sees them (PhysicsWorld::penetrations), sorted by (a, b).
std::vector<Overlap> find_overlaps(const Scene& scene, double tolerance,
                                   const PhysicsParams& params = {});

struct RestParams {
  double seconds = 3;
  MotionThresholds limits{0.002, 2};  // "at rest": nothing moves more than 2 mm or turns 2°
};

struct RestCheck {
  bool at_rest = true;
  int object = -1;      // the object that moved most, relative to the limits (-1: none moved)
  Displacement motion;  // its largest displacement in the window
  std::vector<Displacement> max_motion;  // every object's, in scene order
  Scene end;                             // the scene at the end of the window
};
RestCheck check_rest(const Scene& scene, const PhysicsParams& params = {},
                     const RestParams& rest = {});

}  // namespace pileplan::grounding
