// Tests of plot/range.h: extents, automatic and explicit axis ranges.
#include "plot/range.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace jcsweep::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ExtentTest, KeepsTheFiniteMinimumAndMaximum) {
  Extent extent;
  EXPECT_FALSE(extent.any());
  for (double v : {kNaN, kInf, -kInf}) extent.Add(v);
  EXPECT_FALSE(extent.any());
  for (double v : {3.0, -2.5, kNaN, 7.25, 0.0}) extent.Add(v);
  EXPECT_TRUE(extent.any());
  EXPECT_EQ(extent.lo(), -2.5);
  EXPECT_EQ(extent.hi(), 7.25);
}

TEST(WidenDegenerateTest, KeepsRangesWithWidthAndWidensThoseWithout) {
  const Range kept = WidenDegenerate(-1.0, 3.0, false);
  EXPECT_EQ(kept.lo, -1.0);
  EXPECT_EQ(kept.hi, 3.0);
  // A constant is widened by 10 % of itself on each side, around zero by 1.
  const Range thousand = WidenDegenerate(1000.0, 1000.0, false);
  EXPECT_DOUBLE_EQ(thousand.lo, 900.0);
  EXPECT_DOUBLE_EQ(thousand.hi, 1100.0);
  const Range negative = WidenDegenerate(-50.0, -50.0, false);
  EXPECT_DOUBLE_EQ(negative.lo, -55.0);
  EXPECT_DOUBLE_EQ(negative.hi, -45.0);
  const Range zero = WidenDegenerate(0.0, 0.0, false);
  EXPECT_EQ(zero.lo, -1.0);
  EXPECT_EQ(zero.hi, 1.0);
  // Half a decade either way in log units.
  const Range decades = WidenDegenerate(2.0, 2.0, true);
  EXPECT_DOUBLE_EQ(decades.lo, 1.5);
  EXPECT_DOUBLE_EQ(decades.hi, 2.5);
  // Widths within rounding of the values count as none.
  const Range rounding = WidenDegenerate(1.0, 1.0 + 1e-15, false);
  EXPECT_NEAR(rounding.hi - rounding.lo, 0.2, 1e-12);
}

TEST(AutoRangeTest, AddsTheMarginOfTheSpanOnEachSide) {
  Extent extent;
  for (double v : {2.0, 12.0}) extent.Add(v);
  const Range range = AutoRange(extent, 0.05, false);
  EXPECT_DOUBLE_EQ(range.lo, 2.0 - 0.5);
  EXPECT_DOUBLE_EQ(range.hi, 12.0 + 0.5);
  // A widened constant gets no margin on top.
  Extent constant;
  constant.Add(10.0);
  const Range widened = AutoRange(constant, 0.05, false);
  EXPECT_DOUBLE_EQ(widened.lo, 9.0);
  EXPECT_DOUBLE_EQ(widened.hi, 11.0);
  // Nothing: [0, 1], a decade in log units.
  const Range empty = AutoRange(Extent(), 0.05, true);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 1.0);
}

TEST(ExplicitRangeTest, ConvertsToAxisUnitsAndRejectsBadRanges) {
  const Range linear = ExplicitRange({-2.0, 4.0}, false, "y");
  EXPECT_EQ(linear.lo, -2.0);
  EXPECT_EQ(linear.hi, 4.0);
  const Range log = ExplicitRange({0.1, 1000.0}, true, "x");
  EXPECT_NEAR(log.lo, -1.0, 1e-15);
  EXPECT_NEAR(log.hi, 3.0, 1e-15);
  const Range point = ExplicitRange({5.0, 5.0}, false, "x");
  EXPECT_DOUBLE_EQ(point.lo, 4.5);
  EXPECT_DOUBLE_EQ(point.hi, 5.5);
  EXPECT_THROW(ExplicitRange({2.0, 1.0}, false, "x"), std::invalid_argument);
  EXPECT_THROW(ExplicitRange({kNaN, 1.0}, false, "x"), std::invalid_argument);
  EXPECT_THROW(ExplicitRange({0.0, kInf}, false, "y"), std::invalid_argument);
  EXPECT_THROW(ExplicitRange({0.0, 10.0}, true, "y"), std::invalid_argument);
  try {
    ExplicitRange({-1.0, 10.0}, true, "y");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "plot: y_range must be positive on a log axis");
  }
}

TEST(AxisValueTest, IsTheValueOrItsLogarithm) {
  EXPECT_EQ(AxisValue(-3.0, false), -3.0);
  EXPECT_DOUBLE_EQ(AxisValue(1000.0, true), 3.0);
  EXPECT_DOUBLE_EQ(AxisValue(std::sqrt(10.0), true), 0.5);
  EXPECT_TRUE(std::isnan(AxisValue(0.0, true)));
  EXPECT_TRUE(std::isnan(AxisValue(-1.0, true)));
}

TEST(RangeHeaderExampleTest, RunsAsWritten) {
  const std::vector<double> values = {1.0, kNaN, 3.0, -kInf};
  Extent extent;
  for (double y : values) extent.Add(y);  // non-finite values are skipped
  const Range y = AutoRange(extent, 0.05, /*log_units=*/false);
  EXPECT_DOUBLE_EQ(y.lo, 0.9);
  EXPECT_DOUBLE_EQ(y.hi, 3.1);
}

}  // namespace
}  // namespace jcsweep::plot
