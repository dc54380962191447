// Tests of plot/figure.h: rendering line-plot figures (lines, dashes, gaps,
// log axes, bands, concurrency, OpenCV run serially) and a demo figure.
#include "plot/figure.h"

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
#include "plot/png.h"
#include "plot/raster.h"

namespace jcsweep::plot {
namespace {

using test_util::ColumnHas;
using test_util::HorizontalLine;
using test_util::IsInk;
using test_util::IsRed;
using test_util::kInf;
using test_util::kNaN;
using test_util::LinePanel;
using test_util::Linspace;
using test_util::MaybeWrite;
using test_util::Render;
using test_util::Rendered;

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
    for (int x = 0; x < image.cols; ++x) stray += IsRed(image.at<cv::Vec3b>(y, x));
  }
  EXPECT_EQ(stray, 0);
}

// Columns along a horizontal line at row where no ink is near the line.
int GapColumns(const Rendered& rendered, double x_from, double x_to, double row) {
  const int x0 = static_cast<int>(std::lround(rendered.layout.ToPixelX(x_from)));
  const int x1 = static_cast<int>(std::lround(rendered.layout.ToPixelX(x_to)));
  int gaps = 0;
  for (int x = x0; x <= x1; ++x) {
    gaps += !ColumnHas(rendered.image, x, row, 3, IsInk);
  }
  return gaps;
}

// Number of separate ink runs along the line.
int InkRuns(const Rendered& rendered, double x_from, double x_to, double row) {
  const int x0 = static_cast<int>(std::lround(rendered.layout.ToPixelX(x_from)));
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
  for (LineStyle style :
       {LineStyle::kSolid, LineStyle::kDashed, LineStyle::kDotted, LineStyle::kDashDot}) {
    SCOPED_TRACE(static_cast<int>(style));
    // 2,500 points: many per pixel, so the pattern must run across vertices.
    Panel panel = LinePanel(HorizontalLine(1.0, 2500, kBlack, style));
    panel.y_range = {{0.0, 2.0}};
    const Rendered rendered = Render(panel);
    const double row = rendered.layout.ToPixelY(1.0);
    const int gaps = GapColumns(rendered, 0.5, 9.5, row);
    const int columns =
        static_cast<int>(rendered.layout.ToPixelX(9.5) - rendered.layout.ToPixelX(0.5));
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
    // Named references, not a structured binding: Clang 14 (the asan build)
    // cannot capture one in a lambda.
    const Rendered rendered = Render(panel);
    const cv::Mat& image = rendered.image;
    const PanelLayout& layout = rendered.layout;
    const double row = layout.ToPixelY(1.0);
    const auto red_at = [&](double x) {
      return ColumnHas(image, static_cast<int>(std::lround(layout.ToPixelX(x))), row, 3, IsRed);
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
    const Rendered rendered = Render(panel);
    const cv::Mat& image = rendered.image;
    const PanelLayout& layout = rendered.layout;
    const double row = layout.ToPixelY(10.0);
    // 10 sits halfway up the two decades.
    ASSERT_NEAR(row, layout.plot_rect.y + (layout.plot_rect.height - 1) / 2.0, 1e-9);
    const auto red_at = [&](double x) {
      return ColumnHas(image, static_cast<int>(std::lround(layout.ToPixelX(x))), row, 3, IsRed);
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
  const Rendered rendered = Render(panel);
  const cv::Mat& image = rendered.image;
  const PanelLayout& layout = rendered.layout;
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
  const Rendered rendered = Render(panel);
  const cv::Mat& image = rendered.image;
  const PanelLayout& layout = rendered.layout;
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
  const Rendered rendered = Render(panel);
  const cv::Mat& image = rendered.image;
  const PanelLayout& layout = rendered.layout;
  const auto pixel = [&](double x, double y) {
    return image.at<cv::Vec3b>(static_cast<int>(std::lround(layout.ToPixelY(y))),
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
    threads.emplace_back([&panels, &result] { result = RenderFigure(panels, 3, "Concurrent"); });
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
  RenderFigure({LinePanel(HorizontalLine(1.0, 11, kRed, LineStyle::kSolid))}, 1, "Serial");
  EXPECT_EQ(cv::getNumThreads(), 1);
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
      som[c][i] =
          centre[c] + (c == 0 ? -12.0 : 20.0) * decay * std::cos(0.8 * t[i]) + 1.0 * noise(2 + c);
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
    Panel panel{
        .title = names[c] + " component", .x_label = "t (s)", .y_label = names[c] + " (mm)"};
    if (c == 2) panel.title = "Error norm";
    panel.series.push_back(
        {.label = "truth", .x = t, .y = truth[c], .colour = kRed, .style = LineStyle::kDashed});
    panel.series.push_back(
        {.label = "SFO", .x = t, .y = sfo[c], .colour = kBlack, .style = LineStyle::kDotted});
    panel.series.push_back(
        {.label = "SOM", .x = t, .y = som[c], .colour = kBlue, .style = LineStyle::kDashDot});
    panels.push_back(std::move(panel));
  }
  const cv::Mat time_figure = RenderFigure(panels, 3, "Joint-centre estimates against time");
  EXPECT_EQ(time_figure.size(), cv::Size(3 * 560, 420 + 44));
  MaybeWrite(time_figure, "plot_demo_time.png");

  // RMSE against noise level, one line per method with a 95 % band.
  const std::vector<double> sigma = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1};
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
      const double rmse = (method == 0 ? 2.0 : 3.5) + (method == 0 ? 150 : 90) * s;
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
  const cv::Mat sweep_figure = RenderFigure({sweep, sweep_log}, 2, "Noise sweep (synthetic data)");
  MaybeWrite(sweep_figure, "plot_demo_sweep.png");
}

TEST(FigureHeaderExampleTest, RunsAsWritten) {
  const std::vector<double> t = Linspace(0.0, 10.0, 1001);
  std::vector<double> x_true;
  std::vector<double> x_sfo;
  for (double ti : t) {
    x_true.push_back(40.0);
    x_sfo.push_back(40.0 + 5.0 * std::exp(-ti));
  }
  Panel panel{.title = "X component", .x_label = "t (s)", .y_label = "X (mm)"};
  panel.series.push_back(
      {.label = "truth", .x = t, .y = x_true, .colour = kRed, .style = LineStyle::kDashed});
  panel.series.push_back(
      {.label = "SFO", .x = t, .y = x_sfo, .colour = kBlack, .style = LineStyle::kDotted});
  cv::Mat image = RenderFigure({panel}, /*columns=*/1, "Joint centre");
  std::vector<unsigned char> png = EncodePng(image);  // caller writes it
  const FigureOptions options;
  EXPECT_EQ(image.size(),
            cv::Size(options.panel_width, options.panel_height + options.title_height));
  EXPECT_GT(png.size(), 1000u);
}

}  // namespace
}  // namespace jcsweep::plot
