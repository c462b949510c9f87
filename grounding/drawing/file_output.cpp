#include "file_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "pileplan/error.h"

namespace pileplan::grounding {

std::string markup_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

void write_file_beside(const std::string& path, std::string_view bytes) {
  // Beside the final name (same file system, so rename is atomic), unique per process.
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  auto fail = [&](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw Error(SourceLocation{path, 0, 0, ""}, what + ": " + std::strerror(err));
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail("cannot open file for writing", errno);
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int write_errno = errno;
  if (std::fclose(f) != 0 || !written) fail("cannot write file", written ? errno : write_errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot write file", errno);
}

}  // namespace pileplan::grounding
