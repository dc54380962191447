// Tests prep/resample.h: the time-base analysis (nominal step, jitter, dropouts, gaps, clock
// glitches) and the resampling of irregular samples onto a uniform grid.
#include "prep/resample.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace jcsweep::prep {
namespace {

std::vector<double> UniformTimes(double step, int n, double t0 = 0.0) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = t0 + step * i;
  return t;
}

TEST(ResampleTest, AUniformGridIsUniformWithItsStep) {
  const std::vector<double> t = UniformTimes(0.01, 200, 3.0);
  const TimeBase base = AnalyseTimeBase(t, TimeBaseOptions{});
  EXPECT_NEAR(base.step_s, 0.01, 1e-15);
  EXPECT_TRUE(base.uniform);
  EXPECT_LT(base.max_jitter_s, 1e-6 * 0.01);
  EXPECT_EQ(base.dropouts, 0u);
  EXPECT_TRUE(base.gaps.empty());
  EXPECT_EQ(base.short_step, 0u);
}

// Steps alternating 0.01 +- 0.002 (with an odd count of the longer one): the median step is
// the longer, 0.012, and the largest departure from it is 0.004.
TEST(ResampleTest, JitterIsMeasuredAgainstTheMedianStep) {
  std::vector<double> t = {0.0};
  for (int i = 0; i < 101; ++i) t.push_back(t.back() + (i % 2 == 0 ? 0.012 : 0.008));
  const TimeBase base = AnalyseTimeBase(t, TimeBaseOptions{});
  EXPECT_NEAR(base.step_s, 0.012, 1e-15);
  EXPECT_NEAR(base.max_jitter_s, 0.004, 1e-15);
  EXPECT_FALSE(base.uniform);
  EXPECT_TRUE(base.gaps.empty());
}

// With a 0.01 s step and max_gap_s = 0.05: a skipped sample (0.02 s) is a dropout, a 0.1 s
// hole a gap (at the index of the step's first sample), a 0.004 s step a clock glitch
// (under half a step; reported as the index of the step's second sample).
TEST(ResampleTest, DropoutsGapsAndShortStepsAreTold) {
  std::vector<double> steps(60, 0.01);
  steps[10] = 0.02;
  steps[30] = 0.1;
  steps[45] = 0.004;
  std::vector<double> t = {0.0};
  for (double step : steps) t.push_back(t.back() + step);
  const TimeBase base = AnalyseTimeBase(t, TimeBaseOptions{});
  EXPECT_NEAR(base.step_s, 0.01, 1e-15);
  EXPECT_EQ(base.dropouts, 1u);
  EXPECT_EQ(base.gaps, (std::vector<std::size_t>{30}));
  EXPECT_EQ(base.short_step, 46u);
  EXPECT_NEAR(base.max_jitter_s, 0.01, 1e-15);  // the dropout's step, gaps left out

  // A gap needs more than 1.5 nominal steps too: at 0.1 s a 0.14 s step is none.
  std::vector<double> slow = UniformTimes(0.1, 20);
  for (std::size_t i = 10; i < slow.size(); ++i) slow[i] += 0.04;
  EXPECT_TRUE(AnalyseTimeBase(slow, TimeBaseOptions{}).gaps.empty());
  EXPECT_THROW(AnalyseTimeBase(std::vector<double>{1.0}, TimeBaseOptions{}), std::invalid_argument);
}

// 0.3 / 0.1 is 2.9999999999999996 in doubles: the grid still reaches t.back().
TEST(ResampleTest, TheUniformGridCoversTheSpanDespiteRounding) {
  EXPECT_EQ(UniformGridSize(std::vector<double>{0.0, 0.13, 0.3}, 0.1), 4u);
  EXPECT_EQ(UniformGridSize(std::vector<double>{2.0, 2.5, 3.0}, 0.01), 101u);
  EXPECT_EQ(UniformGridSize(std::vector<double>{0.0, 0.35}, 0.1), 4u);  // 0.3 <= 0.35 < 0.4
}

// Jittered instants: t_i = i h + 0.3 h sin(1.7 i).
std::vector<double> JitteredTimes(double h, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = i * h + 0.3 * h * std::sin(1.7 * i);
  return t;
}

// The not-a-knot spline is exact for cubics, so resampling one is exact to rounding.
TEST(ResampleTest, ACubicIsResampledExactly) {
  const auto cubic = [](double x) { return 0.5 - 2.0 * x + 3.0 * x * x - 1.5 * x * x * x; };
  const std::vector<double> t = JitteredTimes(0.01, 120);
  std::vector<double> y;
  for (double ti : t) y.push_back(cubic(ti));
  const double step = 0.01;
  const std::size_t n = UniformGridSize(t, step);
  const std::vector<double> out = ResampleUniform(t, y, step, n);
  ASSERT_EQ(out.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_NEAR(out[k], cubic(t.front() + k * step), 1e-12) << "k = " << k;
  }
}

// A smooth signal: the error is O(h^4), so halving the sample step divides the largest error by
// about 16 (at least 10 here), and at h = 5 ms it is under 1e-7 of the amplitude.
TEST(ResampleTest, SmoothSignalsConvergeAtFourthOrder) {
  const double w = 2.0 * std::numbers::pi * 1.5;
  const auto max_error = [&](double h) {
    const std::vector<double> t = JitteredTimes(h, static_cast<int>(1.0 / h));
    std::vector<double> y;
    for (double ti : t) y.push_back(std::sin(w * ti));
    const std::size_t n = UniformGridSize(t, h);
    const std::vector<double> out = ResampleUniform(t, y, h, n);
    double worst = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      worst = std::max(worst, std::abs(out[k] - std::sin(w * (t.front() + k * h))));
    }
    return worst;
  };
  const double coarse = max_error(0.01);
  const double fine = max_error(0.005);
  EXPECT_GT(coarse / fine, 10.0) << coarse << " " << fine;
  EXPECT_LT(fine, 1e-7);
}

}  // namespace
}  // namespace jcsweep::prep
