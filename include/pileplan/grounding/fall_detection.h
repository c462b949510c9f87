// Force/torque fall detection (paper Sec. IV-B, eq. 4-5): a median derivative filter over the
// force along gravity measured in the securing hand's wrist.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pileplan::grounding {

struct FallDetectorParams {
  int short_window = 11;   // v
  int long_window = 101;   // w, w >> v
  double threshold = 0.2;  // F_max, in the sensor's unit (N by default)

  void validate() const;  // throws pileplan::Error naming the parameter
};

struct ForceSample {
  double time = 0;   // [s]
  double force = 0;  // along gravity [N]: positive when something presses down on the hand
};

struct FallVerdict {
  bool fell = false;
  std::optional<std::size_t> sample;  // first sample with f̂ > F_max
  std::optional<double> time;
  double max_filtered = 0;       // max f̂ over the trace
  std::vector<double> filtered;  // f̂(k) for every sample
};

// f̂(k) = median(F_v(k)) − median(F_w(k)) where F_n(k) are the last n samples. Until n samples
// exist, the window holds all samples so far, so a fall soon after the start is still seen.
std::vector<double> median_derivative_filter(const std::vector<double>& force, int short_window,
                                             int long_window);

FallVerdict detect_fall(const std::vector<ForceSample>& samples,
                        const FallDetectorParams& params = {});

// Reads a force trace: CSV lines "time, f" (force along gravity) or "time, fx, fy, fz", whose
// force vector is projected on `gravity` (a unit vector in the sensor's frame, default −z).
// An optional first header line and lines starting with '#' are skipped. Times must increase.
// Throws pileplan::Error with file and line for anything else.
std::vector<ForceSample> parse_force_trace(
    const std::string& text, const std::string& source,
    const Eigen::Vector3d& gravity = -Eigen::Vector3d::UnitZ());
std::vector<ForceSample> load_force_trace(
    const std::string& path, const Eigen::Vector3d& gravity = -Eigen::Vector3d::UnitZ());

}  // namespace pileplan::grounding
