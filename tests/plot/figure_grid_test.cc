// Tests of plot/figure_grid.h: the figure's grid of cells, option checks,
// panel text metrics, and the frame drawn around a plot area.
#include "plot/figure_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {
namespace {

cv::Mat White(int width, int height) { return cv::Mat(height, width, CV_8UC3, ToScalar(kWhite)); }

TEST(LayoutGridTest, CellsTileTheFigureRowByRowUnderTheTitle) {
  FigureOptions options;
  options.panel_width = 200;
  options.panel_height = 150;
  options.title_height = 30;
  const FigureGrid grid = LayoutGrid(5, 2, "Title", options, "panels");
  EXPECT_EQ(grid.size, cv::Size(400, 3 * 150 + 30));
  EXPECT_EQ(grid.title_rect, cv::Rect(0, 0, 400, 30));
  ASSERT_EQ(grid.cells.size(), 5u);
  int area = grid.title_rect.area();
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    EXPECT_EQ(grid.cells[i], cv::Rect(static_cast<int>(i % 2) * 200,
                                      30 + static_cast<int>(i / 2) * 150, 200, 150));
    for (std::size_t j = 0; j < i; ++j) EXPECT_TRUE((grid.cells[i] & grid.cells[j]).empty());
    area += grid.cells[i].area();
  }
  EXPECT_EQ(area, grid.size.area() - 200 * 150);  // one empty cell at the end
  EXPECT_EQ(grid.fonts.pad, MakeFonts(1.0).pad);

  const FigureGrid untitled = LayoutGrid(2, 7, "", options, "panels");
  EXPECT_EQ(untitled.size, cv::Size(400, 150));
  EXPECT_TRUE(untitled.title_rect.empty());
  EXPECT_EQ(untitled.cells[1], cv::Rect(200, 0, 200, 150));
}

TEST(LayoutGridTest, RejectsNoCellsAndBadOptions) {
  try {
    LayoutGrid(0, 1, "", {}, "heat maps");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "plot: no heat maps");
  }
  EXPECT_THROW(LayoutGrid(1, 0, "", {}, "panels"), std::invalid_argument);
  for (const FigureOptions& bad :
       {FigureOptions{.panel_width = 119}, FigureOptions{.panel_height = 99},
        FigureOptions{.title_height = -1}, FigureOptions{.font_scale = 0.0},
        FigureOptions{.font_scale = 10.5}, FigureOptions{.font_scale = std::nan("")}}) {
    EXPECT_THROW(LayoutGrid(1, 1, "", bad, "panels"), std::invalid_argument);
  }
  EXPECT_NO_THROW(LayoutGrid(
      1, 1, "", FigureOptions{.panel_width = 120, .panel_height = 100, .font_scale = 10.0},
      "panels"));
}

// The columns of `image` in which any pixel is not white, as [first, last]; {-1, -1} if none.
std::pair<int, int> InkedColumns(const cv::Mat& image) {
  std::pair<int, int> out{-1, -1};
  for (int x = 0; x < image.cols; ++x) {
    for (int y = 0; y < image.rows; ++y) {
      if (image.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255)) {
        if (out.first < 0) out.first = x;
        out.second = x;
        break;
      }
    }
  }
  return out;
}

TEST(DrawFigureTitleTest, ATitleTooWideForItsBandIsDrawnSmallerToFit) {
  const Fonts fonts = MakeFonts(1.0);
  const std::string title(60, 'W');
  const int natural = MeasureText(title, fonts.figure_title).width;
  // A band half the title's width: the title stays inside it, pad to pad, centred.
  const int width = natural / 2;
  cv::Mat image = White(width, 40);
  DrawFigureTitle(image, cv::Rect(0, 0, width, 40), title, fonts);
  const auto [first, last] = InkedColumns(image);
  EXPECT_GE(first, fonts.pad - 2);
  EXPECT_LE(last, width - fonts.pad + 2);
  EXPECT_GT(last - first, width / 2);  // shrunk to fit, not to nothing
  // One that fits keeps its size: as wide as measured.
  cv::Mat wide = White(2 * natural, 40);
  DrawFigureTitle(wide, cv::Rect(0, 0, 2 * natural, 40), title, fonts);
  const auto [a, b] = InkedColumns(wide);
  EXPECT_NEAR(b - a + 1, natural, 4);
}

TEST(MeasurePanelTextTest, LinesAreTheFontsHeightsPlusDescenders) {
  const Fonts fonts = MakeFonts(1.0);
  const PanelText untitled = MeasurePanelText("", fonts);
  const PanelText titled = MeasurePanelText("A title", fonts);
  const TextSize title = MeasureText("Any", fonts.panel_title);
  EXPECT_EQ(untitled.title_band, 2 * fonts.pad);
  EXPECT_EQ(titled.title_band, 2 * fonts.pad + title.height + title.baseline);
  const TextSize tick = MeasureText("7", fonts.tick);
  EXPECT_EQ(titled.tick_height, tick.height);
  EXPECT_EQ(titled.tick_line, tick.height + tick.baseline);
  const TextSize label = MeasureText("t (s)", fonts.label);
  EXPECT_EQ(titled.label_line, label.height + label.baseline);
}

TEST(DrawBoxAroundTest, DrawsOnePixelOutsideTheRect) {
  cv::Mat image = White(40, 30);
  const cv::Rect rect(10, 5, 20, 15);
  DrawBoxAround(image, rect);
  const cv::Vec3b axis(kAxisColour.b, kAxisColour.g, kAxisColour.r);
  for (int x = 9; x <= 30; ++x) {
    EXPECT_EQ(image.at<cv::Vec3b>(4, x), axis) << x;
    EXPECT_EQ(image.at<cv::Vec3b>(20, x), axis) << x;
  }
  for (int y = 4; y <= 20; ++y) {
    EXPECT_EQ(image.at<cv::Vec3b>(y, 9), axis) << y;
    EXPECT_EQ(image.at<cv::Vec3b>(y, 30), axis) << y;
  }
  // Inside untouched.
  EXPECT_EQ(cv::countNonZero(image(rect).reshape(1) != 255), 0);
}

TEST(DrawTickTest, MarksAndLabelsSitOutsideTheAxes) {
  const Fonts fonts = MakeFonts(1.0);
  cv::Mat image = White(200, 120);
  DrawXTick(image, 100, 40, "12", false, fonts);
  const cv::Vec3b axis(kAxisColour.b, kAxisColour.g, kAxisColour.r);
  for (int y = 40; y <= 40 + fonts.tick_length; ++y) EXPECT_EQ(image.at<cv::Vec3b>(y, 100), axis);
  EXPECT_EQ(image.at<cv::Vec3b>(39, 100), cv::Vec3b(255, 255, 255));
  // The label's ink starts below the tick and is centred on it.
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat label_ink = grey(cv::Rect(0, 41 + fonts.tick_length, 200, 60)) < 128;
  const cv::Rect label = cv::boundingRect(label_ink);
  EXPECT_NEAR(label.x + label.width / 2.0, 100.5, 2.0);
  EXPECT_NEAR(label.y, fonts.pad / 2.0, 3.0);

  cv::Mat left = White(200, 120);
  DrawYTick(left, 60, 150, "0.5", fonts);
  for (int x = 150 - fonts.tick_length; x <= 150; ++x) EXPECT_EQ(left.at<cv::Vec3b>(60, x), axis);
  cv::cvtColor(left, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect y_label =
      cv::boundingRect(grey(cv::Rect(0, 0, 150 - fonts.tick_length, 120)) < 128);
  EXPECT_NEAR(y_label.x + y_label.width, 150 - fonts.tick_length - fonts.pad / 2.0, 2.0);
  EXPECT_NEAR(y_label.y + y_label.height / 2.0, 60.5, 2.0);
}

TEST(DrawAxisLabelsTest, XLabelAtTheBottomAndYLabelUpTheLeftEdge) {
  const Fonts fonts = MakeFonts(1.0);
  cv::Mat image = White(300, 200);
  const cv::Rect cell(0, 0, 300, 200);
  DrawAxisLabels(image, cell, "t (s)", 170.0, "X (mm)", 90.0, fonts);
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  const cv::Rect x_label = cv::boundingRect(grey(cv::Rect(60, 150, 240, 50)) < 128);
  EXPECT_NEAR(60 + x_label.x + x_label.width / 2.0, 170.0, 2.0);
  EXPECT_GE(150 + x_label.y + x_label.height, 200 - fonts.pad);  // near the bottom
  const cv::Rect y_label = cv::boundingRect(grey(cv::Rect(0, 0, 40, 200)) < 128);
  EXPECT_GT(y_label.height, y_label.width);  // reads upwards
  EXPECT_NEAR(y_label.y + y_label.height / 2.0, 90.0, 3.0);
  EXPECT_GE(y_label.x, fonts.pad - 2);
  // Empty labels draw nothing.
  cv::Mat blank = White(300, 200);
  DrawAxisLabels(blank, cell, "", 170.0, "", 90.0, fonts);
  EXPECT_EQ(cv::norm(blank, White(300, 200), cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace jcsweep::plot::internal
