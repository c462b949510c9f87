// pileplan support: a scene file in, its support graph out.
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/support_graph_io.h"

namespace pileplan::cli {

void register_support(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string scene, format = "text", output;
    grounding::SupportParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("support", "Extract the support graph of a scene");
  sub->add_option("SCENE", o->scene, "scene file (JSON)")->required();
  add_support_options(sub, o->params);
  sub->add_option("--format", o->format, "output format")
      ->check(CLI::IsMember({"json", "dot", "svg", "text"}))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "write here instead of stdout");
  table.add(sub, [o]() {
    using namespace grounding;
    const Scene scene = load_scene(o->scene);
    const SupportResult r = analyse_support(scene, o->params);
    std::string text;
    std::vector<std::string> unstable;
    for (int i : r.unstable) unstable.push_back(scene.objects[static_cast<std::size_t>(i)].id);
    const bool eq = o->params.strategy == SupportStrategy::kEquilibrium;
    if (o->format == "json") {
      text = support_graph_to_json(r.graph, &o->params, eq ? &unstable : nullptr,
                                   eq ? &r.held_falls : nullptr, eq ? &r.grounded : nullptr);
    } else if (o->format == "dot") {
      text = support_graph_to_dot(r.graph);
    } else if (o->format == "text") {
      text = support_graph_to_text(r.graph);
      for (const SupportEdge& e : r.held_falls)
        text += "a safe lift would still drop: " + r.graph.name(e.from) + " -> " +
                r.graph.name(e.to) + "  (" + e.reason + ")\n";
      for (const SupportEdge& e : r.grounded)
        text += "rests on a surface only through others: " + r.graph.name(e.from) + " -> " +
                r.graph.name(e.to) + "  (" + e.reason + ")\n";
      if (!unstable.empty()) {
        text += "cannot be at rest in the analysis:";
        for (const auto& id : unstable) text += " " + id;
        text += "\n";
      }
    } else {
      try {
        text = render_svg(support_graph_to_dot(r.graph));
      } catch (const ToolMissingError& e) {
        std::cerr << "pileplan: error: " << e.what() << "\n";
        return static_cast<int>(kExitToolMissing);
      }
    }
    write_output(o->output, text);
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pileplan::cli
