// What every writer of the drawing library shares: markup escaping, and files written beside
// their final name and renamed, so that a failure never leaves half a file.
#pragma once

#include <string>
#include <string_view>

namespace pileplan::grounding {

// & < > " as entities (XML, SVG and HTML text and attribute values).
std::string markup_escape(std::string_view text);

// Writes `bytes` to PATH.tmpPID and renames it to `path`. Throws pileplan::Error naming `path`.
void write_file_beside(const std::string& path, std::string_view bytes);

}  // namespace pileplan::grounding
