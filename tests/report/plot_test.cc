#include "report/plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace jcsweep::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// --- NiceTicks / LogTicks / FormatTickLabels --------------------------------

// Checks everything NiceTicks promises for one range.
void ExpectNiceTicks(double lo, double hi, int target) {
  SCOPED_TRACE("range [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], target " + std::to_string(target));
  const std::vector<double> ticks = NiceTicks(lo, hi, target);
  ASSERT_GE(ticks.size(), 2u);
  const double step = ticks[1] - ticks[0];
  ASSERT_GT(step, 0.0);

  // Spacing is 1, 2 or 5 x 10^k.
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  const bool nice =
      std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 ||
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
  EXPECT_EQ(LogTicks(1.0, 1000.0, 4),
            (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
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
  EXPECT_EQ(FormatTickLabels({0.0, 0.25, 0.5}),
            (std::vector<std::string>{"0.00", "0.25", "0.50"}));
  EXPECT_EQ(FormatTickLabels({0.0, 5.0, 10.0}),
            (std::vector<std::string>{"0", "5", "10"}));
  EXPECT_EQ(FormatTickLabels({0.0, 5000.0, 10000.0}),
            (std::vector<std::string>{"0", "5000", "10000"}));
  EXPECT_EQ(FormatTickLabels({-20.0, -10.0, 0.0}),
            (std::vector<std::string>{"-20", "-10", "0"}));
}

TEST(FormatTickLabelsTest, NeverNegativeZero) {
  EXPECT_EQ(FormatTickLabels({-0.0, 1.0}),
            (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(FormatTickLabels({-1e-17, 0.1, 0.2}),
            (std::vector<std::string>{"0.0", "0.1", "0.2"}));
  for (const std::string& label : FormatTickLabels(NiceTicks(-0.3, 0.3, 7))) {
    if (label[0] == '-') {
      EXPECT_NE(label.find_first_of("123456789"), std::string::npos) << label;
    }
  }
}

TEST(FormatTickLabelsTest, ScientificForTinyAndHugeMagnitudes) {
  EXPECT_EQ(FormatTickLabels({0.0, 2e-7, 4e-7}),
            (std::vector<std::string>{"0", "2e-7", "4e-7"}));
  EXPECT_EQ(FormatTickLabels(NiceTicks(3.2e-6, 4.2e-6, 4)),
            (std::vector<std::string>{"3.2e-6", "3.4e-6", "3.6e-6", "3.8e-6",
                                      "4.0e-6", "4.2e-6"}));
  EXPECT_EQ(FormatTickLabels({1e6, 2e6, 3e6}),
            (std::vector<std::string>{"1e6", "2e6", "3e6"}));
}

// --- Layout ----------------------------------------------------------------

Panel LinePanel(Series series) {
  Panel panel;
  panel.title = "test";
  panel.x_label = "x (s)";
  panel.y_label = "y (mm)";
  panel.series.push_back(std::move(series));
  panel.show_legend = false;
  return panel;
}

std::vector<double> Linspace(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  return v;
}

Series HorizontalLine(double y, int n, Colour colour, LineStyle style) {
  Series series;
  series.x = Linspace(0.0, 10.0, n);
  series.y.assign(n, y);
  series.colour = colour;
  series.style = style;
  return series;
}

TEST(LayoutTest, ImageSizeIsPanelGridPlusTitleBand) {
  const Panel panel =
      LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  const FigureOptions options;
  const std::vector<Panel> four(4, panel);

  const cv::Mat with_title = RenderFigure(four, 3, "Title");
  EXPECT_EQ(with_title.cols, 3 * options.panel_width);
  EXPECT_EQ(with_title.rows, 2 * options.panel_height + options.title_height);
  EXPECT_EQ(with_title.type(), CV_8UC3);

  const cv::Mat no_title = RenderFigure({panel}, 1, "");
  EXPECT_EQ(no_title.size(),
            cv::Size(options.panel_width, options.panel_height));

  // More columns than panels: no empty cells.
  FigureOptions small;
  small.panel_width = 300;
  small.panel_height = 200;
  const cv::Mat two = RenderFigure({panel, panel}, 5, "", small);
  EXPECT_EQ(two.size(), cv::Size(600, 200));

  const FigureLayout layout = LayoutFigure(four, 3, "Title");
  EXPECT_EQ(layout.size, with_title.size());
  ASSERT_EQ(layout.panels.size(), 4u);
  EXPECT_EQ(layout.panels[3].panel_rect,
            cv::Rect(0, options.title_height + options.panel_height,
                     options.panel_width, options.panel_height));
}

TEST(LayoutTest, MappingSpansThePlotRectangle) {
  Panel panel = LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  panel.x_range = {{0.0, 10.0}};
  panel.y_range = {{-2.0, 2.0}};
  const FigureLayout figure = LayoutFigure({panel}, 1, "Title");
  const PanelLayout& layout = figure.panels[0];
  const cv::Rect& plot = layout.plot_rect;

  EXPECT_EQ((plot & layout.panel_rect), plot);  // inside the cell
  EXPECT_GT(plot.width, layout.panel_rect.width / 2);
  EXPECT_GT(plot.height, layout.panel_rect.height / 2);
  EXPECT_DOUBLE_EQ(layout.ToPixelX(0.0), plot.x);
  EXPECT_DOUBLE_EQ(layout.ToPixelX(10.0), plot.x + plot.width - 1);
  EXPECT_DOUBLE_EQ(layout.ToPixelY(2.0), plot.y);
  EXPECT_DOUBLE_EQ(layout.ToPixelY(-2.0), plot.y + plot.height - 1);
  EXPECT_NEAR(layout.ToPixelY(0.0), plot.y + (plot.height - 1) / 2.0, 1e-9);
  for (double tick : layout.x_ticks) {
    EXPECT_GE(tick, 0.0);
    EXPECT_LE(tick, 10.0);
  }
  EXPECT_GE(layout.x_ticks.size(), 3u);
  EXPECT_GE(layout.y_ticks.size(), 3u);
}

TEST(LayoutTest, AutoRangeAddsMarginAndWidensConstants) {
  const Panel panel =
      LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  const PanelLayout layout = LayoutFigure({panel}, 1, "").panels[0];
  EXPECT_LT(layout.x_min, 0.0);
  EXPECT_GT(layout.x_max, 10.0);
  EXPECT_LT(layout.x_max, 11.0);
  // A constant y = 1 gets a usable range around it.
  EXPECT_LT(layout.y_min, 1.0);
  EXPECT_GT(layout.y_max, 1.0);
  EXPECT_GE(layout.y_ticks.size(), 2u);
}

TEST(LayoutTest, LogAxisMapsDecadesEvenly) {
  Series series;
  series.x = {1.0, 10.0, 100.0};
  series.y = {1.0, 2.0, 3.0};
  Panel panel = LinePanel(series);
  panel.log_x = true;
  panel.x_range = {{1.0, 100.0}};
  const PanelLayout layout = LayoutFigure({panel}, 1, "").panels[0];
  EXPECT_NEAR(layout.ToPixelX(10.0),
              0.5 * (layout.ToPixelX(1.0) + layout.ToPixelX(100.0)), 1e-9);
  EXPECT_TRUE(std::isnan(layout.ToPixelX(0.0)));
  EXPECT_EQ(layout.x_ticks,
            (std::vector<double>{1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}));
}

TEST(LayoutTest, LogYAxisMapsDecadesToEqualDistances) {
  Series series;
  series.x = {0.0, 1.0, 2.0};
  series.y = {1.0, 10.0, 1000.0};
  Panel panel = LinePanel(series);
  panel.log_y = true;
  panel.y_range = {{1.0, 1000.0}};
  const PanelLayout layout = LayoutFigure({panel}, 1, "").panels[0];
  const cv::Rect& plot = layout.plot_rect;
  EXPECT_TRUE(layout.log_y);
  EXPECT_FALSE(layout.log_x);
  EXPECT_DOUBLE_EQ(layout.y_min, 1.0);
  EXPECT_DOUBLE_EQ(layout.y_max, 1000.0);
  EXPECT_NEAR(layout.ToPixelY(1000.0), plot.y, 1e-9);
  EXPECT_NEAR(layout.ToPixelY(1.0), plot.y + plot.height - 1, 1e-9);
  // Three decades over height - 1 px: a third each, wherever the factor 10
  // starts.
  const double decade = (plot.height - 1) / 3.0;
  EXPECT_NEAR(layout.ToPixelY(1.0) - layout.ToPixelY(10.0), decade, 1e-9);
  EXPECT_NEAR(layout.ToPixelY(10.0) - layout.ToPixelY(100.0), decade, 1e-9);
  EXPECT_NEAR(layout.ToPixelY(100.0) - layout.ToPixelY(1000.0), decade, 1e-9);
  EXPECT_NEAR(layout.ToPixelY(3.0) - layout.ToPixelY(30.0), decade, 1e-9);
  EXPECT_NEAR(layout.ToPixelY(std::sqrt(10.0)),
              layout.ToPixelY(1.0) - decade / 2.0, 1e-9);
  // Values past the range map past the ends, not clamped.
  EXPECT_NEAR(layout.ToPixelY(10000.0), plot.y - decade, 1e-9);
  // y <= 0 has no place on a log axis.
  for (double y : {0.0, -0.0, -5.0, kNaN}) {
    EXPECT_TRUE(std::isnan(layout.ToPixelY(y))) << y;
  }
  // Powers of ten over three decades.
  EXPECT_EQ(layout.y_ticks, (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));

  // Two decades leave room for 1, 2, 5 x 10^k.
  panel.y_range = {{1.0, 100.0}};
  EXPECT_EQ(LayoutFigure({panel}, 1, "").panels[0].y_ticks,
            (std::vector<double>{1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}));
}

TEST(LayoutTest, LogYAutoRangeCoversThePositiveDataWithAFactorMargin) {
  Series series;
  series.x = {0.0, 1.0, 2.0, 3.0, 4.0};
  series.y = {0.5, 5.0, 50.0, 0.0, -3.0};  // the last two: gaps, no range
  Panel panel = LinePanel(series);
  panel.log_y = true;
  PanelLayout layout = LayoutFigure({panel}, 1, "").panels[0];
  // Two decades of data, 5 % of that (0.1 decade) on either side.
  EXPECT_NEAR(std::log10(layout.y_min), std::log10(0.5) - 0.1, 1e-12);
  EXPECT_NEAR(std::log10(layout.y_max), std::log10(50.0) + 0.1, 1e-12);
  EXPECT_GE(layout.y_ticks.size(), 3u);
  for (double tick : layout.y_ticks) {
    EXPECT_GE(tick, layout.y_min);
    EXPECT_LE(tick, layout.y_max);
  }

  // Band edges count where positive; a lower edge of 0 does not pull the
  // range towards zero.
  panel.bands.push_back(
      {.x = {1.0, 2.0}, .lower = {0.0, -1.0}, .upper = {500.0, kNaN}});
  layout = LayoutFigure({panel}, 1, "").panels[0];
  EXPECT_NEAR(std::log10(layout.y_min), std::log10(0.5) - 0.15, 1e-12);
  EXPECT_NEAR(std::log10(layout.y_max), std::log10(500.0) + 0.15, 1e-12);

  // Nothing positive: [1, 10], as on an empty log x axis.
  Series none;
  none.x = {0.0, 1.0};
  none.y = {0.0, -1.0};
  Panel empty = LinePanel(none);
  empty.log_y = true;
  layout = LayoutFigure({empty}, 1, "").panels[0];
  EXPECT_DOUBLE_EQ(layout.y_min, 1.0);
  EXPECT_DOUBLE_EQ(layout.y_max, 10.0);

  // An explicit range must be positive.
  panel.y_range = {{0.0, 10.0}};
  EXPECT_THROW(LayoutFigure({panel}, 1, ""), std::invalid_argument);
  panel.y_range = {{-1.0, 10.0}};
  EXPECT_THROW(RenderFigure({panel}, 1, ""), std::invalid_argument);
}

TEST(LayoutTest, RejectsInvalidInput) {
  const Panel panel =
      LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  EXPECT_THROW(RenderFigure({}, 1, ""), std::invalid_argument);
  EXPECT_THROW(RenderFigure({panel}, 0, ""), std::invalid_argument);
  Panel mismatched = panel;
  mismatched.series[0].y.pop_back();
  EXPECT_THROW(RenderFigure({mismatched}, 1, ""), std::invalid_argument);
  Panel bad_band = panel;
  bad_band.bands.push_back(
      {.x = {0.0, 1.0}, .lower = {0.0}, .upper = {1.0, 2.0}});
  EXPECT_THROW(RenderFigure({bad_band}, 1, ""), std::invalid_argument);
  Panel bad_range = panel;
  bad_range.y_range = {{1.0, kNaN}};
  EXPECT_THROW(RenderFigure({bad_range}, 1, ""), std::invalid_argument);
  FigureOptions tiny;
  tiny.panel_width = 10;
  EXPECT_THROW(RenderFigure({panel}, 1, "", tiny), std::invalid_argument);
}

// --- Rendering ---------------------------------------------------------------

bool IsRed(const cv::Vec3b& bgr) {
  return bgr[2] > 150 && bgr[1] < 110 && bgr[0] < 110;
}

// Not background or grid: the grid is light grey, data lines are dark.
bool IsInk(const cv::Vec3b& bgr) {
  return bgr[0] < 200 || bgr[1] < 200 || bgr[2] < 200;
}

// Whether column x has a pixel satisfying pred within +-half_height of row.
template <typename Pred>
bool ColumnHas(const cv::Mat& image, int x, double row, int half_height,
               Pred pred) {
  const int centre = static_cast<int>(std::lround(row));
  for (int y = centre - half_height; y <= centre + half_height; ++y) {
    if (pred(image.at<cv::Vec3b>(y, x))) return true;
  }
  return false;
}

struct Rendered {
  cv::Mat image;
  PanelLayout layout;
};

Rendered Render(const Panel& panel) {
  return {RenderFigure({panel}, 1, "Figure"),
          LayoutFigure({panel}, 1, "Figure").panels[0]};
}

TEST(RenderTest, HorizontalRedLineLandsOnItsRow) {
  Panel panel = LinePanel(HorizontalLine(1.0, 101, kRed, LineStyle::kSolid));
  panel.y_range = {{0.0, 4.0}};  // y = 1 a quarter up, not the centre
  const auto [image, layout] = Render(panel);
  const double row = layout.ToPixelY(1.0);
  ASSERT_GT(row, layout.plot_rect.y + layout.plot_rect.height / 2);

  // Red along the whole line...
  const int x0 = static_cast<int>(std::ceil(layout.ToPixelX(0.0)));
  const int x1 = static_cast<int>(std::floor(layout.ToPixelX(10.0)));
  for (int x = x0; x <= x1; ++x) {
    EXPECT_TRUE(ColumnHas(image, x, row, 1, IsRed)) << "column " << x;
  }
  // ...and nowhere else in the figure.
  int stray = 0;
  for (int y = 0; y < image.rows; ++y) {
    if (std::abs(y - row) <= 3) continue;
    for (int x = 0; x < image.cols; ++x)
      stray += IsRed(image.at<cv::Vec3b>(y, x));
  }
  EXPECT_EQ(stray, 0);
}

// Columns along a horizontal line at row where no ink is near the line.
int GapColumns(const Rendered& rendered, double x_from, double x_to,
               double row) {
  const int x0 =
      static_cast<int>(std::lround(rendered.layout.ToPixelX(x_from)));
  const int x1 = static_cast<int>(std::lround(rendered.layout.ToPixelX(x_to)));
  int gaps = 0;
  for (int x = x0; x <= x1; ++x) {
    gaps += !ColumnHas(rendered.image, x, row, 3, IsInk);
  }
  return gaps;
}

// Number of separate ink runs along the line.
int InkRuns(const Rendered& rendered, double x_from, double x_to, double row) {
  const int x0 =
      static_cast<int>(std::lround(rendered.layout.ToPixelX(x_from)));
  const int x1 = static_cast<int>(std::lround(rendered.layout.ToPixelX(x_to)));
  int runs = 0;
  bool previous = false;
  for (int x = x0; x <= x1; ++x) {
    const bool ink = ColumnHas(rendered.image, x, row, 3, IsInk);
    runs += ink && !previous;
    previous = ink;
  }
  return runs;
}

TEST(RenderTest, SolidLineHasNoGapsButPatternedLinesDo) {
  for (LineStyle style : {LineStyle::kSolid, LineStyle::kDashed,
                          LineStyle::kDotted, LineStyle::kDashDot}) {
    SCOPED_TRACE(static_cast<int>(style));
    // 2,500 points: many per pixel, so the pattern must run across vertices.
    Panel panel = LinePanel(HorizontalLine(1.0, 2500, kBlack, style));
    panel.y_range = {{0.0, 2.0}};
    const Rendered rendered = Render(panel);
    const double row = rendered.layout.ToPixelY(1.0);
    const int gaps = GapColumns(rendered, 0.5, 9.5, row);
    const int columns = static_cast<int>(rendered.layout.ToPixelX(9.5) -
                                         rendered.layout.ToPixelX(0.5));
    if (style == LineStyle::kSolid) {
      EXPECT_EQ(gaps, 0);
      EXPECT_EQ(InkRuns(rendered, 0.5, 9.5, row), 1);
    } else {
      EXPECT_GT(gaps, columns / 10);
      EXPECT_LT(gaps, columns * 9 / 10);
      EXPECT_GE(InkRuns(rendered, 0.5, 9.5, row), 15);
    }
  }
}

TEST(RenderTest, NonFinitePointsLeaveGaps) {
  for (double hole : {kNaN, kInf, -kInf}) {
    Series series = HorizontalLine(1.0, 1001, kRed, LineStyle::kSolid);
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (series.x[i] > 4.0 && series.x[i] < 6.0) series.y[i] = hole;
    }
    Panel panel = LinePanel(series);
    panel.y_range = {{0.0, 2.0}};
    const auto [image, layout] = Render(panel);
    const double row = layout.ToPixelY(1.0);
    const auto red_at = [&](double x) {
      return ColumnHas(image, static_cast<int>(std::lround(layout.ToPixelX(x))),
                       row, 3, IsRed);
    };
    for (double x = 4.3; x <= 5.7; x += 0.05) EXPECT_FALSE(red_at(x)) << x;
    for (double x = 1.0; x <= 3.8; x += 0.05) EXPECT_TRUE(red_at(x)) << x;
    for (double x = 6.2; x <= 9.0; x += 0.05) EXPECT_TRUE(red_at(x)) << x;
  }
}

TEST(RenderTest, LogYLeavesGapsAtNonPositivePoints) {
  for (double hole : {0.0, -5.0}) {
    Series series = HorizontalLine(10.0, 1001, kRed, LineStyle::kSolid);
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (series.x[i] > 4.0 && series.x[i] < 6.0) series.y[i] = hole;
    }
    Panel panel = LinePanel(series);
    panel.log_y = true;
    panel.y_range = {{1.0, 100.0}};
    const auto [image, layout] = Render(panel);
    const double row = layout.ToPixelY(10.0);
    // 10 sits halfway up the two decades.
    ASSERT_NEAR(row, layout.plot_rect.y + (layout.plot_rect.height - 1) / 2.0,
                1e-9);
    const auto red_at = [&](double x) {
      return ColumnHas(image, static_cast<int>(std::lround(layout.ToPixelX(x))),
                       row, 3, IsRed);
    };
    for (double x = 4.3; x <= 5.7; x += 0.05) EXPECT_FALSE(red_at(x)) << x;
    for (double x = 1.0; x <= 3.8; x += 0.05) EXPECT_TRUE(red_at(x)) << x;
    for (double x = 6.2; x <= 9.0; x += 0.05) EXPECT_TRUE(red_at(x)) << x;
    // Nothing red anywhere else: no line dives towards the bottom.
    int stray = 0;
    for (int y = 0; y < image.rows; ++y) {
      if (std::abs(y - row) <= 3) continue;
      for (int x = 0; x < image.cols; ++x) {
        stray += IsRed(image.at<cv::Vec3b>(y, x));
      }
    }
    EXPECT_EQ(stray, 0) << hole;
  }
}

TEST(RenderTest, LogYGridAndLabelsSitAtTheLogTicks) {
  Panel panel{.title = "test", .x_label = "x (s)"};  // as in the layout test
  panel.show_legend = false;
  panel.log_y = true;
  panel.x_range = {{0.0, 10.0}};
  panel.y_range = {{1.0, 1000.0}};
  const auto [image, layout] = Render(panel);
  const cv::Rect& plot = layout.plot_rect;
  ASSERT_EQ(layout.y_ticks, (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
  const cv::Vec3b white(255, 255, 255);
  const int column = plot.x + 7;  // off the x grid lines
  // Light grey grid lines on the decades (the end ones lie on the box);
  // white between them, e.g. at 3 and 30.
  for (double tick : {10.0, 100.0}) {
    const int row = static_cast<int>(std::lround(layout.ToPixelY(tick)));
    EXPECT_NE(image.at<cv::Vec3b>(row, column), white) << tick;
    EXPECT_LT(image.at<cv::Vec3b>(row, column)[0], 240) << tick;
  }
  for (double between : {3.0, 30.0, 300.0}) {
    const int row = static_cast<int>(std::lround(layout.ToPixelY(between)));
    EXPECT_EQ(image.at<cv::Vec3b>(row, column), white) << between;
  }
  // A label left of the axis at each tick, none halfway between.
  const auto ink_left_of_axis = [&](double y) {
    const int centre = static_cast<int>(std::lround(layout.ToPixelY(y)));
    int ink = 0;
    for (int row = centre - 4; row <= centre + 4; ++row) {
      for (int x = plot.x - 45; x < plot.x - 8; ++x) {
        ink += image.at<cv::Vec3b>(row, x)[0] < 128;
      }
    }
    return ink;
  };
  for (double tick : layout.y_ticks) EXPECT_GT(ink_left_of_axis(tick), 5) << tick;
  for (double between : {3.0, 30.0, 300.0}) {
    EXPECT_EQ(ink_left_of_axis(between), 0) << between;
  }
}

TEST(RenderTest, LogYBandWithLowerEdgeAtOrBelowZeroRunsToTheAxisBottom) {
  Panel panel;
  panel.show_legend = false;
  panel.log_y = true;
  panel.x_range = {{0.0, 10.0}};
  panel.y_range = {{1.0, 100.0}};
  // Lower edge 0 (left) or -2 (middle), then 2 (right); upper edge 20.
  const std::vector<double> x = Linspace(0.0, 10.0, 201);
  Band band{.x = x, .colour = kDeepBlue, .opacity = 0.3};
  for (double xi : x) {
    band.lower.push_back(xi < 3.0 ? 0.0 : xi < 6.0 ? -2.0 : 2.0);
    band.upper.push_back(20.0);
  }
  panel.bands.push_back(band);
  const auto [image, layout] = Render(panel);
  const cv::Rect& plot = layout.plot_rect;
  const int bottom = plot.y + plot.height - 1;

  // First and last tinted row of a column through the band (R < 215: the
  // 30 % blend gives R ~ 178, the grid 228, the background 255).
  const auto tinted_rows = [&](double at) {
    const int column = static_cast<int>(std::lround(layout.ToPixelX(at)));
    int first = -1;
    int last = -1;
    for (int row = plot.y; row <= bottom; ++row) {
      if (image.at<cv::Vec3b>(row, column)[2] < 215) {
        if (first < 0) first = row;
        last = row;
      }
    }
    return std::pair<int, int>{first, last};
  };
  for (double at : {1.3, 4.7}) {
    const auto [first, last] = tinted_rows(at);
    EXPECT_NEAR(first, layout.ToPixelY(20.0), 1.0) << at;
    EXPECT_EQ(last, bottom) << at;
  }
  const auto [first, last] = tinted_rows(8.3);
  EXPECT_NEAR(first, layout.ToPixelY(20.0), 1.0);
  EXPECT_NEAR(last, layout.ToPixelY(2.0), 1.0);
  ASSERT_LT(last, bottom - 20);

  // A band entirely at or below zero shows nothing at all.
  Panel hidden = panel;
  hidden.bands.push_back({.x = x,
                          .lower = std::vector<double>(x.size(), -1.0),
                          .upper = std::vector<double>(x.size(), 0.0),
                          .colour = kVermillion,
                          .opacity = 0.5});
  const cv::Mat with_hidden = Render(hidden).image;
  EXPECT_EQ(cv::norm(with_hidden, image, cv::NORM_INF), 0.0);
}

TEST(RenderTest, BandFillsBetweenLowerAndUpperTranslucently) {
  Panel panel;
  panel.show_legend = false;
  panel.y_range = {{0.0, 4.0}};
  panel.x_range = {{0.0, 10.0}};
  const Colour colour = kDeepBlue;
  panel.bands.push_back({.x = Linspace(0.0, 10.0, 200),
                         .lower = std::vector<double>(200, 1.0),
                         .upper = std::vector<double>(200, 3.0),
                         .colour = colour,
                         .opacity = 0.3});
  const auto [image, layout] = Render(panel);
  const auto pixel = [&](double x, double y) {
    return image.at<cv::Vec3b>(
        static_cast<int>(std::lround(layout.ToPixelY(y))),
        static_cast<int>(std::lround(layout.ToPixelX(x))));
  };
  // Sample off the grid lines (ticks at integers and halves).
  const std::array<int, 3> band_bgr = {colour.b, colour.g, colour.r};
  for (double x : {0.7, 3.3, 5.2, 9.3}) {
    for (double y : {1.2, 1.7, 2.3, 2.8}) {
      const cv::Vec3b p = pixel(x, y);
      for (int ch = 0; ch < 3; ++ch) {
        // Between the band colour and white, near the 30 % blend.
        const double expected = 255.0 * 0.7 + band_bgr[ch] * 0.3;
        EXPECT_GE(p[ch], std::min(band_bgr[ch], 255));
        EXPECT_NEAR(p[ch], expected, 3.0) << "x " << x << " y " << y;
      }
      EXPECT_NE(p, cv::Vec3b(255, 255, 255));
    }
    for (double y : {0.3, 0.7, 3.3, 3.7}) {
      const cv::Vec3b p = pixel(x, y);
      EXPECT_EQ(p, cv::Vec3b(255, 255, 255)) << "x " << x << " y " << y;
    }
  }
}

TEST(RenderTest, BestLegendCornerAvoidsTheData) {
  // A labelled line near the top: the legend has to go to a lower corner.
  Series series = HorizontalLine(3.7, 101, kBlue, LineStyle::kSolid);
  series.label = "near the top";
  Panel panel = LinePanel(series);
  panel.show_legend = true;
  panel.y_range = {{0.0, 4.0}};
  const auto [image, layout] = Render(panel);
  const cv::Rect& plot = layout.plot_rect;
  // The legend border is the only mid grey (170) inside the plot.
  int upper = 0;
  int lower = 0;
  for (int y = plot.y; y < plot.y + plot.height; ++y) {
    for (int x = plot.x; x < plot.x + plot.width; ++x) {
      if (image.at<cv::Vec3b>(y, x) == cv::Vec3b(170, 170, 170)) {
        (y < plot.y + plot.height / 2 ? upper : lower) += 1;
      }
    }
  }
  EXPECT_EQ(upper, 0);
  EXPECT_GT(lower, 50);
}

TEST(RenderTest, ConcurrentRenderingMatchesSerial) {
  Series series = HorizontalLine(1.0, 2500, kRed, LineStyle::kDashDot);
  series.label = "dash-dot";
  for (std::size_t i = 0; i < series.y.size(); ++i) {
    series.y[i] = std::sin(0.01 * static_cast<double>(i));
  }
  Panel panel = LinePanel(series);
  panel.show_legend = true;
  panel.bands.push_back({.label = "band",
                         .x = series.x,
                         .lower = std::vector<double>(2500, -0.5),
                         .upper = std::vector<double>(2500, 0.5),
                         .colour = kOrange});
  const std::vector<Panel> panels(3, panel);
  const cv::Mat serial = RenderFigure(panels, 3, "Concurrent");

  std::vector<cv::Mat> results(6);
  std::vector<std::thread> threads;
  for (cv::Mat& result : results) {
    threads.emplace_back(
        [&panels, &result] { result = RenderFigure(panels, 3, "Concurrent"); });
  }
  for (std::thread& thread : threads) thread.join();
  for (const cv::Mat& result : results) {
    ASSERT_EQ(result.size(), serial.size());
    EXPECT_EQ(cv::norm(result, serial, cv::NORM_INF), 0.0);
  }
}

TEST(RenderTest, DrawingAFigureLeavesOpenCvSerial) {
  // Figures are drawn inside oneTBB tasks; OpenCV must not start a pool of its
  // own under them (plot.cc, UseOpenCvSerially). ctest runs each test in its
  // own process, so nothing has set this before.
  RenderFigure({LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid))}, 1,
               "Serial");
  EXPECT_EQ(cv::getNumThreads(), 1);
}

// --- EncodePng
// ----------------------------------------------------------------

TEST(EncodePngTest, RoundTripsExactly) {
  cv::Mat colour(48, 64, CV_8UC3);
  cv::randu(colour, cv::Scalar::all(0), cv::Scalar::all(256));
  const std::vector<unsigned char> png = EncodePng(colour);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(decoded.size(), colour.size());
  ASSERT_EQ(decoded.type(), colour.type());
  EXPECT_EQ(cv::norm(decoded, colour, cv::NORM_INF), 0.0);

  const cv::Mat figure = RenderFigure(
      {LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kDashed))}, 1, "PNG");
  const cv::Mat figure_back =
      cv::imdecode(EncodePng(figure), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(figure_back, figure, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, ThrowsOnEmptyImage) {
  EXPECT_THROW(EncodePng(cv::Mat()), std::runtime_error);
}

// --- Categorical x axis
// --------------------------------------------------------

TEST(CategoricalTest, CategoriesSitAtIntegersAndAreAllLabelled) {
  Panel panel;
  panel.x_categories = {"slow", "medium", "fast"};
  panel.series.push_back({.x = {0.0, 1.0, 2.0}, .y = {1.0, 2.0, 3.0}});
  const PanelLayout layout = LayoutFigure({panel}, 1, "").panels[0];
  EXPECT_EQ(layout.x_ticks, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(layout.x_min, -0.5);
  EXPECT_DOUBLE_EQ(layout.x_max, 2.5);

  // Too long to sit side by side: drawn vertically, so all still labelled.
  Panel crowded;
  for (int i = 0; i < 14; ++i) {
    crowded.x_categories.push_back("table1_case_" + std::to_string(i));
  }
  const PanelLayout crowded_layout = LayoutFigure({crowded}, 1, "").panels[0];
  EXPECT_EQ(crowded_layout.x_ticks.size(), 14u);
  const cv::Mat image = RenderFigure({crowded}, 1, "");
  // Vertical labels reach far below the usual one text line.
  const int below =
      crowded_layout.plot_rect.y + crowded_layout.plot_rect.height;
  int ink_rows = 0;
  for (int y = below + 25; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (IsInk(image.at<cv::Vec3b>(y, x))) {
        ++ink_rows;
        break;
      }
    }
  }
  EXPECT_GT(ink_rows, 40);

  Panel log_panel = panel;
  log_panel.log_x = true;
  EXPECT_THROW(LayoutFigure({log_panel}, 1, ""), std::invalid_argument);
}

// --- Heat maps -------------------------------------------------------------

cv::Vec3b Bgr(Colour c) { return cv::Vec3b(c.b, c.g, c.r); }

int MaxChannelDifference(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(a[ch] - b[ch]));
  return d;
}

TEST(HeatMapColourTest, ViridisAndDivergingEnds) {
  // Viridis: dark purple at the low end, yellow at the high end.
  const Colour low = HeatMapColour(HeatScale::kLinear, 0.0, 1.0, 0.0);
  const Colour high = HeatMapColour(HeatScale::kLinear, 0.0, 1.0, 1.0);
  EXPECT_NEAR(low.r, 68, 3);
  EXPECT_NEAR(low.g, 1, 3);
  EXPECT_NEAR(low.b, 84, 3);
  EXPECT_NEAR(high.r, 253, 3);
  EXPECT_NEAR(high.g, 231, 3);
  EXPECT_NEAR(high.b, 37, 3);
  // Out of range clamps; non-finite is no data.
  EXPECT_EQ(HeatMapColour(HeatScale::kLinear, 0.0, 1.0, -5.0), low);
  EXPECT_EQ(HeatMapColour(HeatScale::kLinear, 0.0, 1.0, 7.0), high);
  EXPECT_EQ(HeatMapColour(HeatScale::kLinear, 0.0, 1.0, kNaN), kNoDataColour);
  // Log: the geometric midpoint is the colour of the linear midpoint.
  EXPECT_EQ(HeatMapColour(HeatScale::kLog, 1.0, 100.0, 10.0),
            HeatMapColour(HeatScale::kLinear, 0.0, 2.0, 1.0));
  EXPECT_EQ(HeatMapColour(HeatScale::kLog, 1.0, 100.0, 0.0), low);

  // Ratio: white at 1, blue below, red above, r and 1/r equally strong.
  const Colour one = HeatMapColour(HeatScale::kRatio, 0.25, 4.0, 1.0);
  EXPECT_EQ(one, (Colour{247, 247, 247}));
  const Colour half = HeatMapColour(HeatScale::kRatio, 0.25, 4.0, 0.5);
  const Colour twice = HeatMapColour(HeatScale::kRatio, 0.25, 4.0, 2.0);
  EXPECT_GT(half.b, half.r + 50);
  EXPECT_GT(twice.r, twice.b + 50);
  const auto distance_from_white = [](Colour c) {
    return std::abs(247 - c.r) + std::abs(247 - c.g) + std::abs(247 - c.b);
  };
  EXPECT_NEAR(distance_from_white(half), distance_from_white(twice), 60);

  EXPECT_THROW(HeatMapColour(HeatScale::kLog, 0.0, 1.0, 0.5),
               std::invalid_argument);
  EXPECT_THROW(HeatMapColour(HeatScale::kLinear, 1.0, 1.0, 0.5),
               std::invalid_argument);
}

HeatMap SmallMap() {
  // 3 columns x 2 rows, values rising to the right and upwards.
  return {.title = "map",
          .x_label = "x (m)",
          .y_label = "y (Hz)",
          .value_label = "RMSE (mm)",
          .x_labels = {"0", "0.01", "0.02"},
          .y_labels = {"50", "100"},
          .values = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}};
}

TEST(HeatMapLayoutTest, CellsTileTheGridWithRowZeroAtTheBottom) {
  const HeatMapFigureLayout figure =
      LayoutHeatMaps({SmallMap(), SmallMap(), SmallMap()}, 2, "title");
  EXPECT_EQ(figure.size, cv::Size(2 * 560, 2 * 420 + 44));
  ASSERT_EQ(figure.maps.size(), 3u);
  const HeatMapLayout& map = figure.maps[2];
  EXPECT_EQ(map.panel_rect, cv::Rect(0, 44 + 420, 560, 420));
  EXPECT_EQ(map.columns, 3);
  EXPECT_EQ(map.rows, 2);
  const cv::Rect& grid = map.grid_rect;
  EXPECT_TRUE((grid & map.panel_rect) == grid);
  // Contiguous columns and rows covering the grid exactly.
  EXPECT_EQ(map.CellRect(0, 0).x, grid.x);
  EXPECT_EQ(map.CellRect(2, 0).br().x, grid.br().x);
  EXPECT_EQ(map.CellRect(1, 0).x, map.CellRect(0, 0).br().x);
  EXPECT_EQ(map.CellRect(0, 0).br().y, grid.br().y);  // row 0 at the bottom
  EXPECT_EQ(map.CellRect(0, 1).y, grid.y);
  EXPECT_EQ(map.CellRect(0, 1).br().y, map.CellRect(0, 0).y);
  // The colour bar sits right of the grid, low value at the bottom.
  EXPECT_GT(map.colour_bar_rect.x, grid.br().x);
  EXPECT_DOUBLE_EQ(map.lo, 1.0);
  EXPECT_DOUBLE_EQ(map.hi, 6.0);
  EXPECT_DOUBLE_EQ(map.ColourBarY(1.0), map.colour_bar_rect.br().y - 1);
  EXPECT_DOUBLE_EQ(map.ColourBarY(6.0), map.colour_bar_rect.y);
  EXPECT_FALSE(map.colour_bar_ticks.empty());
  EXPECT_TRUE(map.no_data_rect.empty());
}

TEST(HeatMapLayoutTest, RatioRangeIsSymmetricAroundOne) {
  HeatMap map = SmallMap();
  map.scale = HeatScale::kRatio;
  map.values = {0.5, 0.8, 1.0, 1.1, 1.5, kNaN};
  const HeatMapLayout layout = LayoutHeatMaps({map}, 1, "").maps[0];
  EXPECT_NEAR(layout.lo, 0.5, 1e-12);
  EXPECT_NEAR(layout.hi, 2.0, 1e-12);
  EXPECT_NE(std::find(layout.colour_bar_ticks.begin(),
                      layout.colour_bar_ticks.end(), 1.0),
            layout.colour_bar_ticks.end());
  EXPECT_FALSE(layout.no_data_rect.empty());
  // Near 1 only: at least a factor 1.2 either way, not a saturated map.
  map.values = {0.99, 1.0, 1.01, 1.0, 1.0, 1.0};
  const HeatMapLayout near_one = LayoutHeatMaps({map}, 1, "").maps[0];
  EXPECT_NEAR(near_one.hi, 1.2, 1e-12);
  EXPECT_NEAR(near_one.lo, 1.0 / 1.2, 1e-12);
}

TEST(HeatMapLayoutTest, RejectsInvalidInput) {
  EXPECT_THROW(LayoutHeatMaps({}, 1, ""), std::invalid_argument);
  EXPECT_THROW(LayoutHeatMaps({SmallMap()}, 0, ""), std::invalid_argument);
  HeatMap wrong_size = SmallMap();
  wrong_size.values.pop_back();
  EXPECT_THROW(LayoutHeatMaps({wrong_size}, 1, ""), std::invalid_argument);
  HeatMap no_columns = SmallMap();
  no_columns.x_labels.clear();
  no_columns.values.clear();
  EXPECT_THROW(LayoutHeatMaps({no_columns}, 1, ""), std::invalid_argument);
  HeatMap bad_range = SmallMap();
  bad_range.range = {{2.0, 1.0}};
  EXPECT_THROW(LayoutHeatMaps({bad_range}, 1, ""), std::invalid_argument);
  HeatMap log_zero = SmallMap();
  log_zero.scale = HeatScale::kLog;
  log_zero.range = {{0.0, 1.0}};
  EXPECT_THROW(LayoutHeatMaps({log_zero}, 1, ""), std::invalid_argument);
  HeatMap digits = SmallMap();
  digits.significant_digits = 0;
  EXPECT_THROW(LayoutHeatMaps({digits}, 1, ""), std::invalid_argument);
}

TEST(HeatMapRenderTest, CellsMatchTheColourBarAndTextContrasts) {
  HeatMap map = SmallMap();
  map.values[4] = kNaN;  // column 1, row 1
  const cv::Mat image = RenderHeatMaps({map}, 1, "Heat");
  const HeatMapLayout layout = LayoutHeatMaps({map}, 1, "Heat").maps[0];
  ASSERT_EQ(image.size(), cv::Size(560, 420 + 44));
  const auto corner = [&](int column, int row) {
    const cv::Rect cell = layout.CellRect(column, row);
    return image.at<cv::Vec3b>(cell.y + 3, cell.x + 4);
  };
  const auto bar = [&](double value) {
    const cv::Rect& rect = layout.colour_bar_rect;
    return image.at<cv::Vec3b>(
        static_cast<int>(std::lround(layout.ColourBarY(value))),
        rect.x + rect.width / 2);
  };
  for (int column = 0; column < 3; ++column) {
    for (int row = 0; row < 2; ++row) {
      const double value = map.values[row * 3 + column];
      if (!std::isfinite(value)) continue;
      const cv::Vec3b pixel = corner(column, row);
      EXPECT_EQ(pixel, Bgr(HeatMapColour(HeatScale::kLinear, 1.0, 6.0, value)));
      EXPECT_LE(MaxChannelDifference(pixel, bar(value)), 6) << value;
    }
  }
  EXPECT_GT(MaxChannelDifference(corner(0, 0), corner(2, 1)), 100);

  // Dark cell (1): white digits; bright cell (6): black digits.
  const auto count_near = [&](int column, int row, cv::Vec3b target) {
    int count = 0;
    const cv::Rect cell = layout.CellRect(column, row);
    for (int y = cell.y; y < cell.br().y; ++y) {
      for (int x = cell.x; x < cell.br().x; ++x) {
        count += MaxChannelDifference(image.at<cv::Vec3b>(y, x), target) < 40;
      }
    }
    return count;
  };
  EXPECT_GT(count_near(0, 0, {255, 255, 255}), 10);
  EXPECT_EQ(count_near(0, 0, {0, 0, 0}), 0);
  EXPECT_GT(count_near(2, 1, {0, 0, 0}), 10);

  // The no-data cell is grey and hatched, and the colour bar has a swatch.
  const cv::Rect cell = layout.CellRect(1, 1);
  int plain = 0;
  int hatch = 0;
  for (int y = cell.y + 1; y < cell.br().y - 1; ++y) {
    for (int x = cell.x + 1; x < cell.br().x - 1; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      ASSERT_TRUE(p[0] == p[1] && p[1] == p[2]) << x << "," << y;
      plain += p == Bgr(kNoDataColour);
      hatch += p[0] < kNoDataColour.r - 20;
    }
  }
  EXPECT_GT(plain, cell.area() / 3);
  EXPECT_GT(hatch, cell.area() / 20);
  ASSERT_FALSE(layout.no_data_rect.empty());
  const cv::Rect& swatch = layout.no_data_rect;
  EXPECT_GT(swatch.y, layout.colour_bar_rect.br().y);
  const cv::Vec3b swatch_pixel =
      image.at<cv::Vec3b>(swatch.y + swatch.height / 2, swatch.x + 1);
  EXPECT_TRUE(swatch_pixel[0] == swatch_pixel[1] &&
              swatch_pixel[1] == swatch_pixel[2]);
}

TEST(HeatMapRenderTest, ConcurrentRenderingMatchesSerial) {
  HeatMap ratio = SmallMap();
  ratio.scale = HeatScale::kRatio;
  ratio.values = {0.3, 0.7, 1.0, 1.4, kNaN, 3.0};
  const std::vector<HeatMap> maps = {SmallMap(), ratio};
  const cv::Mat serial = RenderHeatMaps(maps, 2, "t");
  std::vector<cv::Mat> results(4);
  std::vector<std::thread> threads;
  for (auto& result : results) {
    threads.emplace_back([&] { result = RenderHeatMaps(maps, 2, "t"); });
  }
  for (auto& thread : threads) thread.join();
  for (const cv::Mat& result : results) {
    EXPECT_EQ(cv::norm(result, serial, cv::NORM_INF), 0.0);
  }
}

// --- Demo
// ---------------------------------------------------------------------

// Renders the paper-style figures; with JCSWEEP_PLOT_DEMO_DIR set, writes
// them there as PNGs to look at.
void MaybeWrite(const cv::Mat& image, const std::string& name) {
  const std::vector<unsigned char> png = EncodePng(image);
  const char* dir = std::getenv("JCSWEEP_PLOT_DEMO_DIR");
  if (dir == nullptr) return;
  std::ofstream out(std::string(dir) + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()),
            static_cast<std::streamsize>(png.size()));
  ASSERT_TRUE(out.good());
}

TEST(PlotDemo, JointCentreAgainstTimeAndSweep) {
  // 25 s at 100 Hz. Both estimators converge on the truth; SOM is noisier.
  // The noise is low-passed (AR(1)), like a filtered estimate's.
  const int n = 2500;
  std::mt19937 rng(7);
  std::normal_distribution<double> white(0.0, 1.0);
  std::array<double, 4> state = {0.0, 0.0, 0.0, 0.0};
  const auto noise = [&](int which) {
    state[which] = 0.97 * state[which] + 0.25 * white(rng);
    return state[which];
  };
  std::vector<double> t(n);
  std::array<std::vector<double>, 3> truth, sfo, som;
  for (auto* v : {&truth, &sfo, &som}) {
    for (auto& c : *v) c.resize(n);
  }
  const std::array<double, 2> centre = {42.0, -18.0};
  for (int i = 0; i < n; ++i) {
    t[i] = i / 100.0;
    const double decay = std::exp(-t[i] / 4.0);
    double sfo_sq = 0.0;
    double som_sq = 0.0;
    for (int c = 0; c < 2; ++c) {
      truth[c][i] = centre[c];
      sfo[c][i] = centre[c] + (c == 0 ? 25.0 : -15.0) * decay + 0.4 * noise(c);
      som[c][i] = centre[c] +
                  (c == 0 ? -12.0 : 20.0) * decay * std::cos(0.8 * t[i]) +
                  1.0 * noise(2 + c);
      sfo_sq += std::pow(sfo[c][i] - truth[c][i], 2);
      som_sq += std::pow(som[c][i] - truth[c][i], 2);
    }
    truth[2][i] = 0.0;
    sfo[2][i] = std::sqrt(sfo_sq);
    som[2][i] = std::sqrt(som_sq);
  }
  const std::array<std::string, 3> names = {"X", "Y", "error norm"};
  std::vector<Panel> panels;
  for (int c = 0; c < 3; ++c) {
    Panel panel{.title = names[c] + " component",
                .x_label = "t (s)",
                .y_label = names[c] + " (mm)"};
    if (c == 2) panel.title = "Error norm";
    panel.series.push_back({.label = "truth",
                            .x = t,
                            .y = truth[c],
                            .colour = kRed,
                            .style = LineStyle::kDashed});
    panel.series.push_back({.label = "SFO",
                            .x = t,
                            .y = sfo[c],
                            .colour = kBlack,
                            .style = LineStyle::kDotted});
    panel.series.push_back({.label = "SOM",
                            .x = t,
                            .y = som[c],
                            .colour = kBlue,
                            .style = LineStyle::kDashDot});
    panels.push_back(std::move(panel));
  }
  const cv::Mat time_figure =
      RenderFigure(panels, 3, "Joint-centre estimates against time");
  EXPECT_EQ(time_figure.size(), cv::Size(3 * 560, 420 + 44));
  MaybeWrite(time_figure, "plot_demo_time.png");

  // RMSE against noise level, one line per method with a 95 % band.
  const std::vector<double> sigma = {0.001, 0.002, 0.005, 0.01,
                                     0.02,  0.05,  0.1};
  Panel sweep{.title = "RMSE against gyroscope noise",
              .x_label = "noise sigma (rad/s)",
              .y_label = "RMSE (mm)"};
  Panel sweep_log = sweep;
  for (int method = 0; method < 2; ++method) {
    Series series{.label = method == 0 ? "SFO" : "SOM",
                  .colour = method == 0 ? kBlack : kBlue,
                  .style = method == 0 ? LineStyle::kSolid : LineStyle::kDashed,
                  .marker = method == 0 ? Marker::kCircle : Marker::kSquare};
    Band band{.label = method == 0 ? "SFO 95% CI" : "SOM 95% CI",
              .colour = method == 0 ? kGrey : kBlue,
              .opacity = 0.2};
    for (double s : sigma) {
      const double rmse =
          (method == 0 ? 2.0 : 3.5) + (method == 0 ? 150 : 90) * s;
      series.x.push_back(s);
      series.y.push_back(rmse);
      band.x.push_back(s);
      band.lower.push_back(rmse * 0.8 - 0.3);
      band.upper.push_back(rmse * 1.2 + 0.3);
    }
    sweep.bands.push_back(band);
    sweep.series.push_back(series);
  }
  sweep_log = sweep;
  sweep_log.log_x = true;
  sweep_log.title = "Same, log noise axis";
  const cv::Mat sweep_figure =
      RenderFigure({sweep, sweep_log}, 2, "Noise sweep (synthetic data)");
  MaybeWrite(sweep_figure, "plot_demo_sweep.png");
}

TEST(PlotDemo, HeatMaps) {
  // RMSE over amplitude x noise with one failed cell, and the SFO / SOM ratio.
  const std::vector<std::string> amplitudes = {"0",    "0.01", "0.02",
                                               "0.03", "0.04", "0.05"};
  const std::vector<std::string> noises = {"0.1", "0.3", "1", "3", "10"};
  const std::vector<double> noise_values = {0.1, 0.3, 1.0, 3.0, 10.0};
  HeatMap som{.title = "SOM RMSE",
              .x_label = "spring amplitude (m)",
              .y_label = "noise scale (x)",
              .value_label = "RMSE (mm)",
              .x_labels = amplitudes,
              .y_labels = noises};
  HeatMap sfo = som;
  sfo.title = "SFO RMSE";
  HeatMap ratio = som;
  ratio.title = "SFO / SOM";
  ratio.value_label = "SFO / SOM  (< 1: SFO better)";
  ratio.scale = HeatScale::kRatio;
  for (int n = 0; n < 5; ++n) {
    for (int a = 0; a < 6; ++a) {
      const double s = a * 0.01 / std::sqrt(2.0) * 1000.0 + 0.1;
      const double f = 0.2 + 0.25 * s * std::sqrt(noise_values[n]);
      const bool failed = a == 2 && n == 3;
      som.values.push_back(failed ? kNaN : s);
      sfo.values.push_back(failed ? kNaN : f);
      ratio.values.push_back(failed ? kNaN : f / s);
    }
  }
  const cv::Mat image =
      RenderHeatMaps({sfo, som, ratio}, 3, "Heat maps (synthetic data)");
  EXPECT_EQ(image.cols, 3 * 560);
  MaybeWrite(image, "plot_demo_heatmaps.png");
}

}  // namespace
}  // namespace jcsweep::report
