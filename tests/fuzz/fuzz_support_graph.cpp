// Fuzz target: the support-graph JSON reader, the writers, and Algorithm 1's correction on
// what was read (the first uncertain or unknown edge, if any).
#include <cstddef>
#include <cstdint>
#include <string>

#include "pileplan/error.h"
#include "pileplan/grounding/graph_correction.h"
#include "pileplan/grounding/support_graph.h"
#include "pileplan/grounding/support_graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pileplan::grounding;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const SupportGraph graph = parse_support_graph_json(text, "graph.json");
    (void)support_graph_to_json(graph);
    (void)support_graph_to_dot(graph);
    (void)support_graph_to_text(graph);
    if (graph.num_vertices() > 64) return 0;
    (void)graph.transitive_closure();
    (void)graph.transitive_reduction();
    for (const SupportEdge& e : graph.edges()) {
      if (e.label == SupportLabel::kCertain) continue;
      const SafeStepRecord step{graph.name(e.from), graph.name(e.to), "left"};
      (void)correct_support_graph(graph, step, true);
      (void)correct_support_graph(graph, step, false);
      break;
    }
  } catch (const pileplan::Error&) {
    // Rejected input.
  }
  return 0;
}
