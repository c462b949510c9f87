#include "pileplan/error.h"

#include <sstream>

namespace pileplan {

std::string format_diagnostic(const SourceLocation& where, const std::string& message) {
  // Built with an ostringstream: GCC 12 warns falsely (-Wrestrict) on chained string appends.
  std::ostringstream out;
  if (!where.file.empty()) {
    out << where.file;
    if (where.line > 0) {
      out << ':' << where.line;
      if (where.column > 0) out << ':' << where.column;
    }
    out << ": ";
  }
  out << "error: ";
  if (!where.field.empty()) out << where.field << ": ";
  out << message;
  return out.str();
}

Error::Error(SourceLocation where, std::string message)
    : std::runtime_error(format_diagnostic(where, message)),
      where_(std::move(where)),
      message_(std::move(message)) {}

}  // namespace pileplan
