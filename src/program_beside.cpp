#include "program_beside.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "pileplan/exit_codes.h"

namespace pileplan::cli {

int run_program_beside(const char* name, int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path program =
      (ec ? std::filesystem::path(argv[0]) : self).parent_path() / name;
  const std::string path = program.string();
  std::vector<char*> args;
  args.push_back(const_cast<char*>(path.c_str()));
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(path.c_str(), args.data());
  std::cerr << "pileplan: error: this command needs the program " << path << ": "
            << std::strerror(errno) << "\n";
  return kExitToolMissing;
}

}  // namespace pileplan::cli
