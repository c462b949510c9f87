// pileplan: the command-line program. It plans and validates PDDL tasks itself, linking only
// the planner, and hands every other command line to pileplan-scene, installed beside it: the
// geometry, IK, LP and physics libraries that scene commands need take most of a tiny task's
// time just to load (about 15 ms of relocations and page faults for some 50 shared libraries).
#include <string_view>

#include "cli_main.h"
#include "commands.h"
#include "plan_command.h"
#include "program_beside.h"

namespace {

// A PDDL task needs the planner alone: `plan` without a scene, `validate`, `--version`. Help
// is pileplan-scene's, which lists every command and option.
bool planner_alone(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view command = argv[1];
  if (command == "--version") return argc == 2;
  if (command != "plan" && command != "validate") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all" || a.starts_with("--scene")) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pileplan;
  const auto run_scene_program = [&] {
    return cli::run_program_beside("pileplan-scene", argc, argv);
  };
  if (!planner_alone(argc, argv)) return run_scene_program();
  CLI::App app{"pileplan: support relations and safe bimanual manipulation planning for piles",
               "pileplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pileplan 0.1.0");
  cli::CommandTable table;
  cli::register_plan(app, table, nullptr);
  cli::register_validate(app, table);
  // An option of scene planning (--robot, --goal, ...) or a mistake: pileplan-scene parses
  // it again and says which.
  return cli::run_main(app, table, argc, argv, run_scene_program);
}
