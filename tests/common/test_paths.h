// Paths the tests use: the source tree (examples/, domains/) and ../shared beside it.
#pragma once

#include <string>

namespace pileplan::test {

inline std::string source_path(const std::string& rel) {
  return std::string(PILEPLAN_SOURCE_DIR) + "/" + rel;
}
inline std::string shared_path(const std::string& rel) {
  return std::string(PILEPLAN_SOURCE_DIR) + "/../shared/" + rel;
}
inline std::string pileplan_binary() {
  return PILEPLAN_BINARY;
}

}  // namespace pileplan::test
