#include "pileplan/grounding/fall_detection.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "json_util.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

void FallDetectorParams::validate() const {
  auto bad = [](const char* f, const char* m) { throw Error(SourceLocation{"", 0, 0, f}, m); };
  if (short_window < 1) bad("short_window", "must be at least 1");
  if (long_window < short_window) bad("long_window", "must be at least the short window");
  if (long_window > 100000) bad("long_window", "must be at most 100000 samples");
  if (!std::isfinite(threshold) || threshold <= 0) bad("threshold", "must be positive");
}

namespace {
double median_of_last(const std::vector<double>& f, std::size_t k, std::size_t n,
                      std::vector<double>& scratch) {
  const std::size_t count = std::min(n, k + 1);
  scratch.assign(f.begin() + static_cast<std::ptrdiff_t>(k + 1 - count),
                 f.begin() + static_cast<std::ptrdiff_t>(k + 1));
  const std::size_t mid = count / 2;
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(mid),
                   scratch.end());
  double m = scratch[mid];
  if (count % 2 == 0) {  // even count: the mean of the two middle values
    m = (m +
         *std::max_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(mid))) /
        2;
  }
  return m;
}
}  // namespace

std::vector<double> median_derivative_filter(const std::vector<double>& force, int short_window,
                                             int long_window) {
  std::vector<double> out(force.size());
  std::vector<double> scratch;
  for (std::size_t k = 0; k < force.size(); ++k)
    out[k] = median_of_last(force, k, static_cast<std::size_t>(short_window), scratch) -
             median_of_last(force, k, static_cast<std::size_t>(long_window), scratch);
  return out;
}

FallVerdict detect_fall(const std::vector<ForceSample>& samples, const FallDetectorParams& params) {
  params.validate();
  std::vector<double> f;
  f.reserve(samples.size());
  for (const auto& s : samples) f.push_back(s.force);
  FallVerdict v;
  v.filtered = median_derivative_filter(f, params.short_window, params.long_window);
  for (std::size_t k = 0; k < v.filtered.size(); ++k) {
    v.max_filtered = k == 0 ? v.filtered[k] : std::max(v.max_filtered, v.filtered[k]);
    if (!v.fell && v.filtered[k] > params.threshold) {
      v.fell = true;
      v.sample = k;
      v.time = samples[k].time;
    }
  }
  return v;
}

namespace {
bool parse_number(const std::string& s, double& out) {
  std::size_t pos = 0;
  try {
    out = std::stod(s, &pos);
  } catch (...) {
    return false;
  }
  while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
  return pos == s.size() && std::isfinite(out);
}
}  // namespace

std::vector<ForceSample> parse_force_trace(const std::string& text, const std::string& source,
                                           const Eigen::Vector3d& gravity) {
  if (!(std::abs(gravity.norm() - 1) < 1e-6))
    throw Error(SourceLocation{"", 0, 0, "gravity"}, "must be a unit vector");
  std::vector<ForceSample> out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    std::vector<double> v(cells.size());
    bool numeric = true;
    for (std::size_t i = 0; i < cells.size(); ++i)
      numeric = numeric && parse_number(cells[i], v[i]);
    if (!numeric) {
      if (out.empty() && columns == 0) {  // a header line
        columns = cells.size();
        continue;
      }
      throw Error(SourceLocation{source, lineno, 0, ""},
                  "expected numbers separated by commas: time, f  or  time, fx, fy, fz");
    }
    if (v.size() != 2 && v.size() != 4)
      throw Error(SourceLocation{source, lineno, 0, ""},
                  "expected 2 columns (time, f) or 4 (time, fx, fy, fz), found " +
                      std::to_string(v.size()));
    if (!out.empty() && v.size() != (columns ? columns : v.size()))
      throw Error(SourceLocation{source, lineno, 0, ""}, "the number of columns changes");
    columns = v.size();
    ForceSample s;
    s.time = v[0];
    s.force = v.size() == 2 ? v[1] : gravity.dot(Eigen::Vector3d(v[1], v[2], v[3]));
    if (!out.empty() && !(s.time > out.back().time))
      throw Error(SourceLocation{source, lineno, 0, ""}, "time must increase from line to line");
    out.push_back(s);
  }
  if (out.empty()) throw Error(SourceLocation{source, 0, 0, ""}, "no force samples");
  return out;
}

std::vector<ForceSample> load_force_trace(const std::string& path, const Eigen::Vector3d& gravity) {
  return parse_force_trace(read_text_file(path), path, gravity);
}

}  // namespace pileplan::grounding
