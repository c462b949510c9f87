// Reads back what the viewer's page embeds: the data block, the import map, base64 payloads.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace pileplan::test {

// The text between `open` and the next "</script>", parsed as JSON.
inline nlohmann::json script_json(const std::string& html, const std::string& open) {
  const std::size_t a = html.find(open);
  if (a == std::string::npos) throw std::runtime_error("no " + open + " in the page");
  const std::size_t b = html.find("</script>", a);
  if (b == std::string::npos) throw std::runtime_error("unterminated " + open);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

inline nlohmann::json page_data(const std::string& html) {
  return script_json(html, "<script type=\"application/json\" id=\"pileplan-data\">");
}

inline nlohmann::json import_map(const std::string& html) {
  return script_json(html, "<script type=\"importmap\">").at("imports");
}

inline std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw std::runtime_error("not base64");
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xff);
    }
  }
  return out;
}

// The bytes of a "data:...;base64,..." URL.
inline std::string data_url_bytes(const std::string& url) {
  const std::string prefix = "data:text/javascript;base64,";
  if (url.rfind(prefix, 0) != 0) throw std::runtime_error("not a base64 JavaScript data URL");
  return base64_decode(url.substr(prefix.size()));
}

}  // namespace pileplan::test
