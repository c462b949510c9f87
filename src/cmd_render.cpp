// pileplan render: a simulated depth camera. Renders a scene into an organised, labelled point
// cloud (PCD v0.7) from a camera at an eye point looking at a target point.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/depth_camera.h"
#include "pileplan/grounding/pcd_io.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::cli {

namespace {

// Parses exactly `count` finite numbers separated by white space; false otherwise.
bool parse_numbers(const std::string& text, std::size_t count, std::vector<double>& out) {
  std::istringstream in(text);
  out.clear();
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(word, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != word.size() || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return out.size() == count;
}

CLI::Validator numbers(std::size_t count, const std::string& what) {
  return CLI::Validator(
      [count, what](std::string& s) -> std::string {
        std::vector<double> v;
        if (parse_numbers(s, count, v)) return "";
        return "expected " + std::to_string(count) + " finite numbers \"" + what + "\", got \"" +
               s + "\"";
      },
      "\"" + what + "\"");
}

}  // namespace

void register_render(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene, camera, up = "0 0 1", output;
    grounding::CameraIntrinsics k;
    grounding::DepthNoise noise;
    bool no_noise = false, binary = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "render", "Simulated depth camera: render a scene into a labelled point cloud (PCD)");
  sub->add_option("SCENE", o->scene, "scene file (JSON)")->required();
  sub->add_option("--camera", o->camera,
                  "eye point and target point in the world frame [m]: \"ex ey ez tx ty tz\"")
      ->required()
      ->check(numbers(6, "ex ey ez tx ty tz"));
  sub->add_option("--up", o->up, "world direction that appears up in the image")
      ->check(numbers(3, "ux uy uz"))
      ->capture_default_str();
  sub->add_option("--width", o->k.width, "image width [px]")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--height", o->k.height, "image height [px]")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--fx", o->k.fx, "focal length along x [px]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--fy", o->k.fy, "focal length along y [px]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI::Option* cx =
      sub->add_option("--cx", o->k.cx, "principal point x [px] (default (width-1)/2)");
  CLI::Option* cy =
      sub->add_option("--cy", o->k.cy, "principal point y [px] (default (height-1)/2)");
  sub->add_flag("--no-noise", o->no_noise, "ideal sensor: exact depth, no noise, no rounding");
  sub->add_option("--seed", o->noise.seed, "seed of the noise generator")->capture_default_str();
  sub->add_option("--sigma0", o->noise.sigma0, "noise: sigma(z) = sigma0 + sigma2 (z - z0)^2 [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--sigma2", o->noise.sigma2, "noise: quadratic coefficient [1/m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--z0", o->noise.z0, "noise: depth of the smallest sigma [m]")
      ->capture_default_str();
  sub->add_option("--quantisation", o->noise.quantisation,
                  "depth is rounded to a multiple of this [m]; 0: no rounding")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_flag("--binary", o->binary, "write DATA binary instead of DATA ascii");
  sub->add_option("-o,--output", o->output, "the PCD file to write")->required();
  table.add(sub, [o, cx, cy]() {
    if (cx->count() == 0) o->k.cx = (o->k.width - 1) / 2.0;
    if (cy->count() == 0) o->k.cy = (o->k.height - 1) / 2.0;
    if (!std::isfinite(o->k.cx) || !std::isfinite(o->k.cy))
      throw CLI::ValidationError("render", "--cx and --cy must be finite");
    std::vector<double> c, up;
    parse_numbers(o->camera, 6, c);
    parse_numbers(o->up, 3, up);
    Eigen::Isometry3d pose;
    try {
      pose = grounding::look_at({c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {up[0], up[1], up[2]});
    } catch (const Error& e) {
      throw CLI::ValidationError("--camera", e.message());
    }
    const grounding::Scene scene = grounding::load_scene(o->scene);
    o->noise.enabled = !o->no_noise;
    const grounding::LabelledCloud cloud = grounding::render_depth(scene, pose, o->k, o->noise);
    grounding::write_pcd(cloud, o->output, o->binary);
    std::cout << o->output << ": " << cloud.width << "x" << cloud.height << ", "
              << cloud.hit_count() << " points on " << scene.objects.size() << " objects\n";
    return kExitOk;
  });
}

}  // namespace pileplan::cli
