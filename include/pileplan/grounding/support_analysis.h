// Support analysis (paper Sec. III-B, III-C): contacts, separating planes, act relations,
// the α_max strategies and uncertainty detection (UD), giving a support graph.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pileplan/grounding/equilibrium_support.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// α0: α_max = 0, nothing is unknown. α10N: near-vertical pairs get no edge.
// α10S: near-vertical pairs get edges both ways, labelled unknown.
// eq: static equilibrium instead of the paper's rules (equilibrium_support.h); UD and α_max do
// not apply to it.
enum class SupportStrategy { kAlpha0, kAlphaNoSupport, kAlphaSupport, kEquilibrium };

const char* to_string(SupportStrategy s);  // "a0", "a10n", "a10s", "eq"

struct SupportParams {
  SupportStrategy strategy = SupportStrategy::kAlphaNoSupport;
  double alpha_max_deg = 10.0;  // ignored by α0
  bool uncertainty_detection = true;
  double contact_margin = 0.01;    // δc [m]: every shape is inflated by it for contact detection
  double min_support_ratio = 0.7;  // r_s,min
  int polygon_sides = 32;          // sides of the polygon that approximates a circle
  // Candidate pairs from FCL's dynamic AABB tree; false tests all pairs (a baseline to compare).
  bool use_broad_phase = true;
  // The eq strategy's own parameters, its contact margin (equilibrium.patches.margin) too:
  // contact_margin is the geometric strategies' δc.
  EquilibriumSupportParams equilibrium;

  // Throws pileplan::Error if a value is out of range (names the parameter).
  void validate() const;
  double effective_alpha_max_deg() const {
    return strategy == SupportStrategy::kAlpha0 || strategy == SupportStrategy::kEquilibrium
               ? 0.0
               : alpha_max_deg;
  }
};

// A pair of objects in contact and what their separating plane says.
struct ContactPair {
  int a = 0, b = 0;  // object indices, a < b
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();  // unit, oriented upwards (z >= 0)
  double plane_angle_deg = 90;  // angle between the plane and the gravity vector
};

struct SupportResult {
  SupportGraph graph;                 // vertices in scene order, named by object id
  std::vector<ContactPair> contacts;  // sorted by (a, b)
  // eq only: objects that cannot be at rest even with the whole pile there (nominal case),
  // sorted scene indices; a badly perceived scene, or an object that is moving.
  std::vector<int> unstable;
  // eq only: what a safe lift would still drop (EquilibriumSupport::held_falls), sorted.
  std::vector<SupportEdge> held_falls;
  // eq only: what a surface holds up only through others (EquilibriumSupport::grounded).
  std::vector<SupportEdge> grounded;
};

SupportResult analyse_support(const Scene& scene, const SupportParams& params = {});

// The graph to plan with: the support graph and, for eq, the edges of what a safe lift would
// still drop, so that such a lift is not planned while that object is there, and of what rests
// on a surface only through others, so that it has a supporter to be lifted from.
SupportGraph planning_graph(const SupportResult& result);
// The same from a graph and eq's edges beside it (a graph file's, Python's): each edge of
// `held_falls` and `grounded` that the graph does not have is added.
SupportGraph planning_graph(SupportGraph graph, const std::vector<SupportEdge>& held_falls,
                            const std::vector<SupportEdge>& grounded);

}  // namespace pileplan::grounding
