// pileplan correct: the support graph after a safe bimanual step, given the monitor's verdict
// (paper Algorithm 1): G_new and G_corr.
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/fall_detection.h"
#include "pileplan/grounding/graph_correction.h"
#include "pileplan/grounding/support_graph_io.h"

namespace pileplan::cli {

void register_correct(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string graph, output, trace, emit = "both";
    grounding::SafeStepRecord step;
    bool fell = false, no_fall = false;
    grounding::FallDetectorParams params;
    std::vector<double> gravity{0, 0, -1};
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "correct", "Correct a support graph after a safe bimanual step (G_new, G_corr)");
  sub->add_option("GRAPH", o->graph, "support graph (JSON of pileplan support --format json)")
      ->required();
  sub->add_option("--target", o->step.target, "T: the object the acting hand moved")->required();
  sub->add_option("--secured", o->step.secured, "S: the object the other hand secured")->required();
  sub->add_option("--hand", o->step.securing_hand, "H_S: the securing hand")->required();
  auto* verdict = sub->add_option_group("verdict", "what the securing hand felt");
  verdict->add_flag("--fell", o->fell, "S fell into the securing hand");
  verdict->add_flag("--no-fall", o->no_fall, "S stayed where it was");
  verdict->add_option("--ft", o->trace, "decide from this force trace (see pileplan monitor)");
  verdict->require_option(1);
  add_fall_detector_options(sub, o->params, o->gravity);
  sub->add_option("--emit", o->emit,
                  "both: {fell, resulting, corrected_initial}; resulting or corrected: that graph "
                  "alone, in the format of pileplan support --format json (for plan --graph)")
      ->check(CLI::IsMember({"both", "resulting", "corrected"}))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "write here instead of stdout");
  table.add(sub, [o]() {
    const auto graph = grounding::load_support_graph(o->graph);
    bool fell = o->fell;
    if (!o->trace.empty())
      fell = grounding::detect_fall(
                 grounding::load_force_trace(o->trace, gravity_vector(o->gravity)), o->params)
                 .fell;
    const auto c = grounding::correct_support_graph(graph, o->step, fell);
    if (o->emit != "both") {
      write_output(o->output, grounding::support_graph_to_json(
                                  o->emit == "resulting" ? c.resulting : c.corrected_initial));
      return static_cast<int>(kExitOk);
    }
    nlohmann::ordered_json j;
    j["fell"] = fell;
    j["resulting"] = nlohmann::ordered_json::parse(grounding::support_graph_to_json(c.resulting));
    j["corrected_initial"] =
        nlohmann::ordered_json::parse(grounding::support_graph_to_json(c.corrected_initial));
    write_output(o->output, j.dump(2) + "\n");
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pileplan::cli
