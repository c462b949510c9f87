// Small pieces shared by the subcommands: output files and the support-analysis options.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "pileplan/grounding/fall_detection.h"
#include "pileplan/grounding/support_analysis.h"

namespace pileplan::cli {

// Writes `text` to `path` (stdout when empty or "-"). A file is written beside its final name
// and renamed, so a failure never leaves a half-written output behind.
void write_output(const std::string& path, const std::string& text);

// Registers --strategy, --ud/--no-ud, --alpha-max, --margin, --min-support-ratio,
// --polygon-sides on `sub`; the values land in `params` when parsed. `with_strategy` false
// leaves out --strategy and --ud (eval --table runs all of them).
void add_support_options(CLI::App* sub, grounding::SupportParams& params,
                         bool with_strategy = true);

// Registers --short-window, --long-window, --threshold and --gravity (fall detection).
void add_fall_detector_options(CLI::App* sub, grounding::FallDetectorParams& params,
                               std::vector<double>& gravity);
// The --gravity values as a unit vector; throws pileplan::Error for a zero vector.
Eigen::Vector3d gravity_vector(const std::vector<double>& g);

}  // namespace pileplan::cli
