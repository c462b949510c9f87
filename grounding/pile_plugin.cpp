#include "pileplan/grounding/pile_plugin.h"

#include <cctype>
#include <nlohmann/json.hpp>
#include <set>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {
std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
nlohmann::ordered_json pose_json(const HandTarget& t) {
  return {{"position", vec(t.position)}, {"approach", vec(t.approach)}};
}
}  // namespace

PilePlugin::PilePlugin(const Scene& scene, const SupportGraph& graph, const RobotModel& robot,
                       const BimanualConfig& config, const IkOptions& ik,
                       const Eigen::Isometry3d& base_in_world, PilePluginOptions options)
    : scene_(scene),
      graph_(graph),
      base_(base_in_world),
      options_(std::move(options)),
      solver_(std::make_unique<BimanualIkSolver>(robot, config, ik)) {
  options_.manipulation.validate();
  // Vertices are scene objects, or hands (a corrected graph G_new has the securing hand).
  for (int v = 0; v < graph_.num_vertices(); ++v) {
    const std::string n = lower(graph_.name(v));
    if (n != options_.left_hand && n != options_.right_hand && !object(n))
      throw Error(SourceLocation{"", 0, 0, "graph"},
                  "\"" + graph_.name(v) + "\" is neither a scene object nor a hand");
  }
  for (const auto& o : scene_.objects)
    for (const std::string& h : {options_.left_hand, options_.right_hand})
      if (lower(o.id) == h)
        throw Error(SourceLocation{"", 0, 0, "objects"},
                    "the scene object \"" + o.id + "\" has the name of a hand");
}

PilePlugin::~PilePlugin() = default;

std::string PilePlugin::pddl_name(const Object& o) const {
  return lower(o.id);
}

const Object* PilePlugin::object(const std::string& name) const {
  for (const auto& o : scene_.objects)
    if (lower(o.id) == name) return &o;
  return nullptr;
}

std::vector<planner::PluginObject> PilePlugin::objects() const {
  std::vector<planner::PluginObject> out;
  for (const auto& o : scene_.objects)
    out.push_back({pddl_name(o), o.is_static ? options_.surface_type : options_.item_type});
  out.push_back({options_.left_hand, options_.hand_type});
  out.push_back({options_.right_hand, options_.hand_type});
  return out;
}

std::vector<planner::PluginFact> PilePlugin::initial_facts() const {
  std::vector<planner::PluginFact> out;
  std::set<std::string> busy;  // hands that hold something up
  for (const auto& e : graph_.edges()) {
    const auto c = e.label == SupportLabel::kCertain ? planner::Certainty::kTrue
                                                     : planner::Certainty::kUncertain;
    const std::string from = lower(graph_.name(e.from)), to = lower(graph_.name(e.to));
    if (from == options_.left_hand || from == options_.right_hand) busy.insert(from);
    out.push_back({options_.support_predicate, {from, to}, c});
  }
  for (const std::string& h : {options_.left_hand, options_.right_hand})
    if (!busy.count(h)) out.push_back({options_.free_predicate, {h}, planner::Certainty::kTrue});
  return out;
}

const PilePlugin::Solved& PilePlugin::solve(const Object& target, const Object& secured,
                                            Approach approach, Hand acting) {
  const auto key =
      std::make_tuple(target.id, secured.id, static_cast<int>(approach), static_cast<int>(acting));
  if (auto it = ik_cache_.find(key); it != ik_cache_.end()) return it->second;
  Solved s;
  s.acting_pose =
      pre_pose(target_pose(target, approach, base_, options_.manipulation), options_.manipulation);
  s.securing_pose = secure_pose(secured, base_, options_.manipulation);
  const IkTarget a = to_ik_target(s.acting_pose, base_), b = to_ik_target(s.securing_pose, base_);
  s.ik = acting == Hand::kLeft ? solver_->solve(a, b) : solver_->solve(b, a);
  return ik_cache_.emplace(key, std::move(s)).first->second;
}

planner::StepAnnotation PilePlugin::check_safe_step(const planner::SafeStepQuery& q) {
  planner::StepAnnotation a;
  const Object* target = object(q.supporter);
  const Object* secured = object(q.secured);
  if (!target || !secured) {
    a.reason = "the supporter or the secured object is not a scene object";
    return a;
  }
  auto hand_of = [&](const std::string& n) -> std::optional<Hand> {
    if (n == options_.left_hand) return Hand::kLeft;
    if (n == options_.right_hand) return Hand::kRight;
    return std::nullopt;
  };
  const auto securing = hand_of(q.securing_hand);
  if (!securing) {
    a.reason = "\"" + q.securing_hand + "\" is not a hand";
    return a;
  }
  const Hand acting =
      q.acting_hand.empty() ? other(*securing) : hand_of(q.acting_hand).value_or(other(*securing));
  if (acting == *securing) {
    a.reason = "one hand cannot act and secure";
    return a;
  }
  const auto it = options_.approach_by_action.find(q.action);
  const Approach approach =
      it != options_.approach_by_action.end() ? it->second : options_.default_approach;
  const Solved& s = solve(*target, *secured, approach, acting);
  const HandAssignment chosen = choose_hands(base_, *target);
  if (!s.ik.feasible) {
    a.reason = "no bimanual IK solution: " + std::string(to_string(acting)) +
               " hand at the pre-pose of " + q.action + " " + target->id + ", " +
               to_string(*securing) + " hand securing " + secured->id + " (" + s.ik.status + ")";
    return a;
  }
  if (options_.prefer_chosen_hands && acting != chosen.acting &&
      solve(*target, *secured, approach, chosen.acting).ik.feasible) {
    a.reason = "ChooseHands: " + target->id + " lies on the " + to_string(chosen.acting) +
               " side, so the " + to_string(chosen.acting) + " hand acts";
    return a;
  }
  a.applicable = true;
  nlohmann::ordered_json d;
  d["acting_hand"] = to_string(acting);
  d["securing_hand"] = to_string(*securing);
  d["target"] = target->id;
  d["secured"] = secured->id;
  d["approach"] = approach == Approach::kFromAbove ? "from-above" : "from-front";
  d["acting_pre_pose"] = pose_json(s.acting_pose);
  d["secure_pose"] = pose_json(s.securing_pose);
  nlohmann::ordered_json ik;
  ik["feasible"] = s.ik.feasible;
  ik["joint_names"] = s.ik.joint_names;
  ik["joint_values"] = std::vector<double>(s.ik.joint_values.data(),
                                           s.ik.joint_values.data() + s.ik.joint_values.size());
  ik["residuals"] = {
      {"left", {{"position", s.ik.left.position}, {"orientation", s.ik.left.orientation}}},
      {"right", {{"position", s.ik.right.position}, {"orientation", s.ik.right.orientation}}}};
  ik["iterations"] = s.ik.iterations;
  ik["restarts"] = s.ik.restarts;
  d["ik"] = ik;
  a.details = d.dump();
  return a;
}

}  // namespace pileplan::grounding
