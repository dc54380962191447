#include "report/sweep_plots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/heat_map.h"
#include "plot/legend.h"
#include "plot/png.h"
#include "score/stats.h"

namespace jcsweep::report {

using plot::Band;
using plot::Colour;
using plot::HeatMapColour;
using plot::HeatScale;
using plot::kBluishGreen;
using plot::kGrey;
using plot::kNoDataColour;
using plot::kSkyBlue;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SweepAxis NumericAxis(const std::string& name, std::vector<double> values) {
  SweepAxis axis{.name = name, .values = std::move(values)};
  for (double v : axis.values) {
    std::ostringstream label;
    label << v;  // shortest form, as a sweep spec writes it: "0.1", "10"
    axis.labels.push_back(label.str());
  }
  return axis;
}

// One ok observation per grid point of axes, with RMSEs from rmse(index).
std::vector<SweepObservation> FullGrid(const std::vector<SweepAxis>& axes) {
  std::vector<SweepObservation> observations;
  std::vector<int> index(axes.size(), 0);
  while (true) {
    observations.push_back({.value_index = index,
                            .sfo_rmse_mm = 1.0,
                            .sfo_unfiltered_rmse_mm = 2.0,
                            .som_rmse_mm = 3.0});
    std::size_t a = 0;
    for (; a < axes.size(); ++a) {
      if (++index[a] < static_cast<int>(axes[a].values.size())) break;
      index[a] = 0;
    }
    if (a == axes.size()) break;
  }
  return observations;
}

std::vector<std::string> Names(const std::vector<SweepFigure>& figures) {
  std::vector<std::string> names;
  for (const SweepFigure& figure : figures) {
    names.push_back(figure.file_name);
    EXPECT_FALSE(figure.image.empty()) << figure.file_name;
    EXPECT_EQ(figure.image.type(), CV_8UC3) << figure.file_name;
  }
  return names;
}

TEST(SweepPlotsTest, OneLinePlotPerAxisAndOneHeatMapFigurePerPair) {
  const SweepAxis amplitude = NumericAxis("spring_amplitude_m", {0.0, 0.01, 0.02});
  const SweepAxis noise = NumericAxis("noise_scale", {0.1, 1.0, 10.0});
  const SweepAxis rate = NumericAxis("sample_rate_hz", {50.0, 100.0});

  EXPECT_TRUE(RenderSweepFigures({}, {}, "empty").empty());

  const auto one = RenderSweepFigures({amplitude}, FullGrid({amplitude}), "one");
  EXPECT_EQ(Names(one), (std::vector<std::string>{"rmse_vs_spring_amplitude_m.png"}));
  EXPECT_EQ(one[0].panels.size(), 1u);
  EXPECT_TRUE(one[0].heat_maps.empty());

  const auto two = RenderSweepFigures({amplitude, noise}, FullGrid({amplitude, noise}), "two");
  EXPECT_EQ(Names(two),
            (std::vector<std::string>{"rmse_vs_spring_amplitude_m.png", "rmse_vs_noise_scale.png",
                                      "heatmap_spring_amplitude_m_noise_scale.png"}));
  EXPECT_EQ(two[2].heat_maps.size(), 4u);
  EXPECT_TRUE(two[2].panels.empty());

  const std::vector<SweepAxis> axes = {amplitude, noise, rate};
  const auto three = RenderSweepFigures(axes, FullGrid(axes), "three");
  EXPECT_EQ(Names(three),
            (std::vector<std::string>{"rmse_vs_spring_amplitude_m.png", "rmse_vs_noise_scale.png",
                                      "rmse_vs_sample_rate_hz.png",
                                      "heatmap_spring_amplitude_m_noise_scale.png",
                                      "heatmap_spring_amplitude_m_sample_rate_hz.png",
                                      "heatmap_noise_scale_sample_rate_hz.png"}));
}

TEST(SweepPlotsTest, RejectsMalformedInput) {
  const SweepAxis axis = NumericAxis("noise_scale", {0.1, 1.0});
  SweepAxis mismatched = axis;
  mismatched.labels.pop_back();
  EXPECT_THROW(RenderSweepFigures({mismatched}, {}, "x"), std::invalid_argument);
  EXPECT_THROW(RenderSweepFigures({axis}, {{.value_index = {2}}}, "x"), std::invalid_argument);
  EXPECT_THROW(RenderSweepFigures({axis}, {{.value_index = {0, 0}}}, "x"), std::invalid_argument);
  EXPECT_THROW(RenderSweepFigures({axis}, {{.value_index = {-1}}}, "x"), std::invalid_argument);
}

TEST(SweepPlotsTest, AxisTitleSpellsOutTheUnit) {
  EXPECT_EQ(AxisTitle("spring_amplitude_m"), "spring amplitude (m)");
  EXPECT_EQ(AxisTitle("noise_scale"), "noise scale (x)");
  EXPECT_EQ(AxisTitle("sample_rate_hz"), "sample rate (Hz)");
  EXPECT_EQ(AxisTitle("rotation_amplitude_deg"), "rotation amplitude (deg)");
  EXPECT_EQ(AxisTitle("case"), "case");
  EXPECT_EQ(AxisTitle("window_ms"), "window (ms)");
  EXPECT_EQ(AxisTitle("duration_s"), "duration (s)");
  EXPECT_EQ(AxisTitle("gyro_bias_deg_s"), "gyro bias (deg/s)");
  EXPECT_EQ(AxisTitle("filter_order"), "filter order");
}

bool IsDark(const cv::Vec3b& p) { return p[0] < 70 && p[1] < 70 && p[2] < 70; }

// Band tint (or line) over the white / light-grid background.
bool IsTinted(const cv::Vec3b& p) { return p[0] < 225 || p[1] < 225 || p[2] < 225; }

TEST(SweepPlotsTest, LinePlotMarksTheMeanAndShadesItsConfidenceInterval) {
  const SweepAxis axis = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  // Each axis value: SFO 10, 12, 14 (mean 12, sd 2), SOM and unfiltered SFO
  // far above, so nothing else is drawn near SFO.
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    for (double sfo : {10.0, 12.0, 14.0}) {
      observations.push_back({.value_index = {i},
                              .sfo_rmse_mm = sfo,
                              .sfo_unfiltered_rmse_mm = sfo + 48.0,
                              .som_rmse_mm = sfo + 28.0});
    }
  }
  // A failed run must not count.
  observations.push_back({.value_index = {1},
                          .ok = false,
                          .sfo_rmse_mm = 1000.0,
                          .sfo_unfiltered_rmse_mm = 1000.0,
                          .som_rmse_mm = 1000.0});
  const auto figures = RenderSweepFigures({axis}, observations, "rate");
  ASSERT_EQ(figures.size(), 1u);
  const cv::Mat& image = figures[0].image;
  ASSERT_EQ(figures[0].panels.size(), 1u);
  const PanelLayout& layout = figures[0].panels[0];
  EXPECT_FALSE(layout.log_x);  // 50..150 spans a factor 3 only

  const double mean = 12.0;
  const double half_width = score::ConfidenceHalfWidth95(2.0, 3);
  ASSERT_NEAR(half_width, 4.303 * 2.0 / std::sqrt(3.0), 0.01);

  // The SFO marker at the middle value sits on the mean's row.
  const int x = static_cast<int>(std::lround(layout.ToPixelX(100.0)));
  const int y = static_cast<int>(std::lround(layout.ToPixelY(mean)));
  EXPECT_TRUE(IsDark(image.at<cv::Vec3b>(y, x)));
  for (int dy : {-3, 3}) {
    EXPECT_TRUE(IsDark(image.at<cv::Vec3b>(y + dy, x))) << dy;  // marker
  }
  // Nothing dark at the mean +- 3 (the marker is 9 px across).
  for (double v : {mean - 3.0, mean + 3.0}) {
    const int row = static_cast<int>(std::lround(layout.ToPixelY(v)));
    ASSERT_GT(std::abs(row - y), 8);
    EXPECT_FALSE(IsDark(image.at<cv::Vec3b>(row, x))) << v;
  }

  // Scanning a column next to the marker over the SFO region, the tinted
  // rows run from mean + half_width down to mean - half_width.
  const int column = x + 20;
  ASSERT_EQ(image.at<cv::Vec3b>(layout.plot_rect.y + 2, column),
            cv::Vec3b(255, 255, 255));  // not a grid line
  const int from = static_cast<int>(std::lround(layout.ToPixelY(25.0)));
  const int to = static_cast<int>(std::lround(layout.ToPixelY(0.5)));
  int first = -1;
  int last = -1;
  for (int row = from; row <= to; ++row) {
    if (IsTinted(image.at<cv::Vec3b>(row, column))) {
      if (first < 0) first = row;
      last = row;
    }
  }
  EXPECT_NEAR(first, layout.ToPixelY(mean + half_width), 2.0);
  EXPECT_NEAR(last, layout.ToPixelY(mean - half_width), 2.0);
}

TEST(SweepPlotsTest, FurtherMethodsGetTheirOwnLineAndHeatMap) {
  const SweepAxis a = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  const SweepAxis b = NumericAxis("noise_scale", {1.0, 2.0});
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      observations.push_back({.value_index = {i, j},
                              .sfo_rmse_mm = 40.0,
                              .sfo_unfiltered_rmse_mm = 60.0,
                              .som_rmse_mm = 50.0,
                              .further_rmse_mm = {5.0}});
    }
  }
  const auto figures = RenderSweepFigures({a, b}, observations, "further", {"batch"});
  ASSERT_EQ(figures.size(), 3u);
  // The further method's marker (a bluish-green cross, the first further
  // style) at 5 mm, where no paper method is drawn.
  const PanelLayout& layout = figures[0].panels[0];
  const cv::Vec3b p =
      figures[0].image.at<cv::Vec3b>(static_cast<int>(std::lround(layout.ToPixelY(5.0))),
                                     static_cast<int>(std::lround(layout.ToPixelX(100.0))));
  EXPECT_EQ(p, cv::Vec3b(kBluishGreen.b, kBluishGreen.g, kBluishGreen.r));
  // Heat maps: SFO, SOM, SFO unfiltered, batch and the ratio.
  ASSERT_EQ(figures[2].heat_maps.size(), 5u);
  EXPECT_EQ(figures[2].heat_maps[3].lo, 5.0);  // the shared range includes batch
  EXPECT_EQ(figures[2].heat_maps[0].lo, 5.0);
  // Without labels, the further values are ignored: the paper's four maps.
  EXPECT_EQ(RenderSweepFigures({a, b}, observations, "paper")[2].heat_maps.size(), 4u);
}

// Whether a pixel of the figure's red lies within `reach` px across of (x, y).
bool RedNear(const cv::Mat& image, double x, double y, int reach) {
  const cv::Vec3b red(plot::kRed.b, plot::kRed.g, plot::kRed.r);
  const int cx = static_cast<int>(std::lround(x));
  const int cy = static_cast<int>(std::lround(y));
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      if (image.at<cv::Vec3b>(cy + dy, cx + dx) == red) return true;
    }
  }
  return false;
}

TEST(SweepPlotsTest, CoverageIsDrawnAgainstEachAxisWithTheNominalLine) {
  // SOM states intervals (coverage 0.9 and 1.0 at noise 1, mean 0.95; 0.5 and 0.7 at noise 3,
  // mean 0.6), batch too (0.8 everywhere), SFO and unfiltered SFO do not (NaN).
  const SweepAxis axis = NumericAxis("noise_scale", {1.0, 3.0});
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 2; ++i) {
    for (double som : i == 0 ? std::vector<double>{0.9, 1.0} : std::vector<double>{0.5, 0.7}) {
      observations.push_back({.value_index = {i},
                              .sfo_rmse_mm = 5.0,
                              .sfo_unfiltered_rmse_mm = 9.0,
                              .som_rmse_mm = 20.0,
                              .further_rmse_mm = {1.0},
                              .coverage95 = {kNaN, som, kNaN, 0.8}});
    }
  }
  const auto figures = RenderSweepFigures({axis}, observations, "cov", {"batch"});
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].file_name, "rmse_vs_noise_scale.png");
  EXPECT_EQ(figures[1].file_name, "coverage_vs_noise_scale.png");
  const cv::Mat& image = figures[1].image;
  const PanelLayout& layout = figures[1].panels.at(0);
  auto colour_at = [&](double x, double y) {
    return image.at<cv::Vec3b>(static_cast<int>(std::lround(layout.ToPixelY(y))),
                               static_cast<int>(std::lround(layout.ToPixelX(x))));
  };
  // SOM's markers (blue squares) at its means, batch's (bluish-green crosses) at 0.8.
  const cv::Vec3b blue(plot::kBlue.b, plot::kBlue.g, plot::kBlue.r);
  EXPECT_EQ(colour_at(3.0, 0.6), blue);
  EXPECT_EQ(colour_at(3.0, 0.8), cv::Vec3b(kBluishGreen.b, kBluishGreen.g, kBluishGreen.r));
  // The nominal line, red, at 0.95 across the axis (the legend sits in a corner).
  EXPECT_TRUE(RedNear(image, layout.ToPixelX(2.0), layout.ToPixelY(0.95), 2));
  EXPECT_FALSE(RedNear(image, layout.ToPixelX(2.0), layout.ToPixelY(0.4), 2));
  // The axis runs from 0 to just above 1.
  EXPECT_NEAR(layout.ToPixelY(0.0), layout.plot_rect.y + layout.plot_rect.height, 1.5);
  // Without any coverage, no coverage figure.
  for (SweepObservation& o : observations) o.coverage95.clear();
  EXPECT_EQ(RenderSweepFigures({axis}, observations, "cov", {"batch"}).size(), 1u);
}

TEST(SweepPlotsTest, TheConfoundedStaIsDrawnAtItsMeanWhenKnown) {
  const SweepAxis axis = NumericAxis("wobble_radial_gain", {0.0, 0.1, 0.2});
  // At value i the confounded STA is 2 + 4i and 6 + 4i mm (mean 4 + 4i), under every method.
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    for (double c : {2.0, 6.0}) {
      observations.push_back({.value_index = {i},
                              .sfo_rmse_mm = 40.0,
                              .sfo_unfiltered_rmse_mm = 60.0,
                              .som_rmse_mm = 50.0,
                              .sta_confounded_mm = c + 4.0 * i});
    }
  }
  // A failed run's value does not count.
  observations.push_back({.value_index = {0}, .ok = false, .sta_confounded_mm = 30.0});
  const auto figures = RenderSweepFigures({axis}, observations, "confounded");
  if (const char* dir = std::getenv("JCSWEEP_PLOT_DEMO_DIR")) {
    const std::vector<unsigned char> png = EncodePng(figures[0].image);
    std::ofstream(std::string(dir) + "/confounded.png", std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  }
  const PanelLayout& layout = figures[0].panels[0];
  const cv::Mat& image = figures[0].image;
  // The dashed line passes the grid values at their means (a dash within 8 px), not 2.5 mm
  // higher; at 0.2 the legend (lower right, over the least data) covers it.
  for (int i = 0; i < 2; ++i) {
    const double x = layout.ToPixelX(0.1 * i);
    EXPECT_TRUE(RedNear(image, x + 8, layout.ToPixelY(4.0 + 4.0 * i), 8)) << i;
    EXPECT_FALSE(RedNear(image, x, layout.ToPixelY(4.0 + 4.0 * i + 2.5), 2)) << i;
  }
  // Without the values, no such line.
  for (SweepObservation& o : observations) o.sta_confounded_mm = kNaN;
  const auto plain = RenderSweepFigures({axis}, observations, "plain");
  const cv::Mat plot = plain[0].image(plain[0].panels[0].plot_rect);
  const cv::Vec3b red(plot::kRed.b, plot::kRed.g, plot::kRed.r);
  EXPECT_EQ(std::count(plot.begin<cv::Vec3b>(), plot.end<cv::Vec3b>(), red), 0);
}

TEST(SweepPlotsTest, AConfoundAtRoundingLevelIsNotDrawn) {
  // STA-free runs give sta_confounded_mm of about 1e-13 mm (rounding). Methods from 0.1 to
  // 100 mm take a log axis; a level drawn at 1e-13 would stretch it twelve decades down. It
  // is left out: the axis ends above 1e-3 mm, and the other values' levels are drawn.
  const SweepAxis axis = NumericAxis("wobble_radial_gain", {0.0, 0.1, 0.2});
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    observations.push_back({.value_index = {i},
                            .sfo_rmse_mm = 0.1,
                            .sfo_unfiltered_rmse_mm = 100.0,
                            .som_rmse_mm = 50.0,
                            .sta_confounded_mm = i == 0 ? 1e-13 : 4.0 * i});
  }
  const auto figures = RenderSweepFigures({axis}, observations, "floor");
  const PanelLayout& layout = figures[0].panels[0];
  const cv::Rect& rect = layout.plot_rect;
  EXPECT_GT(layout.ToPixelY(1e-3), rect.y + rect.height);  // below the data area
  EXPECT_TRUE(RedNear(figures[0].image, layout.ToPixelX(0.1) + 8, layout.ToPixelY(4.0), 8));
}

TEST(SweepPlotsTest, NineMethodsLookDistinct) {
  // SFO 10, SOM 20, unfiltered SFO 30, six further methods at 40 .. 90 mm:
  // a 9x span, linear, each method on its own row.
  const SweepAxis axis = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  const std::vector<std::string> further = {"f1", "f2", "f3", "f4", "f5", "f6"};
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    observations.push_back({.value_index = {i},
                            .sfo_rmse_mm = 10.0,
                            .sfo_unfiltered_rmse_mm = 30.0,
                            .som_rmse_mm = 20.0,
                            .further_rmse_mm = {40, 50, 60, 70, 80, 90}});
  }
  const auto figures = RenderSweepFigures({axis}, observations, "nine", further);
  const cv::Mat& image = figures.at(0).image;
  const PanelLayout& layout = figures.at(0).panels.at(0);
  ASSERT_FALSE(layout.log_y);
  const int x = static_cast<int>(std::lround(layout.ToPixelX(100.0)));
  const auto row = [&](double y) { return static_cast<int>(std::lround(layout.ToPixelY(y))); };
  // The eighth method is sky blue, not a repeat of SFO.
  EXPECT_EQ(image.at<cv::Vec3b>(row(80.0), x), cv::Vec3b(kSkyBlue.b, kSkyBlue.g, kSkyBlue.r));
  // The ninth repeats SFO's black, but dotted: between the grid values its
  // row has light gaps where SFO's solid line has none.
  EXPECT_TRUE(IsDark(image.at<cv::Vec3b>(row(90.0), x)));
  const auto is_light = [](const cv::Vec3b& p) { return p[0] > 180 && p[1] > 180 && p[2] > 180; };
  const int from = static_cast<int>(std::lround(layout.ToPixelX(105.0)));
  const int to = static_cast<int>(std::lround(layout.ToPixelX(120.0)));
  int sfo_light = 0;
  int ninth_light = 0;
  int ninth_dark = 0;
  for (int column = from; column <= to; ++column) {
    sfo_light += is_light(image.at<cv::Vec3b>(row(10.0), column));
    ninth_light += is_light(image.at<cv::Vec3b>(row(90.0), column));
    ninth_dark += IsDark(image.at<cv::Vec3b>(row(90.0), column));
  }
  ASSERT_GT(to - from, 50);
  EXPECT_EQ(sfo_light, 0);
  EXPECT_GT(ninth_light, 0.15 * (to - from + 1));
  EXPECT_GT(ninth_dark, 0.15 * (to - from + 1));
}

TEST(SweepPlotsTest, PastNineCurvesTheLegendGoesBesideThePlot) {
  // Twelve methods (as a two-sensor sweep has): the legend leaves the plot area for the room
  // right of it, and the figure widens for it (960 px against 760); nine stay inside.
  const SweepAxis axis = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  const auto figure = [&](int further) {
    std::vector<std::string> names;
    std::vector<double> rmse;
    for (int m = 0; m < further; ++m) {
      names.push_back("f" + std::to_string(m));
      rmse.push_back(40.0 + 10.0 * m);
    }
    std::vector<SweepObservation> observations;
    for (int i = 0; i < 3; ++i) {
      observations.push_back({.value_index = {i},
                              .sfo_rmse_mm = 10.0,
                              .sfo_unfiltered_rmse_mm = 30.0,
                              .som_rmse_mm = 20.0,
                              .further_rmse_mm = rmse});
    }
    return RenderSweepFigures({axis}, observations, "many", names).at(0);
  };
  const cv::Vec3b border(plot::internal::kLegendBorder.b, plot::internal::kLegendBorder.g,
                         plot::internal::kLegendBorder.r);
  const auto border_pixels = [&](const cv::Mat& image) {
    return std::count(image.begin<cv::Vec3b>(), image.end<cv::Vec3b>(), border);
  };
  const SweepFigure twelve = figure(9), nine = figure(6);
  EXPECT_EQ(twelve.image.cols, 960);
  EXPECT_EQ(nine.image.cols, 760);
  // The box's border is some 700 px of the border grey; lines drawn through a plot area
  // leave a few dozen of that grey by antialiasing.
  const cv::Rect& plot = twelve.panels.at(0).plot_rect;
  const int right = plot.x + plot.width + 1;
  const cv::Rect room(right, plot.y, twelve.image.cols - right, plot.height);
  EXPECT_GT(border_pixels(twelve.image(room)), 500);
  EXPECT_LT(border_pixels(twelve.image(plot)), 100);
  EXPECT_GT(border_pixels(nine.image(nine.panels.at(0).plot_rect)), 500);
}

TEST(SweepPlotsTest, WideNumericAxesAreLogAndCaseAxesCategorical) {
  const SweepAxis noise = NumericAxis("noise_scale", {0.1, 1.0, 10.0});
  const SweepAxis cases{
      .name = "case", .labels = {"slow", "medium", "fast"}, .values = std::vector<double>(3, kNaN)};
  const std::vector<SweepAxis> axes = {noise, cases};
  const auto figures = RenderSweepFigures(axes, FullGrid(axes), "mixed");
  ASSERT_EQ(figures.size(), 3u);
  EXPECT_TRUE(figures[0].panels.at(0).log_x);
  const PanelLayout& categorical = figures[1].panels.at(0);
  EXPECT_FALSE(categorical.log_x);
  EXPECT_EQ(categorical.x_ticks, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(categorical.x_min, -0.5);
  EXPECT_DOUBLE_EQ(categorical.x_max, 2.5);
}

// One observation per value of a three-value axis with these RMSEs, so the
// plotted means are exactly them (and the CI bands absent).
struct MethodMeans {
  std::vector<double> sfo, som, unfiltered;
  std::vector<double> further = {};  // one further method, if non-empty
};

SweepFigure RateLinePlot(const MethodMeans& means) {
  const SweepAxis axis = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 3; ++i) {
    SweepObservation observation{.value_index = {i},
                                 .sfo_rmse_mm = means.sfo[i],
                                 .sfo_unfiltered_rmse_mm = means.unfiltered[i],
                                 .som_rmse_mm = means.som[i]};
    if (!means.further.empty()) observation.further_rmse_mm = {means.further[i]};
    observations.push_back(observation);
  }
  std::vector<std::string> further;
  if (!means.further.empty()) further = {"batch"};
  auto figures = RenderSweepFigures({axis}, observations, "span", further);
  EXPECT_EQ(figures.size(), 1u);
  EXPECT_EQ(figures.at(0).panels.size(), 1u);
  return figures.at(0);
}

TEST(SweepPlotsTest, RmseAxisIsLogExactlyWhenTheMeansSpanAFactorOf20) {
  // Exactly 20 (SOM 20 over SFO 1): log.
  {
    const SweepFigure figure =
        RateLinePlot({.sfo = {1, 1, 1}, .som = {20, 20, 20}, .unfiltered = {5, 5, 5}});
    const PanelLayout& layout = figure.panels[0];
    EXPECT_TRUE(layout.log_y);
    EXPECT_FALSE(layout.log_x);
    // The means plus a margin of 4 % of the 1.3 decades on each side.
    const double margin = std::pow(20.0, 0.04);
    EXPECT_NEAR(layout.y_min, 1.0 / margin, 1e-12);
    EXPECT_NEAR(layout.y_max, 20.0 * margin, 1e-12);
    EXPECT_EQ(layout.y_ticks, (std::vector<double>{1.0, 2.0, 5.0, 10.0, 20.0}));
    // The markers sit on their means, on the log mapping: SFO black at 1,
    // unfiltered SFO grey at 5, which is 54 % of the way from 1 to 20 on a
    // log axis (a linear one would put it at 21 %, ~100 px lower).
    const int x = static_cast<int>(std::lround(layout.ToPixelX(100.0)));
    const auto row = [&](double y) { return static_cast<int>(std::lround(layout.ToPixelY(y))); };
    EXPECT_TRUE(IsDark(figure.image.at<cv::Vec3b>(row(1.0), x)));
    EXPECT_EQ(figure.image.at<cv::Vec3b>(row(5.0), x), cv::Vec3b(kGrey.b, kGrey.g, kGrey.r));
    EXPECT_NEAR((row(1.0) - row(5.0)) / (layout.ToPixelY(1.0) - layout.ToPixelY(20.0)),
                std::log10(5.0) / std::log10(20.0), 0.01);
  }
  // 19.9: linear from zero, as before.
  {
    const SweepFigure figure =
        RateLinePlot({.sfo = {1, 1, 1}, .som = {19.9, 19.9, 19.9}, .unfiltered = {5, 5, 5}});
    const PanelLayout& layout = figure.panels[0];
    EXPECT_FALSE(layout.log_y);
    EXPECT_DOUBLE_EQ(layout.y_min, 0.0);
    EXPECT_DOUBLE_EQ(layout.y_max, 1.06 * 19.9);
  }
  // The span is over all methods and grid values: SFO alone goes 2 -> 50
  // along the axis, every method on its own grid value spans less than 20.
  {
    const SweepFigure figure =
        RateLinePlot({.sfo = {2, 10, 50}, .som = {3, 12, 40}, .unfiltered = {4, 14, 45}});
    EXPECT_TRUE(figure.panels[0].log_y);
  }
  // A further method counts: SFO 40 .. unfiltered 60 with batch at 2.5 (24x).
  {
    const SweepFigure figure = RateLinePlot({.sfo = {40, 40, 40},
                                             .som = {50, 50, 50},
                                             .unfiltered = {60, 60, 60},
                                             .further = {2.5, 2.5, 2.5}});
    EXPECT_TRUE(figure.panels[0].log_y);
    const std::vector<double>& ticks = figure.panels[0].y_ticks;
    EXPECT_NE(std::find(ticks.begin(), ticks.end(), 10.0), ticks.end());
  }
  // A mean of 0 has no place on a log axis: linear (the heat maps' rule).
  {
    const SweepFigure figure =
        RateLinePlot({.sfo = {0, 1, 1}, .som = {30, 30, 30}, .unfiltered = {5, 5, 5}});
    EXPECT_FALSE(figure.panels[0].log_y);
  }
}

TEST(SweepPlotsTest, OnALogRmseAxisCiBandsReachingBelowZeroRunToTheBottom) {
  const SweepAxis axis = NumericAxis("sample_rate_hz", {50.0, 100.0, 150.0});
  // The same three SFO replicates at every value; SOM and unfiltered SFO
  // constant at 100 and 200 (zero-width CIs), so the means span 100x.
  const auto observations_with_sfo = [](const std::vector<double>& sfo) {
    std::vector<SweepObservation> observations;
    for (int i = 0; i < 3; ++i) {
      for (double v : sfo) {
        observations.push_back({.value_index = {i},
                                .sfo_rmse_mm = v,
                                .sfo_unfiltered_rmse_mm = 200.0,
                                .som_rmse_mm = 100.0});
      }
    }
    return observations;
  };
  // SFO 0.5, 1, 4.5: mean 2, its CI reaching below 0.
  const std::vector<SweepObservation> observations = observations_with_sfo({0.5, 1.0, 4.5});
  const double mean = 2.0;
  const double sd = std::sqrt((2.25 + 1.0 + 6.25) / 2.0);
  const double half_width = score::ConfidenceHalfWidth95(sd, 3);
  ASSERT_LT(mean - half_width, 0.0);

  const auto figures = RenderSweepFigures({axis}, observations, "band");
  ASSERT_EQ(figures.size(), 1u);
  const cv::Mat& image = figures[0].image;
  const PanelLayout& layout = figures[0].panels.at(0);
  ASSERT_TRUE(layout.log_y);
  const cv::Rect& plot = layout.plot_rect;
  const int bottom = plot.y + plot.height - 1;
  // The axis starts just below the smallest mean (4 % of the span from it
  // in log units), not at the band's edge.
  EXPECT_NEAR(layout.y_min, mean / std::pow(200.0 / mean, 0.04), 1e-12);

  // A column between the grid values: tinted from the upper CI edge down
  // to the bottom row of the plot.
  const int column = static_cast<int>(std::lround(layout.ToPixelX(100.0))) + 20;
  ASSERT_EQ(image.at<cv::Vec3b>(bottom - 3, column)[0],
            image.at<cv::Vec3b>(bottom - 3, column)[2]);  // grey: the band
  const int from = static_cast<int>(std::lround(layout.ToPixelY(50.0)));
  int first = -1;
  int last = -1;
  for (int row = from; row <= bottom; ++row) {
    if (IsTinted(image.at<cv::Vec3b>(row, column))) {
      if (first < 0) first = row;
      last = row;
    }
  }
  EXPECT_NEAR(first, layout.ToPixelY(mean + half_width), 2.0);
  EXPECT_EQ(last, bottom);
  // All the way down, with no untinted row in between.
  for (int row = first; row <= bottom; ++row) {
    EXPECT_TRUE(IsTinted(image.at<cv::Vec3b>(row, column))) << row;
  }

  // A positive lower edge far below the smallest mean does not stretch the
  // axis either: SFO 1.5, 2, 2.5 gives a lower edge of 0.76, below mean / 2.
  const double lower = mean - score::ConfidenceHalfWidth95(0.5, 3);
  ASSERT_GT(lower, 0.0);
  ASSERT_LT(lower, mean / 2.0);
  const PanelLayout floored =
      RenderSweepFigures({axis}, observations_with_sfo({1.5, 2.0, 2.5}), "band")[0].panels.at(0);
  ASSERT_TRUE(floored.log_y);
  EXPECT_NEAR(floored.y_min, (mean / 2.0) / std::pow(200.0 / (mean / 2.0), 0.04), 1e-12);
}

// A pixel inside the cell but away from its centred value text and edges.
cv::Vec3b CellPixel(const cv::Mat& image, const HeatMapLayout& layout, int column, int row) {
  const cv::Rect cell = layout.CellRect(column, row);
  return image.at<cv::Vec3b>(cell.y + 3, cell.x + 4);
}

cv::Vec3b BarPixel(const cv::Mat& image, const HeatMapLayout& layout, double value) {
  const cv::Rect& bar = layout.colour_bar_rect;
  const int y = static_cast<int>(std::lround(layout.ColourBarY(value)));
  return image.at<cv::Vec3b>(y, bar.x + bar.width / 2);
}

int MaxChannelDifference(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(a[ch] - b[ch]));
  return d;
}

TEST(SweepPlotsTest, HeatMapCellsTakeTheColourBarColourOfTheirMean) {
  const SweepAxis amplitude = NumericAxis("spring_amplitude_m", {0.0, 0.01, 0.02, 0.03});
  const SweepAxis noise = NumericAxis("noise_scale", {0.5, 1.0, 2.0});
  const std::vector<SweepAxis> axes = {amplitude, noise};
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      // Two replicates per cell; SFO mean 2 + 3 i + j, SOM twice that.
      for (double offset : {-0.5, 0.5}) {
        const double sfo = 2.0 + 3.0 * i + j + offset;
        observations.push_back({.value_index = {i, j},
                                .sfo_rmse_mm = sfo,
                                .sfo_unfiltered_rmse_mm = sfo + 1.0,
                                .som_rmse_mm = 2.0 * (2.0 + 3.0 * i + j)});
      }
    }
  }
  const auto figures = RenderSweepFigures(axes, observations, "cells");
  ASSERT_EQ(figures.size(), 3u);
  const SweepFigure& heat = figures[2];
  ASSERT_EQ(heat.heat_maps.size(), 4u);
  const HeatMapLayout& sfo = heat.heat_maps[0];
  EXPECT_EQ(sfo.columns, 4);
  EXPECT_EQ(sfo.rows, 3);

  const double low = 2.0;               // column 0, row 0
  const double high = 2.0 + 9.0 + 2.0;  // column 3, row 2
  const cv::Vec3b low_pixel = CellPixel(heat.image, sfo, 0, 0);
  const cv::Vec3b high_pixel = CellPixel(heat.image, sfo, 3, 2);
  EXPECT_GT(MaxChannelDifference(low_pixel, high_pixel), 80);
  EXPECT_LE(MaxChannelDifference(low_pixel, BarPixel(heat.image, sfo, low)), 6);
  EXPECT_LE(MaxChannelDifference(high_pixel, BarPixel(heat.image, sfo, high)), 6);
  const Colour expected = HeatMapColour(sfo.scale, sfo.lo, sfo.hi, high);
  EXPECT_LE(MaxChannelDifference(high_pixel, cv::Vec3b(expected.b, expected.g, expected.r)), 1);

  // The ratio map: SFO / SOM = 0.5 everywhere -> one colour, below 1 (blue).
  const HeatMapLayout& ratio = heat.heat_maps[3];
  EXPECT_EQ(ratio.scale, HeatScale::kRatio);
  const cv::Vec3b half = CellPixel(heat.image, ratio, 2, 1);
  EXPECT_LE(MaxChannelDifference(half, BarPixel(heat.image, ratio, 0.5)), 6);
  EXPECT_GT(half[0], half[2] + 40);  // BGR: blue over red
}

bool IsNoDataGrey(const cv::Vec3b& p) {
  return p[0] == p[1] && p[1] == p[2] && p[0] >= 150 && p[0] <= 235;
}

TEST(SweepPlotsTest, CellsWithoutOkObservationsAreDrawnAsNoData) {
  const SweepAxis amplitude = NumericAxis("spring_amplitude_m", {0.0, 0.01});
  const SweepAxis noise = NumericAxis("noise_scale", {1.0, 2.0});
  std::vector<SweepObservation> observations;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      // (1, 1) only has a failed run.
      observations.push_back({.value_index = {i, j},
                              .ok = !(i == 1 && j == 1),
                              .sfo_rmse_mm = 1.0 + i + j,
                              .sfo_unfiltered_rmse_mm = 2.0 + i + j,
                              .som_rmse_mm = 3.0 + i + j});
    }
  }
  const auto figures = RenderSweepFigures({amplitude, noise}, observations, "gaps");
  ASSERT_EQ(figures.size(), 3u);
  const SweepFigure& heat = figures[2];
  for (const HeatMapLayout& map : heat.heat_maps) {
    EXPECT_FALSE(map.no_data_rect.empty());
    const cv::Rect cell = map.CellRect(1, 1);
    // Grey throughout: mostly kNoDataColour, with darker hatching.
    const cv::Vec3b background(kNoDataColour.b, kNoDataColour.g, kNoDataColour.r);
    int grey = 0;
    int plain = 0;
    int hatch = 0;
    int total = 0;
    for (int y = cell.y + 2; y < cell.y + cell.height - 2; ++y) {
      for (int x = cell.x + 2; x < cell.x + cell.width - 2; ++x) {
        const cv::Vec3b p = heat.image.at<cv::Vec3b>(y, x);
        grey += IsNoDataGrey(p);
        plain += p == background;
        hatch += IsNoDataGrey(p) && p[0] < kNoDataColour.r - 20;
        ++total;
      }
    }
    EXPECT_GT(grey, 0.85 * total);
    EXPECT_GT(plain, 0.4 * total);
    EXPECT_GT(hatch, 0.05 * total);
    EXPECT_FALSE(IsNoDataGrey(CellPixel(heat.image, map, 0, 1)));
  }
}

// --- Demo ------------------------------------------------------------------

// A realistic 3-axis sweep with made-up RMSEs; with JCSWEEP_PLOT_DEMO_DIR
// set, writes its figures there as PNGs to look at.
TEST(SweepPlotsDemo, ThreeAxisSweep) {
  const std::vector<SweepAxis> axes = {
      NumericAxis("spring_amplitude_m", {0.0, 0.01, 0.02, 0.03, 0.04, 0.05}),
      NumericAxis("noise_scale", {0.1, 0.3, 1.0, 3.0, 10.0}),
      NumericAxis("sample_rate_hz", {50.0, 100.0, 200.0, 400.0})};
  ASSERT_EQ(axes[1].labels, (std::vector<std::string>{"0.1", "0.3", "1", "3", "10"}));
  std::mt19937 rng(11);
  std::lognormal_distribution<double> scatter(0.0, 0.12);
  std::vector<SweepObservation> observations;
  for (int a = 0; a < 6; ++a) {
    for (int n = 0; n < 5; ++n) {
      for (int r = 0; r < 4; ++r) {
        for (int replicate = 0; replicate < 5; ++replicate) {
          const double amplitude = axes[0].values[a];
          const double noise = axes[1].values[n];
          const double rate = axes[2].values[r];
          const double som = (amplitude / std::sqrt(2.0) * 1000.0 + 0.1) * (1.0 + 0.04 * noise) *
                             (1.0 + 10.0 / rate);
          const double sfo = 0.2 + 0.25 * som * std::sqrt(noise);
          const double unfiltered = sfo * (1.6 + 0.25 * noise);
          // One cell failed entirely, to show "no data".
          const bool ok = !(a == 5 && n == 4 && r == 0);
          observations.push_back({.value_index = {a, n, r},
                                  .ok = ok,
                                  .sfo_rmse_mm = sfo * scatter(rng),
                                  .sfo_unfiltered_rmse_mm = unfiltered * scatter(rng),
                                  .som_rmse_mm = som * scatter(rng)});
        }
      }
    }
  }
  const auto figures = RenderSweepFigures(axes, observations, "demo sweep");
  ASSERT_EQ(figures.size(), 6u);
  const char* dir = std::getenv("JCSWEEP_PLOT_DEMO_DIR");
  if (dir == nullptr) return;
  for (const SweepFigure& figure : figures) {
    const std::vector<unsigned char> png = EncodePng(figure.image);
    std::ofstream out(std::string(dir) + "/sweep_demo_" + figure.file_name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    ASSERT_TRUE(out.good()) << figure.file_name;
  }
}

// Cases by name against noise, one case failing at high noise: a categorical
// x axis, long labels and "no data" cells.
TEST(SweepPlotsDemo, CasesAgainstNoise) {
  const std::vector<std::string> names = {"slow_pendulum", "fast_pendulum", "spring_light",
                                          "spring_heavy",  "table1_case_5", "table1_case_6",
                                          "table1_case_7"};
  const std::vector<SweepAxis> axes = {
      {.name = "case", .labels = names, .values = std::vector<double>(names.size(), kNaN)},
      NumericAxis("noise_scale", {0.1, 1.0, 10.0})};
  std::mt19937 rng(5);
  std::lognormal_distribution<double> scatter(0.0, 0.15);
  std::vector<SweepObservation> observations;
  for (int c = 0; c < static_cast<int>(names.size()); ++c) {
    for (int n = 0; n < 3; ++n) {
      for (int replicate = 0; replicate < 4; ++replicate) {
        const double som = 2.0 + 3.0 * c;
        const double sfo = 0.3 + 0.3 * som * std::sqrt(axes[1].values[n]);
        observations.push_back({.value_index = {c, n},
                                .ok = !(c == 3 && n == 2),
                                .sfo_rmse_mm = sfo * scatter(rng),
                                .sfo_unfiltered_rmse_mm = 2.0 * sfo,
                                .som_rmse_mm = som * scatter(rng)});
      }
    }
  }
  const auto figures = RenderSweepFigures(axes, observations, "cases");
  ASSERT_EQ(figures.size(), 3u);
  EXPECT_FALSE(figures[2].heat_maps.at(0).no_data_rect.empty());
  const char* dir = std::getenv("JCSWEEP_PLOT_DEMO_DIR");
  if (dir == nullptr) return;
  for (const SweepFigure& figure : figures) {
    const std::vector<unsigned char> png = EncodePng(figure.image);
    std::ofstream out(std::string(dir) + "/sweep_demo_cases_" + figure.file_name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    ASSERT_TRUE(out.good()) << figure.file_name;
  }
}

}  // namespace
}  // namespace jcsweep::report
