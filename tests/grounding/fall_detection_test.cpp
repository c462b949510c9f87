#include "pileplan/grounding/fall_detection.h"

#include <gtest/gtest.h>

#include <random>

#include "pileplan/error.h"

using namespace pileplan;
using namespace pileplan::grounding;

namespace {
// A trace at 100 Hz: Gaussian noise (σ = 0.03 N), a slow drift (0.05 N/s) and, from `step_at`
// on, a step of `step` newtons (an object falling into the hand).
std::vector<ForceSample> trace(double step, double step_at, unsigned seed, double seconds = 10) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.03);
  std::vector<ForceSample> out;
  for (int k = 0; k < seconds * 100; ++k) {
    const double t = k / 100.0;
    out.push_back({t, 2.0 + 0.05 * t + noise(rng) + (t >= step_at ? step : 0)});
  }
  return out;
}
}  // namespace

TEST(FallDetection, FilterOfAStepIsAPeak) {
  std::vector<double> f(300, 0);
  for (std::size_t k = 150; k < f.size(); ++k) f[k] = 1;
  const auto h = median_derivative_filter(f, 11, 101);
  EXPECT_DOUBLE_EQ(h[149], 0);
  EXPECT_DOUBLE_EQ(h[154], 0);  // 5 of the last 11 samples are 1: the short median is still 0
  EXPECT_DOUBLE_EQ(h[155], 1);  // 6 of 11: the short median jumps, the long one has not yet
  EXPECT_DOUBLE_EQ(h[199], 1);  // 50 of the last 101 are 1: the long median is still 0
  EXPECT_DOUBLE_EQ(h[200], 0);  // 51 of 101: both medians are 1
}

TEST(FallDetection, MedianOfAnEvenWindowIsTheMeanOfTheMiddleTwo) {
  const auto h = median_derivative_filter({1, 3}, 1, 2);
  EXPECT_DOUBLE_EQ(h[1], 3 - 2);
}

TEST(FallDetection, DetectsAOneNewtonStepInNoiseAndDrift) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto v = detect_fall(trace(1.0, 4.0, seed));
    ASSERT_TRUE(v.fell) << seed;
    EXPECT_GE(*v.time, 4.0);
    EXPECT_LT(*v.time, 4.1);  // within ten samples
    EXPECT_GT(v.max_filtered, 0.8);
  }
}

TEST(FallDetection, NoiseAndDriftAloneAreNoFall) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto v = detect_fall(trace(0.0, 4.0, seed));
    EXPECT_FALSE(v.fell) << seed;
    EXPECT_LT(v.max_filtered, 0.2);
    EXPECT_FALSE(v.time.has_value());
  }
}

TEST(FallDetection, ThresholdDecides) {
  FallDetectorParams p;
  p.threshold = 1.5;
  EXPECT_FALSE(detect_fall(trace(1.0, 4.0, 1), p).fell);
  p.long_window = 5;  // shorter than the short window
  EXPECT_THROW(detect_fall(trace(1.0, 4.0, 1), p), Error);
}

TEST(ForceTrace, ReadsBothFormatsAndProjectsOnGravity) {
  const auto a = parse_force_trace("time,f\n0,1\n0.1,2\n", "a.csv");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[1].force, 2);
  const auto b = parse_force_trace("# comment\n0, 1, 2, -3\n0.01, 0, 0, -4\n", "b.csv");
  EXPECT_DOUBLE_EQ(b[0].force, 3);  // gravity along -z
  EXPECT_DOUBLE_EQ(b[1].force, 4);
  const auto c = parse_force_trace("0, 1, 2, -3\n", "c.csv", Eigen::Vector3d::UnitX());
  EXPECT_DOUBLE_EQ(c[0].force, 1);
}

TEST(ForceTrace, BadTracesNameFileAndLine) {
  auto msg = [](const std::string& text) {
    try {
      parse_force_trace(text, "ft.csv");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(msg(""), "ft.csv: error: no force samples");
  EXPECT_NE(msg("0,1\n0.1,x\n").find("ft.csv:2: error: expected numbers"), std::string::npos);
  EXPECT_NE(msg("0,1,2\n").find("ft.csv:1: error: expected 2 columns"), std::string::npos);
  EXPECT_NE(msg("0,1\n0,2\n").find("ft.csv:2: error: time must increase"), std::string::npos);
  EXPECT_NE(msg("0,1\n0.1,1,2,3\n").find("ft.csv:2: error: the number of columns changes"),
            std::string::npos);
  EXPECT_NE(msg("0,nan\n").find("ft.csv"), std::string::npos);
}
