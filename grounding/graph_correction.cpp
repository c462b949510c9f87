#include "pileplan/grounding/graph_correction.h"

#include "pileplan/error.h"

namespace pileplan::grounding {

CorrectedGraphs correct_support_graph(const SupportGraph& graph, const SafeStepRecord& step,
                                      bool fell) {
  const int t = graph.find(step.target), s = graph.find(step.secured);
  if (t < 0)
    throw Error(SourceLocation{"", 0, 0, "target"}, "\"" + step.target + "\" is not in the graph");
  if (s < 0)
    throw Error(SourceLocation{"", 0, 0, "secured"},
                "\"" + step.secured + "\" is not in the graph");
  const auto edge = graph.edge(t, s);
  if (!edge)
    throw Error(SourceLocation{"", 0, 0, "secured"},
                "the graph has no edge " + step.target + " -> " + step.secured + " to validate");
  if (edge->label == SupportLabel::kCertain)
    throw Error(SourceLocation{"", 0, 0, "secured"},
                "the edge " + step.target + " -> " + step.secured +
                    " is certain; a safe step validates only an uncertain or unknown edge");
  if (step.securing_hand.empty())
    throw Error(SourceLocation{"", 0, 0, "hand"}, "the securing hand must be named");
  CorrectedGraphs out{graph, graph};
  if (fell) {
    // E_corr keeps (T, S), now validated; E_new = E ∪ {(H_S, S)}.
    out.corrected_initial.remove_edge(t, s);
    out.corrected_initial.add_edge({t, s, SupportLabel::kCertain, {}});
    out.resulting = out.corrected_initial;
    int h = out.resulting.find(step.securing_hand);
    if (h < 0) h = out.resulting.add_vertex(step.securing_hand);
    out.resulting.add_edge({h, s, SupportLabel::kCertain, {}});
  } else {
    // E_corr = E \ {(T, S)}: S did not need T from above.
    out.corrected_initial.remove_edge(t, s);
    out.resulting = out.corrected_initial;
  }
  return out;
}

}  // namespace pileplan::grounding
