#include "cli_main.h"

#include <exception>
#include <iostream>

#include "pileplan/error.h"
#include "pileplan/exit_codes.h"

namespace pileplan::cli {

int run_main(CLI::App& app, const CommandTable& table, int argc, char** argv,
             const std::function<int()>& on_parse_error) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (on_parse_error && e.get_exit_code() != 0) return on_parse_error();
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

}  // namespace pileplan::cli
