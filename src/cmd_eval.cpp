// pileplan eval: precision and recall of support hypotheses against ground truth (eq. 6), for
// one scene or, with --table, for every scene of a folder under all seven strategies (Table I and
// eq).
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/evaluation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"

namespace pileplan::cli {

namespace {

using namespace grounding;

struct Strategy {
  const char* name;
  SupportStrategy strategy;
  bool ud;
};
constexpr Strategy kTableStrategies[] = {
    {"a0", SupportStrategy::kAlpha0, false},
    {"a10N", SupportStrategy::kAlphaNoSupport, false},
    {"a10S", SupportStrategy::kAlphaSupport, false},
    {"a0+UD", SupportStrategy::kAlpha0, true},
    {"a10N+UD", SupportStrategy::kAlphaNoSupport, true},
    {"a10S+UD", SupportStrategy::kAlphaSupport, true},
    {"eq", SupportStrategy::kEquilibrium, false},
};

std::string fixed2(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << v;
  return s.str();
}

int eval_one(const std::string& scene_path, const std::string& truth_path,
             const SupportParams& params, const std::string& format, const std::string& output) {
  const Scene scene = load_scene(scene_path);
  const SupportGraph truth = truth_graph(load_ground_truth(truth_path), scene);
  const SupportGraph hyp = analyse_support(scene, params).graph;
  const Evaluation e = evaluate(hyp, truth);
  std::vector<std::pair<std::string, std::string>> missed, wrong;
  for (const auto& [a, b] : e.missed) missed.emplace_back(hyp.name(a), hyp.name(b));
  for (const auto& [a, b] : e.false_positives) wrong.emplace_back(hyp.name(a), hyp.name(b));
  std::ostringstream out;
  if (format == "json") {
    nlohmann::ordered_json j = {{"scene", scene_path},
                                {"strategy", to_string(params.strategy)},
                                {"uncertainty_detection", params.uncertainty_detection},
                                {"precision", e.precision},
                                {"recall", e.recall},
                                {"true_positives", e.true_positives},
                                {"hypothesis_edges", e.hypothesis_edges},
                                {"truth_edges", e.truth_edges},
                                {"missed", missed},
                                {"false_positives", wrong}};
    out << j.dump(2) << "\n";
  } else {
    out << "precision " << fixed2(e.precision) << " (" << e.true_positives << "/"
        << e.hypothesis_edges << ")\nrecall    " << fixed2(e.recall) << " (" << e.true_positives
        << "/" << e.truth_edges << ")\n";
    for (const auto& [a, b] : missed) out << "missed: " << a << " -> " << b << "\n";
    for (const auto& [a, b] : wrong) out << "false positive: " << a << " -> " << b << "\n";
  }
  write_output(output, out.str());
  return kExitOk;
}

int eval_table(const std::string& dir, const SupportParams& base, const std::string& format,
               const std::string& output) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(SourceLocation{dir, 0, 0, ""}, "not a directory");
  std::vector<std::string> names;  // scene base names with a truth file beside them
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    if (entry.path().extension() != ".json" || file.ends_with(".truth.json")) continue;
    const std::string stem = entry.path().stem().string();
    if (fs::exists(fs::path(dir) / (stem + ".truth.json"))) names.push_back(stem);
  }
  std::sort(names.begin(), names.end());
  if (names.empty())
    throw Error(SourceLocation{dir, 0, 0, ""}, "no scene X.json with a truth file X.truth.json");

  struct Cell {
    double prec, rec;
  };
  std::vector<std::vector<Cell>> cells(std::size(kTableStrategies));
  for (const auto& name : names) {
    const std::string scene_path = (fs::path(dir) / (name + ".json")).string();
    const Scene scene = load_scene(scene_path);
    const SupportGraph truth =
        truth_graph(load_ground_truth((fs::path(dir) / (name + ".truth.json")).string()), scene);
    for (std::size_t s = 0; s < std::size(kTableStrategies); ++s) {
      SupportParams p = base;
      p.strategy = kTableStrategies[s].strategy;
      p.uncertainty_detection = kTableStrategies[s].ud;
      const Evaluation e = evaluate(analyse_support(scene, p).graph, truth);
      cells[s].push_back({e.precision, e.recall});
    }
  }
  std::ostringstream out;
  if (format == "json") {
    nlohmann::ordered_json j;
    j["scenes"] = names;
    for (std::size_t s = 0; s < std::size(kTableStrategies); ++s) {
      nlohmann::ordered_json row;
      double mp = 0, mr = 0;
      for (const auto& c : cells[s]) {
        row["precision"].push_back(c.prec);
        row["recall"].push_back(c.rec);
        mp += c.prec;
        mr += c.rec;
      }
      row["mean_precision"] = mp / names.size();
      row["mean_recall"] = mr / names.size();
      j["strategies"][kTableStrategies[s].name] = row;
    }
    out << j.dump(2) << "\n";
  } else {
    // Scenes become columns S1..Sn as in the paper's Table I; a legend names them.
    const bool md = format == "markdown";
    auto row = [&](const std::string& a, const std::string& b, const std::vector<std::string>& v) {
      if (md) {
        out << "| " << a << " | " << b;
        for (const auto& x : v) out << " | " << x;
        out << " |\n";
      } else {
        out << std::left << std::setw(9) << a << std::setw(6) << b;
        for (const auto& x : v) out << std::right << std::setw(6) << x;
        out << "\n";
      }
    };
    std::vector<std::string> head;
    for (std::size_t i = 0; i < names.size(); ++i) head.push_back("S" + std::to_string(i + 1));
    head.push_back("Mean");
    row("Strategy", "", head);
    if (md) {
      out << "|---|---|";
      for (std::size_t i = 0; i < head.size(); ++i) out << "---|";
      out << "\n";
    }
    for (std::size_t s = 0; s < std::size(kTableStrategies); ++s) {
      std::vector<std::string> prec, rec;
      double mp = 0, mr = 0;
      for (const auto& c : cells[s]) {
        prec.push_back(fixed2(c.prec));
        rec.push_back(fixed2(c.rec));
        mp += c.prec;
        mr += c.rec;
      }
      prec.push_back(fixed2(mp / names.size()));
      rec.push_back(fixed2(mr / names.size()));
      row(kTableStrategies[s].name, "Prec", prec);
      row("", "Rec", rec);
    }
    out << "\n";
    for (std::size_t i = 0; i < names.size(); ++i)
      out << (md ? "- " : "") << "S" << i + 1 << " = " << names[i] << "\n";
  }
  write_output(output, out.str());
  return kExitOk;
}

}  // namespace

void register_eval(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene, truth, table_dir, format = "text", output;
    SupportParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "eval", "Precision and recall of the support hypothesis against ground truth");
  sub->add_option("SCENE", o->scene, "scene file (JSON)");
  sub->add_option("TRUTH", o->truth, "ground-truth file (JSON)");
  sub->add_option("--table", o->table_dir,
                  "run every scene X.json with X.truth.json in this folder under all seven "
                  "strategies and print a table like the paper's Table I");
  add_support_options(sub, o->params);
  sub->add_option("--format", o->format, "output format")
      ->check(CLI::IsMember({"text", "markdown", "json"}))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "write here instead of stdout");
  table.add(sub, [o]() {
    if (!o->table_dir.empty()) {
      if (!o->scene.empty())
        throw CLI::ValidationError("eval", "--table takes no SCENE/TRUTH arguments");
      return eval_table(o->table_dir, o->params, o->format, o->output);
    }
    if (o->scene.empty() || o->truth.empty())
      throw CLI::ValidationError("eval", "needs SCENE and TRUTH, or --table DIR");
    return eval_one(o->scene, o->truth, o->params, o->format, o->output);
  });
}

}  // namespace pileplan::cli
