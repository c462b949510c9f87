// Reading and writing support graphs: JSON (both ways), Graphviz DOT (the paper's colours), text.
#pragma once

#include <stdexcept>
#include <string>

#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph.h"

namespace pileplan::grounding {

// {"objects": [ids], "parameters": {...}, "edges": [{"from", "to", "label", "support_ratio"?}]}
// where `from` supports `to`. `params` may be null (then no "parameters").
// With `unstable` (eq's objects that cannot be at rest, as ids), an "unstable" array too; with
// `held_falls` (eq's edges of what a safe lift would still drop), a "held_falls" array of edges;
// with `grounded` (eq's edges of what a surface holds up only through others), a "grounded" one.
std::string support_graph_to_json(const SupportGraph& graph, const SupportParams* params = nullptr,
                                  const std::vector<std::string>* unstable = nullptr,
                                  const std::vector<SupportEdge>* held_falls = nullptr,
                                  const std::vector<SupportEdge>* grounded = nullptr);

// eq's edges kept beside its support graph, for planning (SupportResult's fields of the names).
struct EdgesBeside {
  std::vector<SupportEdge> held_falls, grounded;
};

// Reads the JSON written by support_graph_to_json ("parameters" and "unstable" are ignored).
// The "held_falls" and "grounded" edges are checked and, with `beside`, returned there.
// Throws pileplan::Error naming the file and field.
SupportGraph parse_support_graph_json(const std::string& json_text, const std::string& source,
                                      EdgesBeside* beside = nullptr);
SupportGraph load_support_graph(const std::string& path);
// The graph to plan with from such a file: its edges and those beside the graph (as
// planning_graph() of support_analysis.h makes it).
SupportGraph load_planning_graph(const std::string& path);

// certain black, unknown blue, uncertain red (dashed, labelled with r_s); supporters drawn below.
std::string support_graph_to_dot(const SupportGraph& graph);

// One line per edge: "table -> box_1  certain".
std::string support_graph_to_text(const SupportGraph& graph);

// Renders DOT text to SVG with Graphviz's `dot`. Throws pileplan::Error when `dot` is not
// installed (ToolMissing) or fails.
std::string render_svg(const std::string& dot_text);

// Thrown by render_svg when the `dot` program cannot be found.
class ToolMissingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pileplan::grounding
