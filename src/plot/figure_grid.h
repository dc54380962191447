// Internal to the plot library: what line-plot figures (plot/figure.h) and
// heat-map figures (plot/heat_map.h) share. The figure's grid of panel cells
// under a title band, the text metrics that set a panel's margins, and the
// frame drawn around a plot area: its box, tick marks with their labels, and
// the axis labels. Pixel coordinates as in plot/raster.h.
#ifndef JCSWEEP_PLOT_FIGURE_GRID_H_
#define JCSWEEP_PLOT_FIGURE_GRID_H_

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "plot/colour.h"
#include "plot/figure.h"
#include "plot/text.h"

namespace jcsweep::plot::internal {

// Axes, ticks and boxes.
inline constexpr Colour kAxisColour{50, 50, 50};

// The cells of a figure of count panels: min(columns, count) columns of
// options' panel size, filled row by row under a title band of
// options.title_height px if title is non-empty.
struct FigureGrid {
  cv::Size size;
  cv::Rect title_rect;  // empty without a title
  std::vector<cv::Rect> cells;
  Fonts fonts;  // MakeFonts(options.font_scale)
};

// Throws std::invalid_argument for count == 0 ("plot: no <what>"),
// columns < 1 or options outside the limits figure.h states.
FigureGrid LayoutGrid(std::size_t count, int columns, const std::string& title,
                      const FigureOptions& options, const char* what);

// The figure's title centred in title_rect, its font scaled down where it would not fit the
// width; nothing for an empty title.
void DrawFigureTitle(cv::Mat& image, const cv::Rect& title_rect, const std::string& title,
                     const Fonts& fonts);

// Heights of the text lines that set a panel's margins, in px.
struct PanelText {
  int title_band = 0;   // above the plot area: the title's line and padding
  int tick_height = 0;  // of a tick label above its baseline
  int tick_line = 0;    // of a line of tick labels, descenders included
  int label_line = 0;   // of a line of an axis label
};

PanelText MeasurePanelText(const std::string& panel_title, const Fonts& fonts);

// The one-pixel box just outside rect, so that what is drawn in rect never
// covers it.
void DrawBoxAround(cv::Mat& image, const cv::Rect& rect);

// A tick mark down from (x, bottom) and its label under it (vertical: read
// bottom to top).
void DrawXTick(cv::Mat& image, int x, int bottom, const std::string& label, bool vertical,
               const Fonts& fonts);

// A tick mark left of (right, y), ending there, and its label left of it.
void DrawYTick(cv::Mat& image, int y, int right, const std::string& label, const Fonts& fonts);

// The x label centred on centre_x at the bottom of cell, and the y label
// reading upwards at its left edge, centred on centre_y; nothing for empty
// labels.
void DrawAxisLabels(cv::Mat& image, const cv::Rect& cell, const std::string& x_label,
                    double centre_x, const std::string& y_label, double centre_y,
                    const Fonts& fonts);

}  // namespace jcsweep::plot::internal

#endif  // JCSWEEP_PLOT_FIGURE_GRID_H_
