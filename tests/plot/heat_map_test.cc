// Tests of plot/heat_map.h: cell colours on the three scales, rendered
// cells, labels, no-data hatching, concurrency, and a demo figure.
#include "plot/heat_map.h"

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
#include "plot/raster.h"

namespace jcsweep::plot {
namespace {

using test_util::Bgr;
using test_util::kNaN;
using test_util::MaxChannelDifference;
using test_util::MaybeWrite;
using test_util::SmallMap;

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

  EXPECT_THROW(HeatMapColour(HeatScale::kLog, 0.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(HeatMapColour(HeatScale::kLinear, 1.0, 1.0, 0.5), std::invalid_argument);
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
    return image.at<cv::Vec3b>(static_cast<int>(std::lround(layout.ColourBarY(value))),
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
  const cv::Vec3b swatch_pixel = image.at<cv::Vec3b>(swatch.y + swatch.height / 2, swatch.x + 1);
  EXPECT_TRUE(swatch_pixel[0] == swatch_pixel[1] && swatch_pixel[1] == swatch_pixel[2]);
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

TEST(PlotDemo, HeatMaps) {
  // RMSE over amplitude x noise with one failed cell, and the SFO / SOM ratio.
  const std::vector<std::string> amplitudes = {"0", "0.01", "0.02", "0.03", "0.04", "0.05"};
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
  const cv::Mat image = RenderHeatMaps({sfo, som, ratio}, 3, "Heat maps (synthetic data)");
  EXPECT_EQ(image.cols, 3 * 560);
  MaybeWrite(image, "plot_demo_heatmaps.png");
}

TEST(HeatMapHeaderExampleTest, RunsAsWritten) {
  const double no_data = std::nan("");
  HeatMap map{.title = "SFO RMSE",
              .x_label = "spring amplitude (m)",
              .y_label = "noise scale (x)",
              .value_label = "RMSE (mm)",
              .x_labels = {"0", "0.01", "0.02"},
              .y_labels = {"1", "10"},
              .values = {1.2, 2.3, 3.1,        // row 0 (noise 1), bottom
                         2.0, no_data, 4.4}};  // row 1 (noise 10)
  cv::Mat image = RenderHeatMaps({map}, /*columns=*/1, "Sweep");
  const HeatMapLayout layout = LayoutHeatMaps({map}, 1, "Sweep").maps[0];
  EXPECT_EQ(image.size(), cv::Size(560, 420 + 44));
  EXPECT_FALSE(layout.no_data_rect.empty());
  const cv::Rect bottom_left = layout.CellRect(0, 0);
  EXPECT_EQ(image.at<cv::Vec3b>(bottom_left.y + 2, bottom_left.x + 2),
            Bgr(HeatMapColour(HeatScale::kLinear, 1.2, 4.4, 1.2)));
}

}  // namespace
}  // namespace jcsweep::plot
