// Helpers shared by the fuzz targets: an input of several files separated by a line "%%%%".
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pileplan::fuzz {

// The separator between the parts of one input (PDDL and the other formats never contain it).
inline constexpr std::string_view kPartSeparator = "\n%%%%\n";

// Splits `data` at every separator line; at most `max_parts` parts (the last keeps the rest).
inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size,
                                            std::size_t max_parts) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = text.find(kPartSeparator, begin);
    if (at == std::string_view::npos) break;
    parts.emplace_back(text.substr(begin, at - begin));
    begin = at + kPartSeparator.size();
  }
  parts.emplace_back(text.substr(begin));
  return parts;
}

}  // namespace pileplan::fuzz
