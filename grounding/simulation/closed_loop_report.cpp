// The report of an executed plan or a closed-loop run, as JSON and as text.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pileplan/grounding/closed_loop.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/support_graph_io.h"

namespace pileplan::grounding {

namespace {

// Micrometres and microdegrees are far below what the thresholds resolve; fewer digits keep
// the report readable.
double round6(double v) {
  return std::round(v * 1e6) / 1e6;
}

nlohmann::ordered_json or_null(const std::string& s) {
  return s.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s);
}

nlohmann::ordered_json step_json(const LoopStep& ls, std::size_t index) {
  const StepRecord& r = ls.record;
  const ScenePlanStep& s = r.step;
  nlohmann::ordered_json j;
  j["step"] = index + 1;
  j["plan"] = ls.plan;
  j["action"] = s.action;
  j["arguments"] = s.arguments;
  j["acting_hand"] = r.acting_hand;
  j["securing_hand"] = or_null(s.safe ? s.securing_hand : "");
  j["safe"] = s.safe;
  j["supporter"] = r.monitor ? nlohmann::ordered_json(r.monitor->supporter) : nullptr;
  j["secured"] = r.monitor ? nlohmann::ordered_json(r.monitor->secured) : nullptr;
  j["object"] = r.object;
  if (r.stand) {
    const Eigen::Vector3d t = r.stand->translation();
    j["stand"] = {round6(t.x()), round6(t.y()), round6(t.z()), round6(yaw_of(*r.stand))};
  } else {
    j["stand"] = nullptr;
  }
  j["exit_path"] = nlohmann::ordered_json::array();
  for (const auto& l : r.exit_path)
    j["exit_path"].push_back({round6(l.x()), round6(l.y()), round6(l.z())});
  if (r.monitor) {
    const auto& v = r.monitor->verdict;
    j["monitor"] = {{"fell", v.fell},
                    {"fall_time", v.time ? nlohmann::ordered_json(round6(*v.time)) : nullptr},
                    {"max_filtered", round6(v.max_filtered)},
                    {"samples", r.monitor->trace.size()},
                    {"corrected", r.monitor->corrected}};
    j["corrected_graph"] =
        r.monitor->corrected
            ? nlohmann::ordered_json::parse(support_graph_to_json(r.monitor->graphs.resulting))
            : nlohmann::ordered_json(nullptr);
  } else {
    j["monitor"] = nullptr;
    j["corrected_graph"] = nullptr;
  }
  j["moved"] = nlohmann::ordered_json::array();
  for (const auto& m : r.moved)
    j["moved"].push_back({{"id", m.id},
                          {"distance", round6(m.displacement.distance)},
                          {"angle_deg", round6(m.displacement.angle_deg)},
                          {"unintended", m.unintended},
                          {"lost", m.lost}});
  j["unintended_falls"] = r.unintended_falls;
  j["falls_explained"] = nlohmann::ordered_json::array();
  for (const auto& e : ls.falls_explained)
    j["falls_explained"].push_back(
        {{"id", e.id}, {"truth", to_string(e.truth)}, {"graph", to_string(e.graph)}});
  j["replan"] = or_null(ls.replan);
  j["time"] = round6(r.time_after);
  return j;
}

}  // namespace

std::string closed_loop_to_json(const ClosedLoopResult& r) {
  nlohmann::ordered_json j;
  j["outcome"] = to_string(r.outcome);
  j["message"] = r.message;
  j["cleared"] = r.cleared;
  j["plan_status"] = planner::to_string(r.plan_status);
  j["steps"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.steps.size(); ++i) j["steps"].push_back(step_json(r.steps[i], i));
  j["plans"] = r.plans;
  j["replans"] = r.replans;
  j["lifts"] = r.lifts;
  j["safe_steps"] = r.safe_steps;
  j["unintended_falls"] = r.unintended_falls;
  j["fallen"] = r.fallen;
  j["lost"] = r.lost;
  j["simulated_seconds"] = round6(r.simulated_seconds);
  return j.dump(2) + "\n";
}

std::string closed_loop_to_text(const ClosedLoopResult& r) {
  std::ostringstream out;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const LoopStep& ls = r.steps[i];
    const StepRecord& s = ls.record;
    out << "step " << i + 1 << " " << s.step.ipc();
    if (s.stand) {
      const Eigen::Vector3d t = s.stand->translation();
      out << " from the stand at " << round6(t.x()) << " " << round6(t.y()) << " yaw "
          << round6(yaw_of(*s.stand));
    }
    if (s.monitor) {
      const auto& m = *s.monitor;
      out << ": " << s.acting_hand << " hand acts, " << m.securing_hand << " hand secures "
          << m.secured << "; " << (m.verdict.fell ? "it fell into the hand" : "it did not fall")
          << " (max filtered " << round6(m.verdict.max_filtered) << " N)";
    }
    if (!s.unintended_falls.empty()) {
      out << "; unintended fall:";
      for (const auto& id : s.unintended_falls) out << " " << id;
    }
    out << "\n";
    for (const auto& e : ls.falls_explained)
      out << "  " << e.id << " fell: removal truth " << to_string(e.truth) << " without "
          << s.object << ", planning graph " << to_string(e.graph) << "\n";
    if (!ls.replan.empty()) out << "  replan: " << ls.replan << "\n";
  }
  out << (r.cleared ? "cleared" : "not cleared") << "; " << to_string(r.outcome) << ": "
      << r.message << "\n";
  out << r.steps.size() << " steps, " << r.lifts << " lifts, " << r.safe_steps << " safe steps, "
      << r.replans << " replans, " << r.unintended_falls << " unintended falls";
  if (!r.fallen.empty()) {
    out << " (";
    for (std::size_t i = 0; i < r.fallen.size(); ++i) out << (i ? ", " : "") << r.fallen[i];
    out << ")";
  }
  out << "\n";
  return out.str();
}

}  // namespace pileplan::grounding
