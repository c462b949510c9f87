// PCD and PLY loading through PCL, guarded by our own header (and ASCII data) validation: PCL's
// readers trust the header (they allocate WIDTH x HEIGHT x point size before reading, index the
// data with it, and assert() on inconsistent PLY vertex properties), so a malformed file could
// crash, abort or exhaust memory. Everything that PCL would trust is checked here first.
#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "pileplan/error.h"
#include "pileplan/grounding/point_cloud.h"

namespace pileplan::grounding {

std::size_t PointCloud::finite_count() const {
  return static_cast<std::size_t>(std::count_if(
      points.begin(), points.end(), [](const Eigen::Vector3f& p) { return p.allFinite(); }));
}

namespace {

static_assert(std::endian::native == std::endian::little, "PCD binary data is little-endian");

constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;  // 2 GiB
// Decoded cloud data; PCL sizes it in 32-bit arithmetic.
constexpr std::uint64_t kMaxDataBytes = std::uint64_t{1} << 30;
constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 28;
constexpr std::size_t kMaxHeaderBytes = 1 << 20;
constexpr std::size_t kMaxFields = 256;
constexpr std::uint64_t kMaxPointBytes = 1 << 16;
// LZF expands at most 264 bytes from 3 (a back reference of maximal length).
constexpr std::uint64_t kLzfMaxRatio = 90;

[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
  throw Error(SourceLocation{path, line, 0, ""}, message);
}

std::string read_file_bytes(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail(path, 0, "cannot open file: no such file");
  if (!fs::is_regular_file(st)) fail(path, 0, "cannot open file: not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, 0, "cannot read file");
  if (size > kMaxFileBytes) fail(path, 0, "file larger than 2 GiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open file for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) fail(path, 0, "cannot read file");
  return bytes;
}

// One line of a text header: [begin, end) without the '\n', and where the next line starts
// (npos: the line ends the file without a newline).
struct Line {
  std::string_view text;
  std::size_t next = std::string_view::npos;
};

Line line_at(std::string_view bytes, std::size_t pos) {
  const std::size_t nl = bytes.find('\n', pos);
  if (nl == std::string_view::npos) return {bytes.substr(pos), std::string_view::npos};
  return {bytes.substr(pos, nl - pos), nl + 1};
}

// Splits on the delimiters PCL uses (space, tab, CR).
std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
  return out;
}

// PCL's tokenisers disagree on other control characters (split() vs operator>>), so reject them.
bool has_control_char(std::string_view line) {
  for (char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\r') || u == 0x7f) return true;
  }
  return false;
}

std::string quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  if (s.size() > 40) out += "...";
  return out + "'";
}

std::optional<std::uint64_t> parse_uint(std::string_view t, std::uint64_t max) {
  if (t.empty() || t.size() > 20) return std::nullopt;
  std::uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || v > max) return std::nullopt;
  return v;
}

bool parse_int_in(std::string_view t, std::int64_t lo, std::int64_t hi) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty() || t.front() == '+') return false;
  std::int64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && v >= lo && v <= hi;
}

// A floating-point token as PCL/boost would read it: decimal, "nan", "inf"; `single`: must fit
// a 4-byte float.
bool parse_real(std::string_view t, bool single, double* out = nullptr) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty() || t.front() == '+') return false;
  double v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) return false;
  if (single && std::isfinite(v) && std::abs(v) > std::numeric_limits<float>::max()) return false;
  if (out) *out = v;
  return true;
}

// ---------------------------------------------------------------------------------------------
// PCD

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  std::uint64_t count = 1;
};

enum class PcdData { kAscii, kBinary, kCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t point_step = 0;
  std::uint64_t width = 0, height = 0, points = 0;
  PcdData data = PcdData::kAscii;
  std::size_t data_offset = 0;
  int data_line = 0;
};

bool valid_field_name(std::string_view n) {
  if (n.empty() || n.size() > 64) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// The fields pileplan reads must have types it can convert.
void check_known_fields(const std::string& path, int line, const std::vector<PcdField>& fields) {
  bool x = false, y = false, z = false;
  for (const PcdField& f : fields) {
    const bool coord = f.name == "x" || f.name == "y" || f.name == "z";
    x = x || f.name == "x";
    y = y || f.name == "y";
    z = z || f.name == "z";
    if (coord && (f.type != 'F' || f.count != 1))
      fail(path, line, "field " + f.name + " must be a float (TYPE F, COUNT 1)");
    if ((f.name == "rgb" || f.name == "rgba") && (f.size != 4 || f.count != 1))
      fail(path, line, "field " + f.name + " must be one packed 4-byte value (SIZE 4, COUNT 1)");
    if (f.name == "label" && (f.type == 'F' || f.size > 4 || f.count != 1))
      fail(path, line, "field label must be an integer of at most 4 bytes (TYPE U or I, COUNT 1)");
  }
  if (!x || !y || !z) fail(path, line, "the cloud has no x y z fields");
}

void check_ascii_data(const std::string& path, const PcdHeader& h, std::string_view bytes,
                      int first_line) {
  std::uint64_t per_point = 0;
  for (const PcdField& f : h.fields) per_point += f.count;
  std::uint64_t idx = 0;
  int line_no = first_line;
  std::size_t pos = h.data_offset;
  while (idx < h.points) {
    if (pos >= bytes.size() || pos == std::string_view::npos)
      fail(path, line_no,
           "the data ends after " + std::to_string(idx) + " of " + std::to_string(h.points) +
               " points");
    const Line l = line_at(bytes, pos);
    if (!l.text.empty()) {
      if (has_control_char(l.text)) fail(path, line_no, "control character in the data");
      const auto tok = tokens_of(l.text);
      if (tok.size() != per_point)
        fail(path, line_no,
             "point " + std::to_string(idx + 1) + " has " + std::to_string(tok.size()) +
                 " values, the header declares " + std::to_string(per_point));
      std::size_t t = 0;
      for (const PcdField& f : h.fields) {
        for (std::uint64_t c = 0; c < f.count; ++c, ++t) {
          if (f.name == "_") continue;  // padding, skipped by PCL
          bool ok = false;
          if (f.type == 'F') {
            ok = parse_real(tok[t], f.size == 4);
          } else if (f.type == 'U') {
            const std::int64_t hi = f.size == 8 ? std::numeric_limits<std::int64_t>::max()
                                                : (std::int64_t{1} << (8 * f.size)) - 1;
            ok = parse_int_in(tok[t], 0, hi);
          } else {
            const std::int64_t hi = f.size == 8 ? std::numeric_limits<std::int64_t>::max()
                                                : (std::int64_t{1} << (8 * f.size - 1)) - 1;
            ok = parse_int_in(tok[t], -hi - 1, hi);
          }
          if (!ok)
            fail(path, line_no,
                 "value " + quoted(tok[t]) + " of field " + f.name + " is not a valid " +
                     (f.type == 'F' ? "float" : "integer") + " of " + std::to_string(f.size) +
                     " bytes");
        }
      }
      ++idx;
    }
    pos = l.next;
    ++line_no;
  }
  // Whatever follows the last point must be blank: PCL would ignore it silently.
  if (pos != std::string_view::npos && pos < bytes.size()) {
    for (std::size_t i = pos; i < bytes.size(); ++i) {
      const char c = bytes[i];
      if (c == '\n') ++line_no;
      if (c != ' ' && c != '\t' && c != '\r' && c != '\n')
        fail(path, line_no, "more data than the " + std::to_string(h.points) + " points declared");
    }
  }
}

PcdHeader validate_pcd(const std::string& path, std::string_view bytes) {
  PcdHeader h;
  enum Seen { kVersion, kFields, kSize, kType, kCount, kWidth, kHeight, kViewpoint, kPoints };
  bool seen[9] = {};
  int line_no = 0;
  int fields_line = 0, points_line = 0;
  std::size_t pos = 0;
  bool have_data = false;
  while (!have_data) {
    ++line_no;
    if (pos == std::string_view::npos || pos >= bytes.size())
      fail(path, line_no, line_no == 1 ? "empty file" : "the header has no DATA line");
    if (pos > kMaxHeaderBytes) fail(path, line_no, "the header is longer than 1 MiB");
    const Line l = line_at(bytes, pos);
    pos = l.next;
    if (l.text.empty()) continue;  // PCL skips empty lines
    if (has_control_char(l.text))
      fail(path, line_no, "control character in the header (not a PCD file?)");
    const auto tok = tokens_of(l.text);
    // PCL ends its header at a line of blanks: the rest would be misread.
    if (tok.empty()) fail(path, line_no, "blank line of spaces in the header");
    const std::string_view key = tok[0];
    if (key.front() == '#') continue;
    const std::size_t nvals = tok.size() - 1;
    auto once = [&](Seen s, const char* name) {
      if (seen[s]) fail(path, line_no, std::string(name) + " given twice");
      seen[s] = true;
    };
    auto need = [&](Seen s, const char* name, const char* what) {
      if (!seen[s]) fail(path, line_no, std::string(what) + " before " + name);
    };
    auto per_field = [&](const char* name) {
      if (nvals != h.fields.size())
        fail(path, line_no,
             std::string(name) + " has " + std::to_string(nvals) + " values for " +
                 std::to_string(h.fields.size()) + " fields");
    };
    if (key == "VERSION") {
      once(kVersion, "VERSION");
      if (nvals != 1) fail(path, line_no, "VERSION takes one value");
    } else if (key == "FIELDS" || key == "COLUMNS") {
      once(kFields, "FIELDS");
      if (nvals == 0) fail(path, line_no, "FIELDS lists no field");
      if (nvals > kMaxFields) fail(path, line_no, "more than 256 fields");
      for (std::size_t i = 1; i < tok.size(); ++i) {
        if (!valid_field_name(tok[i])) fail(path, line_no, "invalid field name " + quoted(tok[i]));
        PcdField f;
        f.name = std::string(tok[i]);
        if (f.name != "_")
          for (const PcdField& g : h.fields)
            if (g.name == f.name) fail(path, line_no, "field " + f.name + " given twice");
        h.fields.push_back(f);
      }
      fields_line = line_no;
    } else if (key == "SIZE") {
      need(kFields, "SIZE", "FIELDS must come");
      once(kSize, "SIZE");
      per_field("SIZE");
      for (std::size_t i = 0; i < nvals; ++i) {
        const auto v = parse_uint(tok[i + 1], 8);
        if (!v || (*v != 1 && *v != 2 && *v != 4 && *v != 8))
          fail(path, line_no, "SIZE " + quoted(tok[i + 1]) + " is not 1, 2, 4 or 8");
        h.fields[i].size = static_cast<int>(*v);
      }
    } else if (key == "TYPE") {
      need(kSize, "TYPE", "SIZE must come");
      once(kType, "TYPE");
      per_field("TYPE");
      for (std::size_t i = 0; i < nvals; ++i) {
        const std::string_view t = tok[i + 1];
        if (t != "F" && t != "U" && t != "I")
          fail(path, line_no, "TYPE " + quoted(t) + " is not F, U or I");
        h.fields[i].type = t[0];
        if (t == "F" && h.fields[i].size != 4 && h.fields[i].size != 8)
          fail(path, line_no, "field " + h.fields[i].name + ": TYPE F needs SIZE 4 or 8");
      }
    } else if (key == "COUNT") {
      need(kType, "COUNT", "TYPE must come");
      once(kCount, "COUNT");
      per_field("COUNT");
      for (std::size_t i = 0; i < nvals; ++i) {
        const auto v = parse_uint(tok[i + 1], kMaxPointBytes);
        if (!v || *v == 0) fail(path, line_no, "COUNT " + quoted(tok[i + 1]) + " is not 1..65536");
        h.fields[i].count = *v;
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const bool w = key == "WIDTH", ht = key == "HEIGHT";
      if (key == "POINTS") {
        need(kType, "POINTS", "FIELDS, SIZE and TYPE must come");
        once(kPoints, "POINTS");
        points_line = line_no;
      } else {
        once(w ? kWidth : kHeight, w ? "WIDTH" : "HEIGHT");
      }
      const auto v = nvals == 1 ? parse_uint(tok[1], 0xffffffffu) : std::nullopt;
      if (!v) fail(path, line_no, std::string(key) + " must be one non-negative integer");
      (w ? h.width : ht ? h.height : h.points) = *v;
    } else if (key == "VIEWPOINT") {
      once(kViewpoint, "VIEWPOINT");
      bool ok = nvals == 7;
      for (std::size_t i = 1; ok && i < tok.size(); ++i) {
        double v = 0;
        ok = parse_real(tok[i], true, &v) && std::isfinite(v);
      }
      if (!ok) fail(path, line_no, "VIEWPOINT must be 7 finite numbers (tx ty tz qw qx qy qz)");
    } else if (key == "DATA") {
      need(kPoints, "DATA", "POINTS must come");
      if (nvals != 1 || (tok[1] != "ascii" && tok[1] != "binary" && tok[1] != "binary_compressed"))
        fail(path, line_no, "DATA must be ascii, binary or binary_compressed");
      h.data = tok[1] == "ascii"    ? PcdData::kAscii
               : tok[1] == "binary" ? PcdData::kBinary
                                    : PcdData::kCompressed;
      if (l.next == std::string_view::npos) fail(path, line_no, "no data after the DATA line");
      h.data_offset = l.next;
      h.data_line = line_no;
      have_data = true;
    } else {
      fail(path, line_no, "unknown header line " + quoted(key));
    }
  }

  check_known_fields(path, fields_line, h.fields);
  for (const PcdField& f : h.fields) h.point_step += f.count * static_cast<std::uint64_t>(f.size);
  if (h.point_step > kMaxPointBytes) fail(path, fields_line, "points of more than 64 KiB");
  if (!seen[kWidth] && seen[kHeight]) fail(path, points_line, "HEIGHT given without WIDTH");
  if (!seen[kWidth]) h.width = h.points;
  if (!seen[kHeight]) h.height = 1;
  if (h.points == 0) fail(path, points_line, "empty cloud (POINTS 0)");
  if (h.width * h.height != h.points)
    fail(path, points_line,
         "WIDTH x HEIGHT = " + std::to_string(h.width) + " x " + std::to_string(h.height) +
             " is not POINTS " + std::to_string(h.points));
  if (h.points > kMaxPoints) fail(path, points_line, "more than 2^28 points");
  const std::uint64_t data_bytes = h.points * h.point_step;
  if (data_bytes > kMaxDataBytes) fail(path, points_line, "cloud data larger than 1 GiB");

  const std::uint64_t avail = bytes.size() - h.data_offset;
  switch (h.data) {
    case PcdData::kAscii: {
      std::uint64_t per_point = 0;
      for (const PcdField& f : h.fields) per_point += f.count;
      // Every value takes at least a digit and a separator.
      if (h.points * per_point * 2 > avail + 1)
        fail(path, h.data_line,
             "the data section (" + std::to_string(avail) + " bytes) is too short for " +
                 std::to_string(h.points) + " points");
      check_ascii_data(path, h, bytes, h.data_line + 1);
      break;
    }
    case PcdData::kBinary:
      if (avail < data_bytes)
        fail(path, h.data_line,
             "the binary data has " + std::to_string(avail) + " bytes, the header needs " +
                 std::to_string(data_bytes) + " (POINTS x point size)");
      break;
    case PcdData::kCompressed: {
      for (const PcdField& f : h.fields)
        if (f.name == "_")
          fail(path, fields_line, "padding fields '_' are not supported in binary_compressed");
      if (avail < 8) fail(path, h.data_line, "binary_compressed data without its sizes");
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, bytes.data() + h.data_offset, 4);
      std::memcpy(&uncompressed, bytes.data() + h.data_offset + 4, 4);
      if (compressed == 0 || compressed > avail - 8)
        fail(path, h.data_line,
             "compressed size " + std::to_string(compressed) + " does not fit the " +
                 std::to_string(avail - 8) + " bytes of data in the file");
      if (uncompressed != data_bytes)
        fail(path, h.data_line,
             "uncompressed size " + std::to_string(uncompressed) + " is not POINTS x point size " +
                 std::to_string(data_bytes));
      if (data_bytes > std::uint64_t{compressed} * kLzfMaxRatio + 64)
        fail(path, h.data_line,
             "uncompressed size " + std::to_string(uncompressed) +
                 " is impossible for LZF data of " + std::to_string(compressed) + " bytes");
      break;
    }
  }
  return h;
}

// ---------------------------------------------------------------------------------------------
// PLY

struct PlyProperty {
  std::string name;
  int size = 4;  // bytes of a scalar, or of a list's items
  char kind = 'F';
  bool list = false;
  int count_size = 1;  // bytes of a list's count
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  int line = 0;
};

enum class PlyFormat { kAscii, kLittle, kBig };

// PLY scalar type names (and their old names) as PCL's parser knows them.
bool ply_type(std::string_view t, int& size, char& kind) {
  struct T {
    const char* name;
    const char* old;
    int size;
    char kind;
  };
  static constexpr T kTypes[] = {{"int8", "char", 1, 'I'},     {"uint8", "uchar", 1, 'U'},
                                 {"int16", "short", 2, 'I'},   {"uint16", "ushort", 2, 'U'},
                                 {"int32", "int", 4, 'I'},     {"uint32", "uint", 4, 'U'},
                                 {"float32", "float", 4, 'F'}, {"float64", "double", 8, 'F'}};
  for (const T& x : kTypes)
    if (t == x.name || t == x.old) {
      size = x.size;
      kind = x.kind;
      return true;
    }
  return false;
}

bool valid_scalar_token(std::string_view t, int size, char kind) {
  if (kind == 'F') return parse_real(t, size == 4);
  if (kind == 'U') return parse_int_in(t, 0, (std::int64_t{1} << (8 * size)) - 1);
  const std::int64_t hi = (std::int64_t{1} << (8 * size - 1)) - 1;
  return parse_int_in(t, -hi - 1, hi);
}

std::uint64_t read_uint_le_be(std::string_view bytes, std::size_t at, int size, bool big) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const auto b = static_cast<unsigned char>(bytes[at + (big ? i : size - 1 - i)]);
    v = (v << 8) | b;
  }
  return v;
}

bool is_colour(std::string_view n) {
  return n == "red" || n == "green" || n == "blue" || n == "diffuse_red" || n == "diffuse_green" ||
         n == "diffuse_blue";
}

// PCL's PLYReader packs uchar red green blue [alpha] into one rgb field by position and asserts
// when alpha comes without them; only accept the layout it handles.
void check_vertex_properties(const std::string& path, const PlyElement& v) {
  bool x = false, y = false, z = false, packed = false;
  for (std::size_t i = 0; i < v.props.size(); ++i) {
    const PlyProperty& p = v.props[i];
    if (p.list) fail(path, v.line, "list property '" + p.name + "' of vertex is not supported");
    if (p.name == "x" || p.name == "y" || p.name == "z") {
      if (p.kind != 'F') fail(path, v.line, "vertex property " + p.name + " must be float");
      (p.name == "x" ? x : p.name == "y" ? y : z) = true;
    }
    if (p.name == "rgb" || p.name == "rgba") {
      if (p.size != 4) fail(path, v.line, "vertex property " + p.name + " must be 4 bytes");
      packed = true;
    }
    if (p.name == "label" && (p.kind == 'F' || p.size > 4))
      fail(path, v.line, "vertex property label must be an integer of at most 4 bytes");
    if (is_colour(p.name)) {
      const std::string prefix = p.name.rfind("diffuse_", 0) == 0 ? "diffuse_" : "";
      const bool starts = p.name == prefix + "red";
      if (!starts || i + 2 >= v.props.size() || v.props[i + 1].name != prefix + "green" ||
          v.props[i + 2].name != prefix + "blue")
        fail(path, v.line, "vertex colours must be the properties red green blue, in this order");
      for (std::size_t k = i; k < i + 3; ++k)
        if (v.props[k].kind != 'U' || v.props[k].size != 1)
          fail(path, v.line, "vertex colour " + v.props[k].name + " must be uchar");
      if (packed) fail(path, v.line, "vertex has both rgb and red green blue");
      packed = true;
      i += 2;
      if (i + 1 < v.props.size() && v.props[i + 1].name == "alpha") ++i;  // uchar or not: fine
      continue;
    }
    if (p.name == "alpha" && p.kind == 'U' && p.size == 1)
      fail(path, v.line, "vertex alpha must follow red green blue");
  }
  if (!x || !y || !z) fail(path, v.line, "the vertices have no x y z properties");
}

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
  int data_line = 0;
};

void check_ply_ascii(const std::string& path, const PlyHeader& h, std::string_view bytes) {
  std::size_t pos = h.data_offset;
  int line_no = h.data_line;
  for (const PlyElement& e : h.elements) {
    for (std::uint64_t n = 0; n < e.count; ++n) {
      ++line_no;
      if (pos == std::string_view::npos || pos >= bytes.size())
        fail(path, line_no,
             "the data ends inside element " + e.name + " (" + std::to_string(n) + " of " +
                 std::to_string(e.count) + ")");
      const Line l = line_at(bytes, pos);
      pos = l.next;
      if (has_control_char(l.text)) fail(path, line_no, "control character in the data");
      const auto tok = tokens_of(l.text);
      std::size_t t = 0;
      for (const PlyProperty& p : e.props) {
        auto bad = [&]() {
          fail(path, line_no,
               "element " + e.name + " " + std::to_string(n) + ": bad or missing value of " +
                   p.name);
        };
        if (p.list) {
          if (t >= tok.size()) bad();
          const auto c = parse_uint(tok[t], (std::uint64_t{1} << (8 * p.count_size)) - 1);
          if (!c || *c > tok.size()) bad();
          ++t;
          for (std::uint64_t k = 0; k < *c; ++k, ++t)
            if (t >= tok.size() || !valid_scalar_token(tok[t], p.size, p.kind)) bad();
        } else {
          if (t >= tok.size() || !valid_scalar_token(tok[t], p.size, p.kind)) bad();
          ++t;
        }
      }
      if (t != tok.size())
        fail(path, line_no,
             "element " + e.name + " " + std::to_string(n) + ": " + std::to_string(tok.size() - t) +
                 " values too many");
    }
  }
  if (pos != std::string_view::npos)
    for (std::size_t i = pos; i < bytes.size(); ++i)
      if (!std::isspace(static_cast<unsigned char>(bytes[i])))
        fail(path, line_no + 1, "data after the last element");
}

void check_ply_binary(const std::string& path, const PlyHeader& h, std::string_view bytes) {
  const bool big = h.format == PlyFormat::kBig;
  std::uint64_t pos = h.data_offset;
  const std::uint64_t end = bytes.size();
  for (const PlyElement& e : h.elements) {
    bool fixed = true;
    std::uint64_t fixed_size = 0;
    for (const PlyProperty& p : e.props) {
      fixed = fixed && !p.list;
      fixed_size += static_cast<std::uint64_t>(p.list ? p.count_size : p.size);
    }
    if (fixed) {
      if (e.count > (end - pos) / fixed_size)
        fail(path, e.line,
             "the binary data is too short for " + std::to_string(e.count) + " " + e.name +
                 " elements");
      pos += e.count * fixed_size;
      continue;
    }
    // Lists: every instance has at least its counts, so the walk is bounded by the file size.
    if (e.count > (end - pos) / fixed_size)
      fail(path, e.line, "the binary data is too short for the " + e.name + " elements");
    for (std::uint64_t n = 0; n < e.count; ++n) {
      for (const PlyProperty& p : e.props) {
        if (!p.list) {
          if (end - pos < static_cast<std::uint64_t>(p.size))
            fail(path, e.line, "the binary data ends inside element " + e.name);
          pos += static_cast<std::uint64_t>(p.size);
          continue;
        }
        if (end - pos < static_cast<std::uint64_t>(p.count_size))
          fail(path, e.line, "the binary data ends inside element " + e.name);
        const std::uint64_t c =
            read_uint_le_be(bytes, static_cast<std::size_t>(pos), p.count_size, big);
        pos += static_cast<std::uint64_t>(p.count_size);
        if (c > (end - pos) / static_cast<std::uint64_t>(p.size))
          fail(path, e.line, "the binary data ends inside list " + p.name + " of " + e.name);
        pos += c * static_cast<std::uint64_t>(p.size);
      }
    }
  }
  if (pos != end)
    fail(path, h.data_line, std::to_string(end - pos) + " bytes after the last element");
}

PlyHeader validate_ply(const std::string& path, std::string_view bytes) {
  PlyHeader h;
  if (bytes.empty()) fail(path, 1, "empty file");
  if (!(bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n"))
    fail(path, 1, "not a PLY file (the first line must be 'ply')");
  std::size_t pos = bytes[3] == '\n' ? 4 : 5;
  int line_no = 1;
  bool have_format = false, end = false;
  std::uint64_t width = 0, height = 0;  // as PCL sets them: obj_info num_cols/num_rows, vertex
  while (!end) {
    ++line_no;
    if (pos == std::string_view::npos || pos >= bytes.size())
      fail(path, line_no, "the header has no end_header line");
    if (pos > kMaxHeaderBytes) fail(path, line_no, "the header is longer than 1 MiB");
    const Line l = line_at(bytes, pos);
    pos = l.next;
    if (has_control_char(l.text)) fail(path, line_no, "control character in the header");
    const auto tok = tokens_of(l.text);
    if (tok.empty()) continue;  // PCL ignores blank lines
    const std::string_view key = tok[0];
    if (key == "comment") continue;
    if (key == "obj_info") {
      // PCL asserts that its own split of the line starts with obj_info.
      if (l.text.front() != 'o') fail(path, line_no, "obj_info must start the line");
      if (tok.size() >= 3 && (tok[1] == "num_cols" || tok[1] == "num_rows")) {
        const auto v = parse_uint(tok[2], 0x7fffffff);
        if (!v || tok.size() != 3)
          fail(path, line_no, "obj_info " + std::string(tok[1]) + " must be a plain integer");
        (tok[1] == "num_cols" ? width : height) = *v;
      }
      continue;
    }
    if (key == "format") {
      if (have_format) fail(path, line_no, "format given twice");
      if (tok.size() != 3 || tok[2] != "1.0")
        fail(path, line_no,
             "format must be 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (tok[1] == "ascii")
        h.format = PlyFormat::kAscii;
      else if (tok[1] == "binary_little_endian")
        h.format = PlyFormat::kLittle;
      else if (tok[1] == "binary_big_endian")
        h.format = PlyFormat::kBig;
      else
        fail(path, line_no, "unknown PLY format " + quoted(tok[1]));
      have_format = true;
    } else if (key == "element") {
      const auto c = tok.size() == 3 ? parse_uint(tok[2], 0x7fffffff) : std::nullopt;
      if (!c) fail(path, line_no, "element must be 'element NAME COUNT'");
      for (const PlyElement& e : h.elements)
        if (e.name == tok[1])
          fail(path, line_no, "element " + std::string(tok[1]) + " given twice");
      if (tok[1] == "range_grid")
        fail(path, line_no, "range_grid (organised PLY) is not supported");
      if (h.elements.size() >= 64) fail(path, line_no, "more than 64 elements");
      h.elements.push_back({std::string(tok[1]), *c, {}, line_no});
      if (tok[1] == "vertex" && (width == 0 || height == 0)) {
        width = *c;
        height = 1;
      }
    } else if (key == "property") {
      if (h.elements.empty()) fail(path, line_no, "property before any element");
      PlyElement& e = h.elements.back();
      PlyProperty p;
      if (tok.size() == 3) {
        if (!ply_type(tok[1], p.size, p.kind))
          fail(path, line_no, "unknown property type " + quoted(tok[1]));
        p.name = std::string(tok[2]);
      } else if (tok.size() == 5 && tok[1] == "list") {
        int cs = 0;
        char ck = 0;
        if (!ply_type(tok[2], cs, ck) || ck != 'U' || cs > 4)
          fail(path, line_no, "a list count must be uchar, ushort or uint");
        if (!ply_type(tok[3], p.size, p.kind))
          fail(path, line_no, "unknown property type " + quoted(tok[3]));
        p.list = true;
        p.count_size = cs;
        p.name = std::string(tok[4]);
      } else {
        fail(path, line_no, "property must be 'property TYPE NAME' or 'property list T T NAME'");
      }
      for (const PlyProperty& q : e.props)
        if (q.name == p.name) fail(path, line_no, "property " + p.name + " given twice");
      if (e.props.size() >= kMaxFields) fail(path, line_no, "more than 256 properties");
      e.props.push_back(p);
    } else if (key == "end_header") {
      if (tok.size() != 1) fail(path, line_no, "end_header takes no value");
      if (l.next == std::string_view::npos) fail(path, line_no, "no data after end_header");
      h.data_offset = l.next;
      h.data_line = line_no;
      end = true;
    } else {
      fail(path, line_no, "unknown PLY header line " + quoted(key));
    }
  }
  if (!have_format) fail(path, line_no, "the header has no format line");
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements) {
    if (e.props.empty()) fail(path, e.line, "element " + e.name + " has no property");
    if (e.name == "vertex") vertex = &e;
  }
  if (!vertex) fail(path, line_no, "the file has no vertex element");
  if (vertex->count == 0) fail(path, vertex->line, "empty cloud (element vertex 0)");
  check_vertex_properties(path, *vertex);
  // PCL sizes its buffer by the obj_info shape but fills it by the vertex count.
  if (width * height != vertex->count)
    fail(path, vertex->line,
         "obj_info num_cols x num_rows = " + std::to_string(width) + " x " +
             std::to_string(height) + " is not the vertex count " + std::to_string(vertex->count));
  std::uint64_t vertex_bytes = 0;
  for (const PlyProperty& p : vertex->props) vertex_bytes += static_cast<std::uint64_t>(p.size);
  if (vertex->count > kMaxPoints || vertex->count * vertex_bytes > kMaxDataBytes)
    fail(path, vertex->line, "more vertices than pileplan reads (2^28 or 1 GiB)");
  if (h.format == PlyFormat::kAscii)
    check_ply_ascii(path, h, bytes);
  else
    check_ply_binary(path, h, bytes);
  return h;
}

// ---------------------------------------------------------------------------------------------
// PCLPointCloud2 to PointCloud

// Silences PCL's console while it reads: errors are ours to report.
class QuietPcl {
 public:
  QuietPcl() : saved_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~QuietPcl() { pcl::console::setVerbosityLevel(saved_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& c, const char* name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

PointCloud convert(const std::string& path, const pcl::PCLPointCloud2& c) {
  const std::uint64_t n = std::uint64_t{c.width} * c.height;
  if (n == 0) fail(path, 0, "empty cloud");
  if (c.point_step == 0 || c.data.size() != n * c.point_step)
    fail(path, 0,
         "the cloud's shape " + std::to_string(c.width) + " x " + std::to_string(c.height) +
             " does not match its data (PLY camera viewport?)");
  if (c.is_bigendian) fail(path, 0, "big-endian cloud data");
  auto usable = [&](const pcl::PCLPointField* f, std::size_t size) {
    return f && f->count == 1 && std::uint64_t{f->offset} + size <= c.point_step;
  };
  const pcl::PCLPointField* axes[3] = {find_field(c, "x"), find_field(c, "y"), find_field(c, "z")};
  for (const auto* f : axes) {
    if (!f) fail(path, 0, "the cloud has no x y z fields");
    const bool ok = (f->datatype == pcl::PCLPointField::FLOAT32 && usable(f, 4)) ||
                    (f->datatype == pcl::PCLPointField::FLOAT64 && usable(f, 8));
    if (!ok) fail(path, 0, "field " + f->name + " must be a 4- or 8-byte float");
  }
  const pcl::PCLPointField* rgb = find_field(c, "rgba");
  if (!rgb) rgb = find_field(c, "rgb");
  if (rgb && !usable(rgb, 4)) fail(path, 0, "field " + rgb->name + " must be 4 bytes");
  const pcl::PCLPointField* label = find_field(c, "label");
  std::size_t label_size = 0;
  bool label_signed = false;
  if (label) {
    switch (label->datatype) {
      case pcl::PCLPointField::UINT8:
        label_size = 1;
        break;
      case pcl::PCLPointField::UINT16:
        label_size = 2;
        break;
      case pcl::PCLPointField::UINT32:
        label_size = 4;
        break;
      case pcl::PCLPointField::INT8:
        label_size = 1;
        label_signed = true;
        break;
      case pcl::PCLPointField::INT16:
        label_size = 2;
        label_signed = true;
        break;
      case pcl::PCLPointField::INT32:
        label_size = 4;
        label_signed = true;
        break;
      default:
        break;
    }
    if (label_size == 0 || !usable(label, label_size))
      fail(path, 0, "field label must be an integer of at most 4 bytes");
  }

  const bool organised = c.height > 1;
  PointCloud out;
  out.points.reserve(static_cast<std::size_t>(n));
  const std::uint8_t* base = c.data.data();
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* p = base + i * c.point_step;
    Eigen::Vector3f v;
    for (int a = 0; a < 3; ++a) {
      if (axes[a]->datatype == pcl::PCLPointField::FLOAT32) {
        float f = 0;
        std::memcpy(&f, p + axes[a]->offset, 4);
        v[a] = f;
      } else {
        double d = 0;
        std::memcpy(&d, p + axes[a]->offset, 8);
        // Doubles beyond float range become infinite, i.e. invalid points.
        v[a] = std::abs(d) <= std::numeric_limits<float>::max()
                   ? static_cast<float>(d)
                   : (std::isnan(d) ? std::numeric_limits<float>::quiet_NaN()
                                    : std::numeric_limits<float>::infinity());
      }
    }
    const bool finite = v.allFinite();
    if (!finite && !organised) continue;
    if (!finite) v.setConstant(std::numeric_limits<float>::quiet_NaN());
    out.points.push_back(v);
    if (rgb) {
      std::uint32_t packed = 0;
      std::memcpy(&packed, p + rgb->offset, 4);
      out.colours.push_back({static_cast<std::uint8_t>((packed >> 16) & 0xff),
                             static_cast<std::uint8_t>((packed >> 8) & 0xff),
                             static_cast<std::uint8_t>(packed & 0xff)});
    }
    if (label) {
      std::uint32_t raw = 0;
      std::memcpy(&raw, p + label->offset, label_size);  // little-endian
      if (label_signed && label_size < 4 && (raw >> (8 * label_size - 1)) & 1u)
        raw |= ~((std::uint32_t{1} << (8 * label_size)) - 1);  // sign-extend: -1 -> 0xFFFFFFFF
      out.labels.push_back(raw);
    }
  }
  if (out.finite_count() == 0) fail(path, 0, "the cloud has no finite point");
  if (organised) {
    out.width = static_cast<int>(c.width);
    out.height = static_cast<int>(c.height);
  } else {
    out.width = static_cast<int>(out.points.size());
    out.height = 1;
  }
  return out;
}

// PCL's cloud for a validated PCD header, data sized but not filled.
pcl::PCLPointCloud2 pcd_shell(const PcdHeader& h) {
  pcl::PCLPointCloud2 c;
  std::uint32_t offset = 0;
  for (const PcdField& f : h.fields) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.offset = offset;
    pf.datatype = static_cast<std::uint8_t>(pcl::getFieldType(f.size, f.type));
    pf.count = static_cast<std::uint32_t>(f.count);
    offset += static_cast<std::uint32_t>(f.count) * static_cast<std::uint32_t>(f.size);
    c.fields.push_back(pf);
  }
  c.point_step = offset;
  c.width = static_cast<std::uint32_t>(h.width);
  c.height = static_cast<std::uint32_t>(h.height);
  c.row_step = c.point_step * c.width;
  c.is_bigendian = false;
  c.data.resize(static_cast<std::size_t>(h.points * h.point_step));
  return c;
}

bool ends_with_ci(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
  return true;
}

}  // namespace

PointCloud load_point_cloud(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  // The extension decides; other names by content.
  const bool ply =
      ends_with_ci(path, ".ply") || (!ends_with_ci(path, ".pcd") && bytes.substr(0, 3) == "ply");
  int data_line = 0;
  pcl::PCLPointCloud2 cloud;
  int rc = -1;
  try {
    const QuietPcl quiet;
    if (ply) {
      data_line = validate_ply(path, bytes).data_line;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0;
      pcl::PLYReader reader;
      rc = reader.read(path, cloud, origin, orientation, version);
    } else {
      // PCL decodes the body from our header, not its own: its header parser goes on reading
      // "header" lines after DATA, so binary data that happens to begin with "\nSIZE" or
      // "POINTS" (as a valid file's floats may) would be taken for header lines.
      const PcdHeader h = validate_pcd(path, bytes);
      data_line = h.data_line;
      cloud = pcd_shell(h);
      pcl::PCDReader reader;
      if (h.data == PcdData::kAscii) {
        std::istringstream body(std::string(bytes.substr(h.data_offset)));
        rc = reader.readBodyASCII(body, cloud, pcl::PCDReader::PCD_V7);
      } else {
        rc = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(bytes.data()), cloud,
                                   pcl::PCDReader::PCD_V7, h.data == PcdData::kCompressed,
                                   static_cast<unsigned int>(h.data_offset));
      }
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, data_line, std::string("PCL could not read the file: ") + e.what());
  } catch (...) {
    fail(path, data_line, "PCL could not read the file");
  }
  if (rc < 0)
    fail(path, data_line,
         std::string("PCL's ") + (ply ? "PLY" : "PCD") + " reader rejected the data");
  return convert(path, cloud);
}

void save_point_cloud(const PointCloud& cloud, const std::string& path) {
  const SourceLocation where{path, 0, 0, ""};
  const std::size_t n = cloud.points.size();
  if (n == 0) throw Error(where, "cannot save an empty cloud");
  if (cloud.width <= 0 || cloud.height <= 0 ||
      static_cast<std::size_t>(cloud.width) * static_cast<std::size_t>(cloud.height) != n)
    throw Error(where, "cloud size does not match width x height");
  if ((cloud.has_colours() && cloud.colours.size() != n) ||
      (cloud.has_labels() && cloud.labels.size() != n))
    throw Error(where, "colours or labels do not match the points");

  pcl::PCLPointCloud2 c;
  c.width = static_cast<std::uint32_t>(cloud.width);
  c.height = static_cast<std::uint32_t>(cloud.height);
  c.is_bigendian = false;
  c.is_dense = cloud.finite_count() == n;
  auto add = [&](const char* name, std::uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = c.point_step;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
    c.point_step += 4;
  };
  add("x", pcl::PCLPointField::FLOAT32);
  add("y", pcl::PCLPointField::FLOAT32);
  add("z", pcl::PCLPointField::FLOAT32);
  // rgb as a packed unsigned integer (TYPE U), which PCL's typed clouds also accept.
  if (cloud.has_colours()) add("rgb", pcl::PCLPointField::UINT32);
  if (cloud.has_labels()) add("label", pcl::PCLPointField::UINT32);
  c.row_step = c.point_step * c.width;
  c.data.resize(static_cast<std::size_t>(c.point_step) * n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = c.data.data() + i * c.point_step;
    std::memcpy(p, cloud.points[i].data(), 12);
    std::size_t off = 12;
    if (cloud.has_colours()) {
      const auto& col = cloud.colours[i];
      const std::uint32_t packed =
          (std::uint32_t{col[0]} << 16) | (std::uint32_t{col[1]} << 8) | std::uint32_t{col[2]};
      std::memcpy(p + off, &packed, 4);
      off += 4;
    }
    if (cloud.has_labels()) std::memcpy(p + off, &cloud.labels[i], 4);
  }

  // Write beside the target and rename, so that readers never see a half-written file.
  const std::string tmp = path + ".tmp";
  int rc = -1;
  try {
    const QuietPcl quiet;
    pcl::PCDWriter writer;
    rc = writer.writeBinary(tmp, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity());
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw Error(where, std::string("cannot write file: ") + e.what());
  }
  if (rc < 0) {
    std::remove(tmp.c_str());
    throw Error(where, "cannot write file");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(where, "cannot rename the temporary file into place");
  }
}

}  // namespace pileplan::grounding
