// The hand-shaped piles of the pile generator, placed exactly (faces touching, nothing
// overlapping) before physics settles them. Internal to the simulation library.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "pileplan/grounding/pile_generator.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding::piles {

// Uniform numbers from the raw bits of the generator: the same sequence with every standard
// library (std::uniform_real_distribution is implementation-defined).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  bool chance(double p) { return uniform(0, 1) < p; }
  int integer(int lo, int hi) {  // in [lo, hi]
    return lo + static_cast<int>(uniform(0, 1) * (hi - lo + 1) * (1 - 1e-12));
  }
  double normal(double sigma) {  // Box–Muller
    const double u = uniform(1e-12, 1), v = uniform(0, 1);
    return sigma * std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  }
  Eigen::Quaterniond rotation();  // uniformly distributed (Shoemake)

 private:
  std::mt19937_64 engine_;
};

struct Region {
  Eigen::Vector2d centre, size;
  double top = 0;  // the table's top [m]
};

// The objects of a hand-shaped kind (not kRandom), ids left empty; `count` within
// pile_kind_objects(kind).
std::vector<Object> shaped_pile(PileKind kind, int count, const Region& region, Random& random);

}  // namespace pileplan::grounding::piles
