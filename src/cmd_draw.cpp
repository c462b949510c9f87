// pileplan draw: a picture of a scene (PNG) from a perspective camera, each object shaded in its
// own colour, optionally labelled with its id (docs/drawing.md).
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_drawing.h"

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

}  // namespace

void register_draw(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene, output, camera, size = "960x720", robot_pose = "0 0 0 0", title;
    double fov = grounding::DefaultViewParams{}.fov_deg;
    bool labels = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "draw", "A picture of a scene (PNG): shaded objects in their own colours, seen by a camera");
  sub->add_option("SCENE", o->scene, "scene file (JSON)")->required();
  sub->add_option("-o,--output", o->output, "the PNG file to write")->required();
  sub->add_option("--camera", o->camera,
                  "eye point and target point in the world frame [m]: \"ex ey ez tx ty tz\" "
                  "(default: in front of the robot, the pile in view)")
      ->check(finite_numbers(6, "ex ey ez tx ty tz"));
  sub->add_option("--fov", o->fov, "vertical field of view [deg]")
      ->check(CLI::Range(1.0, 170.0))
      ->capture_default_str();
  sub->add_option("--size", o->size, "picture size in pixels, WIDTHxHEIGHT")
      ->check(picture_size())
      ->capture_default_str();
  sub->add_option("--robot-pose", o->robot_pose,
                  "the robot base in the scene, \"x y z yaw\": the default camera stands on its "
                  "side of the pile")
      ->check(finite_numbers(4, "x y z yaw"))
      ->capture_default_str();
  sub->add_flag("--labels", o->labels, "write each object's id on it");
  sub->add_option("--title", o->title, "a title line at the top");
  table.add(sub, [o]() {
    grounding::SceneDrawingOptions d;
    const std::size_t x = o->size.find('x');
    d.width = std::stoi(o->size.substr(0, x));
    d.height = std::stoi(o->size.substr(x + 1));
    d.labels = o->labels;
    d.title = o->title;
    const std::vector<double> r = *numbers(o->robot_pose, 4);
    d.robot_base = grounding::robot_pose(r[0], r[1], r[2], r[3]);
    d.default_view.fov_deg = o->fov;
    if (!o->camera.empty()) {
      const std::vector<double> c = *numbers(o->camera, 6);
      grounding::DrawingCamera cam;
      cam.eye = {c[0], c[1], c[2]};
      cam.target = {c[3], c[4], c[5]};
      cam.fov_deg = o->fov;
      d.camera = cam;
    }
    const grounding::Scene scene = grounding::load_scene(o->scene);
    try {
      grounding::write_scene_png(scene, d, o->output);
    } catch (const Error& e) {
      // Camera and size problems come from the options: name the scene they were drawn for.
      if (!e.where().file.empty()) throw;
      throw Error(SourceLocation{o->scene, 0, 0, ""}, e.message());
    }
    std::cout << o->output << ": " << d.width << "x" << d.height << ", " << scene.objects.size()
              << " objects\n";
    return kExitOk;
  });
}

}  // namespace pileplan::cli
