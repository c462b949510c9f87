#include "pileplan/grounding/robot_stands.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "pileplan/grounding/safe_manipulation.h"

namespace pileplan::grounding {

namespace {

bool unconditional(const planner::StepAnnotation& a) {
  return a.applicable && a.needs.empty();
}

// The details with the stand they are taken from (details that are no JSON object as they are).
std::string with_stand(const std::string& details, const Eigen::Isometry3d& base,
                       std::size_t index) {
  if (details.empty()) return details;
  auto d = nlohmann::ordered_json::parse(details, nullptr, false);
  if (!d.is_object()) return details;
  const Eigen::Vector3d t = base.translation();
  d["stand"] = {{"index", index}, {"base", {t.x(), t.y(), t.z(), yaw_of(base)}}};
  return d.dump();
}

}  // namespace

planner::StepAnnotation merge_stand_answers(std::vector<planner::StepAnnotation> answers,
                                            const std::vector<Eigen::Isometry3d>& stands) {
  if (answers.empty()) throw std::invalid_argument("merge_stand_answers: no answer");
  if (stands.size() == 1) return std::move(answers.front());
  // Every stand's ways (its answer's and that answer's alternatives), by the number of their
  // conditions, the earlier stand first on a tie.
  struct Way {
    planner::StepAlternative way;
    std::size_t stand;
  };
  std::vector<Way> ways;
  for (std::size_t i = 0; i < answers.size(); ++i) {
    planner::StepAnnotation& a = answers[i];
    if (!a.applicable) continue;
    ways.push_back({{std::move(a.needs), std::move(a.details), std::move(a.reason)}, i});
    for (auto& alt : a.alternatives) ways.push_back({std::move(alt), i});
  }
  if (ways.empty()) {
    planner::StepAnnotation out = std::move(answers.front());
    out.reason += " (nor from the robot's " + std::to_string(stands.size() - 1) + " other stands)";
    return out;
  }
  std::stable_sort(ways.begin(), ways.end(), [](const Way& a, const Way& b) {
    return a.way.needs.size() < b.way.needs.size();
  });
  planner::StepAnnotation out;
  out.applicable = true;
  out.needs = std::move(ways[0].way.needs);
  out.reason = std::move(ways[0].way.reason);
  out.details = with_stand(ways[0].way.details, stands[ways[0].stand], ways[0].stand);
  if (!out.needs.empty())
    for (std::size_t k = 1; k < ways.size(); ++k) {
      ways[k].way.details = with_stand(ways[k].way.details, stands[ways[k].stand], ways[k].stand);
      out.alternatives.push_back(std::move(ways[k].way));
    }
  planner::drop_dominated_ways(out);
  return out;
}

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
  std::vector<planner::StepAnnotation> answers;
  for (std::size_t i = 0; i < stands_.size() && (answers.empty() || !unconditional(answers.back()));
       ++i)
    answers.push_back(ask(at(i)));
  return merge_stand_answers(std::move(answers), stands_);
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
