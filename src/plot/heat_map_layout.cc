#include "plot/heat_map_layout.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/figure_grid.h"
#include "plot/heat_map.h"
#include "plot/range.h"
#include "plot/text.h"
#include "plot/ticks.h"

namespace jcsweep::plot::internal {
namespace {

// The smallest grid and colour bar, in px.
constexpr int kMinGridSize = 16;

void ValidateHeatMap(const HeatMap& map) {
  if (map.x_labels.empty() || map.y_labels.empty()) {
    throw std::invalid_argument("plot: heat map '" + map.title +
                                "' needs at least one column and one row");
  }
  if (map.values.size() != map.x_labels.size() * map.y_labels.size()) {
    throw std::invalid_argument("plot: heat map '" + map.title + "' values are not rows x columns");
  }
  if (map.significant_digits < 1 || map.significant_digits > 6) {
    throw std::invalid_argument("plot: heat map significant_digits not 1..6");
  }
  if (map.range) {
    const auto [lo, hi] = *map.range;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      throw std::invalid_argument("plot: heat map range needs lo < hi");
    }
    if (map.scale != HeatScale::kLinear && !(lo > 0.0)) {
      throw std::invalid_argument("plot: heat map range must be positive on a log or ratio scale");
    }
  }
}

// Colour range in data units.
Range HeatRange(const HeatMap& map) {
  if (map.range) return {map.range->first, map.range->second};
  Extent extent;
  for (double v : map.values) {
    if (map.scale == HeatScale::kLinear) {
      extent.Add(v);
    } else if (v > 0.0) {
      extent.Add(std::log10(v));
    }
  }
  switch (map.scale) {
    case HeatScale::kLinear:
      if (!extent.any()) return {0.0, 1.0};
      return WidenDegenerate(extent.lo(), extent.hi(), false);
    case HeatScale::kLog: {
      if (!extent.any()) return {1.0, 10.0};
      const Range decades = WidenDegenerate(extent.lo(), extent.hi(), true);
      return {std::pow(10.0, decades.lo), std::pow(10.0, decades.hi)};
    }
    case HeatScale::kRatio: {
      constexpr double kMinFactor = 1.2;
      double decades = std::log10(kMinFactor);
      if (extent.any()) {
        decades = std::max({decades, std::abs(extent.lo()), std::abs(extent.hi())});
      }
      return {std::pow(10.0, -decades), std::pow(10.0, decades)};
    }
  }
  return {0.0, 1.0};
}

// Every stride-th index of n, stride the smallest with spacing >= needed.
std::vector<std::size_t> Thinned(std::size_t n, double spacing, double needed) {
  std::size_t stride = 1;
  if (spacing > 0.0 && needed > spacing) {
    stride = static_cast<std::size_t>(std::ceil(needed / spacing));
  }
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < n; i += stride) shown.push_back(i);
  return shown;
}

// The layout's cell-independent fields: sizes, scale and colour range.
HeatMapLayout StartLayout(const HeatMap& map, const cv::Rect& cell) {
  HeatMapLayout layout;
  layout.panel_rect = cell;
  layout.columns = static_cast<int>(map.x_labels.size());
  layout.rows = static_cast<int>(map.y_labels.size());
  layout.scale = map.scale;
  const Range range = HeatRange(map);
  layout.lo = range.lo;
  layout.hi = range.hi;
  return layout;
}

// What sets a map's margins, in px.
struct HeatMargins {
  PanelText text;
  int top = 0;
  int left = 0;
  int x_label_width = 0;  // the widest column label
  int bar_width = 0;
  int swatch_height = 0;  // of the "no data" swatch
  bool has_no_data = false;
};

HeatMargins MeasureMargins(const HeatMap& map, const Fonts& fonts) {
  const int pad = fonts.pad;
  HeatMargins margins;
  margins.text = MeasurePanelText(map.title, fonts);
  margins.top = margins.text.title_band;
  margins.left = pad + (map.y_label.empty() ? 0 : margins.text.label_line + pad) +
                 MaxTextWidth(map.y_labels, fonts.tick) + pad / 2 + fonts.tick_length;
  margins.x_label_width = MaxTextWidth(map.x_labels, fonts.tick);
  margins.bar_width = std::max(8, static_cast<int>(std::lround(16 * fonts.tick.scale / 0.45)));
  margins.swatch_height = std::max(margins.bar_width, margins.text.tick_line + 4);
  margins.has_no_data =
      std::any_of(map.values.begin(), map.values.end(), [](double v) { return !std::isfinite(v); });
  return margins;
}

// Colour-bar ticks over bar_height px, far enough apart for their labels.
Ticks FitColourBarTicks(const HeatMapLayout& layout, int bar_height, const HeatMargins& margins,
                        const Fonts& fonts) {
  const double needed = margins.text.tick_height + 1.5 * fonts.pad;
  int target = std::clamp(static_cast<int>(bar_height / 45.0), 2, 10);
  const double span_px = bar_height - 1.0;
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = AxisTicks(layout.lo, layout.hi, target, layout.scale != HeatScale::kLinear);
    bool fits = true;
    for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
      const double a = ScalePosition(layout.scale, layout.lo, layout.hi, ticks.values[i - 1]);
      const double b = ScalePosition(layout.scale, layout.lo, layout.hi, ticks.values[i]);
      fits = std::abs(b - a) * span_px >= needed;
    }
    if (fits) break;
  }
  return ticks;
}

// Places the grid, the colour bar and its ticks, and the "no data" swatch,
// with the column labels horizontal or (geometry.rotate_x) rotated. The
// colour bar's tick labels set the right margin, and the bar's height (hence
// its ticks) depends on the bottom margin.
void PlaceGridAndBar(const HeatMap& map, const cv::Rect& cell, const HeatMargins& margins,
                     const Fonts& fonts, HeatGeometry& geometry) {
  const int pad = fonts.pad;
  HeatMapLayout& layout = geometry.layout;
  const int bottom = fonts.tick_length + pad / 2 +
                     (geometry.rotate_x ? margins.x_label_width : margins.text.tick_line) + pad +
                     (map.x_label.empty() ? 0 : margins.text.label_line + pad / 2);
  const int grid_height = cell.height - margins.top - bottom;
  const int bar_height = grid_height - (margins.has_no_data ? margins.swatch_height + pad : 0);
  if (bar_height < kMinGridSize) throw std::invalid_argument("plot: heat map panel too small");
  const Ticks ticks = FitColourBarTicks(layout, bar_height, margins, fonts);
  layout.colour_bar_ticks = ticks.values;
  geometry.bar_labels = ticks.labels;
  geometry.bar_label_width =
      std::max(margins.has_no_data ? MeasureText(kNoDataLabel, fonts.tick).width : 0,
               MaxTextWidth(geometry.bar_labels, fonts.tick));
  const int right = 2 * pad + margins.bar_width + fonts.tick_length + pad / 2 +
                    geometry.bar_label_width + pad +
                    (map.value_label.empty() ? 0 : margins.text.label_line + pad);
  layout.grid_rect = cv::Rect(cell.x + margins.left, cell.y + margins.top,
                              cell.width - margins.left - right, grid_height);
  if (layout.grid_rect.width < kMinGridSize) {
    throw std::invalid_argument("plot: heat map panel too small");
  }
  layout.colour_bar_rect = cv::Rect(layout.grid_rect.x + layout.grid_rect.width + 2 * pad,
                                    layout.grid_rect.y, margins.bar_width, bar_height);
  layout.no_data_rect = margins.has_no_data
                            ? cv::Rect(layout.colour_bar_rect.x,
                                       layout.grid_rect.y + grid_height - margins.swatch_height,
                                       margins.bar_width, margins.swatch_height)
                            : cv::Rect();
}

HeatGeometry LayoutHeatMap(const HeatMap& map, const cv::Rect& cell, const Fonts& fonts) {
  ValidateHeatMap(map);
  HeatGeometry geometry;
  geometry.layout = StartLayout(map, cell);
  const HeatMapLayout& layout = geometry.layout;
  const HeatMargins margins = MeasureMargins(map, fonts);
  // Horizontal column labels first, rotated ones if they do not fit.
  for (int attempt = 0; attempt < 2; ++attempt) {
    PlaceGridAndBar(map, cell, margins, fonts, geometry);
    const double cell_width = static_cast<double>(layout.grid_rect.width) / layout.columns;
    if (geometry.rotate_x || cell_width >= margins.x_label_width + fonts.pad) break;
    geometry.rotate_x = true;
  }
  const double cell_width = static_cast<double>(layout.grid_rect.width) / layout.columns;
  const double cell_height = static_cast<double>(layout.grid_rect.height) / layout.rows;
  const double line_pitch = margins.text.tick_line + fonts.pad / 2.0;
  geometry.x_shown = geometry.rotate_x ? Thinned(map.x_labels.size(), cell_width, line_pitch)
                                       : Thinned(map.x_labels.size(), cell_width,
                                                 margins.x_label_width + fonts.pad);
  geometry.y_shown = Thinned(map.y_labels.size(), cell_height, line_pitch);
  return geometry;
}

}  // namespace

HeatFigureGeometry LayoutHeatFigure(const std::vector<HeatMap>& maps, int columns,
                                    const std::string& title, const FigureOptions& options) {
  const FigureGrid grid = LayoutGrid(maps.size(), columns, title, options, "heat maps");
  HeatFigureGeometry geometry;
  geometry.fonts = grid.fonts;
  geometry.layout.size = grid.size;
  geometry.layout.title_rect = grid.title_rect;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    geometry.maps.push_back(LayoutHeatMap(maps[i], grid.cells[i], geometry.fonts));
    geometry.layout.maps.push_back(geometry.maps.back().layout);
  }
  return geometry;
}

double ScalePosition(HeatScale scale, double lo, double hi, double value) {
  if (!std::isfinite(value)) return std::numeric_limits<double>::quiet_NaN();
  if (scale == HeatScale::kLinear) return (value - lo) / (hi - lo);
  if (!(value > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (std::log10(value) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
}

}  // namespace jcsweep::plot::internal

namespace jcsweep::plot {

cv::Rect HeatMapLayout::CellRect(int column, int row) const {
  const auto edge = [](int origin, int length, int count, int i) {
    return origin + static_cast<int>(static_cast<long long>(length) * i / count);
  };
  const int x0 = edge(grid_rect.x, grid_rect.width, columns, column);
  const int x1 = edge(grid_rect.x, grid_rect.width, columns, column + 1);
  // Row 0 at the bottom: count rows from the top as rows - 1 - row.
  const int top_index = rows - 1 - row;
  const int y0 = edge(grid_rect.y, grid_rect.height, rows, top_index);
  const int y1 = edge(grid_rect.y, grid_rect.height, rows, top_index + 1);
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

double HeatMapLayout::ColourBarY(double value) const {
  const double t = internal::ScalePosition(scale, lo, hi, value);
  return colour_bar_rect.y + (1.0 - t) * (colour_bar_rect.height - 1);
}

HeatMapFigureLayout LayoutHeatMaps(const std::vector<HeatMap>& maps, int columns,
                                   const std::string& title, const FigureOptions& options) {
  return internal::LayoutHeatFigure(maps, columns, title, options).layout;
}

}  // namespace jcsweep::plot
