// pileplan sim: the physics simulation. `sim pile` makes a pile that stands, `sim truth` its
// removal ground truth. Further members of the group register in register_sim below.
#include "cmd_sim.h"

#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_util.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/pile_generator.h"
#include "pileplan/grounding/removal_truth.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::cli {

void register_sim(CLI::App& app, CommandTable& table) {
  CLI::App* sim = app.add_subcommand(
      "sim", "Physics simulation (Bullet): piles that stand, removal ground truth");
  sim->require_subcommand(1);
  register_sim_pile(*sim, table);
  register_sim_truth(*sim, table);
  register_sim_run(*sim, table);
  register_sim_bench(*sim, table);
}

void register_sim_pile(CLI::App& sim, CommandTable& table) {
  struct Options {
    grounding::PileParams params;
    std::string kind = "random", output;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = sim.add_subcommand(
      "pile", "Make a pile at rest: random objects dropped and settled, or a hand-shaped kind");
  sub->add_option("--seed", o->params.seed,
                  "seed of the generator; if its pile does not stand, "
                  "retry seeds mixed from it are tried (never seed + 1, the next pile's)")
      ->capture_default_str();
  sub->add_option("--objects", o->params.objects, "movable objects (the table comes on top)")
      ->capture_default_str();
  sub->add_option("--kind", o->kind,
                  "random: dropped and settled; stack: columns side by side; tower: Jenga-like "
                  "layers; lean: boards leaning on blocks; overhang: Fig. 3b and a plank on two "
                  "pillars; tent: boards leaning on each other")
      ->check(CLI::IsMember({"random", "stack", "tower", "lean", "overhang", "tent"}))
      ->capture_default_str();
  sub->add_option("--attempts", o->params.max_attempts, "seeds tried at most")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--rest-distance", o->params.rest.limits.distance,
                  "the pile rebuilt from the written poses must move less than this [m] ...")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--rest-angle", o->params.rest.limits.angle_deg,
                  "... and turn less than this [deg]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--rest-seconds", o->params.rest.seconds, "... within this time [s]")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "the scene file to write (default: stdout)");
  table.add(sub, [o]() {
    o->params.kind = *grounding::pile_kind_from_string(o->kind);
    grounding::Pile pile;
    try {
      pile = grounding::generate_pile(o->params, [](const std::string& line) {
        std::cerr << "pileplan sim pile: " << line << "\n";
      });
    } catch (const grounding::NoPileError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kExitNoPile);
    }
    write_output(o->output, pile.json);
    if (!o->output.empty() && o->output != "-")
      std::cerr << o->output << ": " << o->kind << " pile of " << o->params.objects
                << " objects, seed " << pile.seed << "\n";
    return static_cast<int>(kExitOk);
  });
}

void register_sim_truth(CLI::App& sim, CommandTable& table) {
  struct Options {
    std::string scene, output;
    grounding::RemovalTruthParams params;
    bool verbose = false;
  };
  auto o = std::make_shared<Options>();
  auto& p = o->params;
  CLI::App* sub = sim.add_subcommand(
      "truth", "Removal ground truth: remove each object, run, see what moves (paper Sec. V-A)");
  sub->add_option("SCENE", o->scene, "scene file (JSON); it must be at rest")->required();
  sub->add_option("-o,--output", o->output, "the truth file to write (default: stdout)");
  sub->add_option("--seconds", p.seconds, "simulated time after each removal [s]")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  sub->add_option("--moved-distance", p.moved.distance,
                  "an object that moves more than this [m] has lost its support")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--moved-angle", p.moved.angle_deg,
                  "or turns more than this [deg] (a sphere's turning, a cylinder's about its "
                  "axis do not count)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--rest-distance", p.rest.limits.distance,
                  "the scene left alone must move less than this [m] ...")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--rest-angle", p.rest.limits.angle_deg, "... and turn less than this [deg]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--rest-seconds", p.rest.seconds, "... within this time [s]")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  sub->add_option("--max-overlap", p.max_overlap,
                  "objects that penetrate each other deeper than this [m] are an error")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--surface-distance", p.surface_distance,
                  "a static surface supports an object whose lowest point is within this of its "
                  "top [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--knock-on", p.count_knock_on,
                "count an object that moved although no chain of touching objects joins it to "
                "the removed one (something falling hit it)");
  sub->add_flag("!--full-time", p.stop_when_calm,
                "run every removal the whole --seconds (default: stop once nothing moves)");
  sub->add_flag("-v,--verbose", o->verbose, "print what moved after each removal on stderr");
  table.add(sub, [o]() {
    using namespace grounding;
    const Scene scene = load_scene(o->scene);
    const auto start = std::chrono::steady_clock::now();
    const RemovalTruth r = removal_truth(scene, o->params, o->scene);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o->verbose)
      for (std::size_t x = 0; x < r.moved.size(); ++x) {
        if (r.simulated[x] == 0) continue;  // a surface: not removed
        std::cerr << "without " << scene.objects[x].id << ":";
        if (r.moved[x].empty() && r.knocked[x].empty()) std::cerr << " nothing moved";
        for (int y : r.moved[x]) std::cerr << " " << scene.objects[std::size_t(y)].id;
        if (!r.knocked[x].empty()) std::cerr << "; knocked on, not counted:";
        for (int y : r.knocked[x]) std::cerr << " " << scene.objects[std::size_t(y)].id;
        std::cerr << " (" << r.simulated[x] << " s simulated)\n";
      }
    write_output(o->output, ground_truth_to_json(r.truth));
    if (!o->output.empty() && o->output != "-") {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << seconds;
      std::cerr << o->output << ": " << r.truth.support.size() << " support relations, " << s.str()
                << " s\n";
    }
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pileplan::cli
