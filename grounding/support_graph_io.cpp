#include "pileplan/grounding/support_graph_io.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "json_util.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

std::string support_graph_to_json(const SupportGraph& g, const SupportParams* params,
                                  const std::vector<std::string>* unstable,
                                  const std::vector<SupportEdge>* held_falls,
                                  const std::vector<SupportEdge>* grounded) {
  nlohmann::ordered_json doc;
  doc["objects"] = nlohmann::ordered_json::array();
  for (int v = 0; v < g.num_vertices(); ++v) doc["objects"].push_back(g.name(v));
  if (params) {
    doc["parameters"] = {{"strategy", to_string(params->strategy)},
                         {"alpha_max_deg", params->effective_alpha_max_deg()},
                         {"uncertainty_detection", params->uncertainty_detection},
                         {"contact_margin", params->contact_margin},
                         {"min_support_ratio", params->min_support_ratio},
                         {"polygon_sides", params->polygon_sides}};
    if (params->strategy == SupportStrategy::kEquilibrium)
      doc["parameters"]["eq_margin"] = params->equilibrium.patches.margin;
  }
  auto edge_json = [&](const SupportEdge& e) {
    nlohmann::ordered_json j = {
        {"from", g.name(e.from)}, {"to", g.name(e.to)}, {"label", to_string(e.label)}};
    if (e.support_ratio) j["support_ratio"] = *e.support_ratio;
    if (!e.reason.empty()) j["reason"] = e.reason;
    return j;
  };
  doc["edges"] = nlohmann::ordered_json::array();
  for (const auto& e : g.edges()) doc["edges"].push_back(edge_json(e));
  if (unstable) doc["unstable"] = *unstable;
  if (held_falls) {
    doc["held_falls"] = nlohmann::ordered_json::array();
    for (const auto& e : *held_falls) doc["held_falls"].push_back(edge_json(e));
  }
  if (grounded) {
    doc["grounded"] = nlohmann::ordered_json::array();
    for (const auto& e : *grounded) doc["grounded"].push_back(edge_json(e));
  }
  return doc.dump(2) + "\n";
}

SupportGraph parse_support_graph_json(const std::string& json_text, const std::string& source,
                                      EdgesBeside* beside) {
  JsonReader r{source};
  const auto doc = r.parse(json_text);
  r.require_object(doc, "(document)");
  r.allow_keys(doc, "(document)",
               {"objects", "parameters", "edges", "unstable", "held_falls", "grounded"});
  SupportGraph g;
  const auto& objs = r.at(doc, "objects", "(document)");
  if (!objs.is_array()) r.fail("objects", "must be an array of ids");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string f = "objects[" + std::to_string(i) + "]";
    const std::string id = r.string(objs[i], f);
    if (g.find(id) >= 0) r.fail(f, "duplicate id \"" + id + "\"");
    g.add_vertex(id);
  }
  auto edge_at = [&](const nlohmann::json& j, const std::string& f) {
    r.require_object(j, f);
    r.allow_keys(j, f, {"from", "to", "label", "support_ratio", "reason"});
    SupportEdge e;
    const std::string from = r.string(r.at(j, "from", f), f + ".from");
    const std::string to = r.string(r.at(j, "to", f), f + ".to");
    e.from = g.find(from);
    e.to = g.find(to);
    if (e.from < 0) r.fail(f + ".from", "\"" + from + "\" is not in \"objects\"");
    if (e.to < 0) r.fail(f + ".to", "\"" + to + "\" is not in \"objects\"");
    const std::string label = r.string(r.at(j, "label", f), f + ".label");
    const auto l = support_label_from_string(label);
    if (!l) r.fail(f + ".label", "must be certain, unknown or uncertain");
    e.label = *l;
    if (j.contains("support_ratio"))
      e.support_ratio = r.number(j.at("support_ratio"), f + ".support_ratio");
    if (j.contains("reason")) e.reason = r.string(j.at("reason"), f + ".reason");
    return e;
  };
  const auto& edges = r.at(doc, "edges", "(document)");
  if (!edges.is_array()) r.fail("edges", "must be an array");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::string f = "edges[" + std::to_string(i) + "]";
    const SupportEdge e = edge_at(edges[i], f);
    if (!g.add_edge(e)) r.fail(f, "duplicate edge " + g.name(e.from) + " -> " + g.name(e.to));
  }
  // eq's edges beside the graph are read (and checked) always, kept when asked for.
  EdgesBeside read;
  for (auto [key, list] :
       {std::pair{"held_falls", &read.held_falls}, {"grounded", &read.grounded}}) {
    if (!doc.contains(key)) continue;
    const auto& extra = doc.at(key);
    if (!extra.is_array()) r.fail(key, "must be an array");
    for (std::size_t i = 0; i < extra.size(); ++i)
      list->push_back(edge_at(extra[i], std::string(key) + "[" + std::to_string(i) + "]"));
  }
  if (beside) *beside = std::move(read);
  return g;
}

SupportGraph load_planning_graph(const std::string& path) {
  EdgesBeside beside;
  SupportGraph g = parse_support_graph_json(read_text_file(path), path, &beside);
  return planning_graph(std::move(g), beside.held_falls, beside.grounded);
}

SupportGraph load_support_graph(const std::string& path) {
  return parse_support_graph_json(read_text_file(path), path);
}

namespace {
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string support_graph_to_dot(const SupportGraph& g) {
  std::ostringstream out;
  out << "digraph support {\n  rankdir=BT;\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (int v = 0; v < g.num_vertices(); ++v) out << "  " << quoted(g.name(v)) << ";\n";
  for (const auto& e : g.edges()) {
    out << "  " << quoted(g.name(e.from)) << " -> " << quoted(g.name(e.to)) << " [";
    switch (e.label) {
      case SupportLabel::kCertain:
        out << "color=black";
        break;
      case SupportLabel::kUnknown:
        out << "color=blue, fontcolor=blue, label=\"unknown\"";
        break;
      case SupportLabel::kUncertain:
        out << "color=red, fontcolor=red, style=dashed";
        if (e.support_ratio)
          out << ", label=\"r_s=" << std::fixed << std::setprecision(2) << *e.support_ratio << "\"";
        break;
    }
    out << "];\n";
  }
  out << "}\n";
  return out.str();
}

std::string support_graph_to_text(const SupportGraph& g) {
  std::ostringstream out;
  out << g.num_vertices() << " objects, " << g.edges().size() << " support edges\n";
  for (const auto& e : g.edges()) {
    out << g.name(e.from) << " -> " << g.name(e.to) << "  " << to_string(e.label);
    if (e.support_ratio)
      out << "  (r_s = " << std::fixed << std::setprecision(3) << *e.support_ratio << ")";
    if (!e.reason.empty()) out << "  (" << e.reason << ")";
    out << "\n";
  }
  return out.str();
}

namespace {
bool dot_installed() {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::stringstream ss(p);
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && ::access((dir + "/dot").c_str(), X_OK) == 0) return true;
  return false;
}
}  // namespace

std::string render_svg(const std::string& dot_text) {
  if (!dot_installed())
    throw ToolMissingError(
        "Graphviz 'dot' was not found on PATH; install it (apt-get install graphviz) or use "
        "--format dot");
  // dot reads a temporary file, so no shell quoting of the graph is needed.
  char in_name[] = "/tmp/pileplan-dot-XXXXXX";
  const int fd = ::mkstemp(in_name);
  if (fd < 0) throw Error("cannot create a temporary file for Graphviz");
  ::close(fd);
  {
    std::ofstream f(in_name);
    f << dot_text;
  }
  const std::string cmd = std::string("dot -Tsvg ") + in_name + " 2>/dev/null";
  std::string svg;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    std::remove(in_name);
    throw Error("cannot run Graphviz 'dot'");
  }
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) svg.append(buf.data(), n);
  const int status = ::pclose(pipe);
  std::remove(in_name);
  if (status != 0 || svg.empty()) throw Error("Graphviz 'dot' failed to render the graph");
  return svg;
}

}  // namespace pileplan::grounding
