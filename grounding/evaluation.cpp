#include "pileplan/grounding/evaluation.h"

#include "json_util.h"
#include "pileplan/error.h"
#include "pileplan/grounding/equilibrium_support.h"

namespace pileplan::grounding {

GroundTruth parse_ground_truth(const std::string& json_text, const std::string& source) {
  JsonReader r{source};
  const auto doc = r.parse(json_text);
  r.require_object(doc, "(document)");
  r.allow_keys(doc, "(document)", {"support", "why"});
  GroundTruth t;
  t.source = source;
  const auto& s = r.at(doc, "support", "(document)");
  if (!s.is_array()) r.fail("support", "must be an array of [supporter, supported] pairs");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string f = "support[" + std::to_string(i) + "]";
    if (!s[i].is_array() || s[i].size() != 2) r.fail(f, "must be a pair [supporter, supported]");
    t.support.emplace_back(r.string(s[i][0], f + "[0]"), r.string(s[i][1], f + "[1]"));
  }
  if (doc.contains("why")) t.why = r.string(doc.at("why"), "why");
  return t;
}

GroundTruth load_ground_truth(const std::string& path) {
  return parse_ground_truth(read_text_file(path), path);
}

std::string ground_truth_to_json(const GroundTruth& truth) {
  using nlohmann::json;
  std::string out = "{\n";
  if (!truth.why.empty()) out += "  \"why\": " + json(truth.why).dump() + ",\n";
  out += "  \"support\": [";
  for (std::size_t i = 0; i < truth.support.size(); ++i) {
    out += i == 0 ? "\n" : ",\n";
    out += "    [" + json(truth.support[i].first).dump() + ", " +
           json(truth.support[i].second).dump() + "]";
  }
  out += truth.support.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

SupportGraph truth_graph(const GroundTruth& truth, const Scene& scene) {
  SupportGraph g;
  for (const auto& o : scene.objects) g.add_vertex(o.id);
  for (std::size_t i = 0; i < truth.support.size(); ++i) {
    const auto& [a, b] = truth.support[i];
    const int from = scene.find(a), to = scene.find(b);
    const std::string f = "support[" + std::to_string(i) + "]";
    if (from < 0) throw Error({truth.source, 0, 0, f + "[0]"}, "\"" + a + "\" is not in the scene");
    if (to < 0) throw Error({truth.source, 0, 0, f + "[1]"}, "\"" + b + "\" is not in the scene");
    if (from == to) throw Error({truth.source, 0, 0, f}, "an object cannot support itself");
    g.add_edge({from, to, SupportLabel::kCertain, {}});
  }
  return g;
}

SupportGraph reduced_truth(const SupportGraph& truth) {
  std::vector<std::pair<int, int>> edges;
  for (const SupportEdge& e : truth.edges())
    if (e.from != e.to) edges.emplace_back(e.from, e.to);
  // Every truth edge counts as touching: the truth names no contacts, and where two edges join
  // the same two clusters both are the truth's word.
  SupportGraph out;
  for (int v = 0; v < truth.num_vertices(); ++v) out.add_vertex(truth.name(v));
  for (const auto& [a, b] : reduce_support_clusters(truth.num_vertices(), edges, edges))
    out.add_edge({a, b, SupportLabel::kCertain, {}});
  return out;
}

Evaluation evaluate(const SupportGraph& hypothesis, const SupportGraph& truth) {
  const SupportGraph reduced = reduced_truth(truth);
  Evaluation e;
  const auto hyp = hypothesis.edges();
  const auto gt = reduced.edges();
  e.hypothesis_edges = static_cast<int>(hyp.size());
  e.truth_edges = static_cast<int>(gt.size());
  for (const auto& h : hyp) {
    if (reduced.has_edge(h.from, h.to))
      ++e.true_positives;
    else
      e.false_positives.emplace_back(h.from, h.to);
  }
  for (const auto& t : gt)
    if (!hypothesis.has_edge(t.from, t.to)) e.missed.emplace_back(t.from, t.to);
  if (e.hypothesis_edges > 0) e.precision = double(e.true_positives) / e.hypothesis_edges;
  if (e.truth_edges > 0) e.recall = double(e.true_positives) / e.truth_edges;
  return e;
}

}  // namespace pileplan::grounding
