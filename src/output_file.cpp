#include "output_file.h"

#include <cstdio>
#include <fstream>
#include <iostream>

#include "pileplan/error.h"

namespace pileplan::cli {

void write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text << std::flush;
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw Error(SourceLocation{path, 0, 0, ""}, "cannot open file for writing");
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw Error(SourceLocation{path, 0, 0, ""}, "cannot write file");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(SourceLocation{path, 0, 0, ""}, "cannot write file");
  }
}

}  // namespace pileplan::cli
