// Test data and pixel probes shared by the tests of the plot library's figure
// units (figure, panel_layout, legend, png, heat_map, heat_map_layout):
// synthetic panels and heat maps, and predicates on the pixels of a rendered
// CV_8UC3 BGR image.
#ifndef JCSWEEP_TESTS_PLOT_FIGURE_TEST_UTIL_H_
#define JCSWEEP_TESTS_PLOT_FIGURE_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/heat_map.h"
#include "plot/png.h"
#include "plot/raster.h"

namespace jcsweep::plot::test_util {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A titled panel with axis labels, one series and no legend.
inline Panel LinePanel(Series series) {
  Panel panel;
  panel.title = "test";
  panel.x_label = "x (s)";
  panel.y_label = "y (mm)";
  panel.series.push_back(std::move(series));
  panel.show_legend = false;
  return panel;
}

inline std::vector<double> Linspace(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  return v;
}

// y = const over x in [0, 10], n points.
inline Series HorizontalLine(double y, int n, Colour colour, LineStyle style) {
  Series series;
  series.x = Linspace(0.0, 10.0, n);
  series.y.assign(n, y);
  series.colour = colour;
  series.style = style;
  return series;
}

inline bool IsRed(const cv::Vec3b& bgr) { return bgr[2] > 150 && bgr[1] < 110 && bgr[0] < 110; }

// Not background or grid: the grid is light grey, data lines are dark.
inline bool IsInk(const cv::Vec3b& bgr) { return bgr[0] < 200 || bgr[1] < 200 || bgr[2] < 200; }

// Whether column x has a pixel satisfying pred within +-half_height of row.
template <typename Pred>
bool ColumnHas(const cv::Mat& image, int x, double row, int half_height, Pred pred) {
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

// One panel under a title: the image and the panel's layout.
inline Rendered Render(const Panel& panel) {
  return {RenderFigure({panel}, 1, "Figure"), LayoutFigure({panel}, 1, "Figure").panels[0]};
}

inline cv::Vec3b Bgr(Colour c) { return cv::Vec3b(c.b, c.g, c.r); }

inline int MaxChannelDifference(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(a[ch] - b[ch]));
  return d;
}

inline HeatMap SmallMap() {
  // 3 columns x 2 rows, values rising to the right and upwards.
  return {.title = "map",
          .x_label = "x (m)",
          .y_label = "y (Hz)",
          .value_label = "RMSE (mm)",
          .x_labels = {"0", "0.01", "0.02"},
          .y_labels = {"50", "100"},
          .values = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}};
}

// Encodes image; with JCSWEEP_PLOT_DEMO_DIR set, writes it there as name to
// look at.
inline void MaybeWrite(const cv::Mat& image, const std::string& name) {
  const std::vector<unsigned char> png = EncodePng(image);
  const char* dir = std::getenv("JCSWEEP_PLOT_DEMO_DIR");
  if (dir == nullptr) return;
  std::ofstream out(std::string(dir) + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  ASSERT_TRUE(out.good());
}

}  // namespace jcsweep::plot::test_util

#endif  // JCSWEEP_TESTS_PLOT_FIGURE_TEST_UTIL_H_
