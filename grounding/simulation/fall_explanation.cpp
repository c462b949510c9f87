// Why an object fell: the removal truth of the acting object on the scene before the step,
// beside the planning graph's edge between the two.
#include "pileplan/grounding/fall_explanation.h"

#include <algorithm>
#include <optional>

#include "pileplan/error.h"

namespace pileplan::grounding {

const char* to_string(FallTruth t) {
  switch (t) {
    case FallTruth::kFalls:
      return "falls";
    case FallTruth::kKnockedOn:
      return "knocked-on";
    case FallTruth::kStays:
      return "stays";
    case FallTruth::kUnknown:
      return "unknown";
  }
  return "unknown";
}

const char* to_string(FallGraph g) {
  switch (g) {
    case FallGraph::kCertain:
      return "certain";
    case FallGraph::kUncertain:
      return "uncertain";
    case FallGraph::kPath:
      return "path";
    case FallGraph::kReversed:
      return "reversed";
    case FallGraph::kNone:
      return "none";
  }
  return "none";
}

FallSize fall_size(const Displacement& d, bool lost) {
  if (lost) return FallSize::kLost;
  return d.angle_deg > 30 || d.distance > 0.05 ? FallSize::kToppled : FallSize::kShifted;
}

const char* to_string(FallSize s) {
  switch (s) {
    case FallSize::kShifted:
      return "shifted";
    case FallSize::kToppled:
      return "toppled";
    case FallSize::kLost:
      return "lost";
  }
  return "shifted";
}

RemovalTruthParams FallExplanationParams::loose_truth_params() {
  RemovalTruthParams p;
  p.rest.limits.distance = 0.02;
  p.rest.limits.angle_deg = 10;
  return p;
}

std::vector<FallExplanation> explain_falls(const Scene& before, const SupportGraph& graph,
                                           const std::string& acting,
                                           const std::vector<std::string>& fallen,
                                           const FallExplanationParams& params) {
  auto index_of = [&](const std::string& id) {
    for (std::size_t i = 0; i < before.objects.size(); ++i)
      if (before.objects[i].id == id) return static_cast<int>(i);
    return -1;
  };
  const int x = index_of(acting);
  std::optional<RemovalTruth> truth;
  if (x >= 0 && !fallen.empty()) {
    try {
      truth = removal_truth(before, params.truth);
    } catch (const Error&) {
      // Not at rest or overlapping even by the loose limits: the truth cannot say.
    }
  }
  const int gx = graph.find(acting);
  const SupportGraph closure = graph.transitive_closure();
  std::vector<FallExplanation> out;
  for (const std::string& id : fallen) {
    FallExplanation e{id, FallTruth::kUnknown, FallGraph::kNone};
    const int y = index_of(id);
    if (truth && y >= 0) {
      const auto& moved = truth->moved[static_cast<std::size_t>(x)];
      const auto& knocked = truth->knocked[static_cast<std::size_t>(x)];
      auto has = [y](const std::vector<int>& v) {
        return std::find(v.begin(), v.end(), y) != v.end();
      };
      e.truth = has(moved)     ? FallTruth::kFalls
                : has(knocked) ? FallTruth::kKnockedOn
                               : FallTruth::kStays;
    }
    const int gy = graph.find(id);
    if (gx >= 0 && gy >= 0) {
      if (const auto edge = graph.edge(gx, gy))
        e.graph =
            edge->label == SupportLabel::kCertain ? FallGraph::kCertain : FallGraph::kUncertain;
      else if (closure.has_edge(gx, gy))
        e.graph = FallGraph::kPath;
      else if (graph.has_edge(gy, gx))
        e.graph = FallGraph::kReversed;
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace pileplan::grounding
