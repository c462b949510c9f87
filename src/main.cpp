// pileplan: the command-line program. A thin layer that wires files to the libraries.
//
// `pileplan perceive` (and `draw --cloud`) runs the program pileplan-perceive installed beside
// this one: only it links PCL, whose I/O library loads VTK and OpenNI at start-up (about 0.1 s
// of CPU), a cost that every planning call would otherwise pay.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli_main.h"
#include "commands.h"
#include "pileplan/exit_codes.h"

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

int run_perceive(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path helper =
      (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "pileplan-perceive";
  const std::string path = helper.string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(path.c_str()));
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);  // "perceive" and its arguments
  args.push_back(nullptr);
  ::execv(path.c_str(), args.data());
  std::cerr << "pileplan: error: perceive needs the program " << path << ": "
            << std::strerror(errno) << "\n";
  return pileplan::kExitToolMissing;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pileplan;
  if (argc >= 2 && std::strcmp(argv[1], "perceive") == 0) return run_perceive(argc, argv);
  if (reads_a_cloud(argc, argv)) return run_perceive(argc, argv);

  CLI::App app{"pileplan: support relations and safe bimanual manipulation planning for piles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pileplan 0.1.0");
  cli::CommandTable table;
  cli::register_support(app, table);
  cli::register_eval(app, table);
  cli::register_ik(app, table);
  cli::register_monitor(app, table);
  cli::register_correct(app, table);
  cli::register_plan(app, table);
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
