// pileplan draw: a picture of a scene (PNG, SVG or PDF) from a perspective camera, each object
// shaded in its own colour and labelled with its id, the support edges as arrows in the paper's
// colours, optionally the truth beside it and the perceived cloud under the shapes
// (docs/drawing.md).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_drawing.h"
#include "pileplan/grounding/scene_viewer.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph_io.h"

namespace pileplan::cli {

namespace {

// Exactly `count` finite numbers separated by white space, or nothing.
std::optional<std::vector<double>> numbers(const std::string& text, std::size_t count) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(word, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != word.size() || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

CLI::Validator finite_numbers(std::size_t count, const std::string& what) {
  return CLI::Validator(
      [count, what](std::string& s) -> std::string {
        if (numbers(s, count)) return "";
        return "expected " + std::to_string(count) + " finite numbers \"" + what + "\", got \"" +
               s + "\"";
      },
      "\"" + what + "\"");
}

// "WxH" with both in 16..8192.
CLI::Validator picture_size() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const std::size_t x = s.find('x');
        int w = 0, h = 0;
        std::size_t uw = 0, uh = 0;
        try {
          if (x == std::string::npos) throw std::invalid_argument("no x");
          w = std::stoi(s.substr(0, x), &uw);
          h = std::stoi(s.substr(x + 1), &uh);
        } catch (const std::exception&) {
          return "expected WIDTHxHEIGHT in pixels, e.g. 960x720, got \"" + s + "\"";
        }
        if (uw != x || uh != s.size() - x - 1 || w < 16 || h < 16 || w > 8192 || h > 8192)
          return "expected WIDTHxHEIGHT with both in 16..8192, got \"" + s + "\"";
        return "";
      },
      "WxH");
}

std::string fixed2(double v) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << v;
  return s.str();
}

std::string strategy_name(const grounding::SupportParams& p) {
  std::string n = to_string(p.strategy);
  if (p.strategy != grounding::SupportStrategy::kEquilibrium && p.uncertainty_detection) n += "+UD";
  return n;
}

}  // namespace

void register_draw(CLI::App& app, CommandTable& table, const CloudLoader& load_cloud) {
  struct Options {
    std::string scene, output, camera, size = "960x720", robot_pose = "0 0 0 0", title;
    std::string graph, truth, cloud;
    double fov = grounding::DefaultViewParams{}.fov_deg;
    bool labels = true, edges = true;
    grounding::SupportParams support;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "draw",
      "A picture of a scene (PNG, SVG or PDF): shaded objects, their ids, the support edges");
  sub->add_option("SCENE", o->scene, "scene file (JSON)")->required();
  sub->add_option("-o,--output", o->output,
                  "the picture to write: .png, .svg or .pdf (from the name)")
      ->required();
  sub->add_option("--camera", o->camera,
                  "eye point and target point in the world frame [m]: \"ex ey ez tx ty tz\" "
                  "(default: in front of the robot, the pile in view)")
      ->check(finite_numbers(6, "ex ey ez tx ty tz"));
  sub->add_option("--fov", o->fov, "vertical field of view [deg]")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  sub->add_option("--size", o->size, "picture size in pixels, WIDTHxHEIGHT (each panel)")
      ->check(picture_size())
      ->capture_default_str();
  sub->add_option("--robot-pose", o->robot_pose,
                  "the robot base in the scene, \"x y z yaw\": the default camera stands on its "
                  "side of the pile")
      ->check(finite_numbers(4, "x y z yaw"))
      ->capture_default_str();
  sub->add_flag("--labels,!--no-labels", o->labels, "write each object's id on it (default on)");
  sub->add_flag("--edges,!--no-edges", o->edges,
                "draw the support edges (default on): certain black, unknown blue, uncertain "
                "red dashed with r_s");
  sub->add_option("--graph", o->graph,
                  "draw this support graph (JSON of pileplan support) instead of analysing the "
                  "scene");
  add_support_options(sub, o->support);
  sub->add_option("--truth", o->truth,
                  "ground truth (JSON): drawn in a second panel beside the hypothesis, the edges "
                  "that differ marked");
  sub->add_option("--cloud", o->cloud,
                  "a point cloud (PCD/PLY) drawn under the shapes, in the frame of the scene's "
                  "camera_pose (the camera's frame, as perceive reads it)");
  sub->add_option("--title", o->title, "a title line at the top");
  table.add(sub, [o, load_cloud]() {
    using namespace grounding;
    SceneDrawingOptions d;
    const std::size_t x = o->size.find('x');
    d.width = std::stoi(o->size.substr(0, x));
    d.height = std::stoi(o->size.substr(x + 1));
    d.labels = o->labels;
    d.title = o->title;
    const std::vector<double> r = *numbers(o->robot_pose, 4);
    d.robot_base = robot_pose(r[0], r[1], r[2], r[3]);
    d.default_view.fov_deg = o->fov;
    if (!o->camera.empty()) {
      const std::vector<double> c = *numbers(o->camera, 6);
      DrawingCamera cam;
      cam.eye = {c[0], c[1], c[2]};
      cam.target = {c[3], c[4], c[5]};
      cam.fov_deg = o->fov;
      d.camera = cam;
    }
    picture_format_for(o->output);  // a bad name fails before any work
    const Scene scene = load_scene(o->scene);
    std::vector<SceneDrawingOptions> panels{d};
    if (o->edges || !o->truth.empty()) {
      const SupportResult analysis = analyse_support(scene, o->support);
      const SupportGraph hyp = o->graph.empty() ? analysis.graph : load_support_graph(o->graph);
      panels[0].edges = drawn_edges(scene, hyp, analysis.contacts, o->graph);
      if (!o->truth.empty()) {
        const SupportGraph truth = truth_graph(load_ground_truth(o->truth), scene);
        // The hypothesis over the scene's objects (a corrected graph's hands left out).
        SupportGraph hyp_over_scene(std::vector<std::string>{});
        for (const auto& obj : scene.objects) hyp_over_scene.add_vertex(obj.id);
        for (const DrawnEdge& e : panels[0].edges)
          hyp_over_scene.add_edge({e.from, e.to, SupportLabel::kCertain, std::nullopt});
        const Evaluation ev = evaluate(hyp_over_scene, truth);
        auto in = [](const std::vector<std::pair<int, int>>& sorted, const DrawnEdge& e) {
          return std::binary_search(sorted.begin(), sorted.end(), std::pair{e.from, e.to});
        };
        for (DrawnEdge& e : panels[0].edges)
          if (in(ev.false_positives, e)) e.mark = EdgeMark::kFalse;
        SceneDrawingOptions t = d;
        t.edges = drawn_edges(scene, reduced_truth(truth), analysis.contacts, o->truth);
        for (DrawnEdge& e : t.edges)
          if (in(ev.missed, e)) e.mark = EdgeMark::kMissed;
        const std::string name =
            o->graph.empty() ? strategy_name(o->support) : std::string("the given graph");
        panels[0].title = (o->title.empty() ? "" : o->title + ": ") + "hypothesis (" + name +
                          "), precision " + fixed2(ev.precision) + ", recall " + fixed2(ev.recall);
        t.title = "ground truth (reduced)";
        // One view for both panels.
        t.camera = panels[0].camera = picture_camera(scene, panels[0]);
        panels.push_back(t);
      }
      if (!o->edges) panels[0].edges.clear();
    }
    if (!o->cloud.empty()) {
      if (!load_cloud) throw Error(SourceLocation{o->cloud, 0, 0, ""}, "cannot read clouds here");
      PointCloud cloud;
      std::tie(cloud.points, cloud.colours) = load_cloud(o->cloud);
      const ViewerCloud world = cloud_in_world(cloud, scene.camera_pose);
      for (auto& p : panels) {
        p.cloud = world.points;
        p.cloud_colours = world.colours;
      }
    }
    try {
      write_scene_picture(scene, panels, o->output);
    } catch (const Error& e) {
      // Camera and size problems come from the options: name the scene they were drawn for.
      if (!e.where().file.empty()) throw;
      throw Error(SourceLocation{o->scene, 0, 0, ""}, e.message());
    }
    int edges = 0;
    for (const auto& p : panels) edges += static_cast<int>(p.edges.size());
    std::cout << o->output << ": " << d.width * static_cast<int>(panels.size()) << "x" << d.height
              << ", " << scene.objects.size() << " objects, " << edges << " edges"
              << (panels.size() > 1 ? " (hypothesis and truth)" : "") << "\n";
    return kExitOk;
  });
}

}  // namespace pileplan::cli
