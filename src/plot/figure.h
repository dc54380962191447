// Line plots: figures made of panels, each a boxed plot area with axes,
// ticks, labels, a title and a legend, drawn with OpenCV.
//
// A figure is a grid of panels under an optional title band. Each panel has a
// boxed plot area with a light grid at "nice" ticks (plot/ticks.h), tick
// marks and labels, axis labels (the y label rotated), a title and a legend
// placed in the corner that hides the least data. Inside, translucent bands
// (e.g. confidence intervals) are drawn first, then line series in solid,
// dashed, dotted or dash-dot style with optional markers (plot/raster.h).
// Non-finite points (and, on a log axis, points at or below zero) break
// lines into separate pieces instead of being drawn. Either axis can be
// logarithmic, and the x axis categorical. Text uses OpenCV's Hershey fonts,
// which cover printable ASCII only.
//
// Conventions: data are in the caller's units, and labels should name them
// ("t (s)"). Images are CV_8UC3 in OpenCV's BGR order; colours are given as
// sRGB (plot/colour.h). Pixel coordinates count x to the right and y down
// from the figure's top-left pixel (centres at integers); PanelLayout maps
// data to them, y up. Sizes are in pixels.
//
// Rendering writes no files (plot/png.h encodes an image). Different figures
// can be rendered concurrently from several threads. The first render sets
// one piece of global state: cv::setNumThreads(1) (plot/opencv_serial.h).
//
// Example: joint-centre X against time, truth red dashed, SFO black dotted.
//   using namespace jcsweep::plot;
//   Panel panel{.title = "X component", .x_label = "t (s)", .y_label = "X (mm)"};
//   panel.series.push_back({.label = "truth", .x = t, .y = x_true,
//                           .colour = kRed, .style = LineStyle::kDashed});
//   panel.series.push_back({.label = "SFO", .x = t, .y = x_sfo,
//                           .colour = kBlack, .style = LineStyle::kDotted});
//   cv::Mat image = RenderFigure({panel}, /*columns=*/1, "Joint centre");
//   std::vector<unsigned char> png = EncodePng(image);  // caller writes it
#ifndef JCSWEEP_PLOT_FIGURE_H_
#define JCSWEEP_PLOT_FIGURE_H_

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plot/colour.h"
#include "plot/raster.h"

namespace jcsweep::plot {

// A line through the points (x[i], y[i]) in order, with optional markers.
struct Series {
  std::string label = {};  // empty: left out of the legend
  std::vector<double> x = {};
  std::vector<double> y = {};  // same size as x; non-finite values: gaps
  Colour colour = kBlack;
  LineStyle style = LineStyle::kSolid;
  int thickness = 2;  // px
  Marker marker = Marker::kNone;
  int marker_size = 7;  // px, outer diameter
};

// Translucent region between lower(x) and upper(x), drawn under the series.
struct Band {
  std::string label = {};  // empty: left out of the legend
  std::vector<double> x = {};
  std::vector<double> lower = {};  // same size as x; non-finite: gaps
  std::vector<double> upper = {};
  Colour colour = kGrey;
  double opacity = 0.25;  // 0 invisible .. 1 opaque
};

enum class LegendPosition {
  kBest,  // the upper-right/-left, lower-right/-left corner over least data
  kUpperRight,
  kUpperLeft,
  kLowerRight,
  kLowerLeft,
  kOutsideRight,  // right of the plot area, top-aligned: the plot narrows to make room
};

// One plot: its bands and series, axes and labels.
struct Panel {
  std::string title = {};
  std::string x_label = {};  // include units, e.g. "t (s)"
  std::string y_label = {};  // e.g. "X (mm)"
  std::vector<Band> bands = {};
  std::vector<Series> series = {};
  // Unset: data range plus a small margin; a constant is widened.
  std::optional<std::pair<double, double>> x_range = {};
  std::optional<std::pair<double, double>> y_range = {};
  bool log_x = false;  // points with x <= 0 are then treated as gaps
  // A log10 y axis, ticked by LogTicks. Series points with y <= 0 are gaps.
  // A band's lower edge <= 0 lies infinitely far down: the band runs to the
  // bottom of the axis there; where its upper edge is <= 0 too, nothing of
  // it is visible and it has a gap. The automatic y range covers the
  // positive values only, with the margin taken in log units (a factor).
  bool log_y = false;
  // Non-empty: a categorical x axis. Category i sits at x = i and the x ticks
  // are 0 .. n-1 labelled with these names (every k-th if they would
  // overlap); the automatic x range is [-0.5, n - 0.5]. Not with log_x.
  std::vector<std::string> x_categories = {};
  bool show_legend = true;
  LegendPosition legend_position = LegendPosition::kBest;
};

// Checked by LayoutFigure and LayoutHeatMaps: panels at least 120 x 100 px,
// title_height >= 0, font_scale in (0, 10].
struct FigureOptions {
  int panel_width = 560;    // px per panel, all margins included
  int panel_height = 420;   // px per panel
  int title_height = 44;    // px of the figure title band, if there is a title
  double font_scale = 1.0;  // multiplies every font size and text padding
  Colour background = kWhite;
};

// Where a panel lands in the figure image, and its data -> pixel mapping.
struct PanelLayout {
  cv::Rect panel_rect;  // the whole panel cell, in figure pixels
  cv::Rect plot_rect;   // the data area inside the axes box
  // Axis range in data units (also for a log axis). x_min maps to the left
  // pixel column of plot_rect, x_max to the right one; y_max to the top row,
  // y_min to the bottom one. On a log axis equal factors are equal distances.
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  bool log_x = false;
  bool log_y = false;
  std::vector<double> x_ticks;
  std::vector<double> y_ticks;

  // Pixel centre coordinates in the figure image (not rounded, not clamped);
  // NaN for x <= 0 on a log x axis and for y <= 0 on a log y axis.
  double ToPixelX(double x) const;
  double ToPixelY(double y) const;
};

struct FigureLayout {
  cv::Size size;                    // of the image RenderFigure returns
  cv::Rect title_rect;              // empty when there is no title
  std::vector<PanelLayout> panels;  // same order as the input panels
};

// Panels fill the grid row by row, min(columns, panels.size()) per row; the
// image is that many panel_widths wide and rows * panel_height (plus
// title_height if title is non-empty) high. Throws std::invalid_argument for
// no panels, columns < 1, mismatched series/band sizes, invalid explicit
// ranges or options.
FigureLayout LayoutFigure(const std::vector<Panel>& panels, int columns, const std::string& title,
                          const FigureOptions& options = {});

// Draws the figure laid out by LayoutFigure; returns a CV_8UC3 BGR image.
cv::Mat RenderFigure(const std::vector<Panel>& panels, int columns, const std::string& title,
                     const FigureOptions& options = {});

}  // namespace jcsweep::plot

#endif  // JCSWEEP_PLOT_FIGURE_H_
