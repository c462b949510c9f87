// Support graphs: the analysis (every strategy, eq included), reading and writing graphs, and
// the comparison with ground truth.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>
#include <sstream>

#include "bindings.h"
#include "pileplan/error.h"
#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_graph_io.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::python {

using grounding::GroundTruth;
using grounding::SupportEdge;
using grounding::SupportGraph;
using grounding::SupportParams;
using grounding::SupportStrategy;

const std::vector<std::string>& support_param_names() {
  static const std::vector<std::string> names{
      "alpha_max",    "margin",        "min_support_ratio",  "polygon_sides",
      "friction_low", "friction_high", "mass_perturbation",  "tilt",
      "density",      "eq_margin",     "rest_friction_steps"};
  return names;
}

SupportParams support_params(const std::string& strategy, bool ud, const py::kwargs& extra) {
  static const std::map<std::string, SupportStrategy> names{
      {"a0", SupportStrategy::kAlpha0},
      {"a10n", SupportStrategy::kAlphaNoSupport},
      {"a10s", SupportStrategy::kAlphaSupport},
      {"eq", SupportStrategy::kEquilibrium}};
  std::string lower = strategy;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto it = names.find(lower);
  if (it == names.end())
    argument_error("strategy", "unknown strategy \"" + strategy + "\" (a0, a10n, a10s, eq)");
  SupportParams p;
  p.strategy = it->second;
  p.uncertainty_detection = ud;
  for (const auto& [key, value] : extra) {
    const std::string k = py::str(key);
    const auto& known = support_param_names();
    if (std::find(known.begin(), known.end(), k) == known.end())
      argument_error(
          k,
          "unknown support parameter (known: alpha_max, margin, min_support_ratio, "
          "polygon_sides, friction_low, friction_high, mass_perturbation, tilt, density, "
          "eq_margin, rest_friction_steps)");
    try {
      if (k == "alpha_max") p.alpha_max_deg = value.cast<double>();
      if (k == "margin") p.contact_margin = value.cast<double>();
      if (k == "min_support_ratio") p.min_support_ratio = value.cast<double>();
      if (k == "polygon_sides") p.polygon_sides = value.cast<int>();
      if (k == "friction_low") p.equilibrium.friction_low = value.cast<double>();
      if (k == "friction_high") p.equilibrium.friction_high = value.cast<double>();
      if (k == "mass_perturbation") p.equilibrium.mass_perturbation = value.cast<double>();
      if (k == "tilt") p.equilibrium.tilt_deg = value.cast<double>();
      if (k == "density") p.equilibrium.equilibrium.default_density = value.cast<double>();
      if (k == "eq_margin") p.equilibrium.patches.margin = value.cast<double>();
      if (k == "rest_friction_steps") p.equilibrium.rest_friction_steps = value.cast<int>();
    } catch (const py::cast_error&) {
      argument_error(k, "expected a number");
    }
  }
  try {
    p.validate();
  } catch (const pileplan::Error& e) {
    argument_error(e.where().field, e.message());
  }
  return p;
}

namespace {

// An edge as Python sees it: names, not vertex indices.
struct PyEdge {
  std::string source, target, label;
  std::optional<double> support_ratio;
  std::string reason;
};

PyEdge to_py(const SupportGraph& g, const SupportEdge& e) {
  return {g.name(e.from), g.name(e.to), to_string(e.label), e.support_ratio, e.reason};
}

std::vector<PyEdge> to_py(const SupportGraph& g, const std::vector<SupportEdge>& edges) {
  std::vector<PyEdge> out;
  for (const auto& e : edges) out.push_back(to_py(g, e));
  return out;
}

int vertex(const SupportGraph& g, const std::string& id) {
  const int v = g.find(id);
  if (v < 0) throw py::key_error("no object \"" + id + "\" in the support graph");
  return v;
}

std::vector<std::string> names_of(const SupportGraph& g, const std::vector<int>& vs) {
  std::vector<std::string> out;
  for (int v : vs) out.push_back(g.name(v));
  return out;
}

}  // namespace

grounding::SupportGraph PySupportGraph::planning_graph() const {
  return grounding::planning_graph(graph, held_falls, grounded);
}

namespace {

PySupportGraph analyse(const grounding::Scene& scene, const SupportParams& params) {
  const grounding::SupportResult r = grounding::analyse_support(scene, params);
  PySupportGraph g{r.graph, params, {}, r.held_falls, r.grounded};
  for (int i : r.unstable) g.unstable.push_back(scene.objects[static_cast<std::size_t>(i)].id);
  return g;
}

// The truth over the hypothesis's vertices; an id not among them names its field.
SupportGraph truth_over(const SupportGraph& hyp, const GroundTruth& truth) {
  std::vector<std::string> names;
  for (int v = 0; v < hyp.num_vertices(); ++v) names.push_back(hyp.name(v));
  SupportGraph g(names);
  for (std::size_t i = 0; i < truth.support.size(); ++i) {
    const auto& [a, b] = truth.support[i];
    const std::string ids[2] = {a, b};
    int v[2];
    for (int j = 0; j < 2; ++j) {
      v[j] = g.find(ids[j]);
      if (v[j] < 0)
        throw pileplan::Error(
            SourceLocation{truth.source, 0, 0,
                           "support[" + std::to_string(i) + "][" + std::to_string(j) + "]"},
            "unknown object \"" + ids[j] + "\" (not in the hypothesis)");
    }
    g.add_edge({v[0], v[1], grounding::SupportLabel::kCertain, std::nullopt});
  }
  return g;
}

struct PyEvaluation {
  grounding::Evaluation e;
  std::vector<std::pair<std::string, std::string>> missed, false_positives;
};

PyEvaluation evaluate(const PySupportGraph& hyp, const GroundTruth& truth) {
  PyEvaluation r;
  const SupportGraph t = truth_over(hyp.graph, truth);
  r.e = grounding::evaluate(hyp.graph, t);
  for (const auto& [a, b] : r.e.missed) r.missed.emplace_back(hyp.graph.name(a), hyp.graph.name(b));
  for (const auto& [a, b] : r.e.false_positives)
    r.false_positives.emplace_back(hyp.graph.name(a), hyp.graph.name(b));
  return r;
}

}  // namespace

void init_support(py::module_& m) {
  py::class_<PyEdge>(m, "Edge", "A support edge: `source` supports `target`.")
      .def_readonly("source", &PyEdge::source, "the supporter")
      .def_readonly("target", &PyEdge::target, "the supported object")
      .def_readonly("label", &PyEdge::label, "\"certain\", \"unknown\" or \"uncertain\"")
      .def_readonly("support_ratio", &PyEdge::support_ratio, "UD's r_s, or None")
      .def_readonly("reason", &PyEdge::reason, "eq: why the edge is uncertain, else \"\"")
      .def("__iter__",
           [](const PyEdge& e) { return py::iter(py::make_tuple(e.source, e.target, e.label)); })
      .def("__eq__",
           [](const PyEdge& a, const PyEdge& b) {
             return a.source == b.source && a.target == b.target && a.label == b.label;
           })
      .def("__hash__",
           [](const PyEdge& e) { return py::hash(py::make_tuple(e.source, e.target, e.label)); })
      .def("__repr__", [](const PyEdge& e) {
        return "Edge(" + py::repr(py::str(e.source)).cast<std::string>() + ", " +
               py::repr(py::str(e.target)).cast<std::string>() + ", " +
               py::repr(py::str(e.label)).cast<std::string>() + ")";
      });

  py::class_<PySupportGraph>(m, "SupportGraph",
                             "Which object holds up which: vertices are object ids, an edge "
                             "(A, B) says A supports B.")
      .def_property_readonly("vertices",
                             [](const PySupportGraph& g) {
                               std::vector<std::string> v;
                               for (int i = 0; i < g.graph.num_vertices(); ++i)
                                 v.push_back(g.graph.name(i));
                               return v;
                             })
      .def_property_readonly(
          "edges", [](const PySupportGraph& g) { return to_py(g.graph, g.graph.edges()); },
          "all edges, sorted by (source, target) in scene order")
      .def_readonly("unstable", &PySupportGraph::unstable,
                    "eq: objects that cannot be at rest even with the whole pile there")
      .def_property_readonly(
          "held_falls", [](const PySupportGraph& g) { return to_py(g.graph, g.held_falls); },
          "eq: edges beside the graph, what a safe lift would still drop (plan_scene plans "
          "with them)")
      .def_property_readonly(
          "grounded", [](const PySupportGraph& g) { return to_py(g.graph, g.grounded); },
          "eq: edges beside the graph, what a surface holds up only through others (plan_scene "
          "plans with them)")
      .def(
          "supporters",
          [](const PySupportGraph& g, const std::string& id) {
            return names_of(g.graph, g.graph.supporters(vertex(g.graph, id)));
          },
          py::arg("id"), "the objects that support `id` (its predecessors)")
      .def(
          "supported",
          [](const PySupportGraph& g, const std::string& id) {
            return names_of(g.graph, g.graph.supported(vertex(g.graph, id)));
          },
          py::arg("id"), "the objects that `id` supports (its successors)")
      .def(
          "predecessors",
          [](const PySupportGraph& g, const std::string& id) {
            return names_of(g.graph, g.graph.supporters(vertex(g.graph, id)));
          },
          py::arg("id"))
      .def(
          "successors",
          [](const PySupportGraph& g, const std::string& id) {
            return names_of(g.graph, g.graph.supported(vertex(g.graph, id)));
          },
          py::arg("id"))
      .def(
          "edge",
          [](const PySupportGraph& g, const std::string& a, const std::string& b) -> py::object {
            const auto e = g.graph.edge(vertex(g.graph, a), vertex(g.graph, b));
            if (!e) return py::none();
            return py::cast(to_py(g.graph, *e));
          },
          py::arg("source"), py::arg("target"), "the edge (source, target), or None")
      .def(
          "has_edge",
          [](const PySupportGraph& g, const std::string& a, const std::string& b) {
            const int u = g.graph.find(a), v = g.graph.find(b);
            return u >= 0 && v >= 0 && g.graph.has_edge(u, v);
          },
          py::arg("source"), py::arg("target"))
      .def(
          "__len__", [](const PySupportGraph& g) { return g.graph.edges().size(); },
          "the number of edges")
      .def(
          "to_json",
          [](const PySupportGraph& g) {
            return grounding::support_graph_to_json(
                g.graph, g.params ? &*g.params : nullptr, g.equilibrium() ? &g.unstable : nullptr,
                g.equilibrium() ? &g.held_falls : nullptr, g.equilibrium() ? &g.grounded : nullptr);
          },
          "the text of `pileplan support --format json`")
      .def(
          "to_dot",
          [](const PySupportGraph& g) { return grounding::support_graph_to_dot(g.graph); },
          "Graphviz DOT in the paper's colours")
      .def("to_text",
           [](const PySupportGraph& g) { return grounding::support_graph_to_text(g.graph); })
      .def("transitive_reduction",
           [](const PySupportGraph& g) {
             return PySupportGraph{g.graph.transitive_reduction(), std::nullopt, {}, {}, {}};
           })
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& source) {
            grounding::EdgesBeside beside;
            SupportGraph g = grounding::parse_support_graph_json(text, source, &beside);
            return PySupportGraph{std::move(g),
                                  std::nullopt,
                                  {},
                                  std::move(beside.held_falls),
                                  std::move(beside.grounded)};
          },
          py::arg("text"), py::arg("source") = "<string>")
      .def("__repr__", [](const PySupportGraph& g) {
        return "<SupportGraph " + std::to_string(g.graph.num_vertices()) + " objects, " +
               std::to_string(g.graph.edges().size()) + " edges>";
      });

  m.def(
      "load_support_graph",
      [](const std::string& path) {
        grounding::EdgesBeside beside;
        SupportGraph g =
            grounding::parse_support_graph_json(planner::read_text_file(path), path, &beside);
        return PySupportGraph{std::move(g),
                              std::nullopt,
                              {},
                              std::move(beside.held_falls),
                              std::move(beside.grounded)};
      },
      py::arg("path"), "Reads a support graph file (JSON of `pileplan support`).");

  m.def(
      "_support_graph",
      [](const grounding::Scene& scene, const std::string& strategy, bool ud,
         const py::kwargs& kw) {
        const SupportParams p = support_params(strategy, ud, kw);
        py::gil_scoped_release release;
        return analyse(scene, p);
      },
      py::arg("scene"), py::arg("strategy"), py::arg("ud"));

  // The same analysis timed in C++ only: what the Python call adds is measured against it.
  m.def(
      "_support_graph_seconds",
      [](const grounding::Scene& scene, const std::string& strategy, bool ud, int repeats,
         const py::kwargs& kw) {
        const SupportParams p = support_params(strategy, ud, kw);
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < repeats; ++i) analyse(scene, p);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
               std::max(repeats, 1);
      },
      py::arg("scene"), py::arg("strategy"), py::arg("ud"), py::arg("repeats"));

  py::class_<GroundTruth>(m, "GroundTruth", "Support ground truth: (supporter, supported) pairs.")
      .def(py::init([](std::vector<std::pair<std::string, std::string>> support, std::string why) {
             return GroundTruth{std::move(support), std::move(why), "<GroundTruth>"};
           }),
           py::arg("support"), py::arg("why") = "")
      .def_readonly("support", &GroundTruth::support)
      .def_readonly("why", &GroundTruth::why)
      .def_readonly("source", &GroundTruth::source)
      .def("to_json", &grounding::ground_truth_to_json)
      .def_static("from_json", &grounding::parse_ground_truth, py::arg("text"),
                  py::arg("source") = "<string>")
      .def("__repr__", [](const GroundTruth& t) {
        return "<GroundTruth " + std::to_string(t.support.size()) + " pairs>";
      });
  m.def("load_truth", &grounding::load_ground_truth, py::arg("path"),
        "Reads a ground-truth file ({\"support\": [[supporter, supported], ...]}).");

  py::class_<PyEvaluation>(m, "Evaluation", "Precision and recall (the paper's eq. 6).")
      .def_property_readonly("precision", [](const PyEvaluation& e) { return e.e.precision; })
      .def_property_readonly("recall", [](const PyEvaluation& e) { return e.e.recall; })
      .def_property_readonly("true_positives",
                             [](const PyEvaluation& e) { return e.e.true_positives; })
      .def_property_readonly("hypothesis_edges",
                             [](const PyEvaluation& e) { return e.e.hypothesis_edges; })
      .def_property_readonly("truth_edges", [](const PyEvaluation& e) { return e.e.truth_edges; })
      .def_readonly("missed", &PyEvaluation::missed,
                    "edges of the reduced truth the hypothesis lacks")
      .def_readonly("false_positives", &PyEvaluation::false_positives,
                    "edges of the hypothesis the reduced truth lacks")
      .def("__repr__", [](const PyEvaluation& e) {
        std::ostringstream s;
        s.precision(3);
        s << "Evaluation(precision=" << e.e.precision << ", recall=" << e.e.recall
          << ", missed=" << e.missed.size() << ", false_positives=" << e.false_positives.size()
          << ")";
        return s.str();
      });
  m.def("_evaluate", &evaluate, py::arg("hypothesis"), py::arg("truth"));
}

}  // namespace pileplan::python
