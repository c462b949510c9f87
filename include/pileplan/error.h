// The project's own exception: every input error names where it happened.
#pragma once

#include <stdexcept>
#include <string>

namespace pileplan {

// Where an error was found. A location has a file and either a line/column (text formats such
// as PDDL) or a field path (JSON formats such as scenes: "objects[2].extents").
struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based, 0 = unknown
  int column = 0;  // 1-based, 0 = unknown
  std::string field;
};

// Thrown for bad input (files, options). what() is the formatted diagnostic,
// "FILE:LINE:COL: error: MESSAGE" or "FILE: error: FIELD: MESSAGE".
class Error : public std::runtime_error {
 public:
  Error(SourceLocation where, std::string message);
  explicit Error(std::string message) : Error(SourceLocation{}, std::move(message)) {}

  const SourceLocation& where() const noexcept { return where_; }
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// Formats a diagnostic in the compiler style that editors understand.
std::string format_diagnostic(const SourceLocation& where, const std::string& message);

}  // namespace pileplan
