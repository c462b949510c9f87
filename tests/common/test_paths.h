// Paths the tests use: the source tree (examples/, domains/) and the test data in tests/data.
#pragma once

#include <string>

namespace pileplan::test {

inline std::string source_path(const std::string& rel) {
  return std::string(PILEPLAN_SOURCE_DIR) + "/" + rel;
}
// Third-party test inputs (IPC tasks, real point clouds): tests/data/README.md.
inline std::string data_path(const std::string& rel) {
  return std::string(PILEPLAN_SOURCE_DIR) + "/tests/data/" + rel;
}
// The whole IPC collection, unpacked from tests/data/pddl/ipc-all.tar.xz at configure time.
inline std::string ipc_collection_path(const std::string& rel) {
  return std::string(PILEPLAN_IPC_ALL_DIR) + "/" + rel;
}
inline std::string pileplan_binary() {
  return PILEPLAN_BINARY;
}

}  // namespace pileplan::test
