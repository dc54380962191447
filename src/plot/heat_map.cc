#include "plot/heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/figure_grid.h"
#include "plot/heat_map_layout.h"
#include "plot/opencv_serial.h"
#include "plot/text.h"
#include "plot/ticks.h"

namespace jcsweep::plot {
namespace {

using internal::HeatGeometry;
using internal::kNoDataLabel;

constexpr Colour kHatchColour{170, 170, 170};
constexpr Colour kNoDataText{70, 70, 70};

// Colour at position t in [0, 1] (clamped) along the scale's colour map.
Colour ScaleColour(HeatScale scale, double t) {
  return scale == HeatScale::kRatio ? DivergingColour(t) : ViridisColour(t);
}

// Colour of a cell's value: values <= 0 on a log scale get the low end.
Colour CellColour(HeatScale scale, double lo, double hi, double value) {
  if (!std::isfinite(value)) return kNoDataColour;
  const double t = internal::ScalePosition(scale, lo, hi, value);
  return ScaleColour(scale, std::isfinite(t) ? t : 0.0);
}

// Light grey with diagonal hatching, so "no data" never reads as a value.
void FillNoData(cv::Mat& image, const cv::Rect& rect) {
  const cv::Rect clipped = rect & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  cv::Mat area = image(clipped);
  area.setTo(ToScalar(kNoDataColour));
  const int spacing = 7;
  for (int k = 0; k < area.cols + area.rows; k += spacing) {
    cv::line(area, {k, 0}, {k - area.rows, area.rows}, ToScalar(kHatchColour), 1, cv::LINE_AA);
  }
}

// The largest cell font (tick size or a little smaller) that fits every
// value's text; nullopt if even the smallest does not.
std::optional<Font> CellFont(const std::vector<std::string>& texts, const HeatMapLayout& layout,
                             const Fonts& fonts) {
  int min_width = std::numeric_limits<int>::max();
  int min_height = std::numeric_limits<int>::max();
  for (int row = 0; row < layout.rows; ++row) {
    for (int col = 0; col < layout.columns; ++col) {
      const cv::Rect rect = layout.CellRect(col, row);
      min_width = std::min(min_width, rect.width);
      min_height = std::min(min_height, rect.height);
    }
  }
  for (double factor : {1.0, 0.85, 0.72}) {
    Font font = fonts.tick;
    font.scale *= factor;
    bool fits = true;
    for (const std::string& text : texts) {
      const TextSize size = MeasureText(text, font);
      fits = fits && size.width + 6 <= min_width && size.height + size.baseline + 4 <= min_height;
    }
    if (fits) return font;
  }
  return std::nullopt;
}

// The cells in their colours with their values, or hatched "no data", and
// thin separators in the background colour that keep neighbours apart.
void DrawCells(cv::Mat& image, const HeatMap& map, const HeatMapLayout& layout, const Fonts& fonts,
               Colour background) {
  std::vector<std::string> texts(map.values.size());
  std::vector<std::string> value_texts;
  for (std::size_t i = 0; i < map.values.size(); ++i) {
    if (!std::isfinite(map.values[i])) continue;
    texts[i] = FormatSignificant(map.values[i], map.significant_digits);
    value_texts.push_back(texts[i]);
  }
  const std::optional<Font> cell_font =
      map.show_values ? CellFont(value_texts, layout, fonts) : std::nullopt;
  const std::optional<Font> no_data_font = CellFont({kNoDataLabel}, layout, fonts);
  for (int row = 0; row < layout.rows; ++row) {
    for (int col = 0; col < layout.columns; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * map.x_labels.size() + col;
      const cv::Rect rect = layout.CellRect(col, row);
      const cv::Point2d centre(rect.x + rect.width / 2.0, rect.y + rect.height / 2.0);
      if (!std::isfinite(map.values[i])) {
        FillNoData(image, rect);
        if (no_data_font) {
          DrawText(image, kNoDataLabel, centre, HAlign::kCenter, VAlign::kCenter, *no_data_font,
                   kNoDataText);
        }
        continue;
      }
      const Colour colour = CellColour(map.scale, layout.lo, layout.hi, map.values[i]);
      image(rect).setTo(ToScalar(colour));
      if (cell_font) {
        DrawText(image, texts[i], centre, HAlign::kCenter, VAlign::kCenter, *cell_font,
                 ContrastingTextColour(colour));
      }
    }
  }
  const cv::Rect& grid = layout.grid_rect;
  for (int col = 1; col < layout.columns; ++col) {
    const int x = layout.CellRect(col, 0).x;
    cv::line(image, {x, grid.y}, {x, grid.y + grid.height - 1}, ToScalar(background), 1,
             cv::LINE_8);
  }
  for (int row = 1; row < layout.rows; ++row) {
    const cv::Rect rect = layout.CellRect(0, row);
    const int y = rect.y + rect.height;
    cv::line(image, {grid.x, y}, {grid.x + grid.width - 1, y}, ToScalar(background), 1, cv::LINE_8);
  }
  internal::DrawBoxAround(image, grid);
}

// Column and row labels with their ticks at the cell centres.
void DrawCellLabels(cv::Mat& image, const HeatMap& map, const HeatGeometry& geometry,
                    const Fonts& fonts) {
  const HeatMapLayout& layout = geometry.layout;
  const int bottom = layout.grid_rect.y + layout.grid_rect.height;
  for (std::size_t col : geometry.x_shown) {
    const cv::Rect rect = layout.CellRect(static_cast<int>(col), 0);
    internal::DrawXTick(image, rect.x + rect.width / 2, bottom, map.x_labels[col],
                        geometry.rotate_x, fonts);
  }
  for (std::size_t row : geometry.y_shown) {
    const cv::Rect rect = layout.CellRect(0, static_cast<int>(row));
    internal::DrawYTick(image, rect.y + rect.height / 2, layout.grid_rect.x - 1, map.y_labels[row],
                        fonts);
  }
}

// The colour bar, one colour per pixel row with low at the bottom, its ticks
// and labels, the "no data" swatch and the value label.
void DrawColourBar(cv::Mat& image, const HeatMap& map, const HeatGeometry& geometry,
                   const Fonts& fonts) {
  const HeatMapLayout& layout = geometry.layout;
  const cv::Rect& bar = layout.colour_bar_rect;
  for (int y = 0; y < bar.height; ++y) {
    const double t = bar.height > 1 ? (bar.height - 1.0 - y) / (bar.height - 1.0) : 0.5;
    image(cv::Rect(bar.x, bar.y + y, bar.width, 1)).setTo(ToScalar(ScaleColour(map.scale, t)));
  }
  internal::DrawBoxAround(image, bar);
  const int bar_right = bar.x + bar.width;
  const double label_x = bar_right + fonts.tick_length + fonts.pad / 2.0;
  for (std::size_t i = 0; i < layout.colour_bar_ticks.size(); ++i) {
    const int y = static_cast<int>(std::lround(layout.ColourBarY(layout.colour_bar_ticks[i])));
    cv::line(image, {bar_right, y}, {bar_right + fonts.tick_length, y},
             ToScalar(internal::kAxisColour), 1, cv::LINE_8);
    DrawText(image, geometry.bar_labels[i], {label_x, static_cast<double>(y)}, HAlign::kLeft,
             VAlign::kCenter, fonts.tick, kBlack);
  }
  if (!layout.no_data_rect.empty()) {
    const cv::Rect& swatch = layout.no_data_rect;
    FillNoData(image, swatch);
    internal::DrawBoxAround(image, swatch);
    DrawText(image, kNoDataLabel, {label_x, swatch.y + swatch.height / 2.0}, HAlign::kLeft,
             VAlign::kCenter, fonts.tick, kBlack);
  }
  if (!map.value_label.empty()) {
    const int label_line = internal::MeasurePanelText(map.title, fonts).label_line;
    DrawVerticalText(image, map.value_label,
                     {label_x + geometry.bar_label_width + fonts.pad + label_line / 2.0,
                      bar.y + bar.height / 2.0},
                     fonts.label, kBlack);
  }
}

// The title centred over the grid, but kept inside the panel.
void DrawHeatTitle(cv::Mat& image, const HeatMap& map, const HeatMapLayout& layout,
                   const Fonts& fonts) {
  if (map.title.empty()) return;
  const cv::Rect& cell = layout.panel_rect;
  const double grid_centre_x = layout.grid_rect.x + layout.grid_rect.width / 2.0;
  const double half = MeasureText(map.title, fonts.panel_title).width / 2.0;
  const double centre =
      std::clamp(grid_centre_x, cell.x + fonts.pad + half,
                 std::max(cell.x + fonts.pad + half, cell.x + cell.width - fonts.pad - half));
  DrawText(image, map.title, {centre, cell.y + static_cast<double>(fonts.pad)}, HAlign::kCenter,
           VAlign::kTop, fonts.panel_title, kBlack);
}

void DrawHeatMap(cv::Mat& image, const HeatMap& map, const HeatGeometry& geometry,
                 const Fonts& fonts, Colour background) {
  const HeatMapLayout& layout = geometry.layout;
  const cv::Rect& grid = layout.grid_rect;
  DrawCells(image, map, layout, fonts, background);
  DrawCellLabels(image, map, geometry, fonts);
  DrawColourBar(image, map, geometry, fonts);
  internal::DrawAxisLabels(image, layout.panel_rect, map.x_label, grid.x + grid.width / 2.0,
                           map.y_label, grid.y + grid.height / 2.0, fonts);
  DrawHeatTitle(image, map, layout, fonts);
}

}  // namespace

Colour HeatMapColour(HeatScale scale, double lo, double hi, double value) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) ||
      (scale != HeatScale::kLinear && !(lo > 0.0))) {
    throw std::invalid_argument("HeatMapColour: invalid range");
  }
  return CellColour(scale, lo, hi, value);
}

cv::Mat RenderHeatMaps(const std::vector<HeatMap>& maps, int columns, const std::string& title,
                       const FigureOptions& options) {
  UseOpenCvSerially();
  const internal::HeatFigureGeometry geometry =
      internal::LayoutHeatFigure(maps, columns, title, options);
  cv::Mat image(geometry.layout.size, CV_8UC3, ToScalar(options.background));
  for (std::size_t i = 0; i < maps.size(); ++i) {
    DrawHeatMap(image, maps[i], geometry.maps[i], geometry.fonts, options.background);
  }
  internal::DrawFigureTitle(image, geometry.layout.title_rect, title, geometry.fonts);
  return image;
}

}  // namespace jcsweep::plot
