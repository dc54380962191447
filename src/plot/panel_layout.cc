#include "plot/panel_layout.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "plot/figure.h"
#include "plot/figure_grid.h"
#include "plot/legend.h"
#include "plot/range.h"
#include "plot/text.h"
#include "plot/ticks.h"

namespace jcsweep::plot::internal {
namespace {

// Fractions of the data span added on each side by automatic ranges.
constexpr double kXMargin = 0.02;
constexpr double kYMargin = 0.05;

// The smallest plot area, either way, in px.
constexpr int kMinPlotSize = 16;

void ValidatePanel(const Panel& panel) {
  if (!panel.x_categories.empty() && panel.log_x) {
    throw std::invalid_argument("plot: categorical x axis cannot be log_x");
  }
  for (const Series& series : panel.series) {
    if (series.x.size() != series.y.size()) {
      throw std::invalid_argument("plot: series '" + series.label +
                                  "' has x and y of different sizes");
    }
  }
  for (const Band& band : panel.bands) {
    if (band.x.size() != band.lower.size() || band.x.size() != band.upper.size()) {
      throw std::invalid_argument("plot: band '" + band.label +
                                  "' has x, lower, upper of different sizes");
    }
  }
}

// Axis ranges of a panel in axis units (log10 on a log axis). The y range
// only looks at points inside an explicit x range, so zooming in on x
// rescales y.
std::pair<Range, Range> PanelRanges(const Panel& panel) {
  const bool log_x = panel.log_x;
  const bool log_y = panel.log_y;
  Extent x_extent;
  for (const Series& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (std::isfinite(series.y[i])) x_extent.Add(AxisValue(series.x[i], log_x));
    }
  }
  for (const Band& band : panel.bands) {
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      if (std::isfinite(band.lower[i]) || std::isfinite(band.upper[i])) {
        x_extent.Add(AxisValue(band.x[i], log_x));
      }
    }
  }
  const auto categories = static_cast<double>(panel.x_categories.size());
  const Range x_range = panel.x_range      ? ExplicitRange(*panel.x_range, log_x, "x")
                        : categories > 0.0 ? Range{-0.5, categories - 0.5}
                                           : AutoRange(x_extent, kXMargin, log_x);

  const auto in_x = [&](double x) {
    const double v = AxisValue(x, log_x);
    if (!std::isfinite(v)) return false;
    return !panel.x_range || (v >= x_range.lo && v <= x_range.hi);
  };
  Extent y_extent;
  for (const Series& series : panel.series) {
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (in_x(series.x[i])) y_extent.Add(AxisValue(series.y[i], log_y));
    }
  }
  for (const Band& band : panel.bands) {
    for (std::size_t i = 0; i < band.x.size(); ++i) {
      if (in_x(band.x[i])) {
        y_extent.Add(AxisValue(band.lower[i], log_y));
        y_extent.Add(AxisValue(band.upper[i], log_y));
      }
    }
  }
  const Range y_range = panel.y_range ? ExplicitRange(*panel.y_range, log_y, "y")
                                      : AutoRange(y_extent, kYMargin, log_y);
  return {x_range, y_range};
}

// Sets the axis ranges of layout in data units.
void SetAxisRanges(const Panel& panel, PanelLayout& layout) {
  const auto [x_range, y_range] = PanelRanges(panel);
  layout.log_x = panel.log_x;
  layout.x_min = panel.log_x ? std::pow(10.0, x_range.lo) : x_range.lo;
  layout.x_max = panel.log_x ? std::pow(10.0, x_range.hi) : x_range.hi;
  layout.log_y = panel.log_y;
  layout.y_min = panel.log_y ? std::pow(10.0, y_range.lo) : y_range.lo;
  layout.y_max = panel.log_y ? std::pow(10.0, y_range.hi) : y_range.hi;
}

// Whether adjacent x tick labels, centred on their ticks, keep gap px apart;
// rotated labels only need their line heights to fit side by side.
bool XLabelsFit(const PanelLayout& layout, const Ticks& ticks, bool rotated, double gap,
                const Fonts& fonts) {
  const TextSize line = MeasureText("Xy", fonts.tick);
  for (std::size_t i = 1; i < ticks.values.size(); ++i) {
    const double distance = layout.ToPixelX(ticks.values[i]) - layout.ToPixelX(ticks.values[i - 1]);
    const double needed = rotated ? line.height + line.baseline + fonts.pad / 2.0
                                  : 0.5 * (MeasureText(ticks.labels[i], fonts.tick).width +
                                           MeasureText(ticks.labels[i - 1], fonts.tick).width) +
                                        gap;
    if (!(distance >= needed)) return false;
  }
  return true;
}

// Chooses x ticks whose labels, centred under their ticks, keep a gap.
Ticks FitXTicks(const PanelLayout& layout, const Fonts& fonts) {
  int target = std::clamp(
      static_cast<int>(layout.plot_rect.width / (70.0 * fonts.tick.scale / 0.45)), 2, 10);
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = AxisTicks(layout.x_min, layout.x_max, target, layout.log_x);
    if (XLabelsFit(layout, ticks, false, 2.0 * fonts.pad, fonts)) break;
  }
  return ticks;
}

// Category i at x = i, every stride-th labelled, with the smallest stride
// whose labels keep a gap; only the categories inside the x range.
Ticks FitCategoricalXTicks(const PanelLayout& layout, const std::vector<std::string>& categories,
                           bool rotated, const Fonts& fonts) {
  std::vector<std::size_t> visible;
  for (std::size_t i = 0; i < categories.size(); ++i) {
    const double x = static_cast<double>(i);
    if (x >= layout.x_min - 1e-9 && x <= layout.x_max + 1e-9) visible.push_back(i);
  }
  Ticks ticks;
  for (std::size_t stride = 1; stride <= std::max<std::size_t>(1, visible.size()); ++stride) {
    ticks = {};
    for (std::size_t k = 0; k < visible.size(); k += stride) {
      ticks.values.push_back(static_cast<double>(visible[k]));
      ticks.labels.push_back(categories[visible[k]]);
    }
    if (XLabelsFit(layout, ticks, rotated, 2.0 * fonts.pad, fonts)) break;
  }
  return ticks;
}

Ticks FitYTicks(const PanelLayout& layout, const Fonts& fonts) {
  const int text_height = MeasureText("0", fonts.tick).height;
  const double needed = text_height + 2.5 * fonts.pad;
  // A log axis may take more ticks: over two or three decades that admits
  // the 1, 2, 5 x 10^k ticks instead of bare decades; the spacing check
  // below still has the last word.
  const double per_tick = layout.log_y ? 40.0 : 55.0;
  int target = std::clamp(
      static_cast<int>(layout.plot_rect.height / (per_tick * fonts.tick.scale / 0.45)), 2, 10);
  Ticks ticks;
  for (; target >= 1; --target) {
    ticks = AxisTicks(layout.y_min, layout.y_max, target, layout.log_y);
    bool fits = true;
    for (std::size_t i = 1; i < ticks.values.size() && fits; ++i) {
      fits = std::abs(layout.ToPixelY(ticks.values[i]) - layout.ToPixelY(ticks.values[i - 1])) >=
             needed;
    }
    if (fits) break;
  }
  return ticks;
}

// The x ticks over a plot area from left to the right margin. The last x
// label is centred on the right edge of the axes at most; the right margin
// widens once if it would stick out of the panel.
Ticks FitPlotWidth(const Panel& panel, const cv::Rect& cell, int left, int top, int plot_height,
                   bool rotate, int tick_line, const Fonts& fonts, PanelLayout& layout) {
  const int pad = fonts.pad;
  int right = 2 * pad;
  if (panel.show_legend && panel.legend_position == LegendPosition::kOutsideRight) {
    right += internal::OutsideLegendWidth(panel, fonts);
  }
  Ticks x_ticks;
  for (int attempt = 0; attempt < 2; ++attempt) {
    layout.plot_rect =
        cv::Rect(cell.x + left, cell.y + top, cell.width - left - right, plot_height);
    if (layout.plot_rect.width < kMinPlotSize) {
      throw std::invalid_argument("plot: panel too small for its labels");
    }
    x_ticks = panel.x_categories.empty()
                  ? FitXTicks(layout, fonts)
                  : FitCategoricalXTicks(layout, panel.x_categories, rotate, fonts);
    if (x_ticks.values.empty()) break;
    const double last_x = layout.ToPixelX(x_ticks.values.back());
    const double half_label =
        rotate ? tick_line / 2.0 : MeasureText(x_ticks.labels.back(), fonts.tick).width / 2.0;
    const double overhang = last_x + half_label + pad / 2.0 - (cell.x + cell.width);
    if (overhang <= 0.0) break;
    right += static_cast<int>(std::ceil(overhang));
  }
  return x_ticks;
}

// One layout of the plot area, with the x labels horizontal or rotated (then
// under a bottom margin of category_width). The y ticks only depend on the
// plot height; their label widths then set the left margin, which sets the
// width available to the x ticks. Returns the x and y ticks.
std::pair<Ticks, Ticks> LayoutPass(const Panel& panel, const cv::Rect& cell, const Fonts& fonts,
                                   int category_width, bool rotate, PanelLayout& layout) {
  const int pad = fonts.pad;
  const PanelText text = MeasurePanelText(panel.title, fonts);
  int bottom = fonts.tick_length + pad / 2 + (rotate ? category_width : text.tick_line) + pad;
  if (!panel.x_label.empty()) bottom += text.label_line + pad / 2;
  const int plot_height = cell.height - text.title_band - bottom;
  if (plot_height < kMinPlotSize) {
    throw std::invalid_argument("plot: panel too small for its labels");
  }
  layout.plot_rect = cv::Rect(cell.x, cell.y + text.title_band, 1, plot_height);
  Ticks y_ticks = FitYTicks(layout, fonts);
  int left = pad + MaxTextWidth(y_ticks.labels, fonts.tick) + pad / 2 + fonts.tick_length;
  if (!panel.y_label.empty()) left += text.label_line + pad;
  Ticks x_ticks = FitPlotWidth(panel, cell, left, text.title_band, plot_height, rotate,
                               text.tick_line, fonts, layout);
  return {std::move(x_ticks), std::move(y_ticks)};
}

}  // namespace

PanelGeometry LayoutPanel(const Panel& panel, const cv::Rect& cell, const Fonts& fonts) {
  ValidatePanel(panel);
  PanelGeometry geometry;
  PanelLayout& layout = geometry.layout;
  layout.panel_rect = cell;
  SetAxisRanges(panel, layout);

  const int category_width = MaxTextWidth(panel.x_categories, fonts.tick);
  std::size_t visible_categories = 0;
  for (std::size_t i = 0; i < panel.x_categories.size(); ++i) {
    const double x = static_cast<double>(i);
    visible_categories += x >= layout.x_min - 1e-9 && x <= layout.x_max + 1e-9;
  }
  // Categories that cannot all be labelled side by side are labelled
  // vertically instead (a second pass with a deeper bottom margin).
  Ticks x_ticks;
  Ticks y_ticks;
  for (int pass = 0; pass < 2; ++pass) {
    const bool rotate = pass == 1;
    std::tie(x_ticks, y_ticks) = LayoutPass(panel, cell, fonts, category_width, rotate, layout);
    geometry.rotate_x_labels = rotate;
    if (panel.x_categories.empty() || rotate || x_ticks.values.size() == visible_categories) {
      break;
    }
  }
  layout.x_ticks = x_ticks.values;
  layout.y_ticks = y_ticks.values;
  geometry.x_labels = x_ticks.labels;
  geometry.y_labels = y_ticks.labels;
  return geometry;
}

}  // namespace jcsweep::plot::internal
