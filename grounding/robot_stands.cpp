#include "pileplan/grounding/robot_stands.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "pileplan/grounding/safe_manipulation.h"

namespace pileplan::grounding {

namespace {

bool unconditional(const planner::StepAnnotation& a) {
  return a.applicable && a.needs.empty();
}

}  // namespace

StandsPlugin::StandsPlugin(std::vector<Eigen::Isometry3d> stands, MakePlugin make)
    : stands_(std::move(stands)), make_(std::move(make)) {
  if (stands_.empty()) throw std::invalid_argument("StandsPlugin: no stand");
  plugins_.resize(stands_.size());
  at(0);
}

PilePlugin& StandsPlugin::at(std::size_t i) {
  if (!plugins_[i]) plugins_[i] = make_(stands_[i]);
  return *plugins_[i];
}

std::vector<planner::PluginObject> StandsPlugin::objects() const {
  return plugins_.front()->objects();
}

std::vector<planner::PluginFact> StandsPlugin::initial_facts() const {
  return plugins_.front()->initial_facts();
}

template <class Ask>
planner::StepAnnotation StandsPlugin::choose(Ask ask) {
  planner::StepAnnotation first = ask(at(0));
  if (stands_.size() == 1) return first;
  std::optional<std::pair<planner::StepAnnotation, std::size_t>> best;
  if (first.applicable) best.emplace(first, 0);
  for (std::size_t i = 1; i < stands_.size() && !unconditional(best ? best->first : first); ++i) {
    planner::StepAnnotation a = ask(at(i));
    if (a.applicable && (!best || a.needs.size() < best->first.needs.size()))
      best.emplace(std::move(a), i);
  }
  if (!best) {
    first.reason +=
        " (nor from the robot's " + std::to_string(stands_.size() - 1) + " other stands)";
    return first;
  }
  planner::StepAnnotation out = std::move(best->first);
  if (!out.details.empty()) {
    auto d = nlohmann::ordered_json::parse(out.details, nullptr, false);
    if (d.is_object()) {
      const Eigen::Isometry3d& b = stands_[best->second];
      const Eigen::Vector3d t = b.translation();
      d["stand"] = {{"index", best->second}, {"base", {t.x(), t.y(), t.z(), yaw_of(b)}}};
      out.details = d.dump();
    }
  }
  return out;
}

planner::StepAnnotation StandsPlugin::check_safe_step(const planner::SafeStepQuery& q) {
  return choose([&](PilePlugin& p) { return p.check_safe_step(q); });
}

planner::StepAnnotation StandsPlugin::check_step(const planner::StepQuery& q) {
  return choose([&](PilePlugin& p) { return p.check_step(q); });
}

void StandsPlugin::prepare(const std::vector<planner::StepQuery>& plain,
                           const std::vector<planner::SafeStepQuery>& safe) {
  std::vector<planner::StepQuery> p = plain;
  std::vector<planner::SafeStepQuery> s = safe;
  for (std::size_t i = 0; i < stands_.size() && (!p.empty() || !s.empty()); ++i) {
    PilePlugin& here = at(i);
    here.prepare(p, s);
    // What this stand cannot do unconditionally goes on to the next (a check that threw is
    // not asked again: asking throws it at the step).
    auto open = [&](auto ask) {
      try {
        return !unconditional(ask());
      } catch (...) {
        return false;
      }
    };
    std::vector<planner::StepQuery> pn;
    std::vector<planner::SafeStepQuery> sn;
    for (const auto& q : p)
      if (open([&] { return here.check_step(q); })) pn.push_back(q);
    for (const auto& q : s)
      if (open([&] { return here.check_safe_step(q); })) sn.push_back(q);
    p = std::move(pn);
    s = std::move(sn);
  }
}

std::size_t StandsPlugin::ik_solves() const {
  std::size_t n = 0;
  for (const auto& p : plugins_)
    if (p) n += p->ik_solves();
  return n;
}

std::optional<Eigen::Isometry3d> step_stand(const std::string& details) {
  if (details.empty()) return std::nullopt;
  const auto d = nlohmann::json::parse(details, nullptr, false);
  if (d.is_discarded() || !d.is_object() || !d.contains("stand")) return std::nullopt;
  const auto& s = d["stand"];
  if (!s.is_object() || !s.contains("base") || !s["base"].is_array() || s["base"].size() != 4)
    return std::nullopt;
  double v[4];
  for (int i = 0; i < 4; ++i) {
    if (!s["base"][i].is_number()) return std::nullopt;
    v[i] = s["base"][i].get<double>();
    if (!std::isfinite(v[i])) return std::nullopt;
  }
  return robot_pose(v[0], v[1], v[2], v[3]);
}

}  // namespace pileplan::grounding
