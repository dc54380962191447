#include "estimate/post_filter.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "estimate/post_filter_internal.h"
#include "exact_frames.h"

namespace jcsweep::estimate {
namespace {

TEST(PostFilterTest, MovingAverageKeepsLinesAndShrinksSymmetrically) {
  Series3 ramp(101);
  for (int i = 0; i < 101; ++i) ramp[i] = Vec3(2.0 * i - 7.0, 0.5, -3.0 * i);
  const Series3 out = CentredMovingAverage(ramp, 21);
  for (int i = 0; i < 101; ++i) {
    EXPECT_NEAR((out[i] - ramp[i]).norm(), 0.0, 1e-12) << i;  // exact on lines, ends too
  }
  Series3 step(11, Vec3::Zero());
  step[1] = Vec3(11.0, 0, 0);
  const Series3 s = CentredMovingAverage(step, 5);
  EXPECT_DOUBLE_EQ(s[0].x(), 0.0);       // half-width 0 at the end
  EXPECT_DOUBLE_EQ(s[1].x(), 11.0 / 3);  // half-width 1
  EXPECT_DOUBLE_EQ(s[2].x(), 11.0 / 5);  // full window
  EXPECT_DOUBLE_EQ(s[4].x(), 0.0);
  EXPECT_THROW(CentredMovingAverage(step, 4), std::invalid_argument);
}

TEST(PostFilterTest, WindowSamplesIsOddAndNearTheRequestedSpan) {
  EXPECT_EQ(WindowSamples(1.5, 100.0), 151);
  EXPECT_EQ(WindowSamples(1.0, 100.0), 101);
  EXPECT_EQ(WindowSamples(0.0, 100.0), 1);
  EXPECT_EQ(WindowSamples(0.05, 100.0), 5);
}

TEST(PostFilterTest, SwingPeriodMatchesTheEllipticIntegral) {
  // T = 4 sqrt(L/g) K(sin 45 deg) for the release at 90 deg; K by the AGM.
  double a = 1.0, b = std::sqrt(0.5);
  for (int i = 0; i < 30; ++i) {
    const double next = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = next;
  }
  const double period = 4.0 * std::sqrt(0.4 / 9.8065) * std::numbers::pi / (2.0 * a);
  const auto data = testing::MakeExactData("1");
  EXPECT_NEAR(EstimateSwingPeriod(data.recording.t, data.recording.gyr), period, 1e-4);
  // No swing: NaN, and the post-filter falls back to its stated window.
  Series3 still(100, Vec3(0.0, 0.0, 1e-3));
  std::vector<double> t(100);
  for (int i = 0; i < 100; ++i) t[i] = 0.01 * i;
  EXPECT_TRUE(std::isnan(EstimateSwingPeriod(t, still)));
}

}  // namespace
}  // namespace jcsweep::estimate
