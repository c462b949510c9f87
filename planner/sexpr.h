// S-expression reader for PDDL and plan files: tokens, comments, parentheses, positions.
#pragma once

#include <string>
#include <vector>

#include "pileplan/planner/pddl.h"

namespace pileplan::planner::detail {

// Deeper nesting is an input error, so that no later recursive stage can overflow the stack.
inline constexpr int kMaxNesting = 128;

struct SExpr {
  bool is_list = false;
  std::string symbol;  // lower-cased; empty for lists
  std::vector<SExpr> items;
  TextPos pos;  // of the symbol, or of a list's '('
  TextPos end;  // of a list's ')'
};

// Reads every top-level expression of `text`. Throws pileplan::Error on unbalanced
// parentheses, nesting deeper than kMaxNesting, or a token byte that PDDL names cannot hold
// (letters, digits and - _ ? : . + = < > * / only; comments may hold any byte). `eof`
// receives the position just after the last character (for "unexpected end of file" messages).
std::vector<SExpr> read_sexprs(const std::string& text, const std::string& file,
                               TextPos* eof = nullptr);

}  // namespace pileplan::planner::detail
