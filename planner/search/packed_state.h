// Packed propositional states: one bit per fact, stored in 64-bit words.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pileplan/planner/task.h"

namespace pileplan::planner::search {

using Word = std::uint64_t;
using StateId = std::uint32_t;
using OpId = std::uint32_t;
inline constexpr StateId kNoState = static_cast<StateId>(-1);
inline constexpr OpId kNoOp = static_cast<OpId>(-1);

inline std::size_t words_for(std::size_t num_facts) {
  return (num_facts + 63) / 64;
}

inline bool test_fact(const Word* s, FactId f) {
  return (s[f >> 6] >> (f & 63)) & 1u;
}
inline void set_fact(Word* s, FactId f) {
  s[f >> 6] |= Word{1} << (f & 63);
}
inline void clear_fact(Word* s, FactId f) {
  s[f >> 6] &= ~(Word{1} << (f & 63));
}

inline bool holds(const Word* s, const Literal& l) {
  return test_fact(s, l.fact) == l.value;
}
inline bool holds_all(const Word* s, const std::vector<Literal>& ls) {
  for (const Literal& l : ls)
    if (!holds(s, l)) return false;
  return true;
}

// The facts of a packed state, in increasing order (for tests and debugging).
inline std::vector<FactId> unpack(const Word* s, std::size_t num_facts) {
  std::vector<FactId> facts;
  for (FactId f = 0; f < num_facts; ++f)
    if (test_fact(s, f)) facts.push_back(f);
  return facts;
}

}  // namespace pileplan::planner::search
