// Tests of plot/legend.h: where a panel's legend goes and what it shows.
#include "plot/legend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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
#include "plot/text.h"

namespace jcsweep::plot {
namespace {

using test_util::HorizontalLine;
using test_util::LinePanel;
using test_util::MaybeWrite;
using test_util::Render;
using test_util::Rendered;

cv::Mat White(int width, int height) { return cv::Mat(height, width, CV_8UC3, ToScalar(kWhite)); }

// The bounding box of the legend's border pixels.
cv::Rect BorderBox(const cv::Mat& plot) {
  const cv::Vec3b border(internal::kLegendBorder.b, internal::kLegendBorder.g,
                         internal::kLegendBorder.r);
  cv::Mat mask(plot.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < plot.rows; ++y) {
    for (int x = 0; x < plot.cols; ++x) {
      mask.at<std::uint8_t>(y, x) = plot.at<cv::Vec3b>(y, x) == border ? 255 : 0;
    }
  }
  return cv::boundingRect(mask);
}

TEST(LegendTest, BoxFitsItsEntriesInTheCornerAsked) {
  const Fonts fonts = MakeFonts(1.0);
  Panel panel;
  panel.series.push_back({.label = "SFO", .colour = kBlack});
  panel.series.push_back({.label = "a longer label", .colour = kBlue, .style = LineStyle::kDashed});
  panel.series.push_back({.colour = kRed});  // no label: no entry
  panel.bands.push_back({.label = "95% CI", .colour = kOrange, .opacity = 0.5});
  for (LegendPosition position : {LegendPosition::kUpperLeft, LegendPosition::kLowerRight}) {
    panel.legend_position = position;
    cv::Mat plot = White(400, 300);
    internal::DrawLegend(plot, plot.clone(), panel, fonts);
    const cv::Rect box = BorderBox(plot);
    const int sample = static_cast<int>(std::lround(40 * fonts.legend.scale / 0.45));
    const int label = MeasureText("a longer label", fonts.legend).width;
    EXPECT_EQ(box.width, fonts.pad + sample + fonts.pad + label + fonts.pad);
    const TextSize text = MeasureText("Xy", fonts.legend);
    EXPECT_EQ(box.height, fonts.pad + 3 * (text.height + text.baseline + fonts.pad / 2 + 2));
    if (position == LegendPosition::kUpperLeft) {
      EXPECT_EQ(box.tl(), cv::Point(fonts.pad, fonts.pad));
    } else {
      EXPECT_EQ(box.br(), cv::Point(400 - fonts.pad, 300 - fonts.pad));
    }
    // The band's row shows a swatch of its colour at its opacity.
    // (Third row: its centre 2.5 rows down, below half a pad and 1 px.)
    const int row_height = text.height + text.baseline + fonts.pad / 2 + 2;
    const cv::Point swatch(
        box.x + fonts.pad + sample / 2,
        static_cast<int>(std::lround(box.y + fonts.pad / 2.0 + 2.5 * row_height + 1)));
    const cv::Vec3b p = plot.at<cv::Vec3b>(swatch);
    EXPECT_NEAR(p[2], 255 * 0.5 + kOrange.r * 0.5, 2.0);
    EXPECT_NEAR(p[0], 255 * 0.5 + kOrange.b * 0.5, 2.0);
  }
}

TEST(LegendTest, OutsideRightTheLegendTakesRoomBesideThePlot) {
  // kOutsideRight: the plot area narrows by the legend's width and a pad, and the box sits
  // in that room, top-aligned with the plot area; no legend border inside the plot area.
  Panel panel = LinePanel(HorizontalLine(1.0, 11, kBlack, LineStyle::kSolid));
  panel.series[0].label = "SFO";
  panel.series.push_back(HorizontalLine(2.0, 11, kBlue, LineStyle::kDashed));
  panel.series[1].label = "a longer label";
  panel.show_legend = true;
  const Rendered inside = Render(panel);
  panel.legend_position = LegendPosition::kOutsideRight;
  const Rendered outside = Render(panel);
  MaybeWrite(outside.image, "legend_outside.png");
  const Fonts fonts = MakeFonts(1.0);
  const int width = internal::OutsideLegendWidth(panel, fonts);
  const cv::Rect& plot = outside.layout.plot_rect;
  EXPECT_EQ(plot.width, inside.layout.plot_rect.width - width);
  // The room right of the axes box (1 px around the plot area).
  const int right = plot.x + plot.width + 1;
  const cv::Rect room(right, 0, outside.image.cols - right, outside.image.rows);
  cv::Rect box = BorderBox(outside.image(room));
  box.x += right;
  EXPECT_EQ(box.x, plot.x + plot.width + fonts.pad);
  EXPECT_EQ(box.y, plot.y);
  EXPECT_EQ(box.x + box.width, plot.x + plot.width + width);
  EXPECT_EQ(BorderBox(outside.image(plot)).area(), 0);
  // The default keeps it inside.
  EXPECT_GT(BorderBox(inside.image(inside.layout.plot_rect)).area(), 0);
}

TEST(LegendTest, NothingWithoutLabelsOrRoom) {
  const Fonts fonts = MakeFonts(1.0);
  Panel panel;
  panel.series.push_back({.x = {0.0, 1.0}, .y = {0.0, 1.0}});
  cv::Mat plot = White(300, 200);
  internal::DrawLegend(plot, plot.clone(), panel, fonts);
  EXPECT_EQ(cv::norm(plot, White(300, 200), cv::NORM_INF), 0.0);
  // A labelled series in a plot area narrower than the inset: no room.
  panel.series[0].label = "label";
  cv::Mat tiny = White(6, 6);
  internal::DrawLegend(tiny, tiny.clone(), panel, fonts);
  EXPECT_EQ(cv::norm(tiny, White(6, 6), cv::NORM_INF), 0.0);
}

TEST(LegendTest, BestLegendCornerAvoidsTheData) {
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

}  // namespace
}  // namespace jcsweep::plot
