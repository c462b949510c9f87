// Updating the support graph after a safe bimanual step (paper Algorithm 1, last lines).
#pragma once

#include <string>

#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// A safe step acted on `target` T while `securing_hand` H_S secured `secured` S, because the
// edge (T, S) was uncertain.
struct SafeStepRecord {
  std::string target;
  std::string secured;
  std::string securing_hand;
};

struct CorrectedGraphs {
  // G_new: the graph after the step. When S fell into the hand, (H_S, S) is added (the hand now
  // holds S up); otherwise it is G_corr.
  SupportGraph resulting;
  // G_corr: the initial graph corrected by what was learnt. A fall confirms (T, S), now certain;
  // no fall refutes it, and the edge is removed.
  SupportGraph corrected_initial;
};

// Throws pileplan::Error when T or S is not a vertex or (T, S) is not an uncertain or unknown
// edge of `graph`.
// The hand becomes a vertex of G_new when it is not one yet.
CorrectedGraphs correct_support_graph(const SupportGraph& graph, const SafeStepRecord& step,
                                      bool fell);

}  // namespace pileplan::grounding
