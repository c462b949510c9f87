#include "pileplan/planner/task.h"

namespace pileplan::planner {

std::string Operator::ipc_string() const {
  std::string s = "(" + name;
  for (const auto& a : args) s += " " + a;
  s += ")";
  return s;
}

}  // namespace pileplan::planner
