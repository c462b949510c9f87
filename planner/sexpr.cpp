#include "sexpr.h"

#include <cctype>

#include "pileplan/error.h"

namespace pileplan::planner::detail {

std::vector<SExpr> read_sexprs(const std::string& text, const std::string& file, TextPos* eof) {
  std::vector<SExpr> top;
  std::vector<SExpr> stack;  // open lists, innermost last; built iteratively, no recursion
  int line = 1;
  int col = 1;
  std::size_t i = 0;
  auto fail = [&](TextPos at, const std::string& msg) {
    throw Error(SourceLocation{file, at.line, at.column, ""}, msg);
  };
  auto emit = [&](SExpr e) {
    if (stack.empty())
      top.push_back(std::move(e));
    else
      stack.back().items.push_back(std::move(e));
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      col = 1;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++col;
      ++i;
      continue;
    }
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    const TextPos here{line, col};
    if (c == '(') {
      if (static_cast<int>(stack.size()) >= kMaxNesting)
        fail(here, "parentheses nested deeper than " + std::to_string(kMaxNesting) + " levels");
      SExpr e;
      e.is_list = true;
      e.pos = here;
      stack.push_back(std::move(e));
      ++col;
      ++i;
      continue;
    }
    if (c == ')') {
      if (stack.empty()) fail(here, "unbalanced parentheses: ')' without a matching '('");
      SExpr e = std::move(stack.back());
      stack.pop_back();
      e.end = here;
      emit(std::move(e));
      ++col;
      ++i;
      continue;
    }
    SExpr e;
    e.pos = here;
    while (i < text.size()) {
      const char d = text[i];
      if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
      e.symbol.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(d))));
      ++col;
      ++i;
    }
    emit(std::move(e));
  }
  if (!stack.empty()) fail(stack.back().pos, "unbalanced parentheses: this '(' is never closed");
  if (eof) *eof = TextPos{line, col};
  return top;
}

}  // namespace pileplan::planner::detail
