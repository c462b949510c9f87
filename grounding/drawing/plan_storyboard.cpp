#include "pileplan/grounding/plan_storyboard.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "file_output.h"
#include "pileplan/error.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/storyboard.h"

namespace pileplan::grounding {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The scene object a plan name refers to (plan names are lower-case ids), or -1.
int find_object(const Scene& scene, const std::string& plan_name) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (lower(scene.objects[i].id) == plan_name) return static_cast<int>(i);
  return -1;
}

std::optional<Hand> hand_named(const std::string& s) {
  if (s == "left") return Hand::kLeft;
  if (s == "right") return Hand::kRight;
  return std::nullopt;
}

HandTarget target_from_json(const nlohmann::json& j) {
  HandTarget t;
  const auto& p = j.at("position");
  const auto& a = j.at("approach");
  t.position = Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
  t.approach = Eigen::Vector3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>())
                   .normalized();
  return t;
}

std::string index_page(const std::vector<PlanStoryboardPage>& pages) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<title>pileplan storyboard</title>\n<style>\n"
       "body { font-family: 'DejaVu Sans', sans-serif; margin: 2em; color: #222; }\n"
       "section { margin-bottom: 2.5em; }\n"
       "h2 { font-size: 1.1em; margin: 0 0 0.3em 0; }\n"
       "p { margin: 0 0 0.6em 0; }\n"
       "img { max-width: 100%; border: 1px solid #ccc; }\n"
       ".safe h2 { color: #c2185b; }\n"
       "</style>\n</head>\n<body>\n<h1>Plan storyboard</h1>\n<ol>\n";
  for (const auto& p : pages)
    s << "<li><a href=\"#" << p.picture.substr(0, p.picture.size() - 4) << "\">"
      << markup_escape(p.title) << "</a></li>\n";
  s << "</ol>\n";
  for (const auto& p : pages) {
    const bool safe = p.text.find("safe bimanual step") != std::string::npos;
    s << "<section id=\"" << p.picture.substr(0, p.picture.size() - 4) << "\""
      << (safe ? " class=\"safe\"" : "") << ">\n<h2>" << markup_escape(p.title) << "</h2>\n<p>"
      << markup_escape(p.text) << "</p>\n<img src=\"" << p.picture << "\" alt=\""
      << markup_escape(p.title) << "\">\n</section>\n";
  }
  s << "</body>\n</html>\n";
  return s.str();
}

}  // namespace

std::vector<PlanStoryboardPage> write_plan_storyboard(const Scene& scene,
                                                      const std::vector<ScenePlanStep>& steps,
                                                      const Eigen::Isometry3d& base_in_world,
                                                      const std::string& directory,
                                                      const SceneDrawingOptions& options) {
  SceneDrawingOptions o = options;
  o.labels = true;
  Storyboard board(scene, directory, o);
  Scene pile = scene;  // what is still on the table
  std::vector<PlanStoryboardPage> pages;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const ScenePlanStep& step = steps[k];
    StoryboardStep page;
    page.summary.step = static_cast<int>(k + 1);
    page.summary.action = step.action;
    std::string object;
    for (const auto& a : step.arguments) {
      if (hand_named(a)) {
        if (!page.summary.acting) page.summary.acting = hand_named(a);
        continue;
      }
      if (object.empty()) object = a;
    }
    int index = object.empty() ? -1 : find_object(scene, object);
    if (!object.empty() && index < 0)
      throw Error(SourceLocation{"", 0, 0, "steps[" + std::to_string(k) + "]"},
                  "step " + step.ipc() + " names \"" + object + "\", which the scene lacks");
    if (index >= 0) {
      page.object = scene.objects[static_cast<std::size_t>(index)].id;
      page.summary.object = page.object;
    }
    std::string text = step.ipc();
    if (step.safe) {
      const auto d = nlohmann::json::parse(step.details);
      page.summary.acting = hand_named(step.acting_hand);
      page.summary.securing = hand_named(step.securing_hand);
      const int secured = find_object(scene, step.secured);
      const int supporter = find_object(scene, step.supporter);
      page.summary.secured =
          secured >= 0 ? scene.objects[static_cast<std::size_t>(secured)].id : step.secured;
      page.acting_target = target_from_json(d.at("acting_pre_pose"));
      page.securing_target = target_from_json(d.at("secure_pose"));
      if (secured >= 0 && supporter >= 0)
        page.doubted_edge = {scene.objects[static_cast<std::size_t>(supporter)].id,
                             page.summary.secured};
      text += ": safe bimanual step — the " + step.acting_hand + " hand acts, the " +
              step.securing_hand + " hand secures " + page.summary.secured + ", which " +
              (supporter >= 0 ? scene.objects[static_cast<std::size_t>(supporter)].id
                              : step.supporter) +
              " may support (uncertain edge, red dashed)";
      if (d.contains("ik") && d["ik"].contains("feasible"))
        text += std::string("; bimanual IK ") +
                (d["ik"]["feasible"].get<bool>() ? "feasible" : "infeasible");
    } else if (index >= 0 && page.summary.acting &&
               (step.action == "lift" || step.action == "push")) {
      const Object& obj = scene.objects[static_cast<std::size_t>(index)];
      const Approach a = step.action == "lift" ? Approach::kFromAbove : Approach::kFromFront;
      page.acting_target = pre_pose(target_pose(obj, a, base_in_world));
      text += ": the " + std::string(to_string(*page.summary.acting)) + " hand " +
              (step.action == "lift" ? "lifts " : "pushes ") + obj.id;
    }
    // A lifted object leaves the pile: a ghost on this page, gone after it.
    if (step.action == "lift" && index >= 0) {
      const int at = pile.find(scene.objects[static_cast<std::size_t>(index)].id);
      if (at >= 0) pile.objects.erase(pile.objects.begin() + at);
    }
    page.scene_after = pile;
    const std::string path = board.add(page);
    pages.push_back(
        {std::filesystem::path(path).filename().string(), step_title(page.summary), text});
  }
  write_file_beside((std::filesystem::path(directory) / "index.html").string(), index_page(pages));
  return pages;
}

}  // namespace pileplan::grounding
