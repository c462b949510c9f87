// Writing a command's output: to stdout, or to a file that is never left half-written.
#pragma once

#include <string>

namespace pileplan::cli {

// Writes `text` to `path` (stdout when empty or "-"). A file is written beside its final name
// and renamed, so a failure never leaves a half-written output behind.
void write_output(const std::string& path, const std::string& text);

}  // namespace pileplan::cli
