// pileplan-scene: every command of pileplan but perceive. A thin layer that wires files to the
// libraries. The program `pileplan` (main.cpp) hands it every command line that needs more than
// the planner.
//
// `perceive` (and `draw --cloud`) runs the program pileplan-perceive installed beside this one:
// only it links PCL, whose I/O library loads VTK and OpenNI at start-up (about 0.1 s of CPU), a
// cost that every planning call would otherwise pay.
#include <cstring>

#include "cli_main.h"
#include "commands.h"
#include "plan_command.h"
#include "program_beside.h"

namespace {

// `draw --cloud` and `view --cloud` read a cloud, which only pileplan-perceive can: they run
// there. Options after "--" are positionals, not a --cloud.
bool reads_a_cloud(int argc, char** argv) {
  if (argc < 2 || (std::strcmp(argv[1], "draw") != 0 && std::strcmp(argv[1], "view") != 0))
    return false;
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) return false;
    if (std::strcmp(argv[i], "--cloud") == 0 || std::strncmp(argv[i], "--cloud=", 8) == 0)
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pileplan;
  if ((argc >= 2 && std::strcmp(argv[1], "perceive") == 0) || reads_a_cloud(argc, argv))
    return cli::run_program_beside("pileplan-perceive", argc, argv);

  CLI::App app{"pileplan: support relations and safe bimanual manipulation planning for piles",
               "pileplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pileplan 0.1.0");
  cli::CommandTable table;
  cli::register_support(app, table);
  cli::register_eval(app, table);
  cli::register_ik(app, table);
  cli::register_monitor(app, table);
  cli::register_correct(app, table);
  cli::register_plan(app, table, cli::add_scene_task_source);
  cli::register_validate(app, table);
  cli::register_render(app, table);
  cli::register_sim(app, table);
  cli::register_draw(app, table);
  cli::register_view(app, table);
  // Listed for --help only; main() hands it to pileplan-perceive before parsing.
  app.add_subcommand("perceive",
                     "Point cloud(s) to a scene: table plane, segmentation, box/cylinder/sphere "
                     "fitting (pileplan perceive --help)")
      ->allow_extras();
  return cli::run_main(app, table, argc, argv);
}
