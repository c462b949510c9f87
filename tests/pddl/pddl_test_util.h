// Helpers shared by the PDDL tests.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "../common/test_paths.h"
#include "pileplan/error.h"
#include "pileplan/planner/pddl.h"

namespace pileplan::test {

inline std::string ipc(const std::string& rel) {
  return data_path("pddl/ipc/" + rel);
}

// Runs `f`, expecting a pileplan::Error at line:col whose message contains `needle`.
template <class F>
void expect_error_at(F f, int line, int col, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error thrown; expected '" << needle << "' at " << line << ":" << col;
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, col) << e.what();
    EXPECT_NE(e.message().find(needle), std::string::npos) << e.what();
  }
}

}  // namespace pileplan::test
