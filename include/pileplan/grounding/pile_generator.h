// Piles made by physics: random objects dropped onto a table and settled, or hand-shaped piles
// (columns side by side, Jenga-like layers, boards leaning on blocks, Fig. 3b's overhang, tents)
// settled the same way. Every pile is at rest when rebuilt from its written, rounded poses, so
// that removal truth and plan execution start from a scene that stands.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/physics_world.h"
#include "pileplan/grounding/rest_check.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

// random: boxes, standing and lying cylinders and spheres dropped a few at a time.
// stack: columns of boxes standing side by side, touching; each box smaller than the one below.
// tower: Jenga-like layers of bars, crosswise from layer to layer, some layers with a gap.
// lean: boards leaning with their top edge on the side of a block, their foot on the table.
// overhang: Fig. 3b (a board overhanging its pedestal, held down by a box lying across it and a
//   tower), beside it a plank bridging two pillars.
// tent: pairs of boards leaning on each other; an odd object out stands alone.
enum class PileKind { kRandom, kStack, kTower, kLean, kOverhang, kTent };

const char* to_string(PileKind kind);
std::optional<PileKind> pile_kind_from_string(const std::string& name);
// How many movable objects a kind can build: [min, max].
std::pair<int, int> pile_kind_objects(PileKind kind);

struct PileParams {
  PileKind kind = PileKind::kRandom;
  int objects = 8;  // movable objects; the table comes on top
  std::uint64_t seed = 1;
  int max_attempts = 50;  // seeds tried: seed, then pile_retry_seed(seed, 1), ...
  PhysicsParams physics;
  RestParams rest;             // the written pile must pass this check
  double max_overlap = 0.001;  // [m] and no two objects may penetrate deeper
  // The table of examples/scenes (top at z = 0.8 m) and the region the pile is built on, in
  // front of the robot whose base is at the origin.
  Eigen::Vector3d table_centre{0.8, 0, 0.78};
  Eigen::Vector3d table_extents{0.8, 1.2, 0.04};
  Eigen::Vector2d region_centre{0.6, 0};
  Eigen::Vector2d region_size{0.3, 0.4};
  // random: objects dropped together, the longest settling per batch, and how far outside the
  // region an object may come to rest before it counts as fallen off and is replaced.
  int batch = 3;
  double settle_seconds = 4;
  double region_slack = 0.2;
  double position_rounding = 1e-6;    // [m] written poses are rounded to this
  double quaternion_rounding = 1e-7;  // quaternion components are rounded to this

  void validate() const;  // throws pileplan::Error naming the parameter
};

struct Pile {
  Scene scene;             // exactly as scene_to_json writes it and parse_scene reads it back
  std::string json;        // scene_to_json(scene)
  std::uint64_t seed = 0;  // the seed that made it
  int attempts = 0;        // seeds tried, the successful one included
  RestCheck rest;          // the check it passed
};

// The seed of a pile's attempt: `seed` itself first (attempt 0), then seeds mixed from it and
// the attempt, so that the retries of seed S never make the pile of seed S + 1.
std::uint64_t pile_retry_seed(std::uint64_t seed, int attempt);

// Progress for people: a line when a seed is given up and why.
using PileLog = std::function<void(const std::string& line)>;

// No seed within max_attempts gave a pile at rest.
class NoPileError : public Error {
 public:
  using Error::Error;
};

// Throws NoPileError when no seed within max_attempts gives a pile at rest, pileplan::Error
// for invalid parameters.
Pile generate_pile(const PileParams& params, const PileLog& log = {});

}  // namespace pileplan::grounding
