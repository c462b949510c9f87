// pileplan-perceive: `pileplan perceive` as its own program, the only one that links PCL.
// pileplan runs it as `pileplan-perceive perceive ARGS...` (and `draw`/`view` with a cloud).
#include "cli_main.h"
#include "commands.h"
#include "pileplan/grounding/point_cloud.h"

int main(int argc, char** argv) {
  CLI::App app{"pileplan perceive: point cloud(s) to a scene", "pileplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pileplan 0.1.0");
  pileplan::cli::CommandTable table;
  pileplan::cli::register_perceive(app, table);
  // `pileplan draw --cloud` and `view --cloud` come here: the one program with a cloud reader.
  const pileplan::cli::CloudLoader load_cloud = [](const std::string& path) {
    auto cloud = pileplan::grounding::load_point_cloud(path);
    return std::make_pair(std::move(cloud.points), std::move(cloud.colours));
  };
  pileplan::cli::register_draw(app, table, load_cloud);
  pileplan::cli::register_view(app, table, load_cloud);
  return pileplan::cli::run_main(app, table, argc, argv);
}
