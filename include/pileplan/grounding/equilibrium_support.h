// The support strategy `eq`: support from static equilibrium. X supports Y when Y cannot be at
// rest once X is gone (directly, or because what held Y fell too). Friction and masses are not
// known to a robot, so the removal test runs over a set of cases; an edge found in every case is
// certain, one found in some is uncertain (the planner then secures Y while it acts on X).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/static_equilibrium.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

struct EquilibriumSupportParams {
  // Every shape grown by 2 mm for the patches (gaps up to 4 mm touch; δc's 1 cm let 2 cm do):
  // a contact carries force only where the shapes meet, and objects a few millimetres apart do
  // not hold each other up.
  // Measured against the removal truth of 300 simulated piles (docs/support-analysis.md).
  ContactPatchParams patches{.margin = 0.002};
  EquilibriumParams equilibrium;  // its friction is replaced by each case's
  double friction_low = 0.3;
  double friction_high = 0.9;
  // The pile is seen at rest, so its friction is at least what holds it: where some object
  // cannot rest at friction_low, the cases start at the lowest of these many steps between
  // friction_low and friction_high at which it can (a lower one is ruled out, and there
  // everything rests only just). 0: at friction_low.
  int rest_friction_steps = 6;
  // Masses scaled by 1 ± this, heavier towards the top in one case and towards the bottom in
  // the other (a pile's ratios, not its scale, decide equilibrium); 0: nominal masses only.
  double mass_perturbation = 0.25;
  // Gravity tilted by this much [deg] towards ±x and ±y (four more cases of the removal test,
  // nominal masses, at the lowest friction the pile is seen to rest at: friction_low, or the
  // rest friction step above): what falls without x only then rests only just, and its
  // edge is uncertain. A tilted case never makes an edge uncertain by holding y (leaning
  // gravity can press y onto what is left). 0: upright only.
  double tilt_deg = 2;
  // Piles whose movable part that touches X has more objects than this solve a neighbourhood of
  // X (grown as things fall) instead of all of it; objects outside are held as if fixed.
  int local_threshold = 48;
  int local_hops = 3;

  void validate() const;  // throws pileplan::Error naming the parameter
};

// One combination of friction and masses the removal test ran with.
struct EquilibriumCase {
  double friction = 0;
  std::string masses;  // "nominal", "top-heavy", "bottom-heavy"
  std::string tilt;    // empty: upright gravity; else e.g. "gravity tilted 3 deg towards +x"
};

struct EquilibriumSupport {
  SupportGraph graph;  // vertices in scene order; edges certain or uncertain, reduced
  std::vector<EquilibriumCase> cases;
  // Objects that cannot be at rest even with the whole pile there (nominal masses, at the lowest
  // friction of `cases`).
  std::vector<int> unstable;
  // Why an uncertain edge is uncertain, per edge (from, to): the cases in which it holds.
  std::vector<std::pair<std::pair<int, int>, std::string>> reasons;
  std::vector<ContactPatch> patches;
  // What a safe lift would still drop: x -> z (uncertain, with its reason) where z falls
  // without x even while a hand holds y, for an uncertain edge x -> y (a safe lift of x secures
  // y). Not support in the removal test's sense (the reduction drops it for the path through
  // y), so not in `graph`; planning adds it (planning_graph in support_analysis.h). Sorted.
  std::vector<SupportEdge> held_falls;
  // What a static surface holds up only through others, none of which the object needs alone
  // (a block lying across three): s -> y (certain, with its reason) for such a y that has no
  // supporter in `graph`. The removal truth does not take a surface away, so this is not
  // support in its sense and not in `graph`; planning adds it (a lift needs a supporter).
  // Sorted by (to, from).
  std::vector<SupportEdge> grounded;
};

EquilibriumSupport equilibrium_support(const Scene& scene,
                                       const EquilibriumSupportParams& params = {});

// Transitive reduction over strongly connected components: an edge between two clusters stays
// when no path through a third cluster joins them; mutual support inside a cluster stays. Where
// several edges join the same two clusters, or inside a cluster, the edges between touching
// objects are kept, the others only when no touching one exists.
std::vector<std::pair<int, int>> reduce_support_clusters(
    int num_objects, const std::vector<std::pair<int, int>>& edges,
    const std::vector<std::pair<int, int>>& touching);

}  // namespace pileplan::grounding
