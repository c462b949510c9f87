// Support ground truth by simulation, as the paper's Sec. V-A makes it: remove an object, let
// the rest run, and see what moves. The result is a truth file that `pileplan eval` reads.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/rest_check.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct RemovalTruthParams {
  PhysicsParams physics;
  double seconds = 3;               // each run without one object
  MotionThresholds moved;           // Y moved more than 1 cm or turned more than 5°: X supports Y
  RestParams rest;                  // the whole scene must be at rest first (2 mm / 2° in 3 s)
  double max_overlap = 0.001;       // [m] objects that penetrate deeper are an error
  double surface_distance = 0.003;  // [m] a static surface supports what rests on it: the
                                    // object's lowest point within this of the surface's top
  double contact_distance = 0.002;  // [m] objects this close touch (ties inside a cluster)
  // A removal run ends early once everything is still (docs/simulation.md: the same truth as
  // the full time on the measured piles, several times faster). Off: always `seconds`.
  bool stop_when_calm = true;
  CalmStop calm;
  // Y counts for X only if a chain of touching movable objects joins them (or Y touches X):
  // an object that something falling from elsewhere knocks over has not lost its support.
  // True: every Y that moved counts, as the paper's definition reads.
  bool count_knock_on = false;

  void validate() const;  // throws pileplan::Error naming the parameter
};

struct RemovalTruth {
  GroundTruth truth;  // transitively reduced, pairs sorted by scene order of (supporter, supported)
  // moved[x]: the objects (scene indices, sorted) that moved when x was removed and count;
  // empty for a surface.
  std::vector<std::vector<int>> moved;
  std::vector<std::vector<int>> knocked;  // moved too, but not joined to x by contacts
  std::vector<double> simulated;  // [s] each removal run lasted (early stop), 0 for static x
  // The unreduced relation: removal edges and static surfaces' edges, sorted.
  std::vector<std::pair<int, int>> edges;
  RestCheck rest;  // of the whole scene
};

// Static surfaces (something rests on them) are not removed; any other static object is.
// Throws pileplan::Error naming `source` and the object when the scene is invalid, two objects
// overlap deeper than max_overlap, or the scene left alone is not at rest.
RemovalTruth removal_truth(const Scene& scene, const RemovalTruthParams& params = {},
                           const std::string& source = "");

// The support of static surfaces alone: (s, y) for every static s and movable y whose lowest
// point lies within `distance` of s's top and above s's outline.
std::vector<std::pair<int, int>> surface_support(const Scene& scene, double distance);

// The truth is reduced with reduce_support_clusters (equilibrium_support.h), as eq's graph is.

}  // namespace pileplan::grounding
