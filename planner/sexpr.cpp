#include "sexpr.h"

#include <cstdio>

#include "pileplan/error.h"

namespace pileplan::planner::detail {

namespace {

// PDDL names are ASCII letters, digits, '-' and '_'; variables add '?', keywords ':', numbers
// '.' and '+', comparisons and arithmetic '=', '<', '>', '*', '/'. Nothing else may appear in a
// token, so that no NUL, control byte or undecodable byte reaches a name or a diagnostic.
// ASCII ranges, not std::isalnum, whose answer for bytes >= 0x80 depends on the locale.
bool is_name_char(unsigned char c) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  switch (c) {
    case '-':
    case '_':
    case '?':
    case ':':
    case '.':
    case '+':
    case '=':
    case '<':
    case '>':
    case '*':
    case '/':
      return true;
    default:
      return false;
  }
}

// The ASCII blanks; std::isspace would add bytes >= 0x80 in some locales.
bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::string hex_byte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned>(c));
  return buf;
}

// Length of the well-formed UTF-8 sequence at text[i] (shortest form, no surrogates, at most
// U+10FFFF), 0 if there is none; `cp` receives the code point.
std::size_t utf8_sequence(const std::string& text, std::size_t i, unsigned* cp) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  unsigned v = 0;
  unsigned min = 0;
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2, v = c & 0x1fu, min = 0x80;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3, v = c & 0x0fu, min = 0x800;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4, v = c & 0x07u, min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xc0u) != 0x80u) return 0;
    v = (v << 6) | (b(k) & 0x3fu);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return 0;
  *cp = v;
  return n;
}

// Why the byte at text[i] cannot be part of a name.
std::string bad_name_byte(const std::string& text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (c >= 0x80) {
    unsigned cp = 0;
    if (utf8_sequence(text, i, &cp) == 0)
      return "invalid byte " + hex_byte(c) + " (not UTF-8) in a name";
    char buf[16];
    std::snprintf(buf, sizeof buf, "U+%04X", cp);
    return std::string("non-ASCII character ") + buf +
           " in a name (names are ASCII letters, digits, '-' and '_'; comments may hold any "
           "UTF-8)";
  }
  if (c < 0x20 || c == 0x7f)
    return "invalid byte " + hex_byte(c) + " (a control character) in a name";
  if (c == '"')
    return "'\"' in a name: PDDL has no strings (names are letters, digits, '-' and '_')";
  return std::string("character '") + static_cast<char>(c) +
         "' is not allowed in a name (names are letters, digits, '-' and '_')";
}

}  // namespace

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
    if (is_blank(c)) {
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
      if (d == '(' || d == ')' || d == ';' || is_blank(d)) break;
      if (!is_name_char(static_cast<unsigned char>(d)))
        fail(TextPos{line, col}, bad_name_byte(text, i));
      e.symbol.push_back(d >= 'A' && d <= 'Z' ? static_cast<char>(d - 'A' + 'a') : d);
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
