// Tests of plot/heat_map_layout.h through LayoutHeatMaps (plot/heat_map.h):
// cells, colour bar, ranges, and invalid input; and ScalePosition.
#include "plot/heat_map_layout.h"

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
#include "plot/heat_map.h"
#include "plot/raster.h"

namespace jcsweep::plot {
namespace {

using test_util::kNaN;
using test_util::SmallMap;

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
  EXPECT_NE(std::find(layout.colour_bar_ticks.begin(), layout.colour_bar_ticks.end(), 1.0),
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

TEST(ScalePositionTest, LinearOrInDecadesAndNotClamped) {
  using internal::ScalePosition;
  EXPECT_DOUBLE_EQ(ScalePosition(HeatScale::kLinear, 2.0, 6.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(ScalePosition(HeatScale::kLinear, 2.0, 6.0, 5.0), 0.75);
  EXPECT_DOUBLE_EQ(ScalePosition(HeatScale::kLinear, 2.0, 6.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(ScalePosition(HeatScale::kLinear, 2.0, 6.0, -2.0), -1.0);
  // Log and ratio scales: equal factors, equal distances.
  for (HeatScale scale : {HeatScale::kLog, HeatScale::kRatio}) {
    EXPECT_NEAR(ScalePosition(scale, 0.5, 2.0, 1.0), 0.5, 1e-15);
    EXPECT_NEAR(ScalePosition(scale, 1.0, 1000.0, 10.0), 1.0 / 3.0, 1e-15);
    EXPECT_NEAR(ScalePosition(scale, 1.0, 1000.0, 1e6), 2.0, 1e-15);
    EXPECT_TRUE(std::isnan(ScalePosition(scale, 1.0, 10.0, 0.0)));
    EXPECT_TRUE(std::isnan(ScalePosition(scale, 1.0, 10.0, -3.0)));
  }
  EXPECT_TRUE(std::isnan(ScalePosition(HeatScale::kLinear, 0.0, 1.0, kNaN)));
  // The layout's colour bar puts a value where ScalePosition says.
  const HeatMapLayout layout = LayoutHeatMaps({SmallMap()}, 1, "").maps[0];
  const cv::Rect& bar = layout.colour_bar_rect;
  EXPECT_DOUBLE_EQ(layout.ColourBarY(2.25),
                   bar.y + (1.0 - ScalePosition(layout.scale, 1.0, 6.0, 2.25)) * (bar.height - 1));
}

}  // namespace
}  // namespace jcsweep::plot
