// pileplan monitor: did an object fall into the securing hand? (median derivative filter)
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/fall_detection.h"

namespace pileplan::cli {

void register_monitor(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string trace, format = "text", output;
    grounding::FallDetectorParams params;
    std::vector<double> gravity{0, 0, -1};
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "monitor", "Detect from a force trace whether an object fell into the securing hand");
  sub->add_option("TRACE", o->trace, "CSV: time, f  or  time, fx, fy, fz")->required();
  add_fall_detector_options(sub, o->params, o->gravity);
  sub->add_option("--format", o->format, "output format")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "write here instead of stdout");
  table.add(sub, [o]() {
    o->params.validate();
    const auto samples = grounding::load_force_trace(o->trace, gravity_vector(o->gravity));
    const auto v = grounding::detect_fall(samples, o->params);
    std::ostringstream out;
    if (o->format == "json") {
      nlohmann::ordered_json j = {{"fell", v.fell},
                                  {"samples", samples.size()},
                                  {"max_filtered", v.max_filtered},
                                  {"threshold", o->params.threshold}};
      if (v.fell) {
        j["sample"] = *v.sample;
        j["time"] = *v.time;
      }
      out << j.dump(2) << "\n";
    } else if (v.fell) {
      out << "fall detected at t = " << *v.time << " s (sample " << *v.sample << " of "
          << samples.size() << ", f^ = " << v.filtered[*v.sample] << " > " << o->params.threshold
          << ")\n";
    } else {
      out << "no fall detected (" << samples.size() << " samples, max f^ = " << v.max_filtered
          << " <= " << o->params.threshold << ")\n";
    }
    write_output(o->output, out.str());
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pileplan::cli
