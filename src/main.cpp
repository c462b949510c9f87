// pileplan: the command-line program. A thin layer that wires files to the libraries.
#include <exception>
#include <iostream>

#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"

int main(int argc, char** argv) {
  using namespace pileplan;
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
  cli::register_perceive(app, table);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  try {
    for (const auto& [sub, run] : table.entries())
      if (sub->parsed()) return run();
    std::cerr << "pileplan: error: no subcommand given\n";
    return kExitUsage;
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return kExitInputError;
  } catch (const CLI::Error& e) {  // a combination of options that parsing alone cannot reject
    std::cerr << "pileplan: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "pileplan: error: out of memory\n";
    return kExitMemoryLimit;
  } catch (const std::exception& e) {
    std::cerr << "pileplan: internal error: " << e.what() << "\n";
    return kExitInternalError;
  }
}
