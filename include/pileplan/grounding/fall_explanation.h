// Why an object fell in a step of the closed loop: what physics says of the scene just before
// the step (the removal truth of the acting object) beside what the planning graph said. The
// measure of where a support strategy's falls come from (docs/simulation.md, "Explaining falls").
#pragma once

#include <string>
#include <vector>

#include "pileplan/grounding/removal_truth.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// The removal truth's word on Y when X (the acting object) is gone from the scene before.
enum class FallTruth {
  kFalls,      // Y moves without X, joined to it by contacts: X held Y up
  kKnockedOn,  // Y moves without X, but only hit by something falling from elsewhere
  kStays,      // Y stays without X: the step itself moved Y (a drag, a push, the hand)
  kUnknown,    // the scene before could not be tested (not at rest even by the loose limits)
};
// The planning graph's word on X -> Y.
enum class FallGraph {
  kCertain,    // an edge X -> Y, certain
  kUncertain,  // an edge X -> Y, uncertain
  kPath,       // no edge, but a path X -> ... -> Y
  kReversed,   // only Y -> X (Y was thought to hold X up)
  kNone,       // nothing joins them
};
// How far an unintended fall went: a shift that leaves the object about where it was (a board
// that settles flat, a creep: turned less than 30° and moved less than 5 cm), over or down
// (toppled: more), or off the table (lost).
enum class FallSize { kShifted, kToppled, kLost };
FallSize fall_size(const Displacement& d, bool lost);

// "falls", "knocked-on", "stays", "unknown"; "certain", "uncertain", "path", "reversed", "none";
// "shifted", "toppled", "lost".
const char* to_string(FallTruth t);
const char* to_string(FallGraph g);
const char* to_string(FallSize s);

struct FallExplanation {
  std::string id;  // the object that fell
  FallTruth truth = FallTruth::kUnknown;
  FallGraph graph = FallGraph::kNone;
};

struct FallExplanationParams {
  // The removal truth, with rest limits loosened (2 cm, 10°): the loop's scene after a step
  // creeps by millimetres, which the truth's own 2 mm would refuse.
  RemovalTruthParams truth = loose_truth_params();
  static RemovalTruthParams loose_truth_params();
};

// `before`: the present objects just before the step; `graph`: the planning graph over them
// (vertex names = scene ids); `acting`: the object the step moved; `fallen`: what fell. An id
// not in `before` or `graph` is kUnknown / kNone. Throws pileplan::Error for an invalid scene.
std::vector<FallExplanation> explain_falls(const Scene& before, const SupportGraph& graph,
                                           const std::string& acting,
                                           const std::vector<std::string>& fallen,
                                           const FallExplanationParams& params = {});

}  // namespace pileplan::grounding
