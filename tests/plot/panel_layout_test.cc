// Tests of plot/panel_layout.h through LayoutFigure (plot/figure.h): the
// image and panel grid, axis ranges and their pixel mapping, log and
// categorical axes, and invalid input.
#include "plot/panel_layout.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "figure_test_util.h"
#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/raster.h"

namespace jcsweep::plot {
namespace {

using test_util::HorizontalLine;
using test_util::IsInk;
using test_util::kNaN;
using test_util::LinePanel;

TEST(LayoutTest, ImageSizeIsPanelGridPlusTitleBand) {
  const Panel panel = LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  const FigureOptions options;
  const std::vector<Panel> four(4, panel);

  const cv::Mat with_title = RenderFigure(four, 3, "Title");
  EXPECT_EQ(with_title.cols, 3 * options.panel_width);
  EXPECT_EQ(with_title.rows, 2 * options.panel_height + options.title_height);
  EXPECT_EQ(with_title.type(), CV_8UC3);

  const cv::Mat no_title = RenderFigure({panel}, 1, "");
  EXPECT_EQ(no_title.size(), cv::Size(options.panel_width, options.panel_height));

  // More columns than panels: no empty cells.
  FigureOptions small;
  small.panel_width = 300;
  small.panel_height = 200;
  const cv::Mat two = RenderFigure({panel, panel}, 5, "", small);
  EXPECT_EQ(two.size(), cv::Size(600, 200));

  const FigureLayout layout = LayoutFigure(four, 3, "Title");
  EXPECT_EQ(layout.size, with_title.size());
  ASSERT_EQ(layout.panels.size(), 4u);
  EXPECT_EQ(layout.panels[3].panel_rect, cv::Rect(0, options.title_height + options.panel_height,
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
  const Panel panel = LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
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
  EXPECT_NEAR(layout.ToPixelX(10.0), 0.5 * (layout.ToPixelX(1.0) + layout.ToPixelX(100.0)), 1e-9);
  EXPECT_TRUE(std::isnan(layout.ToPixelX(0.0)));
  EXPECT_EQ(layout.x_ticks, (std::vector<double>{1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}));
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
  EXPECT_NEAR(layout.ToPixelY(std::sqrt(10.0)), layout.ToPixelY(1.0) - decade / 2.0, 1e-9);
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
  panel.bands.push_back({.x = {1.0, 2.0}, .lower = {0.0, -1.0}, .upper = {500.0, kNaN}});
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
  const Panel panel = LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid));
  EXPECT_THROW(RenderFigure({}, 1, ""), std::invalid_argument);
  EXPECT_THROW(RenderFigure({panel}, 0, ""), std::invalid_argument);
  Panel mismatched = panel;
  mismatched.series[0].y.pop_back();
  EXPECT_THROW(RenderFigure({mismatched}, 1, ""), std::invalid_argument);
  Panel bad_band = panel;
  bad_band.bands.push_back({.x = {0.0, 1.0}, .lower = {0.0}, .upper = {1.0, 2.0}});
  EXPECT_THROW(RenderFigure({bad_band}, 1, ""), std::invalid_argument);
  Panel bad_range = panel;
  bad_range.y_range = {{1.0, kNaN}};
  EXPECT_THROW(RenderFigure({bad_range}, 1, ""), std::invalid_argument);
  FigureOptions tiny;
  tiny.panel_width = 10;
  EXPECT_THROW(RenderFigure({panel}, 1, "", tiny), std::invalid_argument);
}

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
  const int below = crowded_layout.plot_rect.y + crowded_layout.plot_rect.height;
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

}  // namespace
}  // namespace jcsweep::plot
