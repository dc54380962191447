// Tests of plot/ticks.h: tick placement (NiceTicks, LogTicks, AxisTicks)
// and number formatting (FormatTickLabels, FormatShortest,
// FormatLogTickLabels, FormatSignificant).
#include "plot/ticks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace jcsweep::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Checks everything NiceTicks promises for one range.
void ExpectNiceTicks(double lo, double hi, int target) {
  SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) + "], target " +
               std::to_string(target));
  const std::vector<double> ticks = NiceTicks(lo, hi, target);
  ASSERT_GE(ticks.size(), 2u);
  const double step = ticks[1] - ticks[0];
  ASSERT_GT(step, 0.0);

  // Spacing is 1, 2 or 5 x 10^k.
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  const bool nice = std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 ||
                    std::abs(mantissa - 5.0) < 1e-6 || std::abs(mantissa - 10.0) < 1e-6;
  EXPECT_TRUE(nice) << "step " << step;

  // Evenly spaced, inside the range, and no end further than a step away.
  const double tolerance = 1e-9 * step;
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-6 * step);
  }
  EXPECT_GE(ticks.front(), lo - tolerance);
  EXPECT_LE(ticks.back(), hi + tolerance);
  EXPECT_LT(ticks.front() - lo, step);
  EXPECT_LT(hi - ticks.back(), step);

  // Near the requested count.
  EXPECT_GE(static_cast<int>(ticks.size()), std::max(2, target / 2));
  EXPECT_LE(static_cast<int>(ticks.size()), 2 * target);
}

TEST(NiceTicksTest, CoversRangesWithNiceSteps) {
  ExpectNiceTicks(0.0, 1.0, 5);
  ExpectNiceTicks(-0.5, 25.5, 6);
  ExpectNiceTicks(0.0, 1e4, 5);
  ExpectNiceTicks(12345.0, 23456.0, 5);
  ExpectNiceTicks(-3.7, -1.2, 5);
  ExpectNiceTicks(-5000.0, -20.0, 7);
  ExpectNiceTicks(0.0, 1e-6, 5);
  ExpectNiceTicks(3.2e-6, 4.2e-6, 4);
  ExpectNiceTicks(-1e-6, 0.0, 5);
  ExpectNiceTicks(1.0, 1.0 + 1e-6, 5);
  ExpectNiceTicks(0.05, 0.35, 3);
  ExpectNiceTicks(-0.3, 0.3, 7);
}

TEST(NiceTicksTest, DecimalTicksAreExact) {
  // 0.1 + 0.2 would give 0.30000000000000004; the ticks must not.
  EXPECT_EQ(NiceTicks(0.1, 0.3, 3), (std::vector<double>{0.1, 0.2, 0.3}));
  const std::vector<double> ticks = NiceTicks(-0.3, 0.3, 7);
  EXPECT_EQ(ticks, (std::vector<double>{-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3}));
  EXPECT_FALSE(std::signbit(ticks[3]));  // +0, not -0
}

TEST(NiceTicksTest, HandlesDegenerateAndReversedInput) {
  EXPECT_EQ(NiceTicks(2.0, 2.0, 5), std::vector<double>{2.0});
  EXPECT_TRUE(NiceTicks(kNaN, 1.0, 5).empty());
  EXPECT_TRUE(NiceTicks(0.0, kInf, 5).empty());
  EXPECT_EQ(NiceTicks(10.0, 0.0, 5), NiceTicks(0.0, 10.0, 5));
}

TEST(LogTicksTest, PowersOfTenAndOneTwoFive) {
  EXPECT_EQ(LogTicks(1.0, 1000.0, 4), (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
  EXPECT_EQ(LogTicks(1.0, 10.0, 5), (std::vector<double>{1.0, 2.0, 5.0, 10.0}));
  const std::vector<double> wide = LogTicks(1e-3, 1e6, 5);
  ASSERT_GE(wide.size(), 2u);
  EXPECT_LE(wide.size(), 6u);
  for (double tick : wide) {
    const double exponent = std::log10(tick);
    EXPECT_NEAR(exponent, std::round(exponent), 1e-12) << tick;
  }
  EXPECT_TRUE(LogTicks(0.0, 10.0, 5).empty());
  EXPECT_TRUE(LogTicks(-1.0, 10.0, 5).empty());
}

TEST(FormatTickLabelsTest, FewestDigitsThatDistinguish) {
  EXPECT_EQ(FormatTickLabels(NiceTicks(0.1, 0.3, 3)),
            (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(FormatTickLabels({0.1, 0.2, 0.1 + 0.2}),
            (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(FormatTickLabels({0.0, 0.25, 0.5}), (std::vector<std::string>{"0.00", "0.25", "0.50"}));
  EXPECT_EQ(FormatTickLabels({0.0, 5.0, 10.0}), (std::vector<std::string>{"0", "5", "10"}));
  EXPECT_EQ(FormatTickLabels({0.0, 5000.0, 10000.0}),
            (std::vector<std::string>{"0", "5000", "10000"}));
  EXPECT_EQ(FormatTickLabels({-20.0, -10.0, 0.0}), (std::vector<std::string>{"-20", "-10", "0"}));
}

TEST(FormatTickLabelsTest, NeverNegativeZero) {
  EXPECT_EQ(FormatTickLabels({-0.0, 1.0}), (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(FormatTickLabels({-1e-17, 0.1, 0.2}), (std::vector<std::string>{"0.0", "0.1", "0.2"}));
  for (const std::string& label : FormatTickLabels(NiceTicks(-0.3, 0.3, 7))) {
    if (label[0] == '-') {
      EXPECT_NE(label.find_first_of("123456789"), std::string::npos) << label;
    }
  }
}

TEST(FormatTickLabelsTest, ScientificForTinyAndHugeMagnitudes) {
  EXPECT_EQ(FormatTickLabels({0.0, 2e-7, 4e-7}), (std::vector<std::string>{"0", "2e-7", "4e-7"}));
  EXPECT_EQ(FormatTickLabels(NiceTicks(3.2e-6, 4.2e-6, 4)),
            (std::vector<std::string>{"3.2e-6", "3.4e-6", "3.6e-6", "3.8e-6", "4.0e-6", "4.2e-6"}));
  EXPECT_EQ(FormatTickLabels({1e6, 2e6, 3e6}), (std::vector<std::string>{"1e6", "2e6", "3e6"}));
}

TEST(FormatShortestTest, ReadsBackAsTheValueWithNoDigitToSpare) {
  for (double value : {0.01, 0.1, 0.2, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 1000.0, 0.0002,
                       12345.0, 3e-5, 2e6, 1e9, 1.5e-7, -0.05, -300.0}) {
    SCOPED_TRACE(value);
    const std::string label = FormatShortest(value);
    const double back = std::strtod(label.c_str(), nullptr);
    EXPECT_NEAR(back, value, 1e-9 * std::abs(value));
    // One digit fewer would not read back: the last significant digit of
    // the mantissa is not zero.
    const std::string mantissa = label.substr(0, label.find('e'));
    if (mantissa.find('.') != std::string::npos) {
      EXPECT_NE(mantissa.back(), '0') << label;
    }
    EXPECT_EQ(label.find("e+"), std::string::npos) << label;
    EXPECT_EQ(label.find("e0"), std::string::npos) << label;
    EXPECT_EQ(label.find("e-0"), std::string::npos) << label;
  }
  EXPECT_EQ(FormatShortest(0.0), "0");
  EXPECT_EQ(FormatShortest(-0.0), "0");
  // Fixed notation over 1e-4 <= |v| < 1e5, scientific outside.
  EXPECT_EQ(FormatShortest(10.0).find('e'), std::string::npos);
  EXPECT_EQ(FormatShortest(0.0002).find('e'), std::string::npos);
  EXPECT_NE(FormatShortest(3e-5).find('e'), std::string::npos);
  EXPECT_NE(FormatShortest(2e6).find('e'), std::string::npos);
}

TEST(FormatLogTickLabelsTest, IsFormatShortestOfEachTick) {
  const std::vector<double> ticks = LogTicks(0.01, 1000.0, 6);
  const std::vector<std::string> labels = FormatLogTickLabels(ticks);
  ASSERT_EQ(labels.size(), ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) EXPECT_EQ(labels[i], FormatShortest(ticks[i]));
  // Uniform decimals would write 1000 as "1000.00"; each label is as short
  // as its own tick allows.
  EXPECT_EQ(labels.back().find('.'), std::string::npos) << labels.back();
}

// The number of significant digits of a label: its digits from the first
// non-zero one, exponent excluded.
int SignificantDigits(const std::string& label) {
  const std::string mantissa = label.substr(0, label.find('e'));
  int digits = 0;
  bool started = false;
  for (char c : mantissa) {
    if (c < '0' || c > '9') continue;
    started = started || c != '0';
    digits += started;
  }
  return digits;
}

TEST(FormatSignificantTest, HasTheRequestedDigitsAndRoundsToNearest) {
  for (int digits = 1; digits <= 6; ++digits) {
    for (double value :
         {12.345, 0.45678, 9.996, 123456.0, 3.5e-5, 7.25e8, -0.0123, 99999.9, 1.0, 0.001}) {
      SCOPED_TRACE(std::to_string(value) + " at " + std::to_string(digits));
      const std::string label = FormatSignificant(value, digits);
      const double back = std::strtod(label.c_str(), nullptr);
      // The label's own decade (one up when rounding carried into a new
      // digit, 9.996 -> "10.0").
      const int decade = static_cast<int>(std::floor(std::log10(std::abs(back))));
      const bool scientific = label.find('e') != std::string::npos;
      EXPECT_EQ(scientific, std::abs(value) >= 1e6 || std::abs(value) < 1e-4) << label;
      // Fixed notation keeps the digits before the point.
      const int expected_digits = scientific ? digits : std::max(digits, decade + 1);
      EXPECT_EQ(SignificantDigits(label), expected_digits) << label;
      // Rounded to nearest: within half a unit of the last digit.
      const int last_digit = scientific ? decade - digits + 1 : std::min(0, decade - digits + 1);
      EXPECT_LE(std::abs(back - value), 0.5 * std::pow(10.0, last_digit) * (1 + 1e-9)) << label;
    }
  }
  EXPECT_EQ(FormatSignificant(12.345, 3), "12.3");
  EXPECT_EQ(FormatSignificant(0.456, 3), "0.456");
  EXPECT_EQ(FormatSignificant(9.996, 3), "10.0");
  EXPECT_EQ(FormatSignificant(123456.0, 3), "123456");
  EXPECT_EQ(FormatSignificant(1.2e6, 3), "1.20e6");
  EXPECT_EQ(FormatSignificant(0.0, 3), "0");
  EXPECT_EQ(FormatSignificant(-0.0004, 1), "-0.0004");
}

TEST(AxisTicksTest, PairsTicksWithTheirLabels) {
  const Ticks linear = AxisTicks(-0.3, 0.3, 7, false);
  EXPECT_EQ(linear.values, NiceTicks(-0.3, 0.3, 7));
  EXPECT_EQ(linear.labels, FormatTickLabels(linear.values));
  const Ticks log = AxisTicks(1.0, 1000.0, 4, true);
  EXPECT_EQ(log.values, LogTicks(1.0, 1000.0, 4));
  EXPECT_EQ(log.labels, (std::vector<std::string>{"1", "10", "100", "1000"}));
  EXPECT_TRUE(AxisTicks(kNaN, 1.0, 5, false).values.empty());
  EXPECT_TRUE(AxisTicks(0.0, kInf, 5, true).labels.empty());
}

TEST(TicksHeaderExampleTest, RunsAsWritten) {
  std::vector<double> ticks = NiceTicks(-0.3, 0.3, 7);
  std::vector<std::string> labels = FormatTickLabels(ticks);
  Ticks log_axis = AxisTicks(1.0, 1000.0, 4, /*log=*/true);
  std::string cell = FormatSignificant(12.345, 3);
  EXPECT_EQ(ticks.front(), -0.3);
  EXPECT_EQ(ticks.back(), 0.3);
  EXPECT_EQ(labels.front(), "-0.3");
  EXPECT_EQ(labels[3], "0.0");
  EXPECT_EQ(log_axis.values, (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
  EXPECT_EQ(cell, "12.3");
}

}  // namespace
}  // namespace jcsweep::plot
