// pileplan-perceive: `pileplan perceive` as its own program, the only one that links PCL.
// pileplan runs it as `pileplan-perceive perceive ARGS...`.
#include "cli_main.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"pileplan perceive: point cloud(s) to a scene", "pileplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pileplan 0.1.0");
  pileplan::cli::CommandTable table;
  pileplan::cli::register_perceive(app, table);
  return pileplan::cli::run_main(app, table, argc, argv);
}
